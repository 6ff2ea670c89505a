"""The log-integrity workload: writer processes, the readers that follow them, and the verdict.

Writers are `spawn`ed OS processes, each opening its own Ledger as a worker would; their
function lives at module level so the children can import it. Every event carries its writer and
a per-writer sequence number, so `LogProjection` can tell a skipped, repeated or reordered event
from the log alone. Times are taken by each writer from the shared start barrier to its last
commit; the append figure is the slowest writer's.
"""

from __future__ import annotations

import multiprocessing as mp
import time
from dataclasses import dataclass
from multiprocessing.queues import Queue
from multiprocessing.synchronize import Barrier

from app.ledger import ConcurrencyConflict, Ledger, NewEvent

from .projection import LogProjection

SPAWN = mp.get_context("spawn")
REBUILD_PAGE = 1000


@dataclass(frozen=True)
class Workload:
    """W writers appending E events each, half of their batches to `shared` common streams."""

    writers: int
    events: int
    shared: int
    page: int = 100
    timeout_s: float = 600.0

    @property
    def total(self) -> int:
        """Events the whole run appends."""
        return self.writers * self.events


@dataclass(frozen=True)
class WriterReport:
    """What one writer process did: its appends, the version races it lost, its time."""

    writer: int
    appends: int
    conflicts: int
    seconds: float
    error: str | None


@dataclass(frozen=True)
class Outcome:
    """Everything a run observed, for the figures and the checks."""

    workload: Workload
    writers: tuple[WriterReport, ...]
    exit_codes: tuple[int | None, ...]
    live: LogProjection
    late: LogProjection
    late_started_at: int
    late_started_while_writing: bool
    rebuilt: LogProjection
    reads_while_writing: int
    read_s: float
    rebuild_s: float
    beyond_head: int
    ledger_streams: list[str]
    ledger_versions: dict[str, int]
    verified: bool
    verified_head: tuple[int, str]

    @property
    def append_s(self) -> float:
        """Wall time from the start barrier to the slowest writer's last commit."""
        return max(w.seconds for w in self.writers)

    @property
    def conflicts(self) -> int:
        """Appends to a shared stream that lost the version race and were retried."""
        return sum(w.conflicts for w in self.writers)


def write(url: str, writer: int, workload: Workload, start: Barrier,
          results: Queue[WriterReport]) -> None:
    """Append `workload.events` events in batches of 1-3, alternating own and shared streams.

    A shared-stream batch is appended at the version this writer last saw of that stream, as a
    writer holding the stream's state in memory would; when another writer got there first the
    append raises ConcurrencyConflict and the batch is retried at the version the conflict names.
    """
    ledger = Ledger(url, create_schema=False)
    own = f"own-{writer}"
    known: dict[str, int] = {own: 0}
    written = appends = conflicts = 0
    began = time.perf_counter()
    error = None
    try:
        start.wait(workload.timeout_s)
        began = time.perf_counter()
        while written < workload.events:
            size = min(1 + appends % 3, workload.events - written)
            batch = [NewEvent("Tick", {"writer": writer, "seq": written + k})
                     for k in range(size)]
            stream = (f"shared-{(writer + appends) % workload.shared}"
                      if workload.shared and appends % 2 else own)
            while True:
                try:
                    known[stream] = ledger.append(stream, known.get(stream, 0),
                                                  batch).events[-1].version
                    break
                except ConcurrencyConflict as conflict:
                    conflicts += 1
                    known[stream] = conflict.actual_version
            written += size
            appends += 1
    except Exception as exc:
        error = repr(exc)
        raise
    finally:
        results.put(WriterReport(writer, appends, conflicts, time.perf_counter() - began, error))
        ledger.dispose()


