"""Registered height maps and the public ``frame-scan`` file format.

A height map ``H_f`` (paper §Specification-Driven Acquisition) is an ``(Nv, Nu)`` grid of heights
``w`` in mm along the face's outward normal, with a Keyence-like per-sample return code. Column
``j`` is the sample at region-frame ``u = origin_u_mm + j * pitch_u_mm``; row ``i`` was commanded
at ``v = origin_v_mm + i * pitch_v_mm`` (samples are points, not areas). Rows are always stored in
increasing v, whatever the sweep direction (``ScanMeta.direction``), so a reverse sweep's rows are
in reverse acquisition order and its ``row_time_s`` decreases. ``height`` is NaN exactly where
``code != VALID``.

The robot's real sweep is not uniform, so a map may carry its timing: ``row_time_s`` ``(Nv,)``
(profile trigger times, s), the robot controller's own timestamped sweep-axis samples
``pose_time_s`` / ``pose_v_mm`` ``(K,)`` (s, mm; same clock), and ``v_axis_mm`` ``(Nv,)``, the
reconstructed true v of each row (see ``sweep.synchronize_sweep``). :meth:`HeightMap.v_coords`
returns ``v_axis_mm`` when present, else the commanded grid.

File format ``frame-scan`` (bytes in, bytes out; this module opens no files): a ZIP archive
readable by ``numpy.load`` as an ``.npz`` with members

- ``height.npy``: ``(Nv, Nu)`` little-endian float64, C order, mm.
- ``code.npy``: ``(Nv, Nu)`` uint8 :class:`ReturnCode` values.
- ``meta.json``: UTF-8 JSON ``{"format": "frame-scan", "format_version": 1 | 2,
  "scan": {<ScanMeta fields>}, "extra": {...}}``.
- version 2 only, each optional: ``row_time_s.npy``, ``pose_time_s.npy``, ``pose_v_mm.npy``
  (the two pose members together or not at all), ``v_axis_mm.npy``: 1-D little-endian float64.

Version 1 has no ``scan.direction`` (it is +1) and codes 0-3 only. The writer emits version 1
when the map needs nothing newer (so older readers and stored hashes keep working), else 2; the
reader accepts both and ignores members it does not know. Heights are stored as float64 although
float32 would resolve 4 nm at 40 mm: recertification re-derives every measurement from the stored
bytes, and only a lossless copy of the measured array guarantees bit-identical results. Members
carry a fixed ZIP timestamp so the same scan always encodes to the same bytes (the blob store
addresses it by hash). ``height.npy`` is stored uncompressed: deflate only removes the NaN area
of a map, and took most of an episode's time doing it; every other member is deflated.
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
FORMAT_VERSION = 2
_ZIP_EPOCH = (1980, 1, 1, 0, 0, 0)
_MEMBERS = ("height.npy", "code.npy", "meta.json")
_TIMING = ("row_time_s", "pose_time_s", "pose_v_mm", "v_axis_mm")
MIN_PITCH_MM, MAX_PITCH_MM = 1e-4, 10.0   # 0.1 µm (finer than any head) to 10 mm
MAX_POINTS = 100_000_000   # 3200 columns x 30,000 rows: a 750 mm sweep at 25 µm
_V1_MAX_CODE = 3


class ReturnCode(IntEnum):
    """Per-sample return status; 4-7 are the LJ-X8000's special values for a missing height."""

    VALID = 0
    NO_RETURN = 1
    BELOW_RANGE = 2
    ABOVE_RANGE = 3
    ALARM = 4
    INVALID = 5
    DEAD_ZONE = 6
    NOT_PROCESSED = 7


MISSING_RETURN_CODES: frozenset[ReturnCode] = frozenset(
    {
        ReturnCode.NO_RETURN,
        ReturnCode.ALARM,
        ReturnCode.INVALID,
        ReturnCode.DEAD_ZONE,
        ReturnCode.NOT_PROCESSED,
    }
)
OUT_OF_WINDOW_CODES: frozenset[ReturnCode] = frozenset(
    {ReturnCode.BELOW_RANGE, ReturnCode.ABOVE_RANGE}
)


