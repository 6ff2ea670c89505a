"""Request bodies over the limit get 413 problem+json, declared or streamed, over real HTTP.

A tiny FastAPI app with the project's problem handlers and `BodySizeLimit` is served by uvicorn on
a loopback port: one route reads the raw body (left alone, an oversized stream would end in the
catch-all 500), one takes a pydantic body (FastAPI would answer 400). The last test puts the
middleware in front of the real app, whose specification route reads its own body.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from fastapi import FastAPI, Request
from pydantic import BaseModel

from app.api import problems
from app.api.app import create_app
from app.api.limits import BodySizeLimit
from app.bootstrap import Settings, bootstrap
from tests.factories import SPECS
from tests.http import issue_key, serving

LIMIT = 1_000


class Note(BaseModel):
    """A body FastAPI parses itself."""

    text: str


@pytest.fixture(scope="module")
def calls() -> list[str]:
    """Which handlers ran, in order."""
    return []


@pytest.fixture(scope="module")
def client(calls: list[str]) -> Iterator[httpx.Client]:
    """The tiny app behind a BodySizeLimit of LIMIT bytes."""
    app = FastAPI()
    problems.install(app)

    @app.post("/raw")
    async def raw(request: Request) -> dict[str, int]:
        calls.append("raw")
        return {"bytes": len(await request.body())}

    @app.post("/note")
    def note(body: Note) -> dict[str, int]:
        calls.append("note")
        return {"chars": len(body.text)}

    @app.get("/ping")
    def ping() -> dict[str, str]:
        calls.append("ping")
        return {"status": "ok"}

    app.add_middleware(BodySizeLimit, max_bytes=LIMIT)
    with serving(app) as c:
        yield c


def chunks(total: int, size: int = 100) -> Iterator[bytes]:
    """`total` bytes in chunks of `size`: httpx sends a generator chunked, with no length."""
    sent = 0
    while sent < total:
        piece = min(size, total - sent)
        sent += piece
        yield b"x" * piece


def assert_too_large(r: httpx.Response) -> None:
    assert r.status_code == 413, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    body = r.json()
    assert body["status"] == 413 and body["type"] == "urn:frame:problem:too-large"
    assert str(LIMIT) in body["detail"]


def test_a_body_at_the_limit_reaches_the_handler_whole(client: httpx.Client) -> None:
    assert client.post("/raw", content=b"x" * LIMIT).json() == {"bytes": LIMIT}
    assert client.post("/raw", content=chunks(LIMIT)).json() == {"bytes": LIMIT}
    text = "y" * (LIMIT - len('{"text":""}'))
    assert client.post("/note", json={"text": text}).json() == {"chars": len(text)}
    assert client.get("/ping").json() == {"status": "ok"}


def test_a_declared_length_over_the_limit_is_refused_before_the_app_runs(
        client: httpx.Client, calls: list[str]) -> None:
    before = len(calls)
    assert_too_large(client.post("/raw", content=b"x" * (LIMIT + 1)))
    assert_too_large(client.post("/note", json={"text": "y" * 5 * LIMIT}))
    assert calls[before:] == []


def test_a_streamed_body_is_refused_when_its_count_passes_the_limit(
        client: httpx.Client, calls: list[str]) -> None:
    before = len(calls)
    r = client.post("/raw", content=chunks(20 * LIMIT))
    assert "content-length" not in r.request.headers
    assert_too_large(r)
    assert_too_large(client.post("/note", content=chunks(LIMIT + 1),
                                 headers={"content-type": "application/json"}))
    assert calls[before:] == ["raw"]      # /note's body never parsed, so its handler never ran


def test_the_connection_serves_the_next_request_after_a_refusal(client: httpx.Client) -> None:
    assert_too_large(client.post("/raw", content=chunks(3 * LIMIT)))
    assert client.post("/raw", content=b"ok").json() == {"bytes": 2}


def test_a_negative_limit_is_a_configuration_error() -> None:
    with pytest.raises(ValueError, match="max_bytes"):
        BodySizeLimit(FastAPI(), max_bytes=-1)


def test_the_real_app_behind_the_limit_refuses_big_bodies_and_serves_the_rest(
        tmp_path: Path) -> None:
    container = bootstrap(Settings(data_dir=tmp_path))
    app = create_app(container)
    app.add_middleware(BodySizeLimit, max_bytes=20_000)
    spec = (SPECS / "cube-l1.yaml").read_bytes()
    yaml = {"authorization": f"Bearer {issue_key(container)}", "content-type": "application/yaml"}
    try:
        with serving(app) as c:
            assert len(spec) <= 20_000 and c.post("/v1/specifications", content=spec,
                                                  headers=yaml).status_code == 201
            r = c.post("/v1/specifications", content=spec + b"#" * 20_000, headers=yaml)
            assert r.status_code == 413 and r.json()["type"] == "urn:frame:problem:too-large"
            r = c.post("/v1/specifications", content=chunks(20_001), headers=yaml)
            assert r.status_code == 413 and r.json()["instance"] == "/v1/specifications"
            r = c.post("/v1/work-orders", content=chunks(20_001),
                       headers={"content-type": "application/json"})
            assert r.status_code == 413, "the limit applies before authentication"
            assert c.get("/healthz").json() == {"status": "ok"}
    finally:
        container.close()


def test_the_service_installs_the_limit_from_its_settings(tmp_path: Path) -> None:
    container = bootstrap(Settings(data_dir=tmp_path, max_request_bytes=2_500_000))
    try:
        with serving(create_app(container)) as c:
            r = c.post("/v1/specifications", content=b"x" * 2_600_000,
                       headers={"content-type": "application/yaml"})
            assert r.status_code == 413 and r.json()["type"] == "urn:frame:problem:too-large"
            assert r.headers["content-type"].startswith("application/problem+json")
            small = c.post("/v1/specifications", content=b"x" * 2_400_000,
                           headers={"content-type": "application/yaml"})
            assert small.status_code == 401         # under the limit: the route's own checks
    finally:
        container.close()
