"""One chaos run: post the planned work orders over HTTP, carry out the faults, audit the ledger.

An MES thread posts each order at its planned moment (retrying through API restarts: an order is
idempotent on its id, so a retry after an ambiguous failure answers 200 with the same episode)
and then polls every episode until it closes. Meanwhile the main thread carries out the faults
in plan order. When the MES has seen every episode close (or the drain timeout passes), the
processes are stopped and `audit` holds the ledger against the fault-free reference.
"""

from __future__ import annotations

import multiprocessing
import threading
import time
from collections import Counter
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import httpx

from app.harness import SPECS, spec_document, specimen_document
from app.ledger import Ledger
from app.sim.world import SimWorld, new_part
from bench.chaos.audit import (
    Comparison,
    Completions,
    EpisodeSummary,
    VerifyResult,
    compare,
    completions,
    read_summaries,
    verify_ledger,
)
from bench.chaos.plan import POSTGRES, TARGETS, ChaosPlan, EpisodePlan
from bench.chaos.reference import reference_summaries
from bench.chaos.service import (
    ChaosService,
    Kill,
    PostgresRestart,
    PostgresRestartUnavailable,
    find_cluster,
)

Echo = Callable[[str], None]
INSTRUCTION = "Verify the bolt pattern is ready for assembly"


@dataclass
class MesFigures:
    """What the MES client saw."""

    episodes: dict[str, str] = field(default_factory=dict)     # order id -> episode id
    created: int = 0
    post_retries: int = 0
    poll_errors: Counter[str] = field(default_factory=Counter)   # what a failed poll got
    closed: dict[str, str] = field(default_factory=dict)       # order id -> outcome over HTTP
    error: str | None = None


class Mes(threading.Thread):
    """Posts the plan's orders at their moments, then polls until every episode has closed."""

    def __init__(self, service: ChaosService, plan: ChaosPlan, revisions: dict[str, str],
                 t0: float, deadline: float) -> None:
        super().__init__(name="chaos-mes", daemon=True)
        self.service, self.plan, self.revisions = service, plan, revisions
        self.t0, self.deadline = t0, deadline
        self.figures = MesFigures()

    def run(self) -> None:
        """The thread's body; an unexpected answer ends it with `figures.error` set."""
        try:
            with self.service.client() as http:
                for p in self.plan.episodes:
                    time.sleep(max(0.0, self.t0 + p.post_at_s - time.monotonic()))
                    self.figures.episodes[p.order_id] = self._post(http, p)
                self._poll(http)
        except Exception as exc:
            self.figures.error = f"{type(exc).__name__}: {exc}"

    def _post(self, http: httpx.Client, p: EpisodePlan) -> str:
        body = {"order_id": p.order_id, "specification": self.revisions[p.spec],
                "instruction": INSTRUCTION, "part_serial": p.serial}
        while time.monotonic() < self.deadline:
            try:
                r = http.post("/v1/work-orders", json=body)
            except httpx.HTTPError:
                r = None
            if r is not None and r.status_code in (200, 201):
                self.figures.created += r.status_code == 201
                return str(r.json()["episode_id"])
            if r is not None and r.status_code < 500:
                raise RuntimeError(f"order {p.order_id} refused: {r.status_code} {r.text}")
            self.figures.post_retries += 1
            time.sleep(0.3)
        raise TimeoutError(f"order {p.order_id} could not be posted before the deadline")

    def _poll(self, http: httpx.Client) -> None:
        pending = dict(self.figures.episodes)
        while pending and time.monotonic() < self.deadline:
            for order_id, episode_id in list(pending.items()):
                try:
                    r = http.get(f"/v1/episodes/{episode_id}")
                except httpx.HTTPError as exc:
                    self.figures.poll_errors[type(exc).__name__] += 1
                    continue
                if r.status_code != 200:
                    self.figures.poll_errors[f"HTTP {r.status_code}"] += 1
                    continue
                if r.json()["closed"]:
                    self.figures.closed[order_id] = str(r.json()["outcome"])
                    del pending[order_id]
            time.sleep(0.5)


