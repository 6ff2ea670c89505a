"""The false-accept risk decomposition of eq. 5-8, estimated from closed episodes.

Per episode e (eq. 6-7): G_e = R* not a subset of R^; D_{e,f} for f in F_R = an admitted (FRAME)
or cited (vlm_direct) record claiming region f came from a scan whose true region is not f, or a
record cited for r claims a region outside F(r) and truly lies off f in F(r); A_{e,r} for r in R*
= not G_e, no D_{e,f} for f in F(r), r truly nonconforming, reported conforming, and evaluated
from admissible evidence (a metrological misclassification, not a claim without evidence).

Estimates over N closed episodes:
  gamma = #G / N,  delta = max_f #D_f / N_f (N_f: episodes with f in F_R),
  alpha = max_r #A_r / N_r (N_r: episodes with r in R* *and r truly nonconforming*, so alpha
  estimates Pr(A_r | y*_r nonconforming), the per-episode probability eq. 8 bounds with; when
  no selected episode has a nonconforming required r, A cannot occur and alpha is 0),
  bound = gamma + mean|F_R| delta + mean|R*| alpha (mean over episodes: the false-accept
  probability of a mixture of units is the mean of per-unit ones, each bounded by its own sizes),
  from the point estimates and from the one-sided 95 % Clopper-Pearson upper bounds (each term
  at 95 %; the three together hold with at least 85 %, by the union bound). Every false accept
  that contains a G, D or A event is explained; when all are, eq. 8's premise holds on the
  sample and the point bound is at least the observed joint false-accept rate.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from app.domain.risk.bounds import CONFIDENCE, Proportion
from app.domain.risk.facts import EpisodeFacts
from app.domain.risk.score import (
    CATEGORIES,
    EpisodeScore,
    has_admitted_evidence,
    score,
    true_region,
)
from app.domain.risk.truth import GroundTruth

RISK_SCHEMA = "frame-risk/1"
DENOMINATORS = {
    "gamma": "N: closed episodes with ground truth",
    "delta": "N_f: those episodes whose F_R contains region f",
    "alpha": "N_r: those episodes with r in R* and r truly nonconforming "
             "(alpha estimates Pr(A_r | y*_r = nonconforming))",
    "observed_joint": "N: closed episodes with ground truth",
    "observed_conditional": "episodes with y* = NO-PASS",
}


@dataclass(frozen=True)
class EpisodeRisk:
    """The G, D and A events of one closed episode, and whether it is a false accept."""

    episode_id: str
    method: str
    omitted: tuple[str, ...]            # R* \ R^; G_e iff non-empty
    mislocalized: tuple[str, ...]       # f in F_R with D_{e,f}
    misclassified: tuple[str, ...]      # r in R* with A_{e,r}
    required: tuple[str, ...]
    required_regions: tuple[str, ...]
    nonconforming: tuple[str, ...]      # r in R* truly nonconforming
    false_accept: bool
    unexplained: str | None = None      # why a false accept has no G/D/A event

    @property
    def scope_omission(self) -> bool:
        """G_e."""
        return bool(self.omitted)

    def as_dict(self) -> dict[str, Any]:
        """JSON form."""
        return {"G": self.scope_omission, "omitted": list(self.omitted),
                "D": list(self.mislocalized), "A": list(self.misclassified),
                "false_accept": self.false_accept, "unexplained": self.unexplained}


def episode_risk(facts: EpisodeFacts, gt: GroundTruth) -> EpisodeRisk:
    """G_e, D_{e,f} and A_{e,r} of one closed episode (eq. 6-7)."""
    omitted = tuple(r for r in gt.required if r not in facts.scope)
    f_r = gt.required_regions
    wrong: set[str] = set()
    for rec in facts.admitted:
        physical = true_region(facts, gt, rec.scan_command_id)
        if physical is not None and rec.region in f_r and physical != rec.region:
            wrong.add(rec.region)
    for rid in gt.required:
        cited = None if rid in facts.relations else facts.evidence.get(rid)
        physical = None if cited is None else true_region(facts, gt, cited.scan_command_id)
        if cited is not None and physical is not None and cited.region not in gt.regions[rid]:
            wrong |= {f for f in gt.regions[rid] if f != physical}
    bad = tuple(r for r in gt.required if not gt.statuses[r])
    misclassified = () if omitted else tuple(
        r for r in bad
        if facts.statuses.get(r) is True and not wrong & set(gt.regions[r])
        and has_admitted_evidence(facts, r))
    false_accept = facts.outcome == "PASS" and gt.verdict == "NO-PASS"
    unexplained = None
    if false_accept and not (omitted or wrong or misclassified):
        unexplained = "; ".join(_why_unexplained(facts, r) for r in bad)
    return EpisodeRisk(facts.episode_id, facts.method, omitted, tuple(sorted(wrong)),
                       misclassified, gt.required, tuple(sorted(f_r)), bad, false_accept,
                       unexplained)


def _why_unexplained(facts: EpisodeFacts, rid: str) -> str:
    status = facts.statuses.get(rid)
    if status is True:
        return f"{rid} reported conforming without admissible evidence"
    if status is None:
        return f"PASS released without a status for {rid}"
    return f"PASS released although {rid} was reported nonconforming"


@dataclass(frozen=True)
class MaxTerm:
    """delta or alpha: the largest per-unit rate (point and upper bound), with every unit's."""

    units: Mapping[str, Proportion]
    estimate: float | None
    argmax: str | None
    upper: float | None
    argmax_upper: str | None

    @classmethod
    def of(cls, units: Mapping[str, Proportion], empty: float | None) -> MaxTerm:
        """The max over `units`; `empty` for both when there is no unit."""
        names = sorted(units)
        if not names:
            return cls({}, empty, None, empty, None)
        best = max(names, key=lambda u: units[u].estimate or 0.0)
        best_upper = max(names, key=lambda u: units[u].upper or 0.0)
        return cls({u: units[u] for u in names}, units[best].estimate, best,
                   units[best_upper].upper, best_upper)

    def as_dict(self, unit_name: str) -> dict[str, Any]:
        """JSON form; the per-unit table under `unit_name`."""
        return {"estimate": self.estimate, "argmax": self.argmax, "upper95": self.upper,
                "argmax_upper": self.argmax_upper,
                unit_name: {u: p.as_dict() for u, p in self.units.items()}}


