"""The VLA policy and VLM fakes answering from the simulated world (tests/fakes/sim_models.py),
driven by the real adapters: app/cell/openpi.py's client and app/cell/skills.py's run_skill
against an OpenPiServer serving SimPolicy, app/workers/vlm.py's grounder and region matcher
against a FakeChatServer answering with SimVlm. Ground truth: SimCell on a twin world (same
part, seed and faults) and the embedded vocabulary grounder."""

from __future__ import annotations

import json
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from app.cell.config import Pose, VlaDevice, Workspace, load_cell_config
from app.cell.openpi import OpenPiClient
from app.cell.robot import encode_png
from app.cell.skills import SkillOutcome, build_observation, run_skill
from app.domain.scope import ground_by_vocabulary
from app.harness import INSTRUCTION
from app.sim.cell import SimCell
from app.sim.world import SimFaults, SimWorld, new_part
from app.workers.vlm import OpenAIChatGrounder, OpenAIChatRegionMatcher
from tests.factories import cube_index, spec_document, specimen_document
from tests.fakes.openpi_server import OpenPiServer, openpi_server
from tests.fakes.sim_frames import encode_observation
from tests.fakes.sim_models import SimPolicy, SimVlm, SkillRun
from tests.vlm_fake import FakeChatServer, fake_chat_server

REPO = Path(__file__).resolve().parents[2]
CELL = load_cell_config(REPO / "specs" / "cells" / "sim.yaml")
WORKSPACE = CELL.devices.manipulator.workspace
LOOK_TOP = CELL.poses.look["cube"]["look_top"]
SERIAL, START, SEED = "P-SIM-1", "A-up.E-left", 5
VLA = VlaDevice(backend="openpi", state_dim=7, connect_timeout_s=2.0)
FAST_HZ = 2000.0


def world_at(path: Path, **faults: Any) -> SimWorld:
    """A world holding the cube part SERIAL in START."""
    world = SimWorld(path)
    world.place(new_part(SERIAL, spec_document(), specimen_document(), START, SEED,
                         SimFaults(**faults)))
    return world


def prompt(skill: str) -> str:
    """The prompt the episode sends for a skill of the cube specification."""
    return cube_index().skills[skill].prompt


@dataclass
class Arm:
    """The manipulator as run_skill sees it: the TCP pose it was last sent and the gripper."""

    pose: Pose
    closed: bool = False
    executed: list[np.ndarray] = field(default_factory=list)

    def observe(self, text: str) -> dict[str, Any]:
        """The observation app/cell/robot.py builds: camera images, TCP pose + gripper, prompt."""
        blank = np.zeros((*VLA.image_size, 3), dtype=np.uint8)
        state = np.array([*self.pose.as_list(), 1.0 if self.closed else 0.0])
        return build_observation(VLA, {"wrist": blank, "top": blank}, state, text)

    def act(self, action: np.ndarray) -> None:
        """Move to the action's TCP target and command its gripper."""
        x, y, z, roll, pitch, yaw, grip = (float(v) for v in action)
        self.executed.append(action)
        self.pose, self.closed = Pose(x=x, y=y, z=z, roll=roll, pitch=pitch, yaw=yaw), grip >= 0.5


@pytest.fixture
def world(tmp_path: Path) -> SimWorld:
    """The part in START with default faults (every reorientation succeeds)."""
    return world_at(tmp_path / "world.sqlite")


@contextmanager
def serve(policy: SimPolicy) -> Iterator[tuple[OpenPiServer, OpenPiClient]]:
    """An openpi server for the policy and a client configured for it."""
    with openpi_server(policy.policy) as server, \
            OpenPiClient(VLA.model_copy(update={"url": server.url})) as client:
        yield server, client


def skill(client: OpenPiClient, arm: Arm, name: str, text: str | None = None) -> SkillOutcome:
    """run_skill for one skill of the cube, its prompt `text` (the skill's own by default)."""
    text = prompt(name) if text is None else text
    return run_skill(client, name, text, lambda: arm.observe(text), arm.act,
                     time_limit_s=20.0, control_hz=FAST_HZ)


# ---- the VLA policy -----------------------------------------------------------------------------


def test_the_policy_declares_what_the_cell_config_sends(world: SimWorld) -> None:
    with serve(SimPolicy(world, SERIAL, VLA, WORKSPACE)) as (_, client):
        metadata = client.connect()   # check_metadata against VLA, state_dim 7 included
        assert metadata["observation_keys"] == [*VLA.image_keys, VLA.state_key, VLA.prompt_key]
        assert (metadata["action_dim"], metadata["state_dim"]) == (7, 7)
        assert metadata["skills"] == ["flip_backward", "flip_right"]
        assert metadata["policy"] == "pi05_sim"


