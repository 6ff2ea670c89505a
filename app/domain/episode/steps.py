"""The steps a decision is made of: dispatch, LOOK rounds, the gate, scans, measuring, verdict.

`Steps` accumulates decision events and commands while evolving its own copy of the state, so
every later step sees the consequences of the earlier ones exactly as a fold of the log would.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from app.domain.acquisition import AcquisitionInfeasible, apply_fix
from app.domain.conformance import uncovered, verdict
from app.domain.correspondence import compile_look_set, gate
from app.domain.episode import events as ev
from app.domain.episode.commands import Command
from app.domain.episode.measurement import (
    finite,
    fix_to_dict,
    initial_plan,
    measure_scan,
    plan_from_dict,
    plan_to_dict,
)
from app.domain.episode.route import NextAction, dispatch, propose, route
from app.domain.episode.state import EpisodeState, evolve
from app.domain.metrology.diagnosis import diagnose
from app.domain.metrology.scan import HeightMap
from app.domain.relations import evaluate_relation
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


class Steps:
    """Decision events and commands under construction for one input."""

    def __init__(self, ctx: EpisodeContext, state: EpisodeState) -> None:
        self.ctx, self.ix, self.state = ctx, ctx.index, state
        self.events: list[ev.Event] = []
        self.commands: list[Command] = []

    def emit(self, event: ev.Event) -> None:
        """Record a decision event and fold it into the working state."""
        self.events.append(event)
        self.state = evolve(self.state, event)

    def dispatch(self, action: str, payload: dict[str, Any], request: dict[str, Any]) -> None:
        """Send a command to its worker role, recording the dispatch as an event."""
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
        """Ask the model role to ground the instruction in S."""
        o = self.state.order
        assert o is not None
        self.dispatch(
            "GroundInstruction",
            {"instruction": o.instruction, "attempt": self.state.grounding_attempts + 1},
            {"action": "GROUND"},
        )

    def unresolve(self, reason: str) -> None:
        """End with UNRESOLVED (exhausted recovery) and route the part to manual review."""
        s = self.state
        self.emit(
            ev.EpisodeUnresolved(
                reason=reason, uncovered=list(uncovered(self.ix, s.scope, s.evidence))
            )
        )
        self.sort("UNRESOLVED")

    def sort(self, outcome: str) -> None:
        """Authorize SORT into the bin of an outcome."""
        self.dispatch(
            "Sort",
            {"bin": SORT_BIN[outcome], "outcome": outcome},
            {"action": "SORT", "reason": f"outcome {outcome} authorized"},
        )

    def sort_failed(self) -> None:
        """SORT failed: try again within the budget, else close without a bin."""
        s = self.state
        if s.sort_attempts < s.budgets.sort_attempts:
            self.sort(s.outcome or "UNRESOLVED")
        else:
            self.emit(ev.EpisodeClosed(outcome=s.outcome or "UNRESOLVED",  # type: ignore[arg-type]
                                       sorted_to=None))

    def start_looks(self, reason: str) -> None:
        """Start a round of the compiled LOOK set, within the LOOK budget."""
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
        """Ask the model role for per-region scores of one LOOK image (eq. 12)."""
        regions = self.ix.region_descriptions()
        self.dispatch(
            "MatchRegions",
            {"view": view, "round": rnd, "image_sha256": image, "regions": regions, "retry": retry},
            {"action": "MATCH_REGIONS"},
        )

    def abstain(self, reason: str) -> None:
        """Abstain without scores (a LOOK or its matching failed) and retry within budget."""
        self.emit(ev.CorrespondenceAbstained(round=self.state.look_round, best=None, score=0.0,
                                             margin=0.0, top=[], reason=reason))
        self.start_looks(reason)

    def run_gate(self) -> None:
        """Gate the round's scores (eq. 13); verify a pending REORIENT; then route."""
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
        """Route (eq. 9) and carry out the requested action."""
        if self.state.outcome is not None:
            return
        self.relate()
        request = route(self.ix, self.state)
        if request.action == "FINISH":
            self.finish()
        elif request.action == "UNRESOLVED":
            self.unresolve(request.reason)
        elif request.action == "SCAN":
            self.scan(request)
        else:
            self.reorient(request)

    def relate(self) -> None:
        """Form every relation in scope whose constituents are now admitted (once each)."""
        s = self.state
        for rid in s.scope:
            req = self.ix.requirements[rid]
            if not req.relates or rid in s.evidence or rid in s.relations_failed:
                continue
            value = evaluate_relation(req, s.evidence)
            if value is not None:
                self.emit(ev.RelationEvaluated(
                    requirement=rid, value_mm=value.value_mm,
                    constituents=list(value.constituents), failures=list(value.failures)))

    def scan(self, request: NextAction) -> None:
        """Dispatch a SCAN of a verified region with its acquisition plan (eq. 14-15)."""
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
        """Dispatch a CHANGE_ACCESS reorientation toward the next uncovered region."""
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
        """Evaluate conformance and Psi over complete coverage; authorize the verdict."""
        s = self.state
        outcome, statuses = verdict(self.ix, s.reported, s.evidence)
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

    def measure(self, e: ev.ScanAcquired, payload: dict[str, Any],
                scans: Sequence[HeightMap]) -> None:
        """Measure a scan (eq. 16-21), record evidence and the diagnosis, then recover or go on."""
        s = self.state
        region = payload["region"]
        todo = [r for r in payload["requirements"] if r not in s.evidence]
        plan = plan_from_dict(payload["plan"])
        keys = e.sweeps
        result = measure_scan(self.ix, scans, region, todo, pose_sync=plan.pose_sync,
                              scan_keys=keys)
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
                plan = apply_fix(plan, dx.fix)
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

