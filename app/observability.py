"""What operators watch: Prometheus metrics from the ledger, readiness, and structured logs.

Metrics are computed from the ledger at scrape time, so every API replica reports the same truth
and a restart loses nothing: counters fold the event log incrementally (`LedgerTail` remembers the
last position it read), gauges are SQL aggregates over the commands and worker_heartbeats tables.
The first scrape of a long-lived ledger reads it once from the start; later scrapes read only
what was appended since.

Logs are one JSON object per line (or plain text) carrying the episode, command, worker and role
they concern: the worker loop sets those in context variables around each command, and a logging
filter stamps them onto every record emitted meanwhile, whichever module logs it.
"""

from __future__ import annotations

import json
import logging
import sys
import threading
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
from datetime import UTC, datetime
from types import TracebackType
from typing import Any, Literal

from prometheus_client.core import CounterMetricFamily, GaugeMetricFamily, HistogramMetricFamily
from prometheus_client.metrics_core import Metric
from prometheus_client.registry import Collector, CollectorRegistry

from app.bootstrap import Container, Settings
from app.domain.episode.events import EVENT_TYPES
from app.ledger import Ledger, RecordedEvent
from app.service import EPISODE_PREFIX

# --- structured logs -----------------------------------------------------------------------------

CONTEXT_FIELDS = ("episode_id", "command_id", "worker_id", "role")
_context: dict[str, ContextVar[str | None]] = {
    name: ContextVar(f"frame_log_{name}", default=None) for name in CONTEXT_FIELDS
}
LogFormat = Literal["json", "text"]


@contextmanager
def log_context(**fields: str | None) -> Iterator[None]:
    """Attach episode_id / command_id / worker_id / role to every log record inside the block."""
    unknown = set(fields) - set(CONTEXT_FIELDS)
    if unknown:
        raise ValueError(f"unknown log context fields: {', '.join(sorted(unknown))}")
    tokens = [(_context[name], _context[name].set(value)) for name, value in fields.items()]
    try:
        yield
    finally:
        for var, token in reversed(tokens):
            var.reset(token)


class ContextFilter(logging.Filter):
    """Stamps the current log context onto a record (fields passed with `extra=` win)."""

    def filter(self, record: logging.LogRecord) -> bool:
        """Add the context fields; never drops a record."""
        for name, var in _context.items():
            if getattr(record, name, None) is None:
                setattr(record, name, var.get())
        return True


def _timestamp(record: logging.LogRecord) -> str:
    moment = datetime.fromtimestamp(record.created, UTC)
    return moment.isoformat(timespec="milliseconds").replace("+00:00", "Z")


class JsonFormatter(logging.Formatter):
    """One JSON object per line: ts, level, logger, message, context ids, exception text."""

    def format(self, record: logging.LogRecord) -> str:
        """Serialize a record; newlines in messages and tracebacks stay inside the JSON string."""
        doc: dict[str, Any] = {"ts": _timestamp(record), "level": record.levelname,
                               "logger": record.name, "message": record.getMessage()}
        for name in CONTEXT_FIELDS:
            value = getattr(record, name, None)
            if value is not None:
                doc[name] = value
        if record.exc_info:
            doc["exc_info"] = self.formatException(record.exc_info)
        if record.stack_info:
            doc["stack_info"] = self.formatStack(record.stack_info)
        return json.dumps(doc, ensure_ascii=False, default=str)


class TextFormatter(logging.Formatter):
    """`ts level logger message [episode_id=.. command_id=..]` for people reading a terminal."""

    def __init__(self) -> None:
        super().__init__("%(asctime)s %(levelname)s %(name)s %(message)s")

    def format(self, record: logging.LogRecord) -> str:
        """The plain line, with the context ids appended when there are any."""
        line = super().format(record)
        ids = " ".join(f"{n}={getattr(record, n)}" for n in CONTEXT_FIELDS
                       if getattr(record, n, None) is not None)
        if not ids:
            return line
        first, sep, rest = line.partition("\n")
        return f"{first} [{ids}]{sep}{rest}"


