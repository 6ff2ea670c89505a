"""Text-prompted segmentation (SAM3-style): our HTTP contract and its client.

After the correspondence gate authorizes a region, the segmenter localizes it in the camera
image; app/cell/scan_window.py maps the chosen mask to the profiler's lateral scan window.

The contract (any server that speaks it can be the `http` backend)::

    POST {url}/v1/segment
      {"image": "data:image/png;base64,...", "prompts": ["bolt hole", ...], "min_score": 0.5}
    200 {"model": "sam3-large",
         "masks": [{"prompt": "bolt hole", "score": 0.93, "bbox": [x0, y0, x1, y1],
                    "rle": {"size": [h, w], "counts": [n0, n1, ...]}}, ...]}
    GET  {url}/v1/health
    200 {"model": "sam3-large", "version": "1.0.0"}

- The image is a PNG (lossless, so mask pixels are image pixels), any size; prompts are 1..32
  non-empty strings; `min_score` in [0, 1]: the server returns only masks scoring at least it.
- `bbox` is in pixels, x along image columns and y along rows, 0 <= x0 <= x1 <= w.
- `rle` is COCO's uncompressed RLE of the binary mask, **column-major** as COCO stores it
  (pycocotools' `frPyObjects` reads it as is): `counts` alternate runs of 0 and 1 starting
  with 0 (a mask whose first pixel is set starts with a 0-length run), over the mask flattened
  column by column; they sum to h * w, and `size` is the image's [h, w].
- Errors are RFC 9457 problem details (`application/problem+json`: type, title, status,
  detail): 4xx for a bad request (not retried), 503 while the model loads (retried).

The client validates every reply (shapes, score range, the prompt being one that was asked,
RLE size and sum) and raises `DeviceFault` naming what is wrong; transport errors, timeouts and
HTTP 408/429/5xx are retried `max_retries` times with exponential backoff, then raise
`DeviceUnreachable` or `DeviceFault` with the status as its code. A mask yielding no usable
window raises `NoScanWindow` (a DeviceFault whose code names why).

Pixel convention: mask[i, j] is the pixel of row i, column j, centred at image coordinates
(u, v) = (j, i) and covering the unit square around it (OpenCV's convention, in which the
homography is fitted).
"""

from __future__ import annotations

import base64
import struct
import time
import zlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import httpx
import numpy as np

from app.cell.config import SegmenterDevice
from app.cell.devices import DeviceFault, DeviceReport, DeviceUnreachable
from app.cell.http_client import OwnedHttpClient

DEVICE = "segmenter"
RETRYABLE_STATUS = frozenset({408, 429, 500, 502, 503, 504})


# ---- masks and their RLE -----------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Mask:
    """One mask of a prompt: its score, pixel bbox (x0, y0, x1, y1) and (H, W) bool array."""

    prompt: str
    score: float
    bbox: tuple[float, float, float, float]
    mask: np.ndarray


@dataclass(frozen=True)
class Segmentation:
    """A segmenter's answer: the model that produced it and its masks, best score first."""

    model: str
    masks: tuple[Mask, ...]


def rle_encode(mask: np.ndarray) -> dict[str, Any]:
    """COCO uncompressed RLE of an (H, W) binary mask, column-major: {"size", "counts"}."""
    m = np.asarray(mask).astype(bool)
    if m.ndim != 2 or 0 in m.shape:
        raise ValueError(f"a mask is a non-empty (H, W) array, not shape {m.shape}")
    flat = m.ravel(order="F").astype(np.int8)
    change = np.flatnonzero(np.diff(flat)) + 1
    counts = np.diff(np.concatenate([[0], change, [flat.size]])).tolist()
    if flat[0]:
        counts = [0, *counts]
    return {"size": [int(m.shape[0]), int(m.shape[1])], "counts": [int(c) for c in counts]}


