"""As-built geometry of a scanned face and the placement of its part (part frame, mm, rad).

The part frame (a, b, c) has the face as the rectangle ``[0, size_u] x [0, size_v]`` (a circular
face: the disc inscribed in it, centred at ``(size_u / 2, size_v / 2)``) at c = 0, c along the
outward normal; features are recessed along -c, their depths measured from the host
plane. Each recessed feature other than a dent is a :class:`Cavity`: nested prismatic levels
(outermost first), each a convex outline with a floor. :mod:`app.sim.profiler` renders these
objects; the specimen builders produce them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np


@dataclass(frozen=True)
class HoleAsBuilt:
    """As-built hole in the part frame (mm); ``depth_mm=None`` is a through hole."""

    feature_id: str
    center_u_mm: float
    center_v_mm: float
    diameter_mm: float
    depth_mm: float | None


@dataclass(frozen=True)
class CounterboreAsBuilt:
    """Counterbore (mm): seat ring and inner bore, depths from the host; ``None`` = through.

    The inner bore's axis lies at ``(inner_offset_u_mm, inner_offset_v_mm)`` from the seat's
    (coaxiality error); the bore must stay inside the seat.
    """

    feature_id: str
    center_u_mm: float
    center_v_mm: float
    outer_diameter_mm: float
    seat_depth_mm: float
    inner_diameter_mm: float
    inner_depth_mm: float | None
    inner_offset_u_mm: float = 0.0
    inner_offset_v_mm: float = 0.0

    def __post_init__(self) -> None:
        offset = math.hypot(self.inner_offset_u_mm, self.inner_offset_v_mm)
        nested = 0.0 < 0.5 * self.inner_diameter_mm + offset < 0.5 * self.outer_diameter_mm
        deeper = self.inner_depth_mm is None or self.inner_depth_mm > self.seat_depth_mm
        if not (nested and self.seat_depth_mm > 0.0 and deeper):
            raise ValueError(
                f"counterbore {self.feature_id}: the inner bore must lie inside and below the seat"
            )


@dataclass(frozen=True)
class GrooveAsBuilt:
    """Rectangular groove (mm): major axis at ``angle_deg`` from +u, depth at its centre.

    The floor rises by ``floor_tilt_mm`` from the -s end to the +s end of the major axis.
    """

    feature_id: str
    center_u_mm: float
    center_v_mm: float
    length_mm: float
    width_mm: float
    depth_mm: float
    angle_deg: float
    floor_tilt_mm: float = 0.0


@dataclass(frozen=True)
class StepAsBuilt:
    """Lower tread: points whose ``axis`` coordinate exceeds ``boundary_mm`` (mm).

    They lie ``height_mm`` below the host, out to the face edge.
    """

    feature_id: str
    axis: Literal["u", "v"]
    boundary_mm: float
    height_mm: float


@dataclass(frozen=True)
class DentAsBuilt:
    """Recessed surface defect: a spherical cap of footprint ``radius_mm`` and ``depth_mm``.

    The sphere radius is ``(r^2 + d^2) / (2 d)``; the cap is never shadowed while its rim slope
    ``2 r d / (r^2 - d^2)`` stays below ``cot θ`` (2.7 at 0.35 rad).
    """

    center_u_mm: float
    center_v_mm: float
    radius_mm: float
    depth_mm: float

    def __post_init__(self) -> None:
        if not 0.0 < self.depth_mm < self.radius_mm:
            raise ValueError("dent depth must be positive and below its radius")

    def depth_at(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Cap depth (mm, >= 0) below the host at part-frame ``a``, ``b`` (broadcast arrays)."""
        r, d = self.radius_mm, self.depth_mm
        sphere = (r * r + d * d) / (2.0 * d)
        rho2 = (a - self.center_u_mm) ** 2 + (b - self.center_v_mm) ** 2
        cap = np.sqrt(np.maximum(sphere * sphere - rho2, 0.0)) - (sphere - d)
        return np.where(rho2 < r * r, np.maximum(cap, 0.0), 0.0)


