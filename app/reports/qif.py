"""QIF 3.0 Results export: an episode's inspection report as one QIFDocument.

Quality and MES systems already ingest ANSI/DMSC QIF 3.0 Results from CMMs; writing the FRAME
verdict in that schema puts it next to theirs without a custom adapter. The document is a pure
projection of the report (`app.domain.report.build_report`) and of S: ids are numbered in one
fixed walk, QPIds are uuid5 of the episode id and the specification revision, and the only time
in it is the `created` instant a caller passes, so one ledger always exports the same bytes.

Nominal feature locations are in the frame of the region that carries them ((u, v) in mm, w
outward, one `CoordinateSystem` per region): S places regions by their frames, not in one part
frame, and the export does not invent a placement it was never given.
"""

from __future__ import annotations

import math
import uuid
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from datetime import datetime
from decimal import Decimal
from functools import cache
from pathlib import Path
from typing import Any

from lxml import etree

from app.domain.spec import SpecIndex
from app.domain.spec.model import SPEC_SCHEMA

QIF_NS = "http://qifstandards.org/xsd/qif3"
QIF_VERSION = "3.0.0"
# No media type is registered for QIF with IANA; a QIF document is plain XML.
QIF_MEDIA_TYPE = "application/xml"
_QP_NAMESPACE = uuid.uuid5(uuid.NAMESPACE_URL, "urn:frame:qif")


class EpisodeStillOpen(ValueError):
    """A QIF Results document was asked of an episode that has not closed."""


@dataclass(frozen=True)
class _Kind:
    """The QIF characteristic type a FRAME characteristic is written as."""

    qif: str                      # type prefix: Diameter -> DiameterCharacteristicDefinition
    # None: a dimension with limits; otherwise a geometric tolerance (ToleranceValue) whose
    # ZoneShape child is named here ("" for a form tolerance, which has no ZoneShape)
    zone: str | None = None
    datums: bool = False          # the QIF type carries a datum reference frame
    what: str | None = None       # UserDefinedLinear: what is measured


KINDS: dict[str, _Kind] = {
    "diameter": _Kind("Diameter"),
    "outer_diameter": _Kind("Diameter"),
    "inner_diameter": _Kind("Diameter"),
    "depth": _Kind("Depth"),
    "seat_depth": _Kind("Depth"),
    "inner_depth": _Kind("Depth"),
    "groove_depth": _Kind("Depth"),
    "step_height": _Kind("Height"),
    "groove_length": _Kind("Length"),
    "groove_width": _Kind("Width"),
    "spacing": _Kind("DistanceBetween"),
    "true_position": _Kind("Position", zone="DiametricalZone", datums=True),
    "coaxiality": _Kind("Coaxiality", zone="DiametricalZone", datums=True),
    "parallelism": _Kind("Parallelism", zone="PlanarZone", datums=True),
    "flatness": _Kind("Flatness", zone=""),
    # QIF 3.0 has no type for these two; UserDefinedLinear is its own answer for a linear
    # quantity outside its catalogue, and it states in words what was measured.
    "defect_depth": _Kind("UserDefinedLinear", what="largest depth of a recessed defect (dent, "
                                                    "pit) below the fitted plane of the region"),
    "consistency": _Kind("UserDefinedLinear", what="absolute difference between the measured "
                                                   "values of the related requirements"),
}
CHARACTERISTIC_STATUS = {"CONFORMING": "PASS", "NONCONFORMING": "FAIL",
                         "MEASURED": "NOT_ANALYZED", "NO_EVIDENCE": "INDETERMINATE"}
# InspectionStatusEnum has no INDETERMINATE: UNKNOWN is its word for a part whose conformance
# is not known, which is what UNRESOLVED (sent to manual review) means.
INSPECTION_STATUS = {"PASS": "PASS", "NO-PASS": "FAIL", "UNRESOLVED": "UNKNOWN"}
_PRECEDENCE = ("PRIMARY", "SECONDARY", "TERTIARY", "QUATERNARY", "QUINARY", "SENARY")


@dataclass(frozen=True)
class _Feature:
    """A QIF feature: a circle, a plane or a slot on one region, in that region's frame."""

    name: str
    shape: str                            # Circle | Plane | OppositeParallelPlanes
    region: str
    location: tuple[float, float, float]
    diameter_mm: float | None = None
    slot: tuple[float, float, float, float] | None = None  # width, length, depth, angle (deg)


