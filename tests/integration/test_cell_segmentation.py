"""The segmentation client over real HTTP against the fake segmenter of tests/fakes: masks of
synthetic shapes come back decoded and validated, faults are retried or named, the probe reports
the service, and a mask becomes a scan window through the cell's homography."""

from __future__ import annotations

import base64
from collections.abc import Iterator
from typing import Any

import cv2
import httpx
import numpy as np
import pytest

from app.cell.config import Homography, SegmenterDevice
from app.cell.devices import DeviceFault, DeviceUnreachable
from app.cell.scan_window import select_window
from app.cell.segmentation import SegmentationClient, encode_png, probe
from app.processes import free_port
from tests.fakes.segmentation_server import (
    MODEL,
    VERSION,
    BadCounts,
    Disc,
    Fail,
    FakeSegmenter,
    Hang,
    Malformed,
    Rect,
    WrongRleSize,
    fake_segmenter,
)

H, W = 120, 160
HOLE, WEAK_HOLE = Disc(60.0, 50.0, 18.0, 0.93), Disc(130.0, 90.0, 10.0, 0.42)
FACE = Rect(10, 20, 99, 109, 0.88)
SHAPES = {"bolt hole": [HOLE, WEAK_HOLE], "top face": [FACE]}


@pytest.fixture(scope="module")
def server() -> Iterator[FakeSegmenter]:
    with fake_segmenter(SHAPES) as fake:
        yield fake


@pytest.fixture
def delays() -> list[float]:
    return []


@pytest.fixture
def segmenter(server: FakeSegmenter, delays: list[float]) -> Iterator[SegmentationClient]:
    cfg = SegmenterDevice(backend="http", url=server.url, timeout_s=5.0)
    with SegmentationClient(cfg, max_retries=2, backoff_s=0.1, sleep=delays.append) as client:
        yield client


@pytest.fixture
def image() -> np.ndarray:
    rng = np.random.default_rng(3)
    return rng.integers(0, 256, (H, W, 3), dtype=np.uint8)


def test_the_masks_of_known_prompts_come_back_decoded_best_score_first(
        segmenter: SegmentationClient, server: FakeSegmenter, image: np.ndarray) -> None:
    result = segmenter.segment(image, ["top face", "bolt hole"], min_score=0.3)
    assert result.model == MODEL
    assert [(m.prompt, m.score) for m in result.masks] == [
        ("bolt hole", 0.93), ("top face", 0.88), ("bolt hole", 0.42)]
    np.testing.assert_array_equal(result.masks[0].mask, HOLE.mask(H, W))
    np.testing.assert_array_equal(result.masks[1].mask, FACE.mask(H, W))
    assert result.masks[1].bbox == (10.0, 20.0, 100.0, 110.0)
    assert server.requests[-1]["prompts"] == ["top face", "bolt hole"]


def test_min_score_is_sent_and_an_unknown_prompt_has_no_mask(
        segmenter: SegmentationClient, server: FakeSegmenter, image: np.ndarray) -> None:
    result = segmenter.segment(image, ["bolt hole", "thread"], min_score=0.5)
    assert [(m.prompt, m.score) for m in result.masks] == [("bolt hole", 0.93)]
    assert server.requests[-1]["min_score"] == 0.5


def test_the_image_travels_as_a_png_data_url_of_the_same_pixels(
        segmenter: SegmentationClient, server: FakeSegmenter, image: np.ndarray) -> None:
    segmenter.segment(image, ["bolt hole"])
    head, _, data = server.requests[-1]["image"].partition(",")
    assert head == "data:image/png;base64"
    decoded = cv2.imdecode(np.frombuffer(base64.b64decode(data), np.uint8), cv2.IMREAD_COLOR)
    np.testing.assert_array_equal(decoded[:, :, ::-1], image)    # OpenCV decodes to BGR


def test_encode_png_writes_grey_and_rgba_images_opencv_reads_back() -> None:
    rng = np.random.default_rng(5)
    grey = rng.integers(0, 256, (9, 13), dtype=np.uint8)
    rgba = rng.integers(0, 256, (7, 5, 4), dtype=np.uint8)
    back = cv2.imdecode(np.frombuffer(encode_png(grey), np.uint8), cv2.IMREAD_UNCHANGED)
    np.testing.assert_array_equal(back, grey)
    back = cv2.imdecode(np.frombuffer(encode_png(rgba), np.uint8), cv2.IMREAD_UNCHANGED)
    np.testing.assert_array_equal(back, rgba[:, :, [2, 1, 0, 3]])
    with pytest.raises(ValueError, match="uint8"):
        encode_png(np.zeros((4, 4), np.float32))


