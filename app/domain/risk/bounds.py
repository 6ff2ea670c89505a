"""Binomial proportions with exact (Clopper-Pearson) confidence bounds."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from scipy.stats import beta

CONFIDENCE = 0.95


def clopper_pearson_upper(count: int, trials: int, confidence: float = CONFIDENCE) -> float:
    """One-sided upper confidence bound on p from `count` successes in `trials` (exact).

    The `confidence` quantile of Beta(k + 1, n - k); 1 when k = n. For k = 0 it is
    1 - (1 - confidence)^(1/n), e.g. 0.0029913 for n = 1000 at 95 % (the rule of three,
    3/n, approximates it).
    """
    _check(count, trials)
    if count == trials:
        return 1.0
    return float(beta.ppf(confidence, count + 1, trials - count))


def clopper_pearson_interval(count: int, trials: int,
                             confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Two-sided exact interval on p with `confidence` coverage (equal tails)."""
    _check(count, trials)
    tail = (1.0 - confidence) / 2.0
    lower = 0.0 if count == 0 else float(beta.ppf(tail, count, trials - count + 1))
    upper = 1.0 if count == trials else float(beta.ppf(1.0 - tail, count + 1, trials - count))
    return lower, upper


def _check(count: int, trials: int) -> None:
    if trials <= 0 or not 0 <= count <= trials:
        raise ValueError(f"need 0 <= count <= trials and trials > 0, got {count} of {trials}")


@dataclass(frozen=True)
class Proportion:
    """`count` of `trials` episodes, with the episode ids that make up the count.

    Without trials the estimate and the bounds are None: nothing was observed.
    """

    count: int
    trials: int
    episodes: tuple[str, ...] = ()

    @property
    def estimate(self) -> float | None:
        """count / trials."""
        return self.count / self.trials if self.trials else None

    @property
    def upper(self) -> float | None:
        """One-sided 95 % Clopper-Pearson upper bound."""
        return clopper_pearson_upper(self.count, self.trials) if self.trials else None

    @property
    def interval(self) -> tuple[float, float] | None:
        """Two-sided 95 % Clopper-Pearson interval."""
        return clopper_pearson_interval(self.count, self.trials) if self.trials else None

    def as_dict(self) -> dict[str, Any]:
        """JSON form."""
        interval = self.interval
        return {"count": self.count, "trials": self.trials, "estimate": self.estimate,
                "upper95": self.upper, "interval95": list(interval) if interval else None,
                "episodes": list(self.episodes)}
