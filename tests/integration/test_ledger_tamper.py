"""Tampered rows and blob files are found by `Ledger.verify`, naming the first bad spot.

The matrix at the end runs each kind of tamper through `frame ledger verify --checkpoint`, which
is what an auditor runs: the two cases only a checkpoint can see (a truncated tail, and a rewrite
with every later hash recomputed) are in it.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from cryptography.hazmat.primitives import serialization
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
from sqlalchemy import Engine, text
from typer.testing import CliRunner

from app.cli import cli
from app.ledger import FileBlobStore, Ledger, NewEvent
from app.ledger.canonical import event_hash, parse_utc_iso
from app.ledger.checkpoint import take_checkpoint, write_checkpoint

STREAMS = ["ep-a", "ep-b", "ep-a", "ep-b", "ep-a", "ep-c"]


@pytest.fixture
def filled(ledger: Ledger) -> Ledger:
    """Six events over three streams: positions 1..6, ep-b's first event is position 2."""
    for i, stream in enumerate(STREAMS, start=1):
        event = NewEvent("EvidenceAdmitted", {"record": i, "value_mm": i * 0.125})
        ledger.append(stream, ledger.stream_version(stream), [event])
    assert ledger.verify().ok
    return ledger


def row(raw: Engine, position: int) -> dict[str, Any]:
    with raw.connect() as conn:
        found = conn.execute(text("SELECT * FROM events WHERE position = :p"), {"p": position})
        return dict(found.one()._mapping)


def execute(raw: Engine, sql: str, **params: Any) -> None:
    with raw.begin() as conn:
        conn.execute(text(sql), params)


def insert_row(raw: Engine, values: dict[str, Any]) -> None:
    columns = ", ".join(values)
    execute(raw, f"INSERT INTO events ({columns}) VALUES (:{', :'.join(values)})", **values)


def rehash(values: dict[str, Any]) -> str:
    return event_hash(
        position=values["position"],
        stream_id=values["stream_id"],
        version=values["version"],
        type=values["type"],
        schema_version=values["schema_version"],
        payload=json.loads(values["payload"]),
        recorded_at=parse_utc_iso(values["recorded_at"]),
        idempotency_key=values["idempotency_key"],
        prev_hash=values["prev_hash"],
    )


def recompute_chain(raw: Engine, start: int) -> None:
    """Re-link every event from `start` on, as a forger who can write the database would."""
    with raw.begin() as conn:
        prev = conn.execute(
            text("SELECT hash FROM events WHERE position = :p"), {"p": start - 1}
        ).scalar_one()
        later = conn.execute(
            text("SELECT * FROM events WHERE position >= :p ORDER BY position"), {"p": start}
        ).all()
        for found in later:
            values = {**found._mapping, "prev_hash": prev}
            prev = rehash(values)
            conn.execute(
                text("UPDATE events SET prev_hash = :prev, hash = :h WHERE position = :p"),
                {"prev": values["prev_hash"], "h": prev, "p": values["position"]},
            )


def test_an_edited_payload_is_named_by_position_stream_and_version(
    filled: Ledger, raw_db: Engine
) -> None:
    execute(
        raw_db, "UPDATE events SET payload = :p WHERE position = 4", p='{"record":4,"value_mm":0.4}'
    )

    report = filled.verify()

    assert [(p.position, p.kind) for p in report.problems] == [(4, "hash_mismatch")]
    assert report.problems[0].message == (
        "event at position 4 (stream ep-b, version 2): content hash mismatch"
    )


@pytest.mark.parametrize(
    ("column", "value"),
    [
        ("type", "EvidenceRejected"),
        ("schema_version", 2),
        ("idempotency_key", "cmd-x"),
        ("recorded_at", "2020-01-01T00:00:00.000000+00:00"),
        ("stream_id", "ep-z"),
    ],
)
def test_editing_any_covered_column_breaks_the_content_hash(
    filled: Ledger, raw_db: Engine, column: str, value: object
) -> None:
    execute(raw_db, f"UPDATE events SET {column} = :v WHERE position = 3", v=value)

    report = filled.verify()

    assert report.problems[0].position == 3
    assert report.problems[0].kind == "hash_mismatch"


