"""From a segmentation mask in the inspection-camera image to the profiler's lateral scan window.

The highest-confidence mask that lies in the calibrated safe region is kept, its extent is
mapped through the table-plane homography, enlarged by a fixed margin and projected onto the
profiler's sweep axis (the paper's acquisition section). Lead-in and lead-out along the sweep
are the acquisition planner's, not this module's. A mask yielding no usable window raises
`NoScanWindow` (a DeviceFault whose code names why).

Pixel convention: mask[i, j] is the pixel of row i, column j, centred at image coordinates
(u, v) = (j, i) and covering the unit square around it (OpenCV's convention, in which the
homography is fitted).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from app.cell.config import Homography
from app.cell.devices import DeviceFault
from app.cell.segmentation import DEVICE, Mask

SweepAxis = Literal["x", "y", "-x", "-y"]
SafeRegion = tuple[float, float, float, float]      # x_min, x_max, y_min, y_max on the table (mm)


# ---- mask -> lateral scan window ---------------------------------------------------------------


class NoScanWindow(DeviceFault):
    """No usable scan window: `code` is empty_mask, beyond_horizon, outside_safe_region or
    no_admissible_mask."""

    def __init__(self, code: str, message: str) -> None:
        super().__init__(DEVICE, message, code)


@dataclass(frozen=True)
class ScanWindow:
    """The lateral acquisition window on the table plane (mm, table coordinates).

    `v_range_mm` runs along the profiler's sweep axis, `u_range_mm` across it (along the laser
    line); both are (low, high) table coordinates of those axes. `extent_mm` is the mask's own
    table-plane box (x_min, x_max, y_min, y_max) before the margin; `inside` says whether that
    box lies in the safe region; `clipped` whether the safe region cut the margined window.
    """

    u_range_mm: tuple[float, float]
    v_range_mm: tuple[float, float]
    sweep_axis: SweepAxis
    clipped: bool
    reason: str
    extent_mm: tuple[float, float, float, float]
    inside: bool


def lateral_window(mask: np.ndarray, homography: Homography | np.ndarray,
                   safe_region: SafeRegion, margin_mm: float,
                   sweep_axis: SweepAxis = "y") -> ScanWindow:
    """Map an (H, W) bool mask through the image -> table homography to its scan window.

    The mask's area (its pixels' unit squares) is projected by the outer corners of its
    boundary pixels: a homography maps polygons to polygons, so the projected box is exact for
    the mask as rasterized. The box, enlarged by `margin_mm`, is intersected with the safe
    region (x_min, x_max, y_min, y_max) in mm; an empty mask, a mask reaching the homography's
    horizon line, or a window entirely outside the safe region raises NoScanWindow.
    """
    m = np.asarray(mask).astype(bool)
    if m.ndim != 2:
        raise ValueError(f"a mask is an (H, W) array, not shape {m.shape}")
    if margin_mm < 0:
        raise ValueError(f"margin_mm must not be negative, not {margin_mm}")
    sx0, sx1, sy0, sy1 = (float(v) for v in safe_region)
    if not (sx0 < sx1 and sy0 < sy1):
        raise ValueError(f"safe_region {safe_region} is not (x_min, x_max, y_min, y_max) with "
                         "min < max")
    if not m.any():
        raise NoScanWindow("empty_mask", "the mask has no pixel: nothing to scan")
    x, y = _table_points(_boundary_corners(m), homography)
    extent = (float(x.min()), float(x.max()), float(y.min()), float(y.max()))
    want = (extent[0] - margin_mm, extent[1] + margin_mm, extent[2] - margin_mm,
            extent[3] + margin_mm)
    got = (max(want[0], sx0), min(want[1], sx1), max(want[2], sy0), min(want[3], sy1))
    if got[0] >= got[1] or got[2] >= got[3]:
        raise NoScanWindow("outside_safe_region",
                           f"the mask's table extent x [{extent[0]:.2f}, {extent[1]:.2f}] y "
                           f"[{extent[2]:.2f}, {extent[3]:.2f}] mm lies outside the safe region "
                           f"x [{sx0:g}, {sx1:g}] y [{sy0:g}, {sy1:g}] mm")
    cuts = [f"{side} at {bound:g} mm" for side, bound, w, g in (
        ("x_min", sx0, want[0], got[0]), ("x_max", sx1, want[1], got[1]),
        ("y_min", sy0, want[2], got[2]), ("y_max", sy1, want[3], got[3])) if w != g]
    inside = sx0 <= extent[0] and extent[1] <= sx1 and sy0 <= extent[2] and extent[3] <= sy1
    xr, yr = (got[0], got[1]), (got[2], got[3])
    u, v = (xr, yr) if sweep_axis in ("y", "-y") else (yr, xr)
    reason = (f"clipped by the safe region ({', '.join(cuts)})" if cuts
              else f"mask extent plus a {margin_mm:g} mm margin")
    return ScanWindow(u, v, sweep_axis, bool(cuts), reason, extent, inside)


def select_window(masks: Sequence[Mask], homography: Homography | np.ndarray,
                  safe_region: SafeRegion, margin_mm: float,
                  sweep_axis: SweepAxis = "y") -> tuple[Mask, ScanWindow]:
    """The highest-scoring mask whose table extent lies in the safe region, with its window."""
    if not masks:
        raise NoScanWindow("no_admissible_mask", "the segmenter returned no mask")
    refused = []
    for k in sorted(masks, key=lambda k: -k.score):
        try:
            window = lateral_window(k.mask, homography, safe_region, margin_mm, sweep_axis)
        except NoScanWindow as exc:
            refused.append(f"{k.prompt!r} ({k.score:.2f}): {exc.code}")
            continue
        if window.inside:
            return k, window
        refused.append(f"{k.prompt!r} ({k.score:.2f}): extends outside the safe region")
    raise NoScanWindow("no_admissible_mask", "no mask lies in the safe region: "
                                             + "; ".join(refused))


def _boundary_corners(m: np.ndarray) -> np.ndarray:
    """(N, 2) image points (u, v): the four corners of every boundary pixel of the mask."""
    padded = np.pad(m, 1)
    interior = (padded[:-2, 1:-1] & padded[2:, 1:-1] & padded[1:-1, :-2] & padded[1:-1, 2:])
    rows, cols = np.nonzero(m & ~interior)
    offsets = np.array([[-0.5, -0.5], [0.5, -0.5], [-0.5, 0.5], [0.5, 0.5]])
    centres = np.stack([cols, rows], axis=1).astype(float)
    return (centres[:, None, :] + offsets[None, :, :]).reshape(-1, 2)


def _table_points(uv: np.ndarray, homography: Homography | np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Image points (N, 2) -> table-plane x, y (mm); NoScanWindow if any lies past the horizon."""
    h = homography.as_array() if isinstance(homography, Homography) else np.asarray(
        homography, dtype=float)
    if h.shape != (3, 3):
        raise ValueError(f"a homography is 3 x 3, not {h.shape}")
    p = np.column_stack([uv, np.ones(len(uv))]) @ h.T
    w = p[:, 2]
    scale = np.abs(w).max()
    if not (np.all(w > 1e-9 * scale) or np.all(w < -1e-9 * scale)):
        raise NoScanWindow("beyond_horizon", "the mask reaches the homography's horizon line: "
                                             "its table-plane image is unbounded")
    return p[:, 0] / w, p[:, 1] / w
