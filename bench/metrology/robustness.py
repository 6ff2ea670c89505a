"""Robustness run: perturbed acquisitions must be rejected or recovered, never admitted wrong."""

from __future__ import annotations

import zlib
from collections import Counter
from dataclasses import replace

import numpy as np

from app.domain.acquisition import AcquisitionInfeasible, AcquisitionPlan, apply_fix, plan_scan
from app.domain.episode.measurement import admissibility, register, z_envelope
from app.domain.metrology.diagnosis import diagnose
from app.domain.metrology.measure import measure_region
from app.sim.profiler import Placement, ProfilerModel, simulate_scan
from bench.metrology.faces import BenchFace, load_faces

PERTURBATIONS = ("z_clipping", "lateral_truncation", "wrong_host_plane", "missing_returns")
REACQUIRE_BUDGET = 2


def _tolerance(face: BenchFace, rid: str) -> float:
    r = face.index.requirements[rid]
    return float(r.tolerance_mm or r.upper_limit_mm or 0.0)


def _acquire(face: BenchFace, kind: str, plan: AcquisitionPlan, attempt: int,
             model: ProfilerModel, seed: int):  # type: ignore[no-untyped-def]
    pose = Placement(du_mm=0.12, dv_mm=-0.08, yaw_rad=float(np.deg2rad(0.2)))
    shrink = 0.0
    if kind == "z_clipping":
        pose = replace(pose, z_offset_mm=-3.0)            # the part sits 3 mm low
    elif kind == "lateral_truncation" and attempt == 0:
        shrink = 6.0                                      # the located patch came out short
    elif kind == "wrong_host_plane":
        pose = replace(pose, tilt_u_rad=float(np.deg2rad(1.2)))   # resting on a chip
    elif kind == "missing_returns":
        model = replace(model, low_signal_rate=0.35)      # a dark, glossy surface
    return simulate_scan(face.built, pose, plan, model, np.random.default_rng([seed, attempt]),
                         patch_shrink_mm=shrink)


def robustness_run(model: ProfilerModel, repeats: int = 2) -> None:
    """Print, per perturbation: requirements measured, rejected, recovered, admitted > tol/4."""
    faces = [f for f, k, d in load_faces() if k == 0 and d == 1]
    print("robustness: perturbed acquisitions, REACQUIRE budget "
          f"{REACQUIRE_BUDGET}, {len(faces)} faces × {repeats} repeats")
    print(f"{'perturbation':<20}{'reqs':>6}{'rejected':>10}{'recovered':>11}{'admitted':>10}"
          f"{'> tol/4':>9}{'unresolved':>12}")
    for kind in PERTURBATIONS:
        c: Counter[str] = Counter()
        for face in faces:
            reqs = [t.requirement_id for t in face.tasks]
            lo, hi = z_envelope(face.index, reqs)
            for rep in range(repeats):
                seed = zlib.crc32(f"{kind}/{face.object_id}/{face.region_id}/{rep}".encode())
                plan = plan_scan(face.nominal, lo, hi)
                todo = list(face.tasks)
                rejected_once: set[str] = set()
                for attempt in range(REACQUIRE_BUDGET + 1):
                    scan = register([_acquire(face, kind, plan, attempt, model, seed)])
                    result = measure_region(scan, face.nominal, todo, admissibility(face.index))
                    for m in result.measurements:
                        if m.admissible and m.value_mm is not None:
                            c["admitted"] += 1
                            c["recovered"] += m.requirement_id in rejected_once
                            err = abs(m.value_mm - face.reference[m.requirement_id])
                            c["over"] += err > _tolerance(face, m.requirement_id) / 4
                        else:
                            c["rejected"] += m.requirement_id not in rejected_once
                            rejected_once.add(m.requirement_id)
                    todo = [t for t in todo if t.requirement_id in {
                        m.requirement_id for m in result.measurements if not m.admissible}]
                    if not todo:
                        break
                    dx = diagnose(result, REACQUIRE_BUDGET - attempt)
                    if dx.kind != "REACQUIRE" or dx.fix is None:
                        break
                    try:
                        plan = apply_fix(plan, dx.fix)
                    except AcquisitionInfeasible:
                        break
                c["reqs"] += len(face.tasks)
                c["unresolved"] += len(todo)
        print(f"{kind:<20}{c['reqs']:>6}{c['rejected']:>10}{c['recovered']:>11}"
              f"{c['admitted']:>10}{c['over']:>9}{c['unresolved']:>12}")