def test_an_edit_whose_hash_was_recomputed_breaks_the_chain_at_the_next_event(
    filled: Ledger, raw_db: Engine
) -> None:
    forged = {**row(raw_db, 3), "payload": '{"record":3,"value_mm":0.0}'}
    forged["hash"] = rehash(forged)
    execute(
        raw_db,
        "UPDATE events SET payload = :p, hash = :h WHERE position = 3",
        p=forged["payload"],
        h=forged["hash"],
    )

    report = filled.verify()

    assert [(p.position, p.kind) for p in report.problems] == [(4, "chain_broken")]


def test_a_rewrite_with_every_later_hash_recomputed_passes_plain_verify(
    filled: Ledger, raw_db: Engine
) -> None:
    execute(raw_db, "UPDATE events SET payload = :p WHERE position = 3", p='{"record":3}')
    recompute_chain(raw_db, 3)

    # This is what checkpoints are for: see test_ledger_checkpoint.py.
    assert filled.verify().ok
    assert filled.read_all(2, limit=1)[0].payload == {"record": 3}


def test_a_forged_hash_is_named_at_its_position_and_breaks_the_next_link(
    filled: Ledger, raw_db: Engine
) -> None:
    execute(raw_db, "UPDATE events SET hash = :h WHERE position = 4", h="f" * 64)

    report = filled.verify()

    assert [(p.position, p.kind) for p in report.problems] == [
        (4, "hash_mismatch"),
        (5, "chain_broken"),
    ]


def test_a_deleted_row_is_a_position_gap_and_a_broken_chain(filled: Ledger, raw_db: Engine) -> None:
    execute(raw_db, "DELETE FROM events WHERE position = 3")

    report = filled.verify()

    assert report.problems[0].position == 3
    assert report.problems[0].kind == "position_gap"
    assert {(p.position, p.kind) for p in report.problems} >= {
        (4, "chain_broken"),
        (5, "version_gap"),
    }
    assert report.events_checked == 5


def test_a_deletion_hidden_by_renumbering_is_still_found(filled: Ledger, raw_db: Engine) -> None:
    execute(raw_db, "DELETE FROM events WHERE position = 2")
    for position in range(3, 7):
        execute(
            raw_db,
            "UPDATE events SET position = :new WHERE position = :old",
            new=position - 1,
            old=position,
        )

    report = filled.verify()

    assert report.problems[0].position == 2
    assert report.problems[0].kind == "chain_broken"
    assert not any(p.kind == "position_gap" for p in report.problems)


def test_two_swapped_positions_are_found_at_the_first_of_them(
    filled: Ledger, raw_db: Engine
) -> None:
    second, fifth = row(raw_db, 2), row(raw_db, 5)
    execute(raw_db, "DELETE FROM events WHERE position IN (2, 5)")
    insert_row(raw_db, {**fifth, "position": 2})
    insert_row(raw_db, {**second, "position": 5})

    report = filled.verify()

    assert report.problems[0].position == 2
    assert {p.kind for p in report.problems if p.position == 2} >= {"hash_mismatch", "chain_broken"}


def test_an_altered_blob_file_is_named_with_the_event_that_cites_it(
    ledger: Ledger, tmp_path: Path
) -> None:
    blobs = FileBlobStore(tmp_path / "blobs")
    kept = blobs.put(b"height map A")
    altered = blobs.put(b"height map B")
    ledger.append("ep-a", 0, [NewEvent("ScanAcquired", {"raw": {"height_map_sha256": kept}})])
    ledger.append("ep-a", 1, [NewEvent("ScanAcquired", {"height_map_sha256": altered})])
    assert ledger.verify(blobs).ok

    (tmp_path / "blobs" / altered[:2] / altered[2:4] / altered).write_bytes(b"height map C")
    report = ledger.verify(blobs)

    assert [(p.position, p.kind) for p in report.problems] == [(2, "blob_altered")]
    assert altered in report.problems[0].message
    assert report.blobs_checked == 2


def test_a_deleted_blob_file_is_reported_missing(ledger: Ledger, tmp_path: Path) -> None:
    blobs = FileBlobStore(tmp_path / "blobs")
    sha = blobs.put(b"image")
    ledger.append("ep-a", 0, [NewEvent("LookObserved", {"views": [{"image_sha256": sha}]})])

    (tmp_path / "blobs" / sha[:2] / sha[2:4] / sha).unlink()
    report = ledger.verify(blobs)

    assert [(p.position, p.kind) for p in report.problems] == [(1, "blob_missing")]
    assert sha in report.problems[0].message


