"""Profiler role: SCAN with the laser line profiler on the measurement arm."""

from __future__ import annotations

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
        hm, prov, seconds = self.cell.scan(p["part_serial"], plan, cmd.command_id)
        pace(self.time_scale, seconds)
        sha = self.blobs.put(scan_to_bytes(hm, {"command_id": cmd.command_id,
                                                "requested_region": p["region"]}))
        return ev.ScanAcquired(command_id=cmd.command_id, region=p["region"], scan_sha256=sha,
                               shape=(int(hm.height.shape[0]), int(hm.height.shape[1])),
                               duration_s=round(seconds, 3), provenance=prov)
