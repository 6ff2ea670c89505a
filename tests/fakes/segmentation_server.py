"""A fake text-prompted segmentation service on loopback, speaking our contract
(`app.cell.segmentation`): `POST /v1/segment` answers the masks of synthetic shapes (discs and
rectangles in pixels) for the prompts it knows, sized to the posted PNG, with column-major RLE;
`GET /v1/health` its model and version. Bad requests get RFC 9457 problem details. Faults are
injected per request, in order: an HTTP error with a problem body, a malformed body, a mask
whose RLE size is not the image's, counts that do not sum to h * w, a hang.
"""

from __future__ import annotations

import asyncio
import base64
import binascii
import struct
import threading
import time
from collections import deque
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np
import uvicorn
from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, Response

from app.processes import free_port

MODEL, VERSION = "fake-sam3", "3.0.0-fake"


@dataclass(frozen=True)
class Disc:
    """A filled disc: pixel centres within `r` of (cu, cv) (column, row)."""

    cu: float
    cv: float
    r: float
    score: float = 0.9

    def mask(self, h: int, w: int) -> np.ndarray:
        v, u = np.mgrid[0:h, 0:w]
        return (u - self.cu) ** 2 + (v - self.cv) ** 2 <= self.r ** 2


@dataclass(frozen=True)
class Rect:
    """A filled rectangle of pixel columns u0..u1 and rows v0..v1 (inclusive)."""

    u0: int
    v0: int
    u1: int
    v1: int
    score: float = 0.9

    def mask(self, h: int, w: int) -> np.ndarray:
        m = np.zeros((h, w), bool)
        m[self.v0:self.v1 + 1, self.u0:self.u1 + 1] = True
        return m


Shape = Disc | Rect


@dataclass(frozen=True)
class Fail:
    """Answer this status with a problem-details body."""

    status: int
    detail: str = "the model is loading"


@dataclass(frozen=True)
class Malformed:
    """Answer 200 with this body, as is."""

    body: str = '{"model": "fake-sam3", "masks": [{"prompt": '


@dataclass(frozen=True)
class WrongRleSize:
    """Answer the right masks, but with the RLE size of a different image."""


@dataclass(frozen=True)
class BadCounts:
    """Answer the right masks, but with RLE counts one pixel short of h * w."""


@dataclass(frozen=True)
class Hang:
    """Answer nothing for this long (released early when the server stops)."""

    seconds: float


Fault = Fail | Malformed | WrongRleSize | BadCounts | Hang


def problem(status: int, title: str, detail: str) -> JSONResponse:
    """An RFC 9457 problem-details response."""
    return JSONResponse({"type": "about:blank", "title": title, "status": status,
                         "detail": detail}, status, media_type="application/problem+json")


def coco_rle(mask: np.ndarray) -> dict[str, Any]:
    """COCO uncompressed RLE, written independently of the client's: runs of 0 and 1 (starting
    with 0) over the pixels taken column by column."""
    h, w = mask.shape
    counts, current, run = [], False, 0
    for pixel in mask.T.reshape(-1).tolist():
        if pixel != current:
            counts.append(run)
            current, run = pixel, 0
        run += 1
    counts.append(run)
    return {"size": [h, w], "counts": counts}


def png_size(data: bytes) -> tuple[int, int] | None:
    """(h, w) from a PNG's IHDR chunk, or None if `data` is not a PNG."""
    if not data.startswith(b"\x89PNG\r\n\x1a\n") or data[12:16] != b"IHDR" or len(data) < 24:
        return None
    w, h = struct.unpack(">II", data[16:24])
    return (h, w) if h and w else None


