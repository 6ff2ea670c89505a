"""Model role: instruction grounding (embedded vocabulary grounder) and region matching (VLM)."""

from __future__ import annotations

from app.catalog import Catalog
from app.domain.episode import events as ev
from app.domain.scope import ground_by_vocabulary
from app.ledger import BlobStore, ClaimedCommand
from app.sim.cell import MATCH_SECONDS, SimCell
from app.workers.runner import Handler


class EmbeddedModels:
    """The deterministic grounder and the simulated region-matching VLM."""

    def __init__(self, cell: SimCell, blobs: BlobStore, catalog: Catalog) -> None:
        self.cell, self.blobs, self.catalog = cell, blobs, catalog

    def handlers(self) -> dict[str, Handler]:
        """Command type -> handler."""
        return {"GroundInstruction": self.ground, "MatchRegions": self.match}

    def ground(self, cmd: ClaimedCommand) -> ev.Event:
        """Ground the instruction to concept ids of S."""
        p = cmd.payload
        spec = self.catalog.get(p["specification"]).spec
        g = ground_by_vocabulary(p["instruction"], spec)
        return ev.InstructionGrounded(command_id=cmd.command_id, grounder=g.grounder,
                                      concepts=list(g.concepts), matched=dict(g.matched),
                                      backend="embedded")

    def match(self, cmd: ClaimedCommand) -> ev.Event:
        """Score every specification region against one LOOK image."""
        p = cmd.payload
        image = self.blobs.get(p["image_sha256"])
        scores = self.cell.match(p["part_serial"], image, p["regions"], cmd.command_id)
        return ev.RegionsMatched(command_id=cmd.command_id, view=p["view"], round=p["round"],
                                 scores=scores, model="sim-vlm-1", duration_s=MATCH_SECONDS)
