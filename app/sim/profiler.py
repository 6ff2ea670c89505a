"""Simulated line laser profiler (Keyence LJ-X8200-like) scanning one face of a part.

Geometry: the as-built face lives in its part frame (a, b, c) — the rectangle
``[0, size_u] x [0, size_v]`` at c = 0, c along the outward normal, holes as cylinders along -c.
The part is placed with a deviation from nominal (:class:`Placement`): the part frame is rotated
by ``R = Rz(yaw) Ry(-tilt_u) Rx(tilt_v)`` about the face centre and translated by
``(du, dv, z_offset)``, so ``z_offset`` is the host height at the face centre and ``tilt_u`` /
``tilt_v`` make the host rise along +u / +v.

Each sample is a vertical laser ray at scan-frame ``(u, v)``; it is intersected exactly with the
tilted host plane, the tilted hole floors and the table, so a ray belongs to a hole iff its
intersection with the host plane lies inside the as-built circle. The camera looks back along
``(0, sin theta, cos theta)`` (triangulation in the sweep direction): a floor point is shadowed
(NO_RETURN) unless the line of sight leaves the hole through its opening. Rays that meet a wall
first (possible only with tilt) return nothing. The host carries a saddle bow
``(pv / 2) (x^2 - y^2)`` over the face (x, y in [-1, 1]); floors are flat at ``depth_mm`` below
the un-bowed host plane. Heights outside the plan's Z window become BELOW_RANGE / ABOVE_RANGE.
Every random draw comes from the given generator, in a fixed order: sweep jitter, dropouts,
Z noise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.domain.acquisition import AcquisitionPlan
from app.domain.metrology.scan import HeightMap, ReturnCode, ScanMeta


@dataclass(frozen=True)
class HoleAsBuilt:
    """As-built hole in the part frame (mm); ``depth_mm=None`` is a through hole."""

    feature_id: str
    center_u_mm: float
    center_v_mm: float
    diameter_mm: float
    depth_mm: float | None


@dataclass(frozen=True)
class FaceAsBuilt:
    """As-built face: size, holes, saddle bow (peak-to-valley, mm) and host-to-table height."""

    region_id: str
    size_u_mm: float
    size_v_mm: float
    holes: tuple[HoleAsBuilt, ...]
    flatness_bow_mm: float = 0.0
    part_height_mm: float = 40.0

    def bow_mm(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Host deviation from its plane at part-frame ``a``, ``b`` (broadcast arrays, mm)."""
        x = (np.asarray(a) - 0.5 * self.size_u_mm) / (0.5 * self.size_u_mm)
        y = (np.asarray(b) - 0.5 * self.size_v_mm) / (0.5 * self.size_v_mm)
        return 0.5 * self.flatness_bow_mm * (x * x - y * y)


@dataclass(frozen=True)
class Placement:
    """Deviation of the placed part from its nominal placement (mm, rad)."""

    du_mm: float = 0.0
    dv_mm: float = 0.0
    yaw_rad: float = 0.0
    z_offset_mm: float = 0.0
    tilt_u_rad: float = 0.0
    tilt_v_rad: float = 0.0

    def rotation(self) -> np.ndarray:
        """``(3, 3)`` rotation part frame → scan frame."""
        cy, sy = np.cos(self.yaw_rad), np.sin(self.yaw_rad)
        cu, su = np.cos(-self.tilt_u_rad), np.sin(-self.tilt_u_rad)
        cv, sv = np.cos(self.tilt_v_rad), np.sin(self.tilt_v_rad)
        rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
        ry = np.array([[cu, 0.0, su], [0.0, 1.0, 0.0], [-su, 0.0, cu]])
        rx = np.array([[1.0, 0.0, 0.0], [0.0, cv, -sv], [0.0, sv, cv]])
        return rz @ ry @ rx


@dataclass(frozen=True)
class ProfilerModel:
    """Profiler physics: sampling, noise, dropouts, occlusion angle and sweep jitter.

    Dropouts occur at ``missing_rate + low_signal_rate / 2**exposure_step``: the second term
    models a dark or specular surface that a longer exposure recovers.
    """

    points_per_profile: int = 3200
    pitch_u_mm: float = 0.025
    z_noise_mm: float = 0.001
    missing_rate: float = 0.002
    triangulation_angle_rad: float = 0.35
    sweep_jitter: float = 0.0
    low_signal_rate: float = 0.0


