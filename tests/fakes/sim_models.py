"""The VLA policy and the VLM answering from the simulated world, behind their real protocols.

In the acceptance episode every device adapter talks to a protocol fake on loopback, and these
two fakes answer as the simulated cell's models would, from the SimWorld holding the one part in
the cell (its serial is known to the test):

- `SimPolicy` is the policy of an `OpenPiServer` (tests/fakes/openpi_server.py, through
  `ScriptedPolicy.respond`). Its metadata is the truth about what the cell config's VlaDevice
  sends: the config's observation keys and image size, 7-value actions and a 7-value state (the
  TCP pose [x, y, z mm, roll, pitch, yaw deg] and the gripper, app/cell/robot.py's convention),
  and the part specification's skills. It maps a request's prompt back to the skill whose
  prompt it is (an unknown prompt raises: the server's error frame) and answers `horizon`
  absolute TCP targets per request along a pick-turn-place path relative to the observed pose:
  descend, close the gripper, rise, turn the wrist, descend, open, rise, spread over
  `requests_per_skill` requests, every target clipped into the manipulator's workspace. On the
  last request it applies `SimCell.reorient` (the part's configuration changes as the simulated
  VLA's outcome says) and answers done; a dropped part raises instead, so the skill ends failed
  as the simulated robot reports it.
- `SimVlm` answers FakeChatServer's `grounding` and `region_scores` requests (tests/vlm_fake.py,
  as app/workers/vlm.py builds them): grounding with the embedded vocabulary grounder the
  simulated model worker runs (`ground_by_vocabulary`), region scores with `SimCell.match` on
  the LOOK payload that tests/fakes/sim_frames.py carries in the image's pixels (a frame without
  one shows no part: every region scores 0.05).

Draws are keyed as SimCell keys them, on a command id ending in `.cNNNN`: here the ordinal of
the skill run (policy) or of the match request (VLM) within the fake's life, so one part seed
and one sequence of requests always draw alike. Ordinals count per fake, not per episode, so a
draw can differ from the in-process simulated cell's for the same step (both come from one noise
model). Re-asks by the chat adapter are match requests of their own.
"""

from __future__ import annotations

import json
import math
import re
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from app.cell.config import VlaDevice, Workspace
from app.domain.scope import ground_by_vocabulary
from app.domain.spec import SpecIndex
from app.sim.cell import SimCell
from app.sim.world import SimWorld
from tests.fakes.openpi_server import ScriptedPolicy
from tests.fakes.sim_frames import decode_png_observation
from tests.vlm_fake import FakeChatServer, Reply, data_url_images

ACTION_DIM = STATE_DIM = 7          # TCP pose (6) + gripper, app/cell/robot.py's convention
NOTHING_SEEN = 0.05                 # SimCell's score of every region when no slot is visible
WORKSPACE_MARGIN_MM = 0.5           # float32 actions must not round past the workspace limit
GROUNDING_HEAD = "Instruction: "
VOCABULARY_HEAD = "\n\nConcept vocabulary of specification '"


def sim_cell(world: SimCell | SimWorld | Path) -> SimCell:
    """The simulated cell over a world given as a SimCell, a SimWorld or its SQLite path."""
    if isinstance(world, SimCell):
        return world
    return SimCell(world if isinstance(world, SimWorld) else SimWorld(world))


def command_id(prefix: str, ordinal: int) -> str:
    """`<prefix>.cNNNN`, the form whose ordinal SimCell keys its draws on."""
    return f"{prefix}.c{ordinal:04d}"


# ---- the VLA policy --------------------------------------------------------------------------


@dataclass(frozen=True)
class SkillRun:
    """One skill the policy finished: the simulated reorientation it applied and its outcome."""

    skill: str
    command_id: str
    reported: str      # what the simulated robot reports: "succeeded" | "failed"
    outcome: str       # the hidden truth: "success" | "noop" | "wrong_flip" | "drop"


class PartDropped(RuntimeError):
    """The simulated VLA dropped the part: the policy's last request fails."""


