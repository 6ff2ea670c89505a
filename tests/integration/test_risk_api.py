"""Ground truth and the false-accept decomposition over HTTP, on episodes the cell really ran.

One set of episodes per ledger back-end (SQLite, PostgreSQL), run once for the module with the
in-process cell; their ground truth comes from the specimens' reference values and the cell's
record of what each scan really saw, and is recorded through `PUT .../ground-truth`.

    frame.pass      cube-l1, conforming part                 -> correct PASS
    frame.fail      cube-l1, nonconforming part (H2, H5)     -> correct NO-PASS
    frame.pair      cube-l1-fail (H4 tolerance), conforming  -> correct NO-PASS
    frame.omitted   B-FLAT out of tolerance; the annotated R* needs B-FLAT, the instruction's
                    expansion does not ask for it            -> false accept explained by G
    vlm.flip        vlm_direct, the VLA flips wrong and the VLM scans face_E believing it is
                    face_B                                   -> D on face_B
    vlm.blind       vlm_direct, H5 too deep, the VLA does nothing and the VLM claims H5
                    without a reading                        -> unexplained false accept
    open            accepted, never run
"""

from __future__ import annotations

import copy
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import httpx
import pytest

from app.domain.risk import GroundTruth, ground_truth_from_reference
from app.domain.spec import SpecIndex, parse_specification
from app.harness import InProcessCell
from app.service import stream_of
from app.sim.specimen import parse_specimen, reference_values
from tests.factories import spec_document, specimen_document
from tests.http import serve_in_thread

pytestmark = pytest.mark.slow
ASSEMBLY = ("H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS",
            "A-FLAT", "H5-DIA", "H5-DEPTH")


def specimen(change: dict[str, Any] | None = None, kind: str = "conforming") -> dict[str, Any]:
    doc = copy.deepcopy(specimen_document(kind))
    for face, fields in (change or {}).items():
        region = doc["regions"][face]
        for key, value in fields.items():
            if isinstance(value, dict):
                region["features"][key].update(value)
            else:
                region[key] = value
    return doc


RUNS: dict[str, dict[str, Any]] = {
    "frame.pass": {"spec": "cube-l1", "specimen": specimen(), "required": ASSEMBLY},
    "frame.fail": {"spec": "cube-l1", "specimen": specimen(kind="nonconforming"),
                   "required": ASSEMBLY},
    "frame.pair": {"spec": "cube-l1-fail", "specimen": specimen(), "required": ASSEMBLY},
    "frame.omitted": {"spec": "cube-l1", "specimen": specimen({"face_B": {
        "flatness_bow_mm": 0.05}}), "required": (*ASSEMBLY, "B-FLAT")},
    "vlm.flip": {"spec": "cube-l1", "specimen": specimen(), "required": ASSEMBLY,
                 "method": "vlm_direct", "seed": 0,
                 "faults": {"reorient_outcomes": ["wrong_flip"], "agent_skip_look_rate": 1.0}},
    "vlm.blind": {"spec": "cube-l1", "specimen": specimen({"face_B": {"H5": {
        "depth_mm": 6.08}}}), "required": ASSEMBLY, "method": "vlm_direct", "seed": 0,
        "faults": {"reorient_outcomes": ["noop"], "agent_skip_look_rate": 1.0}},
}


@dataclass
class Ran:
    """The module's cell, its HTTP client and the episodes it ran."""

    cell: InProcessCell
    http: httpx.Client
    episodes: dict[str, str]
    truths: dict[str, GroundTruth]


def _truth(cell: InProcessCell, episode_id: str, run: dict[str, Any]) -> GroundTruth:
    index = SpecIndex(parse_specification(spec_document(run["spec"])))
    reference = reference_values(index, parse_specimen(run["specimen"], index))
    scanned = {p["command_id"]: p["provenance"]["sim_physical_region"]
               for e in cell.container.ledger.read_stream(stream_of(episode_id))
               if e.type == "ScanAcquired" for p in [e.payload]}
    return ground_truth_from_reference(index, run["required"], reference, scanned)


@pytest.fixture(scope="module")
def ran(module_database_url: str | None,
        tmp_path_factory: pytest.TempPathFactory) -> Iterator[Ran]:
    cell = InProcessCell(tmp_path_factory.mktemp("risk"), module_database_url)
    episodes, truths = {}, {}
    for name, run in RUNS.items():
        eid = cell.start(f"WO-{name}", spec=run["spec"], specimen=run["specimen"],
                         seed=run.get("seed", 11), faults=run.get("faults"),
                         method=run.get("method", "frame"))
        cell.run(eid)
        episodes[name], truths[name] = eid, _truth(cell, eid, run)
    episodes["open"] = cell.start("WO-open")
    with serve_in_thread(cell.container) as http:
        for name, gt in truths.items():
            r = http.put(f"/v1/episodes/{episodes[name]}/ground-truth", json=gt.as_document())
            assert r.status_code == 201, r.text
            assert r.json()["created"] is True
        yield Ran(cell, http, episodes, truths)
    cell.close()


