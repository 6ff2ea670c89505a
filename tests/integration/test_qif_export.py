"""QIF 3.0 Results exports of real episodes validate against the official schema and say what the
report says; a broken export is rejected by the very same check."""

from __future__ import annotations

import copy
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pytest
import yaml
from lxml import etree

from app.api.routes.episodes import report_for
from app.domain.spec import SpecIndex
from app.harness import SPECS
from app.reports.qif import (
    CHARACTERISTIC_STATUS,
    INSPECTION_STATUS,
    KINDS,
    QIF_MEDIA_TYPE,
    EpisodeStillOpen,
    qif_document,
    validate,
)
from app.service import Episode
from tests.cell import InProcessCell
from tests.http import serve_in_thread
from tests.qif import QIF_NS, assert_valid_qif, schema_dir

pytestmark = pytest.mark.slow


@dataclass(frozen=True)
class Export:
    """One closed episode, its report, its specification index and its QIF document."""

    episode: Episode
    report: dict[str, Any]
    index: SpecIndex
    xml: bytes

    def tree(self) -> etree._ElementTree:
        return assert_valid_qif(self.xml)


def _specimen(name: str) -> dict[str, Any]:
    return dict(yaml.safe_load((SPECS / f"{name}.specimen.yaml").read_text(encoding="utf-8")))


# one episode per outcome, the validation cube (every characteristic of S) and an L2 part
EPISODES: dict[str, dict[str, Any]] = {
    "pass": {"order_id": "WO-Q-PASS"},
    "no-pass": {"order_id": "WO-Q-FAIL", "specimen": "nonconforming"},
    "unresolved": {"order_id": "WO-Q-UNRES", "faults": {"ambiguous_look_rounds": 99}},
    "validation-cube": {"order_id": "WO-Q-VC", "spec": "validation-cube",
                        "specimen": "validation-cube", "instruction": "full inspection"},
    "cylinder-l2a": {"order_id": "WO-Q-CYL", "spec": "cylinder-l2a",
                     "specimen": "cylinder-l2a", "configuration": "A-up",
                     "instruction": "full inspection"},
}


@pytest.fixture(scope="module")
def cell(tmp_path_factory: pytest.TempPathFactory) -> Iterator[InProcessCell]:
    c = InProcessCell(tmp_path_factory.mktemp("qif"))
    yield c
    c.close()


@pytest.fixture(scope="module")
def exports(cell: InProcessCell) -> dict[str, Export]:
    out = {}
    for name, kw in EPISODES.items():
        kw = dict(kw)
        if kw.get("specimen") in ("validation-cube", "cylinder-l2a"):
            kw["specimen"] = _specimen(kw["specimen"])
        ep = cell.run(cell.start(**kw), max_steps=800)
        assert ep.state.order is not None
        index = cell.container.catalog.index(ep.state.order.specification)
        report = report_for(ep, cell.container)
        out[name] = Export(ep, report, index, qif_document(report, index))
    return out


def _one(node: etree._Element, path: str) -> etree._Element:
    found = node.xpath(path, namespaces=QIF_NS)
    assert len(found) == 1, (path, len(found))
    return found[0]


def _text(node: etree._Element, path: str) -> str:
    return str(_one(node, path).text).strip()


def _by_id(tree: etree._ElementTree) -> dict[str, etree._Element]:
    return {el.get("id"): el for el in tree.iter() if el.get("id") is not None}


def _local(el: etree._Element) -> str:
    return etree.QName(el).localname


def _items(tree: etree._ElementTree) -> dict[str, etree._Element]:
    """Characteristic items by requirement id (their Name)."""
    return {_text(i, "q:Name"): i for i in
            tree.xpath("//q:CharacteristicItems/*", namespaces=QIF_NS)}


def _measurement(tree: etree._ElementTree, item: etree._Element) -> etree._Element:
    return _one(tree.getroot(), "//q:CharacteristicMeasurements/*"
                f"[q:CharacteristicItemId='{item.get('id')}']")


def test_the_checker_accepts_the_official_samples() -> None:
    samples = sorted((schema_dir() / "samples").glob("*"))
    assert len(samples) >= 3
    for sample in samples:
        assert_valid_qif(sample.read_bytes())


