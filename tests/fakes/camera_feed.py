"""A software RealSense camera in one process whose picture is decided in another.

The robot worker runs as its own OS process and captures LOOK images through the real
librealsense pipeline (app/cell/realsense.py). What its camera "sees" is decided by the test
process, which holds the simulated world: there a `CameraFeedServer` answers, on loopback, with
whatever its `source()` returns at that moment (the world rendered for the arm's current pose,
as a small JSON document). In the worker process a `FedD435i` (a `SoftwareD435i`) asks the
server for the current payload at the stream's frame rate, writes it into a colour frame's
pixels (`sim_frames.encode_observation`) and injects that frame, with a flat depth plane, into
librealsense; its `rs.device` is handed to the worker in place of a USB camera.

The feed protocol, over one TCP connection kept open for any number of requests:

    client -> server   b"?"                     one byte: "what is in view now?"
    server -> client   length (u32, big-endian), then `length` bytes of payload

Any other request byte, a payload over MAX_PAYLOAD, or a `source()` that raises closes the
connection; the client reconnects. A feed that cannot be reached (not started yet, stopped,
broken) leaves the camera without frames while `FedD435i` keeps retrying, so the adapter's
capture times out exactly as with an unplugged camera, and recovers once the feed is back.
"""

from __future__ import annotations

import contextlib
import logging
import math
import socket
import struct
import threading
from collections.abc import Callable

import numpy as np

from app.cell.config import CameraDevice
from tests.fakes.realsense import SoftwareD435i, StreamModel
from tests.fakes.sim_frames import encode_observation

logger = logging.getLogger(__name__)

REQUEST = b"?"
HEADER = struct.Struct(">I")
MAX_PAYLOAD = 16 * 1024 * 1024
HFOV_DEG = 69.0            # the D435i colour imager's horizontal field of view
DEFAULT_SERIAL = "SW-FED-D435I"


class CameraFeedServer:
    """Answers each feed request on 127.0.0.1 with the bytes `source()` returns now."""

    def __init__(self, source: Callable[[], bytes], *, port: int = 0) -> None:
        """`port` 0 picks a free one; a fixed port lets a stopped feed come back where it was."""
        self.source = source
        self.requests = 0
        self._port = port
        self._lock = threading.Lock()
        self._listener: socket.socket | None = None
        self._connections: set[socket.socket] = set()
        self._alive = threading.Event()

    @property
    def endpoint(self) -> str:
        """Where the feed listens, "127.0.0.1:port", as `FedD435i` and --feed take it."""
        if self._listener is None:
            raise RuntimeError("the feed server is not started")
        return f"127.0.0.1:{self._listener.getsockname()[1]}"

    def start(self) -> CameraFeedServer:
        """Listen, and serve every connection from its own daemon thread."""
        listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        listener.bind(("127.0.0.1", self._port))
        listener.listen(16)
        self._listener = listener
        self._alive.set()
        threading.Thread(target=self._accept, args=(listener,), daemon=True,
                         name="camera-feed-accept").start()
        return self

    def stop(self) -> None:
        """Stop listening and drop every open connection (its clients see the feed vanish)."""
        self._alive.clear()
        with self._lock:
            connections, self._connections = self._connections, set()
        if self._listener is not None:
            _close(self._listener)
        for conn in connections:
            _close(conn)

    def __enter__(self) -> CameraFeedServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def _accept(self, listener: socket.socket) -> None:
        while self._alive.is_set():
            try:
                conn, _ = listener.accept()
            except OSError:      # the listener was closed by stop()
                return
            with self._lock:
                if not self._alive.is_set():
                    _close(conn)
                    return
                self._connections.add(conn)
            threading.Thread(target=self._serve, args=(conn,), daemon=True,
                             name="camera-feed-conn").start()

    def _serve(self, conn: socket.socket) -> None:
        try:
            while conn.recv(1) == REQUEST:
                payload = bytes(self.source())
                if len(payload) > MAX_PAYLOAD:
                    raise ValueError(f"a feed payload is at most {MAX_PAYLOAD} bytes, not "
                                     f"{len(payload)}")
                with self._lock:
                    self.requests += 1
                conn.sendall(HEADER.pack(len(payload)) + payload)
        except Exception:
            # the protocol's answer to a failing source is a closed connection; say why here
            if self._alive.is_set():
                logger.warning("camera feed: connection dropped", exc_info=True)
        finally:
            with self._lock:
                self._connections.discard(conn)
            _close(conn)


