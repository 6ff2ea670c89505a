"""The vlm_direct baseline on a real VLM: the OpenAI-compatible controller over real HTTP.

Against the fake chat server: every identifier of the decision schema is an enum over S, the
LOOK images travel as data URLs, a decision comes back as ActionChosen fields, a decision naming
an identifier outside S is re-asked, a reply of the wrong shape raises, and a whole vlm_direct
episode runs with the model role on the adapter, its attempt logs in the ledger.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from app.domain.episode import events as ev
from app.domain.spec import Specification
from app.harness import InProcessCell
from app.workers.vlm import (
    OpenAIChatController,
    OpenAIChatGrounder,
    OpenAIChatRegionMatcher,
    ReplyMalformed,
    VlmModels,
    controller_schema,
)
from tests.vlm_fake import FakeChatServer, Reply, data_url_images

MODEL = "fake-vlm"


def decision(action: str, **args: Any) -> dict[str, Any]:
    base = {"skill": None, "region": None, "target_region": None, "requirements": [],
            "verdict": None, "statuses": [], "based_on": [], "constituents": []}
    return {"action": action, "args": base | args, "scope": ["A-FLAT"],
            "believed_configuration": None, "notes": "plan: look, then finish",
            "rationale": "test"}


@pytest.fixture
def controller(fake: FakeChatServer) -> Iterator[OpenAIChatController]:
    with httpx.Client() as client:
        yield OpenAIChatController(fake.base_url, MODEL, timeout=5.0, client=client,
                                   image_type="application/json", max_retries=0, max_reasks=1)


def test_the_decision_schema_names_only_identifiers_of_s(spec: Specification) -> None:
    schema = controller_schema(spec)
    args = schema["properties"]["args"]["properties"]
    assert args["requirements"]["items"]["enum"] == [r.id for r in spec.requirements]
    assert args["region"]["anyOf"][0]["enum"] == [r.id for r in spec.regions]
    assert args["skill"]["anyOf"][0]["enum"] == [k.id for k in spec.presentation.skills]
    assert schema["properties"]["action"]["enum"] == ["LOOK", "REORIENT", "SCAN", "FINISH"]


def test_a_finish_decision_comes_back_as_action_fields_with_the_images_sent(
        fake: FakeChatServer, controller: OpenAIChatController, spec: Specification) -> None:
    fake.script("next_action", Reply(json.dumps(decision(
        "FINISH", verdict="NO-PASS", statuses=[{"requirement": "A-FLAT", "conforming": False}],
        based_on=[{"requirement": "A-FLAT", "scan_command_id": "e.c0004"}]))))
    image = json.dumps({"visible": []}).encode()
    payload = {"instruction": "Check face A", "observation": {"kind": "look"}, "step": 3,
               "notes": {"text": "earlier notes"}}
    proposal = controller.choose(spec, payload, {"look_top": image})
    out = proposal.value
    assert proposal.conforms and out["action"] == "FINISH"
    assert out["args"] == {"verdict": "NO-PASS", "statuses": {"A-FLAT": False},
                           "based_on": {"A-FLAT": "e.c0004"}, "constituents": {}}
    assert out["notes"] == {"text": "plan: look, then finish"} and out["scope"] == ["A-FLAT"]
    (body,) = fake.requests_for("next_action")
    assert data_url_images(body) == [image]
    text = " ".join(p["text"] for p in body["messages"][1]["content"] if p["type"] == "text")
    assert "earlier notes" in text and "Check face A" in text


def test_a_decision_naming_a_requirement_outside_s_is_reasked_with_the_problem(
        fake: FakeChatServer, controller: OpenAIChatController, spec: Specification) -> None:
    bogus = decision("SCAN", region="face_A", requirements=["Z-NOPE"])
    fake.script("next_action", Reply(json.dumps(bogus)), Reply(json.dumps(decision("LOOK"))))
    proposal = controller.choose(spec, {"observation": {"kind": "start"}}, {})
    assert proposal.value["action"] == "LOOK" and proposal.conforms
    assert [a["outcome"] for a in proposal.attempts] == ["rejected", "accepted"]
    assert "$.args.requirements[0]: 'Z-NOPE' is not one of the identifiers" in (
        proposal.attempts[0]["error"])
    reask = fake.requests_for("next_action")[1]
    assert "Z-NOPE" in reask["messages"][-1]["content"]


def test_a_decision_of_the_wrong_shape_raises_naming_it_with_the_attempts(
        fake: FakeChatServer, controller: OpenAIChatController, spec: Specification) -> None:
    broken = decision("FINISH", verdict="PASS") | {"args": {"statuses": ["A-FLAT"]}}
    fake.always("next_action", Reply(json.dumps(broken)))
    with pytest.raises(ReplyMalformed, match="schema's shape") as raised:
        controller.choose(spec, {"observation": {"kind": "start"}}, {})
    assert [a["outcome"] for a in raised.value.attempts] == ["rejected", "rejected"]


def test_a_decision_without_its_args_is_reasked_then_raises(
        fake: FakeChatServer, controller: OpenAIChatController, spec: Specification) -> None:
    fake.always("next_action", Reply(json.dumps({"action": "LOOK"})))
    with pytest.raises(ReplyMalformed, match="no 'args' key.*after 2 attempt"):
        controller.choose(spec, {"observation": {"kind": "start"}}, {})


@pytest.mark.slow
def test_a_vlm_direct_episode_runs_on_the_openai_controller(
        tmp_path: Path, fake: FakeChatServer) -> None:
    fake.script("next_action", Reply(json.dumps(decision("LOOK"))),
                Reply(json.dumps(decision(
                    "FINISH", verdict="PASS",
                    statuses=[{"requirement": "A-FLAT", "conforming": True}]))))
    cell = InProcessCell(tmp_path)
    try:
        with httpx.Client() as client:
            models = VlmModels(
                OpenAIChatGrounder(fake.base_url, MODEL, client=client),
                OpenAIChatRegionMatcher(fake.base_url, MODEL, client=client),
                cell.container.blobs, cell.container.catalog,
                OpenAIChatController(fake.base_url, MODEL, client=client,
                                     image_type="application/json"))
            cell.workers["model"].handlers = models.handlers()
            ep = cell.run(cell.start("WO-VD-1", method="vlm_direct"))
    finally:
        cell.close()
    chosen = [e for e in ep.events if isinstance(e, ev.ActionChosen)]
    assert [c.action for c in chosen] == ["LOOK", "FINISH"]
    assert all(c.backend == "openai" and c.model == MODEL for c in chosen)
    assert all([a["outcome"] for a in c.provenance["attempts"]] == ["accepted"] for c in chosen)
    looks = [e for e in ep.events if isinstance(e, ev.LookObserved)]
    second = fake.requests_for("next_action")[1]
    assert len(data_url_images(second)) == len(looks) > 0
    assert ep.state.outcome == "PASS" and ep.state.sorted_to == "pass"
