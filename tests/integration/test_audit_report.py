"""The audit report in JSON, HTML, PDF and QIF, with its plots, from real episodes in the sim cell.

One PASS episode whose first scan was Z-clipped (so it has rejected attempts with failure codes)
and one NO-PASS episode are run once for the module; the reproducibility test runs its own on
SQLite and PostgreSQL and reads it back through a fresh container.
"""

from __future__ import annotations

import json
import re
import zlib
from collections.abc import Iterator
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any

import lxml.html
import pytest
from typer.testing import CliRunner

from app.bootstrap import Settings, bootstrap
from app.cli import cli
from app.domain.episode import events as ev
from app.domain.spec import SpecIndex
from app.reports.audit import MAX_DISPLAY_PX, AuditReport, audit_report, render_plots
from app.reports.html import render_html
from app.reports.pdf import render_pdf
from app.reports.plots import deviation_rows, height_map_figure
from app.service import Episode
from tests.cell import InProcessCell
from tests.http import serve_in_thread
from tests.qif import assert_valid_qif

pytestmark = pytest.mark.slow


@dataclass(frozen=True)
class Run:
    """A finished episode, its specification index and its audit report."""

    ep: Episode
    index: SpecIndex
    report: AuditReport


@pytest.fixture(scope="module")
def cell(tmp_path_factory: pytest.TempPathFactory) -> Iterator[InProcessCell]:
    c = InProcessCell(tmp_path_factory.mktemp("audit"))
    yield c
    c.close()


def _run(cell: InProcessCell, order_id: str, **kwargs: Any) -> Run:
    ep = cell.run(cell.start(order_id, **kwargs))
    assert ep.state.order is not None
    index = cell.container.catalog.index(ep.state.order.specification)
    return Run(ep, index, audit_report(index, ep, cell.container.service.load_scans))


@pytest.fixture(scope="module")
def reacquired(cell: InProcessCell) -> Run:
    """PASS, after the first scan of face_A was Z-clipped and reacquired."""
    run = _run(cell, "WO-AUDIT-Z", faults={"z_offset_mm": -3.0})
    assert run.ep.state.outcome == "PASS"
    return run


@pytest.fixture(scope="module")
def no_pass(cell: InProcessCell) -> Run:
    """NO-PASS: the nonconforming specimen (H2 undersized, H5 too deep)."""
    run = _run(cell, "WO-AUDIT-NC", specimen="nonconforming")
    assert run.ep.state.outcome == "NO-PASS"
    return run


@pytest.fixture(scope="module")
def no_pass_forms(no_pass: Run) -> dict[str, bytes]:
    """The NO-PASS report rendered once, to compare the routes' and the CLI's output with."""
    return {"html": render_html(no_pass.report), "pdf": render_pdf(no_pass.report)}


def _rows(run: Run) -> dict[str, dict[str, Any]]:
    return {q["id"]: q for q in run.report.data["requirements"]}


# ---- a small PDF reader: pages, and their text through each font's ToUnicode map ----------

_OBJ = re.compile(rb"(\d+) 0 obj\s(.*?)endobj", re.S)


def _stream(body: bytes) -> bytes:
    """The decoded stream of an object, cut at its /Length (compressed bytes may hold \\r)."""
    m = re.search(rb"/Length (\d+)(.*?)stream\r?\n", body, re.S)
    assert m, "object has no stream"
    data = body[m.end():m.end() + int(m.group(1))]
    return zlib.decompress(data) if b"/FlateDecode" in body[:m.end()] else data


def _cmap(data: bytes) -> dict[int, str]:
    out: dict[int, str] = {}
    for block in re.findall(rb"beginbfchar(.*?)endbfchar", data, re.S):
        for src, dst in re.findall(rb"<([0-9A-Fa-f]+)>\s*<([0-9A-Fa-f]+)>", block):
            out[int(src, 16)] = bytes.fromhex(dst.decode()).decode("utf-16-be")
    for block in re.findall(rb"beginbfrange(.*?)endbfrange", data, re.S):
        for lo, hi, dst in re.findall(rb"<([0-9A-Fa-f]+)>\s*<([0-9A-Fa-f]+)>\s*<([0-9A-Fa-f]+)>",
                                      block):
            start = int(dst, 16)
            for k, code in enumerate(range(int(lo, 16), int(hi, 16) + 1)):
                out[code] = chr(start + k)
    return out


