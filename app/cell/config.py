"""The cell configuration: which backend and endpoint each device uses, and the cell's calibration.

One YAML file per physical cell, validated here before any worker touches hardware. It names,
per device, its backend (`sim`, or the real adapter) and where to reach it; the calibrated
poses (LOOK poses per part family and view, the scan station and sweep axis, the bins); the
scanner-to-table distance D_T; each arm's safe workspace; and the camera calibration (hand-eye
for the wrist camera, camera-to-base for the fixed one, the camera-to-table-plane homography).

Switching a cell between sim and real hardware is this file alone: the domain and the episode
engine never see which backend produced an event (DESIGN.md §3). Errors name the YAML path.

Units: millimetres and degrees for poses (the xArm SDK's defaults with is_radian=False).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from app.domain.episode.steps import SORT_BIN

Identifier = str


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Pose(_Strict):
    """A TCP pose in an arm's base frame: position in mm, orientation roll/pitch/yaw in deg."""

    x: float
    y: float
    z: float
    roll: float = 180.0
    pitch: float = 0.0
    yaw: float = 0.0

    def as_list(self) -> list[float]:
        """[x, y, z, roll, pitch, yaw], as `XArmAPI.set_position` takes them."""
        return [self.x, self.y, self.z, self.roll, self.pitch, self.yaw]


class Workspace(_Strict):
    """An arm's safe box in its base frame (mm): every motion target must lie inside."""

    x: tuple[float, float]
    y: tuple[float, float]
    z: tuple[float, float]

    @model_validator(mode="after")
    def _ordered(self) -> Workspace:
        for axis in ("x", "y", "z"):
            lo, hi = getattr(self, axis)
            if not lo < hi:
                raise ValueError(f"{axis}: lower limit {lo} must be below upper limit {hi}")
        return self

    def violation(self, pose: Pose) -> str | None:
        """Why a pose lies outside the box, or None."""
        for axis in ("x", "y", "z"):
            lo, hi = getattr(self, axis)
            v = getattr(pose, axis)
            if not lo <= v <= hi:
                return f"{axis} = {v:.1f} mm is outside [{lo:.1f}, {hi:.1f}]"
        return None


# ---- devices ----------------------------------------------------------------------------------


class ArmDevice(_Strict):
    """One xArm 6 (manipulation or measurement arm)."""

    backend: Literal["sim", "xarm"] = "sim"
    host: str = "127.0.0.1"
    command_port: int = Field(default=502, ge=1, le=65535)    # Modbus-TCP commands
    report_port: int = Field(default=30001, ge=1, le=65535)   # the real-time report stream
    speed_mm_s: float = Field(default=100.0, gt=0, le=1000)
    acc_mm_s2: float = Field(default=2000.0, gt=0, le=50000)
    motion_timeout_s: float = Field(default=30.0, gt=0, le=600)
    connect_timeout_s: float = Field(default=5.0, gt=0, le=60)
    gripper: Literal["none", "g2"] = "none"
    workspace: Workspace


class ProfilerDevice(_Strict):
    """The Keyence LJ-X8000 controller with its LJ-X8200 head, through the vendor's library."""

    backend: Literal["sim", "ljx8000"] = "sim"
    library_path: Path | None = None    # the user's own licensed LJX8_IF shared library
    host: str = "192.168.0.1"
    command_port: int = Field(default=24691, ge=1, le=65535)
    high_speed_port: int = Field(default=24692, ge=1, le=65535)
    device_id: int = Field(default=0, ge=0, le=5)
    program: int = Field(default=0, ge=0, le=15)   # the controller program the settings go to
    head: Literal["LJ-X8020", "LJ-X8060", "LJ-X8080", "LJ-X8200", "LJ-X8400", "LJ-X8900"] = (
        "LJ-X8200")
    timeout_ms: int = Field(default=5000, gt=0, le=60000)
    # the head's selectable Z ranges as (range mm, highest sampling frequency Hz in it), full
    # range first, from its manual; built in for the LJ-X8200, required for any other head
    z_ranges: tuple[tuple[float, float], ...] | None = None

    @model_validator(mode="after")
    def _library(self) -> ProfilerDevice:
        if self.backend == "ljx8000" and self.library_path is None:
            raise ValueError("library_path: the ljx8000 backend needs the path of the vendor's "
                             "LJX8_IF library (your licensed copy; it is not shipped)")
        pairs = self.z_ranges
        if pairs is not None:
            ranges = [r for r, _ in pairs]
            if (not pairs or any(r <= 0 or f <= 0 for r, f in pairs)
                    or any(a <= b for a, b in zip(ranges, ranges[1:], strict=False))):
                raise ValueError("z_ranges: each (range mm, max Hz) is positive, listed full "
                                 "range first, each range smaller than the one before")
        if self.backend == "ljx8000" and pairs is None and self.head != "LJ-X8200":
            raise ValueError(f"z_ranges: give the {self.head}'s selectable Z ranges as (range "
                             "mm, max sampling Hz) pairs, full range first, from its manual; "
                             "only the LJ-X8200's are built in")
        return self