def rle_decode(rle: Any, where: str = "rle") -> np.ndarray:
    """The (H, W) bool mask of a column-major uncompressed RLE; ValueError naming the problem."""
    if not isinstance(rle, Mapping):
        raise ValueError(f"{where} is not an object with size and counts")
    size, counts = rle.get("size"), rle.get("counts")
    if (not isinstance(size, list) or len(size) != 2
            or not all(_is_int(s) and s > 0 for s in size)):
        raise ValueError(f"{where}.size must be [h, w] with positive integers, not {size!r}")
    if not isinstance(counts, list) or not counts:
        raise ValueError(f"{where}.counts must be a non-empty list of run lengths "
                         "(uncompressed RLE; compressed strings are not part of the contract)")
    if not all(_is_int(c) and c >= 0 for c in counts):
        raise ValueError(f"{where}.counts must hold non-negative integers")
    h, w = size
    total = sum(counts)
    if total != h * w:
        raise ValueError(f"{where}.counts sum to {total}, not h * w = {h} * {w} = {h * w}")
    values = np.arange(len(counts)) % 2 == 1
    return np.repeat(values, counts).reshape((h, w), order="F")


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def encode_png(image: np.ndarray) -> bytes:
    """An (H, W) grey, (H, W, 3) RGB or (H, W, 4) RGBA uint8 image as PNG bytes."""
    a = np.ascontiguousarray(image)
    colour_type = {1: 0, 3: 2, 4: 6}   # PNG colour types: grey, truecolour, truecolour + alpha
    channels = 1 if a.ndim == 2 else a.shape[2] if a.ndim == 3 else 0
    if a.dtype != np.uint8 or channels not in (1, 3, 4) or 0 in a.shape:
        raise ValueError(f"an image is (H, W), (H, W, 3) or (H, W, 4) uint8, not {a.dtype} "
                         f"{a.shape}")
    h, w = a.shape[:2]
    rows = np.concatenate([np.zeros((h, 1), np.uint8), a.reshape(h, -1)], axis=1)

    def chunk(tag: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + tag + data
                + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", w, h, 8, colour_type[channels], 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
            + chunk(b"IDAT", zlib.compress(rows.tobytes(), 6)) + chunk(b"IEND", b""))


# ---- the client --------------------------------------------------------------------------------


