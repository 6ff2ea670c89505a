"""A fake OpenAI-compatible chat-completions server on loopback, scripted per test.

It speaks the real shapes (`POST /v1/chat/completions`, a `chat.completion` body, OpenAI-style
`{"error": {...}}` bodies) and refuses, with a 400 as a strict server would, any request whose
`response_format` is not a strict `json_schema` that follows OpenAI's strict-mode rules (every
object closed with `additionalProperties: false` and every property required), whose grounding
schema lacks an `enum` of concept ids (or names other ids than the spec's, when the fake was told
them), or whose region-scoring request carries no base64 `data:` image. Answers come from a
per-schema script (`grounding`, `region_scores`): what to say is up to the test, including ids
outside S, malformed content, HTTP errors and hangs past the client's timeout. It also lists
its served models (`GET /v1/models`, OpenAI's model list) and its version (`GET /version`, as
vLLM does) for the preflight probe.
"""

from __future__ import annotations

import asyncio
import base64
import binascii
import json
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import uvicorn
from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse

from app.processes import free_port


@dataclass(frozen=True)
class Reply:
    """Answer 200 with this message content (or the content a function computes from the body)."""

    content: str | Callable[[dict[str, Any]], str]
    refusal: str | None = None


@dataclass(frozen=True)
class Fail:
    """Answer with an HTTP error and an OpenAI-style error body."""

    status: int
    message: str
    type: str = "server_error"
    retry_after: float | None = None


@dataclass(frozen=True)
class Hang:
    """Answer nothing for this long (released early when the server stops)."""

    seconds: float


Step = Reply | Fail | Hang


def concepts(*ids: object, spans: Mapping[str, str] | None = None) -> Reply:
    """A grounding answer naming these concept ids, each citing the span `spans` gives it, or
    else the whole instruction (a model that quotes everything for every concept)."""

    def content(body: dict[str, Any]) -> str:
        whole = instruction_of(body)
        return json.dumps({"concepts": [{"concept": c, "span": (spans or {}).get(str(c), whole)}
                                        for c in ids]})

    return Reply(content)


def instruction_of(body: dict[str, Any]) -> str:
    """The instruction of a grounding request, as OpenAIChatGrounder words it ('Instruction:
    ...' before the concept vocabulary); '' if there is none."""
    for message in body.get("messages", []):
        content = message.get("content")
        if message.get("role") == "user" and isinstance(content, str) \
                and content.startswith("Instruction: "):
            return content[len("Instruction: "):].rpartition("\n\nConcept vocabulary")[0]
    return ""


def scores(values: Mapping[str, object]) -> Reply:
    """A region-matching answer with these scores."""
    return Reply(json.dumps({"scores": dict(values)}))


def error_body(message: str, type_: str, code: str | None = None,
               param: str | None = None) -> dict[str, Any]:
    """The OpenAI error envelope."""
    return {"error": {"message": message, "type": type_, "param": param, "code": code}}


def strict_schema_problems(schema: Any, path: str = "$") -> list[str]:
    """Where a schema breaks OpenAI's strict-mode rules for objects."""
    if not isinstance(schema, dict):
        return [f"{path} is not a schema object"]
    problems: list[str] = []
    if schema.get("type") == "object":
        props = schema.get("properties", {})
        if schema.get("additionalProperties") is not False:
            problems.append(f"{path}: additionalProperties must be false")
        if sorted(schema.get("required", [])) != sorted(props):
            problems.append(f"{path}: every property must be required")
        for name, sub in props.items():
            problems += strict_schema_problems(sub, f"{path}.{name}")
    if schema.get("type") == "array":
        problems += strict_schema_problems(schema.get("items"), f"{path}[]")
    return problems