def configure_logging(fmt: str = "text", level: str | int = "INFO") -> None:
    """Send every log record (and warnings, and uncaught exceptions) to stderr in `fmt`."""
    if fmt not in ("json", "text"):
        raise ValueError(f"log format must be 'json' or 'text', got {fmt!r}")
    resolved = logging.getLevelName(level.upper()) if isinstance(level, str) else level
    if not isinstance(resolved, int):
        raise ValueError(f"unknown log level {level!r}; use DEBUG, INFO, WARNING or ERROR")
    handler = logging.StreamHandler(sys.stderr)
    handler.addFilter(ContextFilter())
    handler.setFormatter(JsonFormatter() if fmt == "json" else TextFormatter())
    logging.basicConfig(handlers=[handler], level=resolved, force=True)
    logging.captureWarnings(True)
    crash = logging.getLogger("frame.crash")

    def _uncaught(kind: type[BaseException], exc: BaseException,
                  tb: TracebackType | None) -> None:
        if issubclass(kind, KeyboardInterrupt):
            sys.__excepthook__(kind, exc, tb)
            return
        crash.critical("uncaught %s", kind.__name__, exc_info=(kind, exc, tb))

    def _uncaught_in_thread(args: threading.ExceptHookArgs) -> None:
        crash.critical("uncaught %s in thread %s", args.exc_type.__name__,
                       args.thread.name if args.thread else "?",
                       exc_info=(args.exc_type, args.exc_value or args.exc_type(),
                                 args.exc_traceback))

    sys.excepthook = _uncaught
    threading.excepthook = _uncaught_in_thread


# --- metrics -------------------------------------------------------------------------------------

OUTCOMES = ("PASS", "NO-PASS", "UNRESOLVED")
DURATION_BUCKETS = (0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0)
_OUTCOME_TYPES = frozenset(
    name for name, cls in EVENT_TYPES.items() if cls.is_input and "command_id" in cls.model_fields
)


@dataclass
class _Durations:
    counts: list[int] = field(default_factory=lambda: [0] * (len(DURATION_BUCKETS) + 1))
    total: float = 0.0

    def observe(self, seconds: float) -> None:
        index = next((i for i, le in enumerate(DURATION_BUCKETS) if seconds <= le),
                     len(DURATION_BUCKETS))
        self.counts[index] += 1
        self.total += seconds

    def cumulative(self) -> list[tuple[str, float]]:
        running, out = 0, []
        for le, n in zip((*DURATION_BUCKETS, float("inf")), self.counts, strict=True):
            running += n
            out.append(("+Inf" if le == float("inf") else repr(le), float(running)))
        return out


class LedgerTail:
    """The counters that fold the event log, advanced from the last position read."""

    def __init__(self) -> None:
        self.position = 0
        self.events = 0
        self.episodes: dict[tuple[str, str], int] = {(o, "frame"): 0 for o in OUTCOMES}
        self.open_methods: dict[str, str] = {}       # open episode stream -> its method
        self.dispatched: dict[str, str] = {}         # command id awaiting its outcome -> kind
        self.durations: dict[str, _Durations] = {}
        self.reacquires = 0
        self.roles: set[str] = set()

    def advance(self, ledger: Ledger, page: int = 1000) -> None:
        """Fold every event appended since the last call."""
        while True:
            batch = ledger.read_all(after_position=self.position, limit=page)
            for event in batch:
                self._apply(event)
                self.position = event.position
                self.events += 1
            if len(batch) < page:
                return

    def _apply(self, e: RecordedEvent) -> None:
        if not e.stream_id.startswith(EPISODE_PREFIX):
            return
        p = e.payload
        if e.type == "WorkOrderAccepted":
            self.open_methods[e.stream_id] = str(p.get("method", "frame"))
        elif e.type == "ActionDispatched":
            # .get throughout: one odd payload must not wedge every later scrape at its position.
            request = p.get("request")
            request = request if isinstance(request, dict) else {}
            kind = str(request.get("action", p.get("action", "UNKNOWN")))
            self.dispatched[str(p.get("command_id"))] = kind
            if p.get("role"):
                self.roles.add(str(p["role"]))
            if kind == "REACQUIRE":
                self.reacquires += 1
        elif e.type == "EpisodeClosed":
            method = self.open_methods.pop(e.stream_id, "frame")
            key = (str(p.get("outcome", "UNKNOWN")), method)
            self.episodes[key] = self.episodes.get(key, 0) + 1
        elif e.type in _OUTCOME_TYPES:
            action = self.dispatched.pop(str(p.get("command_id")), "")
            if action and isinstance(p.get("duration_s"), int | float):
                self.durations.setdefault(action, _Durations()).observe(float(p["duration_s"]))