def _literal(raw: bytes) -> bytes:
    out, i = bytearray(), 0
    while i < len(raw):
        c = raw[i]
        if c == 0x5C:                                  # backslash escape
            nxt = raw[i + 1:i + 2]
            if nxt.isdigit():
                digits = re.match(rb"[0-7]{1,3}", raw[i + 1:i + 4])
                assert digits
                out.append(int(digits.group(0), 8))
                i += 1 + len(digits.group(0))
                continue
            out += {b"n": b"\n", b"r": b"\r", b"t": b"\t", b"b": b"\b", b"f": b"\f"}.get(
                nxt, nxt)
            i += 2
            continue
        out.append(c)
        i += 1
    return bytes(out)


def pdf_pages(pdf: bytes) -> list[str]:
    """The text of each page, in page order."""
    objects = {int(n): body for n, body in _OBJ.findall(pdf)}
    fonts: dict[bytes, dict[int, str]] = {}
    for body in objects.values():
        for name, ref in re.findall(rb"/(F\d+) (\d+) 0 R", body):
            to_unicode = re.search(rb"/ToUnicode (\d+) 0 R", objects[int(ref)])
            if to_unicode:
                fonts[name] = _cmap(_stream(objects[int(to_unicode.group(1))]))
    tree = next(body for body in objects.values() if re.search(rb"/Type /Pages\b", body))
    kids = re.search(rb"/Kids \[(.*?)\]", tree, re.S)
    assert kids, "no page tree"
    pages = []
    for ref in re.findall(rb"(\d+) 0 R", kids.group(1)):
        contents = re.search(rb"/Contents (\d+) 0 R", objects[int(ref)])
        assert contents
        data, font, text = _stream(objects[int(contents.group(1))]), b"", []
        for token in re.finditer(rb"/(F\d+) [\d.]+ Tf|\(((?:\\.|[^\\)])*)\)|\bET\b", data,
                                 re.S):
            if token.group(1):
                font = token.group(1)
            elif token.group(2) is None:           # end of a text object: a new line
                text.append("\n")
            else:
                raw, cmap = _literal(token.group(2)), fonts.get(font, {})
                text.append("".join(cmap.get(int.from_bytes(raw[k:k + 2], "big"), "?")
                                    for k in range(0, len(raw) - 1, 2)))
        pages.append("".join(text))
    return pages


# ---- the model -------------------------------------------------------------------------------


def test_report_names_the_work_order_authority_and_ledger_range(cell: InProcessCell,
                                                                reacquired: Run) -> None:
    data, ep = reacquired.report.data, reacquired.ep
    wo = data["work_order"]
    assert (wo["order_id"], wo["method"], wo["cell"]) == ("WO-AUDIT-Z", "frame", "sim")
    assert "accepted_by" in wo and wo["specification"] == reacquired.index.revision
    assert data["authority"] == {
        "outcome": "PASS", "authorized_by": "deterministic-evaluator", "deterministic": True,
        "description": data["verdict"]["authority"]}
    stored = cell.container.ledger.read_stream(f"episode-{ep.episode_id}")
    led = data["ledger"]
    assert (led["first_position"], led["last_position"]) == (stored[0].position,
                                                             stored[-1].position)
    assert led["chain_head_hash"] == stored[-1].hash and led["events"] == len(stored)
    assert led["first_prev_hash"] == stored[0].prev_hash
    assert datetime.fromisoformat(led["last_recorded_at"]) == stored[-1].recorded_at


