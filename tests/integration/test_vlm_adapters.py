"""The OpenAI-compatible VLM adapters over real HTTP, against the fake server of tests/vlm_fake."""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from pydantic import SecretStr

from app.bootstrap import Settings, bootstrap
from app.domain.episode import events as ev
from app.domain.scope import GroundingRejected, validate_grounding
from app.domain.spec import Specification
from app.processes import free_port
from app.service import Episode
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
)
from tests.cell import INSTRUCTION, InProcessCell, of_type, types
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


@pytest.fixture
def client() -> Iterator[httpx.Client]:
    with httpx.Client() as c:
        yield c


@pytest.fixture
def grounder(fake: FakeChatServer, client: httpx.Client) -> OpenAIChatGrounder:
    return OpenAIChatGrounder(fake.base_url, MODEL, timeout=5.0, client=client)


@pytest.fixture
def matcher(fake: FakeChatServer, client: httpx.Client) -> OpenAIChatRegionMatcher:
    return OpenAIChatRegionMatcher(fake.base_url, MODEL, timeout=5.0, client=client)


def regions_payload(spec: Specification) -> list[dict[str, Any]]:
    """The `regions` of a MatchRegions command, as the episode dispatches them."""
    return [{"id": r.id, "description": r.description,
             "signature": r.signature.model_dump(mode="json")} for r in spec.regions]


# ---- grounding -------------------------------------------------------------------------------


def test_grounder_returns_the_concepts_the_model_chose_for_the_cube_instruction(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification) -> None:
    fake.script("grounding", concepts("assembly_ready", "bolt_pattern"))
    assert grounder.ground(INSTRUCTION, spec) == ["assembly_ready", "bolt_pattern"]
    assert validate_grounding(["assembly_ready", "bolt_pattern"], cube_index()) == (
        "assembly_ready", "bolt_pattern")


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
    assert items["items"]["enum"] == [c.id for c in spec.concepts]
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


def test_an_id_outside_s_comes_back_as_produced_and_validate_grounding_rejects_it(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification) -> None:
    fake.script("grounding", concepts("bolt_pattern", "thread_M6"))
    proposed = grounder.ground(INSTRUCTION, spec)
    assert proposed == ["bolt_pattern", "thread_M6"]
    with pytest.raises(GroundingRejected) as rejected:
        validate_grounding(proposed, cube_index())
    assert rejected.value.unknown == ("thread_M6",)


@pytest.mark.parametrize(("step", "cause"), [
    pytest.param(Reply('{"concepts": ["bore"'), "malformed JSON", id="truncated-json"),
    pytest.param(Reply("The bolt pattern, I think."), "malformed JSON", id="prose"),
    pytest.param(Reply('{"ids": ["bore"]}'), "no 'concepts' key", id="missing-key"),
    pytest.param(Reply('{"concepts": "bore"}'), "not a list", id="not-a-list"),
    pytest.param(Reply("", refusal="I cannot help with that."), "refused", id="refusal"),
])
def test_a_reply_that_is_not_the_grounding_json_raises_naming_what_is_wrong(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification,
        step: Reply, cause: str) -> None:
    fake.script("grounding", step)
    with pytest.raises(ReplyMalformed, match=cause):
        grounder.ground(INSTRUCTION, spec)


def test_an_http_500_raises_with_the_status_and_the_services_error_message(
        fake: FakeChatServer, grounder: OpenAIChatGrounder, spec: Specification) -> None:
    fake.script("grounding", Fail(500, "The server had an error while processing your request."))
    with pytest.raises(ServiceRefused, match="HTTP 500: server_error: The server had an error"
                       ) as refused:
        grounder.ground(INSTRUCTION, spec)
    assert refused.value.status == 500


def test_a_reply_slower_than_the_timeout_raises_naming_the_timeout(
        fake: FakeChatServer, client: httpx.Client, spec: Specification) -> None:
    fake.script("grounding", Hang(10.0))
    impatient = OpenAIChatGrounder(fake.base_url, MODEL, timeout=0.3, client=client)
    started = time.monotonic()
    with pytest.raises(ServiceUnreachable, match="timeout: no reply .* within 0.3 s"):
        impatient.ground(INSTRUCTION, spec)
    assert time.monotonic() - started < 3.0


