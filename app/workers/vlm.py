"""Model role on a real VLM: grounding (eq. 8), region matching (eq. 12) and the vlm_direct
controller, over OpenAI-compatible chat completions.

Each adapter asks for a strict `json_schema` response built from S, so a server that honours
strict schemas can only name identifiers S declares. The exchange itself (timeouts, bounded
retries with backoff on transport errors and 5xx, bounded re-asks with the validation error fed
back) is `app.cell.vlm.ChatCompletions`; this module builds the prompts and schemas and turns
each answer into one outcome event whose `provenance["attempts"]` logs every attempt.

Why the attempt log rides in the outcome event rather than in events of its own: a command has
exactly one outcome, appended with the command's id as its idempotency key, so a re-delivered
command can never double-count; the episode's decisions depend only on the outcome, so replay
stays exact; and the domain needs no event type for transport chatter. A reply still invalid
when the re-asks are spent is recorded as produced: the episode rejects it (GroundingRejected,
ModelOutputRejected) and re-dispatches within its budget, so nothing invalid is ever dispatched.
The fake server for tests is `tests/vlm_fake.py`; a test passes an `httpx.Client` (or transport)
in through the constructor.
"""

from __future__ import annotations

import base64
import json
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Generic, Protocol, TypeVar

import httpx

from app.bootstrap import Settings
from app.catalog import Catalog
from app.cell.config import VlmDevice
from app.cell.vlm import (
    Answer,
    Attempt,
    ChatCompletions,
    ModelServiceError,
    ReplyMalformed,
    ServiceRefused,
    ServiceUnreachable,
    api_key,
)
from app.domain.episode import events as ev
from app.domain.grounding.embedded import (
    EmbeddedGrounding,
    uncited,
    uncovered,
    words_selecting,
)
from app.domain.scope import GroundingRejected, validate_proposal
from app.domain.spec import Specification
from app.ledger import BlobStore, ClaimedCommand
from app.workers.runner import Handler

__all__ = ["ModelServiceError", "OpenAIChatController", "OpenAIChatGrounder",
           "OpenAIChatRegionMatcher", "Proposal", "ReplyMalformed", "ServiceRefused",
           "ServiceUnreachable", "VlmModels", "controller_schema", "grounding_schema",
           "region_scores_schema"]

T = TypeVar("T")

BACKEND = "openai"