def test_timeline_and_correspondence_have_durations_outcomes_scores_and_margins(
        reacquired: Run) -> None:
    data = reacquired.report.data
    scans = [t for t in data["timeline"] if t["kind"] in ("SCAN", "REACQUIRE")]
    assert [t["result"] for t in scans] == ["REACQUIRE", "ADMITTED", "ADMITTED"]
    assert any(f.startswith("Z_CLIPPED") for f in scans[0]["failures"])
    assert all(t["duration_s"] > 0 for t in scans)
    assert [t["kind"] for t in data["timeline"]][-1] == "SORT"
    assert data["timeline"][-1]["result"] == "sorted to pass"
    assert data["total_duration_s"] == pytest.approx(
        sum(t["duration_s"] for t in data["timeline"]))
    released = [c for c in data["correspondence"] if c["decision"] == "CorrespondenceReleased"]
    assert released, "a PASS needs released correspondence"
    keys = {"kind", "round", "configuration", "score", "margin", "runner_up", "released",
            "reason"}
    assert all(keys <= set(c) for c in data["correspondence"])
    for c in released:
        assert c["released"] and 0 < c["margin"] <= c["score"] <= 1
        assert c["runner_up"] == c["top"][1][0]


def test_rejected_attempts_keep_their_failure_codes(reacquired: Run) -> None:
    rows = _rows(reacquired)
    first, second = rows["H1-DIA"]["attempts"]
    assert not first["admissible"] and first["diagnosis"] == "REACQUIRE"
    assert "Z_CLIPPED_BELOW" in first["failures"]
    assert second["admissible"] and second["failures"] == []
    assert rows["H1-DIA"]["rejected_failures"] == sorted(first["failures"])
    assert rows["H1-DIA"]["evidence"]["scan_command_id"] == second["scan_command_id"]


# ---- plots -----------------------------------------------------------------------------------


def test_a_nonconforming_requirement_bar_lies_beyond_its_band(no_pass: Run) -> None:
    rows = {r.requirement: r for r in deviation_rows(no_pass.report.data)}
    spec = no_pass.index.requirements
    for rid in ("H2-DIA", "H5-DEPTH"):
        row, req = rows[rid], spec[rid]
        assert row.status == "NONCONFORMING" and row.beyond_band
        assert req.nominal_mm is not None and req.tolerance_mm is not None
        assert row.normalized == pytest.approx(
            (row.measured_mm - req.nominal_mm) / req.tolerance_mm)
        assert abs(row.normalized) > 1
    assert rows["H2-DIA"].normalized < -1 < 1 < rows["H5-DEPTH"].normalized
    upper = rows["A-FLAT"]
    assert upper.kind == "upper_limit" and upper.band == (0.0, 1.0)
    assert upper.normalized == pytest.approx(upper.measured_mm / spec["A-FLAT"].upper_limit_mm)
    conforming = [r for r in rows.values() if r.status == "CONFORMING"]
    assert conforming and not any(r.beyond_band for r in conforming)
    assert no_pass.report.data["plots"]["deviations"] == [r.as_dict() for r in rows.values()]


def test_height_map_plot_draws_fitted_holes_at_their_nominal_positions(no_pass: Run) -> None:
    views = {v.data["region"]: v for v in no_pass.report.scans}
    assert set(views) == {"face_A", "face_B"}
    features = no_pass.index.features
    for view in views.values():
        assert view.image is not None and max(view.image.shape) <= MAX_DISPLAY_PX
        assert view.data["drf"]["valid"]
        holes = [f for f in view.data["features"] if f["type"] == "hole"]
        assert holes
        for f in holes:
            spec = features[f["feature_id"]]
            assert f["fitted"] is not None, f["feature_id"]
            cu, cv = f["fitted"]["center_drf_mm"]
            # the DRF is built from the part's edges: basic locations within 0.1 mm
            assert abs(cu - spec.center_u_mm) < 0.1 and abs(cv - spec.center_v_mm) < 0.1
            assert spec.diameter_mm is not None
            assert abs(2 * f["fitted"]["radius_mm"] - spec.diameter_mm) < 0.2
        # the plot draws exactly those fitted outlines, in the scan frame
        ax = height_map_figure(view).axes[0]
        drawn = [line.get_xydata().tolist() for line in ax.get_lines()]
        for f in holes:
            assert f["fitted"]["outline_scan_mm"] in drawn
    h2 = next(f for f in views["face_A"].data["features"] if f["feature_id"] == "H2")
    assert set(h2["requirements"]) == {"H2-DIA", "H2-POS"}
    # the undersized H2 is drawn at its measured diameter, which the evidence recorded
    measured = _rows(no_pass)["H2-DIA"]["measured_mm"]
    assert 2 * h2["fitted"]["radius_mm"] == pytest.approx(measured, abs=1e-6)


