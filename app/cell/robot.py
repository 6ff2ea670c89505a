"""The robot role on real hardware: LOOK with the wrist camera, REORIENT through the VLA policy,
SORT into a bin, composed from the Arm and Camera ports and the openpi client.

The handlers turn device I/O into the same events the simulated robot emits (`LookObserved`,
`ReorientCompleted` / `ReorientInterrupted`, `PartSorted`); the episode never learns which backend
produced them except through each event's `backend` and provenance. A `DeviceFault` from the arm
or a camera propagates: the worker records it as `ActionFailed` and the episode re-verifies with
LOOK. Nothing here retries a motion.

LOOK poses are calibrated per part family and view (`poses.look[family][view]`). The command
carries the specification revision, not its family, so the handler asks `family_of(revision)`
(the catalogue, in production) which family's poses to use.

Action convention of the VLA policy (what our policy servers are trained to emit): each action is
7 values, the absolute TCP target [x, y, z, roll, pitch, yaw] in the manipulator's base frame (mm,
deg), then the gripper command (>= 0.5 closed, below open). Each action is one workspace-checked
linear `move_to`, and the gripper is commanded only when the command changes (always on a skill's
first action, since the gripper state is then unknown). The state sent with each observation is
the TCP pose read from the arm plus the last gripper command (1.0 closed, 0.0 open or unknown).
A target outside the workspace ends the skill as a failed reorientation (nothing was sent for
it; the part may have moved before, so LOOK re-verifies); any other fault propagates.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from app.cell.config import CellConfig, Pose
from app.cell.devices import Arm, Camera, Frame, WorkspaceViolation
from app.cell.openpi import OpenPiClient
from app.cell.skills import build_observation, run_skill
from app.domain.episode import events as ev
from app.ledger import BlobStore, ClaimedCommand
from app.workers.runner import DeviceError, Handler

ACTION_DIM = 7
GRIP_THRESHOLD = 0.5


def encode_png(rgb: np.ndarray) -> bytes:
    """(H, W, 3) uint8 RGB -> lossless PNG bytes."""
    import cv2  # the cell extra: only a real cell's robot worker encodes camera frames

    if rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ValueError(f"a colour frame is (H, W, 3) uint8, not {rgb.dtype} {rgb.shape}")
    ok, data = cv2.imencode(".png", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    if not ok:
        raise ValueError("OpenCV could not encode the frame as PNG")
    return bytes(data.tobytes())


def _frame_provenance(camera: Camera, frame: Frame) -> dict[str, Any]:
    i = frame.intrinsics
    return {"camera": camera.name, "serial": getattr(camera, "serial", None),
            "frame_number": frame.frame_number, "timestamp_ms": frame.timestamp_ms,
            "intrinsics": {"width": i.width, "height": i.height, "fx": i.fx, "fy": i.fy,
                           "ppx": i.ppx, "ppy": i.ppy, "model": i.model,
                           "coeffs": list(i.coeffs)}}


class CellRobot:
    """The manipulation expert over a real arm, wrist (and top) camera and VLA policy."""

    def __init__(self, cfg: CellConfig, arm: Arm, wrist: Camera, top: Camera | None,
                 policy: OpenPiClient, blobs: BlobStore, *, family_of: Callable[[str], str],
                 settle_s: float = 0.3, flush_frames: int = 1) -> None:
        """`family_of` maps a specification revision to its part family; after a LOOK motion
        the arm settles `settle_s` and `flush_frames` frames are dropped, so the image stored
        was exposed at the pose (the pipeline may hold frames from during the motion)."""
        vla = cfg.devices.vla
        if vla.action_dim != ACTION_DIM:
            raise ValueError(f"devices.vla.action_dim is {vla.action_dim}; the robot worker "
                             f"executes {ACTION_DIM}-value actions (TCP pose + gripper)")
        if top is None and "top" in vla.image_keys.values():
            raise ValueError("devices.vla.image_keys uses the top camera, but none is given")
        if settle_s < 0 or flush_frames < 0:
            raise ValueError("settle_s and flush_frames must not be negative")
        self.cfg, self.arm, self.wrist, self.top = cfg, arm, wrist, top
        self.policy, self.blobs, self.family_of = policy, blobs, family_of
        self.settle_s, self.flush_frames = settle_s, flush_frames
        self._gripper: bool | None = None
        d = cfg.devices
        self.look_backend = f"{d.manipulator.backend}+{d.wrist_camera.backend}"
        self.reorient_backend = f"{d.manipulator.backend}+{d.vla.backend}"

    def handlers(self) -> dict[str, Handler]:
        """Command type -> handler."""
        return {"Look": self.look, "Reorient": self.reorient, "Sort": self.sort}

    def close(self) -> None:
        """Release the arm, the cameras and the policy connection (when the worker stops)."""
        for device in (self.policy, self.top, self.wrist, self.arm):
            if device is not None:
                device.close()

    # ---- LOOK -----------------------------------------------------------------------------

    def look_pose(self, specification: str, view: str) -> Pose:
        """The calibrated LOOK pose of a view for the specification's part family."""
        family = self.family_of(specification)
        views = self.cfg.poses.look.get(family)
        if views is None:
            raise DeviceError(f"poses.look has no LOOK poses for part family {family!r} "
                              f"(calibrated: {', '.join(sorted(self.cfg.poses.look)) or 'none'})")
        pose = views.get(view)
        if pose is None:
            raise DeviceError(f"poses.look.{family} has no pose for view {view!r} "
                              f"(calibrated: {', '.join(sorted(views)) or 'none'})")
        return pose

    def look(self, cmd: ClaimedCommand) -> ev.Event:
        """Move to the view's calibrated pose, let the arm settle, store one colour image."""
        p = cmd.payload
        started = time.monotonic()
        pose = self.look_pose(p["specification"], p["view"])
        self.arm.move_to(pose)
        time.sleep(self.settle_s)
        for _ in range(self.flush_frames):
            self.wrist.capture()
        frame = self.wrist.capture()
        sha = self.blobs.put(encode_png(frame.color))
        prov = {"pose": pose.model_dump(), "arm": self.arm.name, "format": "image/png",
                **_frame_provenance(self.wrist, frame)}
        return ev.LookObserved(command_id=cmd.command_id, view=p["view"], round=p["round"],
                               image_sha256=sha, backend=self.look_backend,
                               duration_s=round(time.monotonic() - started, 3), provenance=prov)

    # ---- REORIENT -------------------------------------------------------------------------

    def reorient(self, cmd: ClaimedCommand) -> ev.Event:
        """Run the VLA skill closed-loop, unless this is a re-delivery after a lost lease."""
        p = cmd.payload
        skill = p["skill"]
        if cmd.attempt > 1:
            # The part may already have moved: never re-run a motion blindly (DESIGN.md §4).
            return ev.ReorientInterrupted(command_id=cmd.command_id, skill=skill,
                                          backend=self.reorient_backend,
                                          reason=f"re-delivered (attempt {cmd.attempt}) after "
                                                 "the previous holder's lease expired")
        prompt = str(p.get("prompt") or skill)
        self._gripper = None
        started = time.monotonic()
        try:
            outcome = run_skill(self.policy, skill, prompt, lambda: self._observe(prompt),
                                self._act)
        except WorkspaceViolation as exc:
            return ev.ReorientCompleted(
                command_id=cmd.command_id, skill=skill, reported="failed",
                backend=self.reorient_backend, duration_s=round(time.monotonic() - started, 3),
                provenance={"status": "workspace_violation", "detail": str(exc),
                            "prompt": prompt})
        prov = {"status": outcome.status, "detail": outcome.detail, "requests": outcome.requests,
                "actions": outcome.actions, "prompt": prompt, "policy": self.policy.cfg.url}
        return ev.ReorientCompleted(command_id=cmd.command_id, skill=skill,
                                    reported=outcome.reported, backend=self.reorient_backend,
                                    duration_s=round(outcome.duration_s, 3), provenance=prov)

    def _observe(self, prompt: str) -> dict[str, Any]:
        images = {"wrist": self.wrist.capture().color}
        if self.top is not None and "top" in self.cfg.devices.vla.image_keys.values():
            images["top"] = self.top.capture().color
        state = np.array(self.arm.position().as_list() + [1.0 if self._gripper else 0.0])
        return build_observation(self.cfg.devices.vla, images, state, prompt)

    def _act(self, action: np.ndarray) -> None:
        x, y, z, roll, pitch, yaw, grip = (float(v) for v in action)
        self.arm.move_to(Pose(x=x, y=y, z=z, roll=roll, pitch=pitch, yaw=yaw))
        closed = grip >= GRIP_THRESHOLD
        if closed != self._gripper:
            self.arm.grip(closed)
            self._gripper = closed

    # ---- SORT -----------------------------------------------------------------------------

    def sort(self, cmd: ClaimedCommand) -> ev.Event:
        """Carry the part to its bin's pose and open the gripper. A re-delivery does the same:
        over an empty gripper both steps change nothing."""
        p = cmd.payload
        bin_ = p["bin"]
        pose = self.cfg.poses.bins.get(bin_)
        if pose is None:
            raise DeviceError(f"poses.bins has no pose for bin {bin_!r} "
                              f"(calibrated: {', '.join(sorted(self.cfg.poses.bins))})")
        started = time.monotonic()
        self.arm.move_to(pose)
        self.arm.grip(False)
        self._gripper = False
        return ev.PartSorted(command_id=cmd.command_id, bin=bin_,
                             backend=self.cfg.devices.manipulator.backend,
                             duration_s=round(time.monotonic() - started, 3),
                             provenance={"pose": pose.model_dump(), "arm": self.arm.name,
                                         "attempt": cmd.attempt})
