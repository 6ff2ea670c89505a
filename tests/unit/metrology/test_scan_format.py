"""The public frame-scan format: lossless, deterministic, and strict about what it accepts."""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import asdict, replace

import numpy as np
import pytest

from app.domain.metrology.scan import (
    MISSING_RETURN_CODES,
    OUT_OF_WINDOW_CODES,
    HeightMap,
    ReturnCode,
    ScanFormatError,
    ScanMeta,
    is_missing,
    scan_from_bytes,
    scan_to_bytes,
)

META = ScanMeta(
    pitch_u_mm=0.025,
    pitch_v_mm=0.025,
    origin_u_mm=-2.0,
    origin_v_mm=-2.0,
    z_center_mm=-3.0,
    z_range_mm=8.5,
    calibration_id="cal-7",
    region_id="face_A",
)


def _scan(seed: int = 3) -> HeightMap:
    rng = np.random.default_rng(seed)
    height = 40.0 + rng.normal(0.0, 0.001, size=(30, 40))
    code = np.zeros(height.shape, dtype=np.uint8)
    code[rng.random(height.shape) < 0.1] = ReturnCode.NO_RETURN
    code[:3, :] = ReturnCode.BELOW_RANGE
    code[-2:, :5] = ReturnCode.ABOVE_RANGE
    height[code != ReturnCode.VALID] = np.nan
    return HeightMap(height=height, code=code, meta=META)


def _archive(members: dict[str, bytes]) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name, data in members.items():
            archive.writestr(name, data)
    return buffer.getvalue()


def _npy(array: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    np.lib.format.write_array(buffer, array)
    return buffer.getvalue()


def _v1_scan(meta: ScanMeta) -> dict[str, object]:
    fields = asdict(meta)
    del fields["direction"]  # version 1 predates it
    return fields


def _members(hm: HeightMap, **meta_overrides: object) -> dict[str, bytes]:
    document = {"format": "frame-scan", "format_version": 1, "scan": _v1_scan(hm.meta), "extra": {}}
    document.update(meta_overrides)
    return {
        "height.npy": _npy(hm.height),
        "code.npy": _npy(hm.code),
        "meta.json": json.dumps(document).encode(),
    }


def test_round_trip_is_bit_exact_and_keeps_extra_metadata() -> None:
    scan = _scan()
    extra = {"scan_id": "s-1", "timestamp": "2026-01-01T00:00:00Z", "pose": [1.0, 2.0]}
    decoded, decoded_extra = scan_from_bytes(scan_to_bytes(scan, extra))
    assert decoded.meta == scan.meta
    assert decoded_extra == extra
    np.testing.assert_array_equal(decoded.code, scan.code)
    assert decoded.height.tobytes() == scan.height.tobytes()


def test_encoding_is_deterministic_for_content_addressing() -> None:
    assert scan_to_bytes(_scan(), {"a": 1}) == scan_to_bytes(_scan(), {"a": 1})


def test_archive_is_a_plain_npz_for_offline_users() -> None:
    scan = _scan()
    with np.load(io.BytesIO(scan_to_bytes(scan, {"k": "v"})), allow_pickle=False) as npz:
        np.testing.assert_array_equal(npz["code"], scan.code)
        assert npz["height"].dtype == np.float64
        meta = json.loads(npz["meta.json"])
    assert meta["format"] == "frame-scan" and meta["format_version"] == 1
    assert meta["scan"]["region_id"] == "face_A" and meta["extra"] == {"k": "v"}


def test_rejects_bytes_that_are_not_an_archive() -> None:
    with pytest.raises(ScanFormatError, match="not a ZIP"):
        scan_from_bytes(b"definitely not a zip")


def test_names_the_missing_member() -> None:
    members = _members(_scan())
    del members["code.npy"]
    with pytest.raises(ScanFormatError, match="code.npy"):
        scan_from_bytes(_archive(members))


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"format": "other"}, "format must be"),
        ({"format_version": 3}, "unsupported format_version 3"),
        ({"scan": {"pitch_u_mm": 0.025}}, "scan.pitch_v_mm is missing"),
        ({"extra": [1, 2]}, "'extra' must be an object"),
    ],
)
def test_rejects_bad_metadata(overrides: dict[str, object], message: str) -> None:
    with pytest.raises(ScanFormatError, match=message):
        scan_from_bytes(_archive(_members(_scan(), **overrides)))