class CameraDevice(_Strict):
    """An Intel RealSense D435i (colour + aligned depth)."""

    backend: Literal["sim", "realsense"] = "sim"
    serial: str | None = None           # the device serial; None = the only one attached
    width: int = Field(default=1280, ge=64, le=4096)
    height: int = Field(default=720, ge=48, le=4096)
    fps: int = Field(default=30, ge=1, le=90)
    capture_timeout_s: float = Field(default=2.0, gt=0, le=60)
    # LOOK with the wrist camera: wait this long after the arm stops, then drop this many
    # frames (the pipeline may still hold frames exposed during the motion)
    settle_s: float = Field(default=0.3, ge=0, le=10)
    flush_frames: int = Field(default=1, ge=0, le=30)


class VlaDevice(_Strict):
    """The VLA policy server (π0.5 over the openpi websocket protocol)."""

    backend: Literal["sim", "openpi"] = "sim"
    url: str = "ws://127.0.0.1:8000"
    image_keys: dict[str, Literal["wrist", "top"]] = Field(
        default={"observation/wrist_image": "wrist", "observation/image": "top"})
    state_key: str = "observation/state"
    state_dim: int | None = Field(default=None, ge=1, le=64)   # checked against the metadata
    prompt_key: str = "prompt"
    image_size: tuple[int, int] = (224, 224)      # (height, width) the policy expects
    action_dim: int = Field(default=7, ge=1, le=64)
    control_hz: float = Field(default=10.0, gt=0, le=1000)
    skill_time_limits_s: dict[str, float] = Field(default_factory=dict)
    default_time_limit_s: float = Field(default=30.0, gt=0, le=600)
    connect_timeout_s: float = Field(default=5.0, gt=0, le=60)
    request_timeout_s: float = Field(default=30.0, gt=0, le=600)  # a JAX policy compiles first
    api_key_env: str | None = None      # name of the environment variable holding the key

    @field_validator("url")
    @classmethod
    def _ws(cls, v: str) -> str:
        if not v.startswith(("ws://", "wss://")):
            raise ValueError(f"{v!r} is not a websocket URL (ws:// or wss://)")
        return v


class VlmDevice(_Strict):
    """The VLM server (OpenAI-compatible chat completions: vLLM, SGLang, Ollama ...)."""

    backend: Literal["sim", "openai"] = "sim"
    base_url: str | None = None
    model: str = "qwen3-vl"
    api_key_env: str | None = None      # name of the environment variable holding the key
    timeout_s: float = Field(default=30.0, gt=0, le=600)
    max_retries: int = Field(default=2, ge=0, le=10)   # transport errors, 408, 429, 5xx
    max_reasks: int = Field(default=2, ge=0, le=10)    # answers failing schema or identifiers

    @model_validator(mode="after")
    def _url(self) -> VlmDevice:
        if self.backend == "openai" and not self.base_url:
            raise ValueError("base_url: the openai backend needs the server's API root, e.g. "
                             "http://vlm-host:8000/v1")
        return self


class SegmenterDevice(_Strict):
    """The text-prompted segmentation service (SAM3-style), our small HTTP contract."""

    backend: Literal["none", "sim", "http"] = "none"
    url: str | None = None
    timeout_s: float = Field(default=10.0, gt=0, le=600)
    max_retries: int = Field(default=2, ge=0, le=10)
    min_score: float = Field(default=0.5, ge=0, le=1)
    margin_mm: float = Field(default=2.0, ge=0, le=50)   # added around a mask's scan window

    @model_validator(mode="after")
    def _url(self) -> SegmenterDevice:
        if self.backend == "http" and not self.url:
            raise ValueError("url: the http backend needs the segmentation service's URL")
        return self


