"""Route (eq. 9) and Dispatch (eq. 10): the typed next-action request and its validation."""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from app.domain.conformance import uncovered
from app.domain.episode.state import EpisodeState
from app.domain.spec import SpecIndex


@dataclass(frozen=True)
class NextAction:
    """g_next: the admissible action class, its candidate targets and constraints."""

    action: str  # SCAN | REORIENT | FINISH | UNRESOLVED
    targets: tuple[str, ...] = ()
    constraints: Mapping[str, Any] = field(default_factory=dict)
    reason: str = ""

    def as_dict(self) -> dict[str, Any]:
        """JSON form stored with the dispatched action."""
        return {
            "action": self.action,
            "targets": list(self.targets),
            "constraints": dict(self.constraints),
            "reason": self.reason,
        }


@dataclass(frozen=True)
class Proposal:
    """A semantic action proposal (from a VLM, or the embedded deterministic policy)."""

    action: str
    region: str | None = None
    requirements: tuple[str, ...] = ()
    skill: str | None = None


class DispatchRejected(ValueError):
    """A proposal failed the deterministic dispatcher's checks."""


def _needed_regions(index: SpecIndex, missing: tuple[str, ...]) -> list[str]:
    regions = (index.requirements[r].region for r in missing)
    return list(dict.fromkeys(r for r in regions if r is not None))


def skill_path(
    index: SpecIndex, start: str, goal_regions: list[str], blocked: frozenset[tuple[str, str]]
) -> tuple[list[str], str, str] | None:
    """Shortest skill sequence from a configuration to one where a goal region is scannable.

    Returns (skills, final configuration, region) or None when no legal sequence exists.
    Goal regions earlier in the list win ties of equal length.
    """
    queue: deque[tuple[str, list[str]]] = deque([(start, [])])
    seen = {start}
    while queue:
        x, path = queue.popleft()
        if path:
            scannable = index.scannable(x)
            for region in goal_regions:
                if region in scannable and (x, region) not in blocked:
                    return path, x, region
        for skill in index.skills:
            y = index.apply_skill(x, skill)
            if y is not None and y not in seen:
                seen.add(y)
                queue.append((y, [*path, skill]))
    return None


def route(index: SpecIndex, state: EpisodeState) -> NextAction:
    """The deterministic router over (d_t, U_t, x_t, mu_t, B_t, S)."""
    missing = uncovered(index, state.scope, state.evidence)
    if not missing:
        return NextAction("FINISH", reason="complete estimated coverage of R-hat")
    x = state.configuration
    if x is None:
        return NextAction("UNRESOLVED", reason="no accepted configuration")
    needed = _needed_regions(index, missing)
    if not needed:
        return NextAction("UNRESOLVED", reason="relations in scope could not be formed from "
                          f"their admitted constituents: {', '.join(missing)}")
    for region in needed:
        if region in index.scannable(x) and (x, region) not in state.access_blocked:
            reqs = tuple(r for r in missing if index.requirements[r].region == region)
            return NextAction(
                "SCAN",
                (region,),
                {"requirements": list(reqs), "configuration": x},
                reason=f"uncovered requirements on scannable region {region}",
            )
    if state.reorients_used >= state.budgets.reorients:
        return NextAction(
            "UNRESOLVED",
            reason=f"reorientation budget exhausted with {len(missing)} requirement(s) uncovered",
        )
    found = skill_path(index, x, needed, state.access_blocked)
    if found is None:
        return NextAction(
            "UNRESOLVED", reason=f"no legal reorientation exposes {', '.join(needed)}"
        )
    skills, final, region = found
    return NextAction(
        "REORIENT",
        (skills[0],),
        {
            "from": x,
            "path": skills,
            "final_configuration": final,
            "target_region": region,
        },
        reason=f"CHANGE_ACCESS: {region} is not scannable in {x}",
    )


def propose(request: NextAction) -> Proposal:
    """The embedded deterministic policy: take the first candidate the router offers."""
    if request.action == "SCAN":
        return Proposal(
            "SCAN",
            region=request.targets[0],
            requirements=tuple(request.constraints["requirements"]),
        )
    if request.action == "REORIENT":
        return Proposal("REORIENT", skill=request.targets[0])
    return Proposal(request.action)


def dispatch(
    index: SpecIndex, state: EpisodeState, request: NextAction, proposal: Proposal
) -> Proposal:
    """Eq. 10: accept a proposal only if ids exist in S, it matches g_next and agrees with mu_t."""
    if proposal.action != request.action:
        raise DispatchRejected(f"proposed {proposal.action}, router requested {request.action}")
    x = state.configuration
    if proposal.action == "SCAN":
        if x is None:
            raise DispatchRejected("no verified configuration: a scan is not authorized")
        if proposal.region not in index.regions:
            raise DispatchRejected(f"unknown region '{proposal.region}'")
        if proposal.region not in request.targets or proposal.region not in index.scannable(x):
            raise DispatchRejected(f"region '{proposal.region}' is not scannable in {x}")
        unknown = [r for r in proposal.requirements if r not in index.requirements]
        if unknown or not proposal.requirements:
            raise DispatchRejected(f"unknown or no requirements: {unknown}")
        wrong = [
            r
            for r in proposal.requirements
            if index.requirements[r].region != proposal.region or r not in state.scope
        ]
        if wrong:
            raise DispatchRejected(f"requirements not in scope on {proposal.region}: {wrong}")
    elif proposal.action == "REORIENT":
        if x is None:
            raise DispatchRejected("no accepted configuration to reorient from")
        if proposal.skill not in index.skills:
            raise DispatchRejected(f"unknown skill '{proposal.skill}'")
        if proposal.skill not in request.targets or index.apply_skill(x, proposal.skill) is None:
            raise DispatchRejected(f"skill '{proposal.skill}' is not legal from {x}")
    return proposal
