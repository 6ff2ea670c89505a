"""Which handlers a worker runs on a configured cell: the simulated ones, or the real adapters.

`cell_handlers(role, cell, container)` reads each device's backend from the cell configuration:

- robot = manipulator + wrist_camera + top_camera + vla -> `CellRobot` (xArm, RealSense, openpi);
- profiler = measurement_arm + profiler -> `CellProfiler` (xArm, LJ-X8000);
- model = vlm -> `VlmModels` on the configured OpenAI-compatible server.

A role whose devices are all `sim` gets the simulated handlers, unchanged. A role mixing sim and
real devices cannot work (a simulated camera cannot see the part a real arm holds, a simulated
policy cannot move it) and is refused with a ValueError naming the devices; the one optional
device is the top camera, needed only when the VLA's `image_keys` use it.

Devices are connected lazily, on the first command that needs them, so a worker starts (and
heartbeats) before the cell is powered; an unreachable device then fails that command as
ActionFailed, and the next command tries to connect again.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

from app.cell.config import ArmDevice, CameraDevice, CellConfig, Pose
from app.cell.devices import Arm, Camera, DeviceUnreachable, Frame, PoseLog
from app.workers.runner import Handler

if TYPE_CHECKING:
    from app.bootstrap import Container

ROLE_DEVICES = {"robot": ("manipulator", "wrist_camera", "top_camera", "vla"),
                "profiler": ("measurement_arm", "profiler"), "model": ("vlm",)}


class OnDemandArm:
    """An xArm that opens its session (and runs the enable sequence) on first use.

    After the connection is lost the session is dropped, so the next command reconnects; a
    controller error is never cleared here (`XArm.connect` refuses to enable over one).
    """

    def __init__(self, name: str, cfg: ArmDevice) -> None:
        from app.cell.xarm import XArm

        self.name = name
        self._arm = XArm(name, cfg)
        self._connected = False
        self._lock = threading.Lock()

    def _ready(self) -> Arm:
        with self._lock:
            if not self._connected:
                self._arm.connect()
                self._connected = True
        return self._arm

    def _call(self, action: Callable[[Arm], Pose | None]) -> Pose | None:
        try:
            return action(self._ready())
        except DeviceUnreachable:
            self.close()
            raise

    def move_to(self, pose: Pose, *, speed_mm_s: float | None = None) -> None:
        """See `Arm.move_to`."""
        self._call(lambda arm: arm.move_to(pose, speed_mm_s=speed_mm_s))

    def position(self) -> Pose:
        """See `Arm.position`."""
        pose = self._call(lambda arm: arm.position())
        assert pose is not None
        return pose

    def grip(self, closed: bool) -> None:
        """See `Arm.grip`."""
        self._call(lambda arm: arm.grip(closed))

    def pose_log(self) -> PoseLog:
        """See `SweepArm.pose_log` (the session is opened first)."""
        self._ready()
        return self._arm.pose_log()

    def output_at(self, io: int, value: int, pose: Pose, radius_mm: float) -> None:
        """See `SweepArm.output_at`."""
        self._call(lambda arm: self._arm.output_at(io, value, pose, radius_mm))

    def set_output(self, io: int, value: int) -> None:
        """See `SweepArm.set_output`."""
        self._call(lambda arm: self._arm.set_output(io, value))

    def stop(self) -> None:
        """See `Arm.stop`."""
        self._call(lambda arm: arm.stop())

    def close(self) -> None:
        """Release the session (idempotent); the next call reconnects."""
        with self._lock:
            self._connected = False
            self._arm.close()


class OnDemandCamera:
    """A camera built (and streaming) from its first capture; dropped again when it is lost."""

    def __init__(self, name: str, open_camera: Callable[[], Camera]) -> None:
        self.name, self._open = name, open_camera
        self._camera: Camera | None = None
        self._lock = threading.Lock()

    @property
    def serial(self) -> str | None:
        """The device serial once streaming, else None."""
        return getattr(self._camera, "serial", None)

    def capture(self) -> Frame:
        """See `Camera.capture`."""
        with self._lock:
            if self._camera is None:
                self._camera = self._open()
            camera = self._camera
        try:
            return camera.capture()
        except DeviceUnreachable:
            self.close()
            raise

    def close(self) -> None:
        """Stop streaming (idempotent)."""
        with self._lock:
            camera, self._camera = self._camera, None
        if camera is not None:
            camera.close()


def realsense(name: str, cfg: CameraDevice, device: Any | None = None) -> OnDemandCamera:
    """A RealSense camera that starts streaming on its first capture; `device` (an `rs.device`
    already opened, such as a software or playback device) is used instead of the one found by
    serial."""
    def open_camera() -> Camera:
        from app.cell.realsense import RealSenseCamera

        return RealSenseCamera(name, cfg, device=device)
    return OnDemandCamera(name, open_camera)


def _check_role(role: str, cell: CellConfig) -> bool:
    """True when the role's devices are all real; False when all sim; ValueError if mixed."""
    backends = cell.backends()
    names = list(ROLE_DEVICES[role])
    if role == "robot" and "top" not in cell.devices.vla.image_keys.values():
        names.remove("top_camera")   # unused by the policy: either backend is harmless
    sim = [n for n in names if backends[n] == "sim"]
    real = [n for n in names if backends[n] != "sim"]
    if sim and real:
        raise ValueError(f"the {role} role mixes simulated devices ({', '.join(sim)}) with real "
                         f"ones ({', '.join(f'{n}: {backends[n]}' for n in real)}); switch all "
                         f"of {', '.join(names)} to their real backends, or all to sim")
    return bool(real)


