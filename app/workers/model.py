"""Model role: instruction grounding (the embedded grounder) and region matching (VLM)."""

from __future__ import annotations

from app.catalog import Catalog
from app.domain.episode import events as ev
from app.domain.grounding.embedded import EmbeddedGrounding
from app.ledger import BlobStore, ClaimedCommand
from app.sim.agent import SimController
from app.sim.cell import CHOOSE_SECONDS, MATCH_SECONDS, SimCell
from app.workers.runner import Handler


class EmbeddedModels:
    """The deterministic grounder and the simulated region-matching VLM."""

    def __init__(self, cell: SimCell, blobs: BlobStore, catalog: Catalog) -> None:
        self.cell, self.blobs, self.catalog = cell, blobs, catalog
        self.controller = SimController(cell)

    def handlers(self) -> dict[str, Handler]:
        """Command type -> handler."""
        return {"GroundInstruction": self.ground, "MatchRegions": self.match,
                "ChooseAction": self.choose}

    def choose(self, cmd: ClaimedCommand) -> ev.Event:
        """vlm_direct: the simulated controlling VLM picks the next action."""
        p = cmd.payload
        obs = p["observation"]
        images = {v: self.blobs.get(sha) for v, sha in obs.get("images", {}).items()}
        c = self.controller.choose(self.catalog.index(p["specification"]), p, cmd.command_id,
                                   images)
        return ev.ActionChosen(command_id=cmd.command_id, duration_s=CHOOSE_SECONDS,
                               backend="embedded", **c)

    def ground(self, cmd: ClaimedCommand) -> ev.Event:
        """Ground the instruction with the embedded grounder (embedded-v2, newest lexicon)."""
        p = cmd.payload
        g = self.catalog.grounder(p["specification"]).ground(p["instruction"])
        return grounded_event(cmd.command_id, g)

    def match(self, cmd: ClaimedCommand) -> ev.Event:
        """Score every specification region against one LOOK image."""
        p = cmd.payload
        image = self.blobs.get(p["image_sha256"])
        scores = self.cell.match(p["part_serial"], image, p["regions"], cmd.command_id)
        return ev.RegionsMatched(command_id=cmd.command_id, view=p["view"], round=p["round"],
                                 scores=scores, model="sim-vlm-1", duration_s=MATCH_SECONDS)


def grounded_event(command_id: str, g: EmbeddedGrounding) -> ev.InstructionGrounded:
    """The InstructionGrounded event of an embedded grounding, its explanation and lexicon
    revision included (replay re-reads the instruction with that revision)."""
    return ev.InstructionGrounded(
        command_id=command_id, grounder=g.grounder, concepts=list(g.concepts),
        requirements=list(g.requirements), matched=dict(g.matched),
        explanation=[s.as_dict() for s in g.explanation], lexicon=g.lexicon,
        abstained=g.abstained, unexplained=list(g.unexplained), backend="embedded")
