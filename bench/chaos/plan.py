"""The chaos run's schedule, drawn entirely from one seed so that a run can be repeated.

A plan names the episodes (order id, specification, specimen, start configuration, part seed and
the moment its work order is posted) and the faults (the moment and the process to SIGKILL, and
which fault, if any, restarts PostgreSQL instead). Posting and faults share one time window, so
work keeps arriving while processes die. Only the schedule is reproducible: the interleaving of
the processes it disturbs is not, which is what the run is there to exercise.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from app.workers.main import ROLES

API = "api"
POSTGRES = "postgres"
TARGETS = (*ROLES, API)
# (specification, specimen): a PASS, a FAIL-spec NO-PASS and a nonconforming NO-PASS.
CASES = (("cube-l1", "conforming"), ("cube-l1-fail", "conforming"),
         ("cube-l1", "nonconforming"))
# Start configurations needing zero to several reorients before every face is scanned.
CONFIGURATIONS = ("A-up.E-left", "B-up.E-left", "F-up.C-left", "E-up.D-left")


@dataclass(frozen=True)
class EpisodePlan:
    """One seeded episode: what is inspected, from where, and when its order is posted."""

    order_id: str
    spec: str
    specimen: str
    configuration: str
    seed: int
    post_at_s: float

    @property
    def serial(self) -> str:
        """The part's serial (the in-process reference cell names it the same way)."""
        return f"P-{self.order_id}"


@dataclass(frozen=True)
class Fault:
    """At `at_s` seconds into the run, SIGKILL `target` (a role or the API) or restart
    PostgreSQL (`target == POSTGRES`)."""

    at_s: float
    target: str


@dataclass(frozen=True)
class ChaosPlan:
    """Everything a chaos run does on purpose."""

    seed: int
    episodes: tuple[EpisodePlan, ...]
    faults: tuple[Fault, ...]

    @property
    def kills(self) -> int:
        """How many SIGKILLs the plan schedules."""
        return sum(f.target != POSTGRES for f in self.faults)


def make_plan(seed: int, episodes: int, kills: int, window_s: float,
              restart_postgres: bool) -> ChaosPlan:
    """Draw a plan: `episodes` orders posted and `kills` SIGKILLs spread over `window_s` seconds,
    plus one PostgreSQL restart at a random moment among them when `restart_postgres`."""
    if episodes < 1 or kills < 0 or window_s <= 0:
        raise ValueError("need at least one episode, no negative kills and a positive window")
    rng = random.Random(seed)
    # Orders arrive over the first half of the window, so the last ones still meet faults.
    posts = sorted(rng.uniform(0.0, window_s / 2) for _ in range(episodes))
    plans = []
    for i, at in enumerate(posts):
        spec, specimen = CASES[i % len(CASES)]
        plans.append(EpisodePlan(f"CHAOS-{seed}-{i:03d}", spec, specimen,
                                 rng.choice(CONFIGURATIONS), rng.randrange(1, 2**31), at))
    # Evenly spaced slots with jitter: random moments that never pile up on one restart.
    gap = window_s / max(kills, 1)
    faults = [Fault(round(gap * (k + rng.uniform(0.2, 1.0)), 3), rng.choice(TARGETS))
              for k in range(kills)]
    if restart_postgres:
        at = rng.uniform(0.1 * window_s, 0.9 * window_s)
        faults.append(Fault(round(at, 3), POSTGRES))
    return ChaosPlan(seed, tuple(plans), tuple(sorted(faults, key=lambda f: f.at_s)))
