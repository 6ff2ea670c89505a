"""The performance benchmarks at CI size: every figure they print is there and is a positive number.

`python -m bench.ledger` and `python -m bench.orchestration` run in-process with tiny sizes on
each back-end; the tests read their output as a person would. Wall times are not asserted
(DESIGN §9): only that each figure was measured, that replay read the whole ledger, and that the
PostgreSQL scratch database is gone afterwards.
"""

from __future__ import annotations

import re

import pytest
from sqlalchemy import Engine, text

from bench.ledger.run import main as ledger_main
from bench.orchestration.run import main as orchestration_main
from tests.conftest import BACKENDS

pytestmark = pytest.mark.slow

NUMBER = r"(-?[\d,]+(?:\.\d+)?(?:e[+-]?\d+)?)"
SPREAD = re.compile(rf"^  (?P<label>\S.*?)\s+min\s+{NUMBER}\s+median\s+{NUMBER}\s+max\s+{NUMBER}"
                    r"\s+(?P<unit>\S+)$", re.MULTILINE)


def _value(text: str) -> float:
    return float(text.replace(",", ""))


def figures(output: str) -> dict[str, tuple[float, float, float]]:
    """Every `label  min A  median B  max C  unit` line, by label."""
    return {m["label"]: (_value(m[2]), _value(m[3]), _value(m[4]))
            for m in SPREAD.finditer(output)}


def assert_positive(found: dict[str, tuple[float, float, float]], labels: list[str]) -> None:
    """Each label has a figure whose min, median and max are positive and in order."""
    for label in labels:
        assert label in found, f"no figure {label!r} in {sorted(found)}"
        low, mid, high = found[label]
        assert 0 < low <= mid <= high, (label, found[label])


@pytest.fixture(params=BACKENDS)
def backend(request: pytest.FixtureRequest) -> str:
    """Each back-end; PostgreSQL only when the test server answers (see tests/conftest.py)."""
    if request.param == "postgresql":
        request.getfixturevalue("pg_admin")
    return str(request.param)


def _scratch_database_gone(output: str, pg_admin: Engine) -> None:
    names = re.findall(r"scratch database (frame_bench_[0-9a-f]+)", output)
    assert names, output
    with pg_admin.connect() as conn:
        left = conn.execute(text("SELECT datname FROM pg_database WHERE datname = ANY(:n)"),
                            {"n": names}).scalars().all()
    assert left == []


def test_ledger_benchmark_prints_every_figure_ratio_and_target(
        backend: str, capsys: pytest.CaptureFixture[str], request: pytest.FixtureRequest) -> None:
    ledger_main(["--sizes", "150,300", "--repeats", "2", "--appends", "8", "--batches", "2",
                 "--batch", "25", "--backends", backend])
    out = capsys.readouterr().out
    found = figures(out)
    labels = [f"{what} @ {size}" for size in (150, 300)
              for what in ("append single", "append single p50", "append single p99",
                           "append batched (25/append)")]
    labels += ["raw single insert + commit", "raw single insert + commit p50"]
    driver = "psycopg" if backend == "postgresql" else "sqlite3"
    labels.append(f"raw {driver} executemany (25/txn)")
    if backend == "postgresql":
        labels.append("raw COPY (25/txn)")
    replayed = [k for k in found if k.startswith("replay (1000/page) @ ")]
    scanned = [k for k in found if k.startswith("raw paged SELECT (1000/page) @ ")]
    assert len(replayed) == len(scanned) == 1, sorted(found)
    assert_positive(found, labels + replayed + scanned)

    # Replay read every event the run wrote (the largest size, plus what was timed there).
    largest = re.search(rf"largest ledger reached: {backend} ([\d,]+) events", out)
    assert largest is not None, out
    reached = int(largest[1].replace(",", ""))
    assert reached > 300
    assert replayed[0] == f"replay (1000/page) @ {reached:,}"
    assert scanned[0] == f"raw paged SELECT (1000/page) @ {reached:,}"

    ratios = re.findall(rf"^    ratio (.+?)\s+{NUMBER}$", out, re.MULTILINE)
    assert len(ratios) == (4 if backend == "postgresql" else 3), out
    assert all(_value(v) > 0 for _, v in ratios), ratios
    assert re.search(r"what bounds single append p50 @ 300: \d", out)
    targets = re.findall(r"reached .+: (met|MISSED)$", out, re.MULTILINE)
    assert len(targets) == (3 if backend == "postgresql" else 2), out
    if backend == "postgresql":
        _scratch_database_gone(out, request.getfixturevalue("pg_admin"))


def test_orchestration_benchmark_prints_the_overhead_per_action(
        backend: str, capsys: pytest.CaptureFixture[str], request: pytest.FixtureRequest) -> None:
    orchestration_main(["--episodes", "1", "--repeats", "1", "--backends", backend])
    out = capsys.readouterr().out
    assert "outcomes PASS 1" in out, out
    assert_positive(figures(out), ["orchestration overhead per action p50",
                                   "orchestration overhead per action p95",
                                   "overhead p95 excluding Scan (measures maps)",
                                   "whole action incl. device p50"])
    rows = {m[1]: int(m[2]) for m in re.finditer(r"^    (\S+)\s+(\d+)\s+[\d.]+", out,
                                                   re.MULTILINE)}
    assert {"Look", "Scan", "Sort", "all"} <= set(rows), out
    assert rows["all"] == sum(n for kind, n in rows.items() if kind != "all")
    assert re.search(r"orchestration p95 <= 20 ms per action \(\w+\)\s+reached [\d.,]+ ms: "
                     r"(met|MISSED)$", out, re.MULTILINE), out
    if backend == "postgresql":
        _scratch_database_gone(out, request.getfixturevalue("pg_admin"))