@pytest.mark.parametrize("name", list(EPISODES))
def test_every_export_validates_and_states_the_reported_results(
        exports: dict[str, Export], name: str) -> None:
    e = exports[name]
    tree = e.tree()
    root = tree.getroot()
    assert int(root.get("idMax")) == max(int(i) for i in _by_id(tree))
    outcome = INSPECTION_STATUS[e.report["outcome"]]
    assert _text(root, "//q:MeasurementResults/q:InspectionStatus/q:InspectionStatusEnum") \
        == outcome
    component = _one(root, "//q:ActualComponent")
    assert _text(component, "q:SerialNumber") == e.report["part_serial"]
    assert _text(component, "q:Status/q:InspectionStatusEnum") == outcome
    attrs = {a.get("name"): a.get("value") for a in
             root.xpath("/q:QIFDocument/q:Attributes/q:AttributeStr", namespaces=QIF_NS)}
    assert attrs["frame.specification_revision"] == e.index.revision
    assert attrs["frame.ledger_chain_head"] == e.report["ledger"]["last_hash"]
    assert attrs["frame.ledger_last_position"] == str(e.report["ledger"]["last_position"])
    assert attrs["frame.order_id"] == e.report["order_id"]
    items = _items(tree)
    assert set(items) == {q["id"] for q in e.report["requirements"]}
    for q in e.report["requirements"]:
        item = items[q["id"]]
        kind = KINDS[q["characteristic"]].qif
        assert _local(item) == f"{kind}CharacteristicItem"
        m = _measurement(tree, item)
        assert _local(m) == f"{kind}CharacteristicMeasurement"
        assert _text(m, "q:Status/q:CharacteristicStatusEnum") == \
            CHARACTERISTIC_STATUS[q["status"]]
        values = m.xpath("q:Value", namespaces=QIF_NS)
        if q["measured_mm"] is None:
            assert values == []
        else:
            assert float(values[0].text) == q["measured_mm"]
            assert values[0].get("linearUnit") == "mm"


def test_statuses_follow_the_outcome(exports: dict[str, Export]) -> None:
    def statuses(name: str) -> dict[str, str]:
        tree = exports[name].tree()
        return {rid: _text(_measurement(tree, item), "q:Status/q:CharacteristicStatusEnum")
                for rid, item in _items(tree).items()}

    assert set(statuses("pass").values()) == {"PASS"}
    failed = statuses("no-pass")
    assert {r for r, s in failed.items() if s == "FAIL"} == {"H2-DIA", "H5-DEPTH"}
    assert set(statuses("unresolved").values()) == {"INDETERMINATE"}
    root = exports["unresolved"].tree().getroot()
    assert _text(root, "//q:InspectionStatus/q:InspectionStatusEnum") == "UNKNOWN"


def test_every_characteristic_of_s_is_written_with_its_qif_type(
        exports: dict[str, Export]) -> None:
    e = exports["validation-cube"]
    assert {q["characteristic"] for q in e.report["requirements"]} == set(KINDS)
    written = {_local(i).removesuffix("CharacteristicItem") for i in _items(e.tree()).values()}
    assert written == {k.qif for k in KINDS.values()}
    assert {"Coaxiality", "Parallelism", "Position", "Flatness", "DistanceBetween",
            "Width", "Length", "Depth", "Height", "Diameter"} <= written


@pytest.mark.parametrize("name", ["validation-cube", "cylinder-l2a"])
def test_characteristics_link_to_definitions_features_and_datums(
        exports: dict[str, Export], name: str) -> None:
    e = exports[name]
    tree = e.tree()
    ids = _by_id(tree)
    reqs = {q["id"]: q for q in e.report["requirements"]}
    for rid, item in _items(tree).items():
        q = reqs[rid]
        nominal = ids[_text(item, "q:CharacteristicNominalId")]
        definition = ids[_text(nominal, "q:CharacteristicDefinitionId")]
        assert _local(nominal).endswith("CharacteristicNominal")
        assert _local(definition).endswith("CharacteristicDefinition")
        features = [ids[i.text] for i in item.xpath("q:FeatureItemIds/q:Id", namespaces=QIF_NS)]
        names = {_text(f, "q:FeatureName") for f in features}
        if q["feature"]:
            assert all(n.split(".")[0] == q["feature"] for n in names), (rid, names)
        elif q["region"]:
            assert names == {f"{q['region']}.surface"}
        else:                                   # a relation: the features of its members
            assert len(names) >= 2
        if q["upper_limit_mm"] is not None:
            tol = definition.xpath("q:ToleranceValue | q:Tolerance/q:MaxValue",
                                   namespaces=QIF_NS)
            assert float(tol[0].text) == q["upper_limit_mm"]
        else:
            assert float(_text(definition, "q:Tolerance/q:MaxValue")) == q["tolerance_mm"]
            assert float(_text(definition, "q:Tolerance/q:MinValue")) == -q["tolerance_mm"]
            assert float(_text(nominal, "q:TargetValue")) == q["nominal_mm"]
        drf = definition.xpath("q:DatumReferenceFrameId", namespaces=QIF_NS)
        if KINDS[q["characteristic"]].datums:
            frame = ids[drf[0].text]
            labels = [_text(ids[d.text], "q:DatumLabel") for d in frame.xpath(
                "q:Datums/q:Datum/q:SimpleDatum/q:DatumDefinitionId", namespaces=QIF_NS)]
            assert labels == q["datums"]
        else:
            assert drf == []


