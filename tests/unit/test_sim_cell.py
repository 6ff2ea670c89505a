"""The simulated cell: reproducible draws, VLM noise model, VLA failure modes, sorting."""

from __future__ import annotations

import json
from pathlib import Path

from app.domain.episode.measurement import initial_plan
from app.domain.metrology.scan import scan_to_bytes
from app.sim.cell import SimCell
from app.sim.world import SimFaults, SimWorld, new_part
from tests.factories import cube_index, spec_document, specimen_document


def cell_with(tmp_path: Path, seed: int = 3, **faults: object) -> SimCell:
    world = SimWorld(tmp_path / "world.sqlite")
    world.place(new_part("P1", spec_document(), specimen_document(), "A-up.E-left", seed,
                         SimFaults(**faults)))
    return SimCell(world)


def regions() -> list[dict]:
    ix = cube_index()
    return [{"id": r.id, "signature": r.signature.model_dump()} for r in ix.spec.regions]


def test_the_same_seed_and_command_reproduce_the_same_scan(tmp_path: Path) -> None:
    ix = cube_index()
    plan = initial_plan(ix, "face_A", ["H1-DIA"])
    a = cell_with(tmp_path / "a", seed=3).scan("P1", plan, "ep.c0003")[0]
    b = cell_with(tmp_path / "b", seed=3).scan("P1", plan, "ep.c0003")[0]
    c = cell_with(tmp_path / "c", seed=4).scan("P1", plan, "ep.c0003")[0]
    assert scan_to_bytes(a) == scan_to_bytes(b)
    assert scan_to_bytes(a) != scan_to_bytes(c)


def test_the_vlm_scores_the_true_region_highest_unless_blurred(tmp_path: Path) -> None:
    cell = cell_with(tmp_path, ambiguous_look_rounds=1)
    top = cell.look("P1", "look_top", ["up"], 1, "c1")
    left_blurred = cell.look("P1", "look_left", ["west"], 1, "c2")
    left_sharp = cell.look("P1", "look_left", ["west"], 2, "c3")
    s_top = cell.match("P1", top.image, regions(), "m1")
    assert max(s_top, key=s_top.get) == "face_A"
    s_blur = cell.match("P1", left_blurred.image, regions(), "m2")
    assert max(s_blur.values()) - min(s_blur.values()) < 0.25
    s_left = cell.match("P1", left_sharp.image, regions(), "m3")
    assert max(s_left, key=s_left.get) == "face_E"
    assert json.loads(top.image)["visible"][0]["region"] == "face_A"


def test_forced_vla_outcomes_change_the_physical_configuration(tmp_path: Path) -> None:
    cell = cell_with(tmp_path, reorient_outcomes=("noop", "wrong_flip", "success", "drop"))
    world = cell.world
    assert cell.reorient("P1", "flip_backward", "r1")[0] == "succeeded"
    assert world.get("P1").configuration == "A-up.E-left"          # no-op
    cell.reorient("P1", "flip_backward", "r2")
    assert world.get("P1").configuration == cube_index().apply_skill("A-up.E-left", "flip_right")
    before = world.get("P1").configuration
    cell.reorient("P1", "flip_backward", "r3")
    assert world.get("P1").configuration == cube_index().apply_skill(before, "flip_backward")
    reported, prov = cell.reorient("P1", "flip_backward", "r4")
    assert reported == "failed" and prov["sim_outcome"] == "drop"
    assert world.get("P1").location == "floor"
    # a motion is applied once per command, however often it is re-sent
    cell.reorient("P1", "flip_backward", "r4")
    assert world.get("P1").reorients == 4


def test_sorting_twice_leaves_the_part_in_its_bin(tmp_path: Path) -> None:
    cell = cell_with(tmp_path)
    cell.sort("P1", "pass", "s1")
    cell.sort("P1", "pass", "s1")
    assert cell.world.get("P1").location == "pass"
