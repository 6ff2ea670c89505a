"""The evidence window: the part of a height map that can hold evidence of one region.

A profiler patch is often much larger than the face (an 80 mm line over a 40 mm face). Only the
face grown by ``evidence_margin_mm`` in the commanded frame can hold evidence of the region —
the datum edges are searched within ``datum_search_mm`` of it and a placement is trusted within
``placement_margin_mm`` — so the pipeline crops the map to that window first and every later
pass touches only it. The crop is a view (no copy); its coordinates are slices of the map's own
``u_coords()`` / ``v_coords()``, so a pose-synchronised sweep axis is kept exactly. A window edge
that is not the map edge lies outside the face by the margin: evidence reaching it is treated as
boundary contact, which is also what it is for this region.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.domain.metrology.model import RegionGeometry
from app.domain.metrology.scan import HeightMap, ScanMeta


@dataclass(frozen=True, eq=False)
class ScanWindow:
    """``(Nv, Nu)`` views of heights (mm, NaN invalid) and codes with their ``u`` and ``v`` (mm)."""

    height: np.ndarray
    code: np.ndarray
    meta: ScanMeta
    u: np.ndarray
    v: np.ndarray

    @property
    def shape(self) -> tuple[int, int]:
        """``(Nv, Nu)``."""
        return (int(self.height.shape[0]), int(self.height.shape[1]))

    def u_coords(self) -> np.ndarray:
        """``(Nu,)`` region-frame u of each column, mm."""
        return self.u

    def v_coords(self) -> np.ndarray:
        """``(Nv,)`` region-frame v of each row, mm (the map's sweep coordinate)."""
        return self.v


Grid = HeightMap | ScanWindow


def whole(scan: HeightMap) -> ScanWindow:
    """The whole map as a window."""
    return ScanWindow(scan.height, scan.code, scan.meta, scan.u_coords(), scan.v_coords())


def evidence_window(scan: HeightMap, region: RegionGeometry, margin_mm: float) -> ScanWindow:
    """Crop ``scan`` to the face ``[0, size] ± margin_mm`` (commanded frame, mm).

    A map that does not overlap the face at all is returned whole, so that its gates fail on
    what it actually holds.
    """
    u, v = scan.u_coords(), scan.v_coords()
    cols = np.flatnonzero((u >= -margin_mm) & (u <= region.size_u_mm + margin_mm))
    rows = np.flatnonzero((v >= -margin_mm) & (v <= region.size_v_mm + margin_mm))
    if len(cols) < 2 or len(rows) < 2:
        return whole(scan)
    r, c = slice(int(rows[0]), int(rows[-1]) + 1), slice(int(cols[0]), int(cols[-1]) + 1)
    return ScanWindow(scan.height[r, c], scan.code[r, c], scan.meta, u[c], v[r])


def row_spacing(grid: Grid) -> np.ndarray:
    """``(Nv,)`` sweep length each row stands for (mm): central differences of ``v_coords()``.

    Equal to ``pitch_v_mm`` on a uniform grid; on a pose-synchronised map it is the local
    spacing, so areas summed over rows stay exact when the sweep speed jitters.
    """
    v = grid.v_coords()
    if len(v) < 2:
        return np.full(len(v), grid.meta.pitch_v_mm)
    return np.abs(np.gradient(v))
