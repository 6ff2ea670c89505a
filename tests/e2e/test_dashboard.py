"""Acceptance: the dashboard driven by a real headless Chromium against the running service.

One service for the module (API + workers as OS processes, SQLite ledger, sim actions at 30 % of
their modelled time so an episode is observably running) and one browser. The module posts an
order whose part the cell cannot identify within one LOOK round (UNRESOLVED, for the review
queue); the live-timeline test posts its own conforming part and watches it to PASS. The report
page's screenshot is saved to tests/artifacts/dashboard-episode-report.png.
"""

from __future__ import annotations

import re
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

import httpx
import pytest
from playwright.sync_api import Browser, BrowserContext, Page, expect, sync_playwright

from app.ledger import Ledger
from app.reviews import REVIEW_EVENT, review_stream
from app.sim.world import SimFaults
from tests.e2e.conftest import RunningService, _start

pytestmark = pytest.mark.slow
ARTIFACTS = Path(__file__).resolve().parent.parent / "artifacts"
SCREENSHOT = ARTIFACTS / "dashboard-episode-report.png"
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run", "--disable-quic"]
INSTRUCTION = "Verify the bolt pattern is ready for assembly"


@dataclass
class Desk:
    """The running service, its keys and the orders the module posted."""

    svc: RunningService
    http: httpx.Client
    revision: str
    desk_key: str         # engineer + reviewer: the quality desk
    mes_key: str
    episodes: dict[str, str]

    def order(self, order_id: str, serial: str, **extra: Any) -> str:
        """Post a work order; returns its episode id."""
        r = self.http.post("/v1/work-orders", json={
            "order_id": order_id, "specification": self.revision, "instruction": INSTRUCTION,
            "part_serial": serial, **extra})
        assert r.status_code == 201, r.text
        return str(r.json()["episode_id"])


def key_id(token: str) -> str:
    """The key id inside a `frame_<id>_<secret>` token."""
    return token.split("_")[1]


@pytest.fixture(scope="module")
def desk(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Desk]:
    tmp = tmp_path_factory.mktemp("dashboard")
    with contextmanager(_start)(tmp, f"sqlite:///{tmp / 'ledger.sqlite'}", 0.3) as svc:
        svc.place("U-1", faults=SimFaults(ambiguous_look_rounds=99))
        svc.place("U-2", faults=SimFaults(ambiguous_look_rounds=99))
        with svc.client() as http:
            d = Desk(svc, http, svc.register(http, "cube-l1"),
                     svc.issue_key("engineer", "reviewer", label="quality desk"),
                     svc.issue_key("mes", label="line MES"), {})
            for name, serial in (("unresolved", "U-1"), ("unresolved-2", "U-2")):
                d.episodes[name] = d.order(f"WO-{serial}", serial,
                                           budgets={"look_rounds": 1, "reorients": 0})
            yield d


@pytest.fixture(scope="module")
def browser() -> Iterator[Browser]:
    with sync_playwright() as pw:
        chromium = pw.chromium.launch(executable_path="/usr/bin/chromium", headless=True,
                                      args=CHROMIUM_ARGS)
        yield chromium
        chromium.close()


@pytest.fixture
def context(browser: Browser) -> Iterator[BrowserContext]:
    ctx = browser.new_context(viewport={"width": 1280, "height": 900})
    ctx.set_default_timeout(20_000)
    yield ctx
    ctx.close()


@pytest.fixture
def page(context: BrowserContext) -> Page:
    return context.new_page()


def sign_in(page: Page, desk: Desk, token: str, path: str = "/ui/") -> None:
    page.goto(f"{desk.svc.base}/ui/login?next={path}")
    page.fill("#token", token)
    page.click("button[type=submit]")
    page.wait_for_load_state()


def closed(desk: Desk, name: str) -> dict[str, Any]:
    return desk.svc.wait_closed(desk.http, desk.episodes[name], timeout=120)