def test_plots_render_identically(no_pass: Run) -> None:
    first = render_plots(no_pass.report, "svg")
    assert set(first) == set(no_pass.report.plot_names())
    assert first == render_plots(no_pass.report, "svg")
    assert all(svg.lstrip().startswith(b"<?xml") and b"<svg" in svg for svg in first.values())


# ---- HTML and PDF ----------------------------------------------------------------------------


def _limit_text(q: dict[str, Any]) -> str:
    if q["upper_limit_mm"] is not None:
        return f"≤ {q['upper_limit_mm']:.4f}"
    return f"{q['nominal_mm']:.4f} ± {q['tolerance_mm']:.4f}"


@pytest.mark.parametrize("which", ["reacquired", "no_pass"])
def test_html_shows_verdict_requirements_failure_codes_revision_and_chain_head(
        which: str, request: pytest.FixtureRequest) -> None:
    run: Run = request.getfixturevalue(which)
    data = run.report.data
    page = render_html(run.report)
    doc = lxml.html.fromstring(page)
    verdict = doc.get_element_by_id("verdict").text_content()
    assert data["outcome"] in verdict and "deterministic-evaluator" in verdict
    for q in data["requirements"]:
        cells = [c.text_content().strip() for c in doc.get_element_by_id(f"req-{q['id']}")]
        assert cells[0] == q["id"]
        assert f"{q['measured_mm']:.4f}" in cells and _limit_text(q) in cells
        assert q["status"] in cells
        for a in q["attempts"]:
            for code in a["failures"]:
                assert code in cells[-1]
    text = doc.text_content()
    assert data["specification"]["revision"] in text
    # how the instruction was read: every selecting span, with the lexicon revision
    grounding = data["scope"]["grounding"]
    assert grounding["grounder"] == "embedded-v2" and grounding["lexicon"] in text
    assert {s["span"] for s in grounding["spans"]} == {"bolt pattern", "ready for assembly"}
    scope_text = doc.get_element_by_id("scope").text_content()
    for s in grounding["spans"]:
        assert f"“{s['span']}”" in scope_text and ", ".join(s["targets"]) in scope_text
    assert data["ledger"]["chain_head_hash"] in doc.find(".//footer").text_content()
    for rid in data["verdict"]["nonconforming"]:
        assert "NONCONFORMING" in doc.get_element_by_id(f"req-{rid}").text_content()
    # self-contained: nothing is fetched from anywhere
    for el in doc.iter():
        for attr in ("src", "href"):
            value = el.get(attr)
            if value is not None:
                assert value.startswith("data:"), f"<{el.tag} {attr}={value[:40]}>"
    assert not re.search(rb"(src|href)\s*=\s*[\"']?\s*(https?:)?//", page)
    assert not doc.xpath("//script | //link | //iframe")
    imgs = doc.xpath("//img")
    assert len(imgs) == 1 + len(run.report.scans)
    assert page == render_html(run.report)


