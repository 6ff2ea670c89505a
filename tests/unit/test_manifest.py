"""Episode manifests: the shipped ones are frozen, valid and sized as documented."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest
import yaml

from app.benchmark.manifest import MANIFESTS, ManifestError, load_manifest, units_digest
from app.world import load_world

WORLD = load_world()


@pytest.mark.parametrize("name", ["default", "extended", "quick"])
def test_shipped_manifests_load_against_the_world(name: str) -> None:
    m = load_manifest(MANIFESTS / f"{name}.yaml", WORLD)
    assert m.methods == ("frame", "exhaustive", "vlm_direct")
    assert len({u.id for u in m.units}) == len(m.units)
    assert len({u.seed for u in m.units}) == len(m.units)     # no two units share draws
    assert {w.entry.tier for w in WORLD if w.name in {u.object for u in m.units}} == {
        "L1", "L2", "CNC"}


def test_the_extended_manifest_has_over_a_thousand_fail_spec_units() -> None:
    m = load_manifest(MANIFESTS / "extended.yaml", WORLD)
    assert len(m.units) >= 1000
    per_object = Counter(u.object for u in m.units)
    assert set(per_object) == {w.name for w in WORLD}
    assert set(per_object.values()) == {80}


def _copy(tmp_path: Path, edit: object) -> Path:
    doc = yaml.safe_load((MANIFESTS / "quick.yaml").read_text(encoding="utf-8"))
    edit(doc)  # type: ignore[operator]
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return path


def test_a_hand_edited_unit_list_is_refused(tmp_path: Path) -> None:
    path = _copy(tmp_path, lambda d: d["units"][0].update(seed=1))
    with pytest.raises(ManifestError, match="units_sha256"):
        load_manifest(path, WORLD)


@pytest.mark.parametrize("field, value, message", [
    ("object", "no-such-part", "unknown object"),
    ("task", "T9z", "has no task"),
    ("configuration", "Z-up.Q-left", "not a legal configuration"),
    ("required", ["H1-DIA"], "required scope differs"),
])
def test_a_unit_the_world_cannot_run_is_named(tmp_path: Path, field: str, value: object,
                                              message: str) -> None:
    def edit(d: dict) -> None:
        d["units"][0][field] = value
        from app.benchmark.manifest import Unit
        d["units_sha256"] = units_digest([Unit(**u) for u in d["units"]])

    with pytest.raises(ManifestError, match=message):
        load_manifest(_copy(tmp_path, edit), WORLD)


def test_the_paraphrase_manifest_asks_world_tasks_in_the_corpus_words() -> None:
    # frozen like the others; every unit's words are a corpus instruction whose minimum scope
    # is the task's R*, and the held-out ones are marked as the corpus splits them
    from bench.grounding.paraphrase.__main__ import corpus, minimum_scope

    m = load_manifest(MANIFESTS / "paraphrase.yaml", WORLD)
    assert m.methods == ("frame",) and len(m.units) >= 100
    cases = {(c.workpiece, c.text): c for c in corpus()}
    tasks = {(w.name, t.id): t for w in WORLD for t in w.entry.tasks}
    for u in m.units:
        case = cases[(u.object, u.instruction)]
        assert u.instruction != tasks[(u.object, u.task)].instruction
        assert set(minimum_scope(case)) == set(u.required)
        assert u.held_out == case.held_out
    assert 0 < sum(1 for u in m.units if u.held_out) < len(m.units)
