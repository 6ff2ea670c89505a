"""The benchmark world: workpieces of four families at three levels, and their task sets.

Each object is a `frame-world/1` document in `specs/world/`: which specification and specimen
it is, the legal configurations the benchmarks present it in, and two instructions per task
family T1-T5, each with its ground-truth concepts and leaf scope and the one task-relevant
requirement whose boundary its FAIL specification moves.

The PASS/FAIL pair of a task is derived, not stored: the reference-PASS specification is the
object's specification itself (every shipped object conforms on its as-built values, which the
contract tests check), and the FAIL specification moves one boundary of the named requirement
so that the as-built value lies beyond it (`fail_boundary`). Derivation is pure and
deterministic, so a pair has the same revisions on every machine.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, field_validator

from app.domain.conformance import evaluate
from app.domain.spec import Specification, SpecIndex, parse_specification
from app.domain.spec.model import UPPER_LIMIT_CHARACTERISTICS, Identifier
from app.sim.specimen import Specimen, parse_specimen, reference_values

SPECS = Path(__file__).resolve().parent.parent / "specs"
WORLD = SPECS / "world"
TASK_FAMILIES = ("T1", "T2", "T3", "T4", "T5")
TASK_FAMILY_NAMES = {"T1": "named feature", "T2": "surface anomaly / form",
                     "T3": "relation / GD&T", "T4": "declared group / interface",
                     "T5": "functional goal"}
LEVELS = ("L1", "L2A", "L2B")
# The CNC tier: CNC-like parts with mixed features, beside the paper's four families x LEVELS.
CNC_LEVEL = "CNC"
WORLD_LEVELS = (*LEVELS, CNC_LEVEL)
# How far beyond a moved boundary the as-built value lies: a bilateral zone is shifted by this
# many tolerances past the value, an upper limit is set to this fraction of it.
FAIL_SHIFT_TOLERANCES = 1.0
FAIL_UPPER_FRACTION = 0.5


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Task(_Frozen):
    """One benchmark instruction with its ground truth."""

    id: Identifier
    family: Literal["T1", "T2", "T3", "T4", "T5"]
    instruction: str = Field(min_length=1, max_length=500)
    concepts: tuple[Identifier, ...] = Field(min_length=1)
    scope: tuple[Identifier, ...] = Field(min_length=1)
    fail: Identifier


class WorldObject(_Frozen):
    """A benchmark workpiece: specification, specimen, benchmark configurations and tasks."""

    schema_: Literal["frame-world/1"] = Field(alias="schema")
    object: Identifier
    family: Literal["cube", "cylinder", "bracket", "stepped_block", "cnc"]
    level: Literal["L1", "L2A", "L2B", "CNC"]
    description: str = ""
    specification: str
    specimen: str
    configurations: tuple[Identifier, ...] = Field(min_length=1)
    tasks: tuple[Task, ...] = Field(min_length=1)

    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True)

    @field_validator("tasks")
    @classmethod
    def _unique(cls, tasks: tuple[Task, ...]) -> tuple[Task, ...]:
        ids = [t.id for t in tasks]
        if len(set(ids)) != len(ids):
            raise ValueError("task ids must be unique within an object")
        return tasks

    @property
    def tier(self) -> str:
        """L1, L2 (the paper reports L2A and L2B together) or CNC."""
        if self.level == CNC_LEVEL:
            return CNC_LEVEL
        return "L1" if self.level == "L1" else "L2"

    def task(self, task_id: str) -> Task:
        """The task with this id."""
        return next(t for t in self.tasks if t.id == task_id)


def _load_yaml(path: Path) -> dict[str, Any]:
    # libyaml's loader when PyYAML has it: the pure-Python one took 4 s to read the world
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return dict(yaml.load(path.read_text(encoding="utf-8"), Loader=loader))  # noqa: S506


@dataclass(frozen=True)
class Workpiece:
    """A world object with its documents loaded and indexed."""

    entry: WorldObject
    spec_document: Mapping[str, Any]
    specimen_document: Mapping[str, Any]

    @cached_property
    def spec(self) -> Specification:
        """The validated specification."""
        return parse_specification(self.spec_document)

    @cached_property
    def index(self) -> SpecIndex:
        """Its index."""
        return SpecIndex(self.spec)

    @cached_property
    def specimen(self) -> Specimen:
        """The validated specimen."""
        return parse_specimen(self.specimen_document, self.index)

    @cached_property
    def reference(self) -> dict[str, float]:
        """m_ref: the as-built value of every requirement."""
        return reference_values(self.index, self.specimen)

    @property
    def name(self) -> str:
        """The object id."""
        return self.entry.object

    def pair(self, task_id: str) -> tuple[dict[str, Any], dict[str, Any]]:
        """The task's (reference-PASS, reference-FAIL) specification documents."""
        task = self.entry.task(task_id)
        fail = fail_specification(self.spec_document, self.reference, task)
        return copy.deepcopy(dict(self.spec_document)), fail

    def reference_verdict(self, document: Mapping[str, Any], scope: tuple[str, ...]) -> bool:
        """Whether the as-built values conform on `scope` under a specification document."""
        index = SpecIndex(parse_specification(document))
        return all(evaluate(index.requirements[r], self.reference[r]).conforming for r in scope)


