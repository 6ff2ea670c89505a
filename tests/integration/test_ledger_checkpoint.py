"""Signed checkpoints prove a ledger still extends the head an auditor holds, on both back-ends."""

from __future__ import annotations

import base64
import json
import re
import stat
from collections.abc import Callable
from dataclasses import replace
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pytest
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
from sqlalchemy import Engine
from typer.testing import CliRunner

from app.cli import cli
from app.ledger import Ledger, NewEvent
from app.ledger.checkpoint import (
    SCHEMA,
    Checkpoint,
    CheckpointError,
    generate_key_pair,
    key_id,
    load_private_key,
    load_public_key,
    read_checkpoint,
    take_checkpoint,
    verify_checkpoint,
    write_checkpoint,
)
from tests.conftest import FakeClock
from tests.integration.test_ledger_tamper import execute, recompute_chain

KEY = Ed25519PrivateKey.generate()
OTHER_KEY = Ed25519PrivateKey.generate()


def append(ledger: Ledger, count: int) -> None:
    for _ in range(count):
        version = ledger.stream_version("ep-a")
        ledger.append("ep-a", version, [NewEvent("EvidenceAdmitted", {"record": version + 1})])


def unboxed(text: str) -> str:
    """A CLI error with typer's box and line wrapping removed, whatever the terminal width."""
    return " ".join(re.sub(r"[│╭╮╰╯─]", " ", text).split())


def kinds(ledger: Ledger, checkpoint: Checkpoint) -> list[tuple[int | None, str]]:
    report = verify_checkpoint(ledger, checkpoint, KEY.public_key())
    return [(p.position, p.kind) for p in report.problems]


@pytest.fixture
def filled(ledger: Ledger) -> Ledger:
    """Six events in one stream, positions 1..6."""
    append(ledger, 6)
    return ledger


def test_a_checkpoint_verifies_on_the_untouched_ledger_and_after_more_appends(
    filled: Ledger,
) -> None:
    checkpoint = take_checkpoint(filled, KEY)
    assert (checkpoint.position, checkpoint.key_id) == (6, key_id(KEY.public_key()))
    assert checkpoint.hash == filled.read_all(5, limit=1)[0].hash
    assert verify_checkpoint(filled, checkpoint, KEY.public_key()).ok

    append(filled, 3)
    report = verify_checkpoint(filled, checkpoint, KEY.public_key())

    assert report.ok
    assert report.head_position == 9


def test_the_checkpoint_records_the_heads_time_and_the_ledgers_clock(
    clocked_ledger: Ledger, clock: FakeClock
) -> None:
    append(clocked_ledger, 2)
    clock.advance(60)

    checkpoint = take_checkpoint(clocked_ledger, KEY)

    assert checkpoint.recorded_at == datetime(2030, 1, 1, 12, 0, tzinfo=UTC)
    assert checkpoint.taken_at == datetime(2030, 1, 1, 12, 1, tzinfo=UTC)


def test_plain_verify_cannot_see_a_clean_tail_truncation_but_the_checkpoint_can(
    filled: Ledger, raw_db: Engine
) -> None:
    checkpoint = take_checkpoint(filled, KEY)
    execute(raw_db, "DELETE FROM events WHERE position >= 5")

    # The remaining rows are a perfect chain; only a head held elsewhere shows what is gone.
    assert filled.verify().ok
    report = verify_checkpoint(filled, checkpoint, KEY.public_key())

    assert [(p.position, p.kind) for p in report.problems] == [(5, "truncated")]
    assert "ends at position 4" in report.problems[0].message
    assert "signed position 6" in report.problems[0].message


def test_a_rewrite_before_the_checkpoint_with_every_hash_recomputed_fails_only_with_it(
    filled: Ledger, raw_db: Engine
) -> None:
    checkpoint = take_checkpoint(filled, KEY)
    append(filled, 2)
    execute(raw_db, "UPDATE events SET payload = :p WHERE position = 2", p='{"record":20}')
    recompute_chain(raw_db, 2)
    append(filled, 1)   # the writer goes on chaining onto the forged history

    assert filled.verify().ok
    report = verify_checkpoint(filled, checkpoint, KEY.public_key())

    assert [(p.position, p.kind) for p in report.problems] == [(6, "checkpoint_mismatch")]
    assert "history up to position 6 was rewritten" in report.problems[0].message
    assert checkpoint.hash in report.problems[0].message


def test_a_deleted_checkpoint_event_is_named_at_its_position(
    filled: Ledger, raw_db: Engine
) -> None:
    checkpoint = take_checkpoint(filled, KEY)
    append(filled, 2)
    execute(raw_db, "DELETE FROM events WHERE position = 6")

    problems = kinds(filled, checkpoint)

    assert problems[0] == (6, "position_gap")
    assert (6, "checkpoint_missing") in problems


