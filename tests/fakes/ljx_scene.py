"""The scene server behind the fake LJ-X8000 library: profile heights rendered in Python.

With ``FAKE_LJX_SCENE=host:port`` (``serve_fake_ljx(..., scene=server.endpoint)``) the fake
library (tests/fakes/ljx8_fake.c) takes every profile's height words from an
:class:`LjxSceneServer`, which asks its :class:`LjxScene` for them: in the acceptance test, the
simulated part under the head at the instant each profile was triggered.

Protocol, one TCP connection per device, requests answered in order. A request (little-endian,
unpadded) is

=================  ===========================================================================
4 B                ``b"LJXS"``
uint32 K, P        profiles in this group, points per profile
int32 X start      X of point 0, 0.01 µm (the profile info's ``lXStart``)
int32 X pitch      0.01 µm (``lXPitch``)
int32 Z centre     the Z window centre the controller holds, 0.01 µm of device Z
int32 Z range      the window's range as a length, 0.01 µm (850000 for 8.5 mm)
K float64          each profile's trigger time, CLOCK_MONOTONIC s (Python's ``time.monotonic``)
=================  ===========================================================================

and its answer is K int32 encoder counts (what the controller's encoder input had counted at
each trigger: the profile header's ``lEncoderCount``), then K * P int32 words, profile-major:
heights in 0.01 µm of device Z, or the controller's special values 0x80000000 alarm,
0x80000001 invalid, 0x80000002 dead zone, 0x80000003 not processed. The trigger times are the
controller's sampling instants (the fake delivers a high-speed group at its last trigger, see
the C file); the profiler worker dates rows from trigger counts and the encoder edge, never from
when a group arrives. The high-speed thread asks one group period ahead of a group's last
trigger (two for the first group), so a scene answering from a motion model is asked about
instants a few ms in the future: right for a commanded trajectory, wrong only for a motion
commanded within that lead. A scene that raises, or answers the wrong shape or dtype, is logged
and its connection closed; the fake then reports a lost link (notification 0x1, or 0x1003 from
GetBatchProfile), as it does when the server is unreachable or stops.
"""

from __future__ import annotations

import logging
import socket
import struct
import threading
from collections.abc import Callable
from types import TracebackType
from typing import Protocol

import numpy as np

from app.domain.metrology.ljx import UNIT_MM

log = logging.getLogger(__name__)

MAGIC = b"LJXS"
INVALID = -0x7FFFFFFF              # 0x80000001 as int32: the controller found no peak
_HEADER = struct.Struct("<4sIIiiii")
_HEIGHTS = (-0x7FFFFFFC, 0x7FFFFFFF)   # the int32 words that are heights, not special values


class LjxScene(Protocol):
    """What the head sees, and what the encoder input counts, at given trigger instants."""

    def encoder_counts(self, times_s: np.ndarray) -> np.ndarray:
        """``(K,)`` int32: the encoder input's count at each trigger time ``(K,)``."""
        ...

    def profiles(self, times_s: np.ndarray, x_mm: np.ndarray, z_center_mm: float,
                 z_range_mm: float) -> np.ndarray:
        """``(K, P)`` int32 raw words for trigger times ``(K,)`` (monotonic s) at profile X
        ``(P,)`` (mm) with the Z window held (device Z, mm)."""
        ...


def raw_words(w_mm: np.ndarray, returns: np.ndarray, z_offset_mm: float) -> np.ndarray:
    """Raw words ``(K, P)`` int32 of region-frame heights ``w_mm`` ``(K, P)`` (mm): each
    ``round((w - z_offset_mm) / 1e-5)``, or invalid (0x80000001) where ``returns`` ``(K, P)``
    is False; the inverse of ``ljx_height_map``'s ``w = z_offset_mm + raw 1e-5``, exact to
    0.01 µm. ValueError if shapes differ or a returned height is not a finite int32 height."""
    w = np.asarray(w_mm, dtype=np.float64)
    seen = np.asarray(returns, dtype=bool)
    if w.shape != seen.shape:
        raise ValueError(f"heights {w.shape} and returns {seen.shape} differ in shape")
    raw = np.rint((np.where(seen, w, z_offset_mm) - z_offset_mm) / UNIT_MM)
    if not np.all(np.isfinite(raw) & (raw >= _HEIGHTS[0]) & (raw <= _HEIGHTS[1])):
        raise ValueError("a returned height is not finite or leaves the int32 height range")
    return np.where(seen, raw, INVALID).astype(np.int32)