def fail_boundary(requirement: Mapping[str, Any], reference_mm: float) -> dict[str, float]:
    """The limit fields of a requirement moved so that `reference_mm` lies beyond one boundary.

    Bilateral (eq. 20): the zone keeps its width and is shifted below the value until its upper
    limit lies `FAIL_SHIFT_TOLERANCES` tolerances under it. Upper limit (eq. 21): the limit
    becomes `FAIL_UPPER_FRACTION` of the value.
    """
    if requirement["characteristic"] in UPPER_LIMIT_CHARACTERISTICS:
        return {"upper_limit_mm": round(FAIL_UPPER_FRACTION * reference_mm, 6)}
    tol = float(requirement["tolerance_mm"])
    return {"nominal_mm": round(reference_mm - (1.0 + FAIL_SHIFT_TOLERANCES) * tol, 6)}


def fail_specification(document: Mapping[str, Any], reference: Mapping[str, float],
                       task: Task) -> dict[str, Any]:
    """The task's reference-FAIL specification: `task.fail`'s boundary moved past m_ref."""
    doc = copy.deepcopy(dict(document))
    rid = task.fail
    moved: dict[str, float] = {}
    for req in doc["requirements"]:
        if req["id"] == rid:
            moved = fail_boundary(req, reference[rid])
            req.update(moved)
    if not moved:
        raise KeyError(f"task {task.id}: no requirement {rid}")
    doc["id"] = f"{doc['id']}.{task.id}.fail"[:64]
    change = ", ".join(f"{k} {v:g}" for k, v in moved.items())
    doc["title"] = f"{doc['title']} (reference-FAIL for {task.id}: {rid} {change})"[:200]
    parse_specification(doc)
    return doc


def load_object(path: Path) -> Workpiece:
    """One world object with its documents."""
    entry = WorldObject.model_validate(_load_yaml(path))
    return Workpiece(entry, _load_yaml(SPECS / f"{entry.specification}.yaml"),
                     _load_yaml(SPECS / f"{entry.specimen}.yaml"))


def load_world(folder: Path = WORLD) -> list[Workpiece]:
    """Every world object, in family then level order (the CNC tier last)."""
    pieces = [load_object(p) for p in sorted(folder.glob("*.yaml"))]
    order = {"cube": 0, "stepped_block": 1, "cylinder": 2, "bracket": 3, "cnc": 4}
    return sorted(pieces, key=lambda w: (order[w.entry.family],
                                         WORLD_LEVELS.index(w.entry.level), w.name))


def scope_levels(index: SpecIndex, requirement_ids: tuple[str, ...] | list[str]
                 ) -> tuple[frozenset[str], frozenset[str], frozenset[str]]:
    """The faces, features and leaf requirements a scope covers (the paper's three levels).

    A relation contributes its constituents' faces and features.
    """
    faces: set[str] = set()
    features: set[str] = set()
    for rid in requirement_ids:
        req = index.requirements[rid]
        for part in (req, *(index.requirements[q] for q in req.relates)):
            if part.region:
                faces.add(part.region)
            if part.feature:
                features.add(part.feature)
    return frozenset(faces), frozenset(features), frozenset(requirement_ids)
