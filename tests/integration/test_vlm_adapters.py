"""The OpenAI-compatible VLM adapters over real HTTP, against the fake server of tests/vlm_fake:
the request shapes, the bounded retries and re-asks with their attempt log, the wiring from
settings and from a cell configuration, and the preflight probe."""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import httpx
import pytest
from pydantic import SecretStr

from app.bootstrap import Settings, bootstrap
from app.cell.config import VlmDevice
from app.cell.devices import DeviceFault, DeviceUnreachable
from app.cell.vlm import probe, schema_violations
from app.domain.episode import events as ev
from app.domain.episode.replay import replay
from app.domain.scope import GroundingRejected, validate_grounding
from app.domain.spec import Specification
from app.ledger import ClaimedCommand
from app.ledger.records import RecordedEvent
from app.processes import free_port
from app.service import Episode, stream_of
from app.workers.main import handlers_for
from app.workers.model import EmbeddedModels
from app.workers.vlm import (
    ModelServiceError,
    OpenAIChatGrounder,
    OpenAIChatRegionMatcher,
    ReplyMalformed,
    ServiceRefused,
    ServiceUnreachable,
    VlmModels,
    grounding_schema,
    region_scores_schema,
)
from tests.cell import INSTRUCTION, InProcessCell
from tests.factories import cube_index, cube_spec, spec_document
from tests.vlm_fake import (
    Fail,
    FakeChatServer,
    Hang,
    Reply,
    concepts,
    data_url_images,
    fake_chat_server,
    scores,
)

MODEL = "fake-vlm"
PNG = b"\x89PNG\r\n\x1a\n" + b"\x00" * 16


@pytest.fixture
def client() -> Iterator[httpx.Client]:
    with httpx.Client() as c:
        yield c


@pytest.fixture
def delays() -> list[float]:
    """The backoff delays the adapter asked to sleep (recorded instead of slept)."""
    return []


@pytest.fixture
def grounder(fake: FakeChatServer, client: httpx.Client,
             delays: list[float]) -> OpenAIChatGrounder:
    return OpenAIChatGrounder(fake.base_url, MODEL, timeout=5.0, client=client, max_retries=2,
                              max_reasks=2, backoff_s=0.25, sleep=delays.append)


@pytest.fixture
def matcher(fake: FakeChatServer, client: httpx.Client,
            delays: list[float]) -> OpenAIChatRegionMatcher:
    return OpenAIChatRegionMatcher(fake.base_url, MODEL, timeout=5.0, client=client,
                                   max_reasks=1, sleep=delays.append)


def regions_payload(spec: Specification) -> list[dict[str, Any]]:
    """The `regions` of a MatchRegions command, as the episode dispatches them."""
    return [{"id": r.id, "description": r.description,
             "signature": r.signature.model_dump(mode="json")} for r in spec.regions]


def outcomes(attempts: list[dict[str, Any]]) -> list[tuple[str, int | None]]:
    return [(a["outcome"], a["status"]) for a in attempts]


def feedback(body: dict[str, Any]) -> str:
    """The re-ask's last user message (the problems fed back to the model)."""
    assistant, user = body["messages"][-2:]
    assert assistant["role"] == "assistant" and user["role"] == "user"
    return str(user["content"])


# ---- grounding -------------------------------------------------------------------------------


def test_grounder_returns_the_concepts_the_model_chose_with_one_accepted_attempt(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification) -> None:
    fake.script("grounding", concepts("assembly_ready", "bolt_pattern"))
    proposal = grounder.ground(INSTRUCTION, spec)
    assert proposal.value == ["assembly_ready", "bolt_pattern"] and proposal.conforms
    assert outcomes(proposal.attempts) == [("accepted", 200)]
    assert proposal.attempts[0]["attempt"] == 1 and proposal.attempts[0]["duration_s"] >= 0
    assert validate_grounding(proposal.value, cube_index()) == ("assembly_ready",
                                                                "bolt_pattern")


def test_grounding_request_constrains_the_answer_to_exactly_the_concept_ids_of_s(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification) -> None:
    fake.script("grounding", concepts("bore"))
    grounder.ground(INSTRUCTION, spec)
    (body,) = fake.requests_for("grounding")
    assert body["model"] == MODEL
    fmt = body["response_format"]
    assert fmt["type"] == "json_schema"
    assert fmt["json_schema"]["strict"] is True
    schema = fmt["json_schema"]["schema"]
    assert schema["required"] == ["concepts"] and schema["additionalProperties"] is False
    items = schema["properties"]["concepts"]
    assert items["minItems"] == 1
    record = items["items"]
    assert record["properties"]["concept"]["enum"] == [c.id for c in spec.concepts]
    assert record["properties"]["span"] == {"type": "string"}
    assert record["required"] == ["concept", "span"] and record["additionalProperties"] is False
    system, user = body["messages"]
    assert system["role"] == "system" and user["role"] == "user"
    assert INSTRUCTION in user["content"]
    for concept in spec.concepts:
        assert concept.id in user["content"] and concept.name in user["content"]
        assert all(alias in user["content"] for alias in concept.aliases)


def test_grounding_prompt_carries_no_nominal_values_or_tolerances(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification) -> None:
    fake.script("grounding", concepts("bore"))
    grounder.ground(INSTRUCTION, spec)
    sent = json.dumps(fake.requests_for("grounding")[0])
    values = {v for r in spec.requirements
              for v in (r.nominal_mm, r.tolerance_mm, r.upper_limit_mm) if v is not None}
    assert values  # the cube declares nominals and tolerances, so the check can fail
    for value in values:
        assert f"{value}" not in sent and f"{value:g} " not in sent
    for word in ("nominal", "tolerance", "upper_limit", "_mm", "H1-DIA"):
        assert word not in sent


