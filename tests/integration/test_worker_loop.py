"""The worker loop: failures become recorded outcomes, never lost commands or crashes."""

from __future__ import annotations

from pathlib import Path

from app.domain.episode import events as ev
from app.harness import InProcessCell
from app.ledger import ClaimedCommand
from tests.cell import of_type


def test_a_device_exception_is_recorded_as_action_failed_and_the_episode_recovers(
        tmp_path: Path) -> None:
    cell = InProcessCell(tmp_path)
    try:
        profiler = cell.workers["profiler"]
        real = profiler.handlers["Scan"]
        calls = {"n": 0}

        def flaky(cmd: ClaimedCommand) -> ev.Event:
            calls["n"] += 1
            if calls["n"] == 1:
                raise ConnectionError("profiler controller did not answer")
            return real(cmd)

        profiler.handlers = {"Scan": flaky}
        ep = cell.run(cell.start("WO-F"))
    finally:
        cell.close()
    failed = of_type(ep, ev.ActionFailed)
    assert [f.action for f in failed] == ["Scan"]
    assert "ConnectionError: profiler controller did not answer" in failed[0].error
    assert ep.state.outcome == "PASS"


def test_a_command_redelivered_too_often_is_given_up_as_a_failure(tmp_path: Path) -> None:
    cell = InProcessCell(tmp_path)
    try:
        model = cell.workers["model"]
        model.max_deliveries = 0          # every delivery counts as one too many
        ep_id = cell.start("WO-G")
        model.run_once()
        ep = cell.container.service.read(ep_id)
    finally:
        cell.close()
    failed = of_type(ep, ev.ActionFailed)
    assert failed and "gave up after 0 deliveries" in failed[0].error
    assert ep.state.grounding_attempts == 2       # the episode asked again, within budget
