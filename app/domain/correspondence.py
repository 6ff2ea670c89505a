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


def _view_appearance(index: SpecIndex, config_id: str, view: str) -> frozenset[tuple]:
    assignment = index.configurations[config_id].assignment
    return frozenset(_signature_key(index, assignment[s]) for s in index.looks[view].target_slots)


def distinguishes(index: SpecIndex, x: str, y: str, views: tuple[str, ...]) -> bool:
    """Whether the views' predicted appearances separate x from y under the score of eq. 12.

    A view scores a configuration by its best-matching region among those it predicts in the
    view's slots, so a view tells x from y only when no region it predicts under y looks like
    one it predicts under x: their appearance sets are disjoint. For a one-slot view this is
    plain inequality of the two signatures; a two-slot view that shares one visible face
    between x and y scores both alike and separates nothing.
    """
    return any(_view_appearance(index, x, v).isdisjoint(_view_appearance(index, y, v))
               for v in views)


def indistinguishable(index: SpecIndex, views: tuple[str, ...]) -> tuple[str, str] | None:
    """Two non-equivalent legal configurations the views cannot separate, or None."""
    configs = tuple(index.configurations)
    for i, x in enumerate(configs):
        same = index.equivalence_class(x)
        for y in configs[i + 1:]:
            if y not in same and not distinguishes(index, x, y, views):
                return x, y
    return None


def compile_look_set(index: SpecIndex) -> tuple[str, ...]:
    """V*(S) of eq. 11: the smallest LOOK subset separating all non-equivalent configurations.

    Among subsets of the smallest size, one that observes the gate's anchor slot wins (so the
    anchor check of eq. 13 can run), then the highest total reliability weight, then the
    earliest in library order. When even the whole library cannot separate two
    configurations, the whole library is returned: the gate's margin test will then abstain on
    them rather than guess.
    """
    library = tuple(v.id for v in index.spec.presentation.looks)
    anchor = index.spec.presentation.gate.anchor_slot
    for size in range(1, len(library) + 1):
        fitting = [s for s in combinations(library, size) if _separates(index, s)]
        if fitting:
            return min(fitting, key=lambda s: (
                not any(anchor in index.looks[v].target_slots for v in s),
                -sum(index.looks[v].weight for v in s)))
    return library


def _separates(index: SpecIndex, views: tuple[str, ...]) -> bool:
    return indistinguishable(index, views) is None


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
    """A_t: reject x if it conflicts with a sufficiently strong anchor-slot observation.

    A view of the anchor slot conflicts with x when its strongest region is one x does not
    place in any of the view's slots and it outscores the region x places in the anchor slot
    (a region x shows beside the anchor in a two-slot view is no conflict).
    """
    gate = index.spec.presentation.gate
    assignment = index.configurations[x].assignment
    placed = assignment[gate.anchor_slot]
    for v, scores in observed.items():
        slots = index.looks[v].target_slots
        if gate.anchor_slot not in slots or not scores:
            continue
        strongest = max(scores.items(), key=lambda kv: (kv[1], kv[0]))
        in_view = {assignment[s] for s in slots}
        if strongest[1] >= gate.anchor_strength and strongest[0] not in in_view:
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