def test_a_policy_for_another_action_convention_is_refused(world: SimWorld) -> None:
    with pytest.raises(ValueError, match="7-value"):
        SimPolicy(world, SERIAL, VLA.model_copy(update={"state_dim": 8}), WORKSPACE)


def test_skills_run_through_openpi_reorient_the_simulated_part(world: SimWorld) -> None:
    ix = cube_index()
    policy = SimPolicy(world, SERIAL, VLA, WORKSPACE)
    arm = Arm(LOOK_TOP)
    with serve(policy) as (server, client):
        first = skill(client, arm, "flip_backward")
        after_first = world.get(SERIAL).configuration
        second = skill(client, arm, "flip_right")
        assert [r.per_prompt for r in server.requests] == [1, 2, 3, 1, 2, 3]
    assert (first.status, first.requests, first.actions) == ("done", 3, 24)
    assert second.status == "done"
    assert after_first == ix.apply_skill(START, "flip_backward") != START
    assert world.get(SERIAL).configuration == ix.apply_skill(after_first, "flip_right")
    assert policy.runs == [SkillRun("flip_backward", "sim-vla.c0001", "succeeded", "success"),
                           SkillRun("flip_right", "sim-vla.c0002", "succeeded", "success")]


def test_the_policy_applies_exactly_the_simulated_cells_reorientations(tmp_path: Path) -> None:
    faults = {"vla_noop_rate": 0.3, "vla_wrong_flip_rate": 0.3}
    world, twin = world_at(tmp_path / "a.sqlite", **faults), world_at(tmp_path / "b.sqlite",
                                                                         **faults)
    policy, arm = SimPolicy(world, SERIAL, VLA, WORKSPACE), Arm(LOOK_TOP)
    names = ["flip_backward", "flip_right", "flip_backward", "flip_right", "flip_backward"]
    with serve(policy) as (_, client):
        for name in names:
            skill(client, arm, name)
    truth = SimCell(twin)
    expected = [truth.reorient(SERIAL, name, f"twin.c{k:04d}")[1]["sim_outcome"]
                for k, name in enumerate(names, start=1)]
    assert [r.outcome for r in policy.runs] == expected
    assert len(set(expected)) > 1                  # the draws do differ between runs
    assert world.get(SERIAL).configuration == twin.get(SERIAL).configuration


def test_the_path_picks_turns_and_places_within_the_workspace(world: SimWorld) -> None:
    arm = Arm(LOOK_TOP)
    with serve(SimPolicy(world, SERIAL, VLA, WORKSPACE)) as (_, client):
        skill(client, arm, "flip_backward")
    actions = np.array(arm.executed)
    grips = [int(g) for i, g in enumerate(actions[:, 6]) if i == 0 or g != actions[i - 1, 6]]
    assert grips == [0, 1, 0]                       # open, grasp, release
    assert actions[:, 2].min() == pytest.approx(LOOK_TOP.z - 20.0)
    assert np.allclose(actions[:, :2], [LOOK_TOP.x, LOOK_TOP.y])
    assert actions[-1, 2] == pytest.approx(LOOK_TOP.z) and actions[-1, 5] == pytest.approx(90.0)
    assert all(WORKSPACE.violation(Pose(x=a[0], y=a[1], z=a[2])) is None for a in actions)


def test_a_skill_started_at_the_workspace_edge_never_targets_outside_it(
        world: SimWorld) -> None:
    box = Workspace(x=(300.0, 310.0), y=(-5.0, 5.0), z=(100.0, 110.0))
    arm = Arm(Pose(x=310.0, y=-5.0, z=105.0, yaw=150.0))
    with serve(SimPolicy(world, SERIAL, VLA, box)) as (_, client):
        assert skill(client, arm, "flip_right").status == "done"
    actions = np.array(arm.executed)
    assert all(box.violation(Pose(x=a[0], y=a[1], z=a[2])) is None for a in actions)
    assert actions[:, 2].min() == pytest.approx(100.5)          # the descent stops at the floor
    assert actions[-1, 5] == pytest.approx(-120.0)              # 150 + 90 wrapped