class SegmentationClient(OwnedHttpClient):
    """The `http` segmenter backend: our contract over httpx, with bounded retries."""

    def __init__(self, cfg: SegmenterDevice, *, max_retries: int | None = None,
                 backoff_s: float = 0.25,
                 max_backoff_s: float = 4.0, client: httpx.Client | None = None,
                 transport: httpx.BaseTransport | None = None,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        if not cfg.url:
            raise ValueError("devices.segmenter.url: the http backend needs the service's URL")
        max_retries = cfg.max_retries if max_retries is None else max_retries
        if max_retries < 0 or backoff_s < 0 or max_backoff_s < 0:
            raise ValueError("max_retries and the backoff must not be negative")
        self.url, self.timeout, self.min_score = cfg.url.rstrip("/"), cfg.timeout_s, cfg.min_score
        self.max_retries, self.backoff_s = max_retries, backoff_s
        self.max_backoff_s, self._sleep = max_backoff_s, sleep
        super().__init__(client, transport)

    def health(self) -> dict[str, str]:
        """GET /v1/health: the served model and its version."""
        body = self._request("GET", "/v1/health")
        if not isinstance(body, dict) or not all(isinstance(body.get(k), str)
                                                 for k in ("model", "version")):
            raise DeviceFault(DEVICE, f"{self.url}/v1/health: the answer needs string 'model' "
                                      f"and 'version', got {str(body)[:120]!r}")
        return {"model": body["model"], "version": body["version"]}

    def segment(self, image: np.ndarray, prompts: Sequence[str],
                min_score: float | None = None) -> Segmentation:
        """Masks of `prompts` in an (H, W, 3) RGB uint8 image, validated, best score first
        (`min_score` defaults to the cell config's)."""
        min_score = self.min_score if min_score is None else min_score
        if not prompts or not all(isinstance(p, str) and p.strip() for p in prompts):
            raise ValueError("prompts: give at least one non-empty text prompt")
        if not 0.0 <= min_score <= 1.0:
            raise ValueError(f"min_score must lie in [0, 1], not {min_score}")
        png = encode_png(np.asarray(image))
        h, w = int(image.shape[0]), int(image.shape[1])
        body = self._request("POST", "/v1/segment", json={
            "image": f"data:image/png;base64,{base64.b64encode(png).decode('ascii')}",
            "prompts": list(prompts), "min_score": min_score})
        return self._validated(body, (h, w), list(prompts), min_score)

    def _request(self, method: str, path: str, **kwargs: Any) -> Any:
        url = f"{self.url}{path}"
        for attempt in range(self.max_retries + 1):
            last = attempt == self.max_retries
            delay = min(self.max_backoff_s, self.backoff_s * 2 ** attempt)
            try:
                response = self._client.request(method, url, timeout=self.timeout, **kwargs)
            except httpx.TransportError as exc:
                if last:
                    kind = "timeout" if isinstance(exc, httpx.TimeoutException) else "error"
                    raise DeviceUnreachable(DEVICE, f"cannot reach {url} ({kind} after "
                                                    f"{attempt + 1} attempt(s)): "
                                                    f"{type(exc).__name__}: {exc}") from exc
                self._sleep(delay)
                continue
            if response.status_code in RETRYABLE_STATUS and not last:
                self._sleep(delay)
                continue
            if not response.is_success:
                raise DeviceFault(DEVICE, f"{method} {url} answered HTTP {response.status_code}"
                                          f": {_problem(response)}", response.status_code)
            try:
                return response.json()
            except ValueError as exc:
                raise DeviceFault(DEVICE, f"{method} {url}: the answer is not JSON: "
                                          f"{response.text[:120]!r}") from exc
        raise AssertionError("unreachable: the last attempt returns or raises")

    def _validated(self, body: Any, shape: tuple[int, int], prompts: list[str],
                   min_score: float) -> Segmentation:
        def fault(message: str) -> DeviceFault:
            return DeviceFault(DEVICE, f"{self.url}/v1/segment: {message}")

        if not isinstance(body, dict) or not isinstance(body.get("model"), str) or \
                not isinstance(body.get("masks"), list):
            raise fault(f"the answer needs a string 'model' and a 'masks' list, got "
                        f"{str(body)[:120]!r}")
        h, w = shape
        masks = []
        for i, m in enumerate(body["masks"]):
            where = f"masks[{i}]"
            if not isinstance(m, dict):
                raise fault(f"{where} is not an object")
            if m.get("prompt") not in prompts:
                raise fault(f"{where}.prompt {m.get('prompt')!r} is not one of the prompts sent")
            score = m.get("score")
            if not isinstance(score, int | float) or isinstance(score, bool) or \
                    not 0.0 <= score <= 1.0:
                raise fault(f"{where}.score must be a number in [0, 1], not {score!r}")
            if score < min_score:
                raise fault(f"{where}.score {score} is below the min_score {min_score} asked")
            bbox = m.get("bbox")
            if not isinstance(bbox, list) or len(bbox) != 4 or not all(
                    isinstance(v, int | float) and not isinstance(v, bool) for v in bbox):
                raise fault(f"{where}.bbox must be [x0, y0, x1, y1], not {bbox!r}")
            x0, y0, x1, y1 = (float(v) for v in bbox)
            if not (0 <= x0 <= x1 <= w and 0 <= y0 <= y1 <= h):
                raise fault(f"{where}.bbox {bbox} is not an ordered box inside the {w} x {h} "
                            "image")
            try:
                mask = rle_decode(m.get("rle"), f"{where}.rle")
            except ValueError as exc:
                raise fault(str(exc)) from None
            if mask.shape != shape:
                raise fault(f"{where}.rle.size {list(mask.shape)} is not the image's [h, w] = "
                            f"[{h}, {w}]")
            masks.append(Mask(m["prompt"], float(score), (x0, y0, x1, y1), mask))
        masks.sort(key=lambda k: -k.score)
        return Segmentation(body["model"], tuple(masks))


def _problem(response: httpx.Response) -> str:
    try:
        body = response.json()
    except ValueError:
        return response.text[:200] or response.reason_phrase
    if isinstance(body, dict) and (body.get("detail") or body.get("title")):
        title, detail = body.get("title"), body.get("detail")
        return f"{title}: {detail}" if title and detail else str(detail or title)
    return str(body)[:200]


def probe(name: str, cfg: SegmenterDevice, *,
          transport: httpx.BaseTransport | None = None) -> DeviceReport:
    """Preflight: GET {url}/v1/health with a short timeout; never raises."""
    if cfg.backend != "http":
        state = "simulated" if cfg.backend == "sim" else "not configured"
        return DeviceReport(name, cfg.backend, "-", True, state)
    url = str(cfg.url).rstrip("/")
    health = f"{url}/v1/health"
    short = SegmenterDevice(backend="http", url=url, timeout_s=min(cfg.timeout_s, 5.0))
    try:
        with SegmentationClient(short, max_retries=0, transport=transport) as client:
            info = client.health()
    except DeviceUnreachable as exc:
        return DeviceReport(name, cfg.backend, url, False, "unreachable",
                            detail=f"{health}: {exc}")
    except DeviceFault as exc:
        state = f"error {exc.code}" if exc.code is not None else "malformed"
        return DeviceReport(name, cfg.backend, url, False, state, detail=str(exc))
    except Exception as exc:  # a probe reports, it never raises (bad URL, ...)
        return DeviceReport(name, cfg.backend, url, False, "unreachable",
                            detail=f"cannot reach {health}: {type(exc).__name__}: {exc}")
    return DeviceReport(name, cfg.backend, url, True, "ready", info["version"],
                        f"model {info['model']}", {"model": info["model"]})
