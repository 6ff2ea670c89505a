"""The RealSense adapter against librealsense's software device: the real pipeline, syncer and
align blocks of pyrealsense2, fed with synthetic colour and depth frames of known content."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pyrealsense2 as rs
import pytest

from app.cell.config import CameraDevice
from app.cell.devices import DeviceFault, DeviceUnreachable
from app.cell.realsense import RealSenseCamera, probe, select_device
from tests.fakes.realsense import SoftwareD435i, StreamModel

W, H, FPS = 96, 72, 30
UNITS_M = 0.0001                      # 0.1 mm per depth count, as a D435i in high-accuracy mode
COLOR = StreamModel(W, H, fx=80.5, fy=81.0, ppx=47.25, ppy=35.75)
DISTORTED = StreamModel(W, H, fx=78.5, fy=79.0, ppx=48.25, ppy=36.75,
                        model=rs.distortion.inverse_brown_conrady,
                        coeffs=(0.0125, -0.025, 0.001, 0.002, 0.00625))
DEPTH_64x48 = StreamModel(64, 48, fx=53.0, fy=53.0, ppx=31.5, ppy=23.5)
SERIAL = "SW-D435I-0001"


def colour_pattern(n: int) -> np.ndarray:
    """A different RGB pattern per frame number: gradients plus the number."""
    v, u = np.mgrid[0:H, 0:W]
    return np.stack([(u * 2 + n) % 256, (v * 3 + 7 * n) % 256,
                     (u + v + 11 * n) % 256], axis=-1).astype(np.uint8)


def depth_ramp(n: int) -> np.ndarray:
    """Depth counts rising along u (a tilted plane 0.3 m away), shifted by the frame number."""
    u = np.arange(W, dtype=np.uint16)
    return np.tile(3000 + 10 * u + n, (H, 1)).astype(np.uint16)


def assert_aligned_equal(aligned: np.ndarray, fed: np.ndarray) -> None:
    """Same intrinsics, identity extrinsics: the re-projection puts each fed depth back on its
    pixel, up to rs.align's rounding at pixel edges (a few holes, 0 = no depth, and a few
    pixels taking their u-neighbour's value, one ramp step of 10 counts away)."""
    filled = aligned > 0
    assert filled.mean() > 0.9
    got, want = aligned[filled].astype(int), fed[filled].astype(int)
    assert np.all(np.abs(got - want) <= 10)
    assert np.mean(got == want) > 0.99
    assert np.all(got % 10 == want % 10)    # the frame's own ramp: its offset is n mod 10


def camera_config(**overrides: object) -> CameraDevice:
    return CameraDevice.model_validate({"backend": "realsense", "width": W, "height": H,
                                        "fps": FPS, **overrides})


@pytest.fixture(scope="module")
def same_size() -> SoftwareD435i:
    """Depth and colour of one size, from one optical centre: alignment maps pixel to pixel."""
    return SoftwareD435i(color=COLOR, depth=COLOR, fps=FPS, depth_units_m=UNITS_M, serial=SERIAL)


@pytest.fixture(scope="module")
def camera(same_size: SoftwareD435i) -> Iterator[RealSenseCamera]:
    # a generous deadline for the captures that succeed (librealsense matches the pairs on its
    # own threads); the timeout test shortens it for itself
    cam = RealSenseCamera("wrist_camera", camera_config(serial=SERIAL), device=same_size.device,
                          capture_timeout_s=10.0)
    yield cam
    cam.close()


def test_captures_each_fed_pair_in_order_with_its_colour_and_depth(
        same_size: SoftwareD435i, camera: RealSenseCamera) -> None:
    numbers = []
    for n in range(1, 6):
        same_size.feed(n, colour_pattern(n), depth_ramp(n))
        frame = camera.capture()
        numbers.append(frame.frame_number)
        np.testing.assert_array_equal(frame.color, colour_pattern(n))
        assert frame.depth is not None
        assert frame.depth.dtype == np.uint16 and frame.depth.shape == (H, W)
        assert_aligned_equal(frame.depth, depth_ramp(n))
        assert frame.timestamp_ms == pytest.approx(n * 1000.0 / FPS, abs=1e-3)
    assert numbers == [1, 2, 3, 4, 5]


def test_frames_are_copies_not_views_of_librealsense_buffers(
        same_size: SoftwareD435i, camera: RealSenseCamera) -> None:
    same_size.feed(20, colour_pattern(20), depth_ramp(20))
    first = camera.capture()
    assert first.color.flags.owndata and first.depth is not None and first.depth.flags.owndata
    for n in range(21, 24):
        same_size.feed(n, colour_pattern(n), depth_ramp(n))
        camera.capture()
    np.testing.assert_array_equal(first.color, colour_pattern(20))
    assert_aligned_equal(first.depth, depth_ramp(20))


def test_reports_the_depth_scale_set_on_the_depth_sensor(camera: RealSenseCamera) -> None:
    assert camera.depth_scale_m == pytest.approx(UNITS_M, rel=1e-6)