def test_a_503_is_retried_with_backoff_then_answered(
        segmenter: SegmentationClient, server: FakeSegmenter, image: np.ndarray,
        delays: list[float]) -> None:
    server.inject(Fail(503), Fail(503))
    before = len(server.requests)
    result = segmenter.segment(image, ["bolt hole"])
    assert [m.score for m in result.masks] == [0.93]
    assert len(server.requests) - before == 3 and delays == [0.1, 0.2]


def test_a_503_that_persists_raises_with_the_status_and_the_problem_detail(
        segmenter: SegmentationClient, server: FakeSegmenter, image: np.ndarray) -> None:
    server.inject(Fail(503, "the model is loading"), Fail(503), Fail(503))
    with pytest.raises(DeviceFault, match="HTTP 503: Service unavailable: the model is loading"
                       ) as raised:
        segmenter.segment(image, ["bolt hole"])
    assert raised.value.code == 503 and raised.value.device == "segmenter"


def test_a_client_error_is_not_retried(segmenter: SegmentationClient, server: FakeSegmenter,
                                       image: np.ndarray) -> None:
    server.inject(Fail(422, "prompts: too many"))
    before = len(server.requests)
    with pytest.raises(DeviceFault, match="HTTP 422: Error: prompts: too many") as raised:
        segmenter.segment(image, ["bolt hole"])
    assert raised.value.code == 422 and len(server.requests) - before == 1


@pytest.mark.parametrize(("fault", "message"), [
    pytest.param(Malformed(), "the answer is not JSON", id="malformed-body"),
    pytest.param(Malformed('{"masks": []}'), "needs a string 'model'", id="no-model"),
    pytest.param(WrongRleSize(), rf"masks\[0\].rle.size \[{H + 1}, {W}\] is not the image's "
                                 rf"\[h, w\] = \[{H}, {W}\]", id="wrong-rle-size"),
    pytest.param(BadCounts(), rf"masks\[0\].rle.counts sum to {H * W - 1}, not h \* w",
                 id="bad-counts"),
])
def test_an_answer_that_breaks_the_contract_raises_naming_what(
        segmenter: SegmentationClient, server: FakeSegmenter, image: np.ndarray,
        fault: Any, message: str) -> None:
    server.inject(fault)
    with pytest.raises(DeviceFault, match=message):
        segmenter.segment(image, ["bolt hole"])


def good_mask(**override: Any) -> dict[str, Any]:
    rle = {"size": [2, 2], "counts": [1, 3]}
    return {"prompt": "bolt hole", "score": 0.9, "bbox": [0, 0, 2, 2], "rle": rle} | override


@pytest.mark.parametrize(("mask", "message"), [
    pytest.param(good_mask(score=1.2), r"masks\[0\].score must be a number in \[0, 1\]",
                 id="score-above-one"),
    pytest.param(good_mask(score=True), "score must be a number", id="score-bool"),
    pytest.param(good_mask(score=0.2), "below the min_score 0.5", id="score-below-min"),
    pytest.param(good_mask(prompt="nut"), "'nut' is not one of the prompts sent", id="prompt"),
    pytest.param(good_mask(bbox=[0, 0, 3, 2]), "is not an ordered box inside the 2 x 2",
                 id="bbox-outside"),
    pytest.param(good_mask(bbox=[1, 0, 0, 2]), "not an ordered box", id="bbox-unordered"),
    pytest.param(good_mask(bbox=[0, 0, 2]), r"bbox must be \[x0, y0, x1, y1\]", id="bbox-short"),
    pytest.param(good_mask(rle="xyz"), r"masks\[0\].rle is not an object", id="rle-string"),
])
def test_each_field_of_a_mask_is_validated(mask: dict[str, Any], message: str) -> None:
    answer = {"model": "m", "masks": [mask]}
    transport = httpx.MockTransport(lambda request: httpx.Response(200, json=answer))
    cfg = SegmenterDevice(backend="http", url="http://segmenter.invalid")
    with SegmentationClient(cfg, transport=transport) as client, \
            pytest.raises(DeviceFault, match=message):
        client.segment(np.zeros((2, 2, 3), np.uint8), ["bolt hole"])


