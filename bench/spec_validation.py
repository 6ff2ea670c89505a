"""``python -m bench.spec_validation``: specification validation time against its size.

The cube-l1 specification plus N consistency relations between its first two requirements (the
shape the fuzz suite found quadratic once), validated five times at each N; prints the best and
median wall time and, per doubling of N, the time ratio (2 for linear work). The test suite
holds the same property by counting function calls
(`tests/fuzz/test_properties.py::test_validation_work_grows_linearly_with_the_number_of_requirements`),
which a loaded host cannot change; the seconds belong here.
"""

from __future__ import annotations

import copy
import statistics
import time
from pathlib import Path
from typing import Any

import yaml

from app.domain.spec import parse_specification

SPEC = Path(__file__).resolve().parents[1] / "specs" / "cube-l1.yaml"
SIZES = (200, 400, 800, 1600, 3200, 6400)
REPEATS = 5


def with_relations(doc: dict[str, Any], count: int) -> dict[str, Any]:
    """`doc` plus `count` consistency relations between its first two requirements."""
    out = copy.deepcopy(doc)
    a, b = out["requirements"][0]["id"], out["requirements"][1]["id"]
    out["requirements"] += [{"id": f"rel{i}", "characteristic": "consistency",
                             "relates": [a, b], "upper_limit_mm": 0.1} for i in range(count)]
    return out


def seconds(doc: dict[str, Any]) -> list[float]:
    """Wall times of `REPEATS` validations of `doc`."""
    out = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        parse_specification(doc)
        out.append(time.perf_counter() - start)
    return out


def main() -> None:
    base = yaml.safe_load(SPEC.read_text(encoding="utf-8"))
    print(f"specification validation: {SPEC.name} + N relations, best / median of {REPEATS}")
    print(f"{'N':>6} {'best ms':>9} {'median ms':>10} {'x per doubling':>15}")
    previous = None
    for n in SIZES:
        times = seconds(with_relations(base, n))
        best = min(times)
        ratio = f"{best / previous:.2f}" if previous else "-"
        print(f"{n:>6} {best * 1e3:>9.1f} {statistics.median(times) * 1e3:>10.1f} {ratio:>15}")
        previous = best


if __name__ == "__main__":
    main()
