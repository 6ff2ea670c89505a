"""Per-requirement records: operator (eqs. 18–19 and the operator list) plus predicate ``A_r``.

Each builder reads the shared :class:`~app.domain.metrology.scene.Scene`, the associated
feature (eq. 17) and, for counterbores and grooves, their evaluated geometry; it never sees a
tolerance. Every located feature record carries its fitted DRF centre as ``center_u_mm`` /
``center_v_mm`` in its details (spacing between admitted centres is computed from them).
"""

from __future__ import annotations

import numpy as np

from app.domain.metrology import failures as F
from app.domain.metrology.admissibility import (
    depth_failures,
    groove_failures,
    host_ring_failures,
    nested_failures,
    opening_failures,
)
from app.domain.metrology.counterbore import CounterboreEvaluation
from app.domain.metrology.defect import evaluate_defect
from app.domain.metrology.flatness import HostDomain, evaluate_flatness
from app.domain.metrology.groove import GrooveEvaluation
from app.domain.metrology.model import (
    CounterboreGeometry,
    HoleGeometry,
    Measurement,
    MeasurementTask,
    StepGeometry,
)
from app.domain.metrology.openings import LocatedFeature
from app.domain.metrology.operators import (
    DepthResult,
    coaxiality,
    recess_depth,
    true_position,
)
from app.domain.metrology.scan import ReturnCode
from app.domain.metrology.scene import Details, Scene, record
from app.domain.metrology.step import evaluate_step
from app.domain.metrology.support import Keepout, ring_fraction


def opening_details(located: LocatedFeature) -> dict[str, float | int | None]:
    """Association distance and, when fitted, the opening circle of a located feature."""
    details: dict[str, float | int | None] = {"association_distance_mm": located.distance_mm}
    opening = located.opening
    if opening is not None and opening.fit is not None:
        circle = opening.fit.circle
        details.update(
            center_u_mm=circle.center_u_mm,
            center_v_mm=circle.center_v_mm,
            radius_mm=circle.radius_mm,
            fit_rms_mm=circle.rms_mm,
            inlier_fraction=circle.inlier_fraction,
            arc_coverage=opening.fit.arc_coverage,
            max_gap_deg=opening.fit.max_gap_deg,
            n_contour=opening.fit.n_points,
        )
    return details


def _host_ring(scene: Scene, cu: float, cv: float, radius: float) -> float:
    wall, ring = scene.params.wall_band_mm, scene.params.host_ring_mm
    return ring_fraction(
        scene.grid,
        scene.frame,
        scene.populations.host,
        Keepout(cu, cv, radius + wall + ring, 0.0),
        Keepout(cu, cv, radius + wall, 0.0),
    )


def _floor(
    scene: Scene, located: LocatedFeature, hole: HoleGeometry
) -> tuple[DepthResult | None, float, int]:
    """Floor core of a blind hole: eq. 19 depth, BELOW_RANGE fraction and core size."""
    grid, p = scene.grid, scene.params
    fit = located.opening.fit if located.opening is not None else None
    cu, cv, r = hole.center_u_mm, hole.center_v_mm, hole.radius_mm
    if fit is not None:
        cu, cv, r = fit.circle.center_u_mm, fit.circle.center_v_mm, fit.circle.radius_mm
    core = r - p.wall_band_mm
    if core <= 0.0 or scene.coefficients is None:
        return None, 0.0, 0
    su, sv = scene.frame.from_drf(np.asarray(cu), np.asarray(cv))
    u, v = grid.u_coords(), grid.v_coords()
    slack = 2.0 * max(grid.meta.pitch_u_mm, grid.meta.pitch_v_mm)
    cols = np.flatnonzero(np.abs(u - su) <= core + slack)
    rows = np.flatnonzero(np.abs(v - sv) <= core + slack)
    if len(cols) == 0 or len(rows) == 0:
        return None, 0.0, 0
    window = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
    du, dv = scene.frame.to_drf(u[window[1]][None, :], v[window[0]][:, None])
    inside = np.hypot(du - cu, dv - cv) < core
    n_core = int(inside.sum())
    if n_core == 0:
        return None, 0.0, 0
    below = float(np.mean(grid.code[window][inside] == ReturnCode.BELOW_RANGE))
    floor = inside & scene.populations.recessed[window]
    if not floor.any():
        return None, below, n_core
    separation = -scene.populations.residual[window][floor] * scene.coefficients.normal_w
    return recess_depth(separation), below, n_core


