"""The VLA policy (π0.5) over openpi's websocket protocol, spoken with `websockets` + `msgpack`.

`openpi-client` pins numpy<2, so this module reproduces its wire format rather than importing
it: on connect the server sends one binary frame, its msgpack-packed metadata; each request is
a binary frame holding the observation dict (numpy arrays in openpi's msgpack-numpy form: uint8
HWC images, the state vector, the prompt), answered by a binary frame holding the result dict
(`"actions"`: an (H, action_dim) chunk, `"policy_timing"`, ...). An exception inside the server
arrives as a text frame carrying its traceback, and the server then closes with 1011.

Our policy servers declare in their metadata what they expect, checked against the cell config
on every (re)connect (`check_metadata`)::

    {"policy": name, "version": str, "observation_keys": [...], "image_size": [h, w],
     "action_dim": n, "action_horizon": H (optional), "skills": [...] (optional)}

and mark a skill's last chunk with `"done": true`. A skill that never hears it returns
"time_limit" when its time runs out (`run_skill`, app/cell/skills.py). No outcome is trusted:
the robot handler reports anything but "done" as a failed reorientation, and the episode
re-verifies with LOOK either way (DESIGN.md §3).

Exceptions::

    DeviceFault (app.cell.devices)
    ├── DeviceUnreachable    no connection, handshake or metadata within connect_timeout_s
    ├── MetadataMismatch     the server's metadata disagrees with the cell config
    └── PolicyServerError    the server's error frame (traceback kept), a lost connection,
        │                    or a reply that is not a result dict
        └── PolicyTimeout    no reply in time (the connection is dropped: a late reply
                             must not answer the next request)
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping
from contextlib import ExitStack
from typing import Any

import msgpack
import numpy as np
from websockets.exceptions import ConnectionClosed, InvalidHandshake, InvalidStatus, InvalidURI
from websockets.protocol import State
from websockets.sync.client import ClientConnection, connect

from app.cell.config import VlaDevice
from app.cell.devices import DeviceFault, DeviceReport, DeviceUnreachable

BACKEND = "openpi"
INTERNAL_ERROR = 1011   # the close code openpi's server sends after its traceback frame

# ---- openpi's msgpack-numpy form ----------------------------------------------------------------

_REFUSED_KINDS = ("V", "O", "c")   # void, object, complex: openpi refuses them, and so do we


def _pack_array(obj: Any) -> Any:
    if isinstance(obj, np.ndarray | np.generic) and obj.dtype.kind in _REFUSED_KINDS:
        raise ValueError(f"unsupported dtype: {obj.dtype}")
    if isinstance(obj, np.ndarray):
        return {b"__ndarray__": True, b"data": obj.tobytes(), b"dtype": obj.dtype.str,
                b"shape": obj.shape}
    if isinstance(obj, np.generic):
        return {b"__npgeneric__": True, b"data": obj.item(), b"dtype": obj.dtype.str}
    return obj


def _unpack_array(obj: dict[Any, Any]) -> Any:
    if b"__ndarray__" in obj:
        dtype = np.dtype(obj[b"dtype"])
        if dtype.kind in _REFUSED_KINDS:
            raise ValueError(f"unsupported dtype: {dtype}")
        return np.ndarray(buffer=obj[b"data"], dtype=dtype, shape=obj[b"shape"])
    if b"__npgeneric__" in obj:
        return np.dtype(obj[b"dtype"]).type(obj[b"data"])
    return obj


def pack(obj: Any) -> bytes:
    """msgpack bytes of `obj`, numpy arrays and scalars in openpi's msgpack-numpy form."""
    return msgpack.packb(obj, default=_pack_array)  # type: ignore[no-any-return]


def unpack(data: bytes) -> Any:
    """The inverse of `pack` (arrays come back read-only, viewing the message's buffer)."""
    return msgpack.unpackb(data, object_hook=_unpack_array)


# ---- faults -------------------------------------------------------------------------------------


class MetadataMismatch(DeviceFault):
    """The policy server's metadata disagrees with the cell config; `problems` names each item."""

    def __init__(self, device: str, problems: list[str], metadata: Mapping[str, Any]) -> None:
        self.problems, self.metadata = problems, dict(metadata)
        super().__init__(device, "the policy server's metadata does not match the cell config: "
                         + "; ".join(problems))


class PolicyServerError(DeviceFault):
    """The server failed a request; `traceback` is the server's own, when it sent one."""

    def __init__(self, device: str, message: str, code: int | str | None = None,
                 traceback: str = "") -> None:
        self.traceback = traceback
        super().__init__(device, message, code)


class PolicyTimeout(PolicyServerError):
    """No reply within the request's timeout."""


