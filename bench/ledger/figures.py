"""How the performance benchmarks summarise and print what they measured.

A figure is measured `repeats` times and printed as min / median / max over the repeats; a
latency is a set of samples per repeat, summarised by its percentiles. Every figure line has
the form ``label  min A  median B  max C  unit`` so people and the CI test read it alike, and
every target line ends in ``met`` or ``MISSED``.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

LABEL_WIDTH = 46


@dataclass(frozen=True)
class Spread:
    """One figure over repeats."""

    values: tuple[float, ...]

    @property
    def min(self) -> float:
        """The smallest repeat."""
        return min(self.values)

    @property
    def median(self) -> float:
        """The median repeat."""
        return statistics.median(self.values)

    @property
    def max(self) -> float:
        """The largest repeat."""
        return max(self.values)


def spread(values: Sequence[float]) -> Spread:
    """A Spread of at least one value."""
    if not values:
        raise ValueError("a figure needs at least one repeat")
    return Spread(tuple(float(v) for v in values))


def percentile(samples: Sequence[float], q: float) -> float:
    """The q-th percentile (0-100, linear interpolation) of non-empty samples."""
    if not samples:
        raise ValueError("a percentile needs at least one sample")
    return float(np.percentile(np.asarray(samples, dtype=float), q))


def num(value: float) -> str:
    """A figure with three significant digits, thousands grouped."""
    if abs(value) >= 1000:
        return f"{value:,.0f}"
    return f"{value:.3g}"


def figure(label: str, s: Spread, unit: str) -> str:
    """One figure line: label, min / median / max over repeats, unit."""
    return (f"  {label:<{LABEL_WIDTH}} min {num(s.min):>9}  median {num(s.median):>9}  "
            f"max {num(s.max):>9}  {unit}")


def target(text: str, value: float, unit: str, met: bool) -> str:
    """One target line: what the issue asks, what was reached, and whether it was met."""
    return f"  {text:<{LABEL_WIDTH}} reached {num(value)} {unit}: {'met' if met else 'MISSED'}"
