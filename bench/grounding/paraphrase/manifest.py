"""The paraphrase manifest of the full-system experiment: world tasks asked in users' words.

Every corpus instruction whose minimum scope (Expand_S of its required requirements) is exactly
a world task's required scope R* becomes a unit of that task with the instruction as the work
order's words: the task's reference-PASS and reference-FAIL specifications, a configuration
and a seed as `app.benchmark.manifest.generate` chooses them. Run through the service, the
episodes measure γ (scope omission) on words the system was not written from; the units of the
corpus's held-out split are marked, so γ is reported for both splits.

    .venv/bin/python -m bench.grounding.paraphrase.manifest     # writes paraphrase.yaml
    frame bench full-system --manifest bench/full_system/paraphrase.yaml
"""

from __future__ import annotations

from app.benchmark.manifest import CELL_FAULTS, MANIFESTS, Unit, units_digest, write
from app.domain.episode.events import Budgets
from app.sim.world import SimFaults
from app.world import load_world
from bench.grounding.paraphrase.__main__ import corpus, minimum_scope

NAME = "paraphrase"
SEED_BASE = 70000
METHODS = ["frame"]      # γ is the grounder's: the baselines take the same words differently


def units() -> list[Unit]:
    """One unit per corpus instruction that asks for exactly a world task's scope."""
    world = {w.name: w for w in load_world()}
    out: list[Unit] = []
    counts: dict[str, int] = {}
    for case in corpus():
        w = world.get(case.workpiece)
        if case.required is None or w is None:
            continue
        least = set(minimum_scope(case))
        task = next((t for t in w.entry.tasks if set(t.scope) == least), None)
        if task is None:
            continue
        k = counts.get(f"{w.name}.{task.id}", 0)
        counts[f"{w.name}.{task.id}"] = k + 1
        configs = w.entry.configurations
        i = sorted(world).index(w.name)
        j = [t.id for t in w.entry.tasks].index(task.id)
        out.append(Unit(id=f"{w.name}.{task.id}.p{k}", object=w.name, task=task.id,
                        configuration=configs[(k + j) % len(configs)],
                        seed=SEED_BASE + 1000 * i + 20 * k + j, required=task.scope,
                        instruction=case.text, held_out=case.held_out))
    return out


def main() -> None:
    """Write bench/full_system/paraphrase.yaml."""
    us = units()
    doc = {"schema": "frame-manifest/1", "name": NAME, "version": 1,
           "description": "world tasks asked in users' words: every paraphrase-corpus "
                          "instruction whose minimum scope is exactly a task's R*, FRAME only "
                          "(γ is the grounder's), held-out units marked",
           "methods": METHODS,
           "faults": SimFaults.model_validate(CELL_FAULTS).model_dump(mode="json"),
           "budgets": Budgets().model_dump(), "timeout_s": 900.0,
           "units_sha256": units_digest(us),
           "units": [u.model_dump(mode="json", exclude_none=True) for u in us]}
    write(doc, MANIFESTS / f"{NAME}.yaml", by="python -m bench.grounding.paraphrase.manifest")
    held = sum(1 for u in us if u.held_out)
    print(f"{NAME}: {len(us)} units ({held} from the held-out split)")


if __name__ == "__main__":
    main()