def check_metadata(cfg: VlaDevice, metadata: Mapping[str, Any], device: str = "vla") -> None:
    """Raise MetadataMismatch naming every item the server does not declare or declares otherwise
    than the cell config: observation keys, image size (h, w), action dimension, skills."""
    problems: list[str] = []
    ours = {*cfg.image_keys, cfg.state_key, cfg.prompt_key}
    keys = metadata.get("observation_keys")
    if keys is None:
        problems.append("observation_keys: not declared by the server")
    elif not isinstance(keys, list | tuple) or not all(isinstance(k, str) for k in keys):
        problems.append(f"observation_keys: {keys!r} is not a list of key names")
    else:
        problems += [f"observation key {k!r}: the cell config sends it, the server does not "
                     "take it" for k in sorted(ours - set(keys))]
        problems += [f"observation key {k!r}: the server expects it, the cell config does not "
                     "send it" for k in sorted(set(keys) - ours)]
    size = metadata.get("image_size")
    if size is None:
        problems.append("image_size: not declared by the server")
    elif not isinstance(size, list | tuple) or list(size) != list(cfg.image_size):
        problems.append(f"image_size: the server expects {_show(size)}, the cell config sends "
                        f"{list(cfg.image_size)}")
    dim = metadata.get("action_dim")
    if dim is None:
        problems.append("action_dim: not declared by the server")
    elif isinstance(dim, bool) or dim != cfg.action_dim:
        problems.append(f"action_dim: the server produces {_show(dim)}, the cell config expects "
                        f"{cfg.action_dim}")
    if cfg.state_dim is not None:
        state = metadata.get("state_dim")
        if state is None:
            problems.append("state_dim: not declared by the server")
        elif isinstance(state, bool) or state != cfg.state_dim:
            problems.append(f"state_dim: the server expects {_show(state)}, the cell config "
                            f"sends {cfg.state_dim}")
    skills = metadata.get("skills")
    if skills is not None:
        problems += [f"skill {s!r} (skill_time_limits_s): the server does not declare it"
                     for s in sorted(cfg.skill_time_limits_s) if s not in skills]
    if problems:
        raise MetadataMismatch(device, problems, metadata)


def _show(value: Any) -> str:
    return str(list(value)) if isinstance(value, list | tuple) else repr(value)


# ---- the client ---------------------------------------------------------------------------------