class SimPolicy:
    """An openpi policy whose skills reorient the part in the simulated world.

    `policy` is the ScriptedPolicy to serve (`OpenPiServer(sim.policy)`); `runs` records every
    finished skill. The part must be in the world when the policy is built (its specification
    names the skills the metadata declares).
    """

    def __init__(self, world: SimCell | SimWorld | Path, serial: str, vla: VlaDevice,
                 workspace: Workspace, *, requests_per_skill: int = 3, horizon: int = 8,
                 descend_mm: float = 20.0, turn_deg: float = 90.0,
                 command_prefix: str = "sim-vla") -> None:
        if vla.action_dim != ACTION_DIM or vla.state_dim not in (None, STATE_DIM):
            raise ValueError(f"the simulated policy takes a {STATE_DIM}-value state and emits "
                             f"{ACTION_DIM}-value actions; the config says state_dim "
                             f"{vla.state_dim}, action_dim {vla.action_dim}")
        if requests_per_skill < 1 or horizon < 1:
            raise ValueError("requests_per_skill and horizon must be at least 1")
        self.cell, self.serial, self.workspace = sim_cell(world), serial, workspace
        self.requests_per_skill, self.horizon = requests_per_skill, horizon
        self.command_prefix = command_prefix
        self.runs: list[SkillRun] = []
        # (dz mm, dyaw deg, gripper) at equally spaced points of the skill's progress in [0, 1]
        d, t = -descend_mm, turn_deg
        self._path = np.array([[0, 0, 0], [d, 0, 0], [d, 0, 1], [0, 0, 1],
                               [0, t, 1], [d, t, 1], [d, t, 0], [0, t, 0]], dtype=np.float64)
        self.policy = ScriptedPolicy(
            image_keys=tuple(vla.image_keys), state_key=vla.state_key, state_dim=STATE_DIM,
            prompt_key=vla.prompt_key, image_size=vla.image_size, action_dim=ACTION_DIM,
            horizon=horizon, skills=tuple(self._index().skills), respond=self.respond)
        self.policy.metadata = {**self.policy.truthful_metadata(), "policy": "pi05_sim"}

    def _index(self) -> SpecIndex:
        return self.cell.index(self.cell.world.get(self.serial))

    def skill_of(self, prompt: str) -> str:
        """The skill of the part's specification prompted by `prompt`; KeyError if none is."""
        ix = self._index()
        for skill in ix.skills.values():
            if skill.prompt == prompt:
                return skill.id
        raise KeyError(f"no skill of specification {ix.spec.id!r} has the prompt {prompt!r} "
                       f"(its skills: {', '.join(ix.skills)})")

    def respond(self, prompt: str, n: int, obs: dict[str, Any]) -> tuple[np.ndarray, bool]:
        """The n-th (from 1) chunk of the prompted skill from the observed state; on the last
        request of the skill, reorient the simulated part and say done (PartDropped if the
        simulated VLA dropped it)."""
        skill = self.skill_of(prompt)
        actions = self.chunk(np.asarray(obs[self.policy.state_key], dtype=np.float64), n)
        if n < self.requests_per_skill:
            return actions, False
        cid = command_id(self.command_prefix, len(self.runs) + 1)
        reported, provenance = self.cell.reorient(self.serial, skill, cid)
        run = SkillRun(skill, cid, reported, str(provenance["sim_outcome"]))
        self.runs.append(run)
        if reported == "failed":
            raise PartDropped(f"{skill}: the simulated VLA's outcome is {run.outcome!r} ({cid})")
        return actions, True

    def chunk(self, state: np.ndarray, n: int) -> np.ndarray:
        """(horizon, 7) float32 absolute TCP targets + gripper for the n-th request of a skill,
        relative to the (7,) observed state (pose mm / deg, gripper); past the path's end
        (n > requests_per_skill) it holds the end."""
        total = self.requests_per_skill
        start = (n - 1) / total
        progress = start + np.arange(1, self.horizon + 1) / (self.horizon * total)
        knots = np.linspace(0.0, 1.0, len(self._path))
        at = np.stack([np.interp(progress, knots, self._path[:, k]) for k in range(3)], axis=1)
        origin = np.array([np.interp(start, knots, self._path[:, k]) for k in range(3)])
        out = np.empty((self.horizon, ACTION_DIM))
        out[:, :6] = state[:6]
        out[:, 2] += at[:, 0] - origin[0]
        out[:, 5] = [math.remainder(yaw, 360.0) for yaw in out[:, 5] + at[:, 1] - origin[1]]
        out[:, 6] = (at[:, 2] >= 0.5).astype(np.float64)
        for axis, column in (("x", 0), ("y", 1), ("z", 2)):
            lo, hi = getattr(self.workspace, axis)
            margin = min(WORKSPACE_MARGIN_MM, (hi - lo) / 2)
            out[:, column] = np.clip(out[:, column], lo + margin, hi - margin)
        return out.astype(np.float32)


