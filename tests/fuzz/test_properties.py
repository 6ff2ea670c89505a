"""Adversarial specifications and work orders: each ends in a valid result or a clear error.

The contract under test: the specification validator returns a `Specification` or raises
`SpecificationInvalid` (a ValueError) whose every error names a path and a message; the work-order
schema returns a `WorkOrderCreate` or raises pydantic's ValidationError (a ValueError); nothing
else escapes and what is accepted can be stored (strict JSON, the same revision when re-read).
Inputs are shipped specifications with random parts replaced, deleted, duplicated or extended, deep
and wide concept graphs, unknown identifiers, unicode and wrong units; scans are fuzzed in
test_scan_properties.py.

Each input the code once did not survive (a finding of this suite) has a plain test of its
own, named after what it now does.

`FRAME_FUZZ_EXAMPLES` (default 40) sets the examples per property; `=2000` runs it large.
"""

from __future__ import annotations

import copy
import json
import os
import sys
from typing import Any

import pytest
from hypothesis import HealthCheck, currently_in_test_context, event, example, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from app.api.schemas import WorkOrderCreate
from app.domain.episode.events import WorkOrderAccepted, to_payload
from app.domain.scope import expand
from app.domain.spec import (
    Specification,
    SpecificationInvalid,
    SpecIndex,
    canonical_json,
    parse_specification,
    revision,
)
from app.ledger.canonical import canonical_json as ledger_json
from app.mes import allowed_hosts, host_allowed
from app.service import episode_id_for
from tests.factories import SPECS, spec_document

