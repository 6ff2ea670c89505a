"""What the ledger benchmark writes and reads, through the Ledger's public API only.

Events carry a payload shaped like an episode's `EvidenceAdmitted` (nested values, floats, about
600 bytes of canonical JSON, the median size in a simulated episode). Single appends go one
event per transaction to a pool of streams in turn, as episode inputs do; a batch is one
stream's `batch` events in one transaction. The table is grown with batches, so every row is
a real, hash-chained ledger event. Replay reads the whole ledger by position in pages, the way
`Ledger.verify` and a projection rebuilding from position 0 do.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from app.ledger import Ledger, NewEvent

REPLAY_PAGE = 1000
SINGLE_STREAMS = 50


def evidence_payload(i: int) -> dict[str, Any]:
    """An `EvidenceAdmitted`-like payload (about 600 bytes of canonical JSON)."""
    return {
        "episode_id": f"{i:08d}-5b0f-5c1e-9a51-0c7b6b1f2a90",
        "requirement_id": f"REQ-H{i % 4 + 1}-DIA",
        "feature_id": f"H{i % 4 + 1}",
        "characteristic": "diameter",
        "value_mm": 6.0 + (i % 97) * 1e-4,
        "limits_mm": {"lower": 5.95, "upper": 6.05},
        "uncertainty_mm": {"u": 0.0021, "k": 2.0, "budget": [0.0012, 0.0009, 0.0011, 0.0004]},
        "scan_command_id": f"scan-{i:08d}-face_A-r1",
        "sweeps": [f"{(i * 7919) % 16 ** 12:064x}", f"{(i * 104729) % 16 ** 12:064x}"],
        "admissibility": {"coverage": 0.987, "noise_um": 1.8, "tilt_deg": 0.31,
                          "gates": ["coverage", "noise", "tilt", "occlusion", "edge"]},
        "status": "in",
    }


@dataclass
class Writer:
    """Appends benchmark events to one ledger, keeping the stream versions it has written."""

    ledger: Ledger
    batch: int
    written: int = 0
    _versions: dict[str, int] = field(default_factory=dict)

    def _append(self, stream: str, count: int) -> None:
        version = self._versions.get(stream, 0)
        events = [NewEvent("EvidenceAdmitted", evidence_payload(self.written + k))
                  for k in range(count)]
        self.ledger.append(stream, version, events)
        self._versions[stream] = version + count
        self.written += count

    def single(self, appends: int) -> list[float]:
        """Seconds of each of `appends` one-event appends."""
        seconds = []
        for _ in range(appends):
            stream = f"single-{self.written % SINGLE_STREAMS}"
            start = time.perf_counter()
            self._append(stream, 1)
            seconds.append(time.perf_counter() - start)
        return seconds

    def batched(self, batches: int) -> float:
        """Seconds for `batches` appends of `batch` events, each to a new stream."""
        start = time.perf_counter()
        for _ in range(batches):
            self._append(f"batch-{self.written}", self.batch)
        return time.perf_counter() - start

    def grow_to(self, size: int) -> tuple[int, float]:
        """Batched appends until the ledger holds at least `size` events; (added, seconds)."""
        before = self.written
        seconds = self.batched(max(0, -(-(size - self.written) // self.batch)))
        return self.written - before, seconds


def replay(ledger: Ledger, page: int = REPLAY_PAGE) -> tuple[int, float]:
    """Read every event by position in pages of `page`; return (events read, seconds)."""
    start = time.perf_counter()
    position, count = 0, 0
    while True:
        events = ledger.read_all(position, page)
        if not events:
            break
        position = events[-1].position
        count += len(events)
    return count, time.perf_counter() - start
