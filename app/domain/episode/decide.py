"""`decide(context, state, incoming) -> Decision`: the pure episode state machine.

Every input (work order, device or model outcome) is evolved into the state, then the router
(eq. 9), dispatcher (eq. 10), correspondence gate (eq. 13), measurement expert (eq. 16-21),
coverage audit (eq. 19) and verdict rule Psi derive the decision events and the next commands.
Replaying the same inputs therefore reproduces the same decisions: that is the audit proof.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from app.domain.acquisition import AcquisitionInfeasible, apply_fix
from app.domain.conformance import uncovered, verdict
from app.domain.correspondence import compile_look_set, gate
from app.domain.episode import events as ev
from app.domain.episode.commands import Command
from app.domain.episode.measurement import (
    admissibility,
    finite,
    fix_to_dict,
    initial_plan,
    plan_from_dict,
    plan_to_dict,
    region_geometry,
    tasks,
)
from app.domain.episode.route import NextAction, dispatch, propose, route
from app.domain.episode.state import EpisodeState, evolve
from app.domain.metrology.diagnosis import diagnose
from app.domain.metrology.measure import measure_region
from app.domain.metrology.scan import HeightMap
from app.domain.scope import GroundingRejected, expand, validate_grounding
from app.domain.spec import Specification, SpecIndex

SORT_BIN = {"PASS": "pass", "NO-PASS": "no_pass", "UNRESOLVED": "review"}


@dataclass(frozen=True)
class EpisodeContext:
    """What decide needs besides the state: the specification, indexed, and its LOOK set."""

    index: SpecIndex

    @classmethod
    def of(cls, spec: Specification) -> EpisodeContext:
        """Context for one specification revision."""
        return cls(SpecIndex(spec))

    @cached_property
    def look_set(self) -> tuple[str, ...]:
        """V*(S), compiled once per specification (eq. 11)."""
        return compile_look_set(self.index)


@dataclass(frozen=True)
class Decision:
    """The events decided from one input and the commands they dispatch (one transaction)."""

    events: tuple[ev.Event, ...]
    commands: tuple[Command, ...]


class MissingScan(ValueError):
    """A ScanAcquired input was decided without its height map."""


class _Builder:
    def __init__(self, ctx: EpisodeContext, state: EpisodeState) -> None:
        self.ctx, self.ix, self.state = ctx, ctx.index, state
        self.events: list[ev.Event] = []
        self.commands: list[Command] = []

    def emit(self, event: ev.Event) -> None:
        self.events.append(event)
        self.state = evolve(self.state, event)

    def dispatch(self, action: str, payload: dict[str, Any], request: dict[str, Any]) -> None:
        s = self.state
        assert s.order is not None
        cid = f"{s.episode_id}.c{s.commands_issued + 1:04d}"
        body = {
            "episode_id": s.episode_id,
            "part_serial": s.order.part_serial,
            "specification": s.order.specification,
            **payload,
        }
        cmd = Command(cid, action, body)
        self.emit(
            ev.ActionDispatched(
                command_id=cid, action=action, role=cmd.role, request=request, payload=body
            )
        )
        self.commands.append(cmd)

    # ---- flow pieces ---------------------------------------------------------------------

    def ground(self) -> None:
        o = self.state.order
        assert o is not None
        self.dispatch(
            "GroundInstruction",
            {"instruction": o.instruction, "attempt": self.state.grounding_attempts + 1},
            {"action": "GROUND"},
        )

    def unresolve(self, reason: str) -> None:
        s = self.state
        self.emit(
            ev.EpisodeUnresolved(
                reason=reason, uncovered=list(uncovered(self.ix, s.scope, s.evidence))
            )
        )
        self.sort("UNRESOLVED")

    def sort(self, outcome: str) -> None:
        self.dispatch(
            "Sort",
            {"bin": SORT_BIN[outcome], "outcome": outcome},
            {"action": "SORT", "reason": f"outcome {outcome} authorized"},
        )

    def start_looks(self, reason: str) -> None:
        s = self.state
        if s.look_round >= s.budgets.look_rounds:
            self.unresolve(
                f"LOOK budget exhausted ({s.look_round} rounds) without a released correspondence"
            )
            return
        rnd = s.look_round + 1
        request = {"action": "LOOK", "views": list(self.ctx.look_set), "reason": reason}
        for v in self.ctx.look_set:
            self.dispatch(
                "Look",
                {"view": v, "round": rnd, "target_slots": list(self.ix.looks[v].target_slots)},
                request,
            )

    def match(self, view: str, rnd: int, image: str, retry: int) -> None:
        regions = [
            {
                "id": r.id,
                "description": r.description,
                "signature": r.signature.model_dump(mode="json"),
            }
            for r in self.ix.spec.regions
        ]
        self.dispatch(
            "MatchRegions",
            {"view": view, "round": rnd, "image_sha256": image, "regions": regions, "retry": retry},
            {"action": "MATCH_REGIONS"},
        )

    def run_gate(self) -> None:
        s = self.state
        d = gate(self.ix, s.round_scores)
        if not d.released or d.configuration is None:
            self.emit(
                ev.CorrespondenceAbstained(
                    round=s.look_round,
                    reason=d.reason,
                    best=d.best,
                    score=d.score,
                    margin=d.margin,
                    top=list(d.top),
                )
            )
            self.start_looks(f"abstained in round {s.look_round}: {d.reason}")
            return
        x = d.configuration
        observed = sorted({slot for v in s.round_scores for slot in self.ix.looks[v].target_slots})
        self.emit(
            ev.CorrespondenceReleased(
                round=s.look_round,
                configuration=x,
                score=d.score,
                margin=d.margin,
                runner_up=d.runner_up,
                assignment=dict(self.ix.configurations[x].assignment),
                observed_slots=observed,
                top=list(d.top),
            )
        )
        pending = s.reorient_pending
        if pending:
            expected = s.candidate
            target = pending["target_region"]
            same = expected is not None and x in self.ix.equivalence_class(expected)
            verify_region = pending.get("verify_region")
            if same and (verify_region is None or verify_region in self.ix.scannable(x)):
                self.emit(
                    ev.ReorientVerified(
                        reorient_command_id=pending["command_id"],
                        configuration=x,
                        target_region=target,
                    )
                )
            else:
                why = (
                    "reorientation outcome was not reported"
                    if expected is None
                    else f"expected {expected}, observed {x}"
                )
                self.emit(
                    ev.ReorientUnverified(
                        reorient_command_id=pending["command_id"],
                        expected=expected,
                        observed=x,
                        target_region=target,
                        reason=why,
                    )
                )
        self.advance()

    def advance(self) -> None:
        s = self.state
        if s.outcome is not None:
            return
        request = route(self.ix, s)
        if request.action == "FINISH":
            self.finish()
        elif request.action == "UNRESOLVED":
            self.unresolve(request.reason)
        elif request.action == "SCAN":
            self.scan(request)
        else:
            self.reorient(request)

    def scan(self, request: NextAction) -> None:
        p = dispatch(self.ix, self.state, request, propose(request))
        assert p.region is not None and self.state.configuration is not None
        x = self.state.configuration
        try:
            plan = initial_plan(self.ix, p.region, p.requirements)
        except AcquisitionInfeasible as exc:
            self.unresolve(f"no feasible acquisition of {p.region}: {exc}")
            return
        self.dispatch(
            "Scan",
            {
                "region": p.region,
                "slot": self.ix.slot_of(x, p.region),
                "requirements": list(p.requirements),
                "attempt": 1,
                "plan": plan_to_dict(plan),
                "configuration": x,
                "gate": dict(self.state.gate_snapshot),
            },
            request.as_dict(),
        )

    def reorient(self, request: NextAction) -> None:
        p = dispatch(self.ix, self.state, request, propose(request))
        assert p.skill is not None and self.state.configuration is not None
        x = self.state.configuration
        path = request.constraints["path"]
        target = request.constraints["target_region"]
        self.dispatch(
            "Reorient",
            {
                "skill": p.skill,
                "prompt": self.ix.skills[p.skill].prompt,
                "from_configuration": x,
                "expected_configuration": self.ix.apply_skill(x, p.skill),
                "target_region": target,
                "verify_region": target if len(path) == 1 else None,
            },
            request.as_dict(),
        )

    def finish(self) -> None:
        s = self.state
        outcome, statuses = verdict(self.ix, s.scope, s.evidence)
        rows = [
            {**st.__dict__, "scan_command_id": s.evidence[st.requirement].scan_command_id}
            for st in statuses
        ]
        self.emit(ev.ConformanceEvaluated(statuses=rows))
        self.emit(
            ev.VerdictAuthorized(
                verdict="PASS" if outcome == "PASS" else "NO-PASS",
                rule="all_conform",
                nonconforming=[st.requirement for st in statuses if not st.conforming],
            )
        )
        self.sort(outcome)

    def measure(self, e: ev.ScanAcquired, payload: dict[str, Any], scan: HeightMap) -> None:
        s = self.state
        region = payload["region"]
        todo = [r for r in payload["requirements"] if r not in s.evidence]
        result = measure_region(
            scan, region_geometry(self.ix, region), tasks(self.ix, todo), admissibility(self.ix)
        )
        for m in result.measurements:
            details = finite(m.details)
            if m.admissible and m.value_mm is not None:
                self.emit(
                    ev.EvidenceAdmitted(
                        requirement=m.requirement_id,
                        value_mm=float(m.value_mm),
                        scan_command_id=e.command_id,
                        scan_sha256=e.scan_sha256,
                        region=region,
                        slot=payload["slot"],
                        configuration=payload["configuration"],
                        gate={k: float(v) for k, v in payload["gate"].items()},
                        details=details,
                    )
                )
            else:
                self.emit(
                    ev.EvidenceRejected(
                        requirement=m.requirement_id,
                        value_mm=None if m.value_mm is None else float(m.value_mm),
                        failures=list(m.failures) or ["NOT_ADMITTED"],
                        scan_command_id=e.command_id,
                        scan_sha256=e.scan_sha256,
                        region=region,
                        configuration=payload["configuration"],
                        details=details,
                    )
                )
        left = s.budgets.reacquires_per_region - s.reacquires_used.get(region, 0)
        dx = diagnose(result, left)
        self.emit(
            ev.ScanDiagnosed(
                scan_command_id=e.command_id,
                region=region,
                diagnosis=dx.kind,
                failures=list(dx.failures),
                fix=fix_to_dict(dx.fix),
                reason=dx.reason,
                scan_level_failures=list(result.common_failures),
                plane=finite(result.plane),
                drf=finite(result.drf),
            )
        )
        if dx.kind == "REACQUIRE" and dx.fix is not None:
            remaining = [r for r in todo if r not in self.state.evidence]
            try:
                plan = apply_fix(plan_from_dict(payload["plan"]), dx.fix)
            except AcquisitionInfeasible as exc:
                self.unresolve(f"the fix for {region} is not feasible: {exc}")
                return
            self.dispatch(
                "Scan",
                {
                    **{k: payload[k] for k in ("region", "slot", "configuration", "gate")},
                    "requirements": remaining,
                    "attempt": payload["attempt"] + 1,
                    "plan": plan_to_dict(plan),
                },
                {
                    "action": "REACQUIRE",
                    "targets": [region],
                    "fix": fix_to_dict(dx.fix),
                    "reason": dx.reason,
                },
            )
        elif dx.kind == "UNRESOLVED":
            self.unresolve(f"recovery exhausted on {region}: {dx.reason}")
        else:
            self.advance()


def _pending(state: EpisodeState, e: ev.Event) -> dict[str, Any] | None:
    p = state.pending.get(getattr(e, "command_id", ""))
    return dict(p.payload) if p is not None else None


def decide(
    ctx: EpisodeContext, state: EpisodeState, incoming: ev.Event, scan: HeightMap | None = None
) -> Decision:
    """Decide the consequences of one input. `scan` is the height map a ScanAcquired names."""
    if not incoming.is_input:
        raise ValueError(f"{incoming.type_name()} is a decision, not an input")
    before = state
    b = _Builder(ctx, state)
    if before.closed:
        return Decision((), ())
    if isinstance(incoming, ev.WorkOrderAccepted):
        if before.order is not None:
            return Decision((), ())
        b.state = evolve(b.state, incoming)
        b.ground()
        return Decision(tuple(b.events), tuple(b.commands))
    payload = _pending(before, incoming)
    if (
        payload is None
        or before.outcome is not None
        and not isinstance(incoming, ev.PartSorted | ev.ActionFailed)
    ):
        return Decision((), ())  # stale or duplicate outcome: recorded, but decides nothing
    b.state = evolve(b.state, incoming)
    handler = _INPUT_HANDLERS[type(incoming)]
    handler(b, incoming, payload, scan)
    return Decision(tuple(b.events), tuple(b.commands))


def _on_grounded(b: _Builder, e: ev.InstructionGrounded, payload: dict, scan: object) -> None:
    try:
        concepts = validate_grounding(e.concepts, b.ix)
    except GroundingRejected as exc:
        b.emit(
            ev.GroundingRejected(
                command_id=e.command_id, unknown=list(exc.unknown), reason=str(exc)
            )
        )
        if b.state.grounding_attempts < b.state.budgets.grounding_attempts:
            b.ground()
        else:
            b.unresolve(f"grounding failed: {exc}")
        return
    via = expand(b.ix, concepts)
    b.emit(ev.ScopeGrounded(concepts=list(concepts), grounder=e.grounder))
    b.emit(ev.ScopeExpanded(requirements=list(via), via=via))
    b.start_looks("initial correspondence")


def _on_look(b: _Builder, e: ev.LookObserved, payload: dict, scan: object) -> None:
    if payload["round"] == b.state.look_round and b.state.outcome is None:
        b.match(e.view, e.round, e.image_sha256, 0)


def _on_matched(b: _Builder, e: ev.RegionsMatched, payload: dict, scan: object) -> None:
    s = b.state
    if payload["round"] != s.look_round:
        return
    unknown = [k for k in e.scores if k not in b.ix.regions]
    bad = [
        k
        for k, v in e.scores.items()
        if k in b.ix.regions
        and (isinstance(v, bool) or not isinstance(v, int | float) or not 0.0 <= v <= 1.0)
    ]
    if unknown or bad or not e.scores:
        b.emit(
            ev.ModelOutputRejected(
                command_id=e.command_id,
                view=e.view,
                unknown=unknown,
                reason=(
                    "identifiers not declared in S"
                    if unknown
                    else "scores must be numbers in [0, 1]"
                    if bad
                    else "no scores"
                ),
            )
        )
        if s.model_retries_used.get(e.view, 0) < s.budgets.model_retries:
            b.match(
                e.view, e.round, payload["image_sha256"], s.model_retries_used.get(e.view, 0) + 1
            )
        else:
            b.emit(
                ev.CorrespondenceAbstained(
                    round=s.look_round,
                    best=None,
                    score=0.0,
                    margin=0.0,
                    top=[],
                    reason=f"region matcher failed on {e.view}",
                )
            )
            b.start_looks("region matcher output rejected")
        return
    if set(b.state.round_scores) >= set(s.round_views):
        b.run_gate()


def _on_scan(b: _Builder, e: ev.ScanAcquired, payload: dict, scan: HeightMap | None) -> None:
    if scan is None:
        raise MissingScan(f"ScanAcquired {e.command_id} needs its height map {e.scan_sha256}")
    if b.state.configuration != payload["configuration"]:
        return  # the configuration changed while scanning: the record cannot be trusted
    b.measure(e, payload, scan)


def _on_reoriented(b: _Builder, e: ev.Event, payload: dict, scan: object) -> None:
    b.start_looks("verify reorientation outcome")


def _on_sorted(b: _Builder, e: ev.PartSorted, payload: dict, scan: object) -> None:
    outcome = b.state.outcome
    assert outcome in ("PASS", "NO-PASS", "UNRESOLVED")
    b.emit(ev.EpisodeClosed(outcome=outcome, sorted_to=e.bin))  # type: ignore[arg-type]


def _on_failed(b: _Builder, e: ev.ActionFailed, payload: dict, scan: object) -> None:
    s = b.state
    if e.action == "Sort":
        if s.sort_attempts < s.budgets.sort_attempts:
            b.sort(s.outcome or "UNRESOLVED")
        else:
            b.emit(
                ev.EpisodeClosed(
                    outcome=s.outcome or "UNRESOLVED",  # type: ignore[arg-type]
                    sorted_to=None,
                )
            )
    elif s.outcome is not None:
        return
    elif e.action in ("Look", "MatchRegions"):
        if payload["round"] == s.look_round:
            b.emit(
                ev.CorrespondenceAbstained(
                    round=s.look_round,
                    best=None,
                    score=0.0,
                    margin=0.0,
                    top=[],
                    reason=f"{e.action} failed: {e.error}",
                )
            )
            b.start_looks(f"{e.action} failed")
    elif e.action == "Reorient":
        b.start_looks("verify after failed reorientation")
    elif e.action == "GroundInstruction":
        if s.grounding_attempts < s.budgets.grounding_attempts:
            b.ground()
        else:
            b.unresolve(f"grounding failed: {e.error}")
    elif e.action == "Scan":
        region = payload["region"]
        if s.reacquires_used.get(region, 0) < s.budgets.reacquires_per_region:
            b.dispatch(
                "Scan",
                {**payload, "attempt": payload["attempt"] + 1},
                {"action": "REACQUIRE", "targets": [region], "reason": e.error},
            )
        else:
            b.unresolve(f"scanner failed on {region}: {e.error}")


_INPUT_HANDLERS: dict[type, Callable[..., None]] = {
    ev.InstructionGrounded: _on_grounded,
    ev.LookObserved: _on_look,
    ev.RegionsMatched: _on_matched,
    ev.ScanAcquired: _on_scan,
    ev.ReorientCompleted: _on_reoriented,
    ev.ReorientInterrupted: _on_reoriented,
    ev.PartSorted: _on_sorted,
    ev.ActionFailed: _on_failed,
}
