"""The VLM server as a cell device: one schema-constrained chat-completions exchange, and its probe.

A VLM server (vLLM, SGLang, Ollama, or a hosted API) is reached over the OpenAI-compatible
`POST {base_url}/chat/completions` API. `ChatCompletions.ask` sends one request with a strict
`json_schema` response format and then, within two separate bounds:

- retries what the network or the server got wrong (connection failure, timeout, HTTP 408, 429
  and 5xx, a 2xx body that is not a chat completion) up to `max_retries` times, waiting
  `backoff_s * 2**k` (or the server's Retry-After), capped at `max_backoff_s`;
- re-asks what the model got wrong (content that is not the JSON object asked for, or one that
  breaks the schema: an identifier outside S, a score outside [0, 1], a missing key) up to
  `max_reasks` times, giving the model its previous answer and the named problems.

Every attempt, the accepted one included, is logged as a JSON-able record; the model worker
stores the log in the outcome event's `provenance["attempts"]`, so the ledger shows each one.
A reply still breaking the schema when the re-asks are spent is returned as produced (flagged):
the episode, not the adapter, is the authority that rejects it and retries within its budget.
Nothing above retries a 4xx other than 408/429: a wrong key or model name does not heal.

Exceptions::

    DeviceFault                  (app.cell.devices; the worker records it as ActionFailed)
    └── ModelServiceError        the model service gave no usable answer; `.attempts` is the log
        ├── ServiceUnreachable   timeout or connection failure, retries spent
        ├── ServiceRefused       a non-2xx status (the OpenAI error body's message is kept)
        └── ReplyMalformed       not a chat completion, a refusal, or content that is not the
                                 JSON object the schema asked for, re-asks spent
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import httpx

from app.cell.config import VlmDevice
from app.cell.devices import DeviceFault, DeviceReport, DeviceUnreachable
from app.cell.http_client import OwnedHttpClient

DEVICE = "vlm"
RETRYABLE_STATUS = frozenset({408, 429, 500, 502, 503, 504})
REPLY_EXCERPT = 400     # characters of a rejected reply kept in the attempt log

Attempt = dict[str, Any]


class ModelServiceError(DeviceFault):
    """The model service gave no usable answer; `attempts` is the log of every try."""

    def __init__(self, message: str, attempts: list[Attempt] | None = None,
                 code: int | str | None = None) -> None:
        self.attempts: list[Attempt] = list(attempts or [])
        super().__init__(DEVICE, message, code)


class ServiceUnreachable(ModelServiceError, DeviceUnreachable):
    """No reply: the request timed out or the connection failed."""


class ServiceRefused(ModelServiceError):
    """The service answered with a non-2xx status."""

    def __init__(self, message: str, status: int, attempts: list[Attempt] | None = None) -> None:
        self.status = status
        super().__init__(message, attempts, status)


class ReplyMalformed(ModelServiceError):
    """The reply is not a chat completion whose content is the JSON the schema asked for."""


@dataclass(frozen=True)
class Answer:
    """The JSON object a reply held, whether it met the schema, and the log of every attempt."""

    value: dict[str, Any]
    conforms: bool
    attempts: list[Attempt] = field(default_factory=list)


# ---- the response schema, checked on our side --------------------------------------------------


def schema_violations(value: Any, schema: Mapping[str, Any], path: str = "$") -> list[str]:
    """Where `value` breaks `schema` (the strict-mode subset our response schemas use).

    Supported keywords: type (object, array, string, number, integer, boolean, null), enum,
    minimum, maximum, properties, required, additionalProperties: false, items, minItems, anyOf.
    A server that honours strict schemas never produces a violation; many servers do not.
    """
    if "anyOf" in schema:
        branches = [schema_violations(value, s, path) for s in schema["anyOf"]]
        if any(not b for b in branches):
            return []
        return min(branches, key=len)
    kind = schema.get("type")
    if kind is not None and not _has_type(value, kind):
        return [f"{path}: expected {kind}, got {_json_type(value)} {_excerpt(value)}"]
    if "enum" in schema and value not in schema["enum"]:
        return [f"{path}: {value!r} is not one of the identifiers allowed here"]
    problems: list[str] = []
    if kind in ("number", "integer"):
        if "minimum" in schema and value < schema["minimum"]:
            problems.append(f"{path}: {value} is below the minimum {schema['minimum']}")
        if "maximum" in schema and value > schema["maximum"]:
            problems.append(f"{path}: {value} is above the maximum {schema['maximum']}")
    if kind == "object":
        props: Mapping[str, Any] = schema.get("properties", {})
        problems += [f"{path}: missing required key {k!r}" for k in schema.get("required", [])
                     if k not in value]
        if schema.get("additionalProperties") is False:
            problems += [f"{path}: unexpected key {k!r} (not declared here)" for k in value
                         if k not in props]
        for k, sub in props.items():
            if k in value:
                problems += schema_violations(value[k], sub, f"{path}.{k}")
    if kind == "array":
        if len(value) < schema.get("minItems", 0):
            problems.append(f"{path}: needs at least {schema['minItems']} item(s)")
        if "items" in schema:
            for i, item in enumerate(value):
                problems += schema_violations(item, schema["items"], f"{path}[{i}]")
    return problems


def _has_type(value: Any, kind: str) -> bool:
    if kind == "number":
        return isinstance(value, int | float) and not isinstance(value, bool)
    if kind == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    expected = {"object": dict, "array": list, "string": str, "boolean": bool,
                "null": type(None)}.get(kind)
    return expected is not None and isinstance(value, expected)


def _json_type(value: Any) -> str:
    return {dict: "object", list: "array", str: "string", bool: "boolean",
            type(None): "null"}.get(type(value), "number")


def _excerpt(value: Any, limit: int = 60) -> str:
    text = json.dumps(value) if not isinstance(value, str) else repr(value)
    return text if len(text) <= limit else text[:limit] + "..."


# ---- one exchange ------------------------------------------------------------------------------


class _ServerFault(Exception):
    """The network or the server failed (not the model): retried unless `retryable` is False."""

    def __init__(self, outcome: str, message: str, status: int | None = None,
                 retry_after: float | None = None, retryable: bool = True) -> None:
        self.outcome, self.status, self.retry_after = outcome, status, retry_after
        self.retryable = retryable
        super().__init__(message)


class _ModelFault(Exception):
    """Re-askable: the model's content is not the JSON object asked for."""

    def __init__(self, message: str, content: str) -> None:
        self.content = content
        super().__init__(message)


