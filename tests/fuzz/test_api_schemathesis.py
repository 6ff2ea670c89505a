"""Schemathesis against the service's own OpenAPI document, served for real.

The app runs in uvicorn on a loopback port (tests/http.py) over a fresh SQLite ledger that holds
one closed and one open episode, and every request carries a key with every role, so the fuzzer
gets past authentication and reaches the handlers. A path parameter naming an episode, a
specification revision, a work order or a plot is drawn either by schemathesis or from the ids
that exist, so the deep paths (reports, PDF, QIF, plots of a closed episode) are fuzzed too.

What must hold for every generated request, valid or not (positive and negative generation):
no 5xx; a documented response body matches its schema; the status code, content type and
headers are the documented ones (app/api/openapi.py documents every error as problem+json);
every 4xx is an RFC 9457 problem document whose `status` is the response's.

CI runs a few examples per operation (about 30 s); `FRAME_FUZZ_EXAMPLES=200` runs it large, and
`FRAME_FUZZ_SEED` replays a run (the seed is printed with the tally at the end).
"""

from __future__ import annotations

import os
import random
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest
import schemathesis
from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st
from schemathesis import checks
from schemathesis.checks import CheckFunction
from schemathesis.generation import GenerationMode

from app.api.app import create_app
from app.bootstrap import bootstrap
from app.harness import InProcessCell
from app.reports.audit import audit_report
from tests.http import serve_in_thread

EXAMPLES = int(os.environ.get("FRAME_FUZZ_EXAMPLES", "8"))
SEED = int(os.environ.get("FRAME_FUZZ_SEED") or random.SystemRandom().getrandbits(64))
CHECK_NAMES = ["not_a_server_error", "response_schema_conformance", "status_code_conformance",
               "content_type_conformance", "response_headers_conformance"]
CHECKS: list[CheckFunction] = [getattr(checks, name) for name in CHECK_NAMES]
# Collection lists the operations from the app itself (nothing is connected to); the test below
# holds the document the running service serves to the same list.
OPERATIONS = sorted(f"{method.upper()} {path}"
                    for path, item in create_app(bootstrap()).openapi()["paths"].items()
                    for method in item)
PROBLEM_FIELDS = {"type": str, "title": str, "status": int, "detail": str}


@dataclass
class Served:
    """The running API, the ids that exist in its ledger, and what the fuzzer got back."""

    base_url: str
    authorization: str
    known: dict[str, list[str]]
    tally: Counter[tuple[str, int]] = field(default_factory=Counter)


@pytest.fixture(scope="module")
def served(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Served]:
    """The API over a fresh SQLite ledger with one closed and one open episode."""
    cell = InProcessCell(Path(tmp_path_factory.mktemp("fuzz-api")))
    # No worker heartbeats in this process: /readyz checks the database and migrations only.
    cell.container.settings.ready_roles = ""
    closed = cell.run(cell.start("WO-FUZZ-1"))
    opened = cell.start("WO-FUZZ-2", seed=12)
    assert closed.state.order is not None
    rev = closed.state.order.specification
    report = audit_report(cell.container.catalog.index(rev), closed,
                          cell.container.service.load_scans)
    known = {"episode_id": [closed.episode_id, opened],
             "mes_order_id": ["WO-FUZZ-1", "WO-FUZZ-2"],
             "revision": [rev], "name": report.plot_names()}
    try:
        with serve_in_thread(cell.container) as client:
            run = Served(str(client.base_url).rstrip("/"), client.headers["authorization"], known)
            yield run
        statuses = Counter(status for (_, status), n in run.tally.items() for _ in range(n))
        print(f"\nschemathesis: {sum(run.tally.values())} requests over "
              f"{len({op for op, _ in run.tally})} operations, seed {SEED}, by status "
              f"{dict(sorted(statuses.items()))}")
    finally:
        cell.close()


@pytest.fixture(scope="module")
def api_schema(served: Served) -> schemathesis.BaseSchema:
    """The OpenAPI document as the running service serves it, configured for this run."""
    config = schemathesis.Config.from_dict({"seed": SEED, "generation": {"max-examples": EXAMPLES}})
    schema = schemathesis.openapi.from_url(f"{served.base_url}/openapi.json", config=config,
                                           timeout=30)

    @schema.hook
    def flatmap_path_parameters(context: schemathesis.HookContext,
                                path_parameters: dict[str, Any] | None
                                ) -> st.SearchStrategy[Any]:
        """Keep the generated value or put an id that exists in its place."""
        names = [n for n in path_parameters or {} if n in served.known]
        if not names:
            return st.just(path_parameters)
        choices = st.fixed_dictionaries({
            n: st.sampled_from([path_parameters[n], *served.known[n]]) for n in names})
        return choices.map(lambda chosen: {**(path_parameters or {}), **chosen})

    return schema


def assert_problem(status: int, content_type: str, body: Any) -> None:
    """A 4xx answer is an RFC 9457 problem document that states its own status."""
    assert content_type.startswith("application/problem+json"), content_type
    assert isinstance(body, dict), body
    for name, kind in PROBLEM_FIELDS.items():
        assert isinstance(body.get(name), kind), (name, body)
    assert body["status"] == status and body["type"].startswith("urn:frame:problem:"), body


def test_the_served_document_lists_the_operations_under_test(
        api_schema: schemathesis.BaseSchema) -> None:
    served_ops = {op.ok().label for op in api_schema.get_all_operations()}
    assert served_ops == set(OPERATIONS)


@pytest.mark.parametrize("label", OPERATIONS)
def test_no_request_gets_a_server_error_or_an_answer_outside_the_schema(
        label: str, api_schema: schemathesis.BaseSchema, served: Served) -> None:
    method, path = label.split(" ", 1)
    operation = api_schema[path][method]
    cases = st.one_of(operation.as_strategy(GenerationMode.POSITIVE),
                      operation.as_strategy(GenerationMode.NEGATIVE))

    @seed(SEED)
    @settings(max_examples=2 * EXAMPLES, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(case=cases)
    def exchange(case: schemathesis.Case) -> None:
        response = case.call(base_url=served.base_url,
                             headers={"authorization": served.authorization}, timeout=60)
        served.tally[(label, response.status_code)] += 1
        case.validate_response(response, checks=CHECKS)
        if 400 <= response.status_code < 500:
            assert_problem(response.status_code, response.headers.get("content-type", [""])[0],
                           response.json())

    exchange()
