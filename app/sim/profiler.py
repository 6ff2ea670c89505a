"""Simulated line laser profiler (Keyence LJ-X8200-like) scanning one face of a part.

Geometry: the as-built face lives in its part frame (a, b, c) — the rectangle
``[0, size_u] x [0, size_v]``, or the disc inscribed in it for a circular face (a cylinder's
end) — at c = 0, c along the outward normal, features recessed along -c.
The part is placed with a deviation from nominal (:class:`Placement`): the part frame is rotated
by ``R = Rz(yaw) Ry(-tilt_u) Rx(tilt_v)`` about the face centre and translated by
``(du, dv, z_offset)``, so ``z_offset`` is the host height at the face centre and ``tilt_u`` /
``tilt_v`` make the host rise along +u / +v (the residual tilt).

Each sample is a vertical laser ray at scan-frame ``(u, v)``, intersected exactly with the tilted
host plane, feature floors and the table (a ray is on the face when its host-plane point is
inside the face outline). A ray belongs to a feature iff its intersection with
the host plane lies inside the feature's as-built outline; it then descends through the feature's
nested outlines (a counterbore's seat, then its inner bore) and returns the floor it meets, or
nothing if it meets a wall first (possible only with tilt) or the floor point is shadowed. Steps
are half-planes open at the face edge; dents are spherical caps in the host (see
:class:`DentAsBuilt`). Features other than steps lie on the upper host; a through bore returns the
table. The host carries a saddle bow ``(pv / 2) (x^2 - y^2)`` over the face (x, y in [-1, 1]);
floors are flat (a groove's optionally tilted) at their depth below the un-bowed host plane.

Sensor: a profile has ``points_per_profile`` points at ``pitch_u_mm`` (3200 x 25 µm = 80 mm). The
head is centred over the patch and snapped laterally so that profile point ``(3200 - Nu) // 2``
lies on the patch origin; the columns outside the patch are cropped and never computed. The laser
is vertical and the camera leads the laser line, looking back along ``(0, d sin θ, cos θ)`` for
sweep direction ``d`` (the head turns 180° about the laser axis for a reverse sweep, its profile
X re-ordered to +u): inside a recess the floor within ``depth tan θ`` of the leading wall is
shadowed (NO_RETURN), so reversing the sweep moves the shadow to the opposite wall. Heights
outside the plan's Z window become BELOW_RANGE / ABOVE_RANGE (clipping). :func:`render_rays` is
this ray model alone (no noise, dropouts or clipping) for any rows, one profile or many, so the
LJ-X fake's scene server renders each triggered profile with the same physics.

Sweep: profiles trigger at ``f_s`` from the end of the lead-in; the commanded position is
uniform, ``v_s = f_s p_v`` (eq. 15), and the map's rows sit on that commanded grid. The robot's
real position adds a bounded tracking error: ``_JITTER_MODES`` sinusoids of random frequency in
``_JITTER_BAND_HZ`` and phase whose speed deviation has rms ``sweep_jitter * v_s``, plus
per-profile vibration of rms ``_VIBRATION * sweep_jitter * p_v`` too fast for the controller to
log. Rows are rendered at their true v. The map records ``row_time_s`` and the controller's pose
log (``pose_rate_hz``, ``encoder_noise_mm`` rms), from t = 0 at the start of the lead-in to the end
of the lead-out. Rows are stored in increasing v for both directions (``row_time_s`` then
decreases for a reverse sweep). Every random draw comes from the given generator, in a fixed
order: sweep jitter (only if ``sweep_jitter > 0``), dropouts, Z noise, encoder noise — so with
no jitter the heights and codes do not depend on the pose log.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.domain.acquisition import AcquisitionPlan
from app.domain.metrology.scan import HeightMap, ReturnCode, ScanMeta
from app.sim.asbuilt import (
    Cavity,
    CounterboreAsBuilt,
    DentAsBuilt,
    FaceAsBuilt,
    GrooveAsBuilt,
    HoleAsBuilt,
    Level,
    Placement,
    StepAsBuilt,
    cavities,
)

__all__ = [
    "CounterboreAsBuilt",
    "DentAsBuilt",
    "FaceAsBuilt",
    "GrooveAsBuilt",
    "HoleAsBuilt",
    "Placement",
    "ProfilerModel",
    "StepAsBuilt",
    "render_rays",
    "simulate_scan",
]

_JITTER_MODES = 4
_JITTER_BAND_HZ = (2.0, 12.0)
_VIBRATION = 0.1
_MAX_SWEEP_JITTER = 0.3


@dataclass(frozen=True)
class ProfilerModel:
    """Profiler physics: sampling, noise, dropouts, occlusion angle, sweep jitter, pose log.

    Dropouts occur at ``missing_rate + low_signal_rate / 2**exposure_step``: the second term
    models a dark or specular surface that a longer exposure recovers. ``sweep_jitter`` is the
    rms relative speed deviation of the sweep (dimensionless, at most 0.3).
    """

    points_per_profile: int = 3200
    pitch_u_mm: float = 0.025
    z_noise_mm: float = 0.001
    missing_rate: float = 0.002
    triangulation_angle_rad: float = 0.35
    sweep_jitter: float = 0.0
    low_signal_rate: float = 0.0
    pose_rate_hz: float = 250.0
    encoder_noise_mm: float = 0.005


class _Pose:
    """Placement as an affine map between scan rays and part-frame coordinates."""

    def __init__(self, face: FaceAsBuilt, placement: Placement) -> None:
        self.rotation = placement.rotation()
        self.center = np.array([0.5 * face.size_u_mm, 0.5 * face.size_v_mm])
        self.shift = np.array([placement.du_mm, placement.dv_mm])
        self.z_offset = placement.z_offset_mm

    def hit(
        self, u: np.ndarray, v: np.ndarray, level: Level | float | np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vertical ray at scan (u, v) meets a part plane (c = ``level``, or a floor): w, a, b."""
        ga, gb, rhs = 0.0, 0.0, level
        if isinstance(level, Level):
            ga, gb = level.gradient
            rhs = level.floor_c + ga * (self.center[0] - level.pivot[0])
            rhs += gb * (self.center[1] - level.pivot[1])
        du = u - self.center[0] - self.shift[0]
        dv = v - self.center[1] - self.shift[1]
        r = self.rotation
        m = r[:, 2] - ga * r[:, 0] - gb * r[:, 1]
        dz = (rhs - m[0] * du - m[1] * dv) / m[2]
        a = r[0, 0] * du + r[1, 0] * dv + r[2, 0] * dz + self.center[0]
        b = r[0, 1] * du + r[1, 1] * dv + r[2, 1] * dz + self.center[1]
        return self.z_offset + dz, a, b

    def to_scan(self, a: float, b: float) -> tuple[float, float]:
        """Scan-frame (u, v) of the part-frame host point (a, b, 0)."""
        x = self.rotation @ np.array([a - self.center[0], b - self.center[1], 0.0])
        return (
            float(x[0] + self.center[0] + self.shift[0]),
            float(x[1] + self.center[1] + self.shift[1]),
        )


