"""Model role on a real VLM: grounding (eq. 8) and region matching (eq. 12) over chat completions.

Both adapters speak the OpenAI-compatible `POST {base_url}/chat/completions` API and ask for a
`json_schema` response built from S, so a server that honours strict schemas can only name
identifiers S declares. The reply is still returned exactly as produced: the domain validates
it against S (`validate_grounding`, `_on_matched`) and the episode retries within its budget.
The fake server for tests is `tests/vlm_fake.py`; a test passes an `httpx.Client` (or transport)
in through the constructor.

Exceptions::

    DeviceError                  (app.workers.runner; recorded as ActionFailed)
    └── ModelServiceError        the model service gave no usable answer
        ├── ServiceUnreachable   timeout or connection failure
        ├── ServiceRefused       a non-2xx status (the OpenAI error body's message is kept)
        └── ReplyMalformed       not a chat completion, a refusal, or content that is not
                                 the JSON object the schema asked for
"""

from __future__ import annotations

import base64
import json
import time
from collections.abc import Mapping, Sequence
from types import TracebackType
from typing import Any, Protocol, Self

import httpx

from app.bootstrap import Settings
from app.catalog import Catalog
from app.domain.episode import events as ev
from app.domain.spec import Specification
from app.ledger import BlobStore, ClaimedCommand
from app.workers.runner import DeviceError, Handler

BACKEND = "openai"

GROUNDING_PROMPT = (
    "You ground inspection instructions in a part specification. From the concept vocabulary "
    "given, choose every concept the instruction asks to have inspected. Use identifiers "
    "exactly as listed; never invent one. Answer with a JSON object "
    '{"concepts": [identifier, ...]}.'
)

MATCHING_PROMPT = (
    "You compare a wrist-camera image of a part with the regions its specification declares. "
    "For every region listed, give the probability in [0, 1] that this region is visible in the "
    "image, judging only from its description. Answer with a JSON object "
    '{"scores": {region_id: number, ...}} naming every listed region exactly once.'
)


CONTROLLER_PROMPT = (
    "You run an inspection cell on your own: a part on a stage, a wrist camera (LOOK), a robot "
    "that reorients the part with named skills (REORIENT), a laser profiler that scans the "
    "region in the scan slot and returns measured values (SCAN). From the instruction and the "
    "part specification, decide which requirements to report, which action to take next and, "
    "when done, the status of every reported requirement and the verdict (FINISH). Keep "
    "whatever you need to remember in 'notes' (it is given back to you next time). Answer "
    "with the JSON object the schema describes."
)


class ModelServiceError(DeviceError):
    """The model service gave no usable answer."""


class ServiceUnreachable(ModelServiceError):
    """No reply: the request timed out or the connection failed."""


class ServiceRefused(ModelServiceError):
    """The service answered with a non-2xx status."""

    def __init__(self, message: str, status: int) -> None:
        self.status = status
        super().__init__(message)


class ReplyMalformed(ModelServiceError):
    """The reply is not a chat completion whose content is the JSON the schema asked for."""


class Grounder(Protocol):
    """Proposes concept identifiers of S for an instruction (g_theta of eq. 8)."""

    @property
    def name(self) -> str:
        """Recorded as the grounder of InstructionGrounded and ScopeGrounded."""
        ...

    def ground(self, instruction: str, spec: Specification) -> list[Any]:
        """The proposed concept ids, unvalidated."""
        ...