class Devices(_Strict):
    """Every device of the cell."""

    manipulator: ArmDevice
    measurement_arm: ArmDevice
    profiler: ProfilerDevice = ProfilerDevice()
    wrist_camera: CameraDevice = CameraDevice()
    top_camera: CameraDevice = CameraDevice()
    vla: VlaDevice = VlaDevice()
    vlm: VlmDevice = VlmDevice()
    segmenter: SegmenterDevice = SegmenterDevice()


# ---- calibration ------------------------------------------------------------------------------


class Transform(_Strict):
    """A rigid transform as a 4x4 homogeneous matrix (mm), with how well it was fitted."""

    matrix: tuple[tuple[float, float, float, float], ...]
    residual_mm: float | None = Field(default=None, ge=0)
    calibrated_at: str | None = None
    method: str | None = None

    @field_validator("matrix")
    @classmethod
    def _rigid(cls, m: tuple[tuple[float, ...], ...]) -> tuple[tuple[float, ...], ...]:
        a = np.asarray(m, dtype=float)
        if a.shape != (4, 4):
            raise ValueError(f"a transform is a 4 x 4 matrix, not shape {a.shape}")
        r = a[:3, :3]
        if not np.allclose(r @ r.T, np.eye(3), atol=1e-4) or not np.isclose(np.linalg.det(r), 1,
                                                                             atol=1e-4):
            raise ValueError("the rotation block is not orthonormal with determinant +1")
        if not np.allclose(a[3], [0, 0, 0, 1], atol=1e-9):
            raise ValueError("the last row of a homogeneous transform is [0, 0, 0, 1]")
        return m

    def as_array(self) -> np.ndarray:
        """The 4x4 matrix."""
        return np.asarray(self.matrix, dtype=float)


class Homography(_Strict):
    """Image pixels (u, v, 1) -> table-plane mm (x, y, 1), up to scale."""

    matrix: tuple[tuple[float, float, float], ...]
    residual_px: float | None = Field(default=None, ge=0)
    calibrated_at: str | None = None

    @field_validator("matrix")
    @classmethod
    def _invertible(cls, m: tuple[tuple[float, ...], ...]) -> tuple[tuple[float, ...], ...]:
        a = np.asarray(m, dtype=float)
        if a.shape != (3, 3):
            raise ValueError("a homography is 3 x 3")
        if abs(np.linalg.det(a)) < 1e-12:
            raise ValueError("the homography is singular")
        return m

    def as_array(self) -> np.ndarray:
        """The 3x3 matrix."""
        return np.asarray(self.matrix, dtype=float)


class Calibration(_Strict):
    """Camera calibration of the cell."""

    wrist_hand_eye: Transform | None = None      # camera in the manipulator's TCP frame
    top_camera_to_base: Transform | None = None  # fixed camera in the measurement arm's base
    table_homography: Homography | None = None   # top camera pixels -> table plane (mm)


# ---- poses ------------------------------------------------------------------------------------