def run(url: str, workload: Workload) -> Outcome:
    """Run the writers against an empty ledger at `url` while following the log; then rebuild."""
    ledger = Ledger(url)
    try:
        start = SPAWN.Barrier(workload.writers + 1)
        results: Queue[WriterReport] = SPAWN.Queue()
        processes = [SPAWN.Process(target=write, args=(url, n, workload, start, results))
                     for n in range(workload.writers)]
        for process in processes:
            process.start()
        start.wait(workload.timeout_s)
        began = time.perf_counter()
        live, late, (late_at, late_while_writing), reads_while_writing = _follow(
            ledger, workload, processes)
        read_s = time.perf_counter() - began
        reports = [results.get(timeout=workload.timeout_s) for _ in processes]
        for process in processes:
            process.join(workload.timeout_s)
        beyond_head = len(ledger.read_all(live.position))
        began = time.perf_counter()
        rebuilt = rebuild(ledger)
        rebuild_s = time.perf_counter() - began
        streams = ledger.list_streams()
        check = ledger.verify()
        return Outcome(
            workload, tuple(sorted(reports, key=lambda r: r.writer)),
            tuple(p.exitcode for p in processes), live, late, late_at, late_while_writing, rebuilt,
            reads_while_writing, read_s, rebuild_s, beyond_head, streams,
            {s: ledger.stream_version(s) for s in streams}, check.ok,
            (check.head_position, check.head_hash))
    finally:
        ledger.dispose()


def _follow(ledger: Ledger, workload: Workload, processes: list[mp.process.BaseProcess]
            ) -> tuple[LogProjection, LogProjection, tuple[int, bool], int]:
    """Tail the log into a live projection; from half-way, catch a second one up from 0.

    Returns both, where the second one started (and whether writers were still running then),
    and how many non-empty pages the live reader read while writers were running.
    """
    live, late = LogProjection(), LogProjection()
    late_started_at, late_started_while_writing = 0, False
    reads_while_writing = 0
    deadline = time.monotonic() + workload.timeout_s
    while time.monotonic() < deadline:
        # Asked before reading: if no writer was running then, this read sees their last commit.
        writing = any(p.is_alive() for p in processes)
        page = ledger.read_all(live.position, workload.page)
        for event in page:
            live.apply(event)
        caught_up = 0
        if late_started_at == 0 and live.position >= workload.total // 2:
            late_started_at, late_started_while_writing = live.position, writing
        if late_started_at:
            # Larger pages than the live reader's, so it closes the gap while writers go on.
            behind = ledger.read_all(late.position, workload.page * 4)
            for event in behind:
                late.apply(event)
            caught_up = len(behind)
        if page and writing:
            reads_while_writing += 1
        if late_started_at and min(live.position, late.position) >= workload.total:
            break
        if not page and not caught_up:
            if not writing:
                break  # every writer has exited and the log has nothing more to give
            time.sleep(0.001)  # leave the CPU to the writers
    return live, late, (late_started_at, late_started_while_writing), reads_while_writing


def rebuild(ledger: Ledger, page: int = REBUILD_PAGE) -> LogProjection:
    """A projection folded from position 0 to the head, paging by position."""
    projection = LogProjection()
    while events := ledger.read_all(projection.position, page):
        for event in events:
            projection.apply(event)
    return projection


def violations(outcome: Outcome) -> list[str]:
    """Every way the run fell short of "each event seen once, in order, none missing"."""
    w = outcome.workload
    found = [f"writer {r.writer} failed: {r.error}" for r in outcome.writers if r.error]
    if outcome.exit_codes != (0,) * w.writers:
        found.append(f"writer exit codes {outcome.exit_codes}")
    expected = {n: w.events for n in range(w.writers)}
    for name, projection in (("live", outcome.live), ("late", outcome.late),
                             ("rebuilt", outcome.rebuilt)):
        if projection.position != w.total:
            found.append(f"{name} projection reached position {projection.position}, "
                         f"not {w.total}")
        if projection.events_by_writer() != expected:
            found.append(f"{name} projection saw {projection.events_by_writer()} per writer")
    if outcome.late != outcome.live:
        found.append("the projection started half-way differs from the live one")
    if outcome.rebuilt != outcome.live:
        found.append("the projection rebuilt from position 0 differs from the live one")
    if outcome.beyond_head:
        found.append(f"{outcome.beyond_head} events beyond the live projection's head")
    if outcome.ledger_streams != outcome.live.streams:
        found.append("the ledger's stream list differs from the projection's")
    if outcome.ledger_versions != outcome.live.versions:
        found.append("the ledger's stream versions differ from the projection's")
    if not outcome.verified or outcome.verified_head != (outcome.live.position,
                                                         outcome.live.head_hash):
        found.append(f"ledger verify: ok={outcome.verified}, head {outcome.verified_head}")
    return found