class RegionMatcher(Protocol):
    """Scores every specification region against one LOOK image (m_i(f) of eq. 12)."""

    @property
    def model(self) -> str:
        """Recorded as the model of RegionsMatched."""
        ...

    def match(self, image: bytes, regions: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
        """Region id -> score, unvalidated."""
        ...


def grounding_schema(spec: Specification) -> dict[str, Any]:
    """Response schema whose only admissible items are the concept ids of S (eq. 8)."""
    return {
        "type": "object",
        "properties": {
            "concepts": {
                "type": "array",
                "items": {"type": "string", "enum": [c.id for c in spec.concepts]},
                "minItems": 1,
            }
        },
        "required": ["concepts"],
        "additionalProperties": False,
    }


def region_scores_schema(region_ids: Sequence[str]) -> dict[str, Any]:
    """Response schema with one score in [0, 1] per specification region (eq. 12)."""
    score = {"type": "number", "minimum": 0, "maximum": 1}
    return {
        "type": "object",
        "properties": {
            "scores": {
                "type": "object",
                "properties": {rid: dict(score) for rid in region_ids},
                "required": list(region_ids),
                "additionalProperties": False,
            }
        },
        "required": ["scores"],
        "additionalProperties": False,
    }


def _nullable(schema: dict[str, Any]) -> dict[str, Any]:
    return {"anyOf": [schema, {"type": "null"}]}


def controller_schema(spec: Specification) -> dict[str, Any]:
    """Response schema of one controller decision, every identifier an enum over S.

    Strict mode allows no free-form objects, so statuses, evidence citations and relation
    constituents are lists of records and the notes are a string.
    """
    reqs = {"type": "string", "enum": [r.id for r in spec.requirements]}
    regions = {"type": "string", "enum": [r.id for r in spec.regions]}
    skills = {"type": "string", "enum": [k.id for k in spec.presentation.skills] or [""]}
    configs = {"type": "string", "enum": [c.id for c in spec.presentation.configurations]}

    def record(**props: Any) -> dict[str, Any]:
        return {"type": "object", "properties": props, "required": list(props),
                "additionalProperties": False}

    args = record(
        skill=_nullable(skills), region=_nullable(regions), target_region=_nullable(regions),
        requirements={"type": "array", "items": reqs},
        verdict=_nullable({"type": "string", "enum": ["PASS", "NO-PASS"]}),
        statuses={"type": "array", "items": record(requirement=reqs,
                                                   conforming={"type": "boolean"})},
        based_on={"type": "array", "items": record(
            requirement=reqs, scan_command_id=_nullable({"type": "string"}))},
        constituents={"type": "array", "items": record(
            requirement=reqs, parts={"type": "array", "items": reqs})})
    return record(action={"type": "string", "enum": ["LOOK", "REORIENT", "SCAN", "FINISH"]},
                  args=args, scope={"type": "array", "items": reqs},
                  believed_configuration=_nullable(configs), notes={"type": "string"},
                  rationale={"type": "string"})


def vocabulary(spec: Specification) -> list[dict[str, Any]]:
    """What the grounder may see of S: concept id, kind, name and aliases, never values."""
    return [{"id": c.id, "kind": c.kind, "name": c.name, "aliases": list(c.aliases)}
            for c in spec.concepts]


class _ChatCompletions:
    """One OpenAI-compatible chat-completions endpoint asked for schema-constrained JSON."""

    def __init__(self, base_url: str, model: str, *, api_key: str | None = None,
                 timeout: float = 30.0, client: httpx.Client | None = None,
                 transport: httpx.BaseTransport | None = None,
                 temperature: float | None = 0.0) -> None:
        if client is not None and transport is not None:
            raise ValueError("pass either an httpx.Client or a transport, not both")
        self.url = f"{base_url.rstrip('/')}/chat/completions"
        self.model, self.timeout, self.temperature = model, timeout, temperature
        self._headers = {"Authorization": f"Bearer {api_key}"} if api_key else {}
        self._owns_client = client is None
        self._client = client or httpx.Client(transport=transport)

    def close(self) -> None:
        """Close the HTTP client, unless it was passed in (then its owner closes it)."""
        if self._owns_client:
            self._client.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def ask(self, messages: list[dict[str, Any]], name: str, schema: dict[str, Any],
            key: str) -> Any:
        """POST the messages, return `key` of the JSON object the reply's content holds."""
        return self.ask_object(messages, name, schema, key)[key]

    def ask_object(self, messages: list[dict[str, Any]], name: str, schema: dict[str, Any],
                   key: str) -> dict[str, Any]:
        """POST the messages, return the JSON object the reply's content holds (with `key`)."""
        body: dict[str, Any] = {
            "model": self.model,
            "messages": messages,
            "response_format": {"type": "json_schema",
                                "json_schema": {"name": name, "strict": True, "schema": schema}},
        }
        if self.temperature is not None:
            body["temperature"] = self.temperature
        try:
            response = self._client.post(self.url, json=body, headers=self._headers,
                                         timeout=self.timeout)
        except httpx.TimeoutException as exc:
            raise ServiceUnreachable(
                f"timeout: no reply from {self.url} within {self.timeout:g} s") from exc
        except httpx.TransportError as exc:
            raise ServiceUnreachable(f"connection error: cannot reach {self.url}: {exc}") from exc
        if not response.is_success:
            raise ServiceRefused(f"{self.url} answered HTTP {response.status_code}: "
                                 f"{_error_message(response)}", response.status_code)
        content = _content(response)
        try:
            parsed = json.loads(content)
        except json.JSONDecodeError as exc:
            raise ReplyMalformed(f"malformed JSON in the reply content ({exc.msg} at "
                                 f"char {exc.pos}): {content[:120]!r}") from exc
        if not isinstance(parsed, dict) or key not in parsed:
            raise ReplyMalformed(f"the reply content has no '{key}' key: {content[:120]!r}")
        return parsed


def _error_message(response: httpx.Response) -> str:
    # OpenAI-style servers answer {"error": {"message", "type", "param", "code"}}; others differ.
    try:
        err = response.json().get("error")
    except (ValueError, AttributeError):
        err = None
    if isinstance(err, dict) and err.get("message"):
        kind = err.get("type") or err.get("code")
        return f"{kind}: {err['message']}" if kind else str(err["message"])
    if isinstance(err, str):
        return err
    return response.text[:200] or response.reason_phrase


def _content(response: httpx.Response) -> str:
    try:
        message = response.json()["choices"][0]["message"]
    except (ValueError, KeyError, IndexError, TypeError) as exc:
        raise ReplyMalformed(
            f"the reply is not a chat completion (no choices[0].message): "
            f"{response.text[:120]!r}") from exc
    if not isinstance(message, dict):
        raise ReplyMalformed("the reply's choices[0].message is not an object")
    if message.get("refusal"):
        raise ReplyMalformed(f"the model refused: {message['refusal']}")
    content = message.get("content")
    if not isinstance(content, str):
        raise ReplyMalformed(f"the reply's message content is {type(content).__name__}, "
                             "not a JSON string")
    return content


class OpenAIChatGrounder(_ChatCompletions):
    """VLM grounder restricted by a json_schema enum to the concept ids of S (eq. 8)."""

    @property
    def name(self) -> str:
        """Grounder name recorded in InstructionGrounded and ScopeGrounded."""
        return f"{BACKEND}:{self.model}"

    def ground(self, instruction: str, spec: Specification) -> list[Any]:
        """The concept ids the model proposes, as produced (the domain checks them against S)."""
        user = (f"Instruction: {instruction}\n\nConcept vocabulary of specification "
                f"'{spec.id}':\n{json.dumps(vocabulary(spec), indent=1)}")
        concepts = self.ask([{"role": "system", "content": GROUNDING_PROMPT},
                             {"role": "user", "content": user}],
                            "grounding", grounding_schema(spec), "concepts")
        if not isinstance(concepts, list):
            raise ReplyMalformed(f"'concepts' is {type(concepts).__name__}, not a list")
        return concepts


class OpenAIChatRegionMatcher(_ChatCompletions):
    """VLM region matcher: per-region scores of one LOOK image (eq. 12)."""

    def __init__(self, base_url: str, model: str, *, api_key: str | None = None,
                 timeout: float = 30.0, client: httpx.Client | None = None,
                 transport: httpx.BaseTransport | None = None,
                 temperature: float | None = 0.0, image_type: str = "image/jpeg") -> None:
        super().__init__(base_url, model, api_key=api_key, timeout=timeout, client=client,
                         transport=transport, temperature=temperature)
        self.image_type = image_type

    def match(self, image: bytes, regions: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
        """Region id -> score as produced (the domain rejects unknown ids, out-of-range values)."""
        ids = [str(r["id"]) for r in regions]
        listing = json.dumps([{"id": r["id"], "description": r["description"]} for r in regions],
                             indent=1)
        data_url = f"data:{self.image_type};base64,{base64.b64encode(image).decode('ascii')}"
        user = [{"type": "text", "text": f"Regions of the specification:\n{listing}"},
                {"type": "image_url", "image_url": {"url": data_url}}]
        scores = self.ask([{"role": "system", "content": MATCHING_PROMPT},
                           {"role": "user", "content": user}],
                          "region_scores", region_scores_schema(ids), "scores")
        if not isinstance(scores, dict):
            raise ReplyMalformed(f"'scores' is {type(scores).__name__}, not an object")
        return scores


class OpenAIChatController(OpenAIChatRegionMatcher):
    """The vlm_direct baseline on a real VLM: one decision per request, images attached."""

    def choose(self, spec: Specification, payload: Mapping[str, Any],
               images: Mapping[str, bytes]) -> dict[str, Any]:
        """The ActionChosen fields of the model's next decision (the domain checks ids)."""
        context = {k: payload[k] for k in ("instruction", "observation", "look_views",
                                           "scan_slot", "step") if k in payload}
        context["notes"] = payload.get("notes", {}).get("text", "")
        document = spec.model_dump(mode="json", exclude_none=True)
        user: list[dict[str, Any]] = [{"type": "text", "text": (
            f"Specification:\n{json.dumps(document)}\n\nState:\n{json.dumps(context)}")}]
        for view, image in sorted(images.items()):
            data = base64.b64encode(image).decode("ascii")
            user += [{"type": "text", "text": f"LOOK image {view}:"},
                     {"type": "image_url", "image_url": {"url": f"data:{self.image_type};"
                                                                f"base64,{data}"}}]
        reply = self.ask_object([{"role": "system", "content": CONTROLLER_PROMPT},
                                 {"role": "user", "content": user}], "next_action",
                                controller_schema(spec), "action")
        return _decision(reply)


def _decision(reply: Mapping[str, Any]) -> dict[str, Any]:
    """A schema-shaped reply as ActionChosen fields (records back to mappings)."""
    try:
        args = dict(reply["args"])
        statuses = {s["requirement"]: s["conforming"] for s in args.pop("statuses", []) or []}
        based = {b["requirement"]: b["scan_command_id"] for b in args.pop("based_on", []) or []}
        parts = {c["requirement"]: c["parts"] for c in args.pop("constituents", []) or []}
        out = {k: v for k, v in args.items() if v not in (None, [])}
        if reply["action"] == "FINISH":
            out.update(statuses=statuses, based_on=based, constituents=parts)
        return {"action": reply["action"], "args": out, "scope": list(reply.get("scope") or []),
                "believed_configuration": reply.get("believed_configuration"),
                "notes": {"text": str(reply.get("notes") or "")},
                "rationale": str(reply.get("rationale") or "")}
    except (KeyError, TypeError, AttributeError) as exc:
        raise ReplyMalformed(f"the decision does not have the schema's shape: {exc}") from exc


class VlmModels:
    """Model-role handlers over a grounder and a region matcher (the `openai` backend), and
    the vlm_direct baseline's controller when one is configured."""

    def __init__(self, grounder: Grounder, matcher: RegionMatcher, blobs: BlobStore,
                 catalog: Catalog, controller: OpenAIChatController | None = None) -> None:
        self.grounder, self.matcher, self.blobs, self.catalog = grounder, matcher, blobs, catalog
        self.controller = controller

    @classmethod
    def from_settings(cls, settings: Settings, blobs: BlobStore, catalog: Catalog) -> VlmModels:
        """Both adapters on the service FRAME_VLM_BASE_URL names."""
        if not settings.vlm_base_url:
            raise ValueError("the 'openai' model backend needs FRAME_VLM_BASE_URL (the "
                             "OpenAI-compatible API root, e.g. https://api.openai.com/v1)")
        url, model, timeout = settings.vlm_base_url, settings.vlm_model, settings.vlm_timeout_s
        key = settings.vlm_api_key.get_secret_value() if settings.vlm_api_key else None
        return cls(OpenAIChatGrounder(url, model, api_key=key, timeout=timeout),
                   OpenAIChatRegionMatcher(url, model, api_key=key, timeout=timeout,
                                           image_type=settings.vlm_image_type),
                   blobs, catalog,
                   OpenAIChatController(url, model, api_key=key, timeout=timeout,
                                        image_type=settings.vlm_image_type))

    def close(self) -> None:
        """Close the adapters' HTTP clients."""
        for adapter in (self.grounder, self.matcher, self.controller):
            close = getattr(adapter, "close", None)
            if close is not None:
                close()

    def handlers(self) -> dict[str, Handler]:
        """Command type -> handler."""
        handlers: dict[str, Handler] = {"GroundInstruction": self.ground,
                                        "MatchRegions": self.match}
        if self.controller is not None:
            handlers["ChooseAction"] = self.choose
        return handlers

    def choose(self, cmd: ClaimedCommand) -> ev.Event:
        """vlm_direct: the controlling VLM's next action."""
        assert self.controller is not None
        p = cmd.payload
        spec = self.catalog.get(p["specification"]).spec
        images = {v: self.blobs.get(sha) for v, sha in p["observation"].get("images", {}).items()}
        started = time.monotonic()
        fields = self.controller.choose(spec, p, images)
        return ev.ActionChosen(command_id=cmd.command_id, model=self.controller.model,
                               backend=BACKEND, duration_s=time.monotonic() - started, **fields)

    def ground(self, cmd: ClaimedCommand) -> ev.Event:
        """Ground the instruction to concept ids of S (checked against S by the episode)."""
        p = cmd.payload
        spec = self.catalog.get(p["specification"]).spec
        started = time.monotonic()
        concepts = self.grounder.ground(p["instruction"], spec)
        return ev.InstructionGrounded(command_id=cmd.command_id, grounder=self.grounder.name,
                                      concepts=concepts, backend=BACKEND,
                                      duration_s=time.monotonic() - started)

    def match(self, cmd: ClaimedCommand) -> ev.Event:
        """Score every specification region against one LOOK image."""
        p = cmd.payload
        image = self.blobs.get(p["image_sha256"])
        started = time.monotonic()
        scores = self.matcher.match(image, p["regions"])
        return ev.RegionsMatched(command_id=cmd.command_id, view=p["view"], round=p["round"],
                                 scores=scores, model=self.matcher.model, backend=BACKEND,
                                 duration_s=time.monotonic() - started)