def test_pdf_has_the_same_content_and_the_ledger_on_every_page(reacquired: Run) -> None:
    data = reacquired.report.data
    pdf = render_pdf(reacquired.report)
    assert pdf.startswith(b"%PDF-") and pdf.rstrip().endswith(b"%%EOF")
    pages = pdf_pages(pdf)
    assert len(pages) >= 3
    assert len(re.findall(rb"/Subtype /Image", pdf)) >= 1 + len(reacquired.report.scans)
    for i, text in enumerate(pages, start=1):
        assert data["ledger"]["chain_head_hash"] in text, f"page {i} lacks the chain head"
        assert data["specification"]["revision"] in text
        assert f"page {i}/{len(pages)}" in text
    everything = "\n".join(pages)
    assert "PASS" in everything and "deterministic-evaluator" in everything
    for q in data["requirements"]:
        assert q["id"] in everything and f"{q['measured_mm']:.4f}" in everything
        assert _limit_text(q) in everything
    assert "Z_CLIPPED_BELOW" in everything
    assert data["instruction"] in everything
    assert data["scope"]["grounding"]["lexicon"] in everything
    assert "“ready for assembly”" in everything
    stamp = datetime.fromisoformat(data["ledger"]["last_recorded_at"])
    assert f"/CreationDate (D:{stamp:%Y%m%d%H%M%S}".encode() in pdf


# ---- reproducible from the ledger alone --------------------------------------------------------


def test_a_report_read_back_by_a_fresh_process_is_byte_identical(
        tmp_path: Path, ledger_url: str) -> None:
    cell = InProcessCell(tmp_path, ledger_url)
    try:
        ep = cell.run(cell.start("WO-AUDIT-REPLAY"))
        assert ep.state.order is not None
        index = cell.container.catalog.index(ep.state.order.specification)
        first = audit_report(index, ep, cell.container.service.load_scans)
        forms = (json.dumps(first.data, sort_keys=True), render_html(first), render_pdf(first))
    finally:
        cell.close()
    again = bootstrap(Settings(data_dir=tmp_path, database_url=ledger_url))
    try:
        ep2 = again.service.read(ep.episode_id)
        second = audit_report(again.catalog.index(index.revision), ep2, again.service.load_scans)
        assert (json.dumps(second.data, sort_keys=True), render_html(second),
                render_pdf(second)) == forms
        # a scan blob lost from the store is reported as such, not fatal
        sha = second.scans[0].data["sweeps"][0]
        next(p for p in again.settings.resolved_blob_dir.rglob(sha)).unlink()
        again.service._scans.clear()
        damaged = audit_report(again.catalog.index(index.revision), ep2,
                               again.service.load_scans)
        assert damaged.scans[0].image is None
        assert "scan unreadable" in damaged.scans[0].data["error"]
        assert "scan unreadable" in render_html(damaged).decode()
    finally:
        again.close()


# ---- over HTTP and from the command line -----------------------------------------------------


def test_routes_answer_with_the_right_content_types(cell: InProcessCell, no_pass: Run,
                                                   no_pass_forms: dict[str, bytes]) -> None:
    eid = no_pass.ep.episode_id
    with serve_in_thread(cell.container, roles=("reviewer",)) as http:
        html = http.get(f"/v1/episodes/{eid}/report.html")
        assert html.status_code == 200, html.text
        assert html.headers["content-type"] == "text/html; charset=utf-8"
        assert html.content == no_pass_forms["html"]
        pdf = http.get(f"/v1/episodes/{eid}/report.pdf")
        assert pdf.headers["content-type"] == "application/pdf"
        assert pdf.content == no_pass_forms["pdf"]
        svg = http.get(f"/v1/episodes/{eid}/plots/deviations.svg")
        assert svg.headers["content-type"].startswith("image/svg+xml")
        name = no_pass.report.scans[0].name
        png = http.get(f"/v1/episodes/{eid}/plots/{name}.png")
        assert png.headers["content-type"] == "image/png"
        assert png.content.startswith(b"\x89PNG")
        # the JSON form is the same model, without the plot inputs
        body = http.get(f"/v1/episodes/{eid}/report").json()
        assert body == {k: v for k, v in no_pass.report.data.items() if k != "plots"}
        missing = http.get("/v1/episodes/no-such-episode/report.pdf")
        assert missing.status_code == 404
        assert missing.headers["content-type"] == "application/problem+json"
        assert missing.json()["type"].endswith("episode-not-found")
        plot = http.get(f"/v1/episodes/{eid}/plots/scan-9-face_Q.svg")
        assert plot.status_code == 404 and "deviations" in plot.json()["detail"]
        bad = http.get(f"/v1/episodes/{eid}/plots/deviations.gif")
        assert bad.status_code == 422 and "fmt" in bad.json()["detail"]
    with serve_in_thread(cell.container, roles=("admin",)) as http:
        denied = http.get(f"/v1/episodes/{eid}/report.html")
        assert denied.status_code == 403