@dataclass(frozen=True)
class FaceAsBuilt:
    """As-built face: size, features, saddle bow (peak-to-valley, mm), host-to-table height.

    ``shape`` ``circle`` is a cylinder's end face: the disc of diameter ``size_u`` inscribed in
    the bounding square (``size_u == size_v``); the saddle bow keeps its peak-to-valley on it.
    """

    region_id: str
    size_u_mm: float
    size_v_mm: float
    holes: tuple[HoleAsBuilt, ...]
    flatness_bow_mm: float = 0.0
    part_height_mm: float = 40.0
    counterbores: tuple[CounterboreAsBuilt, ...] = ()
    grooves: tuple[GrooveAsBuilt, ...] = ()
    steps: tuple[StepAsBuilt, ...] = ()
    dents: tuple[DentAsBuilt, ...] = ()
    shape: Literal["rectangle", "circle"] = "rectangle"

    def __post_init__(self) -> None:
        if self.shape == "circle" and self.size_u_mm != self.size_v_mm:
            raise ValueError(f"circular face {self.region_id}: size_u and size_v must both be "
                             "its diameter")

    def on_face(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Bool: part-frame points ``a``, ``b`` (broadcast arrays, mm) lie on the face outline."""
        if self.shape == "circle":
            r = 0.5 * self.size_u_mm
            return (a - r) ** 2 + (b - 0.5 * self.size_v_mm) ** 2 <= r * r
        return (a >= 0.0) & (a <= self.size_u_mm) & (b >= 0.0) & (b <= self.size_v_mm)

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


class Outline(Protocol):
    """A convex region of the part plane (a, b), mm."""

    def inside(self, a: np.ndarray, b: np.ndarray) -> np.ndarray: ...


@dataclass(frozen=True)
class Circle:
    """Open disc."""

    a0: float
    b0: float
    radius: float

    def inside(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        da, db = a - self.a0, b - self.b0
        return da * da + db * db < self.radius * self.radius


@dataclass(frozen=True)
class Rect:
    """Open rectangle, major axis (``half_length``) at ``angle_rad`` from +a."""

    a0: float
    b0: float
    half_length: float
    half_width: float
    angle_rad: float

    def inside(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        c, s = math.cos(self.angle_rad), math.sin(self.angle_rad)
        da, db = a - self.a0, b - self.b0
        return (np.abs(c * da + s * db) < self.half_length) & (
            np.abs(c * db - s * da) < self.half_width
        )


@dataclass(frozen=True)
class HalfPlane:
    """Points whose coordinate ``axis`` (0: a, 1: b) exceeds ``boundary``."""

    axis: int
    boundary: float

    def inside(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return (a if self.axis == 0 else b) > self.boundary


@dataclass(frozen=True)
class Level:
    """One prismatic level of a cavity; its floor is ``c = floor_c + gradient . (p - pivot)``."""

    outline: Outline
    floor_c: float
    gradient: tuple[float, float] = (0.0, 0.0)
    pivot: tuple[float, float] = (0.0, 0.0)
    through: bool = False

    def c_at(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Floor c at part-frame ``a``, ``b`` (broadcast arrays, mm)."""
        ga, gb = self.gradient
        return self.floor_c + ga * (a - self.pivot[0]) + gb * (b - self.pivot[1])


@dataclass(frozen=True)
class Cavity:
    """Nested levels, outermost first; ``center`` None means the window is the whole map."""

    levels: tuple[Level, ...]
    center: tuple[float, float] | None
    reach: float


def _bore(outline: Outline, depth: float | None, face: FaceAsBuilt) -> Level:
    if depth is None:
        return Level(outline, -face.part_height_mm, through=True)
    return Level(outline, -depth)


def cavities(face: FaceAsBuilt) -> list[Cavity]:
    """The prismatic cavities a profiler ray can enter, in render order: steps, then bores."""
    out = [
        Cavity(
            (Level(HalfPlane(0 if s.axis == "u" else 1, s.boundary_mm), -s.height_mm),), None, 0.0
        )
        for s in face.steps
    ]
    for h in face.holes:
        circle = Circle(h.center_u_mm, h.center_v_mm, 0.5 * h.diameter_mm)
        out.append(
            Cavity((_bore(circle, h.depth_mm, face),), (circle.a0, circle.b0), circle.radius)
        )
    for cb in face.counterbores:
        outer = Circle(cb.center_u_mm, cb.center_v_mm, 0.5 * cb.outer_diameter_mm)
        inner = Circle(
            cb.center_u_mm + cb.inner_offset_u_mm,
            cb.center_v_mm + cb.inner_offset_v_mm,
            0.5 * cb.inner_diameter_mm,
        )
        levels = (Level(outer, -cb.seat_depth_mm), _bore(inner, cb.inner_depth_mm, face))
        out.append(Cavity(levels, (outer.a0, outer.b0), outer.radius))
    for g in face.grooves:
        angle = math.radians(g.angle_deg)
        rect = Rect(g.center_u_mm, g.center_v_mm, 0.5 * g.length_mm, 0.5 * g.width_mm, angle)
        slope = g.floor_tilt_mm / g.length_mm
        gradient = (slope * math.cos(angle), slope * math.sin(angle))
        level = Level(rect, -g.depth_mm, gradient, (rect.a0, rect.b0))
        out.append(
            Cavity((level,), (rect.a0, rect.b0), math.hypot(rect.half_length, rect.half_width))
        )
    return out