class LjxSceneServer:
    """A scene served on 127.0.0.1 (free port) from daemon threads, one per connection."""

    def __init__(self, scene: LjxScene) -> None:
        self.scene = scene
        self.port = 0
        self._requests = 0
        self._lock = threading.Lock()
        self._listener: socket.socket | None = None
        self._clients: list[socket.socket] = []
        self._threads: list[threading.Thread] = []

    @property
    def endpoint(self) -> str:
        """``127.0.0.1:port``, the value of FAKE_LJX_SCENE."""
        return f"127.0.0.1:{self.port}"

    @property
    def requests(self) -> int:
        """Requests received so far, over all connections."""
        with self._lock:
            return self._requests

    def start(self) -> LjxSceneServer:
        """Bind and listen; serve until :meth:`stop`."""
        listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        listener.bind(("127.0.0.1", 0))
        listener.listen(8)
        self._listener, self.port = listener, listener.getsockname()[1]
        self._spawn(self._accept, listener)
        return self

    def stop(self) -> None:
        """Stop listening and drop every connection (the fake sees a lost link)."""
        with self._lock:
            listener, self._listener = self._listener, None
            clients, self._clients = self._clients, []
        for s in ([listener] if listener else []) + clients:
            _close(s)
        for t in self._threads:
            t.join(timeout=5.0)

    def __enter__(self) -> LjxSceneServer:
        return self.start()

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.stop()

    def _spawn(self, target: Callable[[socket.socket], None], conn: socket.socket) -> None:
        t = threading.Thread(target=target, args=(conn,), daemon=True,
                             name=f"ljx-scene-{self.port}")
        self._threads.append(t)
        t.start()

    def _accept(self, listener: socket.socket) -> None:
        while True:
            try:
                conn, _ = listener.accept()
            except OSError:               # stop() closed the listener
                return
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            with self._lock:
                if self._listener is None:
                    _close(conn)
                    return
                self._clients.append(conn)
            self._spawn(self._serve, conn)

    def _serve(self, conn: socket.socket) -> None:
        try:
            while (header := _recv_exact(conn, _HEADER.size)) is not None:
                magic, k, p, x_start, x_pitch, z_center, z_range = _HEADER.unpack(header)
                if magic != MAGIC:
                    raise ValueError(f"not a scene request: magic {magic!r}")
                times = _recv_exact(conn, 8 * k)
                if times is None:
                    return
                with self._lock:
                    self._requests += 1
                x_mm = (x_start + x_pitch * np.arange(p, dtype=np.float64)) * UNIT_MM
                at = np.frombuffer(times, dtype="<f8").copy()
                words = np.asarray(self.scene.profiles(at, x_mm, z_center * UNIT_MM,
                                                       z_range * UNIT_MM))
                counts = np.asarray(self.scene.encoder_counts(at))
                if words.shape != (k, p) or words.dtype != np.int32:
                    raise ValueError(f"the scene answered {words.dtype} {words.shape}, "
                                     f"not int32 ({k}, {p})")
                if counts.shape != (k,) or counts.dtype != np.int32:
                    raise ValueError(f"the scene's encoder counts are {counts.dtype} "
                                     f"{counts.shape}, not int32 ({k},)")
                conn.sendall(counts.astype("<i4").tobytes() + words.astype("<i4").tobytes())
        except OSError:                   # the fake closed the link, or stop() dropped it
            pass
        except Exception:
            log.exception("LJ-X scene server %s: closing the connection", self.endpoint)
        finally:
            with self._lock:
                if conn in self._clients:
                    self._clients.remove(conn)
            _close(conn)


def _recv_exact(conn: socket.socket, n: int) -> bytes | None:
    """Exactly `n` bytes, or None if the peer closed first."""
    chunks, got = [], 0
    while got < n:
        chunk = conn.recv(min(n - got, 1 << 20))
        if not chunk:
            return None
        chunks.append(chunk)
        got += len(chunk)
    return b"".join(chunks)


def _close(s: socket.socket) -> None:
    try:
        s.shutdown(socket.SHUT_RDWR)
    except OSError:
        pass
    s.close()