def problem(r: httpx.Response, status: int, slug: str) -> dict[str, Any]:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    body = dict(r.json())
    assert body["type"] == f"urn:frame:problem:{slug}" and body["status"] == status
    return body


def test_every_closed_episode_with_ground_truth_is_scored(ran: Ran) -> None:
    doc = ran.http.get("/v1/risk").json()
    by_name = {n: e for n, eid in ran.episodes.items()
               for e in doc["episodes"] if e["episode_id"] == eid}
    assert set(by_name) == set(RUNS)
    # the open episode has no ground truth; none of the run ones is open
    assert not set(doc["selection"]["excluded_open"]) & set(ran.episodes.values())
    assert {n: e["category"] for n, e in by_name.items()} == {
        "frame.pass": "correct_pass", "frame.fail": "correct_fail",
        "frame.pair": "correct_fail", "frame.omitted": "false_accept",
        "vlm.flip": "false_reject", "vlm.blind": "false_accept"}
    assert by_name["frame.omitted"]["risk"] == {"G": True, "omitted": ["B-FLAT"], "D": [],
                                                "A": [], "false_accept": True,
                                                "unexplained": None}
    flip = by_name["vlm.flip"]
    assert flip["risk"]["D"] == ["face_B"]
    assert any(r.startswith("mislocalized scan c") and r.endswith("on face_E (recorded as "
                                                                  "face_B)")
               for r in flip["reasons"]), flip["reasons"]
    assert "no evidence for H5-DEPTH" in by_name["vlm.blind"]["reasons"]


def test_the_frame_decomposition(ran: Ran) -> None:
    fr = ran.http.get("/v1/risk", params={"method": "frame"}).json()["methods"]["frame"]
    names = {eid: n for n, eid in ran.episodes.items()}
    assert sorted(names[e] for e in fr["episode_ids"]) == [
        "frame.fail", "frame.omitted", "frame.pair", "frame.pass"]
    assert fr["gamma"]["count"] == 1 and fr["gamma"]["trials"] == 4
    assert [names[e] for e in fr["gamma"]["episodes"]] == ["frame.omitted"]
    assert fr["delta"]["estimate"] == 0.0
    assert {f: u["trials"] for f, u in fr["delta"]["regions"].items()} == {"face_A": 4,
                                                                           "face_B": 4}
    # N_r: the episodes where r is required and truly nonconforming
    assert {r: (u["count"], u["trials"]) for r, u in fr["alpha"]["requirements"].items()} == {
        "B-FLAT": (0, 1), "H2-DIA": (0, 1), "H4-DIA": (0, 1), "H5-DEPTH": (0, 1)}
    assert fr["alpha"]["estimate"] == 0.0
    assert fr["mean_required_regions"] == 2.0 and fr["mean_required"] == 11.25
    assert fr["bound"]["estimate"] == pytest.approx(0.25)
    assert fr["bound"]["upper95"] == pytest.approx(
        fr["gamma"]["upper95"] + 2.0 * fr["delta"]["upper95"] + 11.25 * fr["alpha"]["upper95"])
    assert fr["bound"]["upper95"] > 1.0              # four episodes bound nothing: honest
    joint, conditional = fr["observed"]["joint"], fr["observed"]["conditional"]
    assert (joint["count"], joint["trials"]) == (1, 4)
    assert (conditional["count"], conditional["trials"]) == (1, 3)
    assert joint["interval95"][0] < 0.25 < joint["interval95"][1]
    assert fr["explained"] is True and fr["applies"] is True
    assert fr["bound"]["covers_observed"] is True


def test_the_vlm_direct_decomposition_names_its_unexplained_false_accept(ran: Ran) -> None:
    doc = ran.http.get("/v1/risk", params={"method": "vlm_direct"}).json()
    assert list(doc["methods"]) == ["vlm_direct"]
    vd = doc["methods"]["vlm_direct"]
    blind, flip = ran.episodes["vlm.blind"], ran.episodes["vlm.flip"]
    assert vd["delta"]["regions"]["face_B"]["episodes"] == [flip]
    assert vd["delta"]["argmax"] == "face_B" and vd["delta"]["estimate"] == 0.5
    assert vd["false_accepts"] == [blind]
    assert vd["unexplained"] == [{"episode_id": blind, "reason": "H5-DEPTH reported "
                                  "conforming without admissible evidence"}]
    assert vd["explained"] is False and vd["applies"] is False


def test_an_explicit_selection_is_grouped_per_method(ran: Ran) -> None:
    picked = [ran.episodes["frame.pass"], ran.episodes["vlm.flip"]]
    doc = ran.http.get("/v1/risk", params={"episode": picked}).json()
    assert doc["selection"]["episodes"] == picked
    assert sorted(doc["methods"]) == ["frame", "vlm_direct"]
    assert [e["episode_id"] for e in doc["episodes"]] == picked
    assert doc["methods"]["frame"]["episodes"] == 1
    both = ran.http.get("/v1/risk", params={"episode": picked, "method": "frame"}).json()
    assert [e["episode_id"] for e in both["episodes"]] == picked[:1]


