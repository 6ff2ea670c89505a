"""LJ-X8000 batch import: the controller's byte layout, special values and header geometry."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from app.domain.metrology.ljx import (
    LjxBatch,
    LjxFormatError,
    encode_ljx_batch,
    ljx_height_map,
    parse_ljx_batch,
    read_ljx_batch,
)
from app.domain.metrology.scan import ReturnCode, is_missing

ALARM, INVALID, DEAD_ZONE, NOT_PROCESSED = -0x80000000, -0x7FFFFFFF, -0x7FFFFFFE, -0x7FFFFFFD
KW = {
    "pitch_v_mm": 0.025,
    "origin_v_mm": -1.0,
    "z_center_mm": 0.0,
    "z_range_mm": 4.25,
    "region_id": "face_A",
    "calibration_id": "cal-3",
}


def _batch(n: int = 20, points: int = 64, *, luminance: bool = True) -> LjxBatch:
    rng = np.random.default_rng(0)
    raw = rng.integers(-150_000, 150_000, (n, points)).astype(np.int32)  # ±1.5 mm
    raw[-1, :4] = [ALARM, INVALID, DEAD_ZONE, NOT_PROCESSED]
    raw[0, -1] = -0x7FFFFFFC  # the smallest regular value: a (far below range) height
    lum = rng.integers(0, 1024, (n, points)).astype(np.int32) if luminance else None
    return LjxBatch(
        x_start=-80_000,
        x_pitch=2_500,
        height_raw=raw,
        trigger_count=(1000 + 2 * np.arange(n)).astype(np.uint32),
        encoder_count=(-5 * np.arange(n)).astype(np.int32),
        luminance=lum,
        batch_no=7,
    )


def test_round_trip_keeps_every_word_of_the_batch_across_calls() -> None:
    batch = _batch()
    decoded = read_ljx_batch(encode_ljx_batch(batch, profiles_per_read=6))  # 4 calls
    np.testing.assert_array_equal(decoded.height_raw, batch.height_raw)
    assert decoded.luminance is not None and batch.luminance is not None
    np.testing.assert_array_equal(decoded.luminance, batch.luminance)
    np.testing.assert_array_equal(decoded.trigger_count, batch.trigger_count)
    np.testing.assert_array_equal(decoded.encoder_count, batch.encoder_count)
    assert (decoded.x_start, decoded.x_pitch, decoded.batch_no) == (-80_000, 2_500, 7)


def test_each_special_value_keeps_its_own_reason_and_heights_are_in_hundredths_of_um() -> None:
    batch = _batch()
    hm = parse_ljx_batch(encode_ljx_batch(batch), **KW)
    np.testing.assert_array_equal(
        hm.code[-1, :4],
        [ReturnCode.ALARM, ReturnCode.INVALID, ReturnCode.DEAD_ZONE, ReturnCode.NOT_PROCESSED],
    )
    assert is_missing(hm.code[-1, :4]).all()
    assert hm.code[0, -1] == ReturnCode.BELOW_RANGE
    valid = hm.code == ReturnCode.VALID
    assert valid.sum() == batch.height_raw.size - 5
    np.testing.assert_array_equal(hm.height[valid], batch.height_raw[valid] * 1e-5)
    assert np.all(np.isnan(hm.height[~valid]))


def test_column_geometry_comes_from_the_profile_info_block() -> None:
    for start, pitch in ((-80_000, 2_500), (123_456, 5_000)):
        batch = _batch(n=3, points=8, luminance=False)
        batch = LjxBatch(start, pitch, batch.height_raw, batch.trigger_count, batch.encoder_count)
        hm = parse_ljx_batch(encode_ljx_batch(batch), **KW, u_offset_mm=2.0)
        assert hm.meta.pitch_u_mm == pytest.approx(pitch * 1e-5)
        np.testing.assert_allclose(hm.u_coords(), 2.0 + (start + pitch * np.arange(8)) * 1e-5)


def test_the_byte_layout_is_the_controllers() -> None:
    # One call, one profile of 2 points, luminance on: packed by hand from the LJX8_IF structs.
    response = struct.pack("<7I2B2x", 9, 1, 9, 1, 9, 1, 0, 1, 1)
    info = struct.pack("<BBBBHBBii", 1, 0, 1, 0, 2, 0, 0, -40_000, 2_500)
    header = struct.pack("<6I", 0, 77, 2**32 - 3, 0, 0, 0)  # encoder count -3
    data = struct.pack("<4i", 12_345, INVALID, 800, 900) + struct.pack("<I", 0)
    decoded = read_ljx_batch(response + info + header + data)
    assert (decoded.x_start, decoded.x_pitch, decoded.batch_no) == (-40_000, 2_500, 9)
    assert decoded.trigger_count[0] == 77 and decoded.encoder_count[0] == -3
    np.testing.assert_array_equal(decoded.height_raw, [[12_345, INVALID]])
    assert decoded.luminance is not None
    np.testing.assert_array_equal(decoded.luminance, [[800, 900]])
    assert encode_ljx_batch(decoded) == response + info + header + data


def test_the_z_window_clips_and_the_calibration_offset_applies() -> None:
    batch = _batch(n=2, points=4, luminance=False)
    raw = np.array([[-300_000, 0, 300_000], [100_000] * 3], dtype=np.int32)
    batch = LjxBatch(0, 2_500, raw, batch.trigger_count, batch.encoder_count)
    hm = parse_ljx_batch(encode_ljx_batch(batch), **KW, z_offset_mm=-0.5)
    np.testing.assert_array_equal(
        hm.code[0], [ReturnCode.BELOW_RANGE, ReturnCode.VALID, ReturnCode.ABOVE_RANGE]
    )
    np.testing.assert_allclose(hm.height[1], 0.5)


def test_a_reverse_sweep_is_stored_in_increasing_v_with_trigger_times() -> None:
    batch = _batch(n=5, points=4, luminance=False)
    hm = ljx_height_map(batch, **KW, direction=-1, trigger_hz=2000.0, first_trigger_s=0.1)
    forward = ljx_height_map(batch, **KW)
    assert hm.meta.direction == -1 and hm.code[0, 0] == ReturnCode.ALARM
    np.testing.assert_array_equal(hm.code, forward.code[::-1])
    np.testing.assert_array_equal(hm.height, forward.height[::-1])
    assert hm.row_time_s is not None
    np.testing.assert_allclose(hm.row_time_s, 0.1 + np.arange(5)[::-1] * 2 / 2000.0)


def _call(batch: LjxBatch, index: int, per_read: int) -> tuple[int, int]:
    """Byte span of call ``index`` in the dump of ``batch``."""
    points = batch.height_raw.shape[1]
    size = 24 + 4 * points * (2 if batch.luminance is not None else 1) + 4
    start = 0
    for k in range(index):
        start += 48 + size * min(per_read, len(batch.height_raw) - k * per_read)
    count = min(per_read, len(batch.height_raw) - index * per_read)
    return start, start + 48 + size * count


def test_malformed_batches_are_rejected_with_the_reason() -> None:
    batch = _batch()
    data = encode_ljx_batch(batch, profiles_per_read=6)
    second = _call(batch, 1, 6)
    cases = [
        (b"", "empty batch dump"),
        (data[:40], "truncated response/profile-info"),
        (data[:-10], "call 3: truncated, 2 profiles need"),
        (data[: _call(batch, 3, 6)[0]], "truncated batch: 18 of 20 profiles"),
        (data + b"\x00" * 7, "call 4 at byte"),
        (data[: second[0]] + data[second[1] :], "call 1: starts at profile 12, expected 6"),
    ]
    tampered = bytearray(data)
    tampered[second[0] + 32 + 12 : second[0] + 32 + 16] = struct.pack("<i", 5_000)
    cases.append((bytes(tampered), "call 1: profile info differs"))
    tampered = bytearray(data)
    tampered[second[0] + 16 : second[0] + 20] = struct.pack("<I", 8)
    cases.append((bytes(tampered), "call 1: reads batch 8"))
    for offset, value, message in (
        (44, struct.pack("<i", 0), "X pitch 0"),
        (32, b"\x02", "profile count 2"),
        (34, b"\x05", "luminance flag 5"),
        (36, b"\x00\x00", "profile data count is 0"),
    ):
        tampered = bytearray(data)
        tampered[offset : offset + len(value)] = value
        cases.append((bytes(tampered), message))
    for bad, message in cases:
        with pytest.raises(LjxFormatError, match=message):
            read_ljx_batch(bad)
