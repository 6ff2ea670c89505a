"""Adversarial scans: `scan_from_bytes` decodes a valid map or raises ScanFormatError, and the
measurement pipeline turns any decoded map into evidence or a ValueError.

Archives are fuzzed member by member (dtype, shape, NaN and inf where codes say VALID, meta.json
fields replaced or missing, members dropped, bytes truncated); maps for the pipeline are all-NaN,
one pixel, constant, noisy, huge-valued, or a simulated scan of the cube's bolt face with
dropouts and spikes, at pitches from 5 µm to 5 mm, swept once or both ways. The measurement
of face_A must come back with a record per requirement, and an admissible record with a finite
value. A declared size must be checked against the bytes that are there before anything is
allocated: tracemalloc sees numpy's allocations, so the test bounds the peak.

As in test_properties.py, each input the code once did not survive has a test of its own.
`FRAME_FUZZ_EXAMPLES` sets the examples per property.
"""

from __future__ import annotations

import io
import json
import math
import os
import tracemalloc
import warnings
import zipfile
from dataclasses import replace
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from app.domain.episode.measurement import initial_plan, measure_scan
from app.domain.metrology.model import RegionMeasurement
from app.domain.metrology.scan import (
    HeightMap,
    ReturnCode,
    ScanFormatError,
    ScanMeta,
    scan_from_bytes,
    scan_to_bytes,
)
from app.sim.asbuilt import FaceAsBuilt, HoleAsBuilt
from app.sim.profiler import Placement, ProfilerModel, simulate_scan
from tests.factories import cube_index