def test_an_id_outside_s_is_reasked_with_the_rejection_fed_back_and_the_answer_accepted(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification) -> None:
    fake.script("grounding", concepts("bolt_pattern", "thread_M6"), concepts("bolt_pattern"))
    proposal = grounder.ground(INSTRUCTION, spec)
    assert proposal.value == ["bolt_pattern"] and proposal.conforms
    assert outcomes(proposal.attempts) == [("rejected", 200), ("accepted", 200)]
    assert "$.concepts[1].concept: 'thread_M6' is not one of the identifiers" in (
        proposal.attempts[0]["error"])
    assert "thread_M6" in proposal.attempts[0]["reply"]
    first, again = fake.requests_for("grounding")
    assert again["messages"][:2] == first["messages"]
    assert "thread_M6" in feedback(again) and "rejected" in feedback(again)


def test_an_id_outside_s_past_the_reasks_is_passed_on_as_produced_for_the_episode_to_reject(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification) -> None:
    fake.always("grounding", concepts("bolt_pattern", "thread_M6"))
    proposal = grounder.ground(INSTRUCTION, spec)
    assert proposal.value == ["bolt_pattern", "thread_M6"] and not proposal.conforms
    assert outcomes(proposal.attempts) == [("rejected", 200)] * 3  # 1 + max_reasks
    assert "passed on as produced" in proposal.attempts[-1]["note"]
    with pytest.raises(GroundingRejected) as rejected:
        validate_grounding(proposal.value, cube_index())
    assert rejected.value.unknown == ("thread_M6",)


@pytest.mark.parametrize(("step", "cause"), [
    pytest.param(Reply('{"concepts": ["bore"'), "malformed JSON", id="truncated-json"),
    pytest.param(Reply("The bolt pattern, I think."), "malformed JSON", id="prose"),
    pytest.param(Reply('["bore"]'), "not an object", id="array"),
    pytest.param(Reply('{"ids": ["bore"]}'), "no 'concepts' key", id="missing-key"),
    pytest.param(Reply('{"concepts": "bore"}'), "not a list", id="not-a-list"),
    pytest.param(Reply("", refusal="I cannot help with that."), "refused", id="refusal"),
])
def test_a_reply_that_stays_unlike_the_grounding_json_is_reasked_then_raises_naming_it(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification,
        step: Reply, cause: str) -> None:
    fake.always("grounding", step)
    with pytest.raises(ReplyMalformed, match=f"{cause}.*after 3 attempt") as raised:
        grounder.ground(INSTRUCTION, spec)
    assert outcomes(raised.value.attempts) == [("malformed", 200)] * 3
    reasks = fake.requests_for("grounding")[1:]
    assert len(reasks) == 2 and all(cause in feedback(r) for r in reasks)


def test_malformed_json_then_a_valid_answer_is_recovered_by_one_reask(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification) -> None:
    fake.script("grounding", Reply('{"concepts": ["bore"'), concepts("bore"))
    proposal = grounder.ground(INSTRUCTION, spec)
    assert proposal.value == ["bore"]
    assert outcomes(proposal.attempts) == [("malformed", 200), ("accepted", 200)]
    assert proposal.attempts[0]["reply"] == '{"concepts": ["bore"'


def test_a_503_is_retried_with_exponential_backoff_and_the_answer_accepted(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification,
        delays: list[float]) -> None:
    fake.script("grounding", Fail(503, "The engine is currently overloaded."),
                Fail(502, "Bad gateway"), concepts("bore"))
    proposal = grounder.ground(INSTRUCTION, spec)
    assert proposal.value == ["bore"]
    assert outcomes(proposal.attempts) == [("refused", 503), ("refused", 502), ("accepted", 200)]
    assert delays == [0.25, 0.5]
    assert [a.get("retry_in_s") for a in proposal.attempts] == [0.25, 0.5, None]
    assert "HTTP 503: server_error: The engine is currently overloaded" in (
        proposal.attempts[0]["error"])


def test_the_servers_retry_after_is_honoured_up_to_the_backoff_cap(
        fake: FakeChatServer, client: httpx.Client, spec: Specification,
        delays: list[float]) -> None:
    g = OpenAIChatGrounder(fake.base_url, MODEL, client=client, max_retries=2,
                           max_backoff_s=3.0, sleep=delays.append)
    fake.script("grounding", Fail(429, "Rate limit reached", "requests", retry_after=1.5),
                Fail(503, "overloaded", retry_after=60), concepts("bore"))
    assert g.ground(INSTRUCTION, spec).value == ["bore"]
    assert delays == [1.5, 3.0]


def test_a_5xx_that_persists_raises_after_the_bounded_retries_with_every_attempt_logged(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification,
        delays: list[float]) -> None:
    fake.always("grounding", Fail(500, "The server had an error while processing your request."))
    with pytest.raises(ServiceRefused, match="HTTP 500: server_error: The server had an error"
                       ) as refused:
        grounder.ground(INSTRUCTION, spec)
    assert refused.value.status == 500 and refused.value.code == 500
    assert outcomes(refused.value.attempts) == [("refused", 500)] * 3
    assert len(fake.requests_for("grounding")) == 3 and delays == [0.25, 0.5]