class _Scene:
    """Rays of one scan: true sample positions, part-frame host footprint, heights, returns."""

    def __init__(
        self,
        face: FaceAsBuilt,
        placement: Placement,
        u: np.ndarray,
        v: np.ndarray,
        model: ProfilerModel,
        direction: int,
    ) -> None:
        self.face, self.pose, self.u, self.v = face, _Pose(face, placement), u, v
        self.table = placement.z_offset_mm - face.part_height_mm
        w, a, b = self.pose.hit(u[None, :], v[:, None], 0.0)
        on_face = face.on_face(a, b)
        if face.flatness_bow_mm != 0.0:
            w = w + face.bow_mm(a, b)
        self.w = np.where(on_face, w, self.table)
        self.returns = np.ones(self.w.shape, dtype=bool)
        self.a, self.b = np.where(on_face, a, -1e9), b
        theta = self.theta = model.triangulation_angle_rad
        camera = np.array([0.0, direction * np.sin(theta), np.cos(theta)])
        self.sight = self.pose.rotation.T @ camera
        # rows may come in any order (a reverse sweep's) or alone (one profile)
        spacing = float(np.max(np.abs(np.diff(v)))) if len(v) > 1 else 0.0
        self.slack = 2.0 * max(model.pitch_u_mm, spacing)

    def window(self, center: tuple[float, float] | None, reach: float) -> tuple[slice, slice]:
        if center is None:
            return slice(None), slice(None)
        cu, cv = self.pose.to_scan(*center)
        cols = np.flatnonzero(np.abs(self.u - cu) <= reach + self.slack)
        rows = np.flatnonzero(np.abs(self.v - cv) <= reach + self.slack)
        if len(cols) == 0 or len(rows) == 0:
            return slice(0, 0), slice(0, 0)
        return slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1)

    def dent(self, dent: DentAsBuilt) -> None:
        """Lower the host over a dent: the cap depth at the ray's footprint, refined once."""
        r, d = dent.radius_mm, dent.depth_mm
        if 2.0 * r * d / (r * r - d * d) * math.tan(self.theta) >= 1.0:
            raise ValueError("dent too steep: its rim would shadow, which is not modelled")
        rs, cs = self.window((dent.center_u_mm, dent.center_v_mm), dent.radius_mm)
        a, b = self.a[rs, cs], self.b[rs, cs]
        first = dent.depth_at(a, b)
        rows, cols = np.nonzero(first > 0.0)
        uu, vv = self.u[cs][cols], self.v[rs][rows]
        _, a1, b1 = self.pose.hit(uu, vv, -first[rows, cols])
        w, _, _ = self.pose.hit(uu, vv, -dent.depth_at(a1, b1))
        self.w[rs, cs][rows, cols] = w + self.face.bow_mm(a[rows, cols], b[rows, cols])

    def cavity(self, cavity: Cavity) -> None:
        """Overwrite the rays of a cavity: the floor they meet, or no return (wall, shadow)."""
        rs, cs = self.window(cavity.center, cavity.reach)
        levels = cavity.levels
        rows, cols = np.nonzero(levels[0].outline.inside(self.a[rs, cs], self.b[rs, cs]))
        rows, cols = rows + (rs.start or 0), cols + (cs.start or 0)
        for k, level in enumerate(levels):
            w, fa, fb = self.pose.hit(self.u[cols], self.v[rows], level)
            deeper = np.zeros(len(rows), dtype=bool)
            if k + 1 < len(levels):
                deeper = levels[k + 1].outline.inside(fa, fb)
            stop = ~deeper
            fa, fb = fa[stop], fb[stop]
            seen = level.outline.inside(fa, fb) & self._visible(levels[: k + 1], fa, fb)
            self.w[rows[stop], cols[stop]] = self.table if level.through else w[stop]
            self.returns[rows[stop], cols[stop]] = seen
            rows, cols = rows[deeper], cols[deeper]

    def _visible(self, levels: tuple[Level, ...], fa: np.ndarray, fb: np.ndarray) -> np.ndarray:
        """The camera's line of sight from the floor leaves through every level's outline."""
        floor = levels[-1].c_at(fa, fb)
        seen = np.ones(len(fa), dtype=bool)
        for j in range(len(levels) - 1, -1, -1):
            top = 0.0 if j == 0 else levels[j - 1].floor_c
            travel = (top - floor) / self.sight[2]
            seen &= levels[j].outline.inside(
                fa + travel * self.sight[0], fb + travel * self.sight[1]
            )
        return seen


