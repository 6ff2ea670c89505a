"""`decide(context, state, incoming) -> Decision`: the pure episode state machine.

Every input (work order, device or model outcome) is evolved into the state, then the router
(eq. 9), dispatcher (eq. 10), correspondence gate (eq. 13), measurement expert (eq. 16-21),
coverage audit (eq. 19) and verdict rule Psi derive the decision events and the next commands.
Replaying the same inputs therefore reproduces the same decisions: that is the audit proof.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from app.domain.episode import direct
from app.domain.episode import events as ev
from app.domain.episode.state import EpisodeState, evolve
from app.domain.episode.steps import Decision, EpisodeContext, Steps
from app.domain.metrology.scan import HeightMap
from app.domain.scope import GroundingRejected, expand, validate_proposal

__all__ = ["Decision", "EpisodeContext", "MissingScan", "decide"]


class MissingScan(ValueError):
    """A ScanAcquired input was decided without its height map."""


def _pending(state: EpisodeState, e: ev.Event) -> dict[str, Any] | None:
    p = state.pending.get(getattr(e, "command_id", ""))
    return dict(p.payload) if p is not None else None


def decide(
    ctx: EpisodeContext, state: EpisodeState, incoming: ev.Event,
    scans: Sequence[HeightMap] = ()
) -> Decision:
    """Decide the consequences of one input.

    `scans` are the height maps a ScanAcquired names (its forward sweep, then the reverse one if
    the plan had two directions); no other input needs any.
    """
    if not incoming.is_input:
        raise ValueError(f"{incoming.type_name()} is a decision, not an input")
    before = state
    b = Steps(ctx, state)
    if before.closed:
        return Decision((), ())
    if isinstance(incoming, ev.WorkOrderAccepted):
        if before.order is not None:
            return Decision((), ())
        b.state = evolve(b.state, incoming)
        if b.state.method == "vlm_direct":
            direct.start(b)
        else:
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
    table = direct.HANDLERS if b.state.method == "vlm_direct" else _INPUT_HANDLERS
    handler = table.get(type(incoming), _INPUT_HANDLERS.get(type(incoming)))
    if handler is None:
        return Decision((), ())          # an outcome this method never asked for
    handler(b, incoming, payload, scans)
    return Decision(tuple(b.events), tuple(b.commands))


def _on_grounded(b: Steps, e: ev.InstructionGrounded, payload: dict, scan: object) -> None:
    if e.abstained:
        # the grounder could not account for the instruction; asking it again would read the
        # same words the same way, so the episode ends here, before any motion
        b.emit(ev.GroundingRejected(command_id=e.command_id, unknown=list(e.unexplained),
                                    reason=f"grounding abstained: {e.abstained}"))
        b.unresolve(f"grounding abstained: {e.abstained}")
        return
    try:
        concepts, requirements = validate_proposal(e.concepts, e.requirements, b.ix)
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
    via = expand(b.ix, concepts, requirements)
    b.emit(ev.ScopeGrounded(concepts=list(concepts), grounder=e.grounder,
                            requirements=list(requirements)))
    if b.state.method == "exhaustive":
        # The reusable per-part routine: acquire every registered requirement, report R-hat.
        every = {r.id: via.get(r.id, "exhaustive routine") for r in b.ix.spec.requirements}
        b.emit(ev.ScopeExpanded(requirements=list(every), via=every, report=list(via)))
    else:
        b.emit(ev.ScopeExpanded(requirements=list(via), via=via))
    b.start_looks("initial correspondence")


def _on_look(b: Steps, e: ev.LookObserved, payload: dict, scan: object) -> None:
    if payload["round"] == b.state.look_round and b.state.outcome is None:
        b.match(e.view, e.round, e.image_sha256, 0)


def _on_matched(b: Steps, e: ev.RegionsMatched, payload: dict, scan: object) -> None:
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
            b.abstain(f"region matcher failed on {e.view}")
        return
    if set(b.state.round_scores) >= set(s.round_views):
        b.run_gate()


def _on_scan(b: Steps, e: ev.ScanAcquired, payload: dict,
             scans: Sequence[HeightMap]) -> None:
    expected = len(e.sweeps)
    if len(scans) != expected:
        raise MissingScan(f"ScanAcquired {e.command_id} needs {expected} height map(s), "
                          f"got {len(scans)}")
    b.measure(e, payload, scans)   # evidence cites the snapshot the Scan was dispatched under


def _on_reoriented(b: Steps, e: ev.Event, payload: dict, scan: object) -> None:
    b.start_looks("verify reorientation outcome")


def _on_sorted(b: Steps, e: ev.PartSorted, payload: dict, scan: object) -> None:
    outcome = b.state.outcome
    assert outcome in ("PASS", "NO-PASS", "UNRESOLVED")
    b.emit(ev.EpisodeClosed(outcome=outcome, sorted_to=e.bin))  # type: ignore[arg-type]


def _on_failed(b: Steps, e: ev.ActionFailed, payload: dict, scan: object) -> None:
    s = b.state
    if e.action == "Sort":
        b.sort_failed()
    elif s.outcome is not None:
        return
    elif e.action in ("Look", "MatchRegions"):
        if payload["round"] == s.look_round:
            b.abstain(f"{e.action} failed: {e.error}")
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
