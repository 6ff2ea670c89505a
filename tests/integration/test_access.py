"""API keys: issued once, stored hashed, revocable; mutations record the acting key id."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from typer.testing import CliRunner

from app.access import ACCESS_STREAM, LOCAL_OPERATOR, AccessService, KeyInvalid, KeyNotFound
from app.bootstrap import Container, Settings, bootstrap
from app.catalog import SPEC_STREAM_PREFIX
from app.cli import cli
from app.ledger import Ledger
from app.service import episode_id_for, stream_of
from tests.factories import SPECS
from tests.http import issue_key, serve_in_thread


@pytest.fixture
def container(tmp_path: Path, ledger_url: str) -> Iterator[Container]:
    c = bootstrap(Settings(data_dir=tmp_path, database_url=ledger_url))
    yield c
    c.close()


def test_a_key_is_shown_once_and_only_its_digest_is_stored(ledger: Ledger) -> None:
    access = AccessService(ledger)
    key, token = access.issue(["engineer", "mes"], "line 3 MES", LOCAL_OPERATOR)
    assert key.roles == ("mes", "engineer")                  # canonical order, de-duplicated
    secret = token.split("_", 2)[2]
    stored = json.dumps([r.payload for r in ledger.read_stream(ACCESS_STREAM)])
    assert secret not in stored and token not in stored
    assert hashlib.sha256(secret.encode()).hexdigest() in stored
    principal = access.authenticate(token)
    assert principal is not None and principal.key_id == key.key_id
    assert principal.roles == ("mes", "engineer")


def test_a_ledger_with_keys_verifies(tmp_path: Path, ledger: Ledger) -> None:
    from app.ledger import FileBlobStore

    access = AccessService(ledger)
    key, _ = access.issue(["admin"], "ops", LOCAL_OPERATOR)
    access.revoke(key.key_id, LOCAL_OPERATOR)
    result = ledger.verify(FileBlobStore(tmp_path / "blobs"))
    assert result.ok, result.problems       # a key's digest is not a blob reference


@pytest.mark.parametrize("bad", ["", "Bearer x", "frame_0123456789abcdef_short",
                                 "frame_zz23456789abcdef_" + "a" * 43])
def test_malformed_tokens_are_refused(ledger: Ledger, bad: str) -> None:
    AccessService(ledger).issue(["mes"], "m", LOCAL_OPERATOR)
    assert AccessService(ledger).authenticate(bad) is None


def test_a_wrong_secret_for_a_real_key_id_is_refused(ledger: Ledger) -> None:
    access = AccessService(ledger)
    key, token = access.issue(["mes"], "m", LOCAL_OPERATOR)
    forged = f"frame_{key.key_id}_" + ("A" if token[-1] != "A" else "B") * 43
    assert access.authenticate(forged) is None


def test_revocation_is_seen_by_another_process_view_at_once(ledger: Ledger) -> None:
    mine, theirs = AccessService(ledger), AccessService(ledger)  # e.g. two API replicas
    key, token = mine.issue(["reviewer"], "QA bench", LOCAL_OPERATOR)
    assert theirs.authenticate(token) is not None              # warms their cache
    mine.revoke(key.key_id, "admin-key-1")
    assert theirs.authenticate(token) is None
    revoked = theirs.get(key.key_id)
    assert not revoked.active and revoked.revoked_by == "admin-key-1"
    assert len(ledger.read_stream(ACCESS_STREAM)) == 2
    mine.revoke(key.key_id, "admin-key-1")                      # a second revoke adds nothing
    assert len(ledger.read_stream(ACCESS_STREAM)) == 2


def test_unknown_roles_and_empty_labels_are_refused(ledger: Ledger) -> None:
    access = AccessService(ledger)
    with pytest.raises(KeyInvalid, match="unknown role 'root'"):
        access.issue(["root"], "x", LOCAL_OPERATOR)
    with pytest.raises(KeyInvalid, match="at least one role"):
        access.issue([], "x", LOCAL_OPERATOR)
    with pytest.raises(KeyInvalid, match="label"):
        access.issue(["mes"], "   ", LOCAL_OPERATOR)
    with pytest.raises(KeyNotFound):
        access.revoke("0123456789abcdef", LOCAL_OPERATOR)
    assert ledger.read_stream(ACCESS_STREAM) == []


def test_the_keys_api_issues_lists_and_revokes(container: Container) -> None:
    with serve_in_thread(container, roles=("admin",)) as admin:
        r = admin.post("/v1/keys", json={"roles": ["mes"], "label": "MES line 1"})
        assert r.status_code == 201, r.text
        issued = r.json()
        me = admin.headers["authorization"].split("_")[1]
        assert issued["issued_by"] == me and issued["token"].startswith("frame_")
        mes = httpx.Client(base_url=str(admin.base_url),
                           headers={"authorization": f"Bearer {issued['token']}"})
        assert mes.get("/v1/specifications").status_code == 200
        assert mes.get("/v1/keys").status_code == 403
        listed = admin.get("/v1/keys").json()
        assert all("token" not in k and "secret_digest" not in k for k in listed)
        assert {k["key_id"] for k in listed} >= {issued["key_id"], me}
        r = admin.delete(f"/v1/keys/{issued['key_id']}")
        assert r.status_code == 200 and r.json()["active"] is False
        r = mes.get("/v1/specifications")
        assert r.status_code == 401 and r.headers["www-authenticate"].startswith("Bearer")
        assert r.headers["content-type"].startswith("application/problem+json")
        bad = admin.post("/v1/keys", json={"roles": ["root"], "label": "x"})
        assert bad.status_code == 422 and "roles" in bad.json()["detail"]
        assert admin.delete("/v1/keys/0123456789abcdef").status_code == 404
        mes.close()


def test_mutations_record_the_acting_key(container: Container) -> None:
    mes_token = issue_key(container, ("mes",), "MES")
    with serve_in_thread(container, roles=("engineer",)) as engineer:
        engineer_id = engineer.headers["authorization"].split("_")[1]
        r = engineer.post("/v1/specifications", content=(SPECS / "cube-l1.yaml").read_bytes(),
                          headers={"content-type": "application/yaml"})
        assert r.status_code == 201
        revision = r.json()["revision"]
        order = {"order_id": "WO-ACT-1", "specification": revision,
                 "instruction": "check the bolt pattern", "part_serial": "P-1"}
        assert engineer.post("/v1/work-orders", json=order).status_code == 403
        mes = {"authorization": f"Bearer {mes_token}"}
        assert engineer.post("/v1/work-orders", json=order, headers=mes).status_code == 201
        # the same order from another MES key is the same order, not a conflict
        other = issue_key(container, ("mes",), "MES standby")
        again = engineer.post("/v1/work-orders", json=order,
                              headers={"authorization": f"Bearer {other}"})
        assert again.status_code == 200
    spec_event = container.ledger.read_stream(SPEC_STREAM_PREFIX + revision)[0]
    assert spec_event.payload["registered_by"] == engineer_id
    first = container.ledger.read_stream(stream_of(episode_id_for("WO-ACT-1")))[0]
    assert first.type == "WorkOrderAccepted"
    assert first.payload["accepted_by"] == mes_token.split("_")[1]


def test_frame_keys_cli_creates_lists_and_revokes(tmp_path: Path) -> None:
    runner = CliRunner()
    out = runner.invoke(cli, ["keys", "create", "--role", "admin", "--role", "engineer",
                              "--label", "first admin", "--data-dir", str(tmp_path)])
    assert out.exit_code == 0, out.output
    header, token = out.output.strip().splitlines()
    key_id = header.split()[1]
    assert token.startswith(f"frame_{key_id}_")
    listing = runner.invoke(cli, ["keys", "list", "--data-dir", str(tmp_path)])
    assert key_id in listing.output and "engineer,admin" in listing.output
    assert "active" in listing.output and token.split("_", 2)[2] not in listing.output
    assert runner.invoke(cli, ["keys", "revoke", key_id, "--data-dir", str(tmp_path)]
                         ).exit_code == 0
    listing = runner.invoke(cli, ["keys", "list", "--data-dir", str(tmp_path)])
    assert f"by {LOCAL_OPERATOR}" in listing.output and "revoked" in listing.output
    bad = runner.invoke(cli, ["keys", "create", "--role", "root", "--label", "x",
                              "--data-dir", str(tmp_path)])
    assert bad.exit_code != 0 and "unknown role 'root'" in bad.output
    missing = runner.invoke(cli, ["keys", "revoke", "0123456789abcdef",
                                  "--data-dir", str(tmp_path)])
    assert missing.exit_code == 1