def test_an_altered_blob_no_event_cites_is_still_reported(ledger: Ledger, tmp_path: Path) -> None:
    blobs = FileBlobStore(tmp_path / "blobs")
    sha = blobs.put(b"orphan")
    (tmp_path / "blobs" / sha[:2] / sha[2:4] / sha).write_bytes(b"changed")

    report = ledger.verify(blobs)

    assert [(p.position, p.kind) for p in report.problems] == [(None, "blob_altered")]


def _mutate_payload(raw: Engine, blobs: Path) -> None:
    execute(raw, "UPDATE events SET payload = :p WHERE position = 4", p='{"record":40}')


def _delete_row(raw: Engine, blobs: Path) -> None:
    execute(raw, "DELETE FROM events WHERE position = 3")


def _reorder_two_positions(raw: Engine, blobs: Path) -> None:
    second, fifth = row(raw, 2), row(raw, 5)
    execute(raw, "DELETE FROM events WHERE position IN (2, 5)")
    insert_row(raw, {**fifth, "position": 2})
    insert_row(raw, {**second, "position": 5})


def _truncate_tail(raw: Engine, blobs: Path) -> None:
    execute(raw, "DELETE FROM events WHERE position >= 5")


def _alter_blob(raw: Engine, blobs: Path) -> None:
    sha = json.loads(row(raw, 3)["payload"])["height_map_sha256"]
    (blobs / sha[:2] / sha[2:4] / sha).write_bytes(b"another height map")


def _forge_hash(raw: Engine, blobs: Path) -> None:
    execute(raw, "UPDATE events SET hash = :h WHERE position = 4", h="0123abcd" * 8)


def _rewrite_with_recomputed_hashes(raw: Engine, blobs: Path) -> None:
    execute(raw, "UPDATE events SET payload = :p WHERE position = 2", p='{"record":20}')
    recompute_chain(raw, 2)


@pytest.mark.parametrize(
    ("tamper", "first_bad", "kind"),
    [
        pytest.param(_mutate_payload, 4, "hash_mismatch", id="mutate-payload"),
        pytest.param(_delete_row, 3, "position_gap", id="delete-row"),
        pytest.param(_reorder_two_positions, 2, "chain_broken", id="reorder-two-positions"),
        pytest.param(_truncate_tail, 5, "truncated", id="truncate-tail"),
        pytest.param(_alter_blob, 3, "blob_altered", id="alter-blob"),
        pytest.param(_forge_hash, 4, "hash_mismatch", id="forge-hash"),
        pytest.param(_rewrite_with_recomputed_hashes, 6, "checkpoint_mismatch",
                     id="rewrite-recomputed-hashes"),
    ],
)
def test_frame_ledger_verify_names_the_first_bad_position_of_every_tamper(
    ledger: Ledger, ledger_url: str, raw_db: Engine, tmp_path: Path,
    tamper: Callable[[Engine, Path], None], first_bad: int, kind: str,
) -> None:
    blobs = FileBlobStore(tmp_path / "blobs")      # the CLI's blob folder under --data-dir
    for i, stream in enumerate(STREAMS, start=1):
        payload: dict[str, Any] = {"record": i}
        if i == 3:
            payload["height_map_sha256"] = blobs.put(b"height map")
        ledger.append(stream, ledger.stream_version(stream), [NewEvent("ScanAcquired", payload)])
    key = Ed25519PrivateKey.generate()
    (tmp_path / "public.pem").write_bytes(key.public_key().public_bytes(
        serialization.Encoding.PEM, serialization.PublicFormat.SubjectPublicKeyInfo))
    write_checkpoint(take_checkpoint(ledger, key), tmp_path / "checkpoint.json")
    args = ["ledger", "verify", "--data-dir", str(tmp_path), "--database-url", ledger_url,
            "--checkpoint", str(tmp_path / "checkpoint.json"),
            "--public-key", str(tmp_path / "public.pem")]
    assert CliRunner().invoke(cli, args).exit_code == 0

    tamper(raw_db, tmp_path / "blobs")
    result = CliRunner().invoke(cli, args)

    assert result.exit_code == 1
    problems = [line for line in result.stderr.splitlines() if line.startswith("PROBLEM")]
    assert problems[0].startswith(f"PROBLEM [{kind}]")
    assert re.search(rf"\bpositions? {first_bad}\b", problems[0])
    assert result.stderr.splitlines()[-1] == f"first bad position: {first_bad}"