def test_a_pair_missing_its_depth_is_skipped_and_the_next_complete_one_returned(
        same_size: SoftwareD435i, camera: RealSenseCamera) -> None:
    same_size.feed(40, colour_pattern(40), None)
    same_size.feed(41, colour_pattern(41), depth_ramp(41))
    frame = camera.capture()
    assert frame.frame_number == 41
    np.testing.assert_array_equal(frame.color, colour_pattern(41))


def test_capture_times_out_as_a_device_fault_when_no_frame_arrives(
        camera: RealSenseCamera) -> None:
    camera.capture_timeout_s = 0.5
    try:
        with pytest.raises(DeviceFault,
                           match=r"wrist_camera: no colour \+ depth frame within 0.5 s"):
            camera.capture()
    finally:
        camera.capture_timeout_s = 10.0


@pytest.fixture(scope="module")
def other_size() -> Iterator[tuple[SoftwareD435i, RealSenseCamera]]:
    """Depth at 64x48 only, colour at 96x72 with lens distortion: the top-camera case."""
    device = SoftwareD435i(color=DISTORTED, depth=DEPTH_64x48, fps=FPS, depth_units_m=0.001,
                           serial="SW-2")
    with RealSenseCamera("top_camera", camera_config(), device=device.device,
                         capture_timeout_s=10.0) as cam:
        yield device, cam


def test_depth_of_another_size_is_aligned_to_the_colour_stream(
        other_size: tuple[SoftwareD435i, RealSenseCamera]) -> None:
    device, cam = other_size
    assert (cam.depth_intrinsics.width, cam.depth_intrinsics.height) == (64, 48)
    device.feed(1, colour_pattern(1), np.full((48, 64), 450, np.uint16))
    frame = cam.capture()
    assert frame.depth is not None and frame.depth.shape == (H, W) == frame.color.shape[:2]
    np.testing.assert_array_equal(frame.color, colour_pattern(1))
    # a fronto-parallel plane 0.45 m away keeps its depth wherever it lands; holes read 0
    covered = frame.depth[frame.depth > 0]
    assert covered.size > 0.9 * H * W
    assert set(np.unique(covered).tolist()) == {450}


def test_reports_the_declared_colour_intrinsics(
        other_size: tuple[SoftwareD435i, RealSenseCamera]) -> None:
    device, cam = other_size
    device.feed(2, colour_pattern(2), np.full((48, 64), 450, np.uint16))
    got = cam.capture().intrinsics
    assert got == cam.intrinsics
    assert (got.width, got.height) == (W, H)
    assert (got.fx, got.fy, got.ppx, got.ppy) == pytest.approx((78.5, 79.0, 48.25, 36.75))
    assert got.model == "inverse_brown_conrady"
    assert got.coeffs == pytest.approx(DISTORTED.coeffs)


def test_a_mode_the_device_does_not_offer_is_a_fault_naming_it(
        same_size: SoftwareD435i) -> None:
    with pytest.raises(DeviceFault, match=r"no colour rgb8 1280x720 at 30 fps"):
        RealSenseCamera("wrist_camera", camera_config(width=1280, height=720),
                        device=same_size.device)


def test_a_serial_other_than_the_devices_is_unreachable(same_size: SoftwareD435i) -> None:
    with pytest.raises(DeviceUnreachable, match=r"serial 999 .*found: .*SW-D435I-0001"):
        RealSenseCamera("wrist_camera", camera_config(serial="999"), device=same_size.device)


def test_several_devices_without_a_serial_are_refused_naming_each() -> None:
    a = SoftwareD435i(color=COLOR, depth=COLOR, serial="SW-A")
    b = SoftwareD435i(color=COLOR, depth=COLOR, serial="SW-B")
    with pytest.raises(DeviceUnreachable, match=r"2 RealSense devices .*SW-A.*SW-B.*set serial"):
        select_device([a.device, b.device], None, "top_camera")
    assert select_device([a.device, b.device], "SW-B", "top_camera") is b.device


def test_probe_reads_name_serial_firmware_and_usb_type(same_size: SoftwareD435i) -> None:
    report = probe("wrist_camera", camera_config(serial=SERIAL), device=same_size.device)
    assert report.ok and report.state == "ready"
    assert report.version == "5.16.0.1"
    assert report.extra["serial"] == SERIAL and report.extra["usb_type"] == "3.2"
    assert "Intel RealSense D435I (software)" in report.detail
    assert report.endpoint == f"serial {SERIAL}"


def test_probe_of_an_unoffered_mode_is_misconfigured(same_size: SoftwareD435i) -> None:
    report = probe("wrist_camera", camera_config(fps=90), device=same_size.device)
    assert not report.ok and report.state == "misconfigured"
    assert "at 90 fps" in report.detail and report.version == "5.16.0.1"


def test_probe_with_no_device_attached_is_unreachable_naming_the_serial() -> None:
    # this machine has no RealSense on USB: the real context lists none
    report = probe("top_camera", camera_config(serial="817612070123"))
    assert not report.ok and report.state == "unreachable"
    assert "817612070123" in report.detail and "found: none" in report.detail
    assert report.endpoint == "serial 817612070123"
    with pytest.raises(DeviceUnreachable, match="no RealSense is attached"):
        RealSenseCamera("top_camera", camera_config())
