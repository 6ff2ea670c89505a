"""The mask -> lateral scan window mapping (paper, acquisition section), and the contract's RLE.

Ground truth: masks rasterized from known shapes, mapped through known homographies, compared
with the analytic table-plane window. A rasterized disc's edge lies within one pixel of the true
circle, so with 0.04 mm per pixel the window is within 0.05 mm of the analytic one.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.cell.config import Homography
from app.cell.scan_window import NoScanWindow, lateral_window, select_window
from app.cell.segmentation import Mask, rle_decode, rle_encode

SCALE = 0.04          # mm per pixel
ANGLE = math.radians(7.0)
OFFSET = (310.0, -42.0)
SAFE = (250.0, 400.0, -120.0, 120.0)


def similarity(scale: float = SCALE, angle: float = ANGLE,
               offset: tuple[float, float] = OFFSET) -> Homography:
    c, s = scale * math.cos(angle), scale * math.sin(angle)
    return Homography(matrix=((c, -s, offset[0]), (s, c, offset[1]), (0.0, 0.0, 1.0)))


def to_table(h: Homography, u: float, v: float) -> tuple[float, float]:
    x, y, w = h.as_array() @ np.array([u, v, 1.0])
    return x / w, y / w


def disc(h: int, w: int, cu: float, cv: float, r: float) -> np.ndarray:
    v, u = np.mgrid[0:h, 0:w]
    return (u - cu) ** 2 + (v - cv) ** 2 <= r ** 2


def test_a_disc_maps_to_the_analytic_window_within_five_hundredths_of_a_millimetre() -> None:
    hom, margin = similarity(), 1.5
    mask = disc(600, 800, cu=412.3, cv=287.6, r=150.0)    # 6 mm radius on the table
    window = lateral_window(mask, hom, SAFE, margin, sweep_axis="y")
    cx, cy = to_table(hom, 412.3, 287.6)
    radius = SCALE * 150.0
    assert window.u_range_mm == pytest.approx((cx - radius - margin, cx + radius + margin),
                                              abs=0.05)
    assert window.v_range_mm == pytest.approx((cy - radius - margin, cy + radius + margin),
                                              abs=0.05)
    assert window.extent_mm == pytest.approx((cx - radius, cx + radius, cy - radius,
                                              cy + radius), abs=0.05)
    assert not window.clipped and window.inside and window.sweep_axis == "y"
    assert window.reason == "mask extent plus a 1.5 mm margin"


def test_a_sweep_along_x_puts_the_x_range_on_the_sweep_axis() -> None:
    hom = similarity()
    mask = disc(400, 400, cu=200, cv=180, r=60)
    along_y = lateral_window(mask, hom, SAFE, 1.0, sweep_axis="y")
    along_x = lateral_window(mask, hom, SAFE, 1.0, sweep_axis="-x")
    assert along_x.v_range_mm == along_y.u_range_mm
    assert along_x.u_range_mm == along_y.v_range_mm


def test_a_rectangle_under_a_perspective_homography_maps_to_its_projected_corners_exactly(
        ) -> None:
    hom = Homography(matrix=((0.05, 0.002, 280.0), (-0.001, 0.048, -30.0),
                             (2e-5, -1e-5, 1.0)))
    mask = np.zeros((480, 640), bool)
    mask[100:301, 150:421] = True      # rows 100..300, columns 150..420
    corners = [to_table(hom, u, v) for u in (149.5, 420.5) for v in (99.5, 300.5)]
    xs, ys = [c[0] for c in corners], [c[1] for c in corners]
    window = lateral_window(mask, hom, SAFE, 0.0)
    assert window.extent_mm == pytest.approx((min(xs), max(xs), min(ys), max(ys)), abs=1e-9)
    assert window.u_range_mm == pytest.approx((min(xs), max(xs)), abs=1e-9)


def test_the_safe_region_clips_the_margin_and_says_where() -> None:
    hom = similarity(angle=0.0, offset=(0.0, 0.0))
    mask = np.zeros((100, 100), bool)
    mask[40:61, 40:61] = True                        # x, y in [1.58, 2.42] mm
    window = lateral_window(mask, hom, (0.0, 2.6, 0.0, 10.0), margin_mm=0.5)
    assert window.clipped and window.inside
    assert window.u_range_mm == pytest.approx((1.08, 2.6), abs=1e-9)
    assert window.v_range_mm == pytest.approx((1.08, 2.92), abs=1e-9)
    assert window.reason == "clipped by the safe region (x_max at 2.6 mm)"


def test_a_mask_partly_outside_the_safe_region_is_clipped_and_not_inside() -> None:
    hom = similarity(angle=0.0, offset=(0.0, 0.0))
    mask = np.zeros((100, 100), bool)
    mask[40:61, 40:61] = True
    window = lateral_window(mask, hom, (2.0, 5.0, 0.0, 10.0), margin_mm=0.0)
    assert window.clipped and not window.inside
    assert window.u_range_mm == pytest.approx((2.0, 2.42), abs=1e-9)


def test_an_empty_mask_gives_no_window() -> None:
    with pytest.raises(NoScanWindow, match="no pixel") as raised:
        lateral_window(np.zeros((50, 50), bool), similarity(), SAFE, 1.0)
    assert raised.value.code == "empty_mask" and raised.value.device == "segmenter"


def test_a_mask_mapped_outside_the_safe_region_gives_no_window_naming_both_boxes() -> None:
    with pytest.raises(NoScanWindow, match="lies outside the safe region x \\[0, 10\\]") as raised:
        lateral_window(disc(200, 200, 100, 100, 20), similarity(), (0.0, 10.0, 0.0, 10.0), 1.0)
    assert raised.value.code == "outside_safe_region"


def test_a_mask_reaching_the_horizon_line_gives_no_window() -> None:
    # w = 1 - u / 100: the horizon is the image column u = 100, inside this mask
    hom = Homography(matrix=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (-0.01, 0.0, 1.0)))
    mask = np.zeros((50, 200), bool)
    mask[10:20, 90:110] = True
    with pytest.raises(NoScanWindow) as raised:
        lateral_window(mask, hom, (-1e6, 1e6, -1e6, 1e6), 0.0)
    assert raised.value.code == "beyond_horizon"


@pytest.mark.parametrize(("margin", "region", "message"), [
    (-1.0, SAFE, "margin_mm"), (1.0, (10.0, 0.0, 0.0, 1.0), "safe_region")])
def test_a_negative_margin_or_an_unordered_safe_region_is_refused(
        margin: float, region: tuple[float, float, float, float], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        lateral_window(disc(50, 50, 25, 25, 5), similarity(), region, margin)


def test_the_highest_scoring_mask_inside_the_safe_region_is_selected() -> None:
    hom = similarity(angle=0.0, offset=(0.0, 0.0))
    straddling = Mask("bolt hole", 0.97, (0, 0, 1, 1), disc(400, 400, 240, 100, 30))  # to 10.8
    outside = Mask("bolt hole", 0.99, (0, 0, 1, 1), disc(400, 400, 350, 350, 30))   # ~ 14 mm
    inside_best = Mask("bolt hole", 0.81, (0, 0, 1, 1), disc(400, 400, 100, 100, 20))
    inside_worse = Mask("bolt hole", 0.60, (0, 0, 1, 1), disc(400, 400, 150, 100, 20))
    chosen, window = select_window([inside_worse, outside, straddling, inside_best], hom,
                                   (0.0, 10.0, 0.0, 10.0), 0.5)
    assert chosen is inside_best and window.inside
    with pytest.raises(NoScanWindow, match="'bolt hole' \\(0.99\\): outside_safe_region; "
                       "'bolt hole' \\(0.97\\): extends outside") as none:
        select_window([straddling, outside], hom, (0.0, 10.0, 0.0, 10.0), 0.5)
    assert none.value.code == "no_admissible_mask"
    with pytest.raises(NoScanWindow, match="no mask"):
        select_window([], hom, SAFE, 0.5)


# ---- RLE ---------------------------------------------------------------------------------------


def test_rle_is_column_major_starting_with_a_run_of_zeros() -> None:
    mask = np.array([[1, 1, 0], [0, 0, 0]], bool)
    # column by column: (1, 0), (1, 0), (0, 0); row-major would have been [0, 2, 4]
    assert rle_encode(mask) == {"size": [2, 3], "counts": [0, 1, 1, 1, 3]}
    assert rle_encode(np.array([[0, 1], [1, 1]], bool)) == {"size": [2, 2], "counts": [1, 3]}
    assert rle_encode(np.zeros((2, 2), bool)) == {"size": [2, 2], "counts": [4]}


def test_rle_round_trips_random_masks() -> None:
    rng = np.random.default_rng(7)
    for shape in [(1, 1), (3, 5), (64, 48), (17, 90)]:
        mask = rng.random(shape) < 0.4
        rle = rle_encode(mask)
        assert sum(rle["counts"]) == mask.size
        np.testing.assert_array_equal(rle_decode(rle), mask)


@pytest.mark.parametrize(("rle", "message"), [
    ({"size": [2, 2], "counts": [1, 2]}, "sum to 3, not h \\* w = 2 \\* 2 = 4"),
    ({"size": [2], "counts": [4]}, "size must be \\[h, w\\]"),
    ({"size": [2, 0], "counts": [0]}, "size must be"),
    ({"size": [2, 2], "counts": [5, -1]}, "non-negative integers"),
    ({"size": [2, 2], "counts": [True, 3]}, "non-negative integers"),
    ({"size": [2, 2], "counts": "04"}, "uncompressed RLE"),
    ([4], "not an object"),
])
def test_an_invalid_rle_is_refused_naming_what_is_wrong(rle: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        rle_decode(rle)
