"""Analytic height maps of exact geometry, independent of the simulator.

A face of the part frame (a, b) — host at depth 0, ``[0, size_u] x [0, size_v]`` — carries holes,
counterbores, rectangular grooves (optionally with a floor sloping along the major axis), steps
and paraboloid dents. The part is placed with an offset and a yaw about the face centre and an
optional tilt, rendered as a vertical shear ``w += tilt_u (u - cu) + tilt_v (v - cv)`` (exact in
(a, b); along the host normal every depth shrinks by ``cos(tilt)``, under 0.01 µm here). Every
ray (u, v) samples the surface its (a, b) falls on: no walls, no occlusion. Beyond the face lies
the table ``part_height_mm`` below. Noise and dropouts come from one seeded generator.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from app.domain.metrology.model import (
    CounterboreGeometry,
    GrooveGeometry,
    HoleGeometry,
    RegionGeometry,
    StepGeometry,
)
from app.domain.metrology.scan import HeightMap, ReturnCode, ScanMeta

PITCH_MM = 0.025


@dataclass(frozen=True)
class Dent:
    """Paraboloid dent: ``depth (1 - rho² / radius²)`` below the host inside ``radius`` (mm)."""

    center_u_mm: float
    center_v_mm: float
    radius_mm: float
    depth_mm: float


@dataclass(frozen=True)
class Face:
    """As-built face in the part frame (mm).

    Groove floors slope by ``groove_floor_slope`` along their major axis; counterbore inner
    bores are cut ``inner_offset_mm`` off their seat centre (a coaxiality error).
    """

    size_u_mm: float
    size_v_mm: float
    holes: tuple[HoleGeometry, ...] = ()
    counterbores: tuple[CounterboreGeometry, ...] = ()
    grooves: tuple[GrooveGeometry, ...] = ()
    steps: tuple[StepGeometry, ...] = ()
    dents: tuple[Dent, ...] = ()
    groove_floor_slope: float = 0.0
    inner_offset_mm: tuple[float, float] = (0.0, 0.0)
    part_height_mm: float = 40.0


@dataclass(frozen=True)
class Pose:
    """Placement of the face centre: offset (mm), yaw and tilts (rad), height offset (mm)."""

    du_mm: float = 0.21
    dv_mm: float = -0.17
    yaw_rad: float = math.radians(0.4)
    tilt_u_rad: float = math.radians(0.1)
    tilt_v_rad: float = math.radians(-0.07)
    z_mm: float = 0.0


@dataclass(frozen=True)
class Acquisition:
    """Grid, Z window, noise and dropouts of a synthetic scan (mm)."""

    margin_mm: float = 2.0
    z_low_mm: float = -8.0
    z_high_mm: float = 1.0
    noise_mm: float = 0.001
    dropout_rate: float = 0.0
    seed: int = 3
    shrink_mm: float = 0.0
    v_axis: np.ndarray | None = field(default=None, compare=False)


def region_of(face: Face, region_id: str = "face_X") -> RegionGeometry:
    """The nominal region with exactly the face's features (tests state deviations explicitly)."""
    return RegionGeometry(
        region_id,
        face.size_u_mm,
        face.size_v_mm,
        face.holes,
        face.counterbores,
        face.grooves,
        face.steps,
    )


def part_coords(
    u: np.ndarray, v: np.ndarray, face: Face, pose: Pose
) -> tuple[np.ndarray, np.ndarray]:
    """Part-frame (a, b) of scan points (u, v) (broadcast arrays, mm)."""
    cu, cv = 0.5 * face.size_u_mm, 0.5 * face.size_v_mm
    x, y = u - cu - pose.du_mm, v - cv - pose.dv_mm
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    return cu + c * x + s * y, cv - s * x + c * y


def to_scan(a: float, b: float, face: Face, pose: Pose) -> tuple[float, float]:
    """Scan-frame (u, v) of the part-frame point (a, b)."""
    cu, cv = 0.5 * face.size_u_mm, 0.5 * face.size_v_mm
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    x, y = a - cu, b - cv
    return cu + pose.du_mm + c * x - s * y, cv + pose.dv_mm + s * x + c * y