# ---- the VLM ---------------------------------------------------------------------------------


class SimVlm:
    """FakeChatServer answers for grounding and region matching, computed from the world."""

    def __init__(self, world: SimCell | SimWorld | Path, serial: str, *,
                 command_prefix: str = "sim-vlm") -> None:
        self.cell, self.serial, self.command_prefix = sim_cell(world), serial, command_prefix
        self.matches = 0
        self._lock = threading.Lock()

    def install(self, server: FakeChatServer) -> None:
        """Answer every `grounding` and `region_scores` request of `server` from the world
        (after whatever the test scripted first)."""
        server.always("grounding", Reply(self.grounding))
        server.always("region_scores", Reply(self.region_scores))

    def _index(self) -> SpecIndex:
        return self.cell.index(self.cell.world.get(self.serial))

    def grounding(self, body: dict[str, Any]) -> str:
        """`{"concepts": [...]}`: the request's instruction grounded by the embedded grounder."""
        ix = self._index()
        instruction, spec_id = grounding_request(body)
        if spec_id != ix.spec.id:
            raise ValueError(f"the request grounds in specification {spec_id!r}; the part in "
                             f"the cell is specified by {ix.spec.id!r}")
        grounding = ground_by_vocabulary(instruction, ix.spec)
        return json.dumps({"concepts": [
            {"concept": c, "span": cited_words(instruction, grounding.matched[c])}
            for c in grounding.concepts]})

    def region_scores(self, body: dict[str, Any]) -> str:
        """`{"scores": {region: score}}` for the schema's regions, as the simulated VLM scores
        the LOOK payload the request's image carries."""
        ids = body["response_format"]["json_schema"]["schema"]["properties"]["scores"][
            "required"]
        images = data_url_images(body)
        payload = decode_png_observation(images[0]) if images else None
        if payload is None:
            return json.dumps({"scores": dict.fromkeys(ids, NOTHING_SEEN)})
        ix = self._index()
        regions = [{"id": rid, "signature": ix.regions[rid].signature.model_dump()}
                   for rid in ids]
        with self._lock:
            self.matches += 1
            cid = command_id(self.command_prefix, self.matches)
        scores = self.cell.match(self.serial, payload, regions, cid,
                                 views_in_prompt=len(images))
        return json.dumps({"scores": scores})


def cited_words(instruction: str, phrase: str) -> str:
    """The instruction's own words the vocabulary phrase matched (its words in order, each
    perhaps with a plural 's', anything but letters and digits between them), as a VLM quotes
    the span that selects a concept; the phrase itself if it cannot be found."""
    words = re.findall(r"[a-z0-9]+", phrase.lower())
    pattern = r"[^a-z0-9]+".join(re.escape(w.removesuffix("s")) + "s?" for w in words)
    found = re.search(rf"(?<![a-z0-9]){pattern}(?![a-z0-9])", instruction, re.IGNORECASE)
    return found.group(0) if found else phrase


def grounding_request(body: dict[str, Any]) -> tuple[str, str]:
    """(instruction, specification id) of a grounding request as OpenAIChatGrounder words it;
    ValueError if no user message is worded so."""
    for message in body["messages"]:
        content = message.get("content")
        if message.get("role") == "user" and isinstance(content, str) \
                and content.startswith(GROUNDING_HEAD) and VOCABULARY_HEAD in content:
            instruction, _, rest = content[len(GROUNDING_HEAD):].rpartition(VOCABULARY_HEAD)
            return instruction, rest.partition("'")[0]
    raise ValueError("no user message of the form 'Instruction: ...' followed by the concept "
                     "vocabulary")
