"""Metrology validation benchmark, following the paper's protocol (§Metrological Validation).

Every inspectable face of every benchmark object (specs/cube-l1 and specs/validation-cube with
their specimens), three in-plane presentations relative to the sweep × three repeated scans,
each acquisition measured four ways from the same raw sweeps:

- baseline: one sweep direction, rows on the commanded-speed grid (the paper's acquisition);
- pose-sync: rows placed at the robot's timestamped poses (fixes sweep-speed jitter);
- fusion: forward and reverse sweeps fused (fills the occlusion shadow of deep features);
- sync+fusion: both.

Per operator family it prints signed bias, MAE, P95 |error| and repeatability σ (µm) against
the specimens' as-built values, and writes a PNG like the paper's figure. Then a robustness run
perturbs acquisitions (Z clipping, lateral truncation, wrong host plane, heavy missing returns)
and counts rejections, recoveries by REACQUIRE and admitted errors above a quarter of the
tolerance (the goal is zero).

    .venv/bin/python -m bench.metrology.run [--repeats 3] [--png bench/metrology/metrology.png]
"""

from __future__ import annotations

import argparse
import statistics
import time
import zlib
from collections import defaultdict
from pathlib import Path

import numpy as np

from app.domain.acquisition import plan_scan
from app.domain.episode.measurement import admissibility, register, z_envelope
from app.domain.metrology.measure import measure_region
from app.domain.metrology.scan import HeightMap
from app.sim.cell import DEFAULT_PROFILER
from app.sim.profiler import Placement, ProfilerModel, simulate_scan
from bench.metrology.faces import FAMILY, BenchFace, load_faces, relation_value
from bench.metrology.robustness import robustness_run

MODES = {"baseline": (1, False), "pose-sync": (1, True), "fusion": (2, False),
         "sync+fusion": (2, True)}
FAMILIES = ("opening diameter", "depth / surface offset", "groove footprint",
            "location / coaxiality", "form / orientation")


def placement(rng: np.random.Generator) -> Placement:
    """An as-placed pose within the calibrated capture range."""
    return Placement(du_mm=float(rng.uniform(-0.3, 0.3)), dv_mm=float(rng.uniform(-0.3, 0.3)),
                     yaw_rad=float(np.deg2rad(rng.uniform(-0.3, 0.3))),
                     tilt_u_rad=float(np.deg2rad(rng.uniform(-0.15, 0.15))),
                     tilt_v_rad=float(np.deg2rad(rng.uniform(-0.15, 0.15))))


def sweeps(face: BenchFace, direction: int, seed: int, model: ProfilerModel
           ) -> tuple[HeightMap, HeightMap]:
    """The forward (in `direction`) and reverse sweep of one acquisition."""
    reqs = [t.requirement_id for t in face.tasks]
    lo, hi = z_envelope(face.index, reqs)
    plan = plan_scan(face.nominal, lo, hi)
    rng = np.random.default_rng(seed)
    pose = placement(rng)
    first = simulate_scan(face.built, pose, plan, model, np.random.default_rng([seed, 1]),
                          direction=direction)
    second = simulate_scan(face.built, pose, plan, model, np.random.default_rng([seed, 2]),
                           direction=-direction)
    return first, second


def measure_modes(face: BenchFace, first: HeightMap, second: HeightMap
                  ) -> dict[str, dict[str, float | None]]:
    """Every requirement's admitted value (None if not admitted), per mode."""
    out: dict[str, dict[str, float | None]] = {}
    for mode, (directions, sync) in MODES.items():
        scans = [first, second][:directions]
        result = measure_region(register(scans, pose_sync=sync), face.nominal, face.tasks,
                                admissibility(face.index))
        got = {m.requirement_id: m for m in result.measurements}
        values: dict[str, float | None] = {
            r: (m.value_mm if m.admissible else None) for r, m in got.items()}
        for rid, (kind, a, b) in face.relations.items():
            ma, mb = got.get(a), got.get(b)
            ok = ma is not None and mb is not None and ma.admissible and mb.admissible
            values[rid] = relation_value(kind, ma, mb) if ok else None
        out[mode] = values
    return out


