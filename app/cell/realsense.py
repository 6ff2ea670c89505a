"""The Intel RealSense D435i adapter: colour and depth aligned to it, for the wrist and top cameras.

One `RealSenseCamera` per configured camera streams colour (rgb8) and depth (z16) through a
librealsense pipeline and hands out `Frame`s whose depth is re-projected onto the colour image
(`rs.align`), so a pixel of a VLM-grounded region and its depth are the same pixel. Depth is
requested at the colour size; a device that has no depth mode of that size streams its default
depth mode at the same rate, and the alignment still yields the colour stream's shape.

The device is picked by serial (the config's `serial`, or the only RealSense attached), then bound
to the pipeline with `pipeline.set_device`, the same call that binds an `rs.software_device`. That
is how the tests run this exact code against synthetic frames: in librealsense 2.59 a software
device added to a context (`add_to`) is not listed by `query_devices`, not even with the context's
`device-mask` widened to the sw-only product line, so it is handed in through the constructor.

Frames are copied out of librealsense memory before they are returned: a `Frame` never holds a
view into a buffer the library recycles. Errors:

    DeviceFault                 no complete frame within the capture timeout, stream failure,
     |                          or the configured stream mode is not offered by the device
     +-- DeviceUnreachable      no device with the serial asked for, none, or several
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
import pyrealsense2 as rs

from app.cell.config import CameraDevice
from app.cell.devices import DeviceFault, DeviceReport, DeviceUnreachable, Frame, Intrinsics

BACKEND = "realsense"


def endpoint(cfg: CameraDevice) -> str:
    """How the preflight names where this camera is reached."""
    return f"serial {cfg.serial}" if cfg.serial else "the only RealSense attached"


def _info(device: Any, key: Any) -> str | None:
    """A camera_info field of a device, or None if the device does not report it."""
    try:
        return str(device.get_info(key)) if device.supports(key) else None
    except RuntimeError:
        return None


def _describe(devices: Sequence[Any]) -> str:
    listed = [f"{_info(d, rs.camera_info.name) or 'RealSense'} "
              f"(serial {_info(d, rs.camera_info.serial_number) or '?'})" for d in devices]
    return ", ".join(listed) if listed else "none"


def select_device(devices: Sequence[Any], serial: str | None, camera: str) -> Any:
    """The device whose serial is `serial`, or the only one if `serial` is None.

    `devices` are `rs.device`s (a context's `query_devices()`, or software devices); raises
    DeviceUnreachable naming the serial asked for and every device found.
    """
    if serial is not None:
        matching = [d for d in devices if _info(d, rs.camera_info.serial_number) == serial]
        if len(matching) == 1:
            return matching[0]
        raise DeviceUnreachable(camera, f"no single RealSense with serial {serial} is attached "
                                        f"(found: {_describe(devices)})")
    if len(devices) == 1:
        return devices[0]
    if not devices:
        raise DeviceUnreachable(camera, "no RealSense is attached (found: none)")
    raise DeviceUnreachable(camera, f"{len(devices)} RealSense devices are attached and the "
                                    f"config names no serial (found: {_describe(devices)}); set "
                                    f"serial to pick one")


def _context(camera: str, context: Any | None) -> Any:
    try:
        return context if context is not None else rs.context()
    except RuntimeError as exc:
        raise DeviceUnreachable(camera, f"librealsense could not start: {exc}") from exc


def _attached(camera: str, ctx: Any) -> list[Any]:
    try:
        return list(ctx.query_devices())
    except RuntimeError as exc:
        raise DeviceUnreachable(camera, f"librealsense could not list devices: {exc}") from exc


def _stream_config(camera: str, cfg: CameraDevice, pipeline: Any, serial: str | None) -> Any:
    """Colour rgb8 at the configured mode, and z16 depth at the colour size if the device has it,
    else its default depth mode at the same rate; DeviceFault if the colour mode is not offered."""
    for depth_size in ((cfg.width, cfg.height), (0, 0)):
        config = rs.config()
        if serial:
            config.enable_device(serial)
        config.enable_stream(rs.stream.color, cfg.width, cfg.height, rs.format.rgb8, cfg.fps)
        config.enable_stream(rs.stream.depth, *depth_size, rs.format.z16, cfg.fps)
        if config.can_resolve(pipeline):
            return config
    raise DeviceFault(camera, f"the device offers no colour rgb8 {cfg.width}x{cfg.height} at "
                              f"{cfg.fps} fps together with z16 depth at {cfg.fps} fps")


def _intrinsics(profile: Any) -> Intrinsics:
    i = profile.as_video_stream_profile().get_intrinsics()
    return Intrinsics(width=int(i.width), height=int(i.height), fx=float(i.fx), fy=float(i.fy),
                      ppx=float(i.ppx), ppy=float(i.ppy), model=str(i.model.name),
                      coeffs=tuple(float(c) for c in i.coeffs))


class RealSenseCamera:
    """A streaming D435i (or any RealSense with colour + depth), as the `Camera` port."""

    def __init__(self, name: str, cfg: CameraDevice, *, context: Any | None = None,
                 device: Any | None = None,
                 capture_timeout_s: float | None = None) -> None:
        """Select the device (`device` if given, else by serial in `context`, default a new
        `rs.context()`), and start colour + depth streaming; raises DeviceFault or
        DeviceUnreachable."""
        timeout = cfg.capture_timeout_s if capture_timeout_s is None else capture_timeout_s
        if timeout <= 0:
            raise ValueError("capture_timeout_s must be positive")
        self.name, self.cfg = name, cfg
        self.capture_timeout_s = timeout
        self._streaming = False
        ctx = _context(name, context)
        candidates = [device] if device is not None else _attached(name, ctx)
        self.device = select_device(candidates, cfg.serial, name)
        self.serial = _info(self.device, rs.camera_info.serial_number)
        try:
            self._pipeline = rs.pipeline(ctx)
            self._pipeline.set_device(self.device)
            config = _stream_config(name, cfg, self._pipeline, self.serial)
            profile = self._pipeline.start(config)
        except RuntimeError as exc:
            if isinstance(exc, DeviceFault):
                raise
            raise DeviceFault(name, f"could not start streaming from {endpoint(cfg)}: {exc}") \
                from exc
        self._streaming = True
        try:
            self.depth_scale_m = float(profile.get_device().first_depth_sensor().get_depth_scale())
            self.intrinsics = _intrinsics(profile.get_stream(rs.stream.color))
            self.depth_intrinsics = _intrinsics(profile.get_stream(rs.stream.depth))
        except RuntimeError as exc:
            self.close()
            raise DeviceFault(name, f"could not read the depth scale and intrinsics: {exc}") \
                from exc
        self._align = rs.align(rs.stream.color)

    def capture(self) -> Frame:
        """The next complete colour + aligned depth pair; DeviceFault if none arrives within
        the capture timeout (framesets missing either stream are skipped while waiting)."""
        if not self._streaming:
            raise DeviceFault(self.name, "the camera is closed")
        deadline = time.monotonic() + self.capture_timeout_s
        while True:
            remaining_ms = int((deadline - time.monotonic()) * 1000)
            if remaining_ms <= 0:
                raise DeviceFault(self.name, f"no colour + depth frame within "
                                             f"{self.capture_timeout_s:g} s", code="timeout")
            try:
                ok, frames = self._pipeline.try_wait_for_frames(remaining_ms)
                if not ok:
                    continue
                aligned = self._align.process(frames)
                color, depth = aligned.get_color_frame(), aligned.get_depth_frame()
            except RuntimeError as exc:
                raise DeviceFault(self.name, f"streaming failed: {exc}") from exc
            if color and depth:
                return self._frame(color, depth)

    def _frame(self, color: Any, depth: Any) -> Frame:
        rgb = np.array(np.asanyarray(color.get_data()), dtype=np.uint8, copy=True)
        z = np.array(np.asanyarray(depth.get_data()), dtype=np.uint16, copy=True)
        shape = (self.intrinsics.height, self.intrinsics.width)
        if rgb.shape != (*shape, 3) or z.shape != shape:
            raise DeviceFault(self.name, f"frame shapes colour {rgb.shape} / depth {z.shape} do "
                                         f"not match the {shape[1]}x{shape[0]} colour stream")
        return Frame(color=rgb, depth=z, depth_scale_m=self.depth_scale_m,
                     intrinsics=self.intrinsics, timestamp_ms=float(color.get_timestamp()),
                     frame_number=int(color.get_frame_number()))

    def close(self) -> None:
        """Stop streaming (idempotent)."""
        if self._streaming:
            self._streaming = False
            # a device lost mid-stream leaves the pipeline stopped already: nothing to release
            with contextlib.suppress(RuntimeError):
                self._pipeline.stop()

    def __enter__(self) -> RealSenseCamera:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def probe(name: str, cfg: CameraDevice, *, context: Any | None = None,
          device: Any | None = None) -> DeviceReport:
    """Find the camera, read its name, serial, firmware and USB type, and check that it offers
    the configured stream modes, without streaming; never raises."""
    where = endpoint(cfg)
    try:
        ctx = _context(name, context)
        candidates = [device] if device is not None else _attached(name, ctx)
        found = select_device(candidates, cfg.serial, name)
    except DeviceFault as exc:
        return DeviceReport(device=name, backend=BACKEND, endpoint=where, ok=False,
                            state="unreachable", detail=str(exc))
    extra = {key: value for key, value in (
        ("name", _info(found, rs.camera_info.name)),
        ("serial", _info(found, rs.camera_info.serial_number)),
        ("usb_type", _info(found, rs.camera_info.usb_type_descriptor)),
        ("product_line", _info(found, rs.camera_info.product_line)),
    ) if value is not None}
    version = _info(found, rs.camera_info.firmware_version)
    try:
        pipeline = rs.pipeline(ctx)
        pipeline.set_device(found)
        _stream_config(name, cfg, pipeline, extra.get("serial"))
    except (DeviceFault, RuntimeError) as exc:
        return DeviceReport(device=name, backend=BACKEND, endpoint=where, ok=False,
                            state="misconfigured", version=version, detail=str(exc), extra=extra)
    usb = f", USB {extra['usb_type']}" if "usb_type" in extra else ""
    return DeviceReport(device=name, backend=BACKEND, endpoint=where, ok=True, state="ready",
                        version=version,
                        detail=f"{extra.get('name', 'RealSense')} serial "
                               f"{extra.get('serial', '?')}{usb}; colour {cfg.width}x"
                               f"{cfg.height} at {cfg.fps} fps with depth", extra=extra)
