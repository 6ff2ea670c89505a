"""Every benchmark-world task as a matched PASS/FAIL pair of episodes in the simulated cell.

For each object of `specs/world/` and each of its tasks, the reference-PASS and reference-FAIL
specifications (`app.world`) are inspected from the same start: the first of the object's
benchmark configurations in which no region of the task's scope is scannable (so the episode
must reorient), else the first one. Both run through the production workers in one process
(`InProcessCell`) on a fresh SQLite ledger, with the same seed. A pair succeeds when the PASS
spec ends PASS and the FAIL spec NO-PASS with the moved requirement among the failures.

    .venv/bin/python -m bench.world.run [--object block-l1] [--task T3a] [--seed 11]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from app.harness import InProcessCell
from app.world import Task, Workpiece, load_world, scope_levels


@dataclass(frozen=True)
class Outcome:
    """One episode's end."""

    verdict: str
    failed: tuple[str, ...]
    reorients: int
    commands: int
    reason: str | None


def start_configuration(w: Workpiece, task: Task) -> str:
    """The first benchmark configuration that exposes none of the task's faces."""
    faces, _, _ = scope_levels(w.index, task.scope)
    for x in w.entry.configurations:
        if not faces & set(w.index.scannable(x)):
            return x
    return w.entry.configurations[0]


def run_episode(cell: InProcessCell, order_id: str, spec: dict, w: Workpiece, task: Task,
                configuration: str, seed: int) -> Outcome:
    """Run one episode to its end."""
    episode = cell.start(order_id, spec=spec, specimen=dict(w.specimen_document),
                         configuration=configuration, seed=seed, instruction=task.instruction)
    state = cell.run(episode, max_steps=800).state
    failed = tuple(str(s["requirement"]) for s in state.statuses if not s.get("conforming"))
    return Outcome(state.outcome or "?", failed, state.reorients_used, state.commands_issued,
                   state.unresolved_reason)


def run(objects: list[Workpiece], task_filter: str | None, seed: int, workdir: Path) -> int:
    """Run and print every pair; returns the number of failed pairs."""
    cell = InProcessCell(workdir)
    bad = 0
    try:
        for w in objects:
            for task in w.entry.tasks:
                if task_filter and task.id != task_filter:
                    continue
                x = start_configuration(w, task)
                passing, failing = w.pair(task.id)
                t0 = time.perf_counter()
                p = run_episode(cell, f"{w.name}-{task.id}-pass-{seed}", passing, w, task, x, seed)
                f = run_episode(cell, f"{w.name}-{task.id}-fail-{seed}", failing, w, task, x, seed)
                ok = p.verdict == "PASS" and f.verdict == "NO-PASS" and task.fail in f.failed
                bad += not ok
                print(f"{w.name:<14}{task.id:<5}{x:<18} PASS-spec {p.verdict:<10} FAIL-spec "
                      f"{f.verdict:<10} failed {','.join(f.failed) or '-':<16} reorients "
                      f"{p.reorients}/{f.reorients}  {time.perf_counter() - t0:5.1f} s  "
                      f"{'ok' if ok else 'WRONG ' + str(p.reason or f.reason or '')}",
                      flush=True)
    finally:
        cell.close()
    return bad


def main() -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--object", action="append", help="object id (repeatable)")
    parser.add_argument("--task", help="one task id")
    parser.add_argument("--seed", type=int, default=11)
    args = parser.parse_args()
    world = [w for w in load_world() if not args.object or w.name in args.object]
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        bad = run(world, args.task, args.seed, Path(tmp))
    print(f"{bad} pair(s) wrong; {time.perf_counter() - t0:.0f} s")
    raise SystemExit(1 if bad else 0)


if __name__ == "__main__":
    main()