def test_without_a_key_pages_redirect_to_sign_in_and_a_wrong_key_gets_the_form_again(
        desk: Desk, page: Page) -> None:
    with httpx.Client(base_url=desk.svc.base) as anonymous:
        for path in ("/ui/", "/ui/reviews", "/ui/specifications",
                     f"/ui/episodes/{desk.episodes['unresolved']}"):
            r = anonymous.get(path)
            assert r.status_code == 303 and r.headers["location"] == f"/ui/login?next={path}"
        timeline = anonymous.get(f"/ui/episodes/{desk.episodes['unresolved']}/timeline")
        assert timeline.status_code == 401
        assert timeline.headers["content-type"].startswith("application/problem+json")

    page.goto(f"{desk.svc.base}/ui/reviews")
    assert page.url == f"{desk.svc.base}/ui/login?next=/ui/reviews"
    page.fill("#token", "frame_0000000000000000_" + "x" * 43)
    with page.expect_response(re.compile(r"/ui/login$")) as answer:
        page.click("button[type=submit]")
    assert answer.value.status == 401
    expect(page.get_by_role("alert")).to_contain_text("not accepted")
    assert not [c for c in page.context.cookies() if c["name"] == "frame_key"]


def test_a_key_without_the_dashboard_role_gets_the_403_page(desk: Desk, page: Page) -> None:
    sign_in(page, desk, desk.mes_key)
    cookie = next(c for c in page.context.cookies() if c["name"] == "frame_key")
    assert cookie["httpOnly"] and cookie["sameSite"] == "Strict" and cookie["path"] == "/"
    response = page.goto(f"{desk.svc.base}/ui/")
    assert response is not None and response.status == 403
    expect(page.locator("h1")).to_have_text("403 · Role not permitted")
    expect(page.get_by_role("alert")).to_contain_text(f"key {key_id(desk.mes_key)} has mes")
    page.get_by_role("button", name="Sign in with another key").click()
    assert page.url.startswith(f"{desk.svc.base}/ui/login")


def test_the_episode_page_follows_a_running_episode_to_its_verdict_and_report(
        desk: Desk, page: Page) -> None:
    desk.svc.place("P-1")
    episode = desk.episodes["passing"] = desk.order("WO-P-1", "P-1")
    sign_in(page, desk, desk.desk_key, f"/ui/episodes/{episode}")
    assert page.url == f"{desk.svc.base}/ui/episodes/{episode}"
    page.evaluate("window.__not_reloaded = true")
    rows = page.locator("#timeline tbody tr")
    first = rows.count()
    expect(page.locator("#outcome")).to_have_text("running")
    expect(page.locator("#report-pending")).to_have_text("Report available when the episode "
                                                         "closes.")
    deadline = time.monotonic() + 60
    while rows.count() <= first and time.monotonic() < deadline:
        page.wait_for_timeout(250)
    assert rows.count() > first, "the timeline did not grow while the episode ran"
    assert desk.http.get(f"/v1/episodes/{episode}").json()["closed"] is False, (
        "the episode closed before the page saw it run; the live view was not exercised")

    expect(page.locator("#outcome")).to_have_text("PASS", timeout=120_000)
    expect(page.locator("#outcome")).to_have_class(re.compile(r"\bPASS\b"))
    assert page.evaluate("window.__not_reloaded") is True
    stored = desk.http.get(f"/v1/episodes/{episode}/events").json()
    expect(rows).to_have_count(len(stored))
    expect(rows.last.locator("td.type")).to_have_text("EpisodeClosed")
    expect(page.locator("#sorted")).to_have_text("pass")

    report = page.frame_locator("#report")
    expect(report.locator("#verdict")).to_contain_text("PASS", timeout=60_000)
    page.wait_for_function(
        "document.getElementById('report').getBoundingClientRect().height > 600")
    ARTIFACTS.mkdir(exist_ok=True)
    SCREENSHOT.unlink(missing_ok=True)
    page.screenshot(path=str(SCREENSHOT), full_page=True)
    assert SCREENSHOT.stat().st_size > 20_000
    assert SCREENSHOT.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_episode_list_filters_by_outcome_cell_specification_and_date(
        desk: Desk, page: Page) -> None:
    closed(desk, "unresolved")
    sign_in(page, desk, desk.desk_key)
    row = page.locator(f"tr[data-episode='{desk.episodes['unresolved']}']")
    expect(row).to_contain_text("WO-U-1")

    page.select_option("select[name=outcome]", "UNRESOLVED")
    page.select_option("select[name=cell]", "sim")
    page.select_option("select[name=spec]", "cube-l1")
    today = datetime.now(UTC).date()
    page.fill("input[name=from]", (today - timedelta(days=1)).isoformat())
    page.fill("input[name=to]", today.isoformat())
    page.get_by_role("button", name="Filter").click()
    page.wait_for_url(re.compile(r"outcome=UNRESOLVED"))
    expect(row).to_be_visible()
    badges = page.locator("#episodes tbody .badge")
    assert badges.count() >= 1
    assert set(badges.all_inner_texts()) == {"UNRESOLVED"}
    # the review column: "waiting", or the disposition when the reviewer test ran first
    review = desk.http.get(f"/v1/episodes/{desk.episodes['unresolved']}/review")
    shown = "waiting" if review.status_code == 404 else review.json()["disposition"]
    expect(row.locator("td").last).to_have_text(shown)

    page.select_option("select[name=outcome]", "PASS")
    page.get_by_role("button", name="Filter").click()
    page.wait_for_url(re.compile(r"outcome=PASS"))
    expect(row).to_have_count(0)
    assert set(page.locator("#episodes tbody .badge").all_inner_texts()) <= {"PASS"}

    page.goto(f"{desk.svc.base}/ui/?from={(today + timedelta(days=1)).isoformat()}")
    expect(page.locator("#episodes tbody")).to_contain_text("No episode matches")
    response = page.goto(f"{desk.svc.base}/ui/?from=2026-02-30")
    assert response is not None and response.status == 422
    expect(page.get_by_role("alert")).to_contain_text("from: '2026-02-30' is not a date")