def test_a_tamper_the_chain_itself_shows_comes_before_the_checkpoint_finding(
    filled: Ledger, raw_db: Engine
) -> None:
    checkpoint = take_checkpoint(filled, KEY)
    execute(raw_db, "UPDATE events SET payload = :p WHERE position = 3", p='{"record":30}')

    assert kinds(filled, checkpoint) == [(3, "hash_mismatch")]


def test_a_checkpoint_signed_by_another_key_is_refused(filled: Ledger) -> None:
    checkpoint = take_checkpoint(filled, OTHER_KEY)

    report = verify_checkpoint(filled, checkpoint, KEY.public_key())

    assert [(p.position, p.kind) for p in report.problems] == [(None, "checkpoint_key")]
    assert key_id(OTHER_KEY.public_key()) in report.problems[0].message
    assert key_id(KEY.public_key()) in report.problems[0].message


def _forge_signature(document: dict[str, Any]) -> None:
    document["signature"] = base64.b64encode(bytes(range(64))).decode("ascii")


def _claim_the_trusted_key(document: dict[str, Any]) -> None:
    document["key_id"] = key_id(KEY.public_key())   # signed by OTHER_KEY, relabelled


@pytest.mark.parametrize(
    ("signer", "edit"),
    [
        pytest.param(KEY, _forge_signature, id="forged-signature"),
        pytest.param(OTHER_KEY, _claim_the_trusted_key, id="relabelled-key-id"),
        pytest.param(KEY, lambda d: d.update(position=3), id="position"),
        pytest.param(KEY, lambda d: d.update(hash="ab" * 32), id="hash"),
        pytest.param(KEY, lambda d: d.update(recorded_at="2020-01-01T00:00:00.000000+00:00"),
                     id="recorded_at"),
        pytest.param(KEY, lambda d: d.update(taken_at="2099-01-01T00:00:00.000000+00:00"),
                     id="taken_at"),
    ],
)
def test_an_edited_or_forged_checkpoint_file_fails_its_signature(
    filled: Ledger, tmp_path: Path, signer: Ed25519PrivateKey,
    edit: Callable[[dict[str, Any]], None],
) -> None:
    path = tmp_path / "checkpoint.json"
    write_checkpoint(take_checkpoint(filled, signer), path)
    document = json.loads(path.read_text())
    edit(document)
    path.write_text(json.dumps(document))

    problems = kinds(filled, read_checkpoint(path))

    assert problems == [(None, "checkpoint_signature")]


def _valid_document(tmp_path: Path) -> dict[str, Any]:
    moment = datetime(2030, 1, 1, 12, tzinfo=UTC)
    unsigned = Checkpoint(6, "ab" * 32, moment, moment, key_id(KEY.public_key()), b"")
    signed = replace(unsigned, signature=KEY.sign(unsigned.signed_bytes()))
    write_checkpoint(signed, tmp_path / "valid.json")
    assert read_checkpoint(tmp_path / "valid.json") == signed
    return dict(json.loads((tmp_path / "valid.json").read_text()))


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: "{not json", "not a JSON document"),
        (lambda d: [d], "not a JSON object"),
        (lambda d: {**d, "schema": "frame-checkpoint/2"}, "schema is 'frame-checkpoint/2'"),
        (lambda d: {k: v for k, v in d.items() if k != "hash"}, "missing fields ['hash']"),
        (lambda d: {**d, "note": "x"}, "unexpected fields ['note']"),
        (lambda d: {**d, "position": "6"}, "position must be a positive integer"),
        (lambda d: {**d, "position": True}, "position must be a positive integer"),
        (lambda d: {**d, "position": 0}, "position must be a positive integer"),
        (lambda d: {**d, "hash": "AB" * 32}, "hash must be 64 lowercase hex digits"),
        (lambda d: {**d, "key_id": "k1"}, "key_id must be 16 lowercase hex digits"),
        (lambda d: {**d, "taken_at": "2030-01-01T12:00:00Z"}, "taken_at must be a UTC timestamp"),
        (lambda d: {**d, "recorded_at": "yesterday"}, "recorded_at must be a UTC timestamp"),
        (lambda d: {**d, "signature": "not base64!"}, "signature must be the base64"),
        (lambda d: {**d, "signature": "AAAA"}, "signature must be the base64"),
    ],
    ids=["not-json", "array", "schema", "missing", "extra", "position-text", "position-bool",
         "position-zero", "hash-case", "key-id", "timestamp-form", "timestamp-text",
         "signature-text", "signature-length"],
)
def test_a_malformed_checkpoint_file_is_refused_naming_file_and_field(
    tmp_path: Path, edit: Callable[[dict[str, Any]], Any], message: str
) -> None:
    path = tmp_path / "checkpoint.json"
    document = edit(_valid_document(tmp_path))
    path.write_text(document if isinstance(document, str) else json.dumps(document))

    with pytest.raises(CheckpointError, match=str(path)) as caught:
        read_checkpoint(path)

    assert message in str(caught.value)