EXAMPLES = int(os.environ.get("FRAME_FUZZ_EXAMPLES", "40"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, database=None, print_blob=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
IX = cube_index()
REGION = "face_A"
REQUIREMENTS = tuple(r.id for r in IX.spec.requirements if r.region == REGION)
META = ScanMeta(pitch_u_mm=0.1, pitch_v_mm=0.1, origin_u_mm=-2.0, origin_v_mm=-2.0,
                z_center_mm=-3.0, z_range_mm=8.5, calibration_id="fuzz", region_id=REGION)


def bolt_face_scan() -> HeightMap:
    """A simulated scan of the cube's face_A as the episode plans it."""
    holes = tuple(HoleAsBuilt(f.id, f.center_u_mm or 0.0, f.center_v_mm or 0.0,
                              f.diameter_mm or 0.0, f.depth_mm)
                  for f in IX.spec.features if f.region == REGION)
    face = FaceAsBuilt(REGION, 40.0, 40.0, holes, flatness_bow_mm=0.005)
    return simulate_scan(face, Placement(du_mm=0.2, dv_mm=-0.1), initial_plan(IX, REGION,
                         REQUIREMENTS), ProfilerModel(), np.random.default_rng(3))


BASE = bolt_face_scan()


def npy(array: np.ndarray) -> bytes:
    """An array as .npy bytes, any dtype (object arrays would need pickle, so none here)."""
    buffer = io.BytesIO()
    np.lib.format.write_array(buffer, array, allow_pickle=False)
    return buffer.getvalue()


def npy_header(shape: tuple[int, ...], descr: str = "<f8") -> bytes:
    """Only the .npy header of an array of `shape`: the data is simply not there."""
    buffer = io.BytesIO()
    np.lib.format.write_array_header_1_0(buffer, {"descr": descr, "fortran_order": False,
                                                   "shape": shape})
    return buffer.getvalue()


def archive(members: dict[str, bytes]) -> bytes:
    """A ZIP of the given members."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in members.items():
            z.writestr(name, data)
    return buffer.getvalue()


def meta_document(version: int = 2) -> dict[str, Any]:
    """meta.json of META in a given format version."""
    scan = {k: getattr(META, k) for k in ("pitch_u_mm", "pitch_v_mm", "origin_u_mm",
                                          "origin_v_mm", "z_center_mm", "z_range_mm",
                                          "calibration_id", "region_id", "direction")}
    if version == 1:
        del scan["direction"]
    return {"format": "frame-scan", "format_version": version, "scan": scan, "extra": {}}


def assert_decoded_or_refused(data: bytes) -> None:
    """Either a map that keeps every promise of the format, or ScanFormatError with a message."""
    try:
        hm, extra = scan_from_bytes(data)
    except ScanFormatError as exc:
        assert str(exc)
        event("refused: " + str(exc).split(":")[0])
        return
    event("decoded")
    assert hm.height.dtype == np.float64 and hm.code.dtype == np.uint8
    assert hm.height.ndim == 2 and hm.height.shape == hm.code.shape
    assert np.array_equal(np.isfinite(hm.height), hm.code == ReturnCode.VALID)
    assert isinstance(extra, dict)
    assert all(math.isfinite(v) for v in (hm.meta.pitch_u_mm, hm.meta.origin_v_mm,
                                          hm.meta.z_center_mm))


@FUZZ
@given(st.binary(max_size=512) | st.binary(max_size=256).map(lambda b: b"PK\x03\x04" + b))
def test_arbitrary_bytes_are_refused_with_a_scan_format_error(data: bytes) -> None:
    with pytest.raises(ScanFormatError):
        scan_from_bytes(data)


TIMING = ["row_time_s", "pose_time_s", "pose_v_mm", "v_axis_mm"]
DTYPES = st.sampled_from(["<f8", ">f8", "<f4", "<i8", "|u1", "|b1", "<c16", "<U3"])
SHAPES = hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=5)
META_VALUES = st.one_of(st.none(), st.booleans(), st.integers(-(2**66), 2**66), st.floats(),
                        st.text(max_size=8), st.lists(st.integers(), max_size=2))


DAMAGE = ["none", "height", "code", "meta", "timing", "missing", "truncated"]


@st.composite
def fuzzed_archives(draw: st.DrawFn) -> bytes:
    """A frame-scan archive of a random grid, intact or damaged in one of its parts."""
    damage = draw(st.sampled_from(DAMAGE))
    shape = draw(hnp.array_shapes(min_dims=2, max_dims=2, min_side=0, max_side=6))
    code = draw(hnp.arrays(np.uint8, shape, elements=st.sampled_from([0, 0, 0, 1, 2, 5, 7, 9])))
    finite = draw(hnp.arrays(np.float64, shape, elements=st.floats(-1e6, 1e6)))
    height = np.where(code == 0, finite, np.nan)
    doc = meta_document(draw(st.sampled_from([1, 2])))
    if damage == "height":
        height = draw(hnp.arrays(DTYPES, draw(SHAPES | st.just(shape))))
    elif damage == "code":
        code = draw(hnp.arrays(DTYPES, draw(SHAPES | st.just(shape))))
    elif damage == "meta":
        for _ in range(draw(st.integers(1, 3))):
            field = draw(st.sampled_from([*doc["scan"], "format_version", "format", "extra"]))
            target = doc if field in ("format_version", "format", "extra") else doc["scan"]
            if draw(st.booleans()):
                target[field] = draw(META_VALUES)
            else:
                target.pop(field, None)
    members = {"height.npy": npy(height), "code.npy": npy(code),
               "meta.json": json.dumps(doc).encode()}
    if damage == "timing":
        nv = shape[0]
        for name in draw(st.sets(st.sampled_from(TIMING), min_size=1)):
            members[f"{name}.npy"] = npy(draw(hnp.arrays(DTYPES, st.just((nv,)) | SHAPES)))
    if damage == "missing":
        del members[draw(st.sampled_from(sorted(members)))]
    data = archive(members)
    if damage == "truncated":
        data = data[: draw(st.integers(0, len(data) - 1))]
    return data


@FUZZ
@given(fuzzed_archives())
def test_a_fuzzed_archive_decodes_to_a_valid_map_or_is_refused(data: bytes) -> None:
    assert_decoded_or_refused(data)


def assert_measured(scans: list[HeightMap]) -> None:
    """Through the bytes and the pipeline: a record per requirement, or a ValueError."""
    decoded = [scan_from_bytes(scan_to_bytes(hm))[0] for hm in scans]
    with warnings.catch_warnings():
        # numpy's overflow and invalid-value warnings on extreme values are not errors here
        warnings.simplefilter("ignore", RuntimeWarning)
        try:
            result = measure_scan(IX, decoded, REGION, REQUIREMENTS)
        except ValueError as exc:
            assert str(exc)
            event(f"refused: {type(exc).__name__}")
            return
    event(f"measured: {sum(m.admissible for m in result.measurements)} admissible")
    assert isinstance(result, RegionMeasurement) and result.region_id == REGION
    assert [m.requirement_id for m in result.measurements] == list(REQUIREMENTS)
    for m in result.measurements:
        assert not m.admissible or (m.value_mm is not None and math.isfinite(m.value_mm)), m


@st.composite
def synthetic_maps(draw: st.DrawFn) -> HeightMap:
    """A map of face_A that is all NaN, one pixel, constant, noise or huge, at a random grid."""
    fill = draw(st.sampled_from(["nan", "constant", "noise", "huge"]))
    nv, nu = draw(st.integers(1, 60)), draw(st.integers(1, 60))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    values = {"nan": np.full((nv, nu), np.nan), "constant": np.full((nv, nu), -0.01),
              "noise": rng.normal(0, 3, (nv, nu)), "huge": np.full((nv, nu), 1e300)}[fill]
    code = np.where(np.isfinite(values), ReturnCode.VALID, ReturnCode.NO_RETURN).astype(np.uint8)
    meta = replace(META, pitch_u_mm=draw(st.floats(0.005, 5.0)),
                   pitch_v_mm=draw(st.floats(0.005, 5.0)),
                   origin_u_mm=draw(st.floats(-100, 100)), origin_v_mm=draw(st.floats(-100, 100)))
    return HeightMap(values, code, meta)


@FUZZ
@given(synthetic_maps(), st.booleans())
def test_a_degenerate_map_measures_to_evidence_or_a_value_error(hm: HeightMap,
                                                               two_sweeps: bool) -> None:
    scans = [hm]
    if two_sweeps:
        scans.append(replace(hm, meta=replace(hm.meta, direction=-1)))
    assert_measured(scans)


def test_the_undamaged_bolt_face_scan_is_admissible_throughout() -> None:
    hm = scan_from_bytes(scan_to_bytes(BASE))[0]
    assert measure_scan(IX, [hm], REGION, REQUIREMENTS).admissible


@st.composite
def damaged_bolt_faces(draw: st.DrawFn) -> HeightMap:
    """The simulated bolt-face scan with dropout rectangles and random spikes."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    height, code = BASE.height.copy(), BASE.code.copy()
    nv, nu = height.shape
    for _ in range(draw(st.integers(0, 4))):
        i, j = draw(st.integers(0, nv - 1)), draw(st.integers(0, nu - 1))
        di, dj = draw(st.integers(1, nv)), draw(st.integers(1, nu))
        code[i:i + di, j:j + dj] = draw(st.sampled_from([1, 2, 3, 5]))
    spikes = rng.random(height.shape) < draw(st.sampled_from([0.0, 0.001, 0.05]))
    height = np.where(spikes, rng.normal(0, 50, height.shape), height)
    height = np.where(code == ReturnCode.VALID, np.nan_to_num(height), np.nan)
    return HeightMap(height, code, BASE.meta)


# a full-resolution face is 3 M points, ~0.8 s an example: an eighth of the examples
@settings(FUZZ, max_examples=max(4, EXAMPLES // 8))
@given(damaged_bolt_faces())
def test_a_damaged_bolt_face_scan_measures_to_evidence_or_a_value_error(hm: HeightMap) -> None:
    assert_measured([hm])


def test_a_map_without_columns_is_refused() -> None:
    # once accepted, it crashed the measurement (footprint_truncated indexed an empty u axis)
    with pytest.raises(ValueError, match="at least one row and one column"):
        HeightMap(np.zeros((5, 0)), np.zeros((5, 0), np.uint8), META)


@pytest.mark.parametrize("pitch", [1e-300, 1e-5, 50.0])
def test_a_pitch_no_profiler_samples_at_is_refused(pitch: float) -> None:
    # at 1e-300 mm the pixel area underflowed to 0 and reconstruct_scene divided by it
    with pytest.raises(ValueError, match="outside the"):
        replace(META, pitch_u_mm=pitch)


def declared_only(shape: tuple[int, int]) -> bytes:
    """An archive whose members declare `shape` and carry 64 bytes of data."""
    return archive({"height.npy": npy_header(shape) + bytes(64),
                    "code.npy": npy_header(shape, "|u1") + bytes(64),
                    "meta.json": json.dumps(meta_document()).encode()})


def test_a_declared_hundred_million_point_scan_is_refused_before_allocating() -> None:
    tracemalloc.start()
    try:
        with pytest.raises(ScanFormatError):
            scan_from_bytes(declared_only((10_000, 10_000)))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 16e6, f"peak allocation {peak / 1e6:.0f} MB for a 1 kB archive"


def test_a_declared_shape_beyond_memory_is_a_scan_format_error() -> None:
    with pytest.raises(ScanFormatError):
        scan_from_bytes(declared_only((10**6, 10**6)))