GROUNDING_PROMPT = (
    "You ground inspection instructions in a part specification. From the concept vocabulary "
    "given, choose every concept the instruction asks to have inspected. Use identifiers "
    "exactly as listed; never invent one. For each concept, quote the words of the "
    "instruction that select it, verbatim. Every word that names a characteristic (flatness, "
    "depth, position, ...) or a feature (a hole, a groove, a face, ...) must be quoted for some "
    "concept. Answer with a JSON object "
    '{"concepts": [{"concept": identifier, "span": words of the instruction}, ...]}.'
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


@dataclass(frozen=True)
class Proposal(Generic[T]):
    """A model's answer as produced, whether it met the response schema, and every attempt."""

    value: T
    conforms: bool = True
    attempts: list[Attempt] = field(default_factory=list)
    # a grounding's per-concept citations, as produced: [{"concept": id, "span": words}]
    cited: list[dict[str, Any]] = field(default_factory=list)


class Grounder(Protocol):
    """Proposes concept identifiers of S for an instruction (g_theta of eq. 8)."""

    @property
    def name(self) -> str:
        """Recorded as the grounder of InstructionGrounded and ScopeGrounded."""
        ...

    def ground(self, instruction: str, spec: Specification,
               feedback: str | None = None) -> Proposal[list[Any]]:
        """The proposed concept ids, as produced (the episode validates them against S), with
        the instruction span the model cites for each (`Proposal.cited`); `feedback` says why
        an earlier answer was not accepted."""
        ...


class RegionMatcher(Protocol):
    """Scores every specification region against one LOOK image (m_i(f) of eq. 12)."""

    @property
    def model(self) -> str:
        """Recorded as the model of RegionsMatched."""
        ...

    def match(self, image: bytes, regions: Sequence[Mapping[str, Any]],
              view: str | None = None) -> Proposal[dict[str, Any]]:
        """Region id -> score as produced (the episode validates ids and ranges)."""
        ...


def grounding_schema(spec: Specification) -> dict[str, Any]:
    """Response schema whose only admissible concepts are the concept ids of S (eq. 8), each
    with the instruction span that selects it."""
    return {
        "type": "object",
        "properties": {
            "concepts": {
                "type": "array",
                "items": {
                    "type": "object",
                    "properties": {
                        "concept": {"type": "string", "enum": [c.id for c in spec.concepts]},
                        "span": {"type": "string"},
                    },
                    "required": ["concept", "span"],
                    "additionalProperties": False,
                },
                "minItems": 1,
            }
        },
        "required": ["concepts"],
        "additionalProperties": False,
    }


def citations(items: Sequence[Any]) -> tuple[list[Any], list[dict[str, Any]]]:
    """(concept ids, citations) of a grounding answer's items, as produced: a record gives its
    `concept` and `span`; a bare identifier (a server that ignored the schema) is a concept
    cited by no span. Anything else is passed on as the id for the episode to reject."""
    ids: list[Any] = []
    cited: list[dict[str, Any]] = []
    for item in items:
        if isinstance(item, Mapping):
            ids.append(item.get("concept"))
            span = item.get("span")
            cited.append({"concept": item.get("concept"),
                          "span": span if isinstance(span, str) else None})
        else:
            ids.append(item)
            cited.append({"concept": item, "span": None})
    return ids, cited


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


def image_media_type(image: bytes, default: str = "image/jpeg") -> str:
    """The media type of an encoded image from its magic bytes (PNG, JPEG, WebP, GIF)."""
    if image.startswith(b"\x89PNG\r\n\x1a\n"):
        return "image/png"
    if image.startswith(b"\xff\xd8\xff"):
        return "image/jpeg"
    if image[:4] == b"RIFF" and image[8:12] == b"WEBP":
        return "image/webp"
    if image.startswith((b"GIF87a", b"GIF89a")):
        return "image/gif"
    return default


def _proposal(answer: Answer, value: T) -> Proposal[T]:
    return Proposal(value, answer.conforms, answer.attempts)


class OpenAIChatGrounder(ChatCompletions):
    """VLM grounder restricted by a json_schema enum to the concept ids of S (eq. 8)."""

    @property
    def name(self) -> str:
        """Grounder name recorded in InstructionGrounded and ScopeGrounded."""
        return f"{BACKEND}:{self.model}"

    def ground(self, instruction: str, spec: Specification,
               feedback: str | None = None) -> Proposal[list[Any]]:
        """The concept ids the model proposes, as produced (the domain checks them against S),
        with the span it cites for each."""
        user = (f"Instruction: {instruction}\n\nConcept vocabulary of specification "
                f"'{spec.id}':\n{json.dumps(vocabulary(spec), indent=1)}")
        messages = [{"role": "system", "content": GROUNDING_PROMPT},
                    {"role": "user", "content": user}]
        if feedback:
            messages.append({"role": "user", "content": feedback})
        answer = self.ask(messages, "grounding", grounding_schema(spec), {"concepts": list})
        ids, cited = citations(answer.value["concepts"])
        return Proposal(ids, answer.conforms, answer.attempts, cited)


class OpenAIChatRegionMatcher(ChatCompletions):
    """VLM region matcher: per-region scores of one LOOK image (eq. 12).

    `image_type` is the media type of the data URL; None reads it from the image's magic bytes.
    """

    def __init__(self, base_url: str, model: str, *, image_type: str | None = "image/jpeg",
                 **options: Any) -> None:
        super().__init__(base_url, model, **options)
        self.image_type = image_type

    def data_url(self, image: bytes) -> str:
        """The image as a base64 data URL."""
        media = self.image_type or image_media_type(image)
        return f"data:{media};base64,{base64.b64encode(image).decode('ascii')}"

    def match(self, image: bytes, regions: Sequence[Mapping[str, Any]],
              view: str | None = None) -> Proposal[dict[str, Any]]:
        """Region id -> score as produced (the domain rejects unknown ids, out-of-range values)."""
        ids = [str(r["id"]) for r in regions]
        listing = json.dumps([{"id": r["id"], "description": r["description"]} for r in regions],
                             indent=1)
        seen = f"LOOK view {view}: " if view else ""
        user = [{"type": "text", "text": f"{seen}Regions of the specification:\n{listing}"},
                {"type": "image_url", "image_url": {"url": self.data_url(image)}}]
        answer = self.ask([{"role": "system", "content": MATCHING_PROMPT},
                           {"role": "user", "content": user}],
                          "region_scores", region_scores_schema(ids), {"scores": dict})
        return _proposal(answer, dict(answer.value["scores"]))


class OpenAIChatController(OpenAIChatRegionMatcher):
    """The vlm_direct baseline on a real VLM: one decision per request, images attached."""

    def choose(self, spec: Specification, payload: Mapping[str, Any],
               images: Mapping[str, bytes]) -> Proposal[dict[str, Any]]:
        """The ActionChosen fields of the model's next decision (the domain checks ids)."""
        context = {k: payload[k] for k in ("instruction", "observation", "look_views",
                                           "scan_slot", "step") if k in payload}
        context["notes"] = payload.get("notes", {}).get("text", "")
        document = spec.model_dump(mode="json", exclude_none=True)
        user: list[dict[str, Any]] = [{"type": "text", "text": (
            f"Specification:\n{json.dumps(document)}\n\nState:\n{json.dumps(context)}")}]
        for view, image in sorted(images.items()):
            user += [{"type": "text", "text": f"LOOK image {view}:"},
                     {"type": "image_url", "image_url": {"url": self.data_url(image)}}]
        answer = self.ask([{"role": "system", "content": CONTROLLER_PROMPT},
                           {"role": "user", "content": user}], "next_action",
                          controller_schema(spec), {"action": str, "args": dict})
        try:
            return _proposal(answer, _decision(answer.value))
        except ReplyMalformed as exc:
            raise ReplyMalformed(str(exc).removeprefix("vlm: "), answer.attempts) from exc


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
                 catalog: Catalog, controller: OpenAIChatController | None = None, *,
                 union: bool = False, checks: int = 2) -> None:
        self.grounder, self.matcher, self.blobs, self.catalog = grounder, matcher, blobs, catalog
        self.controller = controller
        # how the VLM's grounding meets the embedded reading: `union` takes both (recording
        # both); otherwise an answer missing what the embedded reading selects, or citing
        # spans that do not account for it, is asked again up to `checks` times, then the
        # grounding abstains
        self.union, self.checks = union, checks

    @classmethod
    def from_settings(cls, settings: Settings, blobs: BlobStore, catalog: Catalog) -> VlmModels:
        """The adapters on the service FRAME_VLM_BASE_URL names."""
        if not settings.vlm_base_url:
            raise ValueError("the 'openai' model backend needs FRAME_VLM_BASE_URL (the "
                             "OpenAI-compatible API root, e.g. https://api.openai.com/v1)")
        key = settings.vlm_api_key.get_secret_value() if settings.vlm_api_key else None
        models = cls._build(settings.vlm_base_url, settings.vlm_model, blobs, catalog,
                            image_type=settings.vlm_image_type, api_key=key,
                            timeout=settings.vlm_timeout_s)
        models.union = settings.grounder == "union"
        return models

    @classmethod
    def from_device(cls, cfg: VlmDevice, blobs: BlobStore, catalog: Catalog, *,
                    max_reasks: int | None = None, transport: httpx.BaseTransport | None = None
                    ) -> VlmModels:
        """The adapters on the server a cell configuration's `vlm` section names (its key from
        the environment variable `api_key_env` names; image types read from the images)."""
        if cfg.backend != BACKEND or not cfg.base_url:
            raise ValueError(f"devices.vlm: backend '{cfg.backend}' has no VLM server to reach; "
                             f"use backend '{BACKEND}' with a base_url")
        return cls._build(cfg.base_url, cfg.model, blobs, catalog, image_type=None,
                          api_key=api_key(cfg), timeout=cfg.timeout_s,
                          max_retries=cfg.max_retries,
                          max_reasks=cfg.max_reasks if max_reasks is None else max_reasks,
                          transport=transport)

    @classmethod
    def _build(cls, url: str, model: str, blobs: BlobStore, catalog: Catalog, *,
               image_type: str | None, **options: Any) -> VlmModels:
        return cls(OpenAIChatGrounder(url, model, **options),
                   OpenAIChatRegionMatcher(url, model, image_type=image_type, **options),
                   blobs, catalog,
                   OpenAIChatController(url, model, image_type=image_type, **options))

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
        try:
            proposal = self.controller.choose(spec, p, images)
        except ModelServiceError as exc:
            return _failed(cmd, exc, self.controller.model, started)
        return ev.ActionChosen(command_id=cmd.command_id, model=self.controller.model,
                               backend=BACKEND, duration_s=_since(started),
                               provenance=_provenance(self.controller.model, proposal),
                               **proposal.value)

    def ground(self, cmd: ClaimedCommand) -> ev.Event:
        """Ground the instruction with the VLM, held to the embedded grounder's reading.

        The embedded grounder (embedded-v2) reads the same words first. If it cannot account
        for them (it names the words), the grounding abstains with that reason: the episode
        ends UNRESOLVED before any motion, as a refused work order would have. Otherwise the
        VLM's answer is held to the reading on two counts: its scope must hold every
        requirement the embedded reading selects, and the spans it cites per concept must be
        words of the instruction that cover every characteristic and feature span the reading
        found. An answer failing either is asked again (naming the words and what they select)
        up to `checks` times, then the grounding abstains, naming them. With `union` both are
        taken. Concept ids outside S are passed on as produced for the episode to reject."""
        p = cmd.payload
        rev, instruction = p["specification"], p["instruction"]
        spec = self.catalog.get(rev).spec
        index = self.catalog.index(rev)
        reading = self.catalog.grounder(rev).ground(instruction)
        embedded = _reading(reading)
        started = time.monotonic()
        if reading.abstained:
            return ev.InstructionGrounded(
                command_id=cmd.command_id, grounder=self.grounder.name, concepts=[],
                explanation=embedded["explanation"], lexicon=reading.lexicon,
                abstained=reading.abstained, unexplained=list(reading.unexplained),
                backend=BACKEND, duration_s=_since(started),
                provenance={"model": self.grounder.name, "embedded": embedded,
                            "note": "not sent to the VLM: the embedded reading abstained"})
        feedback: str | None = None
        checks: list[dict[str, Any]] = []
        problems: Problems = Problems()
        for _ in range(self.checks + 1):
            try:
                proposal = self.grounder.ground(instruction, spec, feedback)
            except ModelServiceError as exc:
                return _failed(cmd, exc, self.grounder.name, started)
            try:
                concepts, _ = validate_proposal(proposal.value, (), index)
            except GroundingRejected:
                problems = Problems()       # passed on as produced: the episode rejects it
                break
            if self.union:
                return self._union(cmd, reading, embedded, proposal, list(concepts), started)
            missing = uncovered(reading, index, concepts)
            fabricated, uncited_words = uncited(reading, instruction,
                                                [c["span"] for c in proposal.cited])
            problems = Problems(missing, words_selecting(reading, index, missing)
                                if missing else [], fabricated, uncited_words)
            checks.append({"concepts": list(concepts), "cited": proposal.cited,
                           "missing": missing, "fabricated": fabricated,
                           "uncited": uncited_words})
            if not problems:
                break
            feedback = problems.feedback(list(concepts))
        provenance = {**_provenance(self.grounder.name, proposal), "embedded": embedded,
                      "cited": proposal.cited, "checks": checks}
        if problems:
            return ev.InstructionGrounded(
                command_id=cmd.command_id, grounder=self.grounder.name,
                concepts=proposal.value, explanation=embedded["explanation"],
                lexicon=reading.lexicon,
                abstained=f"{problems.reason()} after {len(checks)} answer(s)",
                unexplained=problems.words(), backend=BACKEND, duration_s=_since(started),
                provenance=provenance)
        return ev.InstructionGrounded(command_id=cmd.command_id, grounder=self.grounder.name,
                                      concepts=proposal.value, backend=BACKEND,
                                      explanation=embedded["explanation"],
                                      lexicon=reading.lexicon, duration_s=_since(started),
                                      provenance=provenance)

    def _union(self, cmd: ClaimedCommand, reading: EmbeddedGrounding, embedded: dict[str, Any],
               proposal: Proposal[list[Any]], concepts: list[str],
               started: float) -> ev.InstructionGrounded:
        """Both groundings: the VLM's concepts and the embedded reading's, recorded apart."""
        union = list(dict.fromkeys([*concepts, *reading.concepts]))
        return ev.InstructionGrounded(
            command_id=cmd.command_id, grounder=f"union({self.grounder.name}, {reading.grounder})",
            concepts=union, requirements=list(reading.requirements),
            explanation=embedded["explanation"], lexicon=reading.lexicon, backend=BACKEND,
            duration_s=_since(started),
            provenance={**_provenance(self.grounder.name, proposal), "embedded": embedded,
                        "vlm_concepts": concepts, "cited": proposal.cited,
                        "agreed": set(concepts) == set(reading.concepts)
                        and not reading.requirements})

    def match(self, cmd: ClaimedCommand) -> ev.Event:
        """Score every specification region against one LOOK image."""
        p = cmd.payload
        image = self.blobs.get(p["image_sha256"])
        started = time.monotonic()
        try:
            proposal = self.matcher.match(image, p["regions"], p["view"])
        except ModelServiceError as exc:
            return _failed(cmd, exc, self.matcher.model, started)
        return ev.RegionsMatched(command_id=cmd.command_id, view=p["view"], round=p["round"],
                                 scores=proposal.value, model=self.matcher.model,
                                 backend=BACKEND, duration_s=_since(started),
                                 provenance=_provenance(self.matcher.model, proposal))