def test_keygen_writes_an_owner_only_private_key_and_never_overwrites(tmp_path: Path) -> None:
    private, public = tmp_path / "signer.pem", tmp_path / "signer.pub.pem"

    kid = generate_key_pair(private, public)

    assert stat.S_IMODE(private.stat().st_mode) == 0o600
    assert key_id(load_private_key(private).public_key()) == kid
    assert key_id(load_public_key(public)) == kid
    before = private.read_bytes()
    with pytest.raises(CheckpointError, match="refusing to overwrite"):
        generate_key_pair(private, tmp_path / "another.pub.pem")
    assert private.read_bytes() == before
    assert not (tmp_path / "another.pub.pem").exists()


def test_a_key_file_of_the_wrong_kind_is_refused(tmp_path: Path) -> None:
    private, public = tmp_path / "k.pem", tmp_path / "k.pub.pem"
    generate_key_pair(private, public)

    with pytest.raises(CheckpointError, match="not a PEM public key"):
        load_public_key(private)
    with pytest.raises(CheckpointError, match="not an unencrypted PEM private key"):
        load_private_key(public)
    with pytest.raises(CheckpointError, match="No such file"):
        load_public_key(tmp_path / "absent.pem")


def test_an_empty_or_tampered_ledger_is_not_signed(ledger: Ledger, raw_db: Engine) -> None:
    with pytest.raises(CheckpointError, match="no events"):
        take_checkpoint(ledger, KEY)
    append(ledger, 3)
    execute(raw_db, "UPDATE events SET payload = :p WHERE position = 2", p='{"record":0}')

    with pytest.raises(CheckpointError, match="position 2 .*refusing to sign"):
        take_checkpoint(ledger, KEY)


def test_the_cli_round_trip_keygen_checkpoint_verify_then_a_truncation(
    filled: Ledger, ledger_url: str, raw_db: Engine, tmp_path: Path
) -> None:
    runner = CliRunner()
    db = ["--data-dir", str(tmp_path / "data"), "--database-url", ledger_url]
    private, public, held = tmp_path / "k.pem", tmp_path / "k.pub.pem", tmp_path / "head.json"
    keys = ["ledger", "keygen", "--private", str(private), "--public", str(public)]
    made = runner.invoke(cli, keys)
    assert made.exit_code == 0, made.output
    kid = key_id(load_public_key(public))
    assert kid in made.stdout

    taken = runner.invoke(cli, ["ledger", "checkpoint", "--key", str(private), "--out", str(held),
                                *db])
    assert taken.exit_code == 0, taken.output
    head = filled.read_all(5, limit=1)[0]
    assert f"checkpoint position 6 hash {head.hash} key {kid}" in taken.stdout
    verify = ["ledger", "verify", *db, "--checkpoint", str(held), "--public-key", str(public)]
    passed = runner.invoke(cli, verify)
    assert passed.exit_code == 0, passed.output
    assert "the ledger extends the checkpoint at position 6" in passed.stdout

    execute(raw_db, "DELETE FROM events WHERE position = 6")
    assert runner.invoke(cli, ["ledger", "verify", *db]).exit_code == 0
    failed = runner.invoke(cli, verify)

    assert failed.exit_code == 1
    assert "PROBLEM [truncated] the ledger was truncated at position 6" in failed.stderr
    assert failed.stderr.splitlines()[-1] == "first bad position: 6"
    again = runner.invoke(cli, keys)
    assert again.exit_code == 2 and "refusing to overwrite" in unboxed(again.stderr)


def test_the_cli_refuses_a_malformed_checkpoint_and_a_lone_checkpoint_option(
    sqlite_database_url: str, tmp_path: Path
) -> None:
    runner = CliRunner()
    generate_key_pair(tmp_path / "k.pem", tmp_path / "k.pub.pem")
    (tmp_path / "head.json").write_text(json.dumps({"schema": SCHEMA}))
    db = ["--data-dir", str(tmp_path / "data"), "--database-url", sqlite_database_url]

    bad = runner.invoke(cli, ["ledger", "verify", *db, "--checkpoint", str(tmp_path / "head.json"),
                              "--public-key", str(tmp_path / "k.pub.pem")])
    lone = runner.invoke(cli, ["ledger", "verify", *db, "--checkpoint",
                               str(tmp_path / "head.json")])

    assert bad.exit_code == 2 and "not a frame-checkpoint/1 checkpoint: missing fields" in unboxed(
        bad.stderr)
    assert lone.exit_code == 2 and "give --checkpoint and --public-key together" \
        in unboxed(lone.stderr)
