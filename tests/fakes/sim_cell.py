"""A whole real cell made of protocol fakes on loopback, its physics the simulated cell's.

Every device of `specs/cells/sim.yaml` is switched to its real backend and pointed at a fake
that speaks the device's own protocol, so the workers run exactly the adapter code a real cell
runs (app/cell/*). What the fakes sense and do comes from one part in a SimWorld:

- manipulator, measurement arm: `FakeXArm` controllers (the SDK's Modbus-TCP framing and report
  stream); the measurement arm moves in real time, since the profiler samples it;
- wrist and top cameras: a RealSense software device in the robot worker
  (`tests.fakes.cell_worker`), fed over a socket with what the simulated camera sees from the
  manipulator's pose now: the LOOK view whose calibrated pose (`poses.look[family]`) the arm
  holds, or nothing while it is elsewhere; the payload rides in the frame's pixels
  (`sim_frames`);
- profiler: the fake LJX8_IF library, whose profiles come from `SimProfilerScene`: the face in
  the part's scan slot rendered by the simulated profiler's ray model (`render_rays`) at the
  measurement arm's pose at each profile's trigger time, through the station geometry the
  profiler worker assumes (`app/cell/profiler.py`);
- VLA: an openpi websocket server running `SimPolicy` (the simulated reorientation when a
  skill reports done);
- VLM: an OpenAI-compatible chat server answering grounding and region scores as the simulated
  VLM (`sim_models`).

The segmenter stays `none`: no episode step asks it (see the issue note).
"""

from __future__ import annotations

import json
import math
import multiprocessing
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from app.cell.config import CellConfig, Pose, load_cell_config, parse_cell_config
from app.cell.profiler import AXES, cross_axis
from app.domain.spec import SpecIndex, parse_specification
from app.processes import free_port
from app.sim.cell import DEFAULT_PROFILER, SimCell
from app.sim.profiler import FaceAsBuilt, Placement, ProfilerModel, render_rays
from app.sim.specimen import face_as_built, parse_specimen
from app.sim.world import PartState, SimWorld, draw
from tests.fakes.camera_feed import CameraFeedServer
from tests.fakes.ljx_scene import LjxSceneServer, raw_words
from tests.fakes.openpi_server import OpenPiServer
from tests.fakes.sim_models import SimPolicy, SimVlm
from tests.fakes.xarm_controller import FakeXArm
from tests.vlm_fake import FakeChatServer

ROOT = Path(__file__).resolve().parents[2]
SIM_CELL = ROOT / "specs" / "cells" / "sim.yaml"
# the feed is a live stream from another process: how long a capture may wait is a deadline
# against host scheduling, so it is generous (a busy 2-core CI host starved the 2 s default)
CAMERA = {"width": 640, "height": 480, "fps": 30, "capture_timeout_s": 20.0}
SERIALS = {"wrist_camera": "SIM-WRIST-0001", "top_camera": "SIM-TOP-0001"}
AT_POSE_MM, AT_POSE_DEG = 0.5, 0.5


def _angle_gap(a: float, b: float) -> float:
    return abs(math.remainder(a - b, 360.0))


def holds(pose: list[float], target: Pose) -> bool:
    """Whether an arm pose (x, y, z mm, roll, pitch, yaw deg) is at a calibrated pose."""
    want = target.as_list()
    return (math.dist(pose[:3], want[:3]) <= AT_POSE_MM
            and all(_angle_gap(a, b) <= AT_POSE_DEG for a, b in zip(pose[3:], want[3:],
                                                                    strict=True)))