@dataclass(frozen=True)
class Problems:
    """What keeps a VLM grounding from being accepted against the embedded reading."""

    missing: list[str] = field(default_factory=list)       # requirements it leaves out
    selecting: list[str] = field(default_factory=list)     # the words that select them
    fabricated: list[str] = field(default_factory=list)    # cited spans not in the instruction
    uncited: list[str] = field(default_factory=list)       # characteristic/feature spans no
    #                                                        citation covers

    def __bool__(self) -> bool:
        return bool(self.missing or self.fabricated or self.uncited)

    def words(self) -> list[str]:
        """The instruction's words the grounding leaves unexplained."""
        return list(dict.fromkeys([*self.selecting, *self.uncited]))

    def reason(self) -> str:
        """Why the grounding abstains."""
        parts = []
        if self.missing:
            parts.append(f"the VLM grounding leaves {_quoted(self.selecting)} unexplained "
                         f"(they select {', '.join(self.missing)})")
        if self.uncited:
            parts.append(f"the VLM cites no words for {_quoted(self.uncited)}")
        if self.fabricated:
            parts.append(f"the VLM cites words not in the instruction: "
                         f"{_quoted(self.fabricated)}")
        return "; ".join(parts)

    def feedback(self, concepts: list[str]) -> str:
        """What the model is told when it is asked again."""
        parts = [f"Your answer {concepts} was not accepted."]
        if self.missing:
            parts.append(f"The words {_quoted(self.selecting)} select "
                         f"{', '.join(self.missing)}, which none of the concepts you chose "
                         "covers.")
        if self.uncited:
            parts.append(f"No concept you chose cites {_quoted(self.uncited)}: each names a "
                         "characteristic or a feature and must be quoted as the span of the "
                         "concept it selects.")
        if self.fabricated:
            parts.append(f"The spans {_quoted(self.fabricated)} do not occur in the "
                         "instruction: quote its words verbatim.")
        parts.append("Choose every concept the instruction asks to have inspected.")
        return " ".join(parts)


def _quoted(words: Sequence[str]) -> str:
    return ", ".join(repr(w) for w in words)


def _reading(g: EmbeddedGrounding) -> dict[str, Any]:
    """The embedded reading as provenance records it."""
    return {"grounder": g.grounder, "lexicon": g.lexicon, "concepts": list(g.concepts),
            "requirements": list(g.requirements), "abstained": g.abstained,
            "explanation": [s.as_dict() for s in g.explanation]}


def _since(started: float) -> float:
    return round(time.monotonic() - started, 3)


def _provenance(model: str, proposal: Proposal[Any]) -> dict[str, Any]:
    return {"model": model, "conforms": proposal.conforms, "attempts": proposal.attempts}


def _failed(cmd: ClaimedCommand, exc: ModelServiceError, model: str,
            started: float) -> ev.ActionFailed:
    """The typed failure, with the attempt log the exception carries (the runner's form)."""
    return ev.ActionFailed(command_id=cmd.command_id, action=cmd.type,
                           error=f"{type(exc).__name__}: {exc}", backend=BACKEND,
                           duration_s=_since(started),
                           provenance={"model": model, "conforms": False,
                                       "attempts": exc.attempts})