@dataclass(frozen=True)
class MethodRisk:
    """The decomposition over one method's episodes."""

    method: str
    episodes: tuple[str, ...]
    categories: Mapping[str, int]
    success: Proportion
    gamma: Proportion
    delta: MaxTerm
    alpha: MaxTerm
    mean_required_regions: float | None
    mean_required: float | None
    observed_joint: Proportion
    observed_conditional: Proportion
    unexplained: Mapping[str, str] = field(default_factory=dict)

    @property
    def bound(self) -> float | None:
        """gamma + mean|F_R| delta + mean|R*| alpha from the point estimates (eq. 8)."""
        return _bound(self.gamma.estimate, self.delta.estimate, self.alpha.estimate,
                      self.mean_required_regions, self.mean_required)

    @property
    def bound_upper(self) -> float | None:
        """The same sum from the terms' 95 % upper bounds."""
        return _bound(self.gamma.upper, self.delta.upper, self.alpha.upper,
                      self.mean_required_regions, self.mean_required)

    @property
    def explained(self) -> bool:
        """Every false accept contains a G, D or A event."""
        return not self.unexplained

    @property
    def applies(self) -> bool:
        """Eq. 8's premise holds on this sample: no false accept outside G, D and A."""
        return self.explained

    def as_dict(self) -> dict[str, Any]:
        """JSON form."""
        observed = self.observed_joint.estimate
        return {
            "method": self.method, "episodes": len(self.episodes),
            "episode_ids": list(self.episodes), "categories": dict(self.categories),
            "success": self.success.as_dict(),
            "gamma": self.gamma.as_dict(), "delta": self.delta.as_dict("regions"),
            "alpha": self.alpha.as_dict("requirements"),
            "mean_required_regions": self.mean_required_regions,
            "mean_required": self.mean_required,
            "bound": {"estimate": self.bound, "upper95": self.bound_upper,
                      "covers_observed": (None if self.bound is None or observed is None
                                          else observed <= self.bound + 1e-12)},
            "observed": {"joint": self.observed_joint.as_dict(),
                         "conditional": self.observed_conditional.as_dict()},
            "false_accepts": list(self.observed_joint.episodes),
            "explained": self.explained, "applies": self.applies,
            "unexplained": [{"episode_id": e, "reason": why}
                            for e, why in self.unexplained.items()],
        }


