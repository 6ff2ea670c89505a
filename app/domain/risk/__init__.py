"""Episode scoring and the auditable false-accept risk decomposition (paper eq. 5-8).

    truth          GroundTruth: R*, true statuses, y*, F(r), true scanned regions
    facts          EpisodeFacts: what a recorded event log claims (any method)
    score          EpisodeScore: success and terminal category of one episode
    decomposition  G / D / A events per episode; gamma, delta, alpha, the bound per method
    bounds         Clopper-Pearson bounds on binomial proportions

Pure: the inputs are stored (type, payload) pairs and ground-truth documents.
"""

from app.domain.risk.bounds import (
    CONFIDENCE,
    Proportion,
    clopper_pearson_interval,
    clopper_pearson_upper,
)
from app.domain.risk.decomposition import (
    DENOMINATORS,
    RISK_SCHEMA,
    EpisodeRisk,
    MaxTerm,
    MethodRisk,
    RiskReport,
    decompose,
    episode_risk,
)
from app.domain.risk.facts import METHODS, EpisodeFacts, EvidenceRecord
from app.domain.risk.score import CATEGORIES, Category, EpisodeScore, score
from app.domain.risk.truth import (
    GROUND_TRUTH_SCHEMA,
    GroundTruth,
    depends_on,
    ground_truth_from_reference,
)

__all__ = [
    "CATEGORIES",
    "CONFIDENCE",
    "DENOMINATORS",
    "GROUND_TRUTH_SCHEMA",
    "METHODS",
    "RISK_SCHEMA",
    "Category",
    "EpisodeFacts",
    "EpisodeRisk",
    "EpisodeScore",
    "EvidenceRecord",
    "GroundTruth",
    "MaxTerm",
    "MethodRisk",
    "Proportion",
    "RiskReport",
    "clopper_pearson_interval",
    "clopper_pearson_upper",
    "decompose",
    "depends_on",
    "episode_risk",
    "ground_truth_from_reference",
    "score",
]
