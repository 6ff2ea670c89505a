"""The pure decider on synthetic inputs: grounding contract, dispatch order, infeasible plans."""

from __future__ import annotations

from app.domain.episode import events as ev
from app.domain.episode.decide import Decision, EpisodeContext, decide
from app.domain.episode.state import EpisodeState, evolve
from app.domain.spec import parse_specification, revision
from tests.factories import spec_document


class Run:
    """Feed inputs to decide and fold everything, as the service does."""

    def __init__(self, doc: dict | None = None) -> None:
        spec = parse_specification(doc or spec_document())
        self.ctx = EpisodeContext.of(spec)
        self.rev = revision(spec)
        self.state = EpisodeState()
        self.log: list[ev.Event] = []

    def feed(self, e: ev.Event) -> Decision:
        d = decide(self.ctx, self.state, e)
        for x in (e, *d.events):
            self.state = evolve(self.state, x)
            self.log.append(x)
        return d

    def order(self, instruction: str = "check the locating bore") -> Decision:
        return self.feed(ev.WorkOrderAccepted(
            episode_id="ep", order_id="o1", specification=self.rev, specification_id="cube-l1",
            instruction=instruction, part_serial="P1"))

    def grounded(self, command_id: str, concepts: list) -> Decision:
        return self.feed(ev.InstructionGrounded(command_id=command_id, grounder="test",
                                                concepts=concepts))

    def see(self, d: Decision, top: str, left: str) -> Decision:
        out = d
        for cmd in d.commands:
            self.feed(ev.LookObserved(command_id=cmd.command_id, view=cmd.payload["view"],
                                      round=cmd.payload["round"], image_sha256="0" * 64))
        for cmd in [c for c in self.pending() if c[1] == "MatchRegions"]:
            view = cmd[2]["view"]
            hit = top if view == "look_top" else left
            scores = {r: (0.93 if r == hit else 0.08) for r in self.ctx.index.regions}
            out = self.feed(ev.RegionsMatched(command_id=cmd[0], view=view,
                                              round=cmd[2]["round"], scores=scores, model="t"))
        return out

    def pending(self) -> list[tuple[str, str, dict]]:
        return [(k, p.action, dict(p.payload)) for k, p in self.state.pending.items()]


def test_a_work_order_first_asks_for_grounding() -> None:
    r = Run()
    d = r.order()
    assert [c.type for c in d.commands] == ["GroundInstruction"]
    assert d.commands[0].role == "model" and d.commands[0].command_id == "ep.c0001"


def test_unknown_concepts_are_rejected_then_retried_then_unresolved() -> None:
    r = Run()
    r.order()
    d = r.grounded("ep.c0001", ["flux_capacitor"])
    assert [type(e).__name__ for e in d.events][:1] == ["GroundingRejected"]
    assert [c.type for c in d.commands] == ["GroundInstruction"]
    d = r.grounded(d.commands[0].command_id, [])
    assert r.state.outcome == "UNRESOLVED"
    assert [c.type for c in d.commands] == ["Sort"] and d.commands[0].payload["bin"] == "review"


def test_valid_grounding_expands_scope_and_dispatches_the_compiled_looks() -> None:
    r = Run()
    r.order()
    d = r.grounded("ep.c0001", ["bore"])
    assert r.state.scope == ("H5-DIA", "H5-DEPTH")
    assert [c.payload["view"] for c in d.commands] == ["look_top", "look_left"]


def test_the_bore_face_is_reached_by_a_flip_and_no_scan_before_verification() -> None:
    r = Run()
    r.order()
    d = r.see(r.grounded("ep.c0001", ["bore"]), "face_A", "face_E")
    assert [c.type for c in d.commands] == ["Reorient"]
    assert d.commands[0].payload["skill"] == "flip_backward"
    d = r.feed(ev.ReorientCompleted(command_id=d.commands[0].command_id, skill="flip_backward",
                                    reported="succeeded"))
    assert r.state.configuration is None
    assert [c.type for c in d.commands] == ["Look", "Look"]
    d = r.see(d, "face_B", "face_E")
    assert [type(e).__name__ for e in d.events][:2] == ["CorrespondenceReleased",
                                                        "ReorientVerified"]
    scan = d.commands[0]
    assert scan.type == "Scan" and scan.payload["region"] == "face_B"
    assert scan.payload["configuration"] == "B-up.E-left"
    assert scan.payload["plan"]["window"]["range_mm"] == 8.5      # eq. 14 over a 6 mm bore


def test_an_infeasible_acquisition_ends_unresolved_not_in_a_crash() -> None:
    doc = spec_document()
    for reg in doc["regions"]:
        if reg["id"] == "face_B":
            reg["height_mm"] = 100
    for f in doc["features"]:
        if f["id"] == "H5":
            f["depth_mm"] = 80
    for q in doc["requirements"]:
        if q["id"] == "H5-DEPTH":
            q["nominal_mm"] = 80
    r = Run(doc)
    r.order()
    d = r.see(r.grounded("ep.c0001", ["bore"]), "face_B", "face_E")
    assert r.state.outcome == "UNRESOLVED"
    assert "no feasible acquisition of face_B" in (r.state.unresolved_reason or "")
    assert [c.type for c in d.commands] == ["Sort"]


def test_stale_outcomes_decide_nothing() -> None:
    r = Run()
    r.order()
    d = r.grounded("ep.c0001", ["bore"])
    again = r.grounded("ep.c0001", ["bore"])
    assert again.events == () and again.commands == ()
    assert len(d.commands) == 2