def hole_record(
    task: MeasurementTask, scene: Scene, located: LocatedFeature, hole: HoleGeometry
) -> Measurement:
    """Diameter (eq. 18), depth (eq. 19) or projected true position of a hole."""
    details = opening_details(located)
    failures = set(located.failures)
    fit = located.opening.fit if located.opening is not None else None
    if task.characteristic == "depth":
        if hole.depth_mm is None:
            return record(task, scene, None, failures | {F.NO_FLOOR}, details)
        result, below, n_core = _floor(scene, located, hole)
        failures |= depth_failures(result, below, scene.params)
        ring = (
            _host_ring(scene, fit.circle.center_u_mm, fit.circle.center_v_mm, fit.circle.radius_mm)
            if fit is not None
            else _host_ring(scene, hole.center_u_mm, hole.center_v_mm, hole.radius_mm)
        )
        failures |= host_ring_failures(ring, scene.params)
        details.update(floor_below_fraction=below, n_floor_core=n_core, host_ring_fraction=ring)
        if result is not None:
            details.update(n_floor=result.n_samples, floor_mad_mm=result.mad_mm)
        return record(task, scene, result.depth_mm if result else None, failures, details)
    if located.opening is not None:
        failures |= opening_failures(fit, scene.params)
    if fit is None:
        return record(task, scene, None, failures, details)
    circle = fit.circle
    if task.characteristic == "diameter":
        return record(task, scene, circle.diameter_mm, failures, details)
    value = true_position(
        circle.center_u_mm, circle.center_v_mm, hole.center_u_mm, hole.center_v_mm
    )
    return record(task, scene, value, failures, details)


def counterbore_record(
    task: MeasurementTask,
    scene: Scene,
    located: LocatedFeature,
    geometry: CounterboreGeometry,
    evaluation: CounterboreEvaluation | None,
) -> Measurement:
    """Outer/inner diameter, seat/inner depth, coaxiality or true position of a counterbore."""
    details = opening_details(located)
    failures = set(located.failures)
    if evaluation is None:
        return record(task, scene, None, failures, details)
    outer, inner = evaluation.outer, evaluation.inner
    details.update(evaluation.details)
    details.update(
        seat_below_fraction=evaluation.seat.below_fraction,
        host_ring_fraction=evaluation.host_ring_fraction,
    )
    if inner is not None:
        details.update(
            inner_center_u_mm=inner.circle.center_u_mm,
            inner_center_v_mm=inner.circle.center_v_mm,
            inner_radius_mm=inner.circle.radius_mm,
            inner_fit_rms_mm=inner.circle.rms_mm,
            inner_arc_coverage=inner.arc_coverage,
            inner_max_gap_deg=inner.max_gap_deg,
        )
    kind = task.characteristic
    value: float | None = None
    if kind in ("outer_diameter", "true_position"):
        failures |= opening_failures(outer, scene.params)
        if outer is not None:
            c = outer.circle
            value = (
                c.diameter_mm
                if kind == "outer_diameter"
                else true_position(
                    c.center_u_mm, c.center_v_mm, geometry.center_u_mm, geometry.center_v_mm
                )
            )
    elif kind == "inner_diameter":
        if not evaluation.ordered:
            failures.add(F.COUNTERBORE_LEVELS)
        failures |= opening_failures(inner, scene.params)
        value = inner.circle.diameter_mm if inner is not None else None
    elif kind == "coaxiality":
        failures |= nested_failures(
            outer, inner, evaluation.ordered, evaluation.nested, scene.params
        )
        if outer is not None and inner is not None:
            value = coaxiality(
                outer.circle.center_u_mm,
                outer.circle.center_v_mm,
                inner.circle.center_u_mm,
                inner.circle.center_v_mm,
            )
    else:
        failures |= host_ring_failures(evaluation.host_ring_fraction, scene.params)
        level = evaluation.seat if kind == "seat_depth" else evaluation.inner_floor
        if level is None:
            return record(task, scene, None, failures | {F.NO_FLOOR}, details)
        if kind == "inner_depth" and not evaluation.ordered:
            failures.add(F.COUNTERBORE_LEVELS)
        failures |= level.failures
        details.update(level_below_fraction=level.below_fraction, n_level_core=level.n_core)
        if level.depth is not None:
            value = level.depth.depth_mm
            details.update(n_level=level.depth.n_samples, level_mad_mm=level.depth.mad_mm)
    return record(task, scene, value, failures, details)


