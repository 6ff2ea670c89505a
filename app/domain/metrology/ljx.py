"""Import of Keyence LJ-X8000 batch profiles as a height map (bytes in, ``HeightMap`` out).

The controller delivers a batch through ``LJX8IF_GetBatchProfile``, at most 255 profiles per
call; each call fills a response, a profile-info block and the profile buffer. A *batch dump*,
the input of :func:`parse_ljx_batch`, is the concatenation of successive calls, each

=========================================  =====================================================
``LJX8IF_GET_BATCH_PROFILE_RESPONSE`` 32 B  uint32 current batch no, its profile count, oldest
                                            batch no, its profile count, **batch no read**,
                                            **profiles in that batch**, **first profile no of
                                            this read**; uint8 **profiles in this read**,
                                            current-batch committed flag, 2 reserved
``LJX8IF_PROFILE_INFO`` 16 B                uint8 profile count (1: one head), reserved,
                                            **luminance output** (0/1), reserved; uint16
                                            **points per profile**; 2 reserved; int32 **X start**,
                                            int32 **X pitch** (0.01 µm)
per profile: ``LJX8IF_PROFILE_HEADER`` 24 B uint32 reserved, **trigger count**; int32 **encoder
                                            count**; 3 uint32 reserved
then the data words                         int32 heights, 0.01 µm, then as many int32 luminance
                                            words if luminance output is on
then ``LJX8IF_PROFILE_FOOTER`` 4 B          uint32 reserved
=========================================  =====================================================

all little-endian (the controller's ``long`` is 32 bit). Heights at or below ``0x80000003``
(as int32) are the controller's special values: 0x80000000 alarm, 0x80000001 invalid,
0x80000002 dead zone (blind spot), 0x80000003 not processed; each keeps its own
:class:`ReturnCode`. Calls must read one batch, contiguously, completely. Column positions
come from the info block's X start and pitch, never assumed. The LJ-X reports heights positive
toward the head, as region-frame w; ``z_offset_mm`` is the calibrated w of the device's Z = 0.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

import numpy as np

from app.domain.metrology.scan import HeightMap, ReturnCode, ScanMeta

UNIT_MM = 1e-5  # 0.01 µm
MAX_PROFILES_PER_READ = 255
_RESPONSE = struct.Struct("<7I2B2x")
_INFO = struct.Struct("<BxBxH2xii")
_HEADER = struct.Struct("<IIi12x")
_FOOTER_SIZE = 4
SPECIAL_VALUES: dict[int, ReturnCode] = {
    -0x80000000: ReturnCode.ALARM,
    -0x7FFFFFFF: ReturnCode.INVALID,
    -0x7FFFFFFE: ReturnCode.DEAD_ZONE,
    -0x7FFFFFFD: ReturnCode.NOT_PROCESSED,
}


class LjxFormatError(ValueError):
    """A byte string is not a complete, consistent LJ-X8000 batch dump; the message says why."""


@dataclass(frozen=True, eq=False)
class LjxBatch:
    """One batch as delivered: ``N`` profiles of ``P`` points, raw device units (0.01 µm).

    ``height_raw`` ``(N, P)`` int32 (special values included), ``luminance`` ``(N, P)`` int32
    or None, ``trigger_count`` ``(N,)`` uint32 and ``encoder_count`` ``(N,)`` int32, in
    acquisition order.
    """

    x_start: int
    x_pitch: int
    height_raw: np.ndarray
    trigger_count: np.ndarray
    encoder_count: np.ndarray
    luminance: np.ndarray | None = None
    batch_no: int = 0


def _read_call(data: bytes, at: int, k: int) -> tuple[tuple[int, ...], tuple[int, ...], int]:
    if len(data) - at < _RESPONSE.size + _INFO.size:
        raise LjxFormatError(f"call {k} at byte {at}: truncated response/profile-info block")
    response = _RESPONSE.unpack_from(data, at)
    info = _INFO.unpack_from(data, at + _RESPONSE.size)
    return response, info, at + _RESPONSE.size + _INFO.size


def _check_info(info: tuple[int, ...], k: int) -> None:
    heads, luminance, points, _, pitch = info
    if heads != 1:
        raise LjxFormatError(f"call {k}: profile count {heads} per trigger, expected 1 head")
    if luminance not in (0, 1):
        raise LjxFormatError(f"call {k}: luminance flag {luminance} is neither 0 nor 1")
    if points == 0:
        raise LjxFormatError(f"call {k}: profile data count is 0")
    if pitch <= 0:
        raise LjxFormatError(f"call {k}: X pitch {pitch} (0.01 µm) must be positive")


def read_ljx_batch(data: bytes) -> LjxBatch:
    """Decode and validate a batch dump (layout in the module docstring)."""
    if not data:
        raise LjxFormatError("empty batch dump")
    response, info, at = _read_call(data, 0, 0)
    _check_info(info, 0)
    batch = (response[4], response[5])
    points, luminance = info[2], bool(info[1])
    size = _HEADER.size + 4 * points * (2 if luminance else 1) + _FOOTER_SIZE
    blocks: list[np.ndarray] = []
    done, k = 0, 0
    while True:
        if (response[4], response[5]) != batch:
            raise LjxFormatError(
                f"call {k}: reads batch {response[4]} of {response[5]}"
                f" profiles, call 0 read batch {batch[0]} of {batch[1]}"
            )
        if response[6] != done:
            raise LjxFormatError(f"call {k}: starts at profile {response[6]}, expected {done}")
        count = response[7]
        if len(data) - at < count * size:
            raise LjxFormatError(
                f"call {k}: truncated, {count} profiles need {count * size}"
                f" bytes, {len(data) - at} left"
            )
        block = np.frombuffer(data, dtype=np.uint8, count=count * size, offset=at)
        blocks.append(block.reshape(count, size))
        done, at, k = done + count, at + count * size, k + 1
        if at == len(data):
            break
        response, current, at = _read_call(data, at, k)
        if current != info:
            raise LjxFormatError(f"call {k}: profile info differs from call 0")
    if done != batch[1]:
        raise LjxFormatError(f"truncated batch: {done} of {batch[1]} profiles")
    if done == 0:
        raise LjxFormatError("the batch holds no profiles")
    profiles = np.concatenate(blocks)
    header = profiles[:, : _HEADER.size].copy().view("<u4")
    data_words = profiles[:, _HEADER.size : size - _FOOTER_SIZE].copy().view("<i4")
    return LjxBatch(
        x_start=info[3],
        x_pitch=info[4],
        height_raw=data_words[:, :points].astype(np.int32),
        trigger_count=header[:, 1].astype(np.uint32),
        encoder_count=header[:, 2].view("<i4").astype(np.int32),
        luminance=data_words[:, points:].astype(np.int32) if luminance else None,
        batch_no=batch[0],
    )


def encode_ljx_batch(batch: LjxBatch, *, profiles_per_read: int = MAX_PROFILES_PER_READ) -> bytes:
    """The batch dump the controller would deliver for ``batch`` (inverse of the reader)."""
    if not 1 <= profiles_per_read <= MAX_PROFILES_PER_READ:
        raise ValueError(f"profiles_per_read must lie in [1, {MAX_PROFILES_PER_READ}]")
    n, points = batch.height_raw.shape
    luminance = batch.luminance is not None
    info = _INFO.pack(1, int(luminance), points, batch.x_start, batch.x_pitch)
    out = bytearray()
    for top in range(0, n, profiles_per_read):
        count = min(profiles_per_read, n - top)
        out += _RESPONSE.pack(
            batch.batch_no, n, batch.batch_no, n, batch.batch_no, n, top, count, 1
        )
        out += info
        for i in range(top, top + count):
            out += _HEADER.pack(0, int(batch.trigger_count[i]), int(batch.encoder_count[i]))
            out += batch.height_raw[i].astype("<i4").tobytes()
            if batch.luminance is not None:
                out += batch.luminance[i].astype("<i4").tobytes()
            out += bytes(_FOOTER_SIZE)
    return bytes(out)


def ljx_height_map(
    batch: LjxBatch,
    *,
    pitch_v_mm: float,
    origin_v_mm: float,
    z_center_mm: float,
    z_range_mm: float,
    region_id: str,
    calibration_id: str,
    direction: int = 1,
    z_offset_mm: float = 0.0,
    u_offset_mm: float = 0.0,
    trigger_hz: float | None = None,
    first_trigger_s: float = 0.0,
) -> HeightMap:
    """``(N, P)`` height map of a decoded batch; rows in increasing v, columns in X order.

    Row ``i`` of acquisition is commanded at ``origin_v + i pitch_v`` for ``direction`` +1 and
    at ``origin_v + (N - 1 - i) pitch_v`` for -1 (stored flipped, see ``scan``). Column ``j`` is
    at ``u = u_offset_mm + (X start + j X pitch) 1e-5``. Valid heights outside the Z window
    become BELOW_RANGE / ABOVE_RANGE. With ``trigger_hz`` (internal trigger), ``row_time_s`` is
    ``first_trigger_s + (trigger count - first trigger count) / trigger_hz``, ready for
    ``sweep.synchronize_sweep`` once the robot's pose log is attached.
    """
    if direction not in (1, -1):
        raise ValueError(f"direction must be +1 or -1, got {direction}")
    raw = batch.height_raw
    meta = ScanMeta(
        pitch_u_mm=batch.x_pitch * UNIT_MM,
        pitch_v_mm=pitch_v_mm,
        origin_u_mm=u_offset_mm + batch.x_start * UNIT_MM,
        origin_v_mm=origin_v_mm,
        z_center_mm=z_center_mm,
        z_range_mm=z_range_mm,
        calibration_id=calibration_id,
        region_id=region_id,
        direction=direction,
    )
    w = z_offset_mm + raw.astype(np.float64) * UNIT_MM
    code = np.full(raw.shape, ReturnCode.VALID, dtype=np.uint8)
    code[w < meta.z_low_mm] = ReturnCode.BELOW_RANGE
    code[w > meta.z_high_mm] = ReturnCode.ABOVE_RANGE
    for value, reason in SPECIAL_VALUES.items():
        code[raw == value] = reason
    row_time = None
    if trigger_hz is not None:
        ticks = batch.trigger_count.astype(np.int64) - int(batch.trigger_count[0])
        row_time = first_trigger_s + ticks / trigger_hz
    order = slice(None) if direction == 1 else slice(None, None, -1)
    height = np.where(code == ReturnCode.VALID, w, np.nan)[order]
    return HeightMap(
        height=np.ascontiguousarray(height),
        code=np.ascontiguousarray(code[order]),
        meta=meta,
        row_time_s=None if row_time is None else row_time[order].copy(),
    )


def parse_ljx_batch(
    data: bytes,
    *,
    pitch_v_mm: float,
    origin_v_mm: float,
    z_center_mm: float,
    z_range_mm: float,
    region_id: str,
    calibration_id: str,
    direction: int = 1,
    z_offset_mm: float = 0.0,
    u_offset_mm: float = 0.0,
    trigger_hz: float | None = None,
    first_trigger_s: float = 0.0,
) -> HeightMap:
    """Height map of a batch dump: :func:`read_ljx_batch` then :func:`ljx_height_map`."""
    return ljx_height_map(
        read_ljx_batch(data),
        pitch_v_mm=pitch_v_mm,
        origin_v_mm=origin_v_mm,
        z_center_mm=z_center_mm,
        z_range_mm=z_range_mm,
        region_id=region_id,
        calibration_id=calibration_id,
        direction=direction,
        z_offset_mm=z_offset_mm,
        u_offset_mm=u_offset_mm,
        trigger_hz=trigger_hz,
        first_trigger_s=first_trigger_s,
    )
