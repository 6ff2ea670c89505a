"""Interval statistics shared by the benchmarks."""

from __future__ import annotations

import math


def wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score 95 % interval for k successes in n trials ((nan, nan) when n = 0)."""
    if n == 0:
        return math.nan, math.nan
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def rate(k: int, n: int) -> str:
    """`k/n  rate [lo, hi]` with the Wilson 95 % interval."""
    lo, hi = wilson(k, n)
    return f"{k:>2}/{n:<2} {k / n if n else math.nan:5.2f} [{lo:.2f}, {hi:.2f}]"


def percent(k: int, n: int) -> str:
    """`k/n  pct% [lo, hi]` in percent, with the Wilson 95 % interval."""
    lo, hi = wilson(k, n)
    pct = 100 * k / n if n else math.nan
    return f"{k:>3}/{n:<3} {pct:5.1f}% [{100 * lo:4.1f}, {100 * hi:5.1f}]"