def stats(errors: list[float]) -> tuple[float, float, float]:
    """(signed bias, MAE, P95 |e|) in µm."""
    a = np.abs(errors)
    return float(np.mean(errors)), float(np.mean(a)), float(np.percentile(a, 95))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--png", type=Path, default=Path("bench/metrology/metrology.png"))
    parser.add_argument("--skip-robustness", action="store_true")
    args = parser.parse_args()
    model = DEFAULT_PROFILER
    errors: dict[tuple[str, str], list[float]] = defaultdict(list)
    groups: dict[tuple[str, str], dict[tuple, list[float]]] = defaultdict(lambda: defaultdict(list))
    rejected: dict[tuple[str, str], int] = defaultdict(int)
    deep: dict[str, list[float | None]] = defaultdict(list)   # fusion's target: deep recesses
    t0 = time.perf_counter()
    faces = load_faces()
    n_acq = 0
    for face, k, direction in faces:
        for rep in range(args.repeats):
            seed = zlib.crc32(f"{face.object_id}/{face.region_id}/{k}/{direction}/{rep}".encode())
            first, second = sweeps(face, direction, seed, model)
            n_acq += 1
            for mode, values in measure_modes(face, first, second).items():
                for rid, value in values.items():
                    fam = FAMILY[face.characteristic[rid]]
                    if rid in face.deep:
                        deep[mode].append(None if value is None else
                                          1000.0 * (value - face.reference[rid]))
                    if value is None:
                        rejected[(mode, fam)] += 1
                        continue
                    e = 1000.0 * (value - face.reference[rid])
                    errors[(mode, fam)].append(e)
                    groups[(mode, fam)][(face.object_id, face.region_id, k, direction,
                                         rid)].append(e)
    elapsed = time.perf_counter() - t0
    print(f"metrology validation: {len(faces)} face presentations × {args.repeats} repeats = "
          f"{n_acq} acquisitions (two sweeps each), {elapsed:.0f} s")
    print(f"{'mode':<12} {'family':<24}{'n':>5}{'rej':>5}{'bias µm':>9}{'MAE µm':>8}"
          f"{'P95 µm':>8}{'σ_rep µm':>10}")
    table: dict[tuple[str, str], tuple[float, float, float, float]] = {}
    for mode in MODES:
        for fam in FAMILIES:
            e = errors.get((mode, fam), [])
            if not e:
                continue
            bias, mae, p95 = stats(e)
            sds = [statistics.stdev(g) for g in groups[(mode, fam)].values() if len(g) > 1]
            rep_sd = float(np.sqrt(np.mean(np.square(sds)))) if sds else 0.0
            table[(mode, fam)] = (bias, mae, p95, rep_sd)
            print(f"{mode:<12} {fam:<24}{len(e):>5}{rejected[(mode, fam)]:>5}{bias:>9.2f}"
                  f"{mae:>8.2f}{p95:>8.2f}{rep_sd:>10.2f}")
    print("deep recesses (floor more than half shadowed from one side: what fusion is for)")
    print(f"{'mode':<12}{'measured':>10}{'rejected':>10}{'MAE µm':>8}{'max µm':>8}")
    for mode, errs in deep.items():
        got = [abs(e) for e in errs if e is not None]
        mae = statistics.fmean(got) if got else float("nan")
        print(f"{mode:<12}{len(got):>10}{len(errs) - len(got):>10}{mae:>8.2f}"
              f"{max(got, default=float('nan')):>8.2f}")
    _plot(table, args.png)
    print(f"figure: {args.png}")
    if not args.skip_robustness:
        robustness_run(model)


def _plot(table: dict[tuple[str, str], tuple[float, float, float, float]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fams = [f for f in FAMILIES if ("sync+fusion", f) in table]
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(11, 3.8), sharey=True)
    y = np.arange(len(fams))
    for off, (label, col) in zip((-0.25, 0.0, 0.25), (("bias", 0), ("MAE", 1), ("P95", 2)),
                                 strict=True):
        ax_a.barh(y + off, [table[("sync+fusion", f)][col] for f in fams], height=0.24,
                  label=label)
    base = [table.get(("baseline", f), (0, 0, 0, 0))[1] for f in fams]
    ax_a.plot(base, y, "k|", markersize=14, label="MAE, baseline")
    ax_a.axvline(0.0, color="k", linestyle="--", linewidth=0.8)
    ax_a.set_yticks(y, fams)
    ax_a.set_xlabel("error vs as-built (µm)")
    ax_a.set_title("(a) bias, MAE, P95 — pose-sync + fusion")
    ax_a.legend(fontsize=8)
    for off, mode in zip((-0.2, 0.2), ("baseline", "sync+fusion"), strict=True):
        ax_b.barh(y + off, [table.get((mode, f), (0, 0, 0, 0))[3] for f in fams], height=0.38,
                  label=mode)
    ax_b.set_xlabel("repeatability σ (µm)")
    ax_b.set_title("(b) scan-to-scan repeatability")
    ax_b.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    main()
