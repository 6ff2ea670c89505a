"""The `vlm_direct` baseline: one VLM drives the cell, the service only executes and records.

This is the paper's "VLM without FRAME" comparison, run through the same service, workers,
sensors, geometric operators and budgets as FRAME. The controlling model is asked for every next
action (`ChooseAction`) with its own running notes and the latest observation, and the service
carries the action out: LOOK runs the calibrated LOOK set and hands the images back, REORIENT
runs the VLA skill, SCAN runs the profiler with the shared acquisition plan and hands back what
the geometric operators measured (`ReadingsTaken`, values even where the deterministic
admissibility checks would reject them), FINISH records the verdict, statuses and report the
model released (`DirectVerdictReleased`) and sorts the part. Nothing here expands the scope,
gates a correspondence, admits evidence, audits coverage or evaluates conformance: removing
those is the point of the baseline. What remains is what any executor must do: reject actions
that name identifiers S does not declare, and stop at the common budgets.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from app.domain.acquisition import AcquisitionInfeasible
from app.domain.episode import events as ev
from app.domain.episode.measurement import finite, initial_plan, measure_scan, plan_to_dict
from app.domain.episode.steps import Steps
from app.domain.metrology.scan import HeightMap

# Decisions the controller may take before the episode is stopped as UNRESOLVED (the common
# execution limit; FRAME's own loop is bounded by its LOOK, REORIENT and REACQUIRE budgets).
MAX_DECISIONS = 40
ACTIONS = ("LOOK", "REORIENT", "SCAN", "FINISH")


def choose(b: Steps, observation: dict[str, Any]) -> None:
    """Ask the controlling VLM for its next action, within the decision budget."""
    s = b.state
    assert s.order is not None
    if s.direct_steps >= MAX_DECISIONS:
        b.unresolve(f"VLM controller used its {MAX_DECISIONS} decisions without a verdict")
        return
    b.dispatch(
        "ChooseAction",
        {
            "step": s.direct_steps + 1,
            "instruction": s.order.instruction,
            "observation": observation,
            "notes": dict(s.direct_notes),
            "look_views": list(b.ctx.look_set),
            "scan_slot": b.ix.spec.presentation.scan_slots[0],
        },
        {"action": "CHOOSE", "kind": observation.get("kind")},
    )


def start(b: Steps) -> None:
    """The work order is in: the controller plans from the instruction and S alone."""
    choose(b, {"kind": "start"})


def _invalid(b: Steps, e: ev.ActionChosen) -> str | None:
    """Why an action cannot be executed (a malformed argument, or identifiers S does not
    declare), or None."""
    ix, a = b.ix, e.args
    unknown = [r for r in e.scope if r not in ix.requirements]
    if e.action not in ACTIONS:
        return f"unknown action '{e.action}'"
    shapes = {"requirements": list, "statuses": dict, "based_on": dict, "constituents": dict}
    for name, kind in shapes.items():
        if name in a and not isinstance(a[name], kind):
            return f"args.{name} must be a {kind.__name__}, not {type(a[name]).__name__}"
    if any(not isinstance(v, bool) for v in a.get("statuses", {}).values()):
        return "args.statuses must map requirement ids to true or false"
    if any(not isinstance(v, list) for v in a.get("constituents", {}).values()):
        return "args.constituents must map requirement ids to lists of ids"
    unknown += [r for r in (*a.get("based_on", {}), *a.get("constituents", {}),
                            *(q for v in a.get("constituents", {}).values() for q in v))
                if r not in ix.requirements]
    if e.action == "REORIENT" and a.get("skill") not in ix.skills:
        return f"unknown skill {a.get('skill')!r}"
    if e.action == "SCAN":
        if a.get("region") not in ix.regions:
            return f"unknown region {a.get('region')!r}"
        unknown += [r for r in a.get("requirements", []) if r not in ix.requirements]
    if e.action == "FINISH":
        if a.get("verdict") not in ("PASS", "NO-PASS"):
            return f"verdict must be PASS or NO-PASS, not {a.get('verdict')!r}"
        unknown += [r for r in a.get("statuses", {}) if r not in ix.requirements]
    if e.believed_configuration is not None and e.believed_configuration not in ix.configurations:
        return f"unknown configuration {e.believed_configuration!r}"
    return f"identifiers not declared in S: {', '.join(unknown)}" if unknown else None


def _on_chosen(b: Steps, e: ev.ActionChosen, payload: dict, scans: object) -> None:
    s = b.state
    why = _invalid(b, e)
    if why is not None:
        b.emit(ev.ModelOutputRejected(command_id=e.command_id, view="controller", unknown=[],
                                      reason=why))
        if b.state.model_retries_used.get("controller", 0) <= s.budgets.model_retries:
            choose(b, {"kind": "rejected", "reason": why})
        else:
            b.unresolve(f"VLM controller output unusable: {why}")
        return
    if e.action == "LOOK":
        if s.look_round >= s.budgets.look_rounds:
            choose(b, {"kind": "refused", "action": "LOOK", "reason": "LOOK budget exhausted"})
            return
        rnd = s.look_round + 1
        request = {"action": "LOOK", "views": list(b.ctx.look_set), "reason": e.rationale}
        for v in b.ctx.look_set:
            b.dispatch("Look", {"view": v, "round": rnd,
                                "target_slots": list(b.ix.looks[v].target_slots)}, request)
    elif e.action == "REORIENT":
        if s.reorients_used >= s.budgets.reorients:
            b.unresolve(f"REORIENT budget exhausted ({s.reorients_used})")
            return
        skill = str(e.args["skill"])
        x = e.believed_configuration
        b.dispatch("Reorient", {
            "skill": skill, "prompt": b.ix.skills[skill].prompt, "from_configuration": x,
            "expected_configuration": b.ix.apply_skill(x, skill) if x else None,
            "target_region": e.args.get("target_region"), "verify_region": None,
        }, {"action": "REORIENT", "skill": skill, "reason": e.rationale})
    elif e.action == "SCAN":
        _scan(b, e)
    else:
        a = e.args
        b.emit(ev.DirectVerdictReleased(
            verdict=a["verdict"], scope=list(e.scope or s.scope),
            statuses={str(k): bool(v) for k, v in a.get("statuses", {}).items()},
            based_on={str(k): v for k, v in a.get("based_on", {}).items()},
            constituents={str(k): list(v) for k, v in a.get("constituents", {}).items()},
            model=e.model))
        b.sort(a["verdict"])


def _scan(b: Steps, e: ev.ActionChosen) -> None:
    s = b.state
    region = str(e.args["region"])
    wanted = [str(r) for r in e.args.get("requirements", [])]
    attempt = 1 + s.scans_dispatched.get(region, 0)
    if attempt > 1 + s.budgets.reacquires_per_region:
        b.unresolve(f"scan budget exhausted on {region}")
        return
    try:
        plan = initial_plan(b.ix, region, wanted)
    except AcquisitionInfeasible as exc:
        choose(b, {"kind": "refused", "action": "SCAN", "reason": str(exc)})
        return
    slot = b.ix.spec.presentation.scan_slots[0]
    b.dispatch("Scan", {
        "region": region, "slot": slot, "requirements": wanted, "attempt": attempt,
        "plan": plan_to_dict(plan), "configuration": e.believed_configuration, "gate": {},
    }, {"action": "SCAN", "targets": [region], "reason": e.rationale})


def _on_scan(b: Steps, e: ev.ScanAcquired, payload: dict, scans: Sequence[HeightMap]) -> None:
    region = payload["region"]
    keys = e.sweeps
    plan_sync = bool(payload["plan"].get("pose_sync", True))
    result = measure_scan(b.ix, scans, region, payload["requirements"], pose_sync=plan_sync,
                          scan_keys=keys)
    readings = [{
        "requirement": m.requirement_id,
        "value_mm": None if m.value_mm is None else float(m.value_mm),
        "admissible": bool(m.admissible and m.value_mm is not None),
        "failures": list(m.failures),
        "details": finite(m.details),
    } for m in result.measurements]
    b.emit(ev.ReadingsTaken(scan_command_id=e.command_id, region=region,
                            configuration=payload.get("configuration"), readings=readings))
    choose(b, {"kind": "readings", "scan_command_id": e.command_id, "region": region,
               "readings": [{k: r[k] for k in ("requirement", "value_mm", "details")}
                            for r in readings]})


def _on_look(b: Steps, e: ev.LookObserved, payload: dict, scans: object) -> None:
    s = b.state
    if payload["round"] != s.look_round or set(s.direct_images) < set(s.round_views):
        return
    choose(b, {"kind": "look", "round": s.look_round, "images": dict(s.direct_images)})


def _on_reoriented(b: Steps, e: ev.Event, payload: dict, scans: object) -> None:
    reported = "completed" if isinstance(e, ev.ReorientCompleted) else "interrupted"
    choose(b, {"kind": "reorient", "skill": payload["skill"], "reported": reported})


def _on_failed(b: Steps, e: ev.ActionFailed, payload: dict, scans: object) -> None:
    s = b.state
    if e.action == "Sort":
        b.sort_failed()
        return
    if s.outcome is not None:
        return
    if e.action == "Look" and payload["round"] != s.look_round:
        return
    if e.action == "ChooseAction":
        b.unresolve(f"VLM controller failed: {e.error}")
        return
    choose(b, {"kind": "failed", "action": e.action, "error": e.error})


HANDLERS: dict[type, Callable[..., None]] = {
    ev.ActionChosen: _on_chosen,
    ev.LookObserved: _on_look,
    ev.ScanAcquired: _on_scan,
    ev.ReorientCompleted: _on_reoriented,
    ev.ReorientInterrupted: _on_reoriented,
    ev.ActionFailed: _on_failed,
}
