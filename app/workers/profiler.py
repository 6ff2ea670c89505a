"""Profiler role: SCAN with the laser line profiler on the measurement arm."""

from __future__ import annotations

from typing import Any

from app.domain.episode import events as ev
from app.domain.episode.measurement import plan_from_dict
from app.domain.metrology.scan import scan_to_bytes
from app.ledger import BlobStore, ClaimedCommand
from app.sim.cell import SimCell, pace
from app.workers.runner import Handler


class SimProfiler:
    """The measurement arm and LJ-X8200 over the simulated cell."""

    def __init__(self, cell: SimCell, blobs: BlobStore, time_scale: float = 0.0) -> None:
        self.cell, self.blobs, self.time_scale = cell, blobs, time_scale

    def handlers(self) -> dict[str, Handler]:
        """Command type -> handler."""
        return {"Scan": self.scan}

    def scan(self, cmd: ClaimedCommand) -> ev.Event:
        """Sweep the planned patch and store the height map in the public scan format."""
        p = cmd.payload
        plan = plan_from_dict(p["plan"])
        shas: list[str] = []
        total = 0.0
        prov: dict[str, Any] = {}
        for direction in (1, -1)[:plan.directions]:
            hm, prov, seconds = self.cell.scan(p["part_serial"], plan, cmd.command_id,
                                               direction=direction)
            pace(self.time_scale, seconds)
            total += seconds
            # The file names what was asked, not which command asked: the ScanAcquired event
            # links command and blob, and identical sweeps share one content-addressed blob.
            shas.append(self.blobs.put(scan_to_bytes(hm, {"requested_region": p["region"]})))
        return ev.ScanAcquired(command_id=cmd.command_id, region=p["region"], scan_sha256=shas[0],
                               reverse_scan_sha256=shas[1] if len(shas) > 1 else None,
                               shape=(int(hm.height.shape[0]), int(hm.height.shape[1])),
                               duration_s=round(total, 3), provenance=prov)