@pytest.mark.parametrize("status", [400, 401, 404])
def test_a_client_error_is_not_retried(fake: FakeChatServer, grounder: OpenAIChatGrounder,
                                       spec: Specification, status: int) -> None:
    fake.always("grounding", Fail(status, "no such thing", "invalid_request_error"))
    with pytest.raises(ServiceRefused, match=f"HTTP {status}") as refused:
        grounder.ground(INSTRUCTION, spec)
    assert outcomes(refused.value.attempts) == [("refused", status)]
    assert len(fake.requests_for("grounding")) == 1


def test_a_reply_slower_than_the_timeout_is_retried_then_raises_naming_the_timeout(
        fake: FakeChatServer, client: httpx.Client, spec: Specification,
        delays: list[float]) -> None:
    fake.script("grounding", Hang(10.0), Hang(10.0))
    impatient = OpenAIChatGrounder(fake.base_url, MODEL, timeout=0.3, client=client,
                                   max_retries=1, sleep=delays.append)
    started = time.monotonic()
    with pytest.raises(ServiceUnreachable, match="timeout: no reply .* within 0.3 s") as raised:
        impatient.ground(INSTRUCTION, spec)
    assert time.monotonic() - started < 2 * 0.3 + 5.0    # two 0.3 s timeouts, not the 10 s hangs
    assert outcomes(raised.value.attempts) == [("unreachable", None)] * 2


def test_a_timeout_then_an_answer_is_recovered(fake: FakeChatServer, client: httpx.Client,
                                               spec: Specification) -> None:
    fake.script("grounding", Hang(10.0), concepts("bore"))
    g = OpenAIChatGrounder(fake.base_url, MODEL, timeout=0.3, client=client, max_retries=1,
                           backoff_s=0.0)
    proposal = g.ground(INSTRUCTION, spec)
    assert proposal.value == ["bore"]
    assert outcomes(proposal.attempts) == [("unreachable", None), ("accepted", 200)]


def test_a_service_nobody_listens_on_raises_a_connection_error_after_the_retries(
        spec: Specification, delays: list[float]) -> None:
    url = f"http://127.0.0.1:{free_port()}/v1"
    with OpenAIChatGrounder(url, MODEL, timeout=2.0, max_retries=2, sleep=delays.append) as g, \
            pytest.raises(ServiceUnreachable, match="connection error: cannot reach") as raised:
        g.ground(INSTRUCTION, spec)
    assert len(raised.value.attempts) == 3 and delays == [0.5, 1.0]
    assert isinstance(raised.value, DeviceUnreachable) and raised.value.device == "vlm"


def test_the_api_key_is_sent_as_a_bearer_token(client: httpx.Client,
                                               spec: Specification) -> None:
    with fake_chat_server(api_key="sk-test-123") as keyed:
        keyed.script("grounding", concepts("bore"))
        anonymous = OpenAIChatGrounder(keyed.base_url, MODEL, client=client)
        with pytest.raises(ServiceRefused, match="HTTP 401: invalid_request_error: Incorrect"):
            anonymous.ground(INSTRUCTION, spec)
        keyed_grounder = OpenAIChatGrounder(keyed.base_url, MODEL, api_key="sk-test-123",
                                            client=client)
        assert keyed_grounder.ground(INSTRUCTION, spec).value == ["bore"]
        assert keyed.headers[-1]["authorization"] == "Bearer sk-test-123"


def test_a_2xx_body_that_is_not_a_chat_completion_is_retried_then_raises_naming_it(
        spec: Specification, delays: list[float]) -> None:
    # e.g. a captive proxy answering 200 with HTML; injected as a transport, not over loopback
    proxy = httpx.MockTransport(lambda request: httpx.Response(200, text="<html>login</html>"))
    with OpenAIChatGrounder("http://vlm.invalid/v1", MODEL, transport=proxy, max_retries=1,
                            sleep=delays.append) as g, \
            pytest.raises(ReplyMalformed, match="not a chat completion") as raised:
        g.ground(INSTRUCTION, spec)
    assert outcomes(raised.value.attempts) == [("malformed", None)] * 2


def test_model_service_errors_are_device_faults_of_the_vlm() -> None:
    assert issubclass(ModelServiceError, DeviceFault)
    assert all(issubclass(e, ModelServiceError)
               for e in (ServiceUnreachable, ServiceRefused, ReplyMalformed))
    assert issubclass(ServiceUnreachable, DeviceUnreachable)


# ---- the response schema, checked on our side -------------------------------------------------


def test_schema_violations_name_the_path_of_every_problem(spec: Specification) -> None:
    ids = [r.id for r in spec.regions]
    schema = region_scores_schema(ids)
    good = {"scores": dict.fromkeys(ids, 0.5)}
    assert schema_violations(good, schema) == []
    bad = {"scores": {**dict.fromkeys(ids[1:], 0.5), ids[1]: 1.7, ids[2]: True, "face_Z9": 0.9}}
    assert sorted(schema_violations(bad, schema)) == sorted([
        f"$.scores: missing required key '{ids[0]}'",
        "$.scores: unexpected key 'face_Z9' (not declared here)",
        f"$.scores.{ids[1]}: 1.7 is above the maximum 1",
        f"$.scores.{ids[2]}: expected number, got boolean true",
    ])
    assert schema_violations({"concepts": []}, grounding_schema(spec)) == [
        "$.concepts: needs at least 1 item(s)"]
    nullable = {"anyOf": [{"type": "string", "enum": ["a"]}, {"type": "null"}]}
    assert schema_violations(None, nullable) == [] and schema_violations("a", nullable) == []
    assert schema_violations("b", nullable) == ["$: 'b' is not one of the identifiers allowed "
                                                "here"]


