"""The benchmark world's data contract: every object, task and PASS/FAIL pair is sound.

For each `specs/world/*.yaml` object: its specification validates and its specimen fits it;
it has the presentation the paper prescribes for its family; each task's deterministic
grounding and expansion reach the recorded ground truth; the PASS/FAIL pair brackets the
as-built values; and the compiled LOOK set is minimal by exhaustive search.
"""

from __future__ import annotations

from collections import Counter
from itertools import combinations

import pytest

from app.domain.conformance import evaluate
from app.domain.correspondence import compile_look_set, distinguishes
from app.domain.scope import expand, ground_by_vocabulary
from app.domain.spec import SpecIndex, parse_specification
from app.domain.spec.model import UPPER_LIMIT_CHARACTERISTICS
from app.world import CNC_LEVEL, LEVELS, TASK_FAMILIES, Workpiece, load_world, scope_levels

WORLD = load_world()
NAMES = [w.name for w in WORLD]
# A reference value must sit this deep inside its zone (fraction of the half band or of the
# upper limit) for a correct measurement to be a robust PASS in the simulated cell.
PASS_MARGIN = 0.4
FAMILY_CONFIGURATIONS = {"cube": 5, "stepped_block": 5, "cylinder": 2, "bracket": 2}
# The CNC tier: each part borrows the presentation model of one paper family.
CNC_PARTS = {"cnc-manifold": "cube", "cnc-flange": "cylinder"}


def piece(name: str) -> Workpiece:
    return next(w for w in WORLD if w.name == name)


def presentation_family(w: Workpiece) -> str:
    """The paper family whose presentation model the object uses (its own, or a CNC part's)."""
    return CNC_PARTS[w.name] if w.entry.family == "cnc" else w.entry.family


def test_the_world_has_four_families_at_three_levels() -> None:
    paper = [w for w in WORLD if w.entry.level in LEVELS]
    assert len(paper) == 12
    cells = Counter((w.entry.family, w.entry.level) for w in paper)
    assert set(cells) == {(f, lv) for f in FAMILY_CONFIGURATIONS for lv in LEVELS}
    assert set(cells.values()) == {1}
    assert sum(len(w.entry.configurations) * 3 for w in WORLD if w.entry.tier == "L1") == 42
    assert sum(len(w.entry.configurations) * 3 for w in WORLD if w.entry.tier == "L2") == 84


def test_the_cnc_tier_holds_the_two_mixed_feature_parts_last() -> None:
    cnc = [w for w in WORLD if w.entry.tier == CNC_LEVEL]
    assert {w.name for w in cnc} == set(CNC_PARTS)
    assert all(w.entry.family == "cnc" and w.entry.level == CNC_LEVEL for w in cnc)
    assert WORLD[-len(cnc):] == cnc, "the CNC tier comes after the paper objects"
    assert sum(len(w.entry.configurations) * 3 for w in cnc) == 21
    for w in cnc:
        types = {f.type for f in w.spec.features}
        assert {"hole", "counterbore", "groove"} <= types, w.name
        assert "step" in types or any(r.characteristic == "defect_depth"
                                      for r in w.spec.requirements), w.name
        kinds = Counter(c.kind for c in w.spec.concepts)
        assert kinds["group"] >= 3 and kinds["function"] >= 2, w.name
        assert {r.characteristic for r in w.spec.requirements} >= {"spacing", "consistency"}
        inspected = {r.region for r in w.spec.requirements if r.region}
        assert len(inspected) >= 2, w.name
        spanning = [t.id for t in w.entry.tasks
                    if len(scope_levels(w.index, t.scope)[0]) >= 2]
        assert len(spanning) >= 2, (w.name, spanning)


@pytest.mark.parametrize("name", NAMES)
def test_documents_validate_and_agree(name: str) -> None:
    w = piece(name)
    assert w.spec.family == presentation_family(w)
    assert w.spec.id == w.entry.specification
    assert w.specimen.specification == w.spec.id
    assert set(w.reference) == {r.id for r in w.spec.requirements}