def render_rays(
    face: FaceAsBuilt,
    placement: Placement,
    u: np.ndarray,
    v: np.ndarray,
    model: ProfilerModel,
    direction: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Noise-free rays at scan ``u`` ``(P,)`` x ``v`` ``(N,)`` (mm; rows in any order, N >= 1).

    Returns ``w`` ``(N, P)``, the region-frame height each ray meets (host, dent, floor or
    table, mm), and ``returns`` ``(N, P)`` bool, False where a wall or the camera's shadow for
    sweep ``direction`` (+1 / -1) hides it. No dropouts, noise or window clipping.
    """
    scene = _Scene(face, placement, u, v, model, direction)
    for dent in face.dents:
        scene.dent(dent)
    for cavity in cavities(face):
        scene.cavity(cavity)
    return scene.w, scene.returns


@dataclass(frozen=True)
class _Sweep:
    """Commanded and true sweep-axis motion; times in s from the start of the lead-in."""

    direction: int
    speed: float
    first_v: float
    first_t: float
    end_t: float
    amplitude: np.ndarray
    frequency: np.ndarray
    phase: np.ndarray

    def error(self, t: np.ndarray) -> np.ndarray:
        """Tracking error true - commanded v at times ``t`` (mm)."""
        arg = 2.0 * np.pi * self.frequency * t[:, None] + self.phase
        return np.sum(self.amplitude * np.sin(arg), axis=1)

    def commanded(self, t: np.ndarray) -> np.ndarray:
        """Commanded v at times ``t`` (mm)."""
        return self.first_v + self.direction * self.speed * (t - self.first_t)


def _draw_sweep(
    plan: AcquisitionPlan,
    model: ProfilerModel,
    nv: int,
    direction: int,
    v_first: float,
    rng: np.random.Generator,
) -> _Sweep:
    modes = _JITTER_MODES if model.sweep_jitter > 0.0 else 0
    frequency = rng.uniform(*_JITTER_BAND_HZ, modes) if modes else np.zeros(0)
    phase = rng.uniform(0.0, 2.0 * np.pi, modes) if modes else np.zeros(0)
    amplitude = (
        model.sweep_jitter
        * plan.v_s_mm_s
        * math.sqrt(2.0 / max(modes, 1))
        / (2.0 * np.pi * np.maximum(frequency, 1.0))
    )
    lead_s = plan.lead_mm / plan.v_s_mm_s
    end = lead_s + (nv - 1) / plan.f_s_hz + lead_s
    return _Sweep(direction, plan.v_s_mm_s, v_first, lead_s, end, amplitude, frequency, phase)


def _check(plan: AcquisitionPlan, model: ProfilerModel, direction: int) -> None:
    if plan.pitch_u_mm != model.pitch_u_mm:
        raise ValueError(
            f"plan pitch {plan.pitch_u_mm} mm differs from profiler {model.pitch_u_mm}"
        )
    if direction not in (1, -1):
        raise ValueError(f"sweep direction must be +1 or -1, got {direction}")
    if not 0.0 <= model.sweep_jitter <= _MAX_SWEEP_JITTER:
        raise ValueError(f"sweep_jitter must lie in [0, {_MAX_SWEEP_JITTER}]")
    if plan.f_s_hz > plan.window.f_max_hz * (1.0 + 1e-9):
        raise ValueError(f"f_s {plan.f_s_hz} Hz exceeds f_max {plan.window.f_max_hz} Hz")
    if abs(plan.v_s_mm_s - plan.f_s_hz * plan.pitch_v_mm) > 1e-6 * plan.v_s_mm_s:
        raise ValueError("plan breaks eq. 15: v_s must equal f_s * pitch_v")


def simulate_scan(
    face: FaceAsBuilt,
    placement: Placement,
    plan: AcquisitionPlan,
    model: ProfilerModel,
    rng: np.random.Generator,
    *,
    calibration_id: str = "sim-cal-1",
    patch_shrink_mm: float = 0.0,
    direction: int = 1,
) -> HeightMap:
    """Scan ``face`` as placed along ``plan``, sweeping toward +v (``direction=1``) or -v.

    Deterministic given the state of ``rng``. ``patch_shrink_mm`` cuts the scanned patch short
    at its far u and v ends (a mis-localised window or a sweep stopped early), as the metrology
    must then detect truncation. The map carries ``row_time_s`` and the pose log, not
    ``v_axis_mm``: reconstructing true row positions is the metrology's job.
    """
    _check(plan, model, direction)
    u0, u1 = plan.patch_u_mm[0], plan.patch_u_mm[1] - patch_shrink_mm
    v0, v1 = plan.patch_v_mm[0], plan.patch_v_mm[1] - patch_shrink_mm
    if u1 - u0 > model.points_per_profile * model.pitch_u_mm:
        raise ValueError("patch wider than the profile field of view")
    nu = int(np.floor((u1 - u0) / plan.pitch_u_mm + 1e-9)) + 1
    nv = int(np.floor((v1 - v0) / plan.pitch_v_mm + 1e-9)) + 1
    if nu < 2 or nv < 2:
        raise ValueError("patch too small to scan")
    u = u0 + plan.pitch_u_mm * np.arange(nu)
    v = v0 + plan.pitch_v_mm * np.arange(nv)
    sweep = _draw_sweep(plan, model, nv, direction, float(v[0] if direction > 0 else v[-1]), rng)
    order = np.arange(nv) if direction > 0 else np.arange(nv)[::-1]
    row_time = sweep.first_t + order / plan.f_s_hz
    if model.sweep_jitter > 0.0:
        vibration = _VIBRATION * model.sweep_jitter * plan.pitch_v_mm
        v = v + sweep.error(row_time) + vibration * rng.standard_normal(nv)

    w, returns = render_rays(face, placement, u, v, model, direction)

    dropout = model.missing_rate + model.low_signal_rate / 2.0**plan.exposure_step
    returns &= rng.random(w.shape) >= dropout
    w = w + model.z_noise_mm * rng.standard_normal(w.shape)
    pose_time = np.arange(int(np.floor(sweep.end_t * model.pose_rate_hz)) + 2) / model.pose_rate_hz
    pose_v = sweep.commanded(pose_time) + sweep.error(pose_time)
    pose_v = pose_v + model.encoder_noise_mm * rng.standard_normal(pose_time.shape)

    code = np.full(w.shape, ReturnCode.NO_RETURN, dtype=np.uint8)
    low, high = plan.window.low_mm, plan.window.high_mm
    code[returns & (w < low)] = ReturnCode.BELOW_RANGE
    code[returns & (w > high)] = ReturnCode.ABOVE_RANGE
    code[returns & (w >= low) & (w <= high)] = ReturnCode.VALID
    height = np.where(code == ReturnCode.VALID, w, np.nan)
    meta = ScanMeta(
        pitch_u_mm=plan.pitch_u_mm,
        pitch_v_mm=plan.pitch_v_mm,
        origin_u_mm=u0,
        origin_v_mm=v0,
        z_center_mm=plan.window.center_mm,
        z_range_mm=plan.window.range_mm,
        calibration_id=calibration_id,
        region_id=face.region_id,
        direction=direction,
    )
    return HeightMap(
        height=height,
        code=code,
        meta=meta,
        row_time_s=row_time,
        pose_time_s=pose_time,
        pose_v_mm=pose_v,
    )