def test_rejects_non_numeric_and_non_positive_fields() -> None:
    bad_type = {**_v1_scan(META), "pitch_u_mm": "fine"}
    with pytest.raises(ScanFormatError, match="scan.pitch_u_mm must be a number"):
        scan_from_bytes(_archive(_members(_scan(), scan=bad_type)))
    bad_value = {**_v1_scan(META), "z_range_mm": 0.0}
    with pytest.raises(ScanFormatError, match="z_range_mm must be a positive"):
        scan_from_bytes(_archive(_members(_scan(), scan=bad_value)))


def test_rejects_mismatched_shapes_and_dtypes() -> None:
    scan = _scan()
    members = _members(scan)
    members["code.npy"] = _npy(scan.code[:-1])
    with pytest.raises(ScanFormatError, match="shape"):
        scan_from_bytes(_archive(members))
    members = _members(scan)
    members["height.npy"] = _npy(scan.height.astype(np.float32))
    with pytest.raises(ScanFormatError, match="float64"):
        scan_from_bytes(_archive(members))
    members = _members(scan)
    members["code.npy"] = _npy(scan.code.astype(np.int16))
    with pytest.raises(ScanFormatError, match="uint8"):
        scan_from_bytes(_archive(members))


def test_rejects_unknown_codes_and_heights_inconsistent_with_codes() -> None:
    scan = _scan()
    code = scan.code.copy()
    code[5, 5] = 9
    members = _members(scan)
    members["code.npy"] = _npy(code)
    with pytest.raises(ScanFormatError, match="not a ReturnCode"):
        scan_from_bytes(_archive(members))
    height = scan.height.copy()
    height[0, 0] = 1.0  # a height where the code says BELOW_RANGE
    members = _members(scan)
    members["height.npy"] = _npy(height)
    with pytest.raises(ScanFormatError, match="finite exactly where"):
        scan_from_bytes(_archive(members))


def test_height_map_checks_its_own_arrays() -> None:
    with pytest.raises(ValueError, match="differs from code shape"):
        HeightMap(np.zeros((2, 3)), np.zeros((3, 2), dtype=np.uint8), META)
    with pytest.raises(ValueError, match="float64"):
        HeightMap(np.zeros((2, 3), dtype=np.float32), np.zeros((2, 3), dtype=np.uint8), META)


def _timed(direction: int = -1) -> HeightMap:
    scan = _scan()
    code = scan.code.copy()
    code[4, 4:8] = [
        ReturnCode.ALARM,
        ReturnCode.INVALID,
        ReturnCode.DEAD_ZONE,
        ReturnCode.NOT_PROCESSED,
    ]
    height = np.where(code == ReturnCode.VALID, scan.height, np.nan)
    nv = scan.shape[0]
    rows = 0.1 + np.arange(nv)[::-1] / 4000.0  # a reverse sweep: times fall along +v
    poses = np.arange(60) / 250.0
    return HeightMap(
        height=height,
        code=code,
        meta=replace(META, direction=direction),
        row_time_s=rows,
        pose_time_s=poses,
        pose_v_mm=-2.0 + 0.1 * poses,
        v_axis_mm=META.origin_v_mm + 0.0251 * np.arange(nv),
    )


def test_version_2_round_trip_keeps_timing_direction_and_device_codes() -> None:
    scan = _timed()
    data = scan_to_bytes(scan, {"k": 1})
    decoded, extra = scan_from_bytes(data)
    assert decoded.meta == scan.meta and decoded.meta.direction == -1 and extra == {"k": 1}
    np.testing.assert_array_equal(decoded.code, scan.code)
    assert decoded.height.tobytes() == scan.height.tobytes()
    for name in ("row_time_s", "pose_time_s", "pose_v_mm", "v_axis_mm"):
        assert getattr(decoded, name).tobytes() == getattr(scan, name).tobytes()
    np.testing.assert_array_equal(decoded.v_coords(), scan.v_axis_mm)
    assert data == scan_to_bytes(_timed(), {"k": 1})
    with np.load(io.BytesIO(data), allow_pickle=False) as npz:
        assert json.loads(npz["meta.json"])["format_version"] == 2
        assert npz["pose_v_mm"].shape == (60,)