def is_missing(code: np.ndarray) -> np.ndarray:
    """Bool mask (shape of ``code``): no return for any reason, as opposed to out-of-window."""
    return np.isin(code, sorted(int(c) for c in MISSING_RETURN_CODES))


class ScanFormatError(ValueError):
    """A byte string is not a valid ``frame-scan`` archive; the message names what is wrong."""


@dataclass(frozen=True)
class ScanMeta:
    """Acquisition metadata of one height map (lengths in mm, region frame).

    ``direction`` is the sweep direction: +1 toward +v, -1 toward -v, 0 for a map fused from
    both directions (``fusion.fuse_opposite``).
    """

    pitch_u_mm: float
    pitch_v_mm: float
    origin_u_mm: float
    origin_v_mm: float
    z_center_mm: float
    z_range_mm: float
    calibration_id: str
    region_id: str
    direction: int = 1

    def __post_init__(self) -> None:
        for name in ("pitch_u_mm", "pitch_v_mm", "z_range_mm"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"ScanMeta.{name} must be a positive finite number, got {value}")
            if name != "z_range_mm" and not MIN_PITCH_MM <= value <= MAX_PITCH_MM:
                raise ValueError(f"ScanMeta.{name} = {value} mm is outside the "
                                 f"[{MIN_PITCH_MM}, {MAX_PITCH_MM}] mm any profiler samples at")
        for name in ("origin_u_mm", "origin_v_mm", "z_center_mm"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"ScanMeta.{name} must be finite")
        d = self.direction
        if isinstance(d, bool) or not isinstance(d, int) or d not in (-1, 0, 1):
            raise ValueError(f"ScanMeta.direction must be -1, 0 or 1, got {self.direction!r}")

    @property
    def z_low_mm(self) -> float:
        """Lower edge of the measurement window (region-frame w, mm)."""
        return self.z_center_mm - 0.5 * self.z_range_mm

    @property
    def z_high_mm(self) -> float:
        """Upper edge of the measurement window (region-frame w, mm)."""
        return self.z_center_mm + 0.5 * self.z_range_mm


def _check_axis(name: str, array: np.ndarray | None, length: int | None) -> None:
    if array is None:
        return
    if array.ndim != 1 or (length is not None and array.shape[0] != length):
        want = f"({length},)" if length is not None else "1-D"
        raise ValueError(f"{name} must have shape {want}, got {array.shape}")
    if array.dtype != np.float64:
        raise ValueError(f"{name} must be float64, got {array.dtype}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite")


