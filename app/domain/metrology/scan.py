"""Registered height maps and the public ``frame-scan`` file format.

A height map ``H_f`` (paper §Specification-Driven Acquisition) is an ``(Nv, Nu)`` grid of heights
``w`` in mm along the face's outward normal, with a Keyence-like per-sample return code. Pixel
``(i, j)`` is the sample commanded at region-frame position

    u = origin_u_mm + j * pitch_u_mm,    v = origin_v_mm + i * pitch_v_mm

(samples are points, not areas). ``height`` is NaN exactly where ``code != VALID``.

File format ``frame-scan`` version 1 (bytes in, bytes out; this module opens no files):
a ZIP archive readable by ``numpy.load`` as an ``.npz`` with three members

- ``height.npy``: ``(Nv, Nu)`` little-endian float64, C order, mm.
- ``code.npy``: ``(Nv, Nu)`` uint8 :class:`ReturnCode` values.
- ``meta.json``: UTF-8 JSON ``{"format": "frame-scan", "format_version": 1,
  "scan": {<ScanMeta fields>}, "extra": {...}}``.

Heights are stored as float64 although float32 would resolve 4 nm at 40 mm: recertification
re-derives every measurement from the stored bytes, and only a lossless copy of the array that was
measured guarantees bit-identical results. Members carry a fixed ZIP timestamp so that the same
scan always encodes to the same bytes (the blob store addresses it by hash).
"""

from __future__ import annotations

import io
import json
import math
import zipfile
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields
from enum import IntEnum
from typing import Any

import numpy as np

FORMAT_NAME = "frame-scan"
FORMAT_VERSION = 1
_ZIP_EPOCH = (1980, 1, 1, 0, 0, 0)
_MEMBERS = ("height.npy", "code.npy", "meta.json")


class ReturnCode(IntEnum):
    """Per-sample return status of the profiler."""

    VALID = 0
    NO_RETURN = 1
    BELOW_RANGE = 2
    ABOVE_RANGE = 3


class ScanFormatError(ValueError):
    """A byte string is not a valid ``frame-scan`` archive; the message names what is wrong."""


@dataclass(frozen=True)
class ScanMeta:
    """Acquisition metadata of one height map (lengths in mm, region frame)."""

    pitch_u_mm: float
    pitch_v_mm: float
    origin_u_mm: float
    origin_v_mm: float
    z_center_mm: float
    z_range_mm: float
    calibration_id: str
    region_id: str

    def __post_init__(self) -> None:
        for name in ("pitch_u_mm", "pitch_v_mm", "z_range_mm"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"ScanMeta.{name} must be a positive finite number, got {value}")
        for name in ("origin_u_mm", "origin_v_mm", "z_center_mm"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"ScanMeta.{name} must be finite")

    @property
    def z_low_mm(self) -> float:
        """Lower edge of the measurement window (region-frame w, mm)."""
        return self.z_center_mm - 0.5 * self.z_range_mm

    @property
    def z_high_mm(self) -> float:
        """Upper edge of the measurement window (region-frame w, mm)."""
        return self.z_center_mm + 0.5 * self.z_range_mm


@dataclass(frozen=True, eq=False)
class HeightMap:
    """Height map ``H_f``: ``(Nv, Nu)`` float64 heights (mm, NaN = no valid return) and codes."""

    height: np.ndarray
    code: np.ndarray
    meta: ScanMeta

    def __post_init__(self) -> None:
        if self.height.ndim != 2:
            raise ValueError(f"height must be 2-D (Nv, Nu), got shape {self.height.shape}")
        if self.height.shape != self.code.shape:
            raise ValueError(
                f"height shape {self.height.shape} differs from code shape {self.code.shape}"
            )
        if self.height.dtype != np.float64:
            raise ValueError(f"height must be float64, got {self.height.dtype}")
        if self.code.dtype != np.uint8:
            raise ValueError(f"code must be uint8, got {self.code.dtype}")

    @property
    def shape(self) -> tuple[int, int]:
        """``(Nv, Nu)``."""
        return (int(self.height.shape[0]), int(self.height.shape[1]))

    def u_coords(self) -> np.ndarray:
        """``(Nu,)`` commanded region-frame u of each column, mm."""
        return self.meta.origin_u_mm + self.meta.pitch_u_mm * np.arange(self.shape[1])

    def v_coords(self) -> np.ndarray:
        """``(Nv,)`` commanded region-frame v of each row, mm."""
        return self.meta.origin_v_mm + self.meta.pitch_v_mm * np.arange(self.shape[0])