def test_a_reviewer_dispositions_the_unresolved_part_from_the_queue(
        desk: Desk, page: Page) -> None:
    episode = desk.episodes["unresolved"]
    assert closed(desk, "unresolved")["outcome"] == "UNRESOLVED"
    sign_in(page, desk, desk.desk_key, "/ui/reviews")
    item = page.locator(f"div.queue-item[data-episode='{episode}']")
    expect(item).to_contain_text("LOOK budget exhausted")
    item.locator("select[name=disposition]").select_option("REJECT")
    item.locator("textarea[name=comment]").fill("H5 burr confirmed under the microscope; scrap")
    item.locator("button[type=submit]").click()
    page.wait_for_url(re.compile(r"/ui/reviews\?recorded="))
    expect(page.get_by_role("status")).to_contain_text(
        f"Disposition REJECT recorded for episode {episode} by key {key_id(desk.desk_key)}")
    expect(item).to_have_count(0)
    expect(page.locator("#recent tbody tr").first).to_contain_text("REJECT")

    review = desk.http.get(f"/v1/episodes/{episode}/review").json()
    assert review["disposition"] == "REJECT"
    assert review["reviewed_by"] == key_id(desk.desk_key)
    assert review["comment"] == "H5 burr confirmed under the microscope; scrap"
    queue = desk.http.get("/v1/reviews").json()
    assert episode not in [i["episode_id"] for i in queue]
    ledger = Ledger(desk.svc.database_url, create_schema=False)
    try:
        events = ledger.read_stream(review_stream(episode))
    finally:
        ledger.dispose()
    assert [e.type for e in events] == [REVIEW_EVENT]
    assert events[0].payload["reviewed_by"] == key_id(desk.desk_key)

    page.goto(f"{desk.svc.base}/ui/episodes/{episode}")
    expect(page.locator("#disposition")).to_contain_text("REJECT")
    expect(page.locator("#outcome")).to_have_text("UNRESOLVED")


def test_the_specification_catalogue_lists_the_revision_and_links_its_document(
        desk: Desk, page: Page) -> None:
    sign_in(page, desk, desk.desk_key, "/ui/specifications")
    row = page.locator(f"#specifications tr[data-revision='{desk.revision}']")
    expect(row).to_contain_text("cube-l1")
    expect(row.locator("td").nth(4)).to_have_text(re.compile(r"^\d{4}-\d\d-\d\d \d\d:\d\d:\d\d$"))
    link = row.locator(f"a[href='/v1/specifications/{desk.revision}']")
    with page.expect_response(re.compile(f"/v1/specifications/{desk.revision}$")) as answer:
        link.click()
    assert answer.value.status == 200
    assert answer.value.json()["revision"] == desk.revision


def cookie_client(desk: Desk, token: str | None = None) -> httpx.Client:
    """A plain HTTP client holding the dashboard cookie, as a browser would (no bearer)."""
    cookies = {"frame_key": token or desk.desk_key}
    return httpx.Client(base_url=desk.svc.base, cookies=cookies, timeout=30)


