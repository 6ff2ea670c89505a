"""The simulated VLM's confusion modes, and what the correspondence gate makes of them."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from app.domain.correspondence import gate
from app.domain.spec import SpecIndex, parse_specification
from app.sim.cell import MISCOUNT_GAP, SimCell, _similarity, draw_key
from app.sim.world import SimFaults, SimWorld, draw, new_part
from bench.correspondence.run import direct_judgment
from tests.factories import spec_document, specimen_document

COMMANDS = [f"ep.c{i:04d}" for i in range(12)]


def cell_with(tmp_path: Path, configuration: str = "A-up.E-left", spec: str = "cube-l1",
              seed: int = 3, **faults: Any) -> tuple[SimCell, SpecIndex]:
    doc = spec_document(spec)
    world = SimWorld(tmp_path / "world.sqlite")
    world.place(new_part("P1", doc, specimen_document(), configuration, seed,
                         SimFaults(**faults)))
    return SimCell(world), SpecIndex(parse_specification(doc))


def regions(ix: SpecIndex) -> list[dict[str, Any]]:
    return [{"id": r.id, "signature": r.signature.model_dump()} for r in ix.spec.regions]


def scores(cell: SimCell, ix: SpecIndex, view: str, command: str) -> dict[str, float]:
    obs = cell.look("P1", view, list(ix.looks[view].target_slots), 1, f"look-{command}")
    return cell.match("P1", obs.image, regions(ix), command)


def old_match(seed: int, image: bytes, regs: list[dict[str, Any]], command: str,
              noise: float, confusion: float) -> dict[str, float]:
    """`SimCell.match` as it was before the confusion modes (its sharp-image branch)."""
    seen = json.loads(image)
    rng = draw(seed, "vlm", draw_key(command))   # draws are keyed by the command ordinal
    out: dict[str, float] = {}
    for reg in regs:
        base = max(_similarity(v["signature"], reg["signature"]) for v in seen["visible"])
        out[reg["id"]] = float(np.clip(base + rng.normal(0.0, noise), 0.0, 1.0))
    if rng.random() < confusion:
        ids = sorted(out)
        a, b = rng.choice(len(ids), size=2, replace=False)
        out[ids[a]], out[ids[b]] = out[ids[b]], out[ids[a]]
    return out


def test_with_every_confusion_mode_off_the_scores_are_the_old_ones(tmp_path: Path) -> None:
    cell, ix = cell_with(tmp_path, vlm_noise=0.05, vlm_confusion_rate=0.5)
    for view in ("look_top", "look_left"):
        for command in COMMANDS:
            obs = cell.look("P1", view, list(ix.looks[view].target_slots), 1, "l")
            new = cell.match("P1", obs.image, regions(ix), command)
            assert new == old_match(3, obs.image, regions(ix), command, 0.05, 0.5)


def test_a_duplicate_face_makes_the_side_view_read_the_top_region(tmp_path: Path) -> None:
    cell, ix = cell_with(tmp_path, vlm_duplicate_face_rate=1.0)
    for command in COMMANDS:
        side = scores(cell, ix, "look_left", command)
        top = scores(cell, ix, "look_top", command)
        assert max(side, key=lambda r: side[r]) == "face_A"  # the top's region, not face_E
        assert max(top, key=lambda r: top[r]) == "face_A"   # the top view itself is unaffected


def test_a_miscount_scores_a_hole_count_off_by_one_nearly_as_high(tmp_path: Path) -> None:
    # face_A has four holes; face_E three, face_D two (off by two: not a miscount).
    cell, ix = cell_with(tmp_path, vlm_noise=0.0, vlm_miscount_rate=1.0)
    top = scores(cell, ix, "look_top", "c1")
    assert abs(top["face_A"] - top["face_E"] - MISCOUNT_GAP) < 1e-9
    assert top["face_D"] < 0.5
    calm, _ = cell_with(tmp_path / "calm", vlm_noise=0.0)
    assert scores(calm, ix, "look_top", "c1")["face_E"] < 0.5


def test_a_missed_counterbore_reads_the_counterbored_face_as_plain_holes(tmp_path: Path) -> None:
    # validation-cube: face_A has two counterbores, face_D two plain holes in the same layout.
    cell, ix = cell_with(tmp_path, "A-up.B-left", "validation-cube", vlm_noise=0.0,
                         vlm_missed_counterbore_rate=1.0)
    top = scores(cell, ix, "look_top", "c1")
    assert max(top, key=lambda r: top[r]) == "face_D"
    assert top["face_A"] < 0.5


def test_a_view_showing_several_slots_errs_more_often(tmp_path: Path) -> None:
    cell, ix = cell_with(tmp_path, vlm_noise=0.0, vlm_miscount_rate=0.5,
                         vlm_multiview_penalty=1.0)

    def miscounted(slots: list[str], tell: str, command: str) -> bool:
        obs = cell.look("P1", "wide", slots, 1, "l")
        return cell.match("P1", obs.image, regions(ix), command)[tell] > 0.9

    # up shows face_A (4 holes): a miscount lifts face_E (3); up + west adds face_E itself,
    # whose miscount lifts face_D (2).
    commands = [f"ep.c{i:04d}" for i in range(40)]
    single = sum(miscounted(["up"], "face_E", c) for c in commands)
    double = sum(miscounted(["up", "west"], "face_D", c) for c in commands)
    assert 0 < single < len(commands)
    assert double == len(commands)  # 0.5 x (1 + 1 x one extra slot) = 1


def test_the_gate_withholds_what_direct_judgment_gets_wrong_on_a_duplicate_face(
        tmp_path: Path) -> None:
    # Truth A-up.D-left; the side view reads face_A too: direct judgment's assignment maps two
    # physical faces to one specification face, which it releases as a (wrong) answer.
    cell, ix = cell_with(tmp_path, "A-up.D-left", vlm_noise=0.01, vlm_duplicate_face_rate=1.0)
    for command in COMMANDS:
        observed = {v: scores(cell, ix, v, f"{command}-{v}") for v in ("look_top", "look_left")}
        assert direct_judgment(ix, observed) is None
        decision = gate(ix, observed)
        assert decision.configuration in (None, "A-up.D-left")