class ScanStation(_Strict):
    """Where the measurement arm sweeps the profiler: the start and end of the longest sweep,
    and the table axis the sweep runs along (the acquisition plan's v axis)."""

    start: Pose
    end: Pose
    sweep_axis: Literal["x", "y", "-x", "-y"] = "y"
    # calibrated at the station: the region-frame w of the head's Z = 0, and how far the
    # head's X = 0 lies from the TCP along +u (app/cell/profiler.py)
    z_offset_mm: float = 0.0
    u_offset_mm: float = 0.0
    # the window the measurement arm's pose log is smoothed over (app/cell/pose_log.py; 0 =
    # as the controller reports it)
    pose_smoothing_s: float = Field(default=0.04, ge=0, le=1)
    # sweep synchronisation (app/cell/profiler.py): the measurement arm's controller output
    # (0-7 CO0-7, 8-15 DO0-7) wired to the profiler's encoder input, switched on when the TCP
    # comes within `sync_radius_mm` of the patch's leading edge; `sync_lag_s`: the calibrated
    # delay from that crossing to the profiler counting the edge
    sync_output: int = Field(default=0, ge=0, le=15)
    sync_radius_mm: float = Field(default=0.05, ge=0, le=5)
    sync_lag_s: float = Field(default=0.0, ge=-0.05, le=0.05)

    @model_validator(mode="after")
    def _along_axis(self) -> ScanStation:
        d = np.array([self.end.x - self.start.x, self.end.y - self.start.y])
        length = float(np.hypot(*d))
        if length < 1.0:
            raise ValueError("end: the sweep must be at least 1 mm long")
        axis = {"x": (1, 0), "-x": (-1, 0), "y": (0, 1), "-y": (0, -1)}[self.sweep_axis]
        if float(np.dot(d / length, axis)) < 0.999:
            raise ValueError(f"end: the sweep from start to end does not run along "
                             f"{self.sweep_axis}")
        return self


class Poses(_Strict):
    """Calibrated poses: LOOK poses per part family and view, the scan station, the bins."""

    look: dict[str, dict[str, Pose]]      # family -> view id -> manipulator pose
    scan: ScanStation
    bins: dict[Literal["pass", "no_pass", "review"], Pose]   # SORT_BIN's bins, every one
    home_manipulator: Pose
    home_measurement: Pose

    @field_validator("bins")
    @classmethod
    def _every_bin(cls, v: dict[str, Pose]) -> dict[str, Pose]:
        # an episode sorts its part into one of these by outcome (UNRESOLVED -> review)
        missing = [b for b in dict.fromkeys(SORT_BIN.values()) if b not in v]
        if missing:
            raise ValueError(f"the {' and '.join(missing)} bin pose is missing")
        return v


class CellConfig(_Strict):
    """A whole cell."""

    schema_: Literal["frame-cell/1"] = Field(alias="schema")
    cell_id: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.\-]{0,63}$")
    devices: Devices
    poses: Poses
    scanner_to_table_mm: float = Field(gt=0, le=1000)   # D_T
    calibration: Calibration = Calibration()

    @model_validator(mode="after")
    def _poses_inside_workspaces(self) -> CellConfig:
        man, mea = self.devices.manipulator.workspace, self.devices.measurement_arm.workspace
        checks: list[tuple[str, Pose, Workspace]] = [
            ("poses.home_manipulator", self.poses.home_manipulator, man),
            ("poses.home_measurement", self.poses.home_measurement, mea),
            ("poses.scan.start", self.poses.scan.start, mea),
            ("poses.scan.end", self.poses.scan.end, mea),
        ]
        checks += [(f"poses.bins.{b}", p, man) for b, p in self.poses.bins.items()]
        checks += [(f"poses.look.{fam}.{view}", p, man)
                   for fam, views in self.poses.look.items() for view, p in views.items()]
        for where, pose, box in checks:
            why = box.violation(pose)
            if why:
                raise ValueError(f"{where}: {why} (the arm's workspace)")
        return self

    def backends(self) -> dict[str, str]:
        """Device name -> backend."""
        return {name: getattr(self.devices, name).backend for name in Devices.model_fields}


class CellConfigInvalid(ValueError):
    """The file is not a valid cell configuration; the message names each bad path."""

    def __init__(self, source: str, errors: list[tuple[str, str]]) -> None:
        self.source, self.errors = source, errors
        lines = "; ".join(f"{path}: {msg}" for path, msg in errors)
        super().__init__(f"{source}: {lines}")


def parse_cell_config(document: Any, source: str = "cell config") -> CellConfig:
    """Validate a loaded YAML/JSON document."""
    try:
        return CellConfig.model_validate(document)
    except ValidationError as exc:
        errors = [(".".join(str(p) for p in e["loc"]) or "(root)",
                   str(e["msg"]).removeprefix("Value error, ")) for e in exc.errors()]
        raise CellConfigInvalid(source, errors) from None


def load_cell_config(path: Path) -> CellConfig:
    """Read and validate a cell configuration file."""
    try:
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise CellConfigInvalid(str(path), [("(file)", str(exc))]) from None
    return parse_cell_config(document, str(path))