@dataclass(frozen=True, eq=False)
class HeightMap:
    """Height map ``H_f``: ``(Nv, Nu)`` float64 heights (mm, NaN = no valid return) and codes.

    The optional sweep timing is described in the module docstring.
    """

    height: np.ndarray
    code: np.ndarray
    meta: ScanMeta
    row_time_s: np.ndarray | None = None
    pose_time_s: np.ndarray | None = None
    pose_v_mm: np.ndarray | None = None
    v_axis_mm: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.height.ndim != 2:
            raise ValueError(f"height must be 2-D (Nv, Nu), got shape {self.height.shape}")
        if 0 in self.height.shape:
            raise ValueError(f"a height map has at least one row and one column, got shape "
                             f"{self.height.shape}")
        if self.height.shape != self.code.shape:
            raise ValueError(
                f"height shape {self.height.shape} differs from code shape {self.code.shape}"
            )
        if self.height.dtype != np.float64:
            raise ValueError(f"height must be float64, got {self.height.dtype}")
        if self.code.dtype != np.uint8:
            raise ValueError(f"code must be uint8, got {self.code.dtype}")
        nv = self.height.shape[0]
        _check_axis("row_time_s", self.row_time_s, nv)
        _check_axis("v_axis_mm", self.v_axis_mm, nv)
        if (self.pose_time_s is None) != (self.pose_v_mm is None):
            raise ValueError("pose_time_s and pose_v_mm must be given together")
        if self.pose_time_s is not None:
            _check_axis("pose_time_s", self.pose_time_s, None)
            _check_axis("pose_v_mm", self.pose_v_mm, self.pose_time_s.shape[0])
            if self.pose_time_s.shape[0] < 2 or np.any(np.diff(self.pose_time_s) <= 0.0):
                raise ValueError("pose_time_s must hold at least 2 strictly increasing times")
        if self.v_axis_mm is not None and np.any(np.diff(self.v_axis_mm) <= 0.0):
            raise ValueError("v_axis_mm must be strictly increasing (rows are stored in +v)")

    @property
    def shape(self) -> tuple[int, int]:
        """``(Nv, Nu)``."""
        return (int(self.height.shape[0]), int(self.height.shape[1]))

    def u_coords(self) -> np.ndarray:
        """``(Nu,)`` commanded region-frame u of each column, mm."""
        return self.meta.origin_u_mm + self.meta.pitch_u_mm * np.arange(self.shape[1])

    def commanded_v_coords(self) -> np.ndarray:
        """``(Nv,)`` commanded (uniform) region-frame v of each row, mm."""
        return self.meta.origin_v_mm + self.meta.pitch_v_mm * np.arange(self.shape[0])

    def v_coords(self) -> np.ndarray:
        """``(Nv,)`` region-frame v of each row, mm: ``v_axis_mm`` if known, else commanded."""
        if self.v_axis_mm is not None:
            return self.v_axis_mm
        return self.commanded_v_coords()