def test_a_service_nobody_listens_on_raises_a_connection_error(spec: Specification) -> None:
    with OpenAIChatGrounder(f"http://127.0.0.1:{free_port()}/v1", MODEL, timeout=2.0) as g, \
            pytest.raises(ServiceUnreachable, match="connection error: cannot reach"):
        g.ground(INSTRUCTION, spec)


def test_the_api_key_is_sent_as_a_bearer_token(client: httpx.Client,
                                               spec: Specification) -> None:
    with fake_chat_server(api_key="sk-test-123") as keyed:
        keyed.script("grounding", concepts("bore"))
        anonymous = OpenAIChatGrounder(keyed.base_url, MODEL, client=client)
        with pytest.raises(ServiceRefused, match="HTTP 401: invalid_request_error: Incorrect"):
            anonymous.ground(INSTRUCTION, spec)
        keyed_grounder = OpenAIChatGrounder(keyed.base_url, MODEL, api_key="sk-test-123",
                                            client=client)
        assert keyed_grounder.ground(INSTRUCTION, spec) == ["bore"]
        assert keyed.headers[-1]["authorization"] == "Bearer sk-test-123"


def test_a_2xx_body_that_is_not_a_chat_completion_raises_naming_it(spec: Specification
                                                                   ) -> None:
    # e.g. a captive proxy answering 200 with HTML; injected as a transport, not over loopback
    proxy = httpx.MockTransport(lambda request: httpx.Response(200, text="<html>login</html>"))
    with OpenAIChatGrounder("http://vlm.invalid/v1", MODEL, transport=proxy) as g, \
            pytest.raises(ReplyMalformed, match="not a chat completion"):
        g.ground(INSTRUCTION, spec)


def test_model_service_errors_are_device_errors_the_worker_records_as_action_failed() -> None:
    from app.workers.runner import DeviceError

    assert issubclass(ModelServiceError, DeviceError)
    assert all(issubclass(e, ModelServiceError)
               for e in (ServiceUnreachable, ServiceRefused, ReplyMalformed))


# ---- region matching -------------------------------------------------------------------------


def test_the_matcher_sends_the_look_image_as_a_data_url_and_lists_every_region(
        fake: FakeChatServer, matcher: OpenAIChatRegionMatcher, spec: Specification) -> None:
    answer = {r.id: 0.1 for r in spec.regions} | {"face_A": 0.9}
    fake.script("region_scores", scores(answer))
    image = b"\xff\xd8\xff\xe0 not really a jpeg"
    assert matcher.match(image, regions_payload(spec)) == answer
    (body,) = fake.requests_for("region_scores")
    assert data_url_images(body) == [image]
    parts = body["messages"][1]["content"]
    (image_part,) = [p for p in parts if p["type"] == "image_url"]
    assert image_part["image_url"]["url"].startswith("data:image/jpeg;base64,")
    text = " ".join(p["text"] for p in parts if p["type"] == "text")
    assert all(r.id in text and r.description in text for r in spec.regions)
    region_schema = body["response_format"]["json_schema"]["schema"]["properties"]["scores"]
    ids = [r.id for r in spec.regions]
    assert list(region_schema["properties"]) == ids and region_schema["required"] == ids
    assert region_schema["additionalProperties"] is False
    assert all(p == {"type": "number", "minimum": 0, "maximum": 1}
               for p in region_schema["properties"].values())


def test_the_matcher_returns_unknown_ids_and_out_of_range_scores_as_produced(
        fake: FakeChatServer, matcher: OpenAIChatRegionMatcher, spec: Specification) -> None:
    fake.script("region_scores", scores({"face_A": 1.7, "face_Z9": 0.9}))
    assert matcher.match(b"img", regions_payload(spec)) == {"face_A": 1.7, "face_Z9": 0.9}


