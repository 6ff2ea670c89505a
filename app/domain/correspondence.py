"""Active surface correspondence: LOOK-set compilation (eq. 11), scoring (eq. 12), gate (eq. 13)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from itertools import combinations

from app.domain.spec import SpecIndex

RegionScores = Mapping[str, float]


def _signature_key(index: SpecIndex, region_id: str) -> tuple[object, ...]:
    sig = index.regions[region_id].signature
    return (tuple(sorted(sig.features.items())), sig.layout)


def predicted_signature(index: SpecIndex, config_id: str, views: tuple[str, ...]) -> tuple:
    """Sigma_V(x; S): the joint appearance predicted for configuration x seen through views V."""
    assignment = index.configurations[config_id].assignment
    return tuple(
        tuple(_signature_key(index, assignment[slot]) for slot in index.looks[v].target_slots)
        for v in views
    )


def compile_look_set(index: SpecIndex) -> tuple[str, ...]:
    """V*(S) of eq. 11: the smallest LOOK subset separating all non-equivalent configurations.

    Ties between subsets of one size go to the earliest in library order. When even the whole
    library cannot separate two configurations, the whole library is returned: the gate's
    margin test will then abstain on them rather than guess.
    """
    library = tuple(v.id for v in index.spec.presentation.looks)
    configs = tuple(index.configurations)
    for size in range(1, len(library) + 1):
        for subset in combinations(library, size):
            if _separates(index, configs, subset):
                return subset
    return library


def _separates(index: SpecIndex, configs: tuple[str, ...], views: tuple[str, ...]) -> bool:
    seen: dict[tuple, str] = {}
    for x in configs:
        sig = predicted_signature(index, x, views)
        other = seen.get(sig)
        if other is not None and other not in index.equivalence_class(x):
            return False
        seen[sig] = x
    return True


def score_configurations(
    index: SpecIndex, observed: Mapping[str, RegionScores]
) -> list[tuple[str, float]]:
    """s_t(x) of eq. 12 for every legal configuration, best first (ties in declaration order)."""
    weights = {v: index.looks[v].weight for v in observed}
    total = sum(weights.values())
    scored = []
    for x, cfg in index.configurations.items():
        acc = 0.0
        for v, scores in observed.items():
            regions = [cfg.assignment[s] for s in index.looks[v].target_slots]
            acc += weights[v] * max(scores.get(f, 0.0) for f in regions)
        scored.append((x, acc / total if total else 0.0))
    order = {x: i for i, x in enumerate(index.configurations)}
    return sorted(scored, key=lambda p: (-p[1], order[p[0]]))


@dataclass(frozen=True)
class GateDecision:
    """Outcome of the correspondence gate: a released configuration or an abstention."""

    released: bool
    configuration: str | None
    best: str
    score: float
    runner_up: str | None
    margin: float
    anchor_ok: bool
    reason: str
    top: tuple[tuple[str, float], ...]


def _anchor_ok(index: SpecIndex, x: str, observed: Mapping[str, RegionScores]) -> bool:
    """A_t: reject x if it conflicts with a sufficiently strong anchor-slot observation."""
    gate = index.spec.presentation.gate
    placed = index.configurations[x].assignment[gate.anchor_slot]
    for v, scores in observed.items():
        if gate.anchor_slot not in index.looks[v].target_slots or not scores:
            continue
        strongest = max(scores.items(), key=lambda kv: (kv[1], kv[0]))
        if strongest[1] >= gate.anchor_strength and strongest[0] != placed:
            if scores.get(placed, 0.0) < strongest[1]:
                return False
    return True


def gate(index: SpecIndex, observed: Mapping[str, RegionScores]) -> GateDecision:
    """Eq. 13: release x(1) only if score >= eta_s, margin >= eta_m and the anchor check holds."""
    params = index.spec.presentation.gate
    ranked = score_configurations(index, observed)
    best, s1 = ranked[0]
    same = index.equivalence_class(best)
    runner = next(((x, s) for x, s in ranked[1:] if x not in same), None)
    margin = s1 - runner[1] if runner else s1
    anchor = _anchor_ok(index, best, observed)
    reasons = []
    if s1 < params.min_score:
        reasons.append(f"score {s1:.3f} < eta_s {params.min_score:.3f}")
    if margin < params.min_margin:
        reasons.append(f"margin {margin:.3f} < eta_m {params.min_margin:.3f}")
    if not anchor:
        reasons.append(f"configuration {best} conflicts with the {params.anchor_slot} anchor")
    released = not reasons
    return GateDecision(
        released=released,
        configuration=best if released else None,
        best=best,
        score=round(s1, 12),
        runner_up=runner[0] if runner else None,
        margin=round(margin, 12),
        anchor_ok=anchor,
        reason="released" if released else "; ".join(reasons),
        top=tuple((x, round(s, 12)) for x, s in ranked[:5]),
    )
