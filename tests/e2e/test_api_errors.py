"""Bad input gets a problem detail naming what is wrong, and changes nothing stored."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
import yaml

from app.bootstrap import Settings, bootstrap
from app.ledger import Ledger
from tests.factories import SPECS, spec_document
from tests.http import serve_in_thread

Client = httpx.Client


@pytest.fixture
def api(tmp_path: Path, ledger_url: str) -> Iterator[Client]:
    container = bootstrap(Settings(data_dir=tmp_path, database_url=ledger_url))
    with serve_in_thread(container) as client:
        client.ledger = container.ledger  # type: ignore[attr-defined]
        yield client
    container.close()


def head(api: Client) -> int:
    ledger: Ledger = api.ledger  # type: ignore[attr-defined]
    events = ledger.read_all(0, limit=100_000)
    return events[-1].position if events else 0


def order(rev: str, **over: object) -> dict:
    return {"order_id": "WO-9", "specification": rev, "instruction": "check the bolt pattern",
            "part_serial": "P-9", **over}


def register(api: Client) -> str:
    r = api.post("/v1/specifications", content=(SPECS / "cube-l1.yaml").read_bytes(),
                 headers={"content-type": "application/yaml"})
    assert r.status_code == 201
    return str(r.json()["revision"])


def assert_problem(r, status: int, field: str | None = None) -> dict:  # type: ignore[no-untyped-def]
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    body = r.json()
    assert body["status"] == status and body["type"].startswith("urn:frame:problem:")
    if field is not None:
        assert field in body["detail"]
        assert any(e["field"] == field for e in body.get("errors", [])), body
    return dict(body)


def test_invalid_specification_names_path_and_stores_nothing(api: Client) -> None:
    doc = spec_document()
    doc["concepts"][0]["requirements"].append("H9-DIA")
    before = head(api)
    body = assert_problem(api.post("/v1/specifications", json=doc), 422,
                          "concepts[0].requirements[2]")
    assert body["errors"][0]["identifier"] == "H9-DIA"
    assert_problem(api.post("/v1/specifications", content=b"regions: [unclosed",
                            headers={"content-type": "application/yaml"}), 400)
    assert_problem(api.post("/v1/specifications", content=b"{nope",
                            headers={"content-type": "application/json"}), 400)
    assert head(api) == before
    assert api.get("/v1/specifications").json() == []


def test_specification_upload_is_idempotent_on_content(api: Client) -> None:
    rev = register(api)
    r = api.post("/v1/specifications", json=yaml.safe_load((SPECS / "cube-l1.yaml").read_text()))
    assert r.status_code == 200 and r.json()["revision"] == rev and r.json()["created"] is False
    got = api.get(f"/v1/specifications/{rev}").json()
    assert got["document"]["id"] == "cube-l1" and got["revision"] == rev
    assert_problem(api.get("/v1/specifications/" + "0" * 64), 404)


def test_malformed_work_orders_name_the_field_and_store_nothing(api: Client) -> None:
    rev = register(api)
    before = head(api)
    bad = order(rev)
    del bad["instruction"]
    assert_problem(api.post("/v1/work-orders", json=bad), 422, "instruction")
    assert_problem(api.post("/v1/work-orders", json=order(rev, order_id="bad id!")), 422,
                   "order_id")
    assert_problem(api.post("/v1/work-orders", json=order("f" * 64)), 422, "specification")
    assert_problem(api.post("/v1/work-orders", json=order(rev, budgets={"look_rounds": 0})),
                   422, "budgets.look_rounds")
    assert_problem(api.post("/v1/work-orders", json=order(rev, method="guess")), 422, "method")
    assert_problem(api.post("/v1/work-orders", content=b"[1,2",
                            headers={"content-type": "application/json"}), 422)
    assert head(api) == before


def test_a_work_order_names_the_method_its_episode_runs(api: Client) -> None:
    rev = register(api)
    r = api.post("/v1/work-orders", json=order(rev, method="exhaustive"))
    assert r.status_code == 201, r.text
    events = api.get(f"{r.json()['episode_url']}/events").json()
    accepted = next(e for e in events if e["type"] == "WorkOrderAccepted")
    assert accepted["payload"]["method"] == "exhaustive"
    r = api.post("/v1/work-orders", json=order(rev, order_id="WO-10"))
    events = api.get(f"{r.json()['episode_url']}/events").json()
    assert events[0]["payload"]["method"] == "frame"


def test_same_order_twice_is_one_episode_and_a_changed_reuse_conflicts(api: Client) -> None:
    rev = register(api)
    first = api.post("/v1/work-orders", json=order(rev))
    second = api.post("/v1/work-orders", json=order(rev))
    assert (first.status_code, second.status_code) == (201, 200)
    assert first.json()["episode_id"] == second.json()["episode_id"]
    episode = first.json()["episode_id"]
    events_before = api.get(f"/v1/episodes/{episode}/events").json()
    assert_problem(api.post("/v1/work-orders", json=order(rev, instruction="other")), 409)
    assert api.get(f"/v1/episodes/{episode}/events").json() == events_before
    assert len(api.get("/v1/episodes").json()) == 1
    assert_problem(api.get("/v1/episodes/nope"), 404)


def test_an_unreachable_ledger_answers_503_with_a_problem(tmp_path: Path) -> None:
    url = "postgresql+psycopg://postgres@127.0.0.1:1/none?connect_timeout=1"
    container = bootstrap(Settings(data_dir=tmp_path, database_url=url))
    # the ledger connects lazily: the app starts, and each request finds the database down
    with serve_in_thread(container, roles=()) as client:   # no key can be issued: db is down
        key = "frame_" + "0" * 16 + "_" + "x" * 43            # well-formed, so it is looked up
        r = client.post("/v1/work-orders", json=order("a" * 64),
                        headers={"authorization": f"Bearer {key}"})
        body = assert_problem(r, 503)
        assert r.headers["retry-after"] == "5" and "nothing was stored" in body["detail"]


def test_a_method_a_route_does_not_have_is_405_naming_the_allowed_ones(api: Client) -> None:
    r = api.request("TRACE", "/healthz")
    assert r.status_code == 405
    assert r.headers["content-type"].startswith("application/problem+json")
    assert r.headers["allow"] == "GET"


def test_a_non_finite_number_in_a_specification_is_a_422_and_stores_nothing(api: Client) -> None:
    doc = spec_document()
    doc["requirements"][0]["nominal_mm"] = float("nan")
    before = head(api)
    r = api.post("/v1/specifications", content=yaml.safe_dump(doc),
                 headers={"content-type": "application/yaml"})
    assert r.status_code == 422, r.text
    assert "requirements" in r.text and "finite" in r.text
    assert head(api) == before


def test_the_openapi_document_describes_errors_as_the_api_sends_them(api: Client) -> None:
    doc = api.get("/openapi.json").json()
    problem = doc["components"]["schemas"]["ProblemDetails"]
    assert {"type", "title", "status", "detail", "instance"} <= set(problem["required"])
    assert "HTTPValidationError" not in doc["components"]["schemas"]
    post = doc["paths"]["/v1/work-orders"]["post"]["responses"]
    for status in ("422", "4XX", "503"):
        assert list(post[status]["content"]) == ["application/problem+json"], status
    r = api.post("/v1/work-orders", json={"order_id": ""})
    assert r.status_code == 422
    assert r.headers["content-type"].startswith("application/problem+json")
    assert set(problem["required"]) <= set(r.json())


@pytest.mark.parametrize("field, value", [("instruction", "verify\x00 the bolts"),
                                          ("cell", "cell\x1b[2J")])
def test_a_control_character_in_a_work_order_is_refused_naming_the_field(
        api: Client, field: str, value: str) -> None:
    rev = api.post("/v1/specifications", content=(SPECS / "cube-l1.yaml").read_bytes(),
                   headers={"content-type": "application/yaml"}).json()["revision"]
    order = {"order_id": "WO-CTRL", "specification": rev, "part_serial": "P-1",
             "instruction": "verify the bolt pattern", field: value}
    before = head(api)
    r = api.post("/v1/work-orders", json=order)
    assert r.status_code == 422, r.text
    assert field in r.text and "control character" in r.text
    assert head(api) == before
