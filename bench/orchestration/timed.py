"""Instrumentation for the orchestration benchmark, added from outside the code it measures.

`TimedLedger` is the production Ledger with the wall time of `claim`, `read_stream` and
`append` added to a `Stopwatch`; `timed_handlers` wraps a role's device handlers the same way.
The service and the workers are the production classes, handed these through their
constructors, so nothing in `app/` is patched.
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager

from app.domain.episode import events as ev
from app.ledger import AppendResult, ClaimedCommand, Ledger, NewCommand, NewEvent, RecordedEvent
from app.workers.runner import Handler


class Stopwatch:
    """Seconds spent per kind of step since the last `reset`."""

    def __init__(self) -> None:
        self.spent: defaultdict[str, float] = defaultdict(float)

    def reset(self) -> None:
        """Start a new action."""
        self.spent.clear()

    @contextmanager
    def timing(self, kind: str) -> Iterator[None]:
        """Add the block's wall time to `kind`."""
        start = time.perf_counter()
        try:
            yield
        finally:
            self.spent[kind] += time.perf_counter() - start


class TimedLedger(Ledger):
    """The Ledger, timing the calls an action makes; remembers the type last claimed."""

    def __init__(self, url: str, stopwatch: Stopwatch) -> None:
        super().__init__(url)
        self.stopwatch = stopwatch
        self.claimed_type: str | None = None

    def claim(self, role: str, worker_id: str, lease_seconds: float) -> ClaimedCommand | None:
        """Ledger.claim, timed as "claim"."""
        with self.stopwatch.timing("claim"):
            claimed = super().claim(role, worker_id, lease_seconds)
        self.claimed_type = claimed.type if claimed is not None else None
        return claimed

    def read_stream(self, stream_id: str, after_version: int = 0) -> list[RecordedEvent]:
        """Ledger.read_stream, timed as "read"."""
        with self.stopwatch.timing("read"):
            return super().read_stream(stream_id, after_version)

    def append(self, stream_id: str, expected_version: int, events: Sequence[NewEvent], *,
               commands: Sequence[NewCommand] = (),
               complete: tuple[str, str] | None = None) -> AppendResult:
        """Ledger.append (events, enqueued commands, completion), timed as "append"."""
        with self.stopwatch.timing("append"):
            return super().append(stream_id, expected_version, events, commands=commands,
                                  complete=complete)


def timed_handlers(handlers: Mapping[str, Handler], stopwatch: Stopwatch) -> dict[str, Handler]:
    """The same handlers, each timed as "device"."""
    def wrap(handler: Handler) -> Handler:
        def timed(cmd: ClaimedCommand) -> ev.Event:
            with stopwatch.timing("device"):
                return handler(cmd)
        return timed
    return {name: wrap(h) for name, h in handlers.items()}