EXAMPLES = int(os.environ.get("FRAME_FUZZ_EXAMPLES", "40"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, database=None, print_blob=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
SPEC_NAMES = sorted(p.name.removesuffix(".yaml") for p in SPECS.glob("*.yaml")
                    if ".specimen" not in p.name)
DOCS = {name: spec_document(name) for name in SPEC_NAMES}

ODD_TEXT = st.one_of(
    st.text(max_size=24),
    st.sampled_from(["", " ", "\x00", "\ud800", "mm", "inch", "µm", "𝔘𝔫𝔦", "\u202eRTL", "e\u0301",
                     "a" * 300, "face_A", "H1", "cube-l1", "../etc", "1e999", "NaN"]),
)
ODD_SCALAR = st.one_of(st.none(), st.booleans(), st.integers(-(2**70), 2**70),
                       st.floats(allow_nan=False, allow_infinity=False), ODD_TEXT)
ODD = st.recursive(ODD_SCALAR, lambda inner: st.lists(inner, max_size=4)
                   | st.dictionaries(ODD_TEXT, inner, max_size=3), max_leaves=8)
IDENTIFIER = st.from_regex(r"\A[A-Za-z][A-Za-z0-9_.\-]{0,20}\Z")


def _reject_constant(name: str) -> None:
    raise AssertionError(f"canonical form holds {name}, which strict JSON has no way to write")


def strict_json(text: str) -> Any:
    """Parse JSON that must be standard: NaN and Infinity literals are an error."""
    return json.loads(text, parse_constant=_reject_constant)


def outcome(document: Any) -> Specification | None:
    """The spec, or None after checking the refusal is SpecificationInvalid with located errors."""
    try:
        spec = parse_specification(document)
    except SpecificationInvalid as exc:
        assert exc.errors and str(exc)
        for err in exc.errors:
            assert isinstance(err.path, str) and isinstance(err.message, str) and err.message
        _event("specification refused")
        return None
    _event("specification accepted")
    return spec


def _event(name: str) -> None:
    """Count an outcome in hypothesis's statistics when a hypothesis test is running."""
    if currently_in_test_context():
        event(name)


def assert_storable(spec: Specification) -> None:
    """Accepted means storable: strict JSON, and re-reading the stored form gives it back."""
    stored = spec.model_dump(mode="json", by_alias=True)
    strict_json(canonical_json(spec))
    ledger_json(stored)
    again = parse_specification(stored)
    assert again == spec and revision(again) == revision(spec)


def _slots(node: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every path below the root of a decoded document."""
    out = [path] if path else []
    if isinstance(node, dict):
        for key, value in node.items():
            out += _slots(value, (*path, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            out += _slots(value, (*path, i))
    return out


def _parent(doc: Any, path: tuple[Any, ...]) -> Any:
    for step in path[:-1]:
        doc = doc[step]
    return doc


@st.composite
def mutated_specs(draw: st.DrawFn) -> dict[str, Any]:
    """A shipped specification with one to three parts retyped (a new value of the same type),
    replaced by anything, deleted, doubled or extended with an unknown key."""
    doc = copy.deepcopy(DOCS[draw(st.sampled_from(SPEC_NAMES))])
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(_slots(doc)))
        parent, key = _parent(doc, path), path[-1]
        action = draw(st.sampled_from(["retype", "retype", "replace", "delete", "double",
                                       "extend"]))
        old = parent[key]
        if action == "retype" and isinstance(old, str):
            parent[key] = draw(st.text(max_size=40))
        elif action == "retype" and isinstance(old, float | int) and not isinstance(old, bool):
            parent[key] = draw(st.floats(-1e4, 1e4) | st.integers(-10, 10_000))
        elif action == "replace":
            parent[key] = draw(ODD)
        elif action == "delete":
            del parent[key]
        elif action == "double" and isinstance(parent, list):
            parent.insert(key, copy.deepcopy(parent[key]))
        elif isinstance(parent, dict):
            parent[draw(ODD_TEXT)] = draw(ODD)
        if not _slots(doc):
            break
    return doc


@FUZZ
@given(mutated_specs())
def test_a_mutated_specification_is_accepted_and_storable_or_refused_with_located_errors(
        doc: dict[str, Any]) -> None:
    spec = outcome(doc)
    if spec is not None:
        assert_storable(spec)


@FUZZ
@given(st.one_of(ODD_SCALAR, st.lists(ODD, max_size=3)))
def test_a_document_that_is_not_a_mapping_is_refused(document: Any) -> None:
    with pytest.raises(SpecificationInvalid, match="mapping"):
        parse_specification(document)


REFERENCES = [  # (list, field, is a list of ids)
    ("concepts", "requirements", True), ("concepts", "includes", True),
    ("requirements", "region", False), ("requirements", "datums", True),
    ("features", "region", False), ("datums", "region", False),
]


@FUZZ
@given(name=st.sampled_from(SPEC_NAMES), ref=st.sampled_from(REFERENCES), data=st.data())
def test_every_unknown_identifier_is_named_in_the_refusal(
        name: str, ref: tuple[str, str, bool], data: st.DataObject) -> None:
    doc = copy.deepcopy(DOCS[name])
    items, field_name, many = ref
    if not doc.get(items):
        return
    # a relation names no region or datum of its own (its datums are checked: see below)
    item = data.draw(st.sampled_from([x for x in doc[items] if not x.get("relates")]))
    known = {x["id"] for section in ("concepts", "regions", "features", "datums", "requirements")
             for x in doc.get(section, [])}
    unknown = data.draw(IDENTIFIER.map(lambda i: "no_" + i).filter(lambda i: i not in known))
    item[field_name] = [*item.get(field_name, []), unknown] if many else unknown
    with pytest.raises(SpecificationInvalid) as refused:
        parse_specification(doc)
    assert unknown in {e.identifier for e in refused.value.errors}, refused.value.errors


def test_an_unknown_datum_on_a_relation_is_named_in_the_refusal() -> None:
    doc = copy.deepcopy(DOCS["block-l1"])
    relation = next(r for r in doc["requirements"] if r.get("relates"))
    relation["datums"] = ["NO-SUCH-DATUM"]
    with pytest.raises(SpecificationInvalid) as refused:
        parse_specification(doc)
    assert "NO-SUCH-DATUM" in {e.identifier for e in refused.value.errors}


@FUZZ
@given(name=st.sampled_from(SPEC_NAMES), units=ODD_TEXT.filter(lambda u: u != "mm"))
def test_a_unit_other_than_mm_is_refused_at_units(name: str, units: str) -> None:
    doc = copy.deepcopy(DOCS[name]) | {"units": units}
    with pytest.raises(SpecificationInvalid) as refused:
        parse_specification(doc)
    assert [e.path for e in refused.value.errors] == ["units"]


@FUZZ
@given(name=st.sampled_from(SPEC_NAMES), title=st.text(min_size=1, max_size=200),
       alias=st.text(max_size=60))
def test_unicode_titles_and_aliases_are_kept_exactly_through_the_stored_form(
        name: str, title: str, alias: str) -> None:
    doc = copy.deepcopy(DOCS[name])
    doc["title"] = title
    doc["concepts"][0]["aliases"] = [*doc["concepts"][0].get("aliases", []), alias]
    spec = outcome(doc)
    if spec is not None:
        assert spec.title == title and alias in spec.concepts[0].aliases
        assert_storable(spec)


def with_concept_graph(depth: int, shape: str) -> dict[str, Any]:
    """The cube spec plus `depth` group concepts: a chain, a ring or a fan off one root."""
    doc = copy.deepcopy(DOCS["cube-l1"])
    leaf = doc["requirements"][0]["id"]
    ids = [f"g{i}" for i in range(depth)]
    if shape == "fan":
        links = [ids[1:]] + [[] for _ in ids[1:]]
    else:
        links = [[ids[i + 1]] for i in range(depth - 1)] + [[ids[0]] if shape == "ring" else []]
    doc["concepts"] += [{"id": cid, "kind": "group", "name": f"group {cid}", "includes": inc,
                         "requirements": [leaf] if i == depth - 1 else []}
                        for i, (cid, inc) in enumerate(zip(ids, links, strict=True))]
    return doc


def assert_graph_outcome(depth: int, shape: str) -> None:
    """A ring is refused as a cycle; a chain or fan is accepted and its root expands to the leaf."""
    doc = with_concept_graph(depth, shape)
    spec = outcome(doc)
    if shape == "ring":
        assert spec is None
        with pytest.raises(SpecificationInvalid, match="expansion cycle"):
            parse_specification(doc)
        return
    assert spec is not None
    assert doc["requirements"][0]["id"] in expand(SpecIndex(spec), ["g0"])


@FUZZ
@given(depth=st.integers(1, 400), shape=st.sampled_from(["chain", "ring", "fan"]))
def test_concept_graphs_expand_or_are_refused_as_cycles(depth: int, shape: str) -> None:
    assert_graph_outcome(depth, shape)


@pytest.mark.parametrize("shape", ["chain", "ring"])
def test_a_concept_graph_two_thousand_deep_is_validated_without_recursion(shape: str) -> None:
    assert_graph_outcome(2_000, shape)


def with_relations(count: int) -> dict[str, Any]:
    """The cube spec plus `count` consistency relations between its first two requirements."""
    doc = copy.deepcopy(DOCS["cube-l1"])
    a, b = doc["requirements"][0]["id"], doc["requirements"][1]["id"]
    doc["requirements"] += [{"id": f"rel{i}", "characteristic": "consistency",
                             "relates": [a, b], "upper_limit_mm": 0.1} for i in range(count)]
    return doc


def validation_calls(doc: dict[str, Any]) -> int:
    """How many Python and C function calls one validation of `doc` (which must be accepted)
    makes: the work it does, counted the same on an idle and a loaded host (its wall time is
    in `python -m bench.spec_validation`)."""
    calls = 0

    def count(frame: object, event: str, arg: object) -> None:
        nonlocal calls
        if event in ("call", "c_call"):
            calls += 1

    sys.setprofile(count)
    try:
        accepted = outcome(doc)
    finally:
        sys.setprofile(None)
    assert accepted is not None
    return calls


def test_validation_work_grows_linearly_with_the_number_of_requirements() -> None:
    small, large = validation_calls(with_relations(400)), validation_calls(with_relations(1600))
    # linear: about 4x; a lookup rebuilt per relation (what the fuzz suite found) was 16x
    assert large < 6 * small, f"4x the requirements made {large / small:.1f}x the calls"


@pytest.mark.parametrize("value", [float("nan"), float("inf"), float("-inf")])
def test_a_non_finite_number_in_a_specification_is_refused(value: float) -> None:
    doc = copy.deepcopy(DOCS["cube-l1"])
    bilateral = next(r for r in doc["requirements"] if "nominal_mm" in r)
    bilateral["nominal_mm"] = value
    with pytest.raises(SpecificationInvalid, match="nominal_mm"):
        parse_specification(doc)


REVISION = "0" * 64
ORDER_FIELDS = {
    "order_id": st.one_of(st.from_regex(r"\A[A-Za-z0-9][A-Za-z0-9_.:\-/]{0,20}\Z"), ODD),
    "specification": st.one_of(st.just(REVISION), st.from_regex(r"\A[0-9a-f]{64}\Z"), ODD),
    "instruction": st.one_of(st.text(min_size=1, max_size=80), ODD),
    "part_serial": st.one_of(st.from_regex(r"\A[A-Za-z0-9][A-Za-z0-9_.\-]{0,20}\Z"), ODD),
    "cell": st.one_of(st.text(min_size=1, max_size=64), ODD),
    "budgets": st.one_of(st.dictionaries(st.sampled_from(["look_rounds", "reorients",
                                                          "model_retries", "sort_attempts"]),
                                         st.integers(-5, 30)), ODD),
    "method": st.one_of(st.sampled_from(["frame", "exhaustive", "vlm_direct"]), ODD),
    "callback_url": st.one_of(st.none(), st.sampled_from([
        "http://mes.example.com/cb", "https://user:pw@mes.example.com/", "ftp://x/",
        "http://[::1]:8080/x", "http://MES.Example.COM./cb", "http://xn--bcher-kva.example/",
        "http://bücher.example/", "https://" + "a" * 2000 + ".com/", "javascript:alert(1)"]),
        ODD),
}
REQUIRED = ("order_id", "specification", "instruction", "part_serial")
orders = st.fixed_dictionaries({k: ORDER_FIELDS[k] for k in REQUIRED}, optional={
    **{k: v for k, v in ORDER_FIELDS.items() if k not in REQUIRED}, "priority": ODD})


@FUZZ
@given(orders.map(lambda o: json.loads(json.dumps(o))))
def test_a_work_order_is_accepted_into_a_storable_event_or_refused_with_field_errors(
        body: dict[str, Any]) -> None:
    try:
        order = WorkOrderCreate.model_validate(body)
    except ValidationError as exc:
        assert isinstance(exc, ValueError) and exc.errors()
        assert all(e["loc"] and e["msg"] for e in exc.errors())
        event("work order refused")
        return
    event("work order accepted")
    assert order.callback_url is None or not (order.callback_url.username
                                              or order.callback_url.password)
    accepted = WorkOrderAccepted(
        episode_id=episode_id_for(order.order_id), order_id=order.order_id,
        specification=order.specification, specification_id="spec", instruction=order.instruction,
        part_serial=order.part_serial, cell=order.cell, budgets=order.budgets,
        method=order.method, callback_url=str(order.callback_url) if order.callback_url else None)
    assert strict_json(ledger_json(to_payload(accepted)))["order_id"] == order.order_id
    if order.callback_url is not None and order.callback_url.host:
        assert host_allowed(str(order.callback_url), allowed_hosts(order.callback_url.host))


LABEL = st.from_regex(r"\A[a-z0-9]([a-z0-9\-]{0,10}[a-z0-9])?\Z")


@FUZZ
@example(sub=["a"], base=["example", "com"], other="evil-example.com")
@given(sub=st.lists(LABEL, min_size=1, max_size=3), base=st.lists(LABEL, min_size=1, max_size=3),
       other=st.lists(LABEL, min_size=1, max_size=4).map(".".join))
def test_a_wildcard_callback_host_allows_its_subdomains_and_nothing_else(
        sub: list[str], base: list[str], other: str) -> None:
    suffix = ".".join(base)
    allowed = ("*." + suffix,)
    assert host_allowed(f"https://{'.'.join(sub)}.{suffix}/cb", allowed)
    assert not host_allowed(f"https://{suffix}/cb", allowed)
    assert host_allowed(f"https://{other}/cb", allowed) == other.endswith("." + suffix)


@FUZZ
@given(st.text(min_size=1, max_size=64), st.text(min_size=1, max_size=64))
def test_distinct_order_ids_never_share_an_episode(a: str, b: str) -> None:
    assert episode_id_for(a) == episode_id_for(a)
    assert (episode_id_for(a) == episode_id_for(b)) == (a == b)