def test_the_export_is_deterministic_and_dates_only_what_it_is_given(
        exports: dict[str, Export]) -> None:
    e = exports["pass"]
    assert qif_document(copy.deepcopy(e.report), e.index) == e.xml
    assert b"TimeCreated" not in e.xml
    when = datetime(2026, 12, 13, 6, 30, tzinfo=UTC)
    dated = assert_valid_qif(qif_document(e.report, e.index, created=when)).getroot()
    assert _text(dated, "q:Version/q:TimeCreated") == when.isoformat()
    qpids = {_text(x.tree().getroot(), "q:QPId") for x in exports.values()}
    assert len(qpids) == len(exports)


def test_an_open_episode_has_no_qif_result(cell: InProcessCell) -> None:
    ep = cell.container.service.read(cell.start("WO-Q-OPEN-LIB"))
    assert ep.state.order is not None and not ep.state.closed
    index = cell.container.catalog.index(ep.state.order.specification)
    with pytest.raises(EpisodeStillOpen, match="still running"):
        qif_document(report_for(ep, cell.container), index)


def _drop(path: str) -> Callable[[etree._Element], None]:
    def go(root: etree._Element) -> None:
        el = root.xpath(path, namespaces=QIF_NS)[0]
        el.getparent().remove(el)
    return go


def _set(path: str, text: str) -> Callable[[etree._Element], None]:
    def go(root: etree._Element) -> None:
        root.xpath(path, namespaces=QIF_NS)[0].text = text
    return go


def _duplicate_id(root: etree._Element) -> None:
    first, second = root.xpath("//q:CharacteristicItems/*", namespaces=QIF_NS)[:2]
    second.set("id", first.get("id"))


BREAKAGES = {
    "no inspection status": _drop("//q:MeasurementResults/q:InspectionStatus"),
    "invalid status enum": _set("//q:CharacteristicStatusEnum", "MAYBE"),
    "dangling item reference": _set("//q:CharacteristicMeasurements/*[1]"
                                    "/q:CharacteristicItemId", "99999"),
    "dangling datum reference": _set("//q:SimpleDatum/q:DatumDefinitionId", "99998"),
    "duplicate id": _duplicate_id,
    "value not a decimal": _set("//q:CharacteristicMeasurements/*/q:Value", "6,01"),
}


@pytest.mark.parametrize("breakage", list(BREAKAGES))
def test_a_broken_export_is_rejected_by_the_same_check(
        exports: dict[str, Export], breakage: str) -> None:
    root = etree.fromstring(exports["no-pass"].xml)
    BREAKAGES[breakage](root)
    broken = etree.tostring(root, xml_declaration=True, encoding="UTF-8")
    with pytest.raises(AssertionError, match="not a valid QIF 3.0 document"):
        assert_valid_qif(broken)
    # the library's own check (offered to the CLI) agrees with the test's
    assert validate(broken, schema_dir()) != []
    assert validate(exports["no-pass"].xml, schema_dir()) == []


def test_the_route_serves_the_document_over_http(cell: InProcessCell,
                                                 exports: dict[str, Export]) -> None:
    e = exports["no-pass"]
    open_id = cell.start("WO-Q-OPEN-HTTP")
    with serve_in_thread(cell.container) as client:
        r = client.get(f"/v1/episodes/{e.episode.episode_id}/report.qif")
        missing = client.get("/v1/episodes/no-such-episode/report.qif")
        running = client.get(f"/v1/episodes/{open_id}/report.qif")
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith(QIF_MEDIA_TYPE)
    assert r.headers["content-disposition"] == \
        f'attachment; filename="{e.episode.episode_id}.qif"'
    root = assert_valid_qif(r.content).getroot()
    assert _text(root, "//q:InspectionStatus/q:InspectionStatusEnum") == "FAIL"
    assert r.content == qif_document(e.report, e.index,
                                     created=e.episode.recorded[-1].recorded_at)
    assert missing.status_code == 404
    assert missing.json()["type"] == "urn:frame:problem:episode-not-found"
    assert running.status_code == 409
    assert running.headers["content-type"] == "application/problem+json"
    assert running.json()["type"] == "urn:frame:problem:episode-open"
    assert "still running" in running.json()["title"].lower()


def test_the_route_needs_a_reading_role(cell: InProcessCell,
                                        exports: dict[str, Export]) -> None:
    with serve_in_thread(cell.container, roles=("admin",)) as client:
        r = client.get(f"/v1/episodes/{exports['pass'].episode.episode_id}/report.qif")
    assert r.status_code == 403


def test_the_schema_folder_can_be_overridden(monkeypatch: pytest.MonkeyPatch,
                                             tmp_path: Path) -> None:
    monkeypatch.setenv("FRAME_QIF_SCHEMA_DIR", str(tmp_path))
    assert schema_dir() == tmp_path