def test_a_hang_past_the_timeout_raises_device_unreachable_naming_the_timeout(
        server: FakeSegmenter, image: np.ndarray) -> None:
    server.inject(Hang(10.0))
    cfg = SegmenterDevice(backend="http", url=server.url, timeout_s=0.3)
    with SegmentationClient(cfg, max_retries=0) as client, \
            pytest.raises(DeviceUnreachable, match="timeout after 1 attempt"):
        client.segment(image, ["bolt hole"])


def test_a_segmenter_nobody_listens_on_raises_device_unreachable_naming_the_url(
        image: np.ndarray, delays: list[float]) -> None:
    url = f"http://127.0.0.1:{free_port()}"
    cfg = SegmenterDevice(backend="http", url=url, timeout_s=2.0)
    with SegmentationClient(cfg, max_retries=1, sleep=delays.append) as client, \
            pytest.raises(DeviceUnreachable, match=f"cannot reach {url}/v1/segment"):
        client.segment(image, ["bolt hole"])
    assert delays == [0.25]


def test_bad_arguments_are_refused_before_anything_is_sent(
        segmenter: SegmentationClient, image: np.ndarray) -> None:
    with pytest.raises(ValueError, match="prompts"):
        segmenter.segment(image, [])
    with pytest.raises(ValueError, match="min_score"):
        segmenter.segment(image, ["bolt hole"], min_score=1.5)
    with pytest.raises(ValueError, match="needs the service's URL"):
        SegmentationClient(SegmenterDevice())


# ---- preflight -------------------------------------------------------------------------------


def test_the_probe_reports_the_served_model_and_version(server: FakeSegmenter) -> None:
    report = probe("segmenter", SegmenterDevice(backend="http", url=server.url))
    assert report.ok and report.state == "ready" and report.version == VERSION
    assert report.extra == {"model": MODEL} and report.endpoint == server.url


def test_the_probe_of_an_unreachable_segmenter_names_the_health_url() -> None:
    url = f"http://127.0.0.1:{free_port()}"
    report = probe("segmenter", SegmenterDevice(backend="http", url=url, timeout_s=60))
    assert not report.ok and report.state == "unreachable"
    assert f"{url}/v1/health" in report.detail and "ConnectError" in report.detail


def test_the_probe_reports_an_error_status_and_a_malformed_health_answer() -> None:
    cfg = SegmenterDevice(backend="http", url="http://segmenter.invalid")
    loading = httpx.MockTransport(lambda r: httpx.Response(
        503, json={"title": "Service unavailable", "detail": "loading weights", "status": 503}))
    report = probe("segmenter", cfg, transport=loading)
    assert not report.ok and report.state == "error 503" and "loading weights" in report.detail
    odd = httpx.MockTransport(lambda r: httpx.Response(200, json={"status": "ok"}))
    report = probe("segmenter", cfg, transport=odd)
    assert not report.ok and report.state == "malformed" and "'model'" in report.detail


def test_the_probe_of_a_cell_without_a_segmenter_reports_it_offline() -> None:
    assert probe("segmenter", SegmenterDevice()).state == "not configured"
    assert probe("segmenter", SegmenterDevice(backend="sim")).state == "simulated"


# ---- mask -> scan window, end to end ---------------------------------------------------------


def test_a_segmented_hole_becomes_a_scan_window_through_the_cells_homography(
        segmenter: SegmentationClient, image: np.ndarray) -> None:
    homography = Homography(matrix=((0.25, 0.0, 300.0), (0.0, 0.25, -15.0), (0.0, 0.0, 1.0)))
    result = segmenter.segment(image, ["bolt hole"], min_score=0.3)
    safe = (300.0, 330.0, -15.0, 5.0)      # excludes the weak hole at x = 332.5 mm
    chosen, window = select_window(result.masks, homography, safe, margin_mm=1.0)
    assert chosen.score == 0.93
    cx, cy, r = 300.0 + 0.25 * HOLE.cu, -15.0 + 0.25 * HOLE.cv, 0.25 * HOLE.r
    assert window.u_range_mm == pytest.approx((cx - r - 1.0, cx + r + 1.0), abs=0.25)
    assert window.v_range_mm == pytest.approx((cy - r - 1.0, cy + r + 1.0), abs=0.25)
    assert not window.clipped and window.inside
