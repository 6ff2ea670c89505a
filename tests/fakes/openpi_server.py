"""A scripted π0.5 policy server on loopback, speaking openpi's websocket protocol.

It behaves as openpi's `serving/websocket_policy_server.py`: the metadata (msgpack) on connect,
then per binary frame unpack -> policy -> pack -> send; any exception inside (a malformed
observation, an injected failure) goes back as its traceback in a text frame, and the server
closes with 1011 "Internal server error. Traceback included in previous frame.". Its
msgpack-numpy codec is written out here from openpi's `msgpack_numpy.py` rather than imported
from app.cell.openpi, so the client is tested against an independent implementation.

The scripted policy validates every observation (keys, dtypes, shapes, the prompt) and answers
request n of a prompt with the deterministic (horizon, action_dim) float32 chunk
`1000 n + 10 i + j` (row i, column j), and `"done": true` on request `done_after[prompt]`
(then the count restarts). A policy given `respond(prompt, n, obs) -> (actions, done)` computes
each answer itself instead (tests/fakes/sim_models.py answers from the simulated world): its
exception is the request's error frame, and its run of the prompt ends (the count restarts)
when it says done or raises. Error injection: `fail_on` (1-based request numbers over the
server's life raise), `delay_s` (before each reply), `metadata` (declare something else than
it takes), `close_connections()` (drop clients as a restarting server would). With `api_key`
set, the handshake wants `Authorization: Api-Key <key>` (401 otherwise), as a proxy in front of
an openpi server would; `GET /healthz` answers 200 as openpi's server does.
"""

from __future__ import annotations

import functools
import threading
import time
import traceback
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from http import HTTPStatus
from typing import Any

import msgpack
import numpy as np
from websockets.exceptions import ConnectionClosed
from websockets.frames import CloseCode
from websockets.http11 import Request as HttpRequest
from websockets.http11 import Response
from websockets.sync.server import Server, ServerConnection, serve

from app.processes import free_port


def _pack_array(obj: Any) -> Any:
    if isinstance(obj, np.ndarray | np.generic) and obj.dtype.kind in ("V", "O", "c"):
        raise ValueError(f"Unsupported dtype: {obj.dtype}")
    if isinstance(obj, np.ndarray):
        return {b"__ndarray__": True, b"data": obj.tobytes(), b"dtype": obj.dtype.str,
                b"shape": obj.shape}
    if isinstance(obj, np.generic):
        return {b"__npgeneric__": True, b"data": obj.item(), b"dtype": obj.dtype.str}
    return obj


def _unpack_array(obj: dict[Any, Any]) -> Any:
    if b"__ndarray__" in obj:
        return np.ndarray(buffer=obj[b"data"], dtype=np.dtype(obj[b"dtype"]),
                          shape=obj[b"shape"])
    if b"__npgeneric__" in obj:
        return np.dtype(obj[b"dtype"]).type(obj[b"data"])
    return obj


Packer = functools.partial(msgpack.Packer, default=_pack_array)
unpackb = functools.partial(msgpack.unpackb, object_hook=_unpack_array)


def expected_chunk(n: int, horizon: int, action_dim: int) -> np.ndarray:
    """The chunk the scripted policy answers to the n-th request of a prompt."""
    i, j = np.meshgrid(np.arange(horizon), np.arange(action_dim), indexing="ij")
    return (1000.0 * n + 10.0 * i + j).astype(np.float32)


@dataclass(frozen=True)
class Request:
    """One observation the server received."""

    number: int            # over the server's life, from 1
    prompt: str
    per_prompt: int        # the n of this prompt's current run
    connection: int        # which connection, from 1
    keys: tuple[str, ...]


# (prompt, n of this prompt's run from 1, the validated observation) -> (actions, done)
Responder = Callable[[str, int, dict[str, Any]], tuple[np.ndarray, bool]]


@dataclass
class ScriptedPolicy:
    """What the fake policy takes, answers and declares."""

    image_keys: tuple[str, ...] = ("observation/image", "observation/wrist_image")
    state_key: str = "observation/state"
    state_dim: int = 8
    prompt_key: str = "prompt"
    image_size: tuple[int, int] = (224, 224)
    action_dim: int = 7
    horizon: int = 4
    skills: tuple[str, ...] | None = None
    done_after: dict[str, int] = field(default_factory=dict)   # prompt -> requests until done
    fail_on: set[int] = field(default_factory=set)
    delay_s: float = 0.0
    metadata: dict[str, Any] | None = None   # declared instead of the truthful metadata
    respond: Responder | None = None          # computes every answer instead of the script

    def truthful_metadata(self) -> dict[str, Any]:
        """The metadata that describes what this policy really takes and produces."""
        meta: dict[str, Any] = {
            "policy": "pi05_scripted", "version": "0.5.1-test",
            "observation_keys": [*self.image_keys, self.state_key, self.prompt_key],
            "image_size": list(self.image_size), "action_dim": self.action_dim,
            "state_dim": self.state_dim, "action_horizon": self.horizon}
        if self.skills is not None:
            meta["skills"] = list(self.skills)
        return meta

    def validate(self, obs: Any) -> str:
        """Raise (as a real policy's input transforms would) unless `obs` is well formed;
        return the prompt."""
        if not isinstance(obs, dict):
            raise TypeError(f"observation must be a dict, got {type(obs).__name__}")
        wanted = {*self.image_keys, self.state_key, self.prompt_key}
        missing, extra = sorted(wanted - set(obs)), sorted(set(obs) - wanted)
        if missing or extra:
            raise KeyError(f"observation keys: missing {missing}, unexpected {extra}")
        for key in self.image_keys:
            image = obs[key]
            if not isinstance(image, np.ndarray) or image.dtype != np.uint8 \
                    or image.shape != (*self.image_size, 3):
                raise ValueError(f"{key}: expected uint8 {(*self.image_size, 3)}, got "
                                 f"{getattr(image, 'dtype', type(image))} "
                                 f"{getattr(image, 'shape', '')}")
        state = obs[self.state_key]
        if not isinstance(state, np.ndarray) or state.dtype != np.float32 \
                or state.shape != (self.state_dim,):
            raise ValueError(f"{self.state_key}: expected float32 ({self.state_dim},), got "
                             f"{getattr(state, 'dtype', type(state))} "
                             f"{getattr(state, 'shape', '')}")
        prompt = obs[self.prompt_key]
        if not isinstance(prompt, str):
            raise TypeError(f"{self.prompt_key}: expected str, got {type(prompt).__name__}")
        return prompt