@pytest.mark.parametrize("name", NAMES)
def test_presentation_model_of_the_family(name: str) -> None:
    w = piece(name)
    ix = w.index
    wanted = FAMILY_CONFIGURATIONS[presentation_family(w)]
    assert len(ix.configurations) >= wanted
    chosen = w.entry.configurations
    assert len(chosen) == wanted and len(set(chosen)) == wanted
    assert set(chosen) <= set(ix.configurations)
    for a, b in combinations(chosen, 2):
        assert b not in ix.equivalence_class(a), f"{a} and {b} are declared equivalent"
    assert ix.skills, "a family needs reorientation skills"
    # every benchmark configuration reaches every other through the declared skills
    for start in chosen:
        reached, frontier = {start}, [start]
        while frontier:
            x = frontier.pop()
            for skill in ix.skills:
                y = ix.apply_skill(x, skill)
                if y is not None and y not in reached:
                    reached.add(y)
                    frontier.append(y)
        assert set(chosen) <= reached, f"{start} cannot reach {set(chosen) - reached}"


@pytest.mark.parametrize("name", NAMES)
def test_two_tasks_per_family_with_different_scopes(name: str) -> None:
    tasks = piece(name).entry.tasks
    assert Counter(t.family for t in tasks) == {f: 2 for f in TASK_FAMILIES}
    assert len({t.instruction for t in tasks}) == len(tasks)
    for family in TASK_FAMILIES:
        a, b = (t for t in tasks if t.family == family)
        assert set(a.scope) != set(b.scope), f"{a.id} and {b.id} have the same scope"


@pytest.mark.parametrize("name", NAMES)
def test_grounding_and_expansion_reach_the_ground_truth(name: str) -> None:
    w = piece(name)
    for t in w.entry.tasks:
        grounded = ground_by_vocabulary(t.instruction, w.spec)
        assert set(grounded.concepts) == set(t.concepts), (t.id, grounded.matched)
        scope = expand(w.index, grounded.concepts)
        assert set(scope) == set(t.scope), (t.id, sorted(set(scope) ^ set(t.scope)))
        assert t.fail in t.scope
        faces, _, _ = scope_levels(w.index, t.scope)
        assert faces, t.id


@pytest.mark.parametrize("name", NAMES)
def test_base_specification_is_a_robust_reference_pass(name: str) -> None:
    w = piece(name)
    for r in w.spec.requirements:
        value = w.reference[r.id]
        assert evaluate(r, value).conforming, (r.id, value)
        if r.characteristic in UPPER_LIMIT_CHARACTERISTICS:
            assert r.upper_limit_mm is not None
            assert value <= (1 - PASS_MARGIN) * r.upper_limit_mm, (r.id, value)
        else:
            assert r.nominal_mm is not None and r.tolerance_mm is not None
            assert abs(value - r.nominal_mm) <= (1 - PASS_MARGIN) * r.tolerance_mm, (r.id, value)


@pytest.mark.parametrize("name", NAMES)
def test_fail_specification_moves_one_task_relevant_boundary(name: str) -> None:
    w = piece(name)
    for t in w.entry.tasks:
        passing, failing = w.pair(t.id)
        assert w.reference_verdict(passing, t.scope)
        assert not w.reference_verdict(failing, t.scope)
        fail_index = SpecIndex(parse_specification(failing))
        broken = [r for r in t.scope
                  if not evaluate(fail_index.requirements[r], w.reference[r]).conforming]
        assert broken == [t.fail], t.id
        changed = [r.id for r in fail_index.spec.requirements
                   if r != w.index.requirements[r.id]]
        assert changed == [t.fail], t.id
        req = fail_index.requirements[t.fail]
        if req.characteristic not in UPPER_LIMIT_CHARACTERISTICS:
            assert req.tolerance_mm == w.index.requirements[t.fail].tolerance_mm
        else:
            # the as-built value must stand clear of the measurement noise floor
            assert w.reference[t.fail] >= 0.008, (t.id, w.reference[t.fail])


def _separates(ix: SpecIndex, views: tuple[str, ...]) -> bool:
    configs = list(ix.configurations)
    return all(b in ix.equivalence_class(a) or distinguishes(ix, a, b, views)
               for a, b in combinations(configs, 2))


@pytest.mark.parametrize("name", NAMES)
def test_compiled_look_set_is_minimal_by_exhaustive_search(name: str) -> None:
    ix = piece(name).index
    chosen = compile_look_set(ix)
    assert _separates(ix, chosen), f"{chosen} leaves two configurations indistinguishable"
    library = [v.id for v in ix.spec.presentation.looks]
    for size in range(1, len(chosen)):
        for subset in combinations(library, size):
            assert not _separates(ix, subset), f"{subset} is smaller than {chosen} and separates"
