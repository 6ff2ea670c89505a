"""Frozen, versioned episode manifests for the full-system experiment.

A manifest lists benchmark units explicitly: object (part + specimen), task (instruction and
its required scope R*), initial configuration and seed. Every unit is run by every method twice,
with its reference-PASS and its reference-FAIL specification, under identical conditions (the
same seed, hence the same placement and the same simulated VLM/VLA/profiler draws for the same
command ordinals). The cell's fault profile, the budgets and the common timeout are part of the
manifest, so the file alone fixes what was run. `generate` writes the unit list once;
afterwards the file is the definition (its `units_sha256` is checked on load), so a change to
the world that would silently change a manifest is caught instead.

    python -m app.benchmark.manifest   # (re)writes bench/full_system/{default,extended,quick}.yaml
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field

from app.domain.episode.events import Budgets, Method
from app.sim.world import SimFaults
from app.world import Workpiece, load_world

REPO = Path(__file__).resolve().parent.parent.parent
MANIFESTS = REPO / "bench" / "full_system"
METHODS: tuple[Method, ...] = ("frame", "exhaustive", "vlm_direct")

# The cell every method shares in the experiment: a VLA that sometimes does nothing, flips the
# wrong way or drops the part, and a region-matching VLM with the confusions the correspondence
# benchmark calibrates (a miscount, a counterbore read as a hole, a side view reading the top).
CELL_FAULTS: dict[str, float] = {
    "vla_noop_rate": 0.03, "vla_wrong_flip_rate": 0.03, "vla_drop_rate": 0.005,
    "vlm_noise": 0.05, "vlm_confusion_rate": 0.01, "vlm_miscount_rate": 0.03,
    "vlm_missed_counterbore_rate": 0.03, "vlm_duplicate_face_rate": 0.10,
    "vlm_multiview_penalty": 0.5,
}


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Unit(_Frozen):
    """One benchmark unit: run with both specifications by every method."""

    id: str
    object: str
    task: str
    configuration: str
    seed: int
    required: tuple[str, ...] = Field(min_length=1)
    # the work order's words when they are not the task's own: a user's paraphrase with the
    # same required scope (the paraphrase manifest draws them from bench/grounding/paraphrase)
    instruction: str | None = None
    held_out: bool | None = None        # the paraphrase is in the corpus's held-out split


class Manifest(_Frozen):
    """A frozen list of units with the conditions they run under."""

    schema_: Literal["frame-manifest/1"] = Field(alias="schema")
    name: str
    version: int = Field(ge=1)
    description: str = ""
    methods: tuple[Method, ...] = METHODS
    faults: SimFaults = SimFaults()
    budgets: Budgets = Budgets()
    timeout_s: float = Field(default=900.0, gt=0)
    units_sha256: str
    units: tuple[Unit, ...] = Field(min_length=1)

    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True)


def units_digest(units: tuple[Unit, ...] | list[Unit]) -> str:
    """sha256 of the canonical JSON of the unit list."""
    body = json.dumps([u.model_dump(mode="json", exclude_none=True) for u in units],
                      sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(body.encode()).hexdigest()


class ManifestError(ValueError):
    """A manifest that does not describe runnable units of the shipped world."""


def load_manifest(path: Path, world: list[Workpiece] | None = None) -> Manifest:
    """Read, validate and check a manifest against the world it names."""
    try:
        loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
        m = Manifest.model_validate(yaml.load(path.read_text(encoding="utf-8"),  # noqa: S506
                                              Loader=loader))
    except (OSError, yaml.YAMLError, ValueError) as exc:
        raise ManifestError(f"{path}: {exc}") from None
    if units_digest(m.units) != m.units_sha256:
        raise ManifestError(f"{path}: units_sha256 does not match its units (edited by hand?)")
    pieces = {w.name: w for w in (world or load_world())}
    for u in m.units:
        w = pieces.get(u.object)
        if w is None:
            raise ManifestError(f"{path}: unit {u.id}: unknown object {u.object}")
        ids = {t.id for t in w.entry.tasks}
        if u.task not in ids:
            raise ManifestError(f"{path}: unit {u.id}: {u.object} has no task {u.task}")
        if u.configuration not in w.index.configurations:
            raise ManifestError(f"{path}: unit {u.id}: {u.configuration} is not a legal "
                                f"configuration of {u.object}")
        if tuple(w.entry.task(u.task).scope) != u.required:
            raise ManifestError(f"{path}: unit {u.id}: required scope differs from the world's "
                                f"ground truth for {u.object} {u.task}")
    return m


def generate(name: str, repeats: int, seed_base: int, description: str,
             objects: list[str] | None = None, tasks: list[str] | None = None) -> dict[str, Any]:
    """A manifest document: placement k of an object starts its tasks from the object's
    benchmark configurations in turn, each unit with a seed of its own (units sharing a seed
    would share every draw of the same command ordinal, so one unlucky draw would hit them all).
    """
    units: list[Unit] = []
    for i, w in enumerate(load_world()):
        if objects and w.name not in objects:
            continue
        configs = w.entry.configurations
        for k in range(repeats):
            for j, t in enumerate(w.entry.tasks):
                if tasks and t.id not in tasks:
                    continue
                x = configs[(k + j) % len(configs)]
                units.append(Unit(id=f"{w.name}.{t.id}.r{k}", object=w.name, task=t.id,
                                  configuration=x, seed=seed_base + 1000 * i + 20 * k + j,
                                  required=t.scope))
    return {"schema": "frame-manifest/1", "name": name, "version": 1,
            "description": description, "methods": list(METHODS),
            "faults": SimFaults.model_validate(CELL_FAULTS).model_dump(mode="json"),
            "budgets": Budgets().model_dump(), "timeout_s": 900.0,
            "units_sha256": units_digest(units),
            "units": [u.model_dump(mode="json", exclude_none=True) for u in units]}


def write(doc: dict[str, Any], path: Path, by: str = "python -m app.benchmark.manifest") -> None:
    """Write a manifest document (units one per line, so diffs stay readable)."""
    head = {k: v for k, v in doc.items() if k != "units"}
    lines = [f"# {doc['name']} manifest v{doc['version']}: {len(doc['units'])} units; written by "
             f"`{by}`, frozen afterwards.",
             yaml.safe_dump(head, sort_keys=False, width=100).rstrip(), "units:"]
    for u in doc["units"]:
        lines.append("  - " + json.dumps(u, separators=(", ", ": ")))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


DEFAULT = {"name": "default", "repeats": 2, "seed_base": 50000,
           "description": "every world object (L1, L2A, L2B, CNC) x its 10 tasks x 2 "
                          "placements (configuration and seed): about 17-21 min on 2 cores"}
EXTENDED = {"name": "extended", "repeats": 8, "seed_base": 50000,
            "description": "every world object x its 10 tasks x 8 placements: 1,120 units, "
                           "over 1,000 FAIL-spec episodes per method; about 75 min on 2 cores"}
QUICK = {"name": "quick", "repeats": 1, "seed_base": 5000,
         "objects": ["block-l1", "cylinder-l2a", "cnc-manifold"],
         "tasks": ["T1a", "T3a", "T5a"],
         "description": "CI smoke: three objects (one per tier) x three tasks x one placement"}


def main() -> None:
    """Write the shipped manifests."""
    MANIFESTS.mkdir(parents=True, exist_ok=True)
    for spec in (DEFAULT, EXTENDED, QUICK):
        doc = generate(**spec)  # type: ignore[arg-type]
        write(doc, MANIFESTS / f"{spec['name']}.yaml")
        print(f"{spec['name']}: {len(doc['units'])} units")


if __name__ == "__main__":
    main()