def cell_handlers(role: str, cell: CellConfig, container: Container, *,
                  camera_devices: Mapping[str, Any] | None = None) -> dict[str, Handler]:
    """The handlers of a role on the cell's configured backends (connecting nothing yet).

    `camera_devices` maps a camera's name (`wrist_camera`, `top_camera`) to an `rs.device` to
    stream from instead of looking it up by serial: librealsense does not list software or
    playback devices, so a process that feeds one hands it in here.
    """
    devices = dict(camera_devices or {})
    unknown = sorted(set(devices) - {"wrist_camera", "top_camera"})
    if unknown:
        raise ValueError(f"camera_devices names {', '.join(unknown)}; the cameras are "
                         "wrist_camera and top_camera")
    if role not in ROLE_DEVICES:
        from app.workers.main import handlers_for

        return handlers_for(role, container)   # the notifier's error, or an unknown role's
    if not _check_role(role, cell):
        from app.workers.main import handlers_for

        return handlers_for(role, container, "sim")
    d = cell.devices
    if role == "robot":
        from app.cell.openpi import OpenPiClient
        from app.cell.robot import CellRobot

        uses_top = "top" in d.vla.image_keys.values()
        top = realsense("top_camera", d.top_camera, devices.get("top_camera")) \
            if uses_top else None
        catalog = container.catalog
        return CellRobot(cell, OnDemandArm("manipulator", d.manipulator),
                         realsense("wrist_camera", d.wrist_camera, devices.get("wrist_camera")),
                         top,
                         OpenPiClient(d.vla, name="vla"), container.blobs,
                         family_of=lambda rev: catalog.get(rev).spec.family,
                         settle_s=d.wrist_camera.settle_s,
                         flush_frames=d.wrist_camera.flush_frames).handlers()
    if role == "profiler":
        from app.cell.ljx import LjxProfiler
        from app.cell.profiler import CellProfiler

        catalog = container.catalog

        def face_centre(revision: str, region: str) -> tuple[float, float]:
            r = catalog.index(revision).regions[region]
            return 0.5 * r.size_u_mm, 0.5 * r.size_v_mm

        return CellProfiler(cell, OnDemandArm("measurement_arm", d.measurement_arm),
                            LjxProfiler("profiler", d.profiler), container.blobs,
                            face_centre=face_centre,
                            z_offset_mm=cell.poses.scan.z_offset_mm,
                            u_offset_mm=cell.poses.scan.u_offset_mm,
                            pose_smoothing_s=cell.poses.scan.pose_smoothing_s).handlers()
    from app.workers.vlm import VlmModels

    models = VlmModels.from_device(d.vlm, container.blobs, container.catalog)
    models.union = container.settings.grounder == "union"
    return models.handlers()
