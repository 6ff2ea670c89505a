"""Candidate segmentation: connected components where the host surface loses valid support.

A pixel is *non-host* when it has no valid return or its tilt-removed height leaves the host
band. Non-host pixels are grouped by 4-connectivity, so every 4-neighbour outside a component is
a host pixel (or lies beyond the map). The *opening contour* of a component is the set of
boundaries between its pixels and their host 4-neighbours; each boundary point is placed midway
between the two pixel centres, which is unbiased for an edge that falls anywhere between them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

_FOUR_CONNECTED = ndimage.generate_binary_structure(2, 1)


@dataclass(frozen=True)
class Component:
    """One connected non-host component: label, bounding box (pixel index bounds) and area."""

    label: int
    row_start: int
    row_stop: int
    col_start: int
    col_stop: int
    area_px: int

    def touches(self, shape: tuple[int, int], margin_px: int = 0) -> bool:
        """True when the bounding box is within ``margin_px`` of the map edge of ``shape``."""
        nv, nu = shape
        return (
            self.row_start <= margin_px
            or self.col_start <= margin_px
            or self.row_stop >= nv - margin_px
            or self.col_stop >= nu - margin_px
        )


@dataclass(frozen=True, eq=False)
class Segmentation:
    """Label image ``(Nv, Nu)`` int32 (0 = host) and the components above the area threshold."""

    labels: np.ndarray
    components: tuple[Component, ...]


def segment_non_host(host: np.ndarray, min_area_px: int) -> Segmentation:
    """Label the 4-connected non-host components of the ``(Nv, Nu)`` bool host mask."""
    labels, count = ndimage.label(~host, structure=_FOUR_CONNECTED)
    labels = labels.astype(np.int32, copy=False)
    if count == 0:
        return Segmentation(labels=labels, components=())
    areas = np.bincount(labels.ravel(), minlength=count + 1)
    components = []
    for index, box in enumerate(ndimage.find_objects(labels), start=1):
        if box is None or areas[index] < min_area_px:
            continue
        rows, cols = box
        components.append(
            Component(
                label=index,
                row_start=int(rows.start),
                row_stop=int(rows.stop),
                col_start=int(cols.start),
                col_stop=int(cols.stop),
                area_px=int(areas[index]),
            )
        )
    return Segmentation(labels=labels, components=tuple(components))


def component_mask(
    segmentation: Segmentation, component: Component, pad: int = 1
) -> tuple[np.ndarray, int, int]:
    """Bool mask of ``component`` cropped to its box grown by ``pad`` px, and the crop origin."""
    nv, nu = segmentation.labels.shape
    r0, c0 = max(component.row_start - pad, 0), max(component.col_start - pad, 0)
    r1, c1 = min(component.row_stop + pad, nv), min(component.col_stop + pad, nu)
    return segmentation.labels[r0:r1, c0:c1] == component.label, r0, c0


def boundary_points(
    inside: np.ndarray,
    outside: np.ndarray,
    origin: tuple[int, int],
    u_coords: np.ndarray,
    v_coords: np.ndarray,
) -> np.ndarray:
    """``(N, 2)`` (u, v) mm midway between 4-neighbour pixel pairs, one ``inside``, one ``outside``.

    ``inside`` and ``outside`` are bool crops of the map whose first pixel is ``origin``
    (row, col); ``u_coords`` ``(Nu,)`` and ``v_coords`` ``(Nv,)`` are the map's column and row
    positions, so a non-uniform sweep axis places every point where it was sampled.
    """
    r0, c0 = origin
    across = (inside[:, :-1] & outside[:, 1:]) | (outside[:, :-1] & inside[:, 1:])
    along = (inside[:-1, :] & outside[1:, :]) | (outside[:-1, :] & inside[1:, :])
    rows_h, cols_h = np.nonzero(across)
    rows_v, cols_v = np.nonzero(along)
    cols = c0 + cols_h
    rows = r0 + rows_v
    u_h = 0.5 * (u_coords[cols] + u_coords[cols + 1])
    v_h = v_coords[r0 + rows_h]
    u_v = u_coords[c0 + cols_v]
    v_v = 0.5 * (v_coords[rows] + v_coords[rows + 1])
    return np.column_stack([np.concatenate([u_h, u_v]), np.concatenate([v_h, v_v])])


def contour_points(
    segmentation: Segmentation,
    component: Component,
    u_coords: np.ndarray,
    v_coords: np.ndarray,
) -> np.ndarray:
    """``(N, 2)`` scan-frame (u, v) mm of the opening contour of ``component`` (sub-pixel).

    ``u_coords`` ``(Nu,)`` and ``v_coords`` ``(Nv,)`` are the column and row positions. Boundaries
    against the map edge are not contour points: the map edge is not the host.
    """
    inside, r0, c0 = component_mask(segmentation, component)
    return boundary_points(inside, ~inside, (r0, c0), u_coords, v_coords)


def component_pixels(
    segmentation: Segmentation, component: Component
) -> tuple[np.ndarray, np.ndarray]:
    """Row and column indices ``(K,)`` of the pixels of ``component``."""
    inside, r0, c0 = component_mask(segmentation, component, pad=0)
    rows, cols = np.nonzero(inside)
    return rows + r0, cols + c0
