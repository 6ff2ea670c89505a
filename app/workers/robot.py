"""Robot role: LOOK (wrist camera), REORIENT and SORT (VLA) on the manipulation arm."""

from __future__ import annotations

from app.domain.episode import events as ev
from app.ledger import BlobStore, ClaimedCommand
from app.sim.cell import LOOK_SECONDS, REORIENT_SECONDS, SORT_SECONDS, SimCell, pace
from app.workers.runner import Handler


class SimRobot:
    """The manipulation expert over the simulated cell."""

    def __init__(self, cell: SimCell, blobs: BlobStore, time_scale: float = 0.0) -> None:
        self.cell, self.blobs, self.time_scale = cell, blobs, time_scale

    def handlers(self) -> dict[str, Handler]:
        """Command type -> handler."""
        return {"Look": self.look, "Reorient": self.reorient, "Sort": self.sort}

    def look(self, cmd: ClaimedCommand) -> ev.Event:
        """Execute a pre-calibrated LOOK and store the image."""
        p = cmd.payload
        obs = self.cell.look(p["part_serial"], p["view"], p["target_slots"], p["round"],
                             cmd.command_id)
        pace(self.time_scale, LOOK_SECONDS)
        sha = self.blobs.put(obs.image)
        return ev.LookObserved(command_id=cmd.command_id, view=p["view"], round=p["round"],
                               image_sha256=sha, duration_s=LOOK_SECONDS,
                               provenance=obs.provenance)

    def reorient(self, cmd: ClaimedCommand) -> ev.Event:
        """Run the VLA skill, unless this is a re-delivery after a lease expired mid-motion."""
        p = cmd.payload
        if cmd.attempt > 1:
            # The part may already have moved: never re-run a motion blindly (DESIGN.md §4).
            return ev.ReorientInterrupted(command_id=cmd.command_id, skill=p["skill"],
                                          reason=f"re-delivered (attempt {cmd.attempt}) after "
                                                 "the previous holder's lease expired")
        pace(self.time_scale, REORIENT_SECONDS)
        reported, prov = self.cell.reorient(p["part_serial"], p["skill"], cmd.command_id)
        return ev.ReorientCompleted(command_id=cmd.command_id, skill=p["skill"],
                                    reported=reported,  # type: ignore[arg-type]
                                    duration_s=REORIENT_SECONDS, provenance=prov)

    def sort(self, cmd: ClaimedCommand) -> ev.Event:
        """Place the part in its bin (a re-delivery first checks where the part already is)."""
        p = cmd.payload
        pace(self.time_scale, SORT_SECONDS)
        prov = self.cell.sort(p["part_serial"], p["bin"], cmd.command_id)
        return ev.PartSorted(command_id=cmd.command_id, bin=p["bin"], duration_s=SORT_SECONDS,
                             provenance=prov)