@dataclass
class ChaosReport:
    """Everything a run did and found."""

    plan: ChaosPlan
    kills: list[Kill]
    postgres: PostgresRestart | None
    postgres_skipped: str | None
    mes: MesFigures
    crashed: dict[str, int]
    api_start_failures: int                   # API restarts that took over 60 s (were retried)
    completions: Completions
    reference: dict[str, EpisodeSummary]      # order id -> the fault-free run's summary
    comparison: Comparison
    verify: VerifyResult
    chaos_s: float
    reference_s: float

    @property
    def problems(self) -> list[str]:
        """Each broken invariant, in words (empty when the run held)."""
        c, q = self.comparison, self.completions
        found = [f"{name}: {value}" for name, value in (
            ("MES client failed", self.mes.error),
            ("episodes not closed", c.unclosed),
            ("verdicts differ from the reference", c.verdict_mismatch),
            ("evidence duplicated", c.duplicated_evidence),
            ("evidence missing", c.missing_evidence),
            ("evidence not in the reference", c.extra_evidence),
            ("conformance statuses differ", c.status_mismatch),
            ("commands completed more than once", q.duplicated),
            ("done commands without an outcome event", q.done_without_outcome),
            ("outcome events of commands not done", q.outcome_without_done),
            ("processes that exited by themselves", self.crashed)) if value]
        if self.postgres is not None and self.postgres.api_reconnected_s is None:
            found.append("the API did not reconnect after the PostgreSQL restart; its log:\n"
                         + self.postgres.api_log_tail)
        if not self.verify.passed:
            found.append(f"frame ledger verify failed:\n{self.verify.output}")
        return found

    def lines(self) -> list[str]:
        """The figures, as printed at the end of a run."""
        per_role = Counter(k.target for k in self.kills)
        mid = sum(k.interrupted is not None for k in self.kills)
        c, q = self.comparison, self.completions
        outcomes = Counter(self.mes.closed.values())
        pg = (f"restarted {self.postgres.cluster} at {self.postgres.at_s:.1f} s in "
              f"{self.postgres.restart_s:.1f} s; API read the ledger again after "
              f"{self.postgres.api_reconnected_s} s" if self.postgres else
              f"not restarted ({self.postgres_skipped})")
        return [
            f"seed {self.plan.seed}: {len(self.plan.episodes)} episodes, "
            f"{len(self.kills)} kills, chaos phase {self.chaos_s:.1f} s, "
            f"reference runs {self.reference_s:.1f} s (in parallel)",
            "kills per target: " + ", ".join(f"{t} {per_role[t]}" for t in TARGETS)
            + f"; {mid} of them while the worker held a command",
            f"restarts: {len(self.kills)} process restarts ({self.api_start_failures} API starts "
            f"over 60 s, retried); PostgreSQL {pg}",
            f"orders: {self.mes.created} created, {self.mes.post_retries} post retries, "
            f"{sum(self.mes.poll_errors.values())} failed polls {dict(self.mes.poll_errors)}; "
            "outcomes "
            + ", ".join(f"{o} {n}" for o, n in sorted(outcomes.items())),
            f"episodes: {len(self.mes.closed)}/{len(self.plan.episodes)} closed, "
            f"{len(c.faulted)} with an interrupted action, "
            f"{len(c.unresolved)} UNRESOLVED{' ' + str(c.unresolved) if c.unresolved else ''}, "
            f"{len(c.verdict_mismatch)} verdicts differ from the reference",
            f"completions: {q.outcome_events} outcome events for commands "
            + ", ".join(f"{s} {n}" for s, n in sorted(q.by_status.items()))
            + f"; {len(q.duplicated)} commands completed twice, "
            f"{len(q.done_without_outcome)} done without an outcome",
            f"evidence: {sum(map(len, c.duplicated_evidence.values()))} duplicated, "
            f"{sum(map(len, c.missing_evidence.values()))} missing, "
            f"{sum(map(len, c.extra_evidence.values()))} extra; {c.identical_values} episodes "
            f"with values identical to the reference, largest difference "
            f"{c.max_value_delta_um:.2f} µm",
            f"frame ledger verify: {'passed' if self.verify.passed else 'FAILED'} "
            f"({self.verify.output.splitlines()[0] if self.verify.output else 'no output'})",
        ]


