"""What every device adapter shares: typed faults, the preflight report, and the arm and camera
interfaces the real robot and profiler handlers are written against.

An adapter turns a device's own failure (an xArm error code, an LJ-X return code, a websocket
error frame, an unreachable host) into a `DeviceFault` that names the device, the endpoint and
the device's code; the worker records it as a typed `ActionFailed` event and the episode
re-verifies with LOOK. Nothing here retries a motion.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from app.cell.config import Pose


class DeviceFault(RuntimeError):
    """A device refused or failed a request; `code` is the device's own error code if any."""

    def __init__(self, device: str, message: str, code: int | str | None = None) -> None:
        self.device, self.code = device, code
        suffix = f" (code {code})" if code is not None else ""
        super().__init__(f"{device}: {message}{suffix}")


class DeviceUnreachable(DeviceFault):
    """The device could not be reached at its configured endpoint."""


class WorkspaceViolation(DeviceFault):
    """A motion target lies outside the arm's configured safe workspace; nothing was sent."""


@dataclass(frozen=True)
class DeviceReport:
    """One device's preflight result, as `frame cell check` prints it."""

    device: str            # the config's name: manipulator, profiler, wrist_camera, ...
    backend: str
    endpoint: str
    ok: bool
    state: str             # e.g. "ready", "error 22", "unreachable", "simulated"
    version: str | None = None
    detail: str = ""
    extra: dict[str, str] = field(default_factory=dict)


class Arm(Protocol):
    """A 6-axis arm with an optional gripper; poses in the arm's base frame (mm, deg)."""

    name: str

    def move_to(self, pose: Pose, *, speed_mm_s: float | None = None) -> None:
        """Move linearly to `pose` and return when it is reached; raise DeviceFault otherwise
        (WorkspaceViolation before anything is sent if the pose is outside the workspace)."""
        ...

    def position(self) -> Pose:
        """The current TCP pose."""
        ...

    def grip(self, closed: bool) -> None:
        """Close or open the gripper."""
        ...

    def stop(self) -> None:
        """Emergency stop."""
        ...

    def close(self) -> None:
        """Release the connection."""
        ...


class PoseLog(Protocol):
    """A pose log stamped by the arm's own clock (`app/cell/xarm_realtime.py`)."""

    def start(self) -> PoseLog:
        """Begin logging."""
        ...

    def stop(self, *, await_settled: bool = True) -> tuple[np.ndarray, list[Pose]]:
        """End it: ((K,) arm-clock times s, K poses)."""
        ...


class SweepArm(Arm, Protocol):
    """The measurement arm: an arm that logs its pose on its own clock and switches a
    controller output at a point of its path (the profiler's sweep synchronisation)."""

    def pose_log(self) -> PoseLog:
        """A new, unstarted pose log."""
        ...

    def output_at(self, io: int, value: int, pose: Pose, radius_mm: float) -> None:
        """Switch controller output `io` to `value` when the TCP comes within `radius_mm` of
        `pose`'s position (armed now, fired by the controller during a later motion)."""
        ...

    def set_output(self, io: int, value: int) -> None:
        """Set controller output `io` to `value` (after the motions already queued)."""
        ...


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics of a camera stream (pixels) with its distortion model."""

    width: int
    height: int
    fx: float
    fy: float
    ppx: float
    ppy: float
    model: str = "none"
    coeffs: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True, eq=False)
class Frame:
    """One captured frame: colour (H, W, 3) uint8 RGB, and depth (H, W) uint16 aligned to it
    (metres = depth * depth_scale_m), with the colour intrinsics and the device timestamp."""

    color: np.ndarray
    depth: np.ndarray | None
    depth_scale_m: float
    intrinsics: Intrinsics
    timestamp_ms: float
    frame_number: int = 0


class Camera(Protocol):
    """A colour + depth camera."""

    name: str

    def capture(self) -> Frame:
        """The next frame; DeviceFault if none arrives in time."""
        ...

    def close(self) -> None:
        """Stop streaming."""
        ...
