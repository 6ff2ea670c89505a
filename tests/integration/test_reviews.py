"""The manual-review queue and reviewers' dispositions over HTTP, on episodes the cell really ran.

One set of episodes per ledger back-end (SQLite, PostgreSQL), run once for the module with the
in-process cell and served by uvicorn:

    u1, u2, u3, u4   the side views stay ambiguous and the LOOK budget is one round -> UNRESOLVED
    passed           a conforming part                                                -> PASS
    open             accepted, never run
"""

from __future__ import annotations

import threading
import uuid
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import httpx
import pytest

from app.domain.episode.events import Budgets
from app.harness import InProcessCell
from app.reviews import REVIEW_EVENT, review_stream
from app.service import stream_of
from tests.http import issue_key, serve_in_thread

pytestmark = pytest.mark.slow
AMBIGUOUS = {"ambiguous_look_rounds": 99}
ONE_LOOK = Budgets(look_rounds=1, reorients=0)


@dataclass
class Cell:
    """The module's cell, its HTTP client (every role), keys by role and the episodes."""

    cell: InProcessCell
    http: httpx.Client
    keys: dict[str, str]
    episodes: dict[str, str]

    def as_(self, role: str) -> dict[str, str]:
        """Request headers carrying the key of one role."""
        return {"authorization": f"Bearer {self.keys[role]}"}

    def review_events(self, name: str) -> list[Any]:
        """The ledger events of an episode's review stream."""
        return self.cell.container.ledger.read_stream(review_stream(self.episodes[name]))


def key_id(token: str) -> str:
    """The key id inside a `frame_<id>_<secret>` token."""
    return token.split("_")[1]


@pytest.fixture(scope="module")
def ran(module_database_url: str | None,
        tmp_path_factory: pytest.TempPathFactory) -> Iterator[Cell]:
    cell = InProcessCell(tmp_path_factory.mktemp("reviews"), module_database_url)
    episodes = {}
    for name in ("u1", "u2", "u3", "u4"):
        episodes[name] = cell.start(f"WO-{name}", faults=AMBIGUOUS, budgets=ONE_LOOK)
        assert cell.run(episodes[name]).state.outcome == "UNRESOLVED"
    episodes["passed"] = cell.start("WO-passed")
    assert cell.run(episodes["passed"]).state.outcome == "PASS"
    episodes["open"] = cell.start("WO-open")
    keys = {role: issue_key(cell.container, (role,), label=f"{role} key")
            for role in ("mes", "engineer", "reviewer")}
    keys["second-reviewer"] = issue_key(cell.container, ("reviewer",), label="second")
    with serve_in_thread(cell.container) as http:
        yield Cell(cell, http, keys, episodes)
    cell.close()


def problem(r: httpx.Response, status: int, slug: str) -> dict[str, Any]:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    body = dict(r.json())
    assert body["type"] == f"urn:frame:problem:{slug}" and body["status"] == status
    return body


def post(ran: Cell, name: str, body: dict[str, Any], role: str = "reviewer") -> httpx.Response:
    return ran.http.post(f"/v1/episodes/{ran.episodes[name]}/review", json=body,
                         headers=ran.as_(role))


def test_the_queue_lists_closed_unresolved_episodes_without_a_disposition_oldest_first(
        ran: Cell) -> None:
    r = ran.http.get("/v1/reviews", headers=ran.as_("reviewer"))
    assert r.status_code == 200, r.text
    queue = r.json()
    ours = [i for i in queue if i["episode_id"] in ran.episodes.values()]
    reviewed = {n for n in ("u1", "u2", "u3", "u4") if ran.review_events(n)}
    # in any test order: the other tests dispose of u1, u2 and u3, never of u4
    assert [i["episode_id"] for i in ours] == [
        ran.episodes[n] for n in ("u1", "u2", "u3", "u4") if n not in reviewed]
    assert "u4" not in reviewed
    last = ours[-1]
    assert last["order_id"] == "WO-u4" and last["part_serial"] == "P-WO-u4"
    assert last["specification_id"] == "cube-l1" and last["cell"] == "sim"
    assert "LOOK budget exhausted" in last["unresolved_reason"]
    assert "H1-DIA" in last["uncovered"]
    assert last["review_url"] == f"/v1/episodes/{ran.episodes['u4']}/review"
    ages = [i["age_seconds"] for i in ours]
    assert all(a >= 0 for a in ages) and ages == sorted(ages, reverse=True)
    closed = [i["closed_at"] for i in ours]
    assert closed == sorted(closed)