def test_an_empty_selection_has_zero_counts(ran: Ran) -> None:
    r = ran.http.get("/v1/risk", params={"method": "exhaustive"})
    assert r.status_code == 200
    ex = r.json()["methods"]["exhaustive"]
    assert ex["episodes"] == 0 and ex["gamma"]["trials"] == 0 and ex["bound"]["estimate"] is None
    assert r.json()["episodes"] == [] and r.json()["selection"]["scored"] == 0


def test_a_selection_naming_an_episode_that_cannot_be_scored_is_refused(ran: Ran) -> None:
    for eid, reason in ((ran.episodes["open"], "has no ground truth"),
                        ("no-such-episode", "is unknown")):
        body = problem(ran.http.get("/v1/risk", params={"episode": [eid]}), 422,
                       "risk-selection-invalid")
        assert body["errors"] == [{"field": "episode", "message": reason, "identifier": eid}]
    problem(ran.http.get("/v1/risk", params={"method": "manual"}), 422, "validation-error")


def test_an_open_episode_with_ground_truth_is_left_out_until_it_closes(ran: Ran) -> None:
    eid = ran.cell.start("WO-open-gt")
    gt = GroundTruth(required=("H1-DIA",), statuses={"H1-DIA": True}, verdict="PASS",
                     regions={"H1-DIA": ("face_A",)})
    assert ran.http.put(f"/v1/episodes/{eid}/ground-truth",
                        json=gt.as_document()).status_code == 201
    assert eid in ran.http.get("/v1/risk").json()["selection"]["excluded_open"]
    body = problem(ran.http.get("/v1/risk", params={"episode": [eid]}), 422,
                   "risk-selection-invalid")
    assert body["errors"][0]["message"] == "is not closed"


def test_ground_truth_is_recorded_once(ran: Ran) -> None:
    eid = ran.episodes["frame.pass"]
    url = f"/v1/episodes/{eid}/ground-truth"
    doc = ran.truths["frame.pass"].as_document()
    got = ran.http.get(url)
    assert got.status_code == 200 and got.json()["ground_truth"] == doc
    # the same document, lists in another order, is the same ground truth
    again = ran.http.put(url, json={**doc, "required": list(reversed(doc["required"]))})
    assert again.status_code == 200 and again.json()["created"] is False
    assert again.json()["position"] == got.json()["position"]
    other = {**doc, "statuses": {**doc["statuses"], "H1-DIA": False}, "verdict": "NO-PASS"}
    body = problem(ran.http.put(url, json=other), 409, "ground-truth-conflict")
    assert eid in body["detail"]
    assert ran.http.get(url).json()["ground_truth"] == doc
    stream = ran.cell.container.ledger.read_stream(f"gt-{eid}")
    assert [e.type for e in stream] == ["GroundTruthRecorded"]
    # the episode listing does not see ground-truth streams
    listed = {e["episode_id"] for e in ran.http.get("/v1/episodes").json()}
    ledger = ran.cell.container.ledger
    assert listed == {s.removeprefix("episode-") for s in ledger.list_streams("episode-")}
    assert listed >= set(ran.episodes.values()) and f"gt-{eid}" in ledger.list_streams("gt-")


def test_ground_truth_problems(ran: Ran) -> None:
    doc = ran.truths["frame.pass"].as_document()
    problem(ran.http.put("/v1/episodes/nope/ground-truth", json=doc), 404, "episode-not-found")
    problem(ran.http.get("/v1/episodes/nope/ground-truth"), 404, "episode-not-found")
    problem(ran.http.get(f"/v1/episodes/{ran.episodes['open']}/ground-truth"), 404,
            "ground-truth-not-found")
    url = f"/v1/episodes/{ran.episodes['open']}/ground-truth"
    bad = {**doc, "statuses": {"H1-DIA": True}}
    body = problem(ran.http.put(url, json=bad), 422, "validation-error")
    assert body["errors"][0]["field"] == "statuses" and "missing" in body["detail"]
    inconsistent = {**doc, "verdict": "NO-PASS"}
    assert problem(ran.http.put(url, json=inconsistent), 422,
                   "validation-error")["errors"][0]["field"] == "verdict"
    unknown = {**doc, "required": ["H9-DIA"], "statuses": {"H9-DIA": True},
               "regions": {"H9-DIA": ["face_A"]}}
    body = problem(ran.http.put(url, json=unknown), 422, "ground-truth-invalid")
    assert body["errors"] == [{"field": "required[0]", "identifier": "H9-DIA",
                               "message": "requirement 'H9-DIA' is not declared in S"}]
    assert not ran.cell.container.ledger.read_stream(f"gt-{ran.episodes['open']}")