class _Ids:
    """QIF ids, numbered from 1 in the order entities are first asked for."""

    def __init__(self) -> None:
        self._ids: dict[tuple[str, str], int] = {}

    def __call__(self, kind: str, key: str = "") -> str:
        return str(self._ids.setdefault((kind, key), len(self._ids) + 1))

    @property
    def max(self) -> int:
        return len(self._ids)


def _q(tag: str) -> str:
    return f"{{{QIF_NS}}}{tag}"


def _el(parent: etree._Element, tag: str, text: str | None = None,
        **attrib: str) -> etree._Element:
    child = etree.SubElement(parent, _q(tag), attrib)
    if text is not None:
        child.text = text
    return child


def _dec(x: float) -> str:
    """A float as an xs:decimal literal (no exponent, no negative zero)."""
    if not math.isfinite(x):
        raise ValueError(f"{x!r} cannot be written as a QIF decimal value")
    return format(Decimal(repr(x + 0.0)), "f")


def _vec(*xs: float) -> str:
    return " ".join(_dec(round(x, 12) + 0.0) for x in xs)


def _attributes(parent: etree._Element, pairs: Iterable[tuple[str, Any]]) -> None:
    rows = [(k, v) for k, v in pairs if v not in (None, "", [], ())]
    if not rows:
        return
    box = _el(parent, "Attributes", n=str(len(rows)))
    for name, value in rows:
        text = ",".join(map(str, value)) if isinstance(value, list | tuple) else str(value)
        _el(box, "AttributeStr", name=name, value=text)


def _ids_array(parent: etree._Element, tag: str, ids: Sequence[str]) -> None:
    box = _el(parent, tag, n=str(len(ids)))
    for i in ids:
        _el(box, "Id", i)


def _features_of(index: SpecIndex, rid: str, seen: frozenset[str] = frozenset()) -> list[str]:
    """Names of the QIF features a requirement is measured on (relations: their members')."""
    r = index.requirements[rid]
    if r.relates:
        names: list[str] = []
        for other in r.relates:
            if other not in seen:
                names += [n for n in _features_of(index, other, seen | {rid}) if n not in names]
        return names
    if r.feature is None:
        return [f"{r.region}.surface"]
    f = index.features[r.feature]
    if f.type != "counterbore":
        return [f.id]
    if r.characteristic in ("inner_diameter", "inner_depth"):
        return [f"{f.id}.bore"]
    if r.characteristic == "coaxiality":            # the bore's axis against the seat's
        return [f"{f.id}.bore", f"{f.id}.seat"]
    return [f"{f.id}.seat"]


def _feature_catalogue(index: SpecIndex) -> dict[str, _Feature]:
    """Every QIF feature S can be written as, by name."""
    out: dict[str, _Feature] = {}
    for reg in index.spec.regions:
        out[f"{reg.id}.surface"] = _Feature(f"{reg.id}.surface", "Plane", reg.id,
                                            (reg.size_u_mm / 2, reg.size_v_mm / 2, 0.0))
    for f in index.spec.features:
        at = (f.center_u_mm or 0.0, f.center_v_mm or 0.0, 0.0)
        if f.type == "hole":
            out[f.id] = _Feature(f.id, "Circle", f.region, at, f.diameter_mm)
        elif f.type == "counterbore":
            out[f"{f.id}.seat"] = _Feature(f"{f.id}.seat", "Circle", f.region, at,
                                           f.outer_diameter_mm)
            out[f"{f.id}.bore"] = _Feature(f"{f.id}.bore", "Circle", f.region,
                                           (at[0], at[1], -(f.seat_depth_mm or 0.0)),
                                           f.diameter_mm)
        elif f.type == "groove":
            out[f.id] = _Feature(f.id, "OppositeParallelPlanes", f.region, at, slot=(
                f.width_mm or 0.0, f.length_mm or 0.0, f.depth_mm or 0.0, f.angle_deg))
        else:                                       # step: the lower tread beyond the boundary
            reg = index.regions[f.region]
            b = f.boundary_mm or 0.0
            tread = ((b + reg.size_u_mm) / 2, reg.size_v_mm / 2) if f.axis == "u" else (
                reg.size_u_mm / 2, (b + reg.size_v_mm) / 2)
            out[f.id] = _Feature(f.id, "Plane", f.region, (*tread, -(f.height_mm or 0.0)))
    return out