def _npy_bytes(array: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    np.lib.format.write_array(buffer, np.ascontiguousarray(array), allow_pickle=False)
    return buffer.getvalue()


def _member(name: str, *, stored: bool = False) -> zipfile.ZipInfo:
    """An archive member; `stored` for the heights, whose micrometre noise deflate cannot
    shrink by more than the NaN area (about a third) at ~0.9 s per 3.8 M-point map."""
    info = zipfile.ZipInfo(name, date_time=_ZIP_EPOCH)
    info.compress_type = zipfile.ZIP_STORED if stored else zipfile.ZIP_DEFLATED
    info.external_attr = 0o644 << 16
    return info


def _needed_version(hm: HeightMap) -> int:
    timed = any(getattr(hm, name) is not None for name in _TIMING)
    newer_codes = hm.code.size > 0 and int(hm.code.max()) > _V1_MAX_CODE
    return 2 if timed or newer_codes or hm.meta.direction != 1 else 1


def scan_to_bytes(hm: HeightMap, extra_meta: Mapping[str, Any] | None = None) -> bytes:
    """Encode a height map as a deterministic ``frame-scan`` archive (v1 if it suffices)."""
    version = _needed_version(hm)
    scan = asdict(hm.meta)
    if version == 1:
        del scan["direction"]
    document = {
        "format": FORMAT_NAME,
        "format_version": version,
        "scan": scan,
        "extra": dict(extra_meta or {}),
    }
    meta_json = json.dumps(document, sort_keys=True, allow_nan=False).encode("utf-8")
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        heights = _npy_bytes(hm.height.astype("<f8", copy=False))
        archive.writestr(_member("height.npy", stored=True), heights)
        archive.writestr(_member("code.npy"), _npy_bytes(hm.code))
        archive.writestr(_member("meta.json"), meta_json)
        for name in _TIMING:
            array = getattr(hm, name)
            if array is not None:
                archive.writestr(_member(f"{name}.npy"), _npy_bytes(array.astype("<f8")))
    return buffer.getvalue()


_NPY_HEADERS = {(1, 0): np.lib.format.read_array_header_1_0,
                (2, 0): np.lib.format.read_array_header_2_0}


def _read_array(archive: zipfile.ZipFile, name: str) -> np.ndarray:
    """A member's array, its declared size checked against the member's before anything is
    allocated (a header may declare 10^8 points over a few bytes of data)."""
    try:
        size = archive.getinfo(name).file_size
        with archive.open(name) as stream:
            version = np.lib.format.read_magic(stream)
            if version not in _NPY_HEADERS:
                raise ScanFormatError(f"{name}: .npy format version {version} is not supported")
            shape, _, dtype = _NPY_HEADERS[version](stream)
            points = math.prod(shape)
            if points > MAX_POINTS or points * dtype.itemsize > size:
                raise ScanFormatError(f"{name}: declares {shape} {dtype} in a {size}-byte "
                                      f"member (a scan holds at most {MAX_POINTS} points)")
        with archive.open(name) as stream:
            array = np.lib.format.read_array(stream, allow_pickle=False)
    except ScanFormatError:
        raise
    except (ValueError, OSError, EOFError, KeyError, zipfile.BadZipFile) as error:
        raise ScanFormatError(f"{name}: not a readable .npy array ({error})") from error
    if not isinstance(array, np.ndarray):
        raise ScanFormatError(f"{name}: not an array")
    return array


def _scan_value(name: str, kind: Any, value: Any) -> Any:
    if kind == "str":
        if not isinstance(value, str):
            raise ScanFormatError(f"meta.json: scan.{name} must be a string")
        return value
    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ScanFormatError(f"meta.json: scan.{name} must be an integer")
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ScanFormatError(f"meta.json: scan.{name} must be a number")
    return float(value)


def _parse_meta(raw: bytes) -> tuple[int, ScanMeta, dict[str, Any]]:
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
    version = document.get("format_version")
    if isinstance(version, bool) or version not in (1, FORMAT_VERSION):
        raise ScanFormatError(
            f"meta.json: unsupported format_version {version!r}"
            f" (this reader handles 1 and {FORMAT_VERSION})"
        )
    scan = document.get("scan")
    if not isinstance(scan, dict):
        raise ScanFormatError("meta.json: 'scan' must be an object of ScanMeta fields")
    values: dict[str, Any] = {}
    for field in fields(ScanMeta):
        if version == 1 and field.name == "direction":
            continue
        if field.name not in scan:
            raise ScanFormatError(f"meta.json: scan.{field.name} is missing")
        values[field.name] = _scan_value(field.name, field.type, scan[field.name])
    unknown = sorted(set(scan) - set(values))
    if unknown:
        raise ScanFormatError(f"meta.json: unknown scan fields {unknown} in version {version}")
    extra = document.get("extra", {})
    if not isinstance(extra, dict):
        raise ScanFormatError("meta.json: 'extra' must be an object")
    try:
        meta = ScanMeta(**values)
    except ValueError as error:
        raise ScanFormatError(f"meta.json: {error}") from error
    return version, meta, extra


def _read_timing(archive: zipfile.ZipFile, names: set[str]) -> dict[str, np.ndarray]:
    timing: dict[str, np.ndarray] = {}
    for name in _TIMING:
        if f"{name}.npy" not in names:
            continue
        array = _read_array(archive, f"{name}.npy")
        if array.dtype != np.dtype("<f8") or array.ndim != 1:
            raise ScanFormatError(
                f"{name}.npy: must be a 1-D little-endian float64 array,"
                f" got {array.dtype} of shape {array.shape}"
            )
        timing[name] = array.astype(np.float64)
    return timing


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
        version, meta, extra = _parse_meta(archive.read("meta.json"))
        timing = _read_timing(archive, names) if version >= 2 else {}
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
    top = max(ReturnCode) if version >= 2 else _V1_MAX_CODE
    if code.size and int(code.max()) > top:
        raise ScanFormatError(
            f"code.npy: value {int(code.max())} is not a ReturnCode of format_version {version}"
        )
    valid = code == ReturnCode.VALID
    if not np.array_equal(np.isfinite(height), valid):
        raise ScanFormatError(
            "height.npy: must be finite exactly where code is VALID and NaN elsewhere"
        )
    try:
        hm = HeightMap(height=height.astype(np.float64), code=code, meta=meta, **timing)
    except ValueError as error:
        raise ScanFormatError(f"sweep timing: {error}") from error
    return hm, extra