def _npy_bytes(array: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    np.lib.format.write_array(buffer, np.ascontiguousarray(array), allow_pickle=False)
    return buffer.getvalue()


def _member(name: str) -> zipfile.ZipInfo:
    info = zipfile.ZipInfo(name, date_time=_ZIP_EPOCH)
    info.compress_type = zipfile.ZIP_DEFLATED
    info.external_attr = 0o644 << 16
    return info


def scan_to_bytes(hm: HeightMap, extra_meta: Mapping[str, Any] | None = None) -> bytes:
    """Encode a height map as a deterministic ``frame-scan`` v1 archive."""
    document = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "scan": asdict(hm.meta),
        "extra": dict(extra_meta or {}),
    }
    meta_json = json.dumps(document, sort_keys=True, allow_nan=False).encode("utf-8")
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        archive.writestr(_member("height.npy"), _npy_bytes(hm.height.astype("<f8", copy=False)))
        archive.writestr(_member("code.npy"), _npy_bytes(hm.code))
        archive.writestr(_member("meta.json"), meta_json)
    return buffer.getvalue()


def _read_array(archive: zipfile.ZipFile, name: str) -> np.ndarray:
    try:
        with archive.open(name) as stream:
            array = np.lib.format.read_array(stream, allow_pickle=False)
    except (ValueError, OSError, EOFError, zipfile.BadZipFile) as error:
        raise ScanFormatError(f"{name}: not a readable .npy array ({error})") from error
    if not isinstance(array, np.ndarray):
        raise ScanFormatError(f"{name}: not an array")
    return array


def _parse_meta(raw: bytes) -> tuple[ScanMeta, dict[str, Any]]:
    try:
        document = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ScanFormatError(f"meta.json: not valid UTF-8 JSON ({error})") from error
    if not isinstance(document, dict):
        raise ScanFormatError("meta.json: top level must be an object")
    if document.get("format") != FORMAT_NAME:
        raise ScanFormatError(
            f"meta.json: format must be {FORMAT_NAME!r}, got {document.get('format')!r}"
        )
    if document.get("format_version") != FORMAT_VERSION:
        raise ScanFormatError(
            f"meta.json: unsupported format_version {document.get('format_version')!r}"
            f" (this reader handles {FORMAT_VERSION})"
        )
    scan = document.get("scan")
    if not isinstance(scan, dict):
        raise ScanFormatError("meta.json: 'scan' must be an object of ScanMeta fields")
    values: dict[str, Any] = {}
    for field in fields(ScanMeta):
        if field.name not in scan:
            raise ScanFormatError(f"meta.json: scan.{field.name} is missing")
        value = scan[field.name]
        if field.type == "str":
            if not isinstance(value, str):
                raise ScanFormatError(f"meta.json: scan.{field.name} must be a string")
        elif isinstance(value, bool) or not isinstance(value, int | float):
            raise ScanFormatError(f"meta.json: scan.{field.name} must be a number")
        else:
            value = float(value)
        values[field.name] = value
    unknown = sorted(set(scan) - set(values))
    if unknown:
        raise ScanFormatError(f"meta.json: unknown scan fields {unknown}")
    extra = document.get("extra", {})
    if not isinstance(extra, dict):
        raise ScanFormatError("meta.json: 'extra' must be an object")
    try:
        meta = ScanMeta(**values)
    except ValueError as error:
        raise ScanFormatError(f"meta.json: {error}") from error
    return meta, extra


def scan_from_bytes(data: bytes) -> tuple[HeightMap, dict[str, Any]]:
    """Decode and validate a ``frame-scan`` archive; returns the map and the extra metadata."""
    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
    except zipfile.BadZipFile as error:
        raise ScanFormatError("not a ZIP/.npz archive") from error
    with archive:
        names = set(archive.namelist())
        missing = [name for name in _MEMBERS if name not in names]
        if missing:
            raise ScanFormatError(f"archive lacks member(s) {missing}")
        height = _read_array(archive, "height.npy")
        code = _read_array(archive, "code.npy")
        meta, extra = _parse_meta(archive.read("meta.json"))
    if height.ndim != 2:
        raise ScanFormatError(f"height.npy: must be 2-D (Nv, Nu), got shape {height.shape}")
    if code.shape != height.shape:
        raise ScanFormatError(f"code.npy: shape {code.shape} differs from height {height.shape}")
    if height.dtype != np.dtype("<f8"):
        raise ScanFormatError(
            f"height.npy: dtype must be little-endian float64, got {height.dtype}"
        )
    if code.dtype != np.uint8:
        raise ScanFormatError(f"code.npy: dtype must be uint8, got {code.dtype}")
    if code.size and int(code.max()) > max(ReturnCode):
        raise ScanFormatError(f"code.npy: value {int(code.max())} is not a ReturnCode")
    valid = code == ReturnCode.VALID
    if not np.array_equal(np.isfinite(height), valid):
        raise ScanFormatError(
            "height.npy: must be finite exactly where code is VALID and NaN elsewhere"
        )
    return HeightMap(height=height.astype(np.float64), code=code, meta=meta), extra
