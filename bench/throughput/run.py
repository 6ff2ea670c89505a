"""Throughput of the measurement expert: a 3200 × 2000 height map to admitted evidence, one core.

The face of the bolt-pattern part (40 × 40 mm host, four Ø6 through holes on a Ø24 bolt circle,
8 µm saddle bow) is scanned by the simulated profiler with its full 80 mm line (3200 points at
25 µm) over 2000 profiles, so the part sits inside a larger map. ``measure_region`` is timed on
4 diameters + 4 projected true positions + flatness; the figure of merit is points/s against
the profiler's own rate, 3200 points × 8000 profiles/s = 25.6 M points/s (ratio >= 1 keeps up).

Run: ``.venv/bin/python bench/throughput/run.py [--repeats N] [--profile]``. Prints figures;
asserts nothing about wall time (DESIGN §9).
"""

from __future__ import annotations

import os

# One core, set before numpy is imported (BLAS and OpenMP read these at load time).
for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_name] = "1"

import argparse  # noqa: E402
import cProfile  # noqa: E402
import math  # noqa: E402
import pstats  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402
from dataclasses import replace  # noqa: E402

import numpy as np  # noqa: E402

from app.domain.acquisition import plan_scan  # noqa: E402
from app.domain.metrology.admissibility import scan_gates  # noqa: E402
from app.domain.metrology.drf import build_drf, nominal_frame  # noqa: E402
from app.domain.metrology.flatness import host_domain  # noqa: E402
from app.domain.metrology.measure import measure_region  # noqa: E402
from app.domain.metrology.model import (  # noqa: E402
    AdmissibilityParams,
    HoleGeometry,
    MeasurementTask,
    RegionGeometry,
)
from app.domain.metrology.openings import find_openings  # noqa: E402
from app.domain.metrology.reconstruction import PlaneChart, reconstruct  # noqa: E402
from app.domain.metrology.scan import HeightMap  # noqa: E402
from app.domain.metrology.segmentation import segment_non_host  # noqa: E402
from app.domain.metrology.support import host_footprint  # noqa: E402
from app.domain.metrology.window import evidence_window  # noqa: E402
from app.sim.profiler import (  # noqa: E402
    FaceAsBuilt,
    HoleAsBuilt,
    Placement,
    ProfilerModel,
    simulate_scan,
)

PROFILER_RATE = 3200 * 8000.0
N_U, N_V = 3200, 2000
PITCH_MM = 0.025
OFFSET = 12.0 / math.sqrt(2.0)
CORNERS = ((1, 1), (-1, 1), (-1, -1), (1, -1))
DIAMETERS = (6.012, 5.991, 6.004, 5.996)
ERRORS = ((0.012, -0.020), (0.030, 0.004), (-0.018, 0.015), (0.0, 0.026))
PLACEMENT = Placement(0.3, -0.25, math.radians(0.3), 0.04, math.radians(0.2), math.radians(-0.12))


def region() -> RegionGeometry:
    """The nominal face: four Ø6 through holes on the Ø24 bolt circle."""
    holes = tuple(
        HoleGeometry(f"H{i + 1}", 20.0 + sx * OFFSET, 20.0 + sy * OFFSET, 6.0, None)
        for i, (sx, sy) in enumerate(CORNERS)
    )
    return RegionGeometry("face_A", 40.0, 40.0, holes)


def face() -> FaceAsBuilt:
    """The as-built face (stated deviations from nominal)."""
    holes = tuple(
        HoleAsBuilt(h.feature_id, h.center_u_mm + du, h.center_v_mm + dv, d, None)
        for h, d, (du, dv) in zip(region().holes, DIAMETERS, ERRORS, strict=True)
    )
    return FaceAsBuilt("face_A", 40.0, 40.0, holes, flatness_bow_mm=0.008)


def scan() -> HeightMap:
    """A 2000 × 3200 map: the full 80 mm line, 50 mm of sweep, the face inside it."""
    plan = plan_scan(region(), -0.1, 0.1)
    u0, v0 = -20.0, -5.0
    plan = replace(
        plan,
        patch_u_mm=(u0, u0 + (N_U - 1) * PITCH_MM),
        patch_v_mm=(v0, v0 + (N_V - 1) * PITCH_MM),
    )
    hm = simulate_scan(face(), PLACEMENT, plan, ProfilerModel(), np.random.default_rng(1))
    assert hm.shape == (N_V, N_U), hm.shape
    return hm