def test_writer_uses_version_1_when_the_map_needs_nothing_newer() -> None:
    def version(hm: HeightMap) -> int:
        with zipfile.ZipFile(io.BytesIO(scan_to_bytes(hm))) as archive:
            return int(json.loads(archive.read("meta.json"))["format_version"])

    plain = _scan()
    assert version(plain) == 1
    assert version(replace(plain, meta=replace(META, direction=-1))) == 2
    assert version(replace(plain, row_time_s=np.zeros(plain.shape[0]))) == 2
    code = plain.code.copy()
    code[0, 0] = ReturnCode.DEAD_ZONE
    assert version(replace(plain, code=code)) == 2


def test_reads_a_version_1_file_as_a_forward_sweep_on_the_commanded_grid() -> None:
    decoded, _ = scan_from_bytes(_archive(_members(_scan())))
    assert decoded.meta.direction == 1 and decoded.row_time_s is None
    np.testing.assert_array_equal(decoded.v_coords(), decoded.commanded_v_coords())


def test_version_1_knows_only_the_first_four_codes() -> None:
    code = _scan().code.copy()
    code[1, 1] = ReturnCode.INVALID
    members = _members(_scan())
    members["code.npy"] = _npy(code)
    with pytest.raises(ScanFormatError, match="not a ReturnCode of format_version 1"):
        scan_from_bytes(_archive(members))


def _v2_members(hm: HeightMap, **arrays: np.ndarray) -> dict[str, bytes]:
    document = {"format": "frame-scan", "format_version": 2, "scan": asdict(hm.meta), "extra": {}}
    members = {
        "height.npy": _npy(hm.height),
        "code.npy": _npy(hm.code),
        "meta.json": json.dumps(document).encode(),
    }
    members.update({f"{name}.npy": _npy(array) for name, array in arrays.items()})
    return members


@pytest.mark.parametrize(
    ("arrays", "message"),
    [
        ({"pose_time_s": np.arange(5.0)}, "pose_time_s and pose_v_mm must be given together"),
        ({"row_time_s": np.zeros(29)}, r"row_time_s must have shape \(30,\)"),
        ({"row_time_s": np.zeros(30, dtype=np.float32)}, "row_time_s.npy: must be a 1-D"),
        ({"v_axis_mm": np.zeros(30)}, "v_axis_mm must be strictly increasing"),
        ({"pose_time_s": np.zeros(5), "pose_v_mm": np.zeros(5)}, "strictly increasing times"),
        ({"row_time_s": np.full(30, np.nan)}, "row_time_s must be finite"),
    ],
)
def test_rejects_inconsistent_sweep_timing(arrays: dict[str, np.ndarray], message: str) -> None:
    with pytest.raises(ScanFormatError, match=message):
        scan_from_bytes(_archive(_v2_members(_scan(), **arrays)))


@pytest.mark.parametrize(
    ("direction", "message"),
    [
        (None, "scan.direction is missing"),
        ("up", "scan.direction must be an integer"),
        (2, "direction must be -1, 0 or 1"),
    ],
)
def test_version_2_requires_a_valid_direction(direction: object, message: str) -> None:
    fields = asdict(META)
    if direction is None:
        del fields["direction"]
    else:
        fields["direction"] = direction
    members = _v2_members(_scan())
    document = {"format": "frame-scan", "format_version": 2, "scan": fields, "extra": {}}
    members["meta.json"] = json.dumps(document).encode()
    with pytest.raises(ScanFormatError, match=message):
        scan_from_bytes(_archive(members))


def test_missing_return_codes_are_every_no_return_reason_but_not_clipping() -> None:
    codes = np.arange(8, dtype=np.uint8)
    np.testing.assert_array_equal(
        is_missing(codes), [False, True, False, False, True, True, True, True]
    )
    assert MISSING_RETURN_CODES.isdisjoint(OUT_OF_WINDOW_CODES)