class _Pose:
    """Placement as an affine map between scan rays and part-frame coordinates."""

    def __init__(self, face: FaceAsBuilt, placement: Placement) -> None:
        self.rotation = placement.rotation()
        self.normal = self.rotation[:, 2]
        self.center = np.array([0.5 * face.size_u_mm, 0.5 * face.size_v_mm])
        self.shift = np.array([placement.du_mm, placement.dv_mm])
        self.z_offset = placement.z_offset_mm

    def hit(
        self, u: np.ndarray, v: np.ndarray, level: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vertical ray at scan (u, v) meets the part plane c = ``level``: w and part (a, b)."""
        du = u - self.center[0] - self.shift[0]
        dv = v - self.center[1] - self.shift[1]
        n = self.normal
        dz = (level - n[0] * du - n[1] * dv) / n[2]
        r = self.rotation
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

    def to_part(self, direction: np.ndarray) -> np.ndarray:
        """A scan-frame direction expressed in the part frame."""
        return self.rotation.T @ direction


def _inside(a: np.ndarray, b: np.ndarray, hole: HoleAsBuilt) -> np.ndarray:
    du, dv = a - hole.center_u_mm, b - hole.center_v_mm
    radius = 0.5 * hole.diameter_mm
    return du * du + dv * dv < radius * radius


def _render_hole(
    hole: HoleAsBuilt,
    face: FaceAsBuilt,
    pose: _Pose,
    model: ProfilerModel,
    grid: tuple[np.ndarray, np.ndarray],
    w: np.ndarray,
    returns: np.ndarray,
    part: tuple[np.ndarray, np.ndarray],
) -> None:
    """Overwrite the rays of ``hole`` in place: floor height or no return (wall, shadow).

    Only the window around the hole's projected centre is visited: the vertical projection of a
    tilted circle of radius r lies within r of its projected centre.
    """
    u, v = grid
    centre = pose.to_scan(hole.center_u_mm, hole.center_v_mm)
    reach = 0.5 * hole.diameter_mm + 2.0 * max(model.pitch_u_mm, float(np.max(np.diff(v))))
    cols = np.flatnonzero(np.abs(u - centre[0]) <= reach)
    rows = np.flatnonzero(np.abs(v - centre[1]) <= reach)
    if len(cols) == 0 or len(rows) == 0:
        return
    window = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
    in_hole = _inside(part[0][window], part[1][window], hole)
    if not in_hole.any():
        return
    depth = face.part_height_mm if hole.depth_mm is None else hole.depth_mm
    hit_rows, hit_cols = np.nonzero(in_hole)
    hit_rows, hit_cols = hit_rows + rows[0], hit_cols + cols[0]
    floor_w, fa, fb = pose.hit(u[hit_cols], v[hit_rows], -depth)
    reaches = _inside(fa, fb, hole)
    theta = model.triangulation_angle_rad
    sight = pose.to_part(np.array([0.0, np.sin(theta), np.cos(theta)]))
    travel = depth / sight[2]
    seen = _inside(fa + travel * sight[0], fb + travel * sight[1], hole)
    if hole.depth_mm is None:
        floor_w = np.full_like(floor_w, pose.z_offset - face.part_height_mm)
    w[hit_rows, hit_cols] = floor_w
    returns[hit_rows, hit_cols] = reaches & seen


def simulate_scan(
    face: FaceAsBuilt,
    placement: Placement,
    plan: AcquisitionPlan,
    model: ProfilerModel,
    rng: np.random.Generator,
    *,
    calibration_id: str = "sim-cal-1",
    patch_shrink_mm: float = 0.0,
) -> HeightMap:
    """Scan ``face`` as placed along ``plan``; deterministic given the state of ``rng``.

    ``patch_shrink_mm`` cuts the scanned patch short at its far u and v ends (a mis-localised
    window or a sweep stopped early), as the metrology must then detect truncation.
    """
    if plan.pitch_u_mm != model.pitch_u_mm:
        raise ValueError(
            f"plan pitch {plan.pitch_u_mm} mm differs from profiler {model.pitch_u_mm}"
        )
    u0, u1 = plan.patch_u_mm[0], plan.patch_u_mm[1] - patch_shrink_mm
    v0, v1 = plan.patch_v_mm[0], plan.patch_v_mm[1] - patch_shrink_mm
    if u1 - u0 > model.points_per_profile * model.pitch_u_mm:
        raise ValueError("patch wider than the profile field of view")
    nu = int(np.floor((u1 - u0) / plan.pitch_u_mm + 1e-9)) + 1
    nv = int(np.floor((v1 - v0) / plan.pitch_v_mm + 1e-9)) + 1
    if nu < 2 or nv < 2:
        raise ValueError("patch too small to scan")
    u = u0 + plan.pitch_u_mm * np.arange(nu)
    v: np.ndarray
    if model.sweep_jitter > 0.0:
        spacing = plan.pitch_v_mm * (1.0 + model.sweep_jitter * rng.standard_normal(nv - 1))
        v = v0 + np.concatenate([np.zeros(1), np.cumsum(spacing)])
    else:
        v = v0 + plan.pitch_v_mm * np.arange(nv)

    pose = _Pose(face, placement)
    w, a, b = pose.hit(u[None, :], v[:, None], 0.0)
    on_face = (a >= 0.0) & (a <= face.size_u_mm) & (b >= 0.0) & (b <= face.size_v_mm)
    if face.flatness_bow_mm != 0.0:
        w = w + face.bow_mm(a, b)
    w = np.where(on_face, w, placement.z_offset_mm - face.part_height_mm)
    returns = np.ones(w.shape, dtype=bool)
    a = np.where(on_face, a, -1e9)
    for hole in face.holes:
        _render_hole(hole, face, pose, model, (u, v), w, returns, (a, b))

    dropout = model.missing_rate + model.low_signal_rate / 2.0**plan.exposure_step
    returns &= rng.random(w.shape) >= dropout
    w = w + model.z_noise_mm * rng.standard_normal(w.shape)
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
    )
    return HeightMap(height=height, code=code, meta=meta)