class SimCamera:
    """What the wrist (or top) camera sees now, as the simulated camera renders it.

    The feed asks for a frame at the stream's rate; the part's state is read from the world at
    most every `REFRESH_S` (it changes only when a reorientation or a sort ends, and a LOOK
    settles longer than that before it captures), and a payload is rendered once per view and
    state: the feeds share the fakes' process with the arms, whose reply latency the profiler
    worker's pose log measures.
    """

    REFRESH_S = 0.1

    def __init__(self, world: SimWorld, serial: str, cfg: CellConfig, arm: FakeXArm | None,
                 fixed_view: str | None = None) -> None:
        """`arm` carries the camera (the wrist camera); a fixed camera has `fixed_view`."""
        self.world, self.serial, self.cfg, self.arm = world, serial, cfg, arm
        self.fixed_view = fixed_view
        self.cell = SimCell(world)
        self.frames = 0
        self.seen: list[str] = []          # the views rendered, in order (once per change)
        self._lock = threading.Lock()
        self._part: PartState | None = None
        self._read_at = -math.inf
        self._payloads: dict[tuple[str | None, str], bytes] = {}

    def _state(self) -> PartState:
        now = time.monotonic()
        if self._part is None or now - self._read_at > self.REFRESH_S:
            self._part, self._read_at = self.world.get(self.serial), now
        return self._part

    def view(self) -> str | None:
        """The LOOK view the camera is at, or None."""
        if self.fixed_view is not None:
            return self.fixed_view
        assert self.arm is not None
        family = str(self._state().specification.get("family", ""))
        pose = self.arm.pose
        for name, target in self.cfg.poses.look.get(family, {}).items():
            if holds(pose, target):
                return name
        return None

    def __call__(self) -> bytes:
        """The observation payload of the frame the camera would expose now."""
        with self._lock:
            view = self.view()
            part = self._state()
            self.frames += 1
            if not self.seen or self.seen[-1] != str(view):
                self.seen.append(str(view))
            key = (view, f"{part.configuration}|{part.location}|{part.reorients}")
            payload = self._payloads.get(key)
            if payload is None:
                payload = self._payloads[key] = self._render(view, part)
            return payload

    def _render(self, view: str | None, part: PartState) -> bytes:
        if view is None:
            return json.dumps({"camera": "sim-wrist", "view": None,
                               "part_present": part.location == "stage", "quality": "sharp",
                               "visible": []}, sort_keys=True).encode()
        slots = list(self.cell.index(part).looks[view].target_slots)
        return self.cell.look(self.serial, view, slots, 1, f"camera.f{self.frames}").image


def renderer_ready() -> bool:
    """Run in the rendering process to import this module there."""
    return True


def render_profiles(face: FaceAsBuilt, placement: Placement, u: np.ndarray, v: np.ndarray,
                    model: ProfilerModel, direction: int, missing_rate: float,
                    seed: tuple[int, int, int], z_offset_mm: float) -> np.ndarray:
    """Raw LJ-X words (len(v), len(u)) of profiles at true sweep positions `v` over columns at
    `u` (mm): the simulated profiler's ray model, dropouts and Z noise (drawn from `seed`: the
    part's seed, the group and the job), heights relative to the head's Z = 0 at region w
    `z_offset_mm`."""
    part_seed, group, job = seed
    rng = draw(part_seed, "ljx-scene", group, job)
    w, returns = render_rays(face, placement, u, v, model, direction)
    returns &= rng.random(w.shape) >= missing_rate
    w = w + model.z_noise_mm * rng.standard_normal(w.shape)
    return raw_words(w, returns, z_offset_mm)


TABLE_REACH_MM = 3.0   # beyond the face by more than its worst as-placed shift: bare table


