"""Every endpoint with every role and with no key: nothing is reachable by a role that should not
reach it, and nothing but the probes, the sign-in page and the API description without a key.

The table below is the contract, written out by hand: a route the app serves that is not in it
fails the test, so a new endpoint cannot ship without someone deciding who may call it.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from fastapi.routing import APIRoute

from app.access import ROLES
from app.api.app import create_app
from app.bootstrap import Container, Settings, bootstrap
from tests.http import issue_key, serve_in_thread

PUBLIC = "public"
M, E, R, A = "mes", "engineer", "reviewer", "admin"
READERS = {M, E, R}

EXPECTED: dict[tuple[str, str], set[str] | str] = {
    ("GET", "/healthz"): PUBLIC,
    ("GET", "/readyz"): PUBLIC,
    ("GET", "/openapi.json"): PUBLIC,
    ("GET", "/docs"): PUBLIC,
    ("GET", "/docs/oauth2-redirect"): PUBLIC,
    ("GET", "/redoc"): PUBLIC,
    ("GET", "/ui/login"): PUBLIC,
    ("POST", "/ui/login"): PUBLIC,
    ("POST", "/v1/specifications"): {E},
    ("GET", "/v1/specifications"): READERS,
    ("GET", "/v1/specifications/{revision}"): READERS,
    ("POST", "/v1/work-orders"): {M},
    ("GET", "/v1/work-orders/{mes_order_id:path}"): READERS,
    ("GET", "/v1/episodes"): READERS,
    ("GET", "/v1/episodes/{episode_id}"): READERS,
    ("GET", "/v1/episodes/{episode_id}/events"): {E},
    ("GET", "/v1/episodes/{episode_id}/callbacks"): READERS,
    ("GET", "/v1/episodes/{episode_id}/report"): READERS,
    ("GET", "/v1/episodes/{episode_id}/report.html"): READERS,
    ("GET", "/v1/episodes/{episode_id}/report.pdf"): READERS,
    ("GET", "/v1/episodes/{episode_id}/report.qif"): READERS,
    ("GET", "/v1/episodes/{episode_id}/plots/{name}.{fmt}"): READERS,
    ("GET", "/v1/episodes/{episode_id}/review"): READERS,
    ("POST", "/v1/episodes/{episode_id}/review"): {R},
    ("GET", "/v1/reviews"): {E, R},
    ("PUT", "/v1/episodes/{episode_id}/ground-truth"): {E},
    ("GET", "/v1/episodes/{episode_id}/ground-truth"): {E},
    ("GET", "/v1/risk"): {E},
    ("POST", "/v1/keys"): {A},
    ("GET", "/v1/keys"): {A},
    ("DELETE", "/v1/keys/{key_id}"): {A},
    ("GET", "/metrics"): {E, A},
    ("GET", "/ui/"): {E, R},
    ("GET", "/ui/episodes/{episode_id}"): {E, R},
    ("GET", "/ui/episodes/{episode_id}/timeline"): {E, R},
    ("GET", "/ui/reviews"): {E, R},
    ("POST", "/ui/reviews/{episode_id}"): {R},
    ("GET", "/ui/specifications"): {E, R},
    ("GET", "/ui/logout"): {M, E, R, A},
    ("POST", "/ui/logout"): {M, E, R, A},
}

# Values for path parameters: well-formed, naming nothing that exists (a permitted caller then
# gets a 404 or 422, which still shows it got past the key check).
PARAMS = {"revision": "a" * 64, "mes_order_id:path": "WO-NOPE", "episode_id":
          "00000000-0000-5000-8000-000000000000", "key_id": "0123456789abcdef",
          "name": "deviation", "fmt": "svg"}


def served_routes() -> set[tuple[str, str]]:
    """(method, path) of every route the app serves, read off the app itself."""
    app = create_app(bootstrap(Settings(data_dir=Path("/nonexistent-not-opened"))))
    found: set[tuple[str, str]] = set()

    def walk(routes: list) -> None:  # type: ignore[type-arg]
        for r in routes:
            inner = getattr(r, "original_router", None)
            if inner is not None:
                walk(inner.routes)
            elif isinstance(r, APIRoute) or hasattr(r, "methods"):
                found.update((m, r.path) for m in r.methods if m != "HEAD")
    walk(app.routes)
    return found


def concrete(path: str) -> str:
    return re.sub(r"\{([^}]+)\}", lambda m: PARAMS[m.group(1)], path)


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[httpx.Client,
                                                                      Container, dict[str, str]]]:
    folder = tmp_path_factory.mktemp("roles")
    container = bootstrap(Settings(data_dir=folder,
                                   database_url=f"sqlite:///{folder / 'ledger.sqlite'}"))
    tokens = {role: issue_key(container, (role,), f"only {role}") for role in ROLES}
    with serve_in_thread(container, roles=()) as client:
        yield client, container, tokens
    container.close()


def call(client: httpx.Client, method: str, path: str, token: str | None) -> httpx.Response:
    headers = {"authorization": f"Bearer {token}"} if token else {}
    if path.startswith("/ui/") and method == "POST":
        headers["origin"] = str(client.base_url).rstrip("/")
    body = {} if method in ("POST", "PUT") else None
    return client.request(method, concrete(path), headers=headers, json=body,
                          follow_redirects=False)


def test_the_table_covers_exactly_the_routes_the_app_serves() -> None:
    served = served_routes()
    assert served - EXPECTED.keys() == set(), "routes nobody decided the roles of"
    assert EXPECTED.keys() - served == set(), "the table names routes the app no longer has"


@pytest.mark.parametrize("route", sorted(EXPECTED), ids=lambda r: f"{r[0]} {r[1]}")
def test_every_role_and_no_key(api: tuple[httpx.Client, Container, dict[str, str]],
                               route: tuple[str, str]) -> None:
    client, _, tokens = api
    method, path = route
    allowed = EXPECTED[route]
    anonymous = call(client, method, path, None)
    if allowed == PUBLIC:            # (a sign-in with no key is answered by the form, 401)
        assert anonymous.status_code != 403, anonymous.text
        if anonymous.status_code == 401:
            assert path == "/ui/login" and "Sign in" in anonymous.text
        return
    if path.startswith("/ui/") and not path.endswith("/timeline"):
        # pages send a browser to the sign-in form; the timeline is the pages' JSON feed
        assert anonymous.status_code == 303, anonymous.text
        assert anonymous.headers["location"].startswith("/ui/login")
    else:
        assert anonymous.status_code == 401, anonymous.text
        assert anonymous.headers["content-type"].startswith("application/problem+json")
    forged = call(client, method, path, "frame_" + "0" * 16 + "_" + "x" * 43)
    assert forged.status_code in (401, 303)
    for role in ROLES:
        r = call(client, method, path, tokens[role])
        if role in allowed:
            assert r.status_code not in (401, 403), (role, r.status_code, r.text[:300])
            assert r.status_code < 500, (role, r.status_code, r.text[:300])
        else:
            assert r.status_code == 403, (role, r.status_code, r.text[:300])


def test_a_revoked_key_reaches_nothing(api: tuple[httpx.Client, Container,
                                                  dict[str, str]]) -> None:
    client, container, _ = api
    token = issue_key(container, tuple(ROLES), "everything, briefly")
    assert call(client, "GET", "/v1/episodes", token).status_code == 200
    from app.access import LOCAL_OPERATOR, AccessService
    AccessService(container.ledger).revoke(token.split("_")[1], LOCAL_OPERATOR)
    for method, path in sorted(EXPECTED):
        if EXPECTED[(method, path)] == PUBLIC:
            continue
        r = call(client, method, path, token)
        assert r.status_code in (401, 303), (method, path, r.status_code)
