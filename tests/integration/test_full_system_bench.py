"""`frame bench full-system --quick`: the CI smoke of the headline experiment.

Nine units (one object per tier, three task families) run by all three methods with both
specifications through the production workers; the results folder must hold every episode,
the report with the paper's four panels, the figure and the risk decomposition, and FRAME
must release no false accept.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from app.cli import cli

pytestmark = pytest.mark.slow


def test_quick_full_system_run_writes_a_complete_report(tmp_path: Path) -> None:
    out = tmp_path / "results"
    result = CliRunner().invoke(cli, ["bench", "full-system", "--quick", "--out", str(out),
                                      "--workers", "2"])
    assert result.exit_code == 0, result.output
    records = [json.loads(x) for x in (out / "records.jsonl").read_text().splitlines()]
    assert len(records) == 9 * 3 * 2
    assert {(r["method"], r["spec"]) for r in records} == {
        (m, s) for m in ("frame", "exhaustive", "vlm_direct") for s in ("pass", "fail")}
    frame_fail = [r for r in records if r["method"] == "frame" and r["spec"] == "fail"]
    assert not [r for r in frame_fail if r["category"] == "false_accept"]
    assert all(r["ground_truth"]["verdict"] == "NO-PASS" for r in frame_fail)
    risk = json.loads((out / "risk.json").read_text())
    assert set(risk["methods"]) == {"frame", "exhaustive", "vlm_direct"}
    for m in ("frame", "exhaustive"):
        r = risk["methods"][m]
        assert r["applies"] and r["bound"]["covers_observed"]
    report = (out / "report.md").read_text()
    for heading in ("(a) Paired end-to-end success", "(b) Mean task-to-completion time",
                    "(c) PASS-spec", "(d) FAIL-spec", "risk decomposition",
                    "frame bench full-system --quick"):
        assert heading in report
    assert (out / "full_system.png").stat().st_size > 10_000