def test_a_reviewer_records_a_disposition_once_as_an_event_in_its_own_stream(
        ran: Cell) -> None:
    episode_version = ran.cell.container.ledger.stream_version(stream_of(ran.episodes["u1"]))
    body = {"disposition": "ACCEPT", "comment": "  H1-H4 measured on the CMM, all in tolerance "}
    r = post(ran, "u1", body)
    assert r.status_code == 201, r.text
    assert r.headers["location"] == f"/v1/episodes/{ran.episodes['u1']}/review"
    stored = r.json()
    assert stored["created"] is True and stored["disposition"] == "ACCEPT"
    assert stored["comment"] == "H1-H4 measured on the CMM, all in tolerance"
    assert stored["reviewed_by"] == key_id(ran.keys["reviewer"])
    assert stored["meaning"].startswith("release as conforming")

    events = ran.review_events("u1")
    assert [e.type for e in events] == [REVIEW_EVENT]
    assert events[0].position == stored["position"]
    assert events[0].payload == {
        "episode_id": ran.episodes["u1"], "disposition": "ACCEPT",
        "comment": "H1-H4 measured on the CMM, all in tolerance",
        "reviewed_by": key_id(ran.keys["reviewer"]), "outcome_reviewed": "UNRESOLVED",
        "unresolved_reason": events[0].payload["unresolved_reason"],
        "episode_version": episode_version}
    # the episode's own stream is exactly what the cell produced
    assert ran.cell.container.ledger.stream_version(
        stream_of(ran.episodes["u1"])) == episode_version

    shown = ran.http.get(f"/v1/episodes/{ran.episodes['u1']}/review", headers=ran.as_("mes"))
    assert shown.status_code == 200 and shown.json() | {"created": True} == stored
    queue = ran.http.get("/v1/reviews").json()
    assert ran.episodes["u1"] not in [i["episode_id"] for i in queue]
    assert ran.episodes["u4"] in [i["episode_id"] for i in queue]   # never disposed of

    again = post(ran, "u1", body)
    assert again.status_code == 200, again.text
    assert again.json() | {"created": True} == stored and again.json()["created"] is False
    assert len(ran.review_events("u1")) == 1


def test_a_different_second_disposition_is_a_conflict_naming_the_first(ran: Cell) -> None:
    first = post(ran, "u2", {"disposition": "REWORK", "comment": "burr on H3, deburr and rescan"})
    assert first.status_code == 201, first.text
    other = post(ran, "u2", {"disposition": "REJECT", "comment": "burr on H3, deburr and rescan"})
    body = problem(other, 409, "review-conflict")
    assert "REWORK" in body["detail"] and key_id(ran.keys["reviewer"]) in body["detail"]
    by_other_key = post(ran, "u2", {"disposition": "REWORK",
                                    "comment": "burr on H3, deburr and rescan"},
                        role="second-reviewer")
    problem(by_other_key, 409, "review-conflict")
    assert len(ran.review_events("u2")) == 1
    assert ran.review_events("u2")[0].payload["disposition"] == "REWORK"