def _datum_feature(index: SpecIndex, datum_id: str) -> str | None:
    d = next(d for d in index.spec.datums if d.id == datum_id)
    if d.primitive == "plane":
        return f"{d.region}.surface"
    if d.primitive == "feature" and d.feature is not None:
        return _features_of_feature(index, d.feature)
    return None                     # an edge or the axis of a boundary: no designed feature


def _features_of_feature(index: SpecIndex, feature_id: str) -> str:
    return f"{feature_id}.seat" if index.features[feature_id].type == "counterbore" else feature_id


class _Writer:
    """One export: the report, S, the id numbering and the document being built."""

    def __init__(self, report: Mapping[str, Any], index: SpecIndex) -> None:
        self.report, self.index, self.ids = report, index, _Ids()
        self.reqs: list[Mapping[str, Any]] = list(report["requirements"])
        catalogue = _feature_catalogue(index)
        self.links = {q["id"]: _features_of(index, q["id"]) for q in self.reqs}
        datum_ids = [d.id for d in index.spec.datums
                     if any(d.id in q["datums"] for q in self.reqs)]
        self.datums = {d: _datum_feature(index, d) for d in datum_ids}
        wanted = [n for q in self.reqs for n in self.links[q["id"]]]
        wanted += [n for n in self.datums.values() if n is not None]
        self.features = [catalogue[n] for n in dict.fromkeys(wanted)]
        self.frames = list(dict.fromkeys(tuple(q["datums"]) for q in self.reqs
                                         if q["datums"] and KINDS[q["characteristic"]].datums))

    def qpid(self, what: str) -> str:
        key = f"{self.report['episode_id']}:{self.report['specification']['revision']}:{what}"
        return str(uuid.uuid5(_QP_NAMESPACE, key))

    def document(self, created: datetime | None) -> etree._Element:
        rep, spec = self.report, self.report["specification"]
        root = etree.Element(_q("QIFDocument"), nsmap={None: QIF_NS}, versionQIF=QIF_VERSION)
        _el(root, "QPId", self.qpid("document"))
        ledger = rep.get("ledger") or {}
        _attributes(root, [
            ("frame.episode_id", rep["episode_id"]), ("frame.order_id", rep["order_id"]),
            ("frame.part_serial", rep["part_serial"]),
            ("frame.specification_id", spec["id"]),
            ("frame.specification_revision", spec["revision"]),
            ("frame.method", rep.get("method")), ("frame.outcome", rep["outcome"]),
            ("frame.unresolved_reason", rep.get("unresolved_reason")),
            ("frame.ledger_stream", ledger.get("stream")),
            ("frame.ledger_first_position", ledger.get("first_position")),
            ("frame.ledger_last_position", ledger.get("last_position")),
            ("frame.ledger_chain_head", ledger.get("last_hash")),
        ])
        if created is not None:
            version = _el(root, "Version")
            _el(version, "TimeCreated", created.isoformat())
        header = _el(root, "Header")
        app = _el(header, "Application")
        _el(app, "Name", "FRAME inspection service")
        _el(header, "Description",
            f"{spec['title']}: {rep.get('instruction') or 'inspection'}")
        _el(header, "Scope", "Characteristics+Results")
        # S, not a GD&T standard, defines what each characteristic means (its operator), so the
        # formal standard the characteristics cite is the FRAME specification schema itself.
        standard = _el(_el(root, "StandardsDefinitions", n="1"), "Standard",
                       id=self.ids("standard"))
        _el(_el(standard, "Organization"), "OtherStandardsOrganization", "FRAME")
        _el(standard, "Designator", SPEC_SCHEMA)
        _el(standard, "Title", "FRAME structured part specification and operator library")
        units = _el(_el(root, "FileUnits"), "PrimaryUnits")
        linear = _el(units, "LinearUnit")
        _el(linear, "SIUnitName", "meter")
        _el(linear, "UnitName", "mm")
        _el(_el(linear, "UnitConversion"), "Factor", "0.001")
        self.datum_definitions(root)
        self.coordinate_systems(root)
        self.datum_reference_frames(root)
        self.product(root)
        self.feature_sections(root)
        self.characteristics(root)
        self.results(root, created)
        root.set("idMax", str(self.ids.max))
        return root

    def datum_definitions(self, root: etree._Element) -> None:
        if not self.datums:
            return
        box = _el(root, "DatumDefinitions", n=str(len(self.datums)))
        for did, feature in self.datums.items():
            d = next(d for d in self.index.spec.datums if d.id == did)
            el = _el(box, "DatumDefinition", id=self.ids("datum", did))
            _attributes(el, [("frame.primitive", d.primitive), ("frame.region", d.region),
                             ("frame.edge", d.edge), ("frame.feature", d.feature)])
            _el(el, "DatumLabel", did)
            if feature is not None:
                _ids_array(el, "FeatureNominalIds", [self.ids("feature-nominal", feature)])

    def coordinate_systems(self, root: etree._Element) -> None:
        regions = list(dict.fromkeys(f.region for f in self.features))
        if not regions:
            return
        defs = _el(_el(root, "CoordinateSystems"), "CoordinateSystemDefinitions",
                   n=str(len(regions)))
        for rid in regions:
            cs = _el(defs, "CoordinateSystem", id=self.ids("frame", rid))
            _attributes(cs, [("frame.region", rid),
                             ("frame.axes", "u, v in the region plane (mm), w outward")])
            _el(cs, "Name", f"region {rid}")

    def datum_reference_frames(self, root: etree._Element) -> None:
        if not self.frames:
            return
        box = _el(root, "DatumReferenceFrames", n=str(len(self.frames)))
        for frame in self.frames:
            drf = _el(box, "DatumReferenceFrame", id=self.ids("drf", "|".join(frame)))
            datums = _el(drf, "Datums", n=str(len(frame)))
            for k, did in enumerate(frame):
                d = next(d for d in self.index.spec.datums if d.id == did)
                slot = _el(datums, "Datum")
                simple = _el(slot, "SimpleDatum")
                _el(simple, "DatumDefinitionId", self.ids("datum", did))
                # a plane or edge is no feature of size; an axis or feature datum is one, RFS
                _el(simple, "MaterialModifier",
                    "NONE" if d.primitive in ("plane", "edge") else "REGARDLESS")
                _el(simple, "ReferencedComponent", "ACTUAL")
                _el(_el(slot, "Precedence"), "PrecedenceEnum", _PRECEDENCE[k])
            _el(drf, "Name", "|".join(frame))

    def product(self, root: etree._Element) -> None:
        spec = self.report["specification"]
        parts = _el(_el(root, "Product"), "PartSet", n="1")
        part = _el(parts, "Part", id=self.ids("part"))
        _attributes(part, [("frame.title", spec["title"]),
                           ("frame.family", self.index.spec.family)])
        _el(part, "UUID", str(uuid.uuid5(_QP_NAMESPACE, f"part:{spec['revision']}")))
        _el(part, "ModelNumber", spec["id"])
        _el(part, "Version", spec["revision"])

    def feature_sections(self, root: etree._Element) -> None:
        if not self.features:
            return
        box, n = _el(root, "Features"), str(len(self.features))
        defs = _el(box, "FeatureDefinitions", n=n)
        noms = _el(box, "FeatureNominals", n=n)
        items = _el(box, "FeatureItems", n=n)
        for f in self.features:
            d = _el(defs, f"{f.shape}FeatureDefinition", id=self.ids("feature-definition", f.name))
            if f.shape == "Circle":
                _el(d, "InternalExternal", "INTERNAL")
                _el(d, "Diameter", _dec(f.diameter_mm or 0.0))
            elif f.shape == "OppositeParallelPlanes" and f.slot is not None:
                width, length, depth, _ = f.slot
                _el(d, "InternalExternal", "INTERNAL")
                _el(d, "Width", _dec(width))
                _el(d, "Length", _dec(length))
                _el(_el(d, "EndType"), "SlotEndEnum", "FLAT")
                _el(d, "Depth", _dec(depth))
            nom = _el(noms, f"{f.shape}FeatureNominal", id=self.ids("feature-nominal", f.name))
            _el(nom, "Name", f.name)
            _el(nom, "FeatureDefinitionId", self.ids("feature-definition", f.name))
            if f.shape == "OppositeParallelPlanes" and f.slot is not None:
                a = math.radians(f.slot[3])
                plane = _el(nom, "CenterPlane")
                _el(plane, "Point", _vec(*f.location))
                _el(plane, "Normal", _vec(-math.sin(a), math.cos(a), 0.0))
                _el(nom, "LengthVector", _vec(math.cos(a), math.sin(a), 0.0))
                _el(nom, "DepthVector", _vec(0.0, 0.0, -1.0))
            else:
                _el(nom, "Location", _vec(*f.location))
                _el(nom, "Normal", _vec(0.0, 0.0, 1.0))
            item = _el(items, f"{f.shape}FeatureItem", id=self.ids("feature-item", f.name))
            _el(item, "FeatureNominalId", self.ids("feature-nominal", f.name))
            _el(item, "FeatureName", f.name)
            _el(item, "CoordinateSystemId", self.ids("frame", f.region))
            _el(_el(_el(_el(item, "DeterminationMode"), "Checked"), "CheckDetails"), "Measured")

    def characteristics(self, root: etree._Element) -> None:
        box, n = _el(root, "Characteristics"), str(len(self.reqs))
        _el(box, "FormalStandardId", self.ids("standard"))
        defs = _el(box, "CharacteristicDefinitions", n=n)
        noms = _el(box, "CharacteristicNominals", n=n)
        items = _el(box, "CharacteristicItems", n=n)
        for q in self.reqs:
            rid, kind = q["id"], KINDS[q["characteristic"]]
            d = _el(defs, f"{kind.qif}CharacteristicDefinition", id=self.ids("c-def", rid))
            _el(d, "Description", self.index.requirements[rid].description or
                q["characteristic"].replace("_", " "))
            self.tolerance(d, q, kind)
            nom = _el(noms, f"{kind.qif}CharacteristicNominal", id=self.ids("c-nominal", rid))
            _el(nom, "CharacteristicDefinitionId", self.ids("c-def", rid))
            _ids_array(nom, "FeatureNominalIds",
                       [self.ids("feature-nominal", f) for f in self.links[rid]])
            _el(nom, "Name", rid)
            if kind.zone is None and q["nominal_mm"] is not None:
                _el(nom, "TargetValue", _dec(q["nominal_mm"]))
            if kind.qif == "DistanceBetween":   # projected centres in the region plane
                _el(nom, "AnalysisMode", "TWODIMENSIONAL")
            item = _el(items, f"{kind.qif}CharacteristicItem", id=self.ids("c-item", rid))
            _attributes(item, [("frame.characteristic", q["characteristic"]),
                               ("frame.region", q["region"]), ("frame.feature", q["feature"]),
                               ("frame.relates", q["relates"]), ("frame.datums", q["datums"]),
                               ("frame.brought_in_by", q.get("brought_in_by"))])
            _el(item, "Name", rid)
            _el(_el(item, "CharacteristicDesignator"), "Designator", rid)
            _ids_array(item, "FeatureItemIds",
                       [self.ids("feature-item", f) for f in self.links[rid]])
            _el(item, "CharacteristicNominalId", self.ids("c-nominal", rid))

    def tolerance(self, d: etree._Element, q: Mapping[str, Any], kind: _Kind) -> None:
        """Eq. 20 as limits around the nominal, eq. 21 as a zone or an upper limit."""
        if kind.zone is not None:
            _el(d, "ToleranceValue", _dec(q["upper_limit_mm"]))
            if kind.datums and q["datums"]:
                _el(d, "DatumReferenceFrameId", self.ids("drf", "|".join(q["datums"])))
            if kind.qif in ("Position", "Parallelism"):
                # a hole's axis is RFS; a groove floor is a surface, no feature of size
                _el(d, "MaterialCondition", "REGARDLESS" if kind.qif == "Position" else "NONE")
            if kind.zone:
                _el(_el(d, "ZoneShape"), kind.zone)
            return
        tol = _el(d, "Tolerance")
        if q["tolerance_mm"] is not None:
            _el(tol, "MaxValue", _dec(q["tolerance_mm"]))
            _el(tol, "MinValue", _dec(-q["tolerance_mm"]))
            _el(tol, "DefinedAsLimit", "false")
        else:
            _el(tol, "MaxValue", _dec(q["upper_limit_mm"]))
            _el(tol, "DefinedAsLimit", "true")
        if kind.what:
            members = f": {', '.join(q['relates'])}" if q["relates"] else ""
            _el(d, "WhatToMeasure", kind.what + members)

    def results(self, root: etree._Element, created: datetime | None) -> None:
        rep = self.report
        outcome = INSPECTION_STATUS[rep["outcome"]]
        box = _el(root, "Results")
        mr = _el(_el(box, "MeasurementResultsSet", n="1"), "MeasurementResults",
                 id=self.ids("results"))
        verdict = rep.get("verdict") or {}
        _attributes(mr, [("frame.outcome", rep["outcome"]), ("frame.rule", verdict.get("rule")),
                         ("frame.authorized_by", verdict.get("authorized_by")),
                         ("frame.nonconforming", verdict.get("nonconforming")),
                         ("frame.unresolved_reason", rep.get("unresolved_reason")),
                         ("frame.sorted_to", rep.get("sorted_to"))])
        trace = _el(mr, "InspectionTraceability")
        if rep["order_id"]:
            _el(trace, "OrderNumber", rep["order_id"])
        _el(trace, "ReportNumber", rep["episode_id"])
        if created is not None:
            _el(trace, "ReportPreparationDate", created.isoformat())
        _el(mr, "ThisResultsInstanceQPId", self.qpid("results"))
        if self.reqs:
            chars = _el(_el(mr, "MeasuredCharacteristics"), "CharacteristicMeasurements",
                        n=str(len(self.reqs)))
            for q in self.reqs:
                self.measurement(chars, q)
        _el(_el(mr, "InspectionStatus"), "InspectionStatusEnum", outcome)
        _ids_array(mr, "ActualComponentIds", [self.ids("component")])
        comp = _el(_el(_el(box, "ActualComponentSets", n="1"), "ActualComponentSet", n="1"),
                   "ActualComponent", id=self.ids("component"))
        if rep["part_serial"]:
            _el(comp, "SerialNumber", rep["part_serial"])
        _el(_el(comp, "Status"), "InspectionStatusEnum", outcome)

    def measurement(self, chars: etree._Element, q: Mapping[str, Any]) -> None:
        rid, kind = q["id"], KINDS[q["characteristic"]]
        m = _el(chars, f"{kind.qif}CharacteristicMeasurement", id=self.ids("c-measurement", rid))
        ev = q.get("evidence") or {}
        rejected = [a for a in q.get("attempts", []) if not a["admissible"]]
        codes = sorted({f for a in rejected for f in a["failures"]})
        _attributes(m, [("frame.status", q["status"]),
                        ("frame.scan_sha256", ev.get("scan_sha256")),
                        ("frame.scan_command_id", ev.get("scan_command_id")),
                        ("frame.configuration", ev.get("configuration")),
                        ("frame.physical_slot", ev.get("physical_slot")),
                        ("frame.relation_of", ev.get("relation_of")),
                        ("frame.rejected_attempts", len(rejected) or None),
                        ("frame.rejection_failures", codes)])
        status = _el(m, "Status")
        if q["status"] in CHARACTERISTIC_STATUS:
            _el(status, "CharacteristicStatusEnum", CHARACTERISTIC_STATUS[q["status"]])
        else:
            _el(status, "OtherCharacteristicStatus", str(q["status"]))
        _el(m, "CharacteristicItemId", self.ids("c-item", rid))
        _el(m, "ActualComponentId", self.ids("component"))
        if q["measured_mm"] is not None:
            _el(m, "Value", _dec(q["measured_mm"]), linearUnit="mm")