class FrameCollector(Collector):
    """The service's Prometheus series, from the ledger of one container."""

    def __init__(self, container: Container) -> None:
        self._container = container
        self._tail = LedgerTail()
        self._lock = threading.Lock()

    def describe(self) -> list[Metric]:
        """Nothing up front: registering must not touch the database."""
        return []

    def collect(self) -> Iterable[Metric]:
        """Advance the tail, read the queue and heartbeat tables, and yield every family."""
        ledger = self._container.ledger
        with self._lock:
            self._tail.advance(ledger)
            families = list(self._from_tail(self._tail))
        now = ledger.now()
        families += self._queues(ledger, now)
        families += self._workers(ledger, self._container.settings, now)
        return families

    @staticmethod
    def _from_tail(t: LedgerTail) -> Iterator[Metric]:
        episodes = CounterMetricFamily("frame_episodes", "Episodes closed, by outcome and method.",
                                       labels=["outcome", "method"])
        for (outcome, method), n in sorted(t.episodes.items()):
            episodes.add_metric([outcome, method], n)
        yield episodes
        yield GaugeMetricFamily("frame_episodes_open", "Episodes accepted and not yet closed.",
                                value=len(t.open_methods))
        durations = HistogramMetricFamily(
            "frame_action_duration_seconds",
            "Duration of executed actions as their outcome events report it, by action kind.",
            labels=["action"])
        for kind, d in sorted(t.durations.items()):
            durations.add_metric([kind], d.cumulative(), d.total)
        yield durations
        yield CounterMetricFamily(
            "frame_reacquires", "REACQUIRE dispatches (after a REACQUIRE diagnosis or a scanner "
            "failure).", value=t.reacquires)
        yield CounterMetricFamily("frame_ledger_events", "Events in the ledger.", value=t.events)
        yield GaugeMetricFamily("frame_ledger_head_position", "Global position of the last event.",
                                value=t.position)

    def _roles(self, *more: Iterable[str]) -> list[str]:
        roles = set(ready_roles(self._container.settings)) | self._tail.roles
        for extra in more:
            roles |= set(extra)
        return sorted(roles)

    def _queues(self, ledger: Ledger, now: datetime) -> list[Metric]:
        figures = {f.role: f for f in ledger.queue_figures()}
        depth = GaugeMetricFamily("frame_queue_depth", "Commands a worker could claim now "
                                  "(pending, or claimed with an expired lease).", labels=["role"])
        age = GaugeMetricFamily("frame_queue_oldest_age_seconds", "Age of the oldest command "
                                "not done yet (0 when there is none).", labels=["role"])
        held = GaugeMetricFamily("frame_commands_in_flight", "Commands held under a live lease.",
                                 labels=["role"])
        expiries = CounterMetricFamily(
            "frame_lease_expiries", "Re-deliveries: claims of a command after its first (its "
            "lease expired, or the attempt was given back), i.e. the sum of attempt - 1.",
            labels=["role"])
        for role in self._roles(figures):
            f = figures.get(role)
            oldest = f.oldest_enqueued_at if f else None
            depth.add_metric([role], f.depth if f else 0)
            age.add_metric([role], max(0.0, (now - oldest).total_seconds()) if oldest else 0.0)
            held.add_metric([role], f.in_flight if f else 0)
            expiries.add_metric([role], f.redeliveries if f else 0)
        return [depth, age, held, expiries]

    def _workers(self, ledger: Ledger, settings: Settings, now: datetime) -> list[Metric]:
        beats = ledger.heartbeats()
        ages = GaugeMetricFamily("frame_worker_last_heartbeat_age_seconds",
                                 "Seconds since a worker process last heartbeat.",
                                 labels=["role", "worker_id"])
        alive = GaugeMetricFamily(
            "frame_workers_alive", "Workers whose last heartbeat is within 3 heartbeat "
            "intervals.", labels=["role"])
        limit = 3 * settings.heartbeat_seconds
        counts = dict.fromkeys(self._roles(b.role for b in beats), 0)
        for b in beats:
            seconds = max(0.0, (now - b.last_seen_at).total_seconds())
            ages.add_metric([b.role, b.worker_id], seconds)
            counts[b.role] += seconds <= limit
        for role, n in sorted(counts.items()):
            alive.add_metric([role], n)
        return [ages, alive]