def place_parts(world: SimWorld, plan: ChaosPlan) -> None:
    """Put every planned part, with its recorded seed, into the simulated cell."""
    for p in plan.episodes:
        world.place(new_part(p.serial, spec_document(p.spec), specimen_document(p.specimen),
                             p.configuration, p.seed))


def register_specs(http: httpx.Client, names: set[str]) -> dict[str, str]:
    """Upload the shipped specifications the plan uses; name -> revision."""
    out = {}
    for name in sorted(names):
        r = http.post("/v1/specifications", content=(SPECS / f"{name}.yaml").read_bytes(),
                      headers={"content-type": "application/yaml"})
        r.raise_for_status()
        out[name] = str(r.json()["revision"])
    return out


def run_chaos(plan: ChaosPlan, data_dir: Path, database_url: str, *, time_scale: float,
              aim_s: float = 2.0, drain_timeout_s: float = 600.0,
              echo: Echo = print) -> ChaosReport:
    """Run the plan against a fresh ledger at `database_url`, then audit it (`aim_s`: how long
    a kill may wait for an idle worker to claim a command)."""
    cluster, skipped = None, None
    if any(f.target == POSTGRES for f in plan.faults):
        try:
            cluster = find_cluster(database_url)
        except PostgresRestartUnavailable as exc:
            skipped = f"skipped: {exc}"
            echo(f"PostgreSQL restart {skipped}")
    else:
        skipped = "not planned"
    place_parts(SimWorld(data_dir / "sim-world.sqlite"), plan)
    # The reference episodes run in a process of their own meanwhile: the chaos phase spends
    # most of its wall time in paced sim actions and restarts, not on the CPU.
    pool = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"))
    reference = pool.submit(timed_reference, plan.episodes)
    service = ChaosService(data_dir, database_url, time_scale)
    kills: list[Kill] = []
    postgres = None
    try:
        with service.client() as http:
            revisions = register_specs(http, {p.spec for p in plan.episodes})
        t0 = time.monotonic()
        last = plan.faults[-1].at_s if plan.faults else 0.0
        mes = Mes(service, plan, revisions, t0, t0 + last + drain_timeout_s)
        mes.start()
        for fault in plan.faults:
            time.sleep(max(0.0, t0 + fault.at_s - time.monotonic()))
            now = round(time.monotonic() - t0, 3)
            if fault.target == POSTGRES:
                if cluster is not None:
                    postgres = service.restart_postgres(cluster, now)
                    echo(f"{now:7.1f} s  PostgreSQL {postgres.cluster} restarted; API back "
                         f"after {postgres.api_reconnected_s} s")
                continue
            kills.append(service.kill(fault.target, now, aim_s))
            k = kills[-1]
            echo(f"{now:7.1f} s  SIGKILL {k.target:<9} pid {k.pid:<7} "
                 f"{'holding ' + k.interrupted if k.interrupted else 'idle'}; "
                 f"restarted in {k.restart_s:.1f} s")
        mes.join()
        chaos_s = time.monotonic() - t0
        crashed = service.crashed()
        api_start_failures = service.api_start_failures
    finally:
        service.close()
        pool.shutdown(wait=False)
    echo(f"chaos phase over after {chaos_s:.1f} s; auditing")
    ledger = Ledger(database_url, create_schema=False)
    try:
        done = completions(ledger)
        chaos = read_summaries(ledger, mes.figures.episodes)
    finally:
        ledger.dispose()
    verified = verify_ledger(data_dir, database_url)
    summaries, reference_s = reference.result()
    return ChaosReport(plan, kills, postgres, skipped, mes.figures, crashed, api_start_failures,
                       done, summaries, compare(chaos, summaries), verified, chaos_s,
                       reference_s)


def timed_reference(episodes: Sequence[EpisodePlan]) -> tuple[dict[str, EpisodeSummary], float]:
    """The reference summaries and the seconds they took (run in the pool's process)."""
    t0 = time.monotonic()
    return reference_summaries(episodes), time.monotonic() - t0
