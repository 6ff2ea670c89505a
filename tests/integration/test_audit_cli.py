"""`frame ledger verify` and `frame replay` on a real episode, untouched and tampered."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from sqlalchemy import create_engine, text

from tests.cell import InProcessCell

pytestmark = pytest.mark.slow


def frame(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "app", *args], capture_output=True, text=True,
                          timeout=120)


@pytest.fixture
def finished(tmp_path: Path, ledger_url: str) -> tuple[Path, str, str]:
    cell = InProcessCell(tmp_path, ledger_url)
    try:
        episode = cell.start("WO-AUDIT")
        assert cell.run(episode).state.outcome == "PASS"
    finally:
        cell.close()
    return tmp_path, ledger_url, episode


def test_untouched_episode_verifies_and_replays_without_divergence(finished) -> None:  # type: ignore[no-untyped-def]
    data, url, episode = finished
    verify = frame("ledger", "verify", "--data-dir", str(data), "--database-url", url)
    assert verify.returncode == 0, verify.stderr
    assert "no tampering found" in verify.stdout
    rep = frame("replay", episode, "--data-dir", str(data), "--database-url", url)
    assert rep.returncode == 0, rep.stderr
    assert " 0 divergence(s); outcome PASS" in rep.stdout


def test_an_edited_evidence_value_fails_verify_and_replay(finished) -> None:  # type: ignore[no-untyped-def]
    data, url, episode = finished
    engine = create_engine(url)
    with engine.begin() as conn:
        pos, payload = conn.execute(text(
            "SELECT position, payload FROM events WHERE type = 'EvidenceAdmitted' "
            "ORDER BY position LIMIT 1")).one()
        doc = json.loads(payload)
        doc["value_mm"] = round(doc["value_mm"] - 0.2, 6)
        conn.execute(text("UPDATE events SET payload = :p WHERE position = :n"),
                     {"p": json.dumps(doc), "n": pos})
    engine.dispose()
    verify = frame("ledger", "verify", "--data-dir", str(data), "--database-url", url)
    assert verify.returncode == 1
    assert f"position {pos}" in verify.stderr
    rep = frame("replay", episode, "--data-dir", str(data), "--database-url", url)
    assert rep.returncode == 1 and "EvidenceAdmitted.value_mm" in rep.stderr


def test_an_altered_height_map_blob_fails_verify(finished) -> None:  # type: ignore[no-untyped-def]
    data, url, _ = finished
    blobs = sorted(p for p in (data / "blobs").rglob("*") if p.is_file())
    scan = max(blobs, key=lambda p: p.stat().st_size)      # the largest blob is a height map
    raw = bytearray(scan.read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    scan.write_bytes(bytes(raw))
    verify = frame("ledger", "verify", "--data-dir", str(data), "--database-url", url)
    assert verify.returncode == 1
    assert scan.name in verify.stderr