def _close(sock: socket.socket) -> None:
    """Shut a socket down (waking a thread blocked on it) and close it."""
    with contextlib.suppress(OSError):
        sock.shutdown(socket.SHUT_RDWR)
    sock.close()


def _recv_exactly(conn: socket.socket, n: int) -> bytes:
    """n bytes from the connection; ConnectionError if it closes first."""
    chunks, missing = [], n
    while missing:
        chunk = conn.recv(min(missing, 1 << 20))
        if not chunk:
            raise ConnectionError("the camera feed closed the connection")
        chunks.append(chunk)
        missing -= len(chunk)
    return b"".join(chunks)


def stream_model(cfg: CameraDevice) -> StreamModel:
    """The configured colour mode with a D435i's pinhole (69° horizontal field, square pixels,
    centred principal point); depth uses the same model, so alignment maps pixel to pixel."""
    f = cfg.width / (2 * math.tan(math.radians(HFOV_DEG / 2)))
    return StreamModel(cfg.width, cfg.height, fx=f, fy=f, ppx=(cfg.width - 1) / 2,
                       ppy=(cfg.height - 1) / 2)


def parse_endpoint(endpoint: str) -> tuple[str, int]:
    """(host, port) of a "host:port" endpoint; ValueError naming it otherwise."""
    host, sep, port = endpoint.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"{endpoint!r} is not a camera feed endpoint (host:port)")
    return host, int(port)


class FedD435i(SoftwareD435i):
    """A software D435i streaming, at its frame rate, the payload a `CameraFeedServer` serves.

    Colour frames carry the payload (`encode_observation`); depth is a fronto-parallel plane
    `depth_mm` away. The device's serial is the config's `serial` (so the adapter selects it),
    or DEFAULT_SERIAL when the config names none.
    """

    def __init__(self, endpoint: str, cfg: CameraDevice, *, name: str = "camera",
                 depth_mm: float = 400.0, depth_units_m: float = 0.001,
                 retry_s: float = 0.2) -> None:
        """Build the device (streaming starts with `start()`); ValueError on a bad endpoint."""
        model = stream_model(cfg)
        super().__init__(color=model, depth=model, fps=cfg.fps, depth_units_m=depth_units_m,
                         serial=cfg.serial or DEFAULT_SERIAL)
        self.name, self.address, self.retry_s = name, parse_endpoint(endpoint), retry_s
        self.frames_fed = 0
        counts = round(depth_mm / (depth_units_m * 1000.0))
        self._depth = np.full((model.height, model.width), counts, dtype=np.uint16)
        self._last: tuple[bytes, np.ndarray] | None = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True, name=f"feed-{name}")

    def start(self) -> FedD435i:
        """Start asking the feed and injecting frames from a daemon thread."""
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop feeding (idempotent); the device stays valid but gets no more frames."""
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join()

    def _run(self) -> None:
        period, conn, failing = 1.0 / self.fps, None, False
        try:
            while not self._stop.is_set():
                try:
                    if conn is None:
                        conn = socket.create_connection(self.address, timeout=1.0)
                    conn.sendall(REQUEST)
                    (length,) = HEADER.unpack(_recv_exactly(conn, HEADER.size))
                    if length > MAX_PAYLOAD:
                        raise ConnectionError(f"the feed announced {length} bytes")
                    self._inject_payload(_recv_exactly(conn, length))
                except (OSError, ValueError) as exc:
                    if not failing:
                        logger.warning("%s: camera feed %s:%d unavailable (%s); retrying every "
                                       "%g s", self.name, *self.address, exc, self.retry_s)
                    failing = True
                    if conn is not None:
                        _close(conn)
                        conn = None
                    self._stop.wait(self.retry_s)
                    continue
                if failing:
                    logger.info("%s: camera feed %s:%d is back", self.name, *self.address)
                failing = False
                self._stop.wait(period)
        finally:
            if conn is not None:
                _close(conn)

    def _inject_payload(self, payload: bytes) -> None:
        """Feed the next frame pair carrying `payload` (re-encoded only when it changed)."""
        if self._last is None or self._last[0] != payload:
            frame = encode_observation(payload, self.color_model.width, self.color_model.height)
            self._last = (payload, frame)
        self.frames_fed += 1
        self.feed(self.frames_fed, self._last[1], self._depth)