def test_two_reviewers_racing_on_one_part_record_exactly_one_disposition(ran: Cell) -> None:
    answers: dict[str, httpx.Response] = {}
    start = threading.Barrier(2)

    def submit(role: str, disposition: str) -> None:
        start.wait()
        answers[role] = post(ran, "u3", {"disposition": disposition, "comment": "race"}, role)

    threads = [threading.Thread(target=submit, args=a)
               for a in (("reviewer", "ACCEPT"), ("second-reviewer", "REJECT"))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(30)
    assert sorted(r.status_code for r in answers.values()) == [201, 409]
    events = ran.review_events("u3")
    winner = next(role for role, r in answers.items() if r.status_code == 201)
    assert len(events) == 1 and events[0].payload["reviewed_by"] == key_id(ran.keys[winner])


def test_only_a_closed_unresolved_episode_can_be_dispositioned(ran: Cell) -> None:
    body = {"disposition": "ACCEPT", "comment": "checked"}
    passed = problem(post(ran, "passed", body), 409, "review-not-allowed")
    assert "closed PASS, not UNRESOLVED" in passed["detail"]
    still_open = problem(post(ran, "open", body), 409, "review-not-allowed")
    assert "still open" in still_open["detail"]
    unknown = ran.http.post(f"/v1/episodes/{uuid.uuid4()}/review", json=body,
                            headers=ran.as_("reviewer"))
    problem(unknown, 404, "episode-not-found")
    assert not ran.review_events("passed") and not ran.review_events("open")
    queue = {i["episode_id"] for i in ran.http.get("/v1/reviews").json()}
    assert not queue & {ran.episodes["passed"], ran.episodes["open"]}


@pytest.mark.parametrize(("body", "field"), [
    ({"disposition": "SHIP-IT", "comment": "fine"}, "disposition"),
    ({"disposition": "accept", "comment": "fine"}, "disposition"),
    ({"comment": "fine"}, "disposition"),
    ({"disposition": "ACCEPT", "comment": "   "}, "comment"),
    ({"disposition": "ACCEPT"}, "comment"),
    ({"disposition": "ACCEPT", "comment": "x" * 4001}, "comment"),
    ({"disposition": "ACCEPT", "comment": "bad\u0000byte"}, "comment"),
    ({"disposition": "ACCEPT", "comment": "fine", "reviewed_by": "someone-else"}, "reviewed_by"),
])
def test_a_bad_disposition_is_422_naming_the_field_and_records_nothing(
        ran: Cell, body: dict[str, Any], field: str) -> None:
    r = problem(post(ran, "u4", body), 422, "validation-error")
    assert r["errors"][0]["field"] == field and r["detail"].startswith(field)
    assert not ran.review_events("u4")


def test_a_malformed_body_is_a_problem_not_a_server_error(ran: Cell) -> None:
    r = ran.http.post(f"/v1/episodes/{ran.episodes['u4']}/review", content=b"{not json",
                      headers=ran.as_("reviewer") | {"content-type": "application/json"})
    assert 400 <= r.status_code < 500, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    assert not ran.review_events("u4")


def test_an_episode_without_a_disposition_answers_404(ran: Cell) -> None:
    r = ran.http.get(f"/v1/episodes/{ran.episodes['passed']}/review")
    assert "no disposition" in problem(r, 404, "review-not-found")["detail"]
    problem(ran.http.get(f"/v1/episodes/{uuid.uuid4()}/review"), 404, "episode-not-found")


def test_roles_the_queue_is_for_engineers_and_reviewers_a_disposition_for_reviewers(
        ran: Cell) -> None:
    problem(ran.http.get("/v1/reviews", headers=ran.as_("mes")), 403, "forbidden")
    assert ran.http.get("/v1/reviews", headers=ran.as_("engineer")).status_code == 200
    body = {"disposition": "ACCEPT", "comment": "checked"}
    for role in ("engineer", "mes"):
        problem(post(ran, "u4", body, role), 403, "forbidden")
    anonymous = httpx.post(str(ran.http.base_url.join(
        f"/v1/episodes/{ran.episodes['u4']}/review")), json=body)
    problem(anonymous, 401, "unauthenticated")
    assert not ran.review_events("u4")