class FakeChatServer:
    """The fake's state: the script, the requests received, and the uvicorn server."""

    def __init__(self, *, concept_ids: Iterable[str] | None = None,
                 api_key: str | None = None, served: Iterable[str] = ("fake-vlm",),
                 version: str | None = "0.11.0-fake") -> None:
        self.concept_ids = list(concept_ids) if concept_ids is not None else None
        self.api_key = api_key
        self.served, self.version = list(served), version
        self.requests: list[dict[str, Any]] = []
        self.headers: list[dict[str, str]] = []
        self._script: dict[str, deque[Step]] = {}
        self._defaults: dict[str, Step] = {}
        self._released = threading.Event()
        self._lock = threading.Lock()
        self.port = free_port()
        self.base_url = f"http://127.0.0.1:{self.port}/v1"
        self._server = uvicorn.Server(uvicorn.Config(self._app(), host="127.0.0.1",
                                                     port=self.port, log_level="warning",
                                                     lifespan="off"))
        self._thread = threading.Thread(target=self._server.run, daemon=True)

    def script(self, schema_name: str, *steps: Step) -> None:
        """Answer the next requests for this response schema with these steps, in order."""
        with self._lock:
            self._script.setdefault(schema_name, deque()).extend(steps)

    def always(self, schema_name: str, step: Step) -> None:
        """Answer requests for this schema with `step` once its script has run out."""
        with self._lock:
            self._defaults[schema_name] = step

    def requests_for(self, schema_name: str) -> list[dict[str, Any]]:
        """The request bodies received for one response schema."""
        return [r for r in self.requests
                if r.get("response_format", {}).get("json_schema", {}).get("name") == schema_name]

    def _next(self, schema_name: str) -> Step:
        with self._lock:
            queue = self._script.get(schema_name)
            if queue:
                return queue.popleft()
            default = self._defaults.get(schema_name)
        if default is None:
            return Fail(500, f"fake server has no scripted answer for '{schema_name}'")
        return default

    def _authorized(self, request: Request) -> bool:
        return self.api_key is None or (
            request.headers.get("authorization") == f"Bearer {self.api_key}")

    def _app(self) -> FastAPI:
        app = FastAPI()

        @app.get("/v1/models")
        async def models(request: Request) -> JSONResponse:
            if not self._authorized(request):
                return JSONResponse(error_body("Incorrect API key provided.",
                                               "invalid_request_error", "invalid_api_key"), 401)
            return JSONResponse({"object": "list", "data": [
                {"id": m, "object": "model", "created": 1_700_000_000, "owned_by": "vllm"}
                for m in self.served]})

        @app.get("/version")
        async def version() -> JSONResponse:
            if self.version is None:
                return JSONResponse({"detail": "Not Found"}, 404)
            return JSONResponse({"version": self.version})

        @app.post("/v1/chat/completions")
        async def complete(request: Request) -> JSONResponse:
            body = await request.json()
            with self._lock:
                self.requests.append(body)
                self.headers.append(dict(request.headers))
            if not self._authorized(request):
                return JSONResponse(error_body("Incorrect API key provided.",
                                               "invalid_request_error", "invalid_api_key"), 401)
            problem = self._invalid(body)
            if problem:
                return JSONResponse(error_body(problem, "invalid_request_error",
                                               param="response_format"), 400)
            step = self._next(body["response_format"]["json_schema"]["name"])
            if isinstance(step, Hang):
                deadline = time.monotonic() + step.seconds
                while time.monotonic() < deadline and not self._released.is_set():
                    await asyncio.sleep(0.01)
                return JSONResponse(error_body("hang ended", "server_error"), 504)
            if isinstance(step, Fail):
                headers = ({"Retry-After": f"{step.retry_after:g}"}
                           if step.retry_after is not None else None)
                return JSONResponse(error_body(step.message, step.type), step.status,
                                    headers=headers)
            content = step.content(body) if callable(step.content) else step.content
            return JSONResponse(self._completion(body, content, step.refusal))

        return app

    def _invalid(self, body: dict[str, Any]) -> str | None:
        if not isinstance(body.get("model"), str) or not body.get("messages"):
            return "'model' and 'messages' are required"
        fmt = body.get("response_format") or {}
        if fmt.get("type") != "json_schema":
            return "response_format.type must be 'json_schema'"
        spec = fmt.get("json_schema") or {}
        if not spec.get("name") or spec.get("strict") is not True or "schema" not in spec:
            return "response_format.json_schema needs a name, strict: true and a schema"
        problems = strict_schema_problems(spec["schema"])
        if problems:
            return f"Invalid schema for response_format '{spec['name']}': {'; '.join(problems)}"
        if spec["name"] == "grounding":
            items = spec["schema"].get("properties", {}).get("concepts", {}).get("items", {})
            enum = items.get("properties", {}).get("concept", {}).get("enum")
            if items.get("properties", {}).get("span", {}).get("type") != "string":
                return "the grounding schema must ask for the span that selects each concept"
            if not isinstance(enum, list) or not enum:
                return "the grounding schema must enumerate the concept ids of S"
            if self.concept_ids is not None and sorted(enum) != sorted(self.concept_ids):
                return f"the grounding enum {enum} is not the concept ids {self.concept_ids}"
        if spec["name"] == "region_scores" and not _data_url_images(body["messages"]):
            return "the region-scoring request carries no base64 data: image"
        return None

    def _completion(self, body: dict[str, Any], content: str,
                    refusal: str | None) -> dict[str, Any]:
        n = len(self.requests)
        return {
            "id": f"chatcmpl-fake{n:04d}",
            "object": "chat.completion",
            "created": 1_700_000_000 + n,
            "model": body["model"],
            "choices": [{
                "index": 0,
                "message": {"role": "assistant", "content": None if refusal else content,
                            "refusal": refusal},
                "logprobs": None,
                "finish_reason": "stop",
            }],
            "usage": {"prompt_tokens": 100, "completion_tokens": 10, "total_tokens": 110},
        }

    def start(self) -> None:
        """Serve on the loopback port until `stop`."""
        self._thread.start()
        deadline = time.monotonic() + 20
        while not self._server.started:
            if time.monotonic() > deadline or not self._thread.is_alive():
                raise RuntimeError("the fake chat server did not start")
            time.sleep(0.01)

    def stop(self) -> None:
        """Release any hanging answer, then shut the server down."""
        self._released.set()
        self._server.should_exit = True
        self._thread.join(10)


def _data_url_images(messages: list[dict[str, Any]]) -> list[bytes]:
    images = []
    for message in messages:
        parts = message.get("content")
        if not isinstance(parts, list):
            continue
        for part in parts:
            url = part.get("image_url", {}).get("url", "") if part.get("type") == "image_url" \
                else ""
            head, sep, data = url.partition(";base64,")
            if head.startswith("data:") and sep:
                try:
                    images.append(base64.b64decode(data, validate=True))
                except binascii.Error:
                    continue
    return images


def data_url_images(body: dict[str, Any]) -> list[bytes]:
    """The decoded `data:` images of a request body."""
    return _data_url_images(body["messages"])


@contextmanager
def fake_chat_server(*, concept_ids: Iterable[str] | None = None, api_key: str | None = None,
                     served: Iterable[str] = ("fake-vlm",)) -> Iterator[FakeChatServer]:
    """A started fake, stopped on exit."""
    server = FakeChatServer(concept_ids=concept_ids, api_key=api_key, served=served)
    server.start()
    try:
        yield server
    finally:
        server.stop()