def groove_record(
    task: MeasurementTask,
    scene: Scene,
    located: LocatedFeature,
    evaluation: GrooveEvaluation | None,
) -> Measurement:
    """Length, width (quantile extents), depth (eq. 19) or floor parallelism of a groove."""
    details: dict[str, float | int | None] = {"association_distance_mm": located.distance_mm}
    failures = set(located.failures)
    if evaluation is None:
        return record(task, scene, None, failures, details)
    details.update(evaluation.details)
    details.update(
        center_u_mm=evaluation.center_u_mm,
        center_v_mm=evaluation.center_v_mm,
        angle_deg=evaluation.angle_deg,
        length_mm=evaluation.length_mm,
        width_mm=evaluation.width_mm,
    )
    kind = task.characteristic
    failures |= groove_failures(
        evaluation.floor_failures,
        evaluation.extent_fraction,
        kind == "parallelism",
        scene.params,
    )
    value: float | None
    if kind == "groove_length":
        value = evaluation.length_mm
    elif kind == "groove_width":
        value = evaluation.width_mm
    elif kind == "groove_depth":
        failures |= host_ring_failures(evaluation.host_ring_fraction, scene.params)
        value = evaluation.depth.depth_mm if evaluation.depth is not None else None
    else:
        value = evaluation.parallelism_mm
    return record(task, scene, value, failures, details)


def step_record(task: MeasurementTask, scene: Scene, step: StepGeometry) -> Measurement:
    """Step height between the host region and the lower tread of ``step``."""
    if scene.coefficients is None:
        return record(task, scene, None, set(), {})
    result = evaluate_step(
        scene.grid,
        scene.region,
        step,
        scene.frame,
        scene.populations,
        scene.coefficients,
        scene.params,
    )
    # Without a valid DRF the supports are only guessed: their coverage proves nothing.
    own = result.failures if scene.drf.valid else frozenset()
    return record(task, scene, result.value_mm, own, result.details)


def region_record(task: MeasurementTask, scene: Scene, domain: HostDomain) -> Measurement:
    """Flatness or recessed-defect depth over the host domain."""
    details: Details
    if task.characteristic == "flatness":
        flat = evaluate_flatness(scene.grid, scene.frame, scene.populations, domain, scene.params)
        value, own, details = flat.value_mm, flat.failures, flat.details
    elif scene.coefficients is None:
        value, own, details = None, frozenset(), {}
    else:
        dent = evaluate_defect(
            scene.grid, scene.frame, scene.populations, scene.coefficients, domain, scene.params
        )
        value, own, details = dent.value_mm, dent.failures, dent.details
    # Without a valid DRF the domain is only guessed: its coverage proves nothing either way.
    return record(task, scene, value, own if scene.drf.valid else frozenset(), details)