class OpenPiServer:
    """The websocket server in a thread; `requests` records every observation received."""

    def __init__(self, policy: ScriptedPolicy, api_key: str | None = None) -> None:
        self.policy, self.api_key = policy, api_key
        self.port = free_port()
        self.requests: list[Request] = []
        self.connections = 0
        self._runs: dict[str, int] = {}
        self._lock = threading.Lock()
        self._server: Server | None = None
        self._thread: threading.Thread | None = None

    @property
    def url(self) -> str:
        """ws://127.0.0.1:<port>"""
        return f"ws://127.0.0.1:{self.port}"

    def start(self) -> None:
        """Listen and serve in a daemon thread."""
        self._server = serve(self._handle, "127.0.0.1", self.port, compression=None,
                             max_size=None, process_request=self._process_request)
        self._thread = threading.Thread(target=self._server.serve_forever, daemon=True,
                                        name=f"openpi-fake-{self.port}")
        self._thread.start()

    def stop(self) -> None:
        """Close every connection and the listening socket."""
        if self._server is not None:
            self._server.shutdown()
        if self._thread is not None:
            self._thread.join(timeout=10)

    def close_connections(self) -> None:
        """Close every open connection normally (the server keeps listening)."""
        if self._server is not None:
            for connection in self._server.connections:
                connection.close()

    def _process_request(self, ws: ServerConnection, request: HttpRequest) -> Response | None:
        if request.path == "/healthz":
            return ws.respond(HTTPStatus.OK, "OK\n")
        if self.api_key is not None and \
                request.headers.get("Authorization") != f"Api-Key {self.api_key}":
            return ws.respond(HTTPStatus.UNAUTHORIZED, "a valid API key is required\n")
        return None

    def _handle(self, ws: ServerConnection) -> None:
        with self._lock:
            self.connections += 1
            connection = self.connections
        packer = Packer()
        meta = self.policy.metadata if self.policy.metadata is not None \
            else self.policy.truthful_metadata()
        ws.send(packer.pack(meta))
        while True:
            try:
                started = time.monotonic()
                frame = ws.recv()
                result = self._infer(frame, connection)
                result["policy_timing"] = {"infer_ms": (time.monotonic() - started) * 1000}
                if self.policy.delay_s:
                    time.sleep(self.policy.delay_s)
                ws.send(packer.pack(result))
            except ConnectionClosed:
                return
            except Exception:
                try:
                    ws.send(traceback.format_exc())
                    ws.close(code=CloseCode.INTERNAL_ERROR,
                             reason="Internal server error. Traceback included in previous "
                                    "frame.")
                except ConnectionClosed:
                    pass   # the client left first
                return

    def _infer(self, frame: bytes | str, connection: int) -> dict[str, Any]:
        if isinstance(frame, str):
            raise TypeError("expected a binary msgpack frame, got text")
        obs = unpackb(frame)
        with self._lock:
            number = len(self.requests) + 1
            self.requests.append(Request(number, str(obs.get(self.policy.prompt_key, ""))
                                         if isinstance(obs, dict) else "", 0, connection,
                                         tuple(obs) if isinstance(obs, dict) else ()))
        if number in self.policy.fail_on:
            raise RuntimeError(f"injected policy failure on request {number}")
        prompt = self.policy.validate(obs)
        with self._lock:
            n = self._runs.get(prompt, 0) + 1
            self.requests[number - 1] = Request(number, prompt, n, connection, tuple(obs))
            # Under the lock: a responder's world changes are serialized like the counts.
            try:
                if self.policy.respond is not None:
                    actions, done = self.policy.respond(prompt, n, obs)
                else:
                    actions = expected_chunk(n, self.policy.horizon, self.policy.action_dim)
                    done = self.policy.done_after.get(prompt) == n
            except Exception:
                self._runs[prompt] = 0
                raise
            self._runs[prompt] = 0 if done else n
        return {"actions": actions, "done": bool(done)}


@contextmanager
def openpi_server(policy: ScriptedPolicy | None = None, api_key: str | None = None,
                  **overrides: Any) -> Iterator[OpenPiServer]:
    """A started server for the block; `overrides` set ScriptedPolicy fields."""
    server = OpenPiServer(policy or ScriptedPolicy(**overrides), api_key)
    server.start()
    try:
        yield server
    finally:
        server.stop()

