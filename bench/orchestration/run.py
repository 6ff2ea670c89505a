"""The orchestration benchmark: what the service adds to each action of an episode.

An action is one command carried through: a worker claims it, the device executes it, and the
episode service reads and folds the stream, decides on the outcome and appends the outcome,
the decisions and the next commands while completing the claimed one (one transaction). The
cell is the in-process simulated cell (`app.harness.InProcessCell`) with zero-latency devices
(`sim_time_scale` 0), built on a `TimedLedger` so each step is timed from outside; the
orchestration overhead of an action is its wall time minus the device's. Each repeat starts
`--episodes` work orders at once and lets the robot, profiler and model workers take turns
until every episode has closed, so the queue holds several episodes' commands.

"decide" below is everything in the action that is neither claim, device, stream read nor
append: decoding and folding the events, `decide` itself (for a Scan outcome that includes
measuring the height maps) and the lease keeper's thread.

    .venv/bin/python -m bench.orchestration [--episodes 4] [--repeats 3]
                                            [--backends sqlite,postgresql]

Prints figures; asserts nothing about wall time (DESIGN §9).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from collections import Counter, defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from app.bootstrap import Settings, bootstrap
from app.harness import InProcessCell
from app.sim.world import SimWorld
from app.workers.main import handlers_for
from app.workers.runner import Worker
from bench.databases import BACKENDS, scratch_database
from bench.ledger.figures import figure, percentile, spread, target
from bench.orchestration.timed import Stopwatch, TimedLedger, timed_handlers

ROLES = ("robot", "profiler", "model")     # no callback URL is given, so no notifier work
STEPS = ("claim", "read", "decide", "append", "device")
TARGET_P95_MS = 20.0


@dataclass(frozen=True)
class Action:
    """One command carried through, with the seconds of each step."""

    type: str
    total: float
    steps: dict[str, float]

    @property
    def overhead(self) -> float:
        """Seconds the service added: everything but the device."""
        return self.total - self.steps["device"]


class TimedCell(InProcessCell):
    """The in-process cell on a TimedLedger, with each worker's device handlers timed."""

    def __init__(self, data_dir: Path, database_url: str) -> None:
        # Not InProcessCell.__init__: the ledger must be the timed one before anything uses it.
        self.stopwatch = Stopwatch()
        self.container = bootstrap(Settings(data_dir=data_dir, database_url=database_url))
        data_dir.mkdir(parents=True, exist_ok=True)
        self.ledger = TimedLedger(database_url, self.stopwatch)
        self.container.ledger = self.ledger
        self.world = SimWorld(self.container.settings.world_path)
        settings = self.container.settings
        self.workers = {
            role: Worker(role, f"bench-{role}", self.ledger, self.container.service,
                         timed_handlers(handlers_for(role, self.container), self.stopwatch),
                         lease_seconds=settings.lease_seconds,
                         heartbeat_seconds=settings.heartbeat_seconds)
            for role in ROLES}

    def run_timed(self, episode_ids: Sequence[str], max_rounds: int = 2000) -> list[Action]:
        """Let the workers take turns until every episode has closed; the actions, timed."""
        actions: list[Action] = []
        for _ in range(max_rounds):
            progressed = False
            for worker in self.workers.values():
                self.stopwatch.reset()
                start = time.perf_counter()
                if worker.run_once():
                    actions.append(self._action(time.perf_counter() - start))
                    progressed = True
            if not progressed:
                break
        open_ = [e for e in episode_ids if not self.container.service.read(e).state.closed]
        if open_:
            raise RuntimeError(f"{len(open_)} episode(s) did not close: {', '.join(open_)}")
        return actions

    def _action(self, total: float) -> Action:
        spent = dict(self.stopwatch.spent)
        steps = {k: spent.get(k, 0.0) for k in ("claim", "read", "append", "device")}
        steps["decide"] = total - sum(steps.values())
        return Action(self.ledger.claimed_type or "?", total, steps)


def run_backend(backend: str, folder: Path, episodes: int,
                repeats: int) -> tuple[float, float]:
    """Print one back-end's figures; return its median p95 overhead in ms, all actions and
    all but Scan outcomes."""
    with scratch_database(backend, folder) as url:
        print(f"\n[{backend}] {episodes} episodes at once x {repeats} repeats, zero-latency sim "
              f"devices, scratch database {url.rsplit('/', 1)[-1]}")
        cell = TimedCell(folder / f"cell-{backend}", url)
        try:
            runs, outcomes = [], Counter[str]()
            for r in range(repeats):
                ids = [cell.start(f"bench-{r}-{i}", seed=11 + i) for i in range(episodes)]
                runs.append(cell.run_timed(ids))
                outcomes.update(str(cell.container.service.read(e).state.outcome) for e in ids)
        finally:
            cell.close()
    actions = [a for run in runs for a in run]
    print(f"  {len(actions)} actions in {repeats * episodes} episodes; outcomes "
          + ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items())))
    p50 = spread([percentile([a.overhead for a in run], 50) * 1e3 for run in runs])
    p95 = spread([percentile([a.overhead for a in run], 95) * 1e3 for run in runs])
    print(figure("orchestration overhead per action p50", p50, "ms"))
    print(figure("orchestration overhead per action p95", p95, "ms"))
    p95_light = spread([percentile([a.overhead for a in run if a.type != "Scan"], 95) * 1e3
                        for run in runs])
    print(figure("overhead p95 excluding Scan (measures maps)", p95_light, "ms"))
    print(figure("whole action incl. device p50", spread(
        [percentile([a.total for a in run], 50) * 1e3 for run in runs]), "ms"))
    print("  what bounds it: median ms per step, by command type")
    print(f"    {'command':<18} {'n':>4} {'overhead p50':>13} {'p95':>8}"
          + "".join(f" {s:>8}" for s in STEPS))
    by_type: defaultdict[str, list[Action]] = defaultdict(list)
    for a in actions:
        by_type[a.type].append(a)
    for kind, group in sorted(by_type.items()) + [("all", actions)]:
        over = [a.overhead for a in group]
        cells = "".join(f" {percentile([a.steps[s] for a in group], 50) * 1e3:8.2f}"
                        for s in STEPS)
        print(f"    {kind:<18} {len(group):>4} {percentile(over, 50) * 1e3:13.2f} "
              f"{percentile(over, 95) * 1e3:8.2f}{cells}")
    return p95.median, p95_light.median


def main(argv: Sequence[str] | None = None) -> None:
    """Run the benchmark on each back-end and print its figures and the target."""
    parser = argparse.ArgumentParser(prog="python -m bench.orchestration",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=4, help="episodes started at once")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--backends", default=",".join(BACKENDS))
    args = parser.parse_args(argv)
    backends = tuple(b.strip() for b in args.backends.split(","))
    if any(b not in BACKENDS for b in backends):
        parser.error(f"backends are {', '.join(BACKENDS)}")
    if min(args.episodes, args.repeats) < 1:
        parser.error("--episodes and --repeats must be positive")
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores at the start; "
          "figures are min / median / max over repeats")
    with tempfile.TemporaryDirectory(prefix="frame-bench-") as tmp:
        p95s = {b: run_backend(b, Path(tmp), args.episodes, args.repeats) for b in backends}
    print("\ntargets (issue 8):")
    for backend, (p95, light) in p95s.items():
        print(target(f"orchestration p95 <= 20 ms per action ({backend})", p95, "ms",
                     p95 <= TARGET_P95_MS))
        print(target(f"  the same without Scan outcomes ({backend})", light, "ms",
                     light <= TARGET_P95_MS))