# ---- region matching -------------------------------------------------------------------------


def test_the_matcher_sends_the_look_image_as_a_data_url_and_lists_every_region(
        fake: FakeChatServer, matcher: OpenAIChatRegionMatcher, spec: Specification) -> None:
    answer = {r.id: 0.1 for r in spec.regions} | {"face_A": 0.9}
    fake.script("region_scores", scores(answer))
    image = b"\xff\xd8\xff\xe0 not really a jpeg"
    assert matcher.match(image, regions_payload(spec), "look_top").value == answer
    (body,) = fake.requests_for("region_scores")
    assert data_url_images(body) == [image]
    parts = body["messages"][1]["content"]
    (image_part,) = [p for p in parts if p["type"] == "image_url"]
    assert image_part["image_url"]["url"].startswith("data:image/jpeg;base64,")
    text = " ".join(p["text"] for p in parts if p["type"] == "text")
    assert "LOOK view look_top" in text
    assert all(r.id in text and r.description in text for r in spec.regions)
    region_schema = body["response_format"]["json_schema"]["schema"]["properties"]["scores"]
    ids = [r.id for r in spec.regions]
    assert list(region_schema["properties"]) == ids and region_schema["required"] == ids
    assert region_schema["additionalProperties"] is False
    assert all(p == {"type": "number", "minimum": 0, "maximum": 1}
               for p in region_schema["properties"].values())


def test_the_media_type_of_the_data_url_is_read_from_the_image_when_not_configured(
        fake: FakeChatServer, client: httpx.Client, spec: Specification) -> None:
    sniffing = OpenAIChatRegionMatcher(fake.base_url, MODEL, client=client, image_type=None)
    fake.script("region_scores", scores({r.id: 0.5 for r in spec.regions}))
    sniffing.match(PNG, regions_payload(spec))
    (body,) = fake.requests_for("region_scores")
    url = body["messages"][1]["content"][1]["image_url"]["url"]
    assert url.startswith("data:image/png;base64,") and data_url_images(body) == [PNG]


def test_an_unknown_region_id_or_out_of_range_score_is_reasked_then_passed_on_as_produced(
        fake: FakeChatServer, matcher: OpenAIChatRegionMatcher, spec: Specification) -> None:
    fake.always("region_scores", scores({"face_A": 1.7, "face_Z9": 0.9}))
    proposal = matcher.match(b"img", regions_payload(spec))
    assert proposal.value == {"face_A": 1.7, "face_Z9": 0.9} and not proposal.conforms
    assert outcomes(proposal.attempts) == [("rejected", 200)] * 2
    error = proposal.attempts[0]["error"]
    assert "unexpected key 'face_Z9'" in error and "face_A: 1.7 is above the maximum" in error
    reask = fake.requests_for("region_scores")[1]
    assert data_url_images(reask) == [b"img"] and "face_Z9" in feedback(reask)


@pytest.mark.parametrize(("step", "error", "cause", "tries"), [
    pytest.param(Reply("{scores: }"), ReplyMalformed, "malformed JSON", 2, id="malformed"),
    pytest.param(Reply('{"scores": [0.9, 0.1]}'), ReplyMalformed, "not an object", 2,
                 id="not-an-object"),
    pytest.param(Fail(503, "The engine is currently overloaded."), ServiceRefused,
                 "HTTP 503: server_error: The engine is currently overloaded", 3, id="http-503"),
])
def test_a_matcher_reply_that_stays_unlike_region_scores_raises_naming_what_is_wrong(
        fake: FakeChatServer, matcher: OpenAIChatRegionMatcher, spec: Specification,
        step: Reply | Fail, error: type[ModelServiceError], cause: str, tries: int) -> None:
    fake.always("region_scores", step)
    with pytest.raises(error, match=cause) as raised:
        matcher.match(b"img", regions_payload(spec))
    assert len(raised.value.attempts) == tries == len(fake.requests_for("region_scores"))


# ---- wiring ----------------------------------------------------------------------------------


def test_the_openai_backend_without_a_base_url_is_refused_naming_frame_vlm_base_url(
        tmp_path: Path) -> None:
    container = bootstrap(Settings(data_dir=tmp_path))
    try:
        with pytest.raises(ValueError, match="FRAME_VLM_BASE_URL"):
            handlers_for("model", container, backend="openai")
        with pytest.raises(ValueError, match="not available for role 'robot'"):
            handlers_for("robot", container, backend="openai")
        default = handlers_for("model", container)
        assert isinstance(getattr(default["GroundInstruction"], "__self__", None),
                          EmbeddedModels)
    finally:
        container.close()


def test_the_openai_backend_grounds_through_the_service_its_settings_name(
        tmp_path: Path, fake: FakeChatServer) -> None:
    container = bootstrap(Settings(data_dir=tmp_path, vlm_base_url=fake.base_url,
                                   vlm_model="served-model", vlm_api_key=SecretStr("sk-xyz")))
    handlers = handlers_for("model", container, backend="openai")
    models = getattr(handlers["GroundInstruction"], "__self__", None)
    assert isinstance(models, VlmModels)
    try:
        fake.script("grounding", concepts("bore"))
        proposed = models.grounder.ground(INSTRUCTION, cube_spec())
        assert proposed.value == ["bore"] and models.grounder.name == "openai:served-model"
        assert fake.requests[-1]["model"] == "served-model"
        assert fake.headers[-1]["authorization"] == "Bearer sk-xyz"
    finally:
        models.close()
        container.close()