class FakeSegmenter:
    """The fake's state: known prompts, injected faults, requests received, the server."""

    def __init__(self, shapes: Mapping[str, list[Shape]]) -> None:
        self.shapes = {k: list(v) for k, v in shapes.items()}
        self.requests: list[dict[str, Any]] = []
        self._faults: deque[Fault] = deque()
        self._lock = threading.Lock()
        self._released = threading.Event()
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self._server = uvicorn.Server(uvicorn.Config(self._app(), host="127.0.0.1",
                                                     port=self.port, log_level="warning",
                                                     lifespan="off"))
        self._thread = threading.Thread(target=self._server.run, daemon=True)

    def inject(self, *faults: Fault) -> None:
        """Answer the next segment requests with these faults, in order."""
        with self._lock:
            self._faults.extend(faults)

    def _next_fault(self) -> Fault | None:
        with self._lock:
            return self._faults.popleft() if self._faults else None

    def _app(self) -> FastAPI:
        app = FastAPI()

        @app.get("/v1/health")
        async def health() -> JSONResponse:
            return JSONResponse({"model": MODEL, "version": VERSION})

        @app.post("/v1/segment")
        async def segment(request: Request) -> Response:
            try:
                body = await request.json()
            except ValueError:
                return problem(400, "Bad request", "the body is not JSON")
            with self._lock:
                self.requests.append(body)
            bad = _invalid(body)
            if bad is not None:
                return bad
            fault = self._next_fault()
            if isinstance(fault, Hang):
                deadline = time.monotonic() + fault.seconds
                while time.monotonic() < deadline and not self._released.is_set():
                    await asyncio.sleep(0.01)
                return problem(504, "Timeout", "hang ended")
            if isinstance(fault, Fail):
                return problem(fault.status, "Service unavailable" if fault.status == 503
                               else "Error", fault.detail)
            if isinstance(fault, Malformed):
                return Response(fault.body, 200, media_type="application/json")
            size = png_size(base64.b64decode(body["image"].partition(",")[2]))
            assert size is not None
            masks = self._masks(body["prompts"], float(body.get("min_score", 0.5)), *size)
            for m in masks:
                if isinstance(fault, WrongRleSize):
                    m["rle"]["size"] = [size[0] + 1, size[1]]
                    m["rle"]["counts"][-1] += size[1]
                if isinstance(fault, BadCounts):
                    m["rle"]["counts"][-1] -= 1
            return JSONResponse({"model": MODEL, "masks": masks})

        return app

    def _masks(self, prompts: list[str], min_score: float, h: int,
               w: int) -> list[dict[str, Any]]:
        out = []
        for prompt in prompts:
            for shape in self.shapes.get(prompt, []):
                if shape.score < min_score:
                    continue
                m = shape.mask(h, w)
                if not m.any():
                    continue
                rows, cols = np.nonzero(m)
                out.append({"prompt": prompt, "score": shape.score,
                            "bbox": [int(cols.min()), int(rows.min()), int(cols.max()) + 1,
                                     int(rows.max()) + 1],
                            "rle": coco_rle(m)})
        return out

    def start(self) -> None:
        """Serve on the loopback port until `stop`."""
        self._thread.start()
        deadline = time.monotonic() + 20
        while not self._server.started:
            if time.monotonic() > deadline or not self._thread.is_alive():
                raise RuntimeError("the fake segmenter did not start")
            time.sleep(0.01)

    def stop(self) -> None:
        """Release any hanging answer, then shut the server down."""
        self._released.set()
        self._server.should_exit = True
        self._thread.join(10)


def _invalid(body: Any) -> JSONResponse | None:
    """A 4xx problem for a request that breaks the contract, or None."""
    if not isinstance(body, dict):
        return problem(422, "Invalid request", "the body must be a JSON object")
    image, prompts = body.get("image"), body.get("prompts")
    if not isinstance(image, str) or not image.startswith("data:image/png;base64,"):
        return problem(415, "Unsupported image", "image must be a data:image/png;base64 URL")
    try:
        data = base64.b64decode(image.partition(",")[2], validate=True)
    except binascii.Error:
        return problem(422, "Invalid request", "image: the base64 payload does not decode")
    if png_size(data) is None:
        return problem(422, "Invalid request", "image: not a PNG")
    if not isinstance(prompts, list) or not 1 <= len(prompts) <= 32 or not all(
            isinstance(p, str) and p.strip() for p in prompts):
        return problem(422, "Invalid request", "prompts: 1 to 32 non-empty strings")
    score = body.get("min_score", 0.5)
    if not isinstance(score, int | float) or isinstance(score, bool) or not 0 <= score <= 1:
        return problem(422, "Invalid request", "min_score: a number in [0, 1]")
    return None


@contextmanager
def fake_segmenter(shapes: Mapping[str, list[Shape]]) -> Iterator[FakeSegmenter]:
    """A started fake, stopped on exit."""
    server = FakeSegmenter(shapes)
    server.start()
    try:
        yield server
    finally:
        server.stop()