def _bound(gamma: float | None, delta: float | None, alpha: float | None,
           regions: float | None, required: float | None) -> float | None:
    if None in (gamma, delta, alpha, regions, required):
        return None
    assert gamma is not None and delta is not None and alpha is not None
    assert regions is not None and required is not None
    return gamma + regions * delta + required * alpha


@dataclass(frozen=True)
class RiskReport:
    """Scores and G/D/A events per episode, and the decomposition per method."""

    methods: Mapping[str, MethodRisk]
    scores: tuple[EpisodeScore, ...]
    risks: tuple[EpisodeRisk, ...]

    def as_dict(self) -> dict[str, Any]:
        """JSON form."""
        return {
            "schema": RISK_SCHEMA, "confidence": CONFIDENCE, "denominators": dict(DENOMINATORS),
            "methods": {m: r.as_dict() for m, r in self.methods.items()},
            "episodes": [{**s.as_dict(), "risk": r.as_dict()}
                         for s, r in zip(self.scores, self.risks, strict=True)],
        }


def decompose(pairs: Iterable[tuple[EpisodeFacts, GroundTruth]],
              methods: Iterable[str] = ()) -> RiskReport:
    """Score every closed episode and estimate eq. 8's terms per method.

    `methods` are reported even when no episode of theirs is given (with zero counts).
    """
    scored: list[tuple[EpisodeScore, EpisodeRisk, GroundTruth]] = []
    seen: set[str] = set()
    for facts, gt in pairs:
        if not facts.closed:
            raise ValueError(f"episode {facts.episode_id} is not closed")
        if facts.episode_id in seen:
            raise ValueError(f"episode {facts.episode_id} is given twice")
        seen.add(facts.episode_id)
        scored.append((score(facts, gt), episode_risk(facts, gt), gt))
    names = list(dict.fromkeys([*methods, *sorted({s.method for s, _, _ in scored})]))
    groups = {m: _method_risk(m, [x for x in scored if x[0].method == m]) for m in names}
    return RiskReport(groups, tuple(s for s, _, _ in scored), tuple(r for _, r, _ in scored))


def _method_risk(method: str,
                 rows: list[tuple[EpisodeScore, EpisodeRisk, GroundTruth]]) -> MethodRisk:
    n = len(rows)
    ids = tuple(r.episode_id for _, r, _ in rows)

    def among(pred: Any, within: Iterable[tuple[EpisodeScore, EpisodeRisk, GroundTruth]]
              = rows) -> Proportion:
        pool = list(within)
        hits = tuple(r.episode_id for s, r, g in pool if pred(s, r, g))
        return Proportion(len(hits), len(pool), hits)

    regions = sorted({f for _, r, _ in rows for f in r.required_regions})
    per_region = {f: among(lambda s, r, g, f=f: f in r.mislocalized,
                           [x for x in rows if f in x[1].required_regions]) for f in regions}
    bad = sorted({q for _, r, _ in rows for q in r.nonconforming})
    per_requirement = {q: among(lambda s, r, g, q=q: q in r.misclassified,
                                [x for x in rows if q in x[1].nonconforming]) for q in bad}
    counts: dict[str, int] = {c: sum(1 for s, _, _ in rows if s.category == c) for c in CATEGORIES}
    fails = [x for x in rows if x[2].verdict == "NO-PASS"]
    return MethodRisk(
        method=method, episodes=ids, categories=counts,
        success=among(lambda s, r, g: s.success),
        gamma=among(lambda s, r, g: r.scope_omission),
        delta=MaxTerm.of(per_region, None),
        alpha=MaxTerm.of(per_requirement, 0.0 if n else None),
        mean_required_regions=(sum(len(r.required_regions) for _, r, _ in rows) / n
                               if n else None),
        mean_required=sum(len(r.required) for _, r, _ in rows) / n if n else None,
        observed_joint=among(lambda s, r, g: r.false_accept),
        observed_conditional=among(lambda s, r, g: r.false_accept, fails),
        unexplained={r.episode_id: r.unexplained for _, r, _ in rows
                     if r.unexplained is not None})