def qif_document(report: dict[str, Any], index: SpecIndex, *,
                 created: datetime | None = None) -> bytes:
    """The closed episode's report as a QIF 3.0 Results document (UTF-8 XML bytes)."""
    if not report.get("closed") or report.get("outcome") not in INSPECTION_STATUS:
        raise EpisodeStillOpen(f"episode {report.get('episode_id')!r} is still running: it has "
                               "no inspection result yet")
    if report["specification"]["revision"] != index.revision:
        raise ValueError(f"the report cites revision {report['specification']['revision']!r}, "
                         f"the index is {index.revision!r}")
    root = _Writer(report, index).document(created)
    return bytes(etree.tostring(root, xml_declaration=True, encoding="UTF-8",
                                pretty_print=True))


@cache
def _schema(folder: Path) -> etree.XMLSchema:
    return etree.XMLSchema(etree.parse(str(folder / "QIFApplications" / "QIFDocument.xsd")))


def validate(xml: bytes, schema_dir: Path) -> list[str]:
    """Schema errors of a QIF document against the QIF 3.0 set in `schema_dir` ([] if valid)."""
    top = schema_dir / "QIFApplications" / "QIFDocument.xsd"
    if not top.is_file():
        raise FileNotFoundError(f"no QIF 3.0 schema at {top}")
    try:
        tree = etree.ElementTree(etree.fromstring(xml, etree.XMLParser(resolve_entities=False)))
    except etree.XMLSyntaxError as exc:
        return [f"not well-formed XML: {exc}"]
    schema = _schema(schema_dir.resolve())
    if schema.validate(tree):
        return []
    return [f"line {e.line}: {e.message}" for e in schema.error_log]