def test_frame_report_writes_every_format_offline(cell: InProcessCell, no_pass: Run,
                                                  no_pass_forms: dict[str, bytes],
                                                  tmp_path: Path) -> None:
    settings = cell.container.settings
    base = ["report", no_pass.ep.episode_id, "--data-dir", str(settings.data_dir)]
    runner = CliRunner()
    for fmt in ("json", "html", "pdf"):
        out = tmp_path / f"r.{fmt}"
        result = runner.invoke(cli, [*base, "--format", fmt, "--out", str(out)])
        assert result.exit_code == 0, result.output
    assert json.loads((tmp_path / "r.json").read_text()) == no_pass.report.data
    assert (tmp_path / "r.html").read_bytes() == no_pass_forms["html"]
    assert (tmp_path / "r.pdf").read_bytes() == no_pass_forms["pdf"]
    result = runner.invoke(cli, [*base, "--qif", "--out", str(tmp_path / "r.qif")])
    assert result.exit_code == 0, result.output
    tree = assert_valid_qif((tmp_path / "r.qif").read_bytes())
    assert no_pass.ep.episode_id.encode() in (tmp_path / "r.qif").read_bytes()
    assert tree.getroot() is not None
    missing = runner.invoke(cli, ["report", "nope", "--data-dir", str(settings.data_dir)])
    assert missing.exit_code == 1 and "no episode 'nope'" in missing.output
    wrong = runner.invoke(cli, [*base, "--format", "docx"])
    assert wrong.exit_code == 2 and "json, html, pdf, qif" in wrong.output


def test_every_admitted_scan_has_a_view(reacquired: Run) -> None:
    admitted = {e.scan_command_id for e in reacquired.ep.events
                if isinstance(e, ev.EvidenceAdmitted)}
    assert [v.data["scan_command_id"] for v in reacquired.report.scans] == [
        e.command_id for e in reacquired.ep.events
        if isinstance(e, ev.ScanAcquired) and e.command_id in admitted]
    assert len(reacquired.report.scans) == 2        # the clipped scan admitted nothing


def test_an_unresolved_episode_reports_why_and_that_nothing_was_measured(
        cell: InProcessCell) -> None:
    run = _run(cell, "WO-AUDIT-U", faults={"ambiguous_look_rounds": 99})
    data = run.report.data
    assert data["outcome"] == "UNRESOLVED" and data["verdict"] is None
    assert data["authority"]["authorized_by"] is None
    assert data["unresolved_reason"] in data["authority"]["description"]
    assert data["uncovered"] == [q["id"] for q in data["requirements"]]
    assert all(not c["released"] and c["margin"] < c["score"] for c in data["correspondence"])
    assert run.report.scans == ()
    assert all(r.normalized is None and not r.beyond_band
               for r in deviation_rows(data))
    doc = lxml.html.fromstring(render_html(run.report))
    verdict = doc.get_element_by_id("verdict").text_content()
    assert "UNRESOLVED" in verdict and data["unresolved_reason"] in verdict
    assert all("NO_EVIDENCE" in doc.get_element_by_id(f"req-{q['id']}").text_content()
               for q in data["requirements"])
    text = "\n".join(pdf_pages(render_pdf(run.report)))
    assert "UNRESOLVED" in text and "CorrespondenceAbstained" in text