class OpenPiClient:
    """One connection to an openpi policy server, reopened (and its metadata re-checked) after
    the server closed it. Not thread-safe: one robot worker drives one client."""

    def __init__(self, cfg: VlaDevice, *, name: str = "vla", api_key: str | None = None,
                 request_timeout_s: float | None = None) -> None:
        self.cfg, self.name = cfg, name
        # The first inference of a JAX policy compiles it, hence a generous request timeout.
        self.request_timeout_s = (cfg.request_timeout_s if request_timeout_s is None
                                  else request_timeout_s)
        if api_key is None and cfg.api_key_env:
            api_key = os.environ.get(cfg.api_key_env) or None
        self._api_key = api_key
        self._stack = ExitStack()
        self._ws: ClientConnection | None = None
        self.metadata: dict[str, Any] = {}
        self.connections = 0

    def __enter__(self) -> OpenPiClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def connect(self) -> dict[str, Any]:
        """Open the connection unless it is open; read and check the server's metadata."""
        if self._ws is not None and self._ws.state is State.OPEN:
            return self.metadata
        self.close()
        url, timeout = self.cfg.url, self.cfg.connect_timeout_s
        headers = {"Authorization": f"Api-Key {self._api_key}"} if self._api_key else None
        deadline = time.monotonic() + timeout
        stack = ExitStack()
        try:
            # proxy=None: the policy server is on the cell's network, never behind an HTTP proxy
            ws = stack.enter_context(connect(
                url, compression=None, max_size=None, additional_headers=headers,
                open_timeout=timeout, close_timeout=timeout, proxy=None))
        except InvalidStatus as exc:
            raise DeviceFault(self.name, f"{url}: the server refused the websocket handshake "
                              f"(HTTP {exc.response.status_code})",
                              exc.response.status_code) from exc
        except (OSError, InvalidHandshake, InvalidURI) as exc:
            raise DeviceUnreachable(self.name, f"{url}: {_describe(exc)}") from exc
        try:
            frame = ws.recv(timeout=max(deadline - time.monotonic(), 0.001))
        except TimeoutError as exc:
            stack.close()
            raise DeviceUnreachable(self.name, f"{url}: no metadata within {timeout:g} s of "
                                    "connecting") from exc
        except ConnectionClosed as exc:
            stack.close()
            raise DeviceUnreachable(self.name, f"{url}: the server closed the connection before "
                                    f"sending its metadata ({_describe(exc)})") from exc
        try:
            if isinstance(frame, str):
                raise PolicyServerError(self.name, f"{url}: error instead of metadata: "
                                        f"{_last_line(frame)}", traceback=frame)
            metadata = self._decode(frame, "metadata")
            check_metadata(self.cfg, metadata, self.name)
        except DeviceFault:
            stack.close()
            raise
        self._stack, self._ws, self.metadata = stack, ws, metadata
        self.connections += 1
        return metadata

    def infer(self, obs: Mapping[str, Any], timeout_s: float | None = None) -> dict[str, Any]:
        """Send one observation and return the server's result dict (reconnecting first if the
        server had closed the connection; an inference request has no side effects)."""
        data = pack(dict(obs))
        ws = self._open()
        try:
            ws.send(data)
        except ConnectionClosed:
            self.close()
            ws = self._open()
            try:
                ws.send(data)
            except ConnectionClosed as exc:
                self.close()
                raise PolicyServerError(self.name, f"{self.cfg.url}: the connection closed "
                                        f"while sending ({_describe(exc)})") from exc
        timeout = self.request_timeout_s if timeout_s is None else timeout_s
        try:
            frame = ws.recv(timeout=timeout)
        except TimeoutError as exc:
            self.close()
            raise PolicyTimeout(self.name, f"{self.cfg.url}: no reply within {timeout:g} s") \
                from exc
        except ConnectionClosed as exc:
            self.close()
            raise PolicyServerError(self.name, f"{self.cfg.url}: the connection closed before "
                                    f"a reply ({_describe(exc)})") from exc
        if isinstance(frame, str):
            # openpi's server closes right after its traceback frame; the next request reconnects
            self.close()
            raise PolicyServerError(self.name, f"policy server error: {_last_line(frame)}",
                                    INTERNAL_ERROR, traceback=frame)
        return self._decode(frame, "reply")

    def close(self) -> None:
        """Close the connection (idempotent, never raises)."""
        self._ws = None
        stack, self._stack = self._stack, ExitStack()
        try:
            stack.close()
        except (OSError, ConnectionClosed):
            pass   # the peer is already gone: nothing left to close

    def _open(self) -> ClientConnection:
        self.connect()
        if self._ws is None:
            raise PolicyServerError(self.name, f"{self.cfg.url}: not connected")
        return self._ws

    def _decode(self, frame: bytes, what: str) -> dict[str, Any]:
        try:
            value = unpack(frame)
        except (ValueError, TypeError, msgpack.UnpackException) as exc:
            self.close()
            raise PolicyServerError(self.name, f"{self.cfg.url}: the {what} is not openpi "
                                    f"msgpack-numpy ({_describe(exc)})") from exc
        if not isinstance(value, dict):
            self.close()
            raise PolicyServerError(self.name, f"{self.cfg.url}: the {what} is a "
                                    f"{type(value).__name__}, not a map")
        return value


def _describe(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__


def _last_line(traceback: str) -> str:
    lines = [line for line in traceback.strip().splitlines() if line.strip()]
    return lines[-1].strip() if lines else "(empty error frame)"


# ---- preflight ----------------------------------------------------------------------------------


def probe(name: str, cfg: VlaDevice) -> DeviceReport:
    """Connect, read the metadata and check it against the config; never raises."""
    if cfg.backend == "sim":
        return DeviceReport(name, "sim", "-", True, "simulated")
    client = OpenPiClient(cfg, name=name)
    try:
        metadata = client.connect()
    except MetadataMismatch as exc:
        return DeviceReport(name, BACKEND, cfg.url, False, "misconfigured",
                            _version(exc.metadata), "; ".join(exc.problems))
    except DeviceUnreachable as exc:
        return DeviceReport(name, BACKEND, cfg.url, False, "unreachable", detail=str(exc))
    except DeviceFault as exc:
        return DeviceReport(name, BACKEND, cfg.url, False, "error", detail=str(exc))
    except Exception as exc:   # whatever else goes wrong is this device's row, not a crash
        return DeviceReport(name, BACKEND, cfg.url, False, "error",
                            detail=f"{cfg.url}: {_describe(exc)}")
    finally:
        client.close()
    extra = {k: ", ".join(map(str, v)) if isinstance(v, list | tuple) else str(v)
             for k, v in metadata.items() if k in ("policy", "action_horizon", "skills")}
    return DeviceReport(name, BACKEND, cfg.url, True, "ready", _version(metadata),
                        f"image_size {list(cfg.image_size)}, action_dim {cfg.action_dim}",
                        extra)


def _version(metadata: Mapping[str, Any]) -> str | None:
    parts = [str(metadata[k]) for k in ("policy", "version") if metadata.get(k) is not None]
    return " ".join(parts) or None