class ChatCompletions(OwnedHttpClient):
    """One OpenAI-compatible chat-completions endpoint asked for schema-constrained JSON."""

    def __init__(self, base_url: str, model: str, *, api_key: str | None = None,
                 timeout: float = 30.0, max_retries: int = 2, max_reasks: int = 2,
                 backoff_s: float = 0.5, max_backoff_s: float = 8.0,
                 client: httpx.Client | None = None,
                 transport: httpx.BaseTransport | None = None,
                 temperature: float | None = 0.0,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        if max_retries < 0 or max_reasks < 0 or backoff_s < 0 or max_backoff_s < 0:
            raise ValueError("max_retries, max_reasks and the backoff must not be negative")
        self.url = f"{base_url.rstrip('/')}/chat/completions"
        self.model, self.timeout, self.temperature = model, timeout, temperature
        self.max_retries, self.max_reasks = max_retries, max_reasks
        self.backoff_s, self.max_backoff_s, self._sleep = backoff_s, max_backoff_s, sleep
        self._headers = {"Authorization": f"Bearer {api_key}"} if api_key else {}
        super().__init__(client, transport)

    def ask(self, messages: list[dict[str, Any]], name: str, schema: dict[str, Any],
            shape: Mapping[str, type]) -> Answer:
        """POST the messages until a reply holds a JSON object with the `shape` keys (name ->
        Python type) that meets `schema`, within the retry and re-ask bounds."""
        conversation = list(messages)
        attempts: list[Attempt] = []
        retries = reasks = 0
        while True:
            started = time.monotonic()
            record: Attempt = {"attempt": len(attempts) + 1}
            attempts.append(record)
            try:
                value = self._exchange(conversation, name, schema, shape)
            except _ServerFault as fault:
                record.update(outcome=fault.outcome, status=fault.status, error=str(fault),
                              duration_s=_seconds(started))
                if not fault.retryable or retries >= self.max_retries:
                    raise self._gave_up(fault, attempts) from fault
                delay = min(self.max_backoff_s, fault.retry_after if fault.retry_after
                            is not None else self.backoff_s * 2 ** retries)
                record["retry_in_s"] = round(delay, 3)
                retries += 1
                self._sleep(delay)
                continue
            except _ModelFault as fault:
                record.update(outcome="malformed", status=200, error=str(fault),
                              reply=fault.content[:REPLY_EXCERPT], duration_s=_seconds(started))
                if reasks >= self.max_reasks:
                    raise ReplyMalformed(f"{fault} (after {len(attempts)} attempt(s))",
                                         attempts) from fault
                reasks += 1
                conversation += _feedback(fault.content, [str(fault)])
                continue
            problems = schema_violations(value, schema)
            record.update(status=200, duration_s=_seconds(started))
            if not problems:
                record["outcome"] = "accepted"
                return Answer(value, True, attempts)
            content = json.dumps(value)
            record.update(outcome="rejected", error="; ".join(problems),
                          reply=content[:REPLY_EXCERPT])
            if reasks >= self.max_reasks:
                record["note"] = "re-asks spent: passed on as produced for the episode to judge"
                return Answer(value, False, attempts)
            reasks += 1
            conversation += _feedback(content, problems)

    def _exchange(self, messages: list[dict[str, Any]], name: str, schema: dict[str, Any],
                  shape: Mapping[str, type]) -> dict[str, Any]:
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
            raise _ServerFault("unreachable", f"timeout: no reply from {self.url} within "
                                              f"{self.timeout:g} s") from exc
        except httpx.TransportError as exc:
            raise _ServerFault("unreachable", f"connection error: cannot reach {self.url}: "
                                              f"{type(exc).__name__}: {exc}") from exc
        if not response.is_success:
            message = (f"{self.url} answered HTTP {response.status_code}: "
                       f"{_error_message(response)}")
            raise _ServerFault("refused", message, response.status_code, _retry_after(response),
                               retryable=response.status_code in RETRYABLE_STATUS)
        content = _content(response)
        try:
            parsed = json.loads(content)
        except json.JSONDecodeError as exc:
            raise _ModelFault(f"malformed JSON in the reply content ({exc.msg} at char "
                              f"{exc.pos}): {content[:120]!r}", content) from exc
        if not isinstance(parsed, dict):
            raise _ModelFault(f"the reply content is a JSON {_json_type(parsed)}, not an "
                              f"object: {content[:120]!r}", content)
        for key, kind in shape.items():
            if key not in parsed:
                raise _ModelFault(f"the reply content has no '{key}' key: {content[:120]!r}",
                                  content)
            if not isinstance(parsed[key], kind):
                raise _ModelFault(f"'{key}' is {_json_type(parsed[key])}, not "
                                  f"{'a list' if kind is list else 'an object'}", content)
        return parsed

    def _gave_up(self, fault: _ServerFault, attempts: list[Attempt]) -> ModelServiceError:
        message = f"{fault} (after {len(attempts)} attempt(s))"
        if fault.outcome == "unreachable":
            return ServiceUnreachable(message, attempts)
        if fault.status is not None:
            return ServiceRefused(message, fault.status, attempts)
        return ReplyMalformed(message, attempts)


def _seconds(started: float) -> float:
    return round(time.monotonic() - started, 3)


def _feedback(content: str, problems: list[str]) -> list[dict[str, Any]]:
    """The model's rejected answer and why, so the re-ask can correct it."""
    listing = "\n".join(f"- {p}" for p in problems)
    return [{"role": "assistant", "content": content},
            {"role": "user", "content": (
                f"Your answer was rejected:\n{listing}\nAnswer again with only the JSON object "
                "the response schema describes, using identifiers exactly as listed.")}]


def _retry_after(response: httpx.Response) -> float | None:
    try:
        return max(0.0, float(response.headers["retry-after"]))
    except (KeyError, ValueError):
        return None  # absent, or an HTTP date (then our own backoff applies)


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
        # A captive proxy or a half-started server: the server's fault, so retried.
        raise _ServerFault("malformed", f"the reply is not a chat completion (no "
                                        f"choices[0].message): {response.text[:120]!r}") from exc
    if not isinstance(message, dict):
        raise _ServerFault("malformed", "the reply's choices[0].message is not an object")
    if message.get("refusal"):
        raise _ModelFault(f"the model refused: {message['refusal']}", str(message["refusal"]))
    content = message.get("content")
    if not isinstance(content, str):
        raise _ModelFault(f"the reply's message content is {type(content).__name__}, not a "
                          "JSON string", "")
    return content


# ---- configuration and preflight ---------------------------------------------------------------


def api_key(cfg: VlmDevice) -> str | None:
    """The key from the environment variable `cfg.api_key_env` names (None if none is named)."""
    if cfg.api_key_env is None:
        return None
    key = os.environ.get(cfg.api_key_env)
    if not key:
        raise ValueError(f"devices.vlm.api_key_env: the environment variable "
                         f"{cfg.api_key_env} is not set")
    return key


def probe(name: str, cfg: VlmDevice, *,
          transport: httpx.BaseTransport | None = None) -> DeviceReport:
    """Preflight: GET {base_url}/models, and report whether `cfg.model` is served. Never raises."""
    if cfg.backend == "sim":
        return DeviceReport(name, "sim", "sim", True, "simulated",
                            detail="the embedded grounder and the simulated region matcher")
    base = str(cfg.base_url).rstrip("/")
    url = f"{base}/models"

    def report(ok: bool, state: str, detail: str = "", version: str | None = None,
               extra: dict[str, str] | None = None) -> DeviceReport:
        return DeviceReport(name, cfg.backend, base, ok, state, version, detail, extra or {})

    try:
        key = api_key(cfg)
    except ValueError as exc:
        return report(False, "misconfigured", str(exc))
    headers = {"Authorization": f"Bearer {key}"} if key else {}
    timeout = httpx.Timeout(min(cfg.timeout_s, 5.0))
    try:
        with httpx.Client(transport=transport, timeout=timeout, headers=headers) as client:
            try:
                response = client.get(url)
            except httpx.TransportError as exc:
                return report(False, "unreachable",
                              f"cannot reach {url}: {type(exc).__name__}: {exc}")
            if not response.is_success:
                return report(False, f"error {response.status_code}",
                              f"{url} answered HTTP {response.status_code}: "
                              f"{_error_message(response)}")
            try:
                entries = response.json()["data"]
                served = {str(m["id"]): m for m in entries}
            except (ValueError, KeyError, TypeError) as exc:
                return report(False, "malformed", f"{url} did not answer an OpenAI model list "
                                                  f"({type(exc).__name__}: {exc})")
            version = _server_version(client, base)
    except Exception as exc:  # a probe reports, it never raises (bad URL, TLS setup, ...)
        return report(False, "unreachable", f"cannot reach {url}: {type(exc).__name__}: {exc}")
    if cfg.model not in served:
        listing = ", ".join(sorted(served)) or "none"
        return report(False, "model not served",
                      f"model {cfg.model!r} is not served at {base} (served: {listing})", version)
    owner = served[cfg.model].get("owned_by")
    extra = {"owned_by": str(owner)} if owner else {}
    return report(True, "ready", f"model {cfg.model!r} is served", version, extra)


def _server_version(client: httpx.Client, base: str) -> str | None:
    """The server's version where it publishes one: vLLM's /version, Ollama's /api/version."""
    root = base.removesuffix("/v1")
    for path in ("/version", "/api/version"):
        try:
            response = client.get(f"{root}{path}")
            version = response.json().get("version") if response.is_success else None
        except (httpx.HTTPError, ValueError, AttributeError):
            continue
        if isinstance(version, str) and version:
            return version
    return None