class SimProfilerScene:
    """The LJ-X head's view of the part: one profile per trigger time, at the arm's pose then.

    The face in the part's scan slot lies with its centre under the station midpoint (the
    convention `CellProfiler` sweeps by). A profile at time t: the measurement arm's TCP at t
    gives v (along the sweep axis) and the head's u (across it); column j is at u + X_j. The
    sweep direction is the sign of the arm's motion along v at t. Heights come from the
    simulated profiler's ray model with its noise and dropouts, drawn from the part's seed.
    The encoder input counts the rising edges of the measurement arm's `sync_output`, as the
    cell's wiring has it (app/cell/profiler.py).
    """

    def __init__(self, world: SimWorld, serial: str, cfg: CellConfig, arm: FakeXArm,
                 model: ProfilerModel = DEFAULT_PROFILER) -> None:
        self.world, self.serial, self.cfg, self.arm, self.model = world, serial, cfg, arm, model
        station = cfg.poses.scan
        self.axis = np.array(AXES[station.sweep_axis])
        self.cross = cross_axis(self.axis)
        self.mid = 0.5 * (np.array([station.start.x, station.start.y])
                          + np.array([station.end.x, station.end.y]))
        self.z_offset_mm, self.u_offset_mm = station.z_offset_mm, station.u_offset_mm
        self.sync_output = station.sync_output
        self.groups = 0
        self.profiles_rendered = 0
        self._faces: dict[str, object] = {}
        self.rendered: list[tuple[float, float]] = []   # (trigger time s, true v mm) per profile
        self._lock = threading.Lock()
        # The ray model costs ~0.1 ms a profile: rendered in a process of its own, it leaves
        # the interpreter of this one to the fake arms.
        self._renderer = ProcessPoolExecutor(max_workers=1,
                                             mp_context=multiprocessing.get_context("spawn"))

    def start(self) -> None:
        """Start the rendering process and import this module there (which takes seconds: a
        first profile group must not wait for it)."""
        self._renderer.submit(renderer_ready).result(timeout=120)

    def stop(self) -> None:
        """Stop the rendering process."""
        self._renderer.shutdown(cancel_futures=True)

    def _face(self, part: PartState) -> tuple[FaceAsBuilt, Placement, tuple[float, float]]:
        """The as-built face in the part's scan slot, its placement, and its centre (u, v)."""
        key = (part.configuration, json.dumps(part.placement, sort_keys=True))
        if self._faces.get("key") != key:
            ix = SpecIndex(parse_specification(part.specification))
            up = ix.spec.presentation.scan_slots[0]
            region = ix.configurations[part.configuration].assignment[up]
            r = ix.regions[region]
            self._faces = {"key": key, "value": (
                face_as_built(ix, parse_specimen(part.specimen, ix), region),
                Placement(**part.placement), (0.5 * r.size_u_mm, 0.5 * r.size_v_mm))}
        return self._faces["value"]  # type: ignore[return-value]

    def _where(self, t: float, centre: tuple[float, float]) -> tuple[float, float, int]:
        """(head u, v, direction) at time t."""
        now = np.array(self.arm.pose_at(t)[:2])
        before = np.array(self.arm.pose_at(t - 0.005)[:2])
        v = centre[1] + float(np.dot(now - self.mid, self.axis))
        u_head = centre[0] + float(np.dot(now - self.mid, self.cross)) + self.u_offset_mm
        dv = float(np.dot(now - before, self.axis))
        return u_head, v, -1 if dv < 0 else 1

    def encoder_counts(self, times_s: np.ndarray) -> np.ndarray:
        """(K,) int32: the sync output's rising edges before each trigger time."""
        return np.array([self.arm.rising_edges_before(self.sync_output, float(t))
                         for t in times_s], dtype=np.int32)

    def profiles(self, times_s: np.ndarray, x_mm: np.ndarray, z_center_mm: float,
                 z_range_mm: float) -> np.ndarray:
        """(K, P) raw words for the profiles triggered at `times_s`."""
        part = self.world.get(self.serial)
        face, placement, centre = self._face(part)
        where = [self._where(float(t), centre) for t in times_s]
        with self._lock:
            self.rendered.extend((float(t), w[1]) for t, w in zip(times_s, where, strict=True))
        out = np.empty((len(times_s), len(x_mm)), dtype=np.int32)
        with self._lock:
            self.groups += 1
            group = self.groups
            self.profiles_rendered += len(times_s)
        # rays that miss the face meet the bare table: only the others are traced (the ray
        # model's cost is per ray)
        table = raw_words(np.array([placement.z_offset_mm - face.part_height_mm]),
                          np.array([True]), self.z_offset_mm)[0]
        out[:] = table
        # so do rows beyond the face's ends: a sweep's run-up and run-out are answered at
        # once
        lo, hi = -TABLE_REACH_MM, face.size_v_mm + TABLE_REACH_MM
        on_face = [lo <= v <= hi for _, v, _ in where]
        keys = sorted({(round(u, 6), d) for (u, _, d), on in zip(where, on_face, strict=True)
                       if on})
        jobs = []
        for u_head, direction in keys:
            rows = [i for i, (u, _, d) in enumerate(where)
                    if on_face[i] and (round(u, 6), d) == (u_head, direction)]
            v = np.array([where[i][1] for i in rows])
            u = u_head + x_mm
            on = np.flatnonzero((u >= -TABLE_REACH_MM)
                                & (u <= face.size_u_mm + TABLE_REACH_MM))
            if len(on):
                jobs.append((rows, on, self._renderer.submit(
                    render_profiles, face, placement, u[on], v, self.model, direction,
                    part.faults.missing_rate, (part.seed, group, len(jobs)), self.z_offset_mm)))
        for rows, on, job in jobs:
            out[np.ix_(rows, on)] = job.result()
        return out