def test_an_unknown_prompt_fails_the_skill_without_moving_the_part(world: SimWorld) -> None:
    policy, arm = SimPolicy(world, SERIAL, VLA, WORKSPACE), Arm(LOOK_TOP)
    with serve(policy) as (_, client):
        failed = skill(client, arm, "flip_backward", "do a cartwheel")
        assert (world.get(SERIAL).configuration, world.get(SERIAL).reorients) == (START, 0)
        recovered = skill(client, arm, "flip_backward")
    assert failed.status == "failed" and failed.requests == 0
    assert "no skill of specification" in failed.detail and "cartwheel" in failed.detail
    assert recovered.status == "done" and [r.skill for r in policy.runs] == ["flip_backward"]


def test_a_dropped_part_fails_the_skill(tmp_path: Path) -> None:
    world = world_at(tmp_path / "world.sqlite", reorient_outcomes=("drop",))
    policy = SimPolicy(world, SERIAL, VLA, WORKSPACE)
    with serve(policy) as (_, client):
        outcome = skill(client, Arm(LOOK_TOP), "flip_backward")
    assert outcome.status == "failed" and outcome.reported == "failed"
    assert "'drop'" in outcome.detail
    assert world.get(SERIAL).location == "floor"
    assert policy.runs == [SkillRun("flip_backward", "sim-vla.c0001", "failed", "drop")]


# ---- the VLM ------------------------------------------------------------------------------------


@pytest.fixture
def vlm(world: SimWorld) -> Iterator[FakeChatServer]:
    """A chat server that must be asked about the cube's concepts, answering from `world`."""
    with fake_chat_server(concept_ids=list(cube_index().concepts)) as server:
        SimVlm(world, SERIAL).install(server)
        yield server


@pytest.mark.parametrize("instruction", [
    INSTRUCTION, "Check the locating bore and hole 2", "inspect bolt hole 3, please"])
def test_grounding_answers_as_the_embedded_grounder(vlm: FakeChatServer,
                                                    instruction: str) -> None:
    spec = cube_index().spec
    expected = list(ground_by_vocabulary(instruction, spec).concepts)
    with OpenAIChatGrounder(vlm.base_url, "fake-vlm") as grounder:
        proposal = grounder.ground(instruction, spec)
    assert expected and proposal.conforms
    assert proposal.value == expected


def look_png(world: SimWorld, view: str, command: str) -> tuple[bytes, set[str]]:
    """A PNG of the camera frame carrying a simulated LOOK of `view`, and its true regions."""
    ix = cube_index()
    look = SimCell(world).look(SERIAL, view, list(ix.looks[view].target_slots), 2, command)
    regions = {v["region"] for v in json.loads(look.image)["visible"]}
    return encode_png(encode_observation(look.image, 160, 120)), regions


def test_region_matching_scores_each_visible_slots_true_region_highest(
        world: SimWorld, vlm: FakeChatServer) -> None:
    ix = cube_index()
    SimCell(world).reorient(SERIAL, "flip_right", "setup.c0001")   # not the arrival config
    seen = set()
    with OpenAIChatRegionMatcher(vlm.base_url, "fake-vlm", image_type=None) as matcher:
        for view in ix.looks:
            png, truth = look_png(world, view, f"look.{view}")
            scores = matcher.match(png, ix.region_descriptions(), view).value
            assert set(scores) == set(ix.regions)
            assert set(sorted(scores, key=scores.__getitem__)[-len(truth):]) == truth
            seen |= truth
    assert len(seen) == len(ix.looks)


def test_region_scores_are_the_simulated_cells_draws(tmp_path: Path) -> None:
    ix = cube_index()
    world, twin = world_at(tmp_path / "a.sqlite"), world_at(tmp_path / "b.sqlite")
    regions = [{"id": r, "signature": ix.regions[r].signature.model_dump()} for r in ix.regions]
    with fake_chat_server() as server, \
            OpenAIChatRegionMatcher(server.base_url, "fake-vlm", image_type=None) as matcher:
        SimVlm(world, SERIAL).install(server)
        for k, view in enumerate(ix.looks, start=1):
            png, _ = look_png(world, view, "look")
            payload = SimCell(twin).look(SERIAL, view, list(ix.looks[view].target_slots), 2,
                                         "look").image
            got = matcher.match(png, ix.region_descriptions(), view).value
            assert got == SimCell(twin).match(SERIAL, payload, regions, f"twin.c{k:04d}")


def test_a_frame_without_a_payload_shows_no_region(vlm: FakeChatServer) -> None:
    ix = cube_index()
    photo = np.random.default_rng(3).integers(0, 256, (120, 160, 3), dtype=np.uint8)
    with OpenAIChatRegionMatcher(vlm.base_url, "fake-vlm", image_type=None) as matcher:
        scores = matcher.match(encode_png(photo), ix.region_descriptions(), "look_top").value
    assert scores == dict.fromkeys(ix.regions, 0.05)
