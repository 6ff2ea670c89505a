"""A RealSense D435i made of librealsense's own software device, fed with synthetic frames.

The adapter under test talks to it through the real pyrealsense2 pipeline, syncer and align
blocks, exactly as to a camera on USB; only the sensor end is ours. Built as in librealsense's
`software-device` example: one software sensor per stream, each declaring its video stream with
intrinsics, the depth sensor declaring its depth units, frames injected with `on_video_frame`.
Error injection: a frame pair may be fed without its depth (or colour) half, or not at all.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyrealsense2 as rs


@dataclass(frozen=True)
class StreamModel:
    """One synthetic stream: size in pixels and pinhole intrinsics (pixels)."""

    width: int
    height: int
    fx: float
    fy: float
    ppx: float
    ppy: float
    model: rs.distortion = rs.distortion.none
    coeffs: tuple[float, float, float, float, float] = (0.0, 0.0, 0.0, 0.0, 0.0)

    def intrinsics(self) -> rs.intrinsics:
        """As librealsense declares them."""
        i = rs.intrinsics()
        i.width, i.height = self.width, self.height
        i.fx, i.fy, i.ppx, i.ppy = self.fx, self.fy, self.ppx, self.ppy
        i.model, i.coeffs = self.model, list(self.coeffs)
        return i


class SoftwareD435i:
    """A software device with a depth (z16) and a colour (rgb8) sensor."""

    def __init__(self, *, color: StreamModel, depth: StreamModel, fps: int = 30,
                 depth_units_m: float = 0.001, serial: str = "SW-D435I-0001",
                 firmware: str = "5.16.0.1", usb_type: str = "3.2") -> None:
        self.color_model, self.depth_model, self.fps = color, depth, fps
        self.depth_units_m = depth_units_m
        self.device = rs.software_device()
        for key, value in ((rs.camera_info.name, "Intel RealSense D435I (software)"),
                           (rs.camera_info.serial_number, serial),
                           (rs.camera_info.firmware_version, firmware),
                           (rs.camera_info.usb_type_descriptor, usb_type)):
            self.device.register_info(key, value)
        self._depth_sensor = self.device.add_sensor("Stereo Module")
        self._depth_profile = self._depth_sensor.add_video_stream(
            self._stream(rs.stream.depth, rs.format.z16, 2, depth, uid=0), True)
        self._depth_sensor.add_read_only_option(rs.option.depth_units, depth_units_m)
        self._color_sensor = self.device.add_sensor("RGB Camera")
        self._color_profile = self._color_sensor.add_video_stream(
            self._stream(rs.stream.color, rs.format.rgb8, 3, color, uid=1), True)
        identity = rs.extrinsics()
        identity.rotation, identity.translation = [1, 0, 0, 0, 1, 0, 0, 0, 1], [0, 0, 0]
        self._depth_profile.register_extrinsics_to(self._color_profile, identity)
        self.device.create_matcher(rs.matchers.dlr_c)
        self._fed: list[np.ndarray] = []   # the pixels stay alive while librealsense uses them

    def _stream(self, kind: rs.stream, fmt: rs.format, bpp: int, m: StreamModel,
                uid: int) -> rs.video_stream:
        s = rs.video_stream()
        s.type, s.index, s.uid, s.fmt, s.bpp = kind, 0, uid, fmt, bpp
        s.width, s.height, s.fps = m.width, m.height, self.fps
        s.intrinsics = m.intrinsics()
        return s

    def feed(self, number: int, color: np.ndarray | None, depth: np.ndarray | None) -> None:
        """Inject frame `number` of each stream given (None drops that half of the pair)."""
        timestamp_ms = number * 1000.0 / self.fps
        if depth is not None:
            self._inject(self._depth_sensor, self._depth_profile, depth.astype(np.uint16), 2,
                         number, timestamp_ms)
        if color is not None:
            self._inject(self._color_sensor, self._color_profile, color.astype(np.uint8), 3,
                         number, timestamp_ms)

    def _inject(self, sensor: rs.software_sensor, profile: rs.stream_profile,
                pixels: np.ndarray, bpp: int, number: int, timestamp_ms: float) -> None:
        pixels = np.ascontiguousarray(pixels)
        self._fed = [*self._fed[-7:], pixels]
        f = rs.software_video_frame()
        f.pixels, f.bpp, f.stride = pixels, bpp, pixels.shape[1] * bpp
        f.timestamp, f.frame_number = timestamp_ms, number
        f.domain = rs.timestamp_domain.hardware_clock
        f.profile = profile.as_video_stream_profile()
        if sensor is self._depth_sensor:
            f.depth_units = self.depth_units_m
        sensor.on_video_frame(f)
