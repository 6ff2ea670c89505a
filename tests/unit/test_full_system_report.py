"""The full-system tables and time models, on hand-made episode records."""

from __future__ import annotations

from typing import Any

import pytest

from app.benchmark.report import mean_times, outcomes, paired_success
from app.benchmark.timing import (
    ANALYSIS_S_PER_SCAN,
    PREPARATION_S,
    autonomous_seconds,
    manual_seconds,
)


def rec(unit: str, method: str, spec: str, category: str, tier: str = "L1",
        time_s: float = 10.0, manual_s: float = 500.0) -> dict[str, Any]:
    return {"unit": unit, "method": method, "spec": spec, "category": category, "tier": tier,
            "success": category in ("correct_pass", "correct_fail"), "time_s": time_s,
            "manual_s": manual_s}


RECORDS = [
    rec("u1", "frame", "pass", "correct_pass"), rec("u1", "frame", "fail", "correct_fail"),
    rec("u2", "frame", "pass", "correct_pass", "L2", 30.0, 700.0),
    rec("u2", "frame", "fail", "unresolved", "L2", 900.0, 700.0),
    rec("u1", "vlm_direct", "pass", "unsupported_pass"),
    rec("u1", "vlm_direct", "fail", "false_accept"),
    rec("u2", "vlm_direct", "pass", "correct_pass", "L2"),
    rec("u2", "vlm_direct", "fail", "correct_fail", "L2"),
]


def test_a_pair_succeeds_only_when_both_its_episodes_do() -> None:
    table = paired_success(RECORDS, ("frame", "vlm_direct"))
    assert table["frame"] == {"L1": (1, 1), "L2": (0, 1), "all": (1, 2)}
    assert table["vlm_direct"] == {"L1": (0, 1), "L2": (1, 1), "all": (1, 2)}


def test_outcome_tables_count_each_category_of_their_specification() -> None:
    fail = outcomes(RECORDS, ("frame", "vlm_direct"), "fail")
    assert fail["frame"] == {"correct_fail": 1, "unsupported_fail": 0, "false_accept": 0,
                             "unresolved": 1}
    assert fail["vlm_direct"]["false_accept"] == 1
    assert outcomes(RECORDS, ("vlm_direct",), "pass")["vlm_direct"]["unsupported_pass"] == 1


def test_mean_times_charge_what_the_records_say_and_count_manual_once_per_unit() -> None:
    times = mean_times(RECORDS, ("frame", "vlm_direct"))
    assert times["frame"]["L2"] == pytest.approx((30.0 + 900.0) / 2)
    assert times["manual"] == {"L1": 500.0, "L2": 700.0, "all": 600.0}


def test_autonomous_time_sums_durations_and_analysis_and_charges_the_timeout() -> None:
    events = [("ActionDispatched", {}), ("LookObserved", {"duration_s": 2.0}),
              ("ScanAcquired", {"duration_s": 5.5}), ("PartSorted", {"duration_s": 8.0})]
    want = PREPARATION_S["frame"] + 2.0 + 5.5 + ANALYSIS_S_PER_SCAN + 8.0
    assert autonomous_seconds("frame", events, "PASS", 900.0) == pytest.approx(want)
    assert autonomous_seconds("frame", events, "UNRESOLVED", 900.0) == 900.0
    assert autonomous_seconds("frame", events, None, 900.0) == 900.0


def test_manual_reference_grows_with_characteristics_and_faces() -> None:
    one = manual_seconds(1, 1)
    assert manual_seconds(2, 1) > one and manual_seconds(1, 2) > one