class SimBackedCell:
    """Every device of a cell as a protocol fake on loopback, sensing one simulated part."""

    def __init__(self, world_path: Path, serial: str, ljx_library: Path) -> None:
        self.world = SimWorld(world_path)
        self.serial, self.ljx_library = serial, ljx_library
        template = load_cell_config(SIM_CELL)
        home_m, home_s = template.poses.home_manipulator, template.poses.home_measurement
        self.manipulator = FakeXArm(time_factor=0.05, pose=tuple(home_m.as_list()))
        self.measurement_arm = FakeXArm(time_factor=1.0, pose=tuple(home_s.as_list()))
        self.ljx_ports = (free_port(), free_port())
        self.chat = FakeChatServer(served=("sim-vlm",))
        self.document = self._document()
        self.cfg = parse_cell_config(self.document)
        self.wrist = SimCamera(self.world, serial, self.cfg, self.manipulator)
        self.top = SimCamera(self.world, serial, self.cfg, None, fixed_view="look_top")
        self.feeds = {"wrist_camera": CameraFeedServer(self.wrist),
                      "top_camera": CameraFeedServer(self.top)}
        self.scene = SimProfilerScene(self.world, serial, self.cfg, self.measurement_arm)
        self.scene_server = LjxSceneServer(self.scene)
        self.policy = SimPolicy(self.world, serial, self.cfg.devices.vla,
                                self.cfg.devices.manipulator.workspace)
        self.vla = OpenPiServer(self.policy.policy)
        self.vlm = SimVlm(self.world, serial)

    def _document(self) -> dict[str, Any]:
        doc = yaml.safe_load(SIM_CELL.read_text(encoding="utf-8"))
        d = doc["devices"]
        arm = {"backend": "xarm", "connect_timeout_s": 3.0, "motion_timeout_s": 30.0,
               "speed_mm_s": 200.0}
        d["manipulator"].update(arm, host=self.manipulator.host)
        d["measurement_arm"].update(arm, host=self.measurement_arm.host)
        d["profiler"] = {"backend": "ljx8000", "library_path": str(self.ljx_library),
                         "host": "127.0.0.1", "command_port": self.ljx_ports[0],
                         "high_speed_port": self.ljx_ports[1], "timeout_ms": 10000}
        for name, serial in SERIALS.items():
            d[name] = {"backend": "realsense", "serial": serial, **CAMERA}
        d["vla"] = {"backend": "openpi", "url": "ws://127.0.0.1:0", "control_hz": 50.0,
                    "default_time_limit_s": 20.0, "request_timeout_s": 10.0}
        d["vlm"] = {"backend": "openai", "base_url": self.chat.base_url, "model": "sim-vlm",
                    "timeout_s": 20.0}
        doc["cell_id"] = "sim-bridge"
        return dict(doc)

    def start(self) -> SimBackedCell:
        """Start every fake; the config's VLA URL is the policy server's once it listens."""
        self.manipulator.start()
        self.measurement_arm.start()
        for feed in self.feeds.values():
            feed.start()
        self.scene.start()
        self.scene_server.start()
        self.vla.start()
        self.vlm.install(self.chat)
        self.chat.start()
        self.document["devices"]["vla"]["url"] = self.vla.url
        self.cfg = parse_cell_config(self.document)
        return self

    def stop(self) -> None:
        """Stop every fake (idempotent enough for a finally block)."""
        for stop in (self.chat.stop, self.vla.stop, self.scene_server.stop, self.scene.stop,
                     *(f.stop for f in self.feeds.values()), self.measurement_arm.close,
                     self.manipulator.close):
            try:
                stop()
            except Exception:  # noqa: BLE001 - the others must still stop
                pass

    def __enter__(self) -> SimBackedCell:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def write_config(self, path: Path) -> Path:
        """The cell configuration, as YAML, for `frame worker --cell`."""
        path.write_text(yaml.safe_dump(self.document, sort_keys=False), encoding="utf-8")
        return path

    def worker_env(self, env: dict[str, str]) -> dict[str, str]:
        """`env` plus what the fake LJ-X library reads: the endpoint it answers and the
        scene server it renders from."""
        extra = {"FAKE_LJX_ENDPOINTS": f"127.0.0.1:{self.ljx_ports[0]}",
                 "FAKE_LJX_SCENE": self.scene_server.endpoint}
        clean = {k: v for k, v in env.items() if not k.startswith("FAKE_LJX_")}
        return {**clean, **extra}

    def worker_args(self, role: str, cell_path: Path) -> list[str]:
        """The command line of a role's worker process on this cell."""
        if role == "robot":
            feeds = [a for name, feed in self.feeds.items()
                     for a in ("--feed", f"{name}={feed.endpoint}")]
            return [sys.executable, "-m", "tests.fakes.cell_worker", *feeds, "--role", role,
                    "--cell", str(cell_path)]   # run from the checkout (ROOT) to import tests
        return [sys.executable, "-m", "app", "worker", "--role", role, "--cell",
                str(cell_path)]