def test_a_cell_configs_vlm_section_is_enough_to_build_the_model_backend(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    with fake_chat_server(api_key="sk-cell") as keyed:
        cfg = VlmDevice(backend="openai", base_url=keyed.base_url, model="qwen3-vl-8b",
                        api_key_env="FRAME_TEST_VLM_KEY", timeout_s=4.0, max_retries=1)
        container = bootstrap(Settings(data_dir=tmp_path))
        try:
            monkeypatch.delenv("FRAME_TEST_VLM_KEY", raising=False)
            with pytest.raises(ValueError, match="FRAME_TEST_VLM_KEY is not set"):
                VlmModels.from_device(cfg, container.blobs, container.catalog)
            monkeypatch.setenv("FRAME_TEST_VLM_KEY", "sk-cell")
            models = VlmModels.from_device(cfg, container.blobs, container.catalog)
            try:
                keyed.always("grounding", Fail(503, "warming up"))
                with pytest.raises(ServiceRefused) as refused:
                    models.grounder.ground(INSTRUCTION, cube_spec())
                assert len(refused.value.attempts) == 2  # 1 + the section's max_retries
                assert keyed.requests[-1]["model"] == "qwen3-vl-8b"
                assert keyed.headers[-1]["authorization"] == "Bearer sk-cell"
                matcher = models.matcher
                assert isinstance(matcher, OpenAIChatRegionMatcher)
                assert matcher.image_type is None and matcher.timeout == 4.0
            finally:
                models.close()
            with pytest.raises(ValueError, match="backend 'sim' has no VLM server"):
                VlmModels.from_device(VlmDevice(), container.blobs, container.catalog)
        finally:
            container.close()


# ---- preflight -------------------------------------------------------------------------------


def test_the_probe_reports_ready_with_the_server_version_when_the_model_is_served() -> None:
    with fake_chat_server(served=["qwen3-vl-8b", "other"]) as server:
        report = probe("vlm", VlmDevice(backend="openai", base_url=server.base_url,
                                        model="qwen3-vl-8b"))
    assert report.ok and report.state == "ready" and report.version == "0.11.0-fake"
    assert report.endpoint == server.base_url and report.extra == {"owned_by": "vllm"}


def test_the_probe_fails_naming_the_model_a_server_does_not_serve() -> None:
    with fake_chat_server(served=["llava"]) as server:
        report = probe("vlm", VlmDevice(backend="openai", base_url=server.base_url,
                                        model="qwen3-vl-8b"))
    assert not report.ok and report.state == "model not served"
    assert "'qwen3-vl-8b' is not served" in report.detail and "llava" in report.detail


def test_the_probe_of_an_unreachable_server_names_the_url_and_the_error() -> None:
    url = f"http://127.0.0.1:{free_port()}/v1"
    started = time.monotonic()
    report = probe("vlm", VlmDevice(backend="openai", base_url=url, timeout_s=60))
    assert not report.ok and report.state == "unreachable"
    assert f"cannot reach {url}/models: ConnectError" in report.detail
    assert time.monotonic() - started < 30.0             # refused, not its 60 s timeout


def test_the_probe_reports_a_refused_key_and_a_missing_key_variable(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FRAME_TEST_VLM_KEY", "sk-wrong")
    with fake_chat_server(api_key="sk-right") as server:
        cfg = VlmDevice(backend="openai", base_url=server.base_url,
                        api_key_env="FRAME_TEST_VLM_KEY")
        refused = probe("vlm", cfg)
        monkeypatch.delenv("FRAME_TEST_VLM_KEY")
        missing = probe("vlm", cfg)
    assert not refused.ok and refused.state == "error 401" and "Incorrect API key" in (
        refused.detail)
    assert not missing.ok and missing.state == "misconfigured"
    assert "FRAME_TEST_VLM_KEY is not set" in missing.detail


def test_the_probe_of_the_sim_backend_reports_simulated() -> None:
    report = probe("vlm", VlmDevice())
    assert report.ok and report.state == "simulated" and report.backend == "sim"


# ---- whole episodes: every attempt in the ledger, nothing invalid dispatched -----------------


def sim_image_scorer(spec_doc: dict[str, Any]) -> Callable[[dict[str, Any]], str]:
    """An oracle VLM for the simulated wrist camera, answering over the fake server.

    The sim's LOOK image is JSON listing the visible regions' signatures; a region scores 0.95
    when its declared signature is visible, 0.05 otherwise, 0.5 for a blurred image.
    """
    signature = {r["id"]: r.get("signature") for r in spec_doc["regions"]}

    def answer(body: dict[str, Any]) -> str:
        (image,) = data_url_images(body)
        seen = json.loads(image)
        schema = body["response_format"]["json_schema"]["schema"]["properties"]["scores"]
        visible = [v["signature"] for v in seen["visible"]]
        out = {}
        for rid in schema["required"]:
            sig = {"features": {}, "layout": "none"} | (signature[rid] or {})
            out[rid] = 0.5 if seen["quality"] == "blurred" and visible else (
                0.95 if sig in visible else 0.05)
        return json.dumps({"scores": out})

    return answer


def with_unknown_region(scorer: Callable[[dict[str, Any]], str]) -> Reply:
    """The oracle's scores plus one region id S does not declare."""
    return Reply(lambda body: json.dumps(
        {"scores": {**json.loads(scorer(body))["scores"], "face_Z9": 0.9}}))


@dataclass
class Run:
    """One finished episode on the VLM backend, as the ledger holds it."""

    episode: Episode
    rows: list[RecordedEvent]
    fake: FakeChatServer
    replay_divergences: int
    ledger_ok: bool

    def payloads(self, type_name: str) -> list[dict[str, Any]]:
        return [r.payload for r in self.rows if r.type == type_name]


def run_episode(tmp: Path, grounding: list[Reply | Fail], matching: list[Reply], *,
                max_retries: int, max_reasks: int, budgets: ev.Budgets) -> Run:
    """A conforming cube through an in-process cell whose model worker is VlmModels on a fake
    server scripted with `grounding` and `matching` (then the oracle scorer)."""
    spec = cube_spec()
    scorer = sim_image_scorer(spec_document())
    with fake_chat_server(concept_ids=[c.id for c in spec.concepts]) as fake, \
            httpx.Client() as client:
        fake.script("grounding", *grounding)
        fake.script("region_scores", *matching)
        fake.always("region_scores", Reply(scorer))
        options: dict[str, Any] = dict(client=client, max_retries=max_retries,
                                       max_reasks=max_reasks, backoff_s=0.01)
        cell = InProcessCell(tmp)
        try:
            models = VlmModels(OpenAIChatGrounder(fake.base_url, MODEL, **options),
                               OpenAIChatRegionMatcher(fake.base_url, MODEL,
                                                       image_type="application/json",
                                                       **options),
                               cell.container.blobs, cell.container.catalog)
            cell.workers["model"].handlers = models.handlers()
            ep = cell.run(cell.start("WO-VLM-1", budgets=budgets))
            service, ledger = cell.container.service, cell.container.ledger
            assert ep.state.order is not None
            report = replay(service.context(ep.state.order.specification), ep.events,
                            service.load_scans)
            rows = ledger.read_stream(stream_of(ep.episode_id))
            return Run(ep, rows, fake, len(report.divergences),
                       ledger.verify(cell.container.blobs).ok)
        finally:
            cell.close()


BOGUS = ("bolt_circle", "face_Z9")


def assert_nothing_invalid_was_dispatched(run: Run) -> None:
    spec = cube_spec()
    regions = {r.id for r in spec.regions}
    dispatched = json.dumps(run.payloads("ActionDispatched"))
    assert dispatched and not any(b in dispatched for b in BOGUS)
    assert all(set(m["scores"]) <= regions for m in run.payloads("RegionsMatched")
               if m["provenance"]["conforms"])
    (scope,) = run.payloads("ScopeGrounded")
    assert scope["concepts"] == ["bolt_pattern", "assembly_ready"]
    assert scope["grounder"] == f"openai:{MODEL}"
    assert run.episode.state.outcome == "PASS" and run.episode.state.sorted_to == "pass"
    assert run.replay_divergences == 0 and run.ledger_ok


@pytest.fixture(scope="module")
def recovered(tmp_path_factory: pytest.TempPathFactory) -> Run:
    """Every fault healed inside one command: a 503 (retried), malformed JSON and an unknown
    concept (re-asked) while grounding, an unknown region id (re-asked) on the first LOOK."""
    scorer = sim_image_scorer(spec_document())
    return run_episode(
        tmp_path_factory.mktemp("recovered"),
        [Fail(503, "The engine is currently overloaded."), Reply('{"concepts": ["bolt_pat'),
         concepts("bolt_pattern", "bolt_circle"), concepts("bolt_pattern", "assembly_ready")],
        [with_unknown_region(scorer)], max_retries=2, max_reasks=2, budgets=ev.Budgets())


@pytest.mark.slow
def test_a_503_while_grounding_is_retried_and_the_attempt_is_in_the_ledger(
        recovered: Run) -> None:
    (grounded,) = recovered.payloads("InstructionGrounded")
    first = grounded["provenance"]["attempts"][0]
    assert (first["outcome"], first["status"]) == ("refused", 503)
    assert "overloaded" in first["error"] and first["retry_in_s"] == 0.01
    assert recovered.payloads("ActionFailed") == []


@pytest.mark.slow
def test_malformed_json_while_grounding_is_reasked_and_the_attempt_is_in_the_ledger(
        recovered: Run) -> None:
    (grounded,) = recovered.payloads("InstructionGrounded")
    second = grounded["provenance"]["attempts"][1]
    assert (second["outcome"], second["reply"]) == ("malformed", '{"concepts": ["bolt_pat')
    third_request = recovered.fake.requests_for("grounding")[2]
    assert "malformed JSON" in feedback(third_request)


@pytest.mark.slow
def test_an_unknown_identifier_is_reasked_and_both_rejections_are_in_the_ledger(
        recovered: Run) -> None:
    (grounded,) = recovered.payloads("InstructionGrounded")
    attempts = grounded["provenance"]["attempts"]
    assert outcomes(attempts) == [("refused", 503), ("malformed", 200), ("rejected", 200),
                                  ("accepted", 200)]
    assert "'bolt_circle' is not one of the identifiers" in attempts[2]["error"]
    assert grounded["concepts"] == ["bolt_pattern", "assembly_ready"]
    matched = recovered.payloads("RegionsMatched")
    assert outcomes(matched[0]["provenance"]["attempts"]) == [("rejected", 200),
                                                              ("accepted", 200)]
    assert "unexpected key 'face_Z9'" in matched[0]["provenance"]["attempts"][0]["error"]
    assert all(outcomes(m["provenance"]["attempts"]) == [("accepted", 200)]
               for m in matched[1:])
    assert recovered.payloads("GroundingRejected") == []
    assert recovered.payloads("ModelOutputRejected") == []


@pytest.mark.slow
def test_an_episode_whose_faults_heal_inside_the_adapter_dispatches_nothing_invalid(
        recovered: Run) -> None:
    assert_nothing_invalid_was_dispatched(recovered)
    assert len(recovered.fake.requests_for("grounding")) == 4


@pytest.fixture(scope="module")
def exhausted(tmp_path_factory: pytest.TempPathFactory) -> Run:
    """Every fault outlasting the adapter's bounds (1 retry, 1 re-ask), so the episode takes
    over: 503s, then malformed JSON, then an unknown concept; an unknown region id twice."""
    scorer = sim_image_scorer(spec_document())
    return run_episode(
        tmp_path_factory.mktemp("exhausted"),
        [Fail(503, "overloaded"), Fail(503, "still overloaded"), Reply("{not json"),
         Reply("{not json either"), concepts("bolt_circle"), concepts("bolt_circle"),
         concepts("bolt_pattern", "assembly_ready")],
        [with_unknown_region(scorer)] * 2, max_retries=1, max_reasks=1,
        budgets=ev.Budgets(grounding_attempts=4))


@pytest.mark.slow
def test_spent_retries_and_reasks_become_action_failed_events_carrying_their_attempts(
        exhausted: Run) -> None:
    refused, malformed = exhausted.payloads("ActionFailed")
    assert refused["action"] == malformed["action"] == "GroundInstruction"
    assert refused["error"].startswith("ServiceRefused:") and "HTTP 503" in refused["error"]
    assert outcomes(refused["provenance"]["attempts"]) == [("refused", 503)] * 2
    assert malformed["error"].startswith("ReplyMalformed:") and "malformed JSON" in (
        malformed["error"])
    assert outcomes(malformed["provenance"]["attempts"]) == [("malformed", 200)] * 2


@pytest.mark.slow
def test_an_unknown_identifier_past_the_reasks_is_rejected_by_the_episode_and_regrounded(
        exhausted: Run) -> None:
    bad, good = exhausted.payloads("InstructionGrounded")
    assert bad["concepts"] == ["bolt_circle"] and not bad["provenance"]["conforms"]
    assert outcomes(bad["provenance"]["attempts"]) == [("rejected", 200)] * 2
    (rejected,) = exhausted.payloads("GroundingRejected")
    assert rejected["unknown"] == ["bolt_circle"]
    assert good["provenance"]["conforms"]
    names = [r.type for r in exhausted.rows]
    assert names.index("GroundingRejected") < names.index("ScopeGrounded")
    (output_rejected,) = exhausted.payloads("ModelOutputRejected")
    assert output_rejected["unknown"] == ["face_Z9"]
    retried = [p for p in exhausted.payloads("ActionDispatched")
               if p["action"] == "MatchRegions" and p["payload"]["retry"] == 1]
    assert [p["payload"]["view"] for p in retried] == [output_rejected["view"]]


@pytest.mark.slow
def test_an_episode_whose_faults_outlast_the_adapter_dispatches_nothing_invalid(
        exhausted: Run) -> None:
    assert_nothing_invalid_was_dispatched(exhausted)
    assert len(exhausted.fake.requests_for("grounding")) == 7


# ---- the VLM grounding held to the embedded reading ------------------------------------------

WARPING = "Look for warping of the face that carries the bolt holes."


@pytest.fixture
def stored_cube(tmp_path: Path) -> Iterator[tuple[Any, str]]:
    """A catalogue with cube-l1 registered (the model worker reads specifications from it)."""
    container = bootstrap(Settings(data_dir=tmp_path / "data"))
    try:
        stored, _ = container.catalog.register(spec_document())
        yield container, stored.revision
    finally:
        container.close()


def ground_command(revision: str, instruction: str) -> ClaimedCommand:
    return ClaimedCommand(command_id="ep-g.c0001", stream_id="episode-ep-g", role="model",
                          type="GroundInstruction",
                          payload={"episode_id": "ep-g", "specification": revision,
                                   "instruction": instruction},
                          lease_token="t", lease_expires_at=datetime.now(UTC), attempt=1)


def vlm_models(grounder: OpenAIChatGrounder, matcher: OpenAIChatRegionMatcher,
               container: Any, union: bool = False) -> VlmModels:
    return VlmModels(grounder, matcher, container.blobs, container.catalog, union=union)


def test_a_vlm_scope_that_drops_a_span_is_asked_again_naming_the_words(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, matcher: OpenAIChatRegionMatcher,
        stored_cube: tuple[Any, str]) -> None:
    container, rev = stored_cube
    # the first answer is the vocabulary grounder's mistake: "bolt holes" only
    fake.script("grounding", concepts("bolt_pattern"), concepts("mounting_face"))
    grounded = vlm_models(grounder, matcher, container).ground(ground_command(rev, WARPING))
    assert isinstance(grounded, ev.InstructionGrounded) and grounded.abstained is None
    assert grounded.concepts == ["mounting_face"]
    checks = grounded.provenance["checks"]
    assert checks[0]["missing"] == ["A-FLAT"] and checks[1]["missing"] == []
    again = fake.requests_for("grounding")[1]["messages"][-1]["content"]
    assert "'warping'" in again and "A-FLAT" in again
    assert grounded.lexicon == container.catalog.grounder(rev).lex.label


def test_a_vlm_scope_that_keeps_dropping_a_span_abstains_and_the_episode_never_moves(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, matcher: OpenAIChatRegionMatcher,
        stored_cube: tuple[Any, str]) -> None:
    container, rev = stored_cube
    fake.always("grounding", concepts("bolt_pattern"))
    grounded = vlm_models(grounder, matcher, container).ground(ground_command(rev, WARPING))
    assert isinstance(grounded, ev.InstructionGrounded)
    assert grounded.abstained is not None and "'warping'" in grounded.abstained
    assert "A-FLAT" in grounded.abstained and "after 3 answer(s)" in grounded.abstained
    assert "warping" in grounded.unexplained
    assert len(fake.requests_for("grounding")) == 3


def test_a_vlm_citing_words_the_instruction_does_not_hold_is_asked_again_to_quote_them(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, matcher: OpenAIChatRegionMatcher,
        stored_cube: tuple[Any, str]) -> None:
    container, rev = stored_cube
    # the right concept, justified by words the user never wrote; then quoted verbatim
    fake.script("grounding", concepts("mounting_face", spans={"mounting_face": "flatness of A"}),
                concepts("mounting_face", spans={"mounting_face": "warping of  the FACE"}))
    grounded = vlm_models(grounder, matcher, container).ground(ground_command(rev, WARPING))
    assert isinstance(grounded, ev.InstructionGrounded) and grounded.abstained is None
    first, second = grounded.provenance["checks"]
    assert first["missing"] == [] and first["fabricated"] == ["flatness of A"]
    assert second["fabricated"] == [] and second["uncited"] == []
    assert grounded.provenance["cited"] == [{"concept": "mounting_face",
                                             "span": "warping of  the FACE"}]
    again = fake.requests_for("grounding")[1]["messages"][-1]["content"]
    assert "'flatness of A'" in again and "verbatim" in again


def test_a_vlm_scope_that_never_cites_the_characteristic_abstains_naming_it(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, matcher: OpenAIChatRegionMatcher,
        stored_cube: tuple[Any, str]) -> None:
    container, rev = stored_cube
    # its scope holds A-FLAT, but no concept is said to be selected by 'warping'
    fake.always("grounding", concepts("mounting_face", spans={"mounting_face": "the face"}))
    grounded = vlm_models(grounder, matcher, container).ground(ground_command(rev, WARPING))
    assert isinstance(grounded, ev.InstructionGrounded)
    assert all(c["missing"] == [] and c["uncited"] == ["warping"]
               for c in grounded.provenance["checks"])
    assert grounded.abstained is not None
    assert "the VLM cites no words for 'warping'" in grounded.abstained
    assert "after 3 answer(s)" in grounded.abstained and grounded.unexplained == ["warping"]
    again = fake.requests_for("grounding")[1]["messages"][-1]["content"]
    assert "No concept you chose cites 'warping'" in again


def test_an_unknown_id_after_a_reask_is_passed_on_for_the_episode_not_abstained_on(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, matcher: OpenAIChatRegionMatcher,
        stored_cube: tuple[Any, str]) -> None:
    container, rev = stored_cube
    # the first answer cites too little; the answers to the re-ask name an id S lacks: that is
    # the episode's to reject (GroundingRejected, re-grounded within its budget), not a reason
    # left over from the first answer
    fake.script("grounding", concepts("mounting_face", spans={"mounting_face": "the face"}))
    fake.always("grounding", concepts("thread_M6"))
    grounded = vlm_models(grounder, matcher, container).ground(ground_command(rev, WARPING))
    assert isinstance(grounded, ev.InstructionGrounded)
    assert grounded.abstained is None and grounded.concepts == ["thread_M6"]
    assert [c["uncited"] for c in grounded.provenance["checks"]] == [["warping"]]


def test_what_the_embedded_reading_refuses_is_not_sent_to_the_vlm_and_abstains(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, matcher: OpenAIChatRegionMatcher,
        stored_cube: tuple[Any, str]) -> None:
    container, rev = stored_cube
    grounded = vlm_models(grounder, matcher, container).ground(
        ground_command(rev, "Please paint face A blue"))
    assert isinstance(grounded, ev.InstructionGrounded)
    assert grounded.abstained is not None and "'paint'" in grounded.abstained
    assert fake.requests_for("grounding") == []


def test_the_union_takes_both_groundings_and_records_both(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, matcher: OpenAIChatRegionMatcher,
        stored_cube: tuple[Any, str]) -> None:
    container, rev = stored_cube
    fake.script("grounding", concepts("bolt_pattern"))
    grounded = vlm_models(grounder, matcher, container, union=True).ground(
        ground_command(rev, WARPING))
    assert isinstance(grounded, ev.InstructionGrounded) and grounded.abstained is None
    assert grounded.grounder == f"union(openai:{MODEL}, embedded-v2)"
    assert grounded.concepts == ["bolt_pattern"] and grounded.requirements == ["A-FLAT"]
    assert grounded.provenance["vlm_concepts"] == ["bolt_pattern"]
    assert grounded.provenance["embedded"]["requirements"] == ["A-FLAT"]
    assert grounded.provenance["agreed"] is False


@pytest.mark.parametrize("setting, union", [("remote", False), ("union", True)])
def test_frame_grounder_chooses_between_the_checked_and_the_union_vlm_grounding(
        tmp_path: Path, fake: FakeChatServer, setting: str, union: bool) -> None:
    container = bootstrap(Settings(data_dir=tmp_path, vlm_base_url=fake.base_url,
                                   grounder=setting))  # type: ignore[arg-type]
    models = getattr(handlers_for("model", container, backend="openai")["GroundInstruction"],
                     "__self__", None)
    try:
        assert isinstance(models, VlmModels) and models.union is union
    finally:
        if models is not None:
            models.close()
        container.close()