def test_sign_in_redirects_only_within_the_dashboard_and_sign_out_forgets_the_key(
        desk: Desk) -> None:
    with httpx.Client(base_url=desk.svc.base) as http:
        for target in ("https://evil.example/ui/", "//evil.example/ui/", "/v1/keys", "/ui\\x"):
            r = http.post("/ui/login", data={"token": desk.desk_key, "next": target})
            assert r.status_code == 303 and r.headers["location"] == "/ui/", target
        r = http.post("/ui/login", data={"token": desk.desk_key, "next": "/ui/reviews"})
        assert r.status_code == 303 and r.headers["location"] == "/ui/reviews"
        cookie = r.headers["set-cookie"].lower()
        assert "httponly" in cookie and "samesite=strict" in cookie and "path=/" in cookie
        empty = http.post("/ui/login", data={"token": "  "})
        assert empty.status_code == 401 and "enter an API key" in empty.text
    with cookie_client(desk) as http:
        out = http.post("/ui/logout")
        assert out.status_code == 303 and out.headers["location"] == "/ui/login"
        assert re.search(r'frame_key="?"?;.*max-age=0', out.headers["set-cookie"].lower())


def test_the_review_form_refuses_other_sites_other_roles_and_bad_input_recording_nothing(
        desk: Desk) -> None:
    episode = desk.episodes["unresolved-2"]
    closed(desk, "unresolved-2")
    good = {"disposition": "ACCEPT", "comment": "all holes gauged by hand"}
    with cookie_client(desk) as http:
        foreign = http.post(f"/ui/reviews/{episode}", data=good,
                            headers={"origin": "http://evil.example"})
        assert foreign.status_code == 403 and "Cross-site form refused" in foreign.text
        bad = http.post(f"/ui/reviews/{episode}", data={"disposition": "SHIP",
                                                        "comment": "kept <b>this</b>"})
        assert bad.status_code == 422
        assert "disposition: &#39;SHIP&#39; is not one of ACCEPT" in bad.text
        assert "kept &lt;b&gt;this&lt;/b&gt;</textarea>" in bad.text
        blank = http.post(f"/ui/reviews/{episode}", data={"disposition": "ACCEPT"})
        assert blank.status_code == 422 and "comment: a comment is required" in blank.text
        ghost = http.post("/ui/reviews/00000000-0000-0000-0000-000000000000", data=good)
        assert ghost.status_code == 404 and "No such episode" in ghost.text
    engineer = desk.svc.issue_key("engineer", label="engineer only")
    with cookie_client(desk, engineer) as http:
        queue = http.get("/ui/reviews")
        assert queue.status_code == 200 and "no reviewer role" in queue.text
        assert f'action="/ui/reviews/{episode}"' not in queue.text
        refused = http.post(f"/ui/reviews/{episode}", data=good)
        assert refused.status_code == 403 and "needs a key with role reviewer" in refused.text
    assert desk.http.get(f"/v1/episodes/{episode}/review").status_code == 404
    assert episode in [i["episode_id"] for i in desk.http.get("/v1/reviews").json()]


def test_the_timeline_poll_answers_only_what_is_new_and_unknown_episodes_are_404(
        desk: Desk) -> None:
    episode = desk.episodes["unresolved"]
    version = len(desk.http.get(f"/v1/episodes/{episode}/events").json())
    with cookie_client(desk) as http:
        everything = http.get(f"/ui/episodes/{episode}/timeline").json()
        assert [e["version"] for e in everything["events"]] == list(range(1, version + 1))
        assert everything["closed"] is True and everything["outcome"] == "UNRESOLVED"
        assert everything["events"][0]["type"] == "WorkOrderAccepted"
        assert "order WO-U-1" in everything["events"][0]["summary"]
        nothing = http.get(f"/ui/episodes/{episode}/timeline?after_version={version}").json()
        assert nothing["events"] == [] and nothing["version"] == version
        bad = http.get(f"/ui/episodes/{episode}/timeline?after_version=-1")
        assert bad.status_code == 422 and bad.json()["errors"][0]["field"] == "query.after_version"
        ghost = "00000000-0000-0000-0000-000000000000"
        page = http.get(f"/ui/episodes/{ghost}")
        assert page.status_code == 404 and "No such episode" in page.text
        assert page.headers["content-type"].startswith("text/html")
        poll = http.get(f"/ui/episodes/{ghost}/timeline")
        assert poll.status_code == 404
        assert poll.headers["content-type"].startswith("application/problem+json")
