"""Accuracy and speed of the measurement expert against the simulated profiler.

Each run draws an as-built bolt-pattern face (4 × Ø6 through holes on a Ø24 bolt circle, a
Ø8 × 6 blind bore, a saddle bow) and an as-placed pose from a seeded generator, simulates a
25 µm scan of the 44 × 44 mm patch (1 µm Z noise, 0.2 % dropouts, triangulation shadows) and
compares ``measure_region`` with the as-built truth. Prints per-characteristic error statistics
in µm and the mean ``measure_region`` wall time.

Usage: ``.venv/bin/python bench/metrology_accuracy.py [--runs N] [--seed S]``
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from dataclasses import dataclass, field

import numpy as np

from app.domain.acquisition import plan_scan
from app.domain.metrology.measure import measure_region
from app.domain.metrology.model import (
    AdmissibilityParams,
    HoleGeometry,
    MeasurementTask,
    RegionGeometry,
)
from app.sim.profiler import FaceAsBuilt, HoleAsBuilt, Placement, ProfilerModel, simulate_scan

FACE_MM = 40.0
BOLT_CIRCLE_RADIUS_MM = 12.0


def nominal_region() -> RegionGeometry:
    """The bolt-pattern face as specified."""
    offset = BOLT_CIRCLE_RADIUS_MM / math.sqrt(2.0)
    holes = [
        HoleGeometry(f"H{i + 1}", 20.0 + sx * offset, 20.0 + sy * offset, 6.0, None)
        for i, (sx, sy) in enumerate([(1, 1), (-1, 1), (-1, -1), (1, -1)])
    ]
    holes.append(HoleGeometry("BORE", 20.0, 20.0, 8.0, 6.0))
    return RegionGeometry("face_A", FACE_MM, FACE_MM, tuple(holes))


def draw_face(region: RegionGeometry, rng: np.random.Generator) -> FaceAsBuilt:
    """As-built face: ±10 µm sizes, ±20 µm positions, ±10 µm depth, bow up to 15 µm."""
    holes = []
    for hole in region.holes:
        holes.append(
            HoleAsBuilt(
                hole.feature_id,
                hole.center_u_mm + float(rng.normal(0.0, 0.02)),
                hole.center_v_mm + float(rng.normal(0.0, 0.02)),
                hole.diameter_mm + float(rng.normal(0.0, 0.01)),
                None if hole.depth_mm is None else hole.depth_mm + float(rng.normal(0.0, 0.01)),
            )
        )
    bow = float(rng.uniform(0.0, 0.015))
    return FaceAsBuilt(region.region_id, FACE_MM, FACE_MM, tuple(holes), flatness_bow_mm=bow)


def draw_placement(rng: np.random.Generator) -> Placement:
    """As-placed pose: ±0.4 mm offsets, ±0.4° yaw, ±0.25° tilts, ±0.1 mm height."""
    return Placement(
        du_mm=float(rng.uniform(-0.4, 0.4)),
        dv_mm=float(rng.uniform(-0.4, 0.4)),
        yaw_rad=math.radians(float(rng.uniform(-0.4, 0.4))),
        z_offset_mm=float(rng.uniform(-0.1, 0.1)),
        tilt_u_rad=math.radians(float(rng.uniform(-0.25, 0.25))),
        tilt_v_rad=math.radians(float(rng.uniform(-0.25, 0.25))),
    )


def reference_flatness(face: FaceAsBuilt, region: RegionGeometry, p: AdmissibilityParams) -> float:
    """Peak-to-valley of the as-built bow over the flatness domain (no noise), mm."""
    grid = np.arange(p.edge_band_mm, FACE_MM - p.edge_band_mm + 1e-9, 0.05)
    a, b = np.meshgrid(grid, grid)
    keep = np.ones(a.shape, dtype=bool)
    for hole in region.holes:
        reach = hole.radius_mm + p.feature_margin_mm
        keep &= np.hypot(a - hole.center_u_mm, b - hole.center_v_mm) > reach
    bow = face.bow_mm(a[keep], b[keep])
    return float(bow.max() - bow.min())


def tasks(region: RegionGeometry) -> tuple[MeasurementTask, ...]:
    """Diameter and position of every hole, the bore depth, the face flatness."""
    out = []
    for hole in region.holes:
        out.append(MeasurementTask(f"{hole.feature_id}-DIA", "diameter", hole.feature_id))
        out.append(MeasurementTask(f"{hole.feature_id}-POS", "true_position", hole.feature_id))
    out.append(MeasurementTask("BORE-DEPTH", "depth", "BORE"))
    out.append(MeasurementTask("FLAT", "flatness", None, ("A",)))
    return tuple(out)


@dataclass
class Tally:
    """Errors (µm) of one characteristic and how many records were inadmissible."""

    errors: list[float] = field(default_factory=list)
    rejected: int = 0


def run(runs: int, seed: int) -> None:
    """Measure ``runs`` seeded scans and print the statistics."""
    region = nominal_region()
    params = AdmissibilityParams()
    plan = plan_scan(region, -6.1, 0.1)
    names = ("diameter", "depth", "true_position", "flatness", "true_position|yaw|>=0.1deg")
    tally = {name: Tally() for name in names}
    timings = []
    for index in range(runs):
        rng = np.random.default_rng([seed, index])
        face = draw_face(region, rng)
        placement = draw_placement(rng)
        scan = simulate_scan(face, placement, plan, ProfilerModel(), rng)
        start = time.perf_counter()
        result = measure_region(scan, region, tasks(region), params)
        timings.append(time.perf_counter() - start)
        truth = {h.feature_id: h for h in face.holes}
        for m in result.measurements:
            entry = tally[m.characteristic]
            if not m.admissible or m.value_mm is None:
                entry.rejected += 1
                continue
            if m.characteristic == "flatness":
                expected = reference_flatness(face, region, params)
            else:
                built = truth[m.feature_id or ""]
                basic = region.hole(m.feature_id or "")
                assert basic is not None
                if m.characteristic == "diameter":
                    expected = built.diameter_mm
                elif m.characteristic == "depth":
                    expected = float(built.depth_mm or 0.0)
                else:
                    expected = 2.0 * math.hypot(
                        built.center_u_mm - basic.center_u_mm, built.center_v_mm - basic.center_v_mm
                    )
            entry.errors.append(1000.0 * (m.value_mm - expected))
            if m.characteristic == "true_position" and abs(placement.yaw_rad) >= math.radians(0.1):
                tally[names[-1]].errors.append(entry.errors[-1])
    print(f"metrology accuracy: {runs} seeded scans, {scan.shape[1]} x {scan.shape[0]} px at 25 µm")
    header = ("characteristic", "n", "rejected", "mean µm", "std µm", "max|e| µm")
    print(
        f"{header[0]:<28}{header[1]:>5}{header[2]:>10}{header[3]:>10}{header[4]:>9}{header[5]:>11}"
    )
    for name, entry in tally.items():
        e = entry.errors
        mean = statistics.fmean(e) if e else math.nan
        std = statistics.stdev(e) if len(e) > 1 else math.nan
        worst = max((abs(x) for x in e), default=math.nan)
        print(f"{name:<28}{len(e):>5}{entry.rejected:>10}{mean:>10.2f}{std:>9.2f}{worst:>11.2f}")
    print(f"measure_region: mean {statistics.fmean(timings):.3f} s, max {max(timings):.3f} s")
    print("flatness error is against the noise-free bow peak-to-valley over the same domain")
    print("true position near zero yaw is limited by datum-edge quantisation (see drf.py)")


def main() -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument("--seed", type=int, default=2024)
    args = parser.parse_args()
    run(args.runs, args.seed)


if __name__ == "__main__":
    main()