def tasks() -> list[MeasurementTask]:
    """4 diameters, 4 true positions and the face flatness."""
    out = [
        MeasurementTask(f"{h.feature_id}-DIA", "diameter", h.feature_id, ("A",))
        for h in region().holes
    ]
    out += [
        MeasurementTask(f"{h.feature_id}-POS", "true_position", h.feature_id)
        for h in region().holes
    ]
    return [*out, MeasurementTask("FLAT", "flatness", None, ("A",))]


def stages(hm: HeightMap, params: AdmissibilityParams) -> dict[str, float]:
    """Seconds per pipeline stage, replaying ``measure_region``'s reconstruction step by step."""
    reg = region()
    times: dict[str, float] = {}

    def timed(name: str, start: float) -> float:
        now = time.perf_counter()
        times[name] = now - start
        return now

    t = time.perf_counter()
    grid = evidence_window(hm, reg, params.evidence_margin_mm)
    footprint = host_footprint(grid, reg, params.placement_margin_mm)
    t = timed("evidence window + host footprint", t)
    plane, pops = reconstruct(
        grid,
        inlier_mm=params.plane_inlier_mm,
        host_band_mm=params.host_band_mm,
        size_u_mm=reg.host_size_u_mm,
        size_v_mm=reg.host_size_v_mm,
        support=footprint,
    )
    t = timed("RANSAC plane + residual + populations", t)
    scan_gates(grid, reg, plane.coefficients, params, footprint)
    t = timed("scan gates", t)
    chart = PlaneChart.of(plane.coefficients)
    drf = build_drf(grid, pops.host, reg, chart, params)
    frame = drf if drf.valid else nominal_frame(chart)
    t = timed("DRF (edges B, C)", t)
    seg = segment_non_host(pops.host, 80)
    t = timed("segmentation (label)", t)
    find_openings(grid, seg, pops.raised, frame, reg, params)
    t = timed("candidates + circle fits", t)
    host_domain(grid, reg, frame, [], params)
    timed("flatness domain", t)
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--profile", action="store_true", help="print cProfile top entries")
    args = parser.parse_args()
    hm, reg, work = scan(), region(), tasks()
    measure_region(hm, reg, work)  # warm-up: imports, caches, page faults
    durations = []
    for _ in range(args.repeats):
        start = time.perf_counter()
        result = measure_region(hm, reg, work)
        durations.append(time.perf_counter() - start)
    points = hm.shape[0] * hm.shape[1]
    best, median = min(durations), statistics.median(durations)
    print(f"map {hm.shape[1]} x {hm.shape[0]} = {points / 1e6:.1f} M points, one core")
    for name, seconds in (("best", best), ("median", median)):
        rate = points / seconds
        print(
            f"{name:>6}: {seconds * 1e3:7.1f} ms  {rate / 1e6:6.1f} M points/s"
            f"  ratio to 25.6 M points/s = {rate / PROFILER_RATE:.2f}"
        )
    admitted = sum(m.admissible for m in result.measurements)
    print(f"records admitted: {admitted}/{len(result.measurements)}")
    truth = {h.feature_id: h for h in face().holes}
    for m in result.measurements:
        if m.characteristic == "diameter" and m.feature_id is not None:
            error = (m.value_mm or math.nan) - truth[m.feature_id].diameter_mm
            print(f"  {m.requirement_id}: {m.value_mm:.4f} mm (error {error * 1e3:+.1f} µm)")
        else:
            print(f"  {m.requirement_id}: {m.value_mm:.4f} mm")
    print("stage breakdown (one pass, ms):")
    params = AdmissibilityParams()
    per_stage = [stages(hm, params) for _ in range(3)]
    fastest = {name: min(s[name] for s in per_stage) for name in per_stage[0]}
    for name, seconds in fastest.items():
        print(f"  {name:<40} {seconds * 1e3:7.1f}")
    rest = best - sum(fastest.values())
    print(f"  {'operators + records (best - stages)':<40} {rest * 1e3:7.1f}")
    if args.profile:
        profiler = cProfile.Profile()
        profiler.enable()
        measure_region(hm, reg, work)
        profiler.disable()
        pstats.Stats(profiler).sort_stats("tottime").print_stats(15)


if __name__ == "__main__":
    main()