@pytest.mark.parametrize(("step", "error", "cause"), [
    pytest.param(Reply("{scores: }"), ReplyMalformed, "malformed JSON", id="malformed"),
    pytest.param(Reply('{"scores": [0.9, 0.1]}'), ReplyMalformed, "not an object",
                 id="not-an-object"),
    pytest.param(Fail(503, "The engine is currently overloaded."), ServiceRefused,
                 "HTTP 503: server_error: The engine is currently overloaded", id="http-503"),
])
def test_a_matcher_reply_that_is_not_region_scores_raises_naming_what_is_wrong(
        fake: FakeChatServer, matcher: OpenAIChatRegionMatcher, spec: Specification,
        step: Reply | Fail, error: type[ModelServiceError], cause: str) -> None:
    fake.script("region_scores", step)
    with pytest.raises(error, match=cause):
        matcher.match(b"img", regions_payload(spec))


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
        assert proposed == ["bore"] and models.grounder.name == "openai:served-model"
        assert fake.requests[-1]["model"] == "served-model"
        assert fake.headers[-1]["authorization"] == "Bearer sk-xyz"
    finally:
        models.close()
        container.close()


# ---- a whole episode -------------------------------------------------------------------------


def sim_image_scorer(spec_doc: dict[str, Any]) -> Any:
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


def run_vlm_episode(tmp_path: Path, fake: FakeChatServer, client: httpx.Client,
                    first_grounding: Reply | Fail) -> Episode:
    """A conforming cube through an in-process cell whose model worker is VlmModels on the fake."""
    fake.script("grounding", first_grounding, concepts("bolt_pattern", "assembly_ready"))
    fake.always("region_scores", Reply(sim_image_scorer(spec_document())))
    cell = InProcessCell(tmp_path)
    try:
        models = VlmModels(OpenAIChatGrounder(fake.base_url, MODEL, client=client),
                           OpenAIChatRegionMatcher(fake.base_url, MODEL, client=client,
                                                   image_type="application/json"),
                           cell.container.blobs, cell.container.catalog)
        cell.workers["model"].handlers = models.handlers()
        return cell.run(cell.start("WO-VLM-1"))
    finally:
        cell.close()


def assert_regrounded_and_passed(ep: Episode, fake: FakeChatServer) -> None:
    (scope,) = of_type(ep, ev.ScopeGrounded)
    assert scope.grounder == f"openai:{MODEL}"
    assert scope.concepts == ["bolt_pattern", "assembly_ready"]
    assert len(fake.requests_for("grounding")) == 2
    matched = of_type(ep, ev.RegionsMatched)
    assert matched and all(m.backend == "openai" and m.model == MODEL for m in matched)
    assert len(fake.requests_for("region_scores")) == len(matched)
    assert of_type(ep, ev.ModelOutputRejected) == []
    (closed,) = of_type(ep, ev.EpisodeClosed)
    assert closed.outcome == "PASS"


@pytest.mark.slow
def test_an_episode_on_the_vlm_backend_rejects_an_unknown_concept_regrounds_and_passes(
        tmp_path: Path, fake: FakeChatServer, client: httpx.Client) -> None:
    ep = run_vlm_episode(tmp_path, fake, client, concepts("bolt_circle"))
    names = types(ep)
    assert names.index("GroundingRejected") < names.index("ScopeGrounded")
    (rejected,) = of_type(ep, ev.GroundingRejected)
    assert rejected.unknown == ["bolt_circle"]
    assert [g.backend for g in of_type(ep, ev.InstructionGrounded)] == ["openai", "openai"]
    assert_regrounded_and_passed(ep, fake)


@pytest.mark.slow
def test_an_episode_on_the_vlm_backend_records_a_service_failure_and_retries_grounding(
        tmp_path: Path, fake: FakeChatServer, client: httpx.Client) -> None:
    ep = run_vlm_episode(tmp_path, fake, client, Fail(500, "upstream exploded"))
    names = types(ep)
    (failed,) = of_type(ep, ev.ActionFailed)
    assert failed.action == "GroundInstruction"
    assert failed.error.startswith("ServiceRefused:") and "HTTP 500" in failed.error
    assert names.index("ActionFailed") < names.index("ScopeGrounded")
    assert "GroundingRejected" not in names
    assert_regrounded_and_passed(ep, fake)