def metrics_registry(container: Container) -> CollectorRegistry:
    """A registry of its own (so several apps in one process never collide) for a container."""
    registry = CollectorRegistry(auto_describe=False)
    registry.register(FrameCollector(container))
    return registry


# --- readiness -----------------------------------------------------------------------------------

PROBE_TIMEOUT_S = 2.0


@dataclass(frozen=True)
class Check:
    """One readiness check's result."""

    ok: bool
    text: str

    def as_dict(self) -> dict[str, str]:
        """`{"status": "ok", "detail": ...}` or `{"status": "failed", "reason": ...}`."""
        return {"status": "ok", "detail": self.text} if self.ok else {
            "status": "failed", "reason": self.text}


def ready_roles(settings: Settings) -> list[str]:
    """The roles /readyz needs a live worker of (Settings.ready_roles, comma separated)."""
    return [r.strip() for r in settings.ready_roles.split(",") if r.strip()]


def _why(exc: BaseException) -> str:
    cause = getattr(exc, "orig", None) or exc
    first = str(cause).strip().splitlines()[0] if str(cause).strip() else ""
    return f"{type(cause).__name__}: {first}" if first else type(cause).__name__


def readiness(container: Container) -> dict[str, Check]:
    """Is the database answering, its schema current, and a worker of each role alive?"""
    try:
        ledger = container.ledger
        status = ledger.migration_status(PROBE_TIMEOUT_S)
    except Exception as exc:   # whatever the driver raises, the answer is "not ready", not 500
        skipped = Check(False, "not checked: the database is unreachable")
        return {"database": Check(False, f"unreachable: {_why(exc)}"),
                "migrations": skipped, "workers": skipped}
    checks = {"database": Check(True, "answered")}
    if status.is_current:
        checks["migrations"] = Check(True, f"at {', '.join(status.heads)}")
    else:
        at = ", ".join(status.current) or "an empty schema"
        checks["migrations"] = Check(False, f"database at {at}, this code expects "
                                            f"{', '.join(status.heads)}")
    checks["workers"] = _workers_check(ledger, container.settings)
    return checks


def _workers_check(ledger: Ledger, settings: Settings) -> Check:
    roles = ready_roles(settings)
    if not roles:
        return Check(True, "no roles required (FRAME_READY_ROLES is empty)")
    try:
        beats = ledger.heartbeats()
    except Exception as exc:
        return Check(False, f"could not read worker heartbeats: {_why(exc)}")
    limit = 3 * settings.heartbeat_seconds
    now = ledger.now()
    newest: dict[str, float] = {}
    alive: dict[str, int] = dict.fromkeys(roles, 0)
    for b in beats:
        age = (now - b.last_seen_at).total_seconds()
        newest[b.role] = min(age, newest.get(b.role, age))
        if b.role in alive and age <= limit:
            alive[b.role] += 1
    missing = [r for r in roles if alive[r] == 0]
    if not missing:
        return Check(True, ", ".join(f"{r}: {n} alive" for r, n in alive.items()))
    return Check(False, f"no worker heartbeat within {limit:g} s for " + ", ".join(
        f"{r} ({_last_seen(newest.get(r))})" for r in missing))


def _last_seen(age: float | None) -> str:
    return "never seen" if age is None else f"last seen {age:.0f} s ago"


def readiness_body(checks: Mapping[str, Check]) -> tuple[bool, dict[str, dict[str, str]]]:
    """Whether every check passed, and the checks as JSON."""
    return all(c.ok for c in checks.values()), {n: c.as_dict() for n, c in checks.items()}
