"""Running a VLA skill closed-loop on the openpi client: observations in, action chunks out.

`build_observation` turns camera frames and the arm's state into the observation dict the
policy declared (app/cell/openpi.py checks the declaration on connect); `run_skill` runs one
skill until the policy says done, its time limit expires, or the policy side fails. Nothing here
moves anything itself: `act` is the robot's (app/cell/robot.py), and every outcome is verified
by LOOK afterwards (DESIGN.md §3).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from app.cell.config import VlaDevice
from app.cell.devices import DeviceFault
from app.cell.openpi import OpenPiClient, PolicyServerError, PolicyTimeout

# ---- observations -------------------------------------------------------------------------------


def resize_with_pad(image: np.ndarray, height: int, width: int) -> np.ndarray:
    """(H, W, 3) uint8 -> (height, width, 3) uint8, aspect kept and zero-padded centred, as
    openpi's `image_tools.resize_with_pad` prepares images for π0 / π0.5 (area resampling when
    shrinking, bilinear when enlarging)."""
    import cv2  # the cell extra: only a real cell's robot worker builds observations

    h, w = image.shape[:2]
    if (h, w) == (height, width):
        return image
    ratio = max(w / width, h / height)
    rh, rw = max(1, int(h / ratio)), max(1, int(w / ratio))
    method = cv2.INTER_AREA if ratio > 1 else cv2.INTER_LINEAR
    resized = cv2.resize(np.ascontiguousarray(image), (rw, rh), interpolation=method)
    out = np.zeros((height, width, 3), dtype=np.uint8)
    top, left = max(0, (height - rh) // 2), max(0, (width - rw) // 2)
    out[top:top + rh, left:left + rw] = resized
    return out


def build_observation(cfg: VlaDevice, images: Mapping[str, np.ndarray], state: np.ndarray,
                      prompt: str) -> dict[str, Any]:
    """The observation dict the policy takes: for each of cfg.image_keys its camera's (H, W, 3)
    uint8 RGB image (`images` keyed by camera: "wrist", "top") resized to cfg.image_size, the
    (D,) state as float32 and the prompt. ValueError names the offending key."""
    obs: dict[str, Any] = {}
    for key, camera in cfg.image_keys.items():
        if camera not in images:
            raise ValueError(f"{key}: no {camera} camera image given")
        image = images[camera]
        if not isinstance(image, np.ndarray) or image.dtype != np.uint8:
            raise ValueError(f"{key}: the {camera} image must be a uint8 array, not "
                             f"{getattr(image, 'dtype', type(image).__name__)}")
        if image.ndim != 3 or image.shape[2] != 3 or 0 in image.shape:
            raise ValueError(f"{key}: the {camera} image must be (H, W, 3), not {image.shape}")
        obs[key] = resize_with_pad(image, *cfg.image_size)
    vector = np.asarray(state)
    if vector.ndim != 1 or vector.size == 0 or vector.dtype.kind not in "iuf":
        raise ValueError(f"{cfg.state_key}: the state must be a non-empty real vector, not "
                         f"{vector.dtype} {vector.shape}")
    if not np.all(np.isfinite(vector)):
        raise ValueError(f"{cfg.state_key}: the state holds non-finite values")
    obs[cfg.state_key] = vector.astype(np.float32)
    if not isinstance(prompt, str) or not prompt.strip():
        raise ValueError(f"{cfg.prompt_key}: the prompt must be a non-empty string")
    obs[cfg.prompt_key] = prompt
    return obs


# ---- skills -------------------------------------------------------------------------------------

SkillStatus = Literal["done", "time_limit", "failed"]


@dataclass(frozen=True)
class SkillOutcome:
    """How a skill ended. "done" is only the policy's claim; LOOK verifies every outcome."""

    skill: str
    status: SkillStatus
    requests: int          # inference requests answered
    actions: int           # actions handed to `act`
    duration_s: float
    detail: str = ""

    @property
    def reported(self) -> Literal["succeeded", "failed"]:
        """What the robot handler reports: only a policy that said done claims success."""
        return "succeeded" if self.status == "done" else "failed"


def run_skill(client: OpenPiClient, skill: str, prompt: str, observe: Callable[[], Mapping[str,
              Any]], act: Callable[[np.ndarray], None], time_limit_s: float | None = None,
              control_hz: float | None = None) -> SkillOutcome:
    """Run one skill closed-loop: observe, infer an action chunk, hand its actions to `act` one
    per control period, until the policy says done or the time limit expires.

    Policy-side faults end the skill as "failed" (the client reconnects for the next one);
    `observe` and `act` faults (camera, arm) propagate to the caller as their own DeviceFault.
    The limit defaults to cfg.skill_time_limits_s[skill] or cfg.default_time_limit_s; it can be
    overrun by at most one control period plus the request in flight.
    """
    cfg = client.cfg
    limit = time_limit_s if time_limit_s is not None else cfg.skill_time_limits_s.get(
        skill, cfg.default_time_limit_s)
    period = 1.0 / (control_hz if control_hz is not None else cfg.control_hz)
    start = time.monotonic()
    deadline = start + limit
    requests = actions = 0

    def ended(status: SkillStatus, detail: str) -> SkillOutcome:
        return SkillOutcome(skill, status, requests, actions, time.monotonic() - start, detail)

    def expired() -> SkillOutcome:
        return ended("time_limit", f"the policy did not report done within {limit:g} s")

    try:
        client.connect()
    except DeviceFault as exc:
        return ended("failed", str(exc))
    declared = client.metadata.get("skills")
    if declared is not None and skill not in declared:
        return ended("failed", f"{client.name}: the policy server does not declare skill "
                     f"{skill!r} (it declares {', '.join(map(str, declared))})")
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return expired()
        obs = observe()
        try:
            result = client.infer(obs, timeout_s=min(client.request_timeout_s, remaining))
            chunk = _action_chunk(result, cfg.action_dim, client.name)
        except PolicyTimeout as exc:
            return expired() if time.monotonic() >= deadline else ended("failed", str(exc))
        except DeviceFault as exc:
            return ended("failed", str(exc))
        requests += 1
        t0 = time.monotonic()
        for i, action in enumerate(chunk):
            _sleep_until(min(t0 + i * period, deadline))
            if time.monotonic() >= deadline:
                return expired()
            act(action)
            actions += 1
        _sleep_until(min(t0 + len(chunk) * period, deadline))
        done = result.get("done", False)
        if isinstance(done, bool | np.bool_) and bool(done):
            return ended("done", f"the policy reported done after {requests} requests")


def _action_chunk(result: Mapping[str, Any], action_dim: int, device: str) -> np.ndarray:
    """The result's (H, action_dim) chunk as float64; PolicyServerError if it is not one."""
    actions = result.get("actions")
    if not isinstance(actions, np.ndarray):
        raise PolicyServerError(device, f"the reply carries no 'actions' array "
                                f"({type(actions).__name__})")
    if actions.ndim != 2 or actions.shape[1] != action_dim or actions.dtype.kind not in "iuf":
        raise PolicyServerError(device, f"'actions' is {actions.dtype} {actions.shape}, not an "
                                f"(H, {action_dim}) real chunk")
    if not np.all(np.isfinite(actions)):
        raise PolicyServerError(device, "'actions' holds non-finite values")
    return np.array(actions, dtype=np.float64)


def _sleep_until(t: float) -> None:
    delay = t - time.monotonic()
    if delay > 0:
        time.sleep(delay)