def depth_below_host(a: np.ndarray, b: np.ndarray, face: Face,
                     slope: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Exact depth (mm, positive down) of the surface each (a, b) ray meets.

    On a rigidly tilted part (host slopes ``slope``), an outline that starts at depth d below the
    host is seen displaced by ``d * slope`` (it lies along the tilted normal, not straight
    below): the counterbore's inner bore starts at the seat.
    """
    depth = np.zeros(np.broadcast(a, b).shape)
    through = face.part_height_mm
    for step in face.steps:
        coord = a if step.axis == "u" else b
        depth = np.where(coord > step.boundary_mm, step.height_mm, depth)
    for dent in face.dents:
        rho2 = (a - dent.center_u_mm) ** 2 + (b - dent.center_v_mm) ** 2
        inside = rho2 < dent.radius_mm**2
        depth = np.where(inside, dent.depth_mm * (1.0 - rho2 / dent.radius_mm**2), depth)
    for g in face.grooves:
        t = math.radians(g.angle_deg)
        x = math.cos(t) * (a - g.center_u_mm) + math.sin(t) * (b - g.center_v_mm)
        y = -math.sin(t) * (a - g.center_u_mm) + math.cos(t) * (b - g.center_v_mm)
        inside = (np.abs(x) < 0.5 * g.length_mm) & (np.abs(y) < 0.5 * g.width_mm)
        depth = np.where(inside, g.depth_mm + face.groove_floor_slope * x, depth)
    for c in face.counterbores:
        rho2 = (a - c.center_u_mm) ** 2 + (b - c.center_v_mm) ** 2
        depth = np.where(rho2 < c.outer_radius_mm**2, c.seat_depth_mm, depth)
        iu = c.center_u_mm + face.inner_offset_mm[0] + c.seat_depth_mm * slope[0]
        iv = c.center_v_mm + face.inner_offset_mm[1] + c.seat_depth_mm * slope[1]
        rho2 = (a - iu) ** 2 + (b - iv) ** 2
        depth = np.where(rho2 < c.inner_radius_mm**2, c.inner_depth_mm or through, depth)
    for h in face.holes:
        rho2 = (a - h.center_u_mm) ** 2 + (b - h.center_v_mm) ** 2
        depth = np.where(rho2 < h.radius_mm**2, h.depth_mm or through, depth)
    outside = (a < 0.0) | (a > face.size_u_mm) | (b < 0.0) | (b > face.size_v_mm)
    return np.where(outside, through, depth)


def render(face: Face, pose: Pose = Pose(), acq: Acquisition = Acquisition()) -> HeightMap:
    """Height map of ``face`` as placed: exact geometry, seeded noise, Z-window codes."""
    rng = np.random.default_rng(acq.seed)
    u0, v0 = -acq.margin_mm, -acq.margin_mm
    nu = int(round((face.size_u_mm + 2 * acq.margin_mm - acq.shrink_mm) / PITCH_MM)) + 1
    nv = int(round((face.size_v_mm + 2 * acq.margin_mm - acq.shrink_mm) / PITCH_MM)) + 1
    u = u0 + PITCH_MM * np.arange(nu)
    v = acq.v_axis if acq.v_axis is not None else v0 + PITCH_MM * np.arange(nv)
    a, b = part_coords(u[None, :], v[:, None], face, pose)
    cu, cv = 0.5 * face.size_u_mm, 0.5 * face.size_v_mm
    shear = pose.tilt_u_rad * (u[None, :] - cu) + pose.tilt_v_rad * (v[:, None] - cv)
    w = pose.z_mm + shear - depth_below_host(a, b, face, (pose.tilt_u_rad, pose.tilt_v_rad))
    w = w + acq.noise_mm * rng.standard_normal(w.shape)
    code = np.full(w.shape, ReturnCode.VALID, dtype=np.uint8)
    code[w < acq.z_low_mm] = ReturnCode.BELOW_RANGE
    code[w > acq.z_high_mm] = ReturnCode.ABOVE_RANGE
    if acq.dropout_rate > 0.0:
        code[rng.random(w.shape) < acq.dropout_rate] = ReturnCode.NO_RETURN
    height = np.where(code == ReturnCode.VALID, w, np.nan)
    meta = ScanMeta(
        pitch_u_mm=PITCH_MM,
        pitch_v_mm=PITCH_MM,
        origin_u_mm=u0,
        origin_v_mm=float(v[0]),
        z_center_mm=0.5 * (acq.z_low_mm + acq.z_high_mm),
        z_range_mm=acq.z_high_mm - acq.z_low_mm,
        calibration_id="synthetic",
        region_id="face_X",
    )
    return HeightMap(height=height, code=code, meta=meta)


def part_mask(
    scan: HeightMap, face: Face, pose: Pose, where: Callable[[np.ndarray, np.ndarray], np.ndarray]
) -> np.ndarray:
    """``(Nv, Nu)`` bool of samples whose part-frame (a, b) satisfy ``where(a, b)``."""
    a, b = part_coords(scan.u_coords()[None, :], scan.v_coords()[:, None], face, pose)
    return np.asarray(where(a, b))


def with_code(scan: HeightMap, mask: np.ndarray, code: ReturnCode) -> HeightMap:
    """Copy of ``scan`` with ``code`` (and NaN height) wherever ``mask`` is set."""
    height, codes = scan.height.copy(), scan.code.copy()
    height[mask] = np.nan
    codes[mask] = code
    return replace(scan, height=height, code=codes)


def with_height(scan: HeightMap, mask: np.ndarray, height_mm: np.ndarray | float) -> HeightMap:
    """Copy of ``scan`` whose samples under ``mask`` are valid at ``height_mm`` (mm)."""
    height, codes = scan.height.copy(), scan.code.copy()
    height[mask] = np.broadcast_to(height_mm, height.shape)[mask]
    codes[mask] = ReturnCode.VALID
    return replace(scan, height=height, code=codes)
