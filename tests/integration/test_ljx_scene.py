"""The fake LJ-X8000 library taking its profiles from a scene server (tests/fakes/ljx_scene.py).

The adapter (app/cell/ljx.py) is driven as the cell's profiler drives it and the scene answers
with words that name what it was asked: column 0 is the trigger time it rendered (µs since the
scene was made), the other columns the profile X it was given (0.01 µm). So every row the
adapter returns shows which instant it was rendered for, and the row time the adapter computes
(``first_trigger_s`` + trigger count / f, as ``CellProfiler`` does) must match it: the bound is
2 ms, and the adapter can only be late (a profile arrives after its trigger).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from app.cell.config import ProfilerDevice
from app.cell.devices import DeviceFault
from app.cell.ljx import LjxProfiler, TimedLjxBatch
from app.domain.metrology.ljx import LjxBatch, ljx_height_map
from app.domain.metrology.scan import ReturnCode
from app.processes import free_port
from tests.fakes.ljx import build_fake_ljx, serve_fake_ljx
from tests.fakes.ljx_scene import LjxSceneServer, raw_words

POINTS, X_START, X_PITCH = 400, -500_000, 2_500         # 0.01 µm: X from -5 mm, 25 µm pitch
F_S = 4000.0                                              # the planner's usual choice
PER_CALLBACK = 40                                         # the adapter's default at 4 kHz


class ClockScene:
    """Words naming the request: µs since `epoch` in column 0, the point's X elsewhere; the
    encoder count is the trigger time in ms since `epoch`."""

    def __init__(self, delay_s: float = 0.0) -> None:
        self.epoch = time.monotonic()
        self.delay_s = delay_s
        self.calls: list[tuple[np.ndarray, np.ndarray, float, float]] = []
        self.answered: list[float] = []          # when each answer was ready (monotonic)
        self.lock = threading.Lock()

    def encoder_counts(self, times_s: np.ndarray) -> np.ndarray:
        """(K,) int32: ms since `epoch`."""
        return np.floor((times_s - self.epoch) * 1e3).astype(np.int32)

    def profiles(self, times_s: np.ndarray, x_mm: np.ndarray, z_center_mm: float,
                 z_range_mm: float) -> np.ndarray:
        """(K, P) int32 words for the request (see the class docstring)."""
        with self.lock:
            self.calls.append((times_s, x_mm, z_center_mm, z_range_mm))
        time.sleep(self.delay_s)
        with self.lock:
            self.answered.append(time.monotonic())
        words = np.repeat(np.rint(x_mm / 1e-5)[None, :], len(times_s), axis=0)
        words[:, 0] = np.rint((times_s - self.epoch) * 1e6)
        return words.astype(np.int32)

    def rendered_s(self, height_raw: np.ndarray) -> np.ndarray:
        """The trigger time each row was rendered for (s, monotonic)."""
        return self.epoch + height_raw[:, 0].astype(np.float64) * 1e-6

    def asked_s(self) -> np.ndarray:
        """Every trigger time asked for, in order."""
        with self.lock:
            return np.concatenate([c[0] for c in self.calls])


class FailingScene:
    """A scene whose renderer breaks."""

    def encoder_counts(self, times_s: np.ndarray) -> np.ndarray:
        """Never asked: the renderer fails first."""
        return np.zeros(len(times_s), dtype=np.int32)

    def profiles(self, times_s: np.ndarray, x_mm: np.ndarray, z_center_mm: float,
                 z_range_mm: float) -> np.ndarray:
        """Always raises."""
        raise RuntimeError("the renderer broke")


@pytest.fixture(scope="module")
def library(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The fake compiled as a shared library."""
    return build_fake_ljx(tmp_path_factory.mktemp("ljx"))


@pytest.fixture
def scene() -> ClockScene:
    """A prompt clock scene."""
    return ClockScene()


@pytest.fixture
def server(scene: ClockScene) -> Iterator[LjxSceneServer]:
    """The clock scene served on loopback."""
    with LjxSceneServer(scene) as s:
        yield s


def _device(library: Path, env: pytest.MonkeyPatch, scene: str) -> ProfilerDevice:
    port = free_port()
    serve_fake_ljx(env, port, points=POINTS, x_start=X_START, x_pitch=X_PITCH, scene=scene)
    return ProfilerDevice(backend="ljx8000", library_path=library, host="127.0.0.1",
                          command_port=port, high_speed_port=free_port(), timeout_ms=2000)


@pytest.fixture
def profiler(library: Path, server: LjxSceneServer,
             monkeypatch: pytest.MonkeyPatch) -> Iterator[LjxProfiler]:
    """An open profiler on the scene, a 4.25 mm window at device Z -1.5 mm, 4 kHz."""
    with LjxProfiler("profiler", _device(library, monkeypatch, server.endpoint)) as p:
        p.configure(z_center_mm=-1.5, z_range_mm=4.25, frequency_hz=F_S)
        yield p


def _sweep(profiler: LjxProfiler, seconds: float) -> TimedLjxBatch:
    profiler.start_high_speed()
    time.sleep(seconds)
    return profiler.stop_high_speed()


def assert_rows_are_the_scene_at_consecutive_triggers(batch: TimedLjxBatch,
                                                      scene: ClockScene, f_s: float) -> None:
    """Every row is the scene at its own trigger: one trigger period apart on the controller's
    clock, and the header's encoder count is the scene's for that same instant."""
    rendered = scene.rendered_s(batch.height_raw)
    assert np.array_equal(np.diff(batch.trigger_count), np.ones(len(rendered) - 1))
    np.testing.assert_allclose(np.diff(rendered), 1.0 / f_s, atol=1e-6)
    assert np.array_equal(batch.encoder_count, scene.encoder_counts(rendered))
    hm = ljx_height_map(batch, pitch_v_mm=0.025, origin_v_mm=0.0, z_center_mm=-1.5,
                        z_range_mm=4.25, region_id="top", calibration_id="cal-1",
                        trigger_hz=f_s, first_trigger_s=float(rendered[0]))
    assert hm.row_time_s is not None
    np.testing.assert_allclose(hm.row_time_s, rendered, atol=1e-6)


@pytest.mark.parametrize("f_s", [F_S, 1000.0])
def test_every_streamed_profile_is_the_scene_at_the_time_the_adapter_gives_it(
        profiler: LjxProfiler, server: LjxSceneServer, scene: ClockScene, f_s: float) -> None:
    profiler.configure(z_center_mm=-1.5, z_range_mm=4.25, frequency_hz=f_s)
    per_callback = int(f_s // 100)
    batch = _sweep(profiler, 0.3)
    n = len(batch.trigger_count)
    assert n >= 0.15 * f_s and n % per_callback == 0          # ~0.28 s of triggers
    assert np.array_equal(batch.trigger_count, np.arange(1, n + 1))
    rendered = scene.rendered_s(batch.height_raw)
    assert_rows_are_the_scene_at_consecutive_triggers(batch, scene, f_s)
    x = X_START + X_PITCH * np.arange(1, POINTS)
    assert np.array_equal(batch.height_raw[:, 1:], np.broadcast_to(x, (n, POINTS - 1)))
    # one request per callback group (the last may be in flight at the stop), each asked once
    asked = scene.asked_s()
    assert server.requests == len(scene.calls)
    assert len(scene.calls) in (n // per_callback, n // per_callback + 1)
    assert all(len(c[0]) == per_callback for c in scene.calls)
    np.testing.assert_allclose(asked[:n], rendered, atol=1e-6)
    assert np.all(np.diff(asked) > 0)
    np.testing.assert_allclose(scene.calls[0][1], (X_START + X_PITCH * np.arange(POINTS)) * 1e-5)


def test_a_scene_slower_than_the_stream_delays_callbacks_but_not_the_rows_timing(
        library: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # 13 ms per 40-profile group, a group every 10 ms: the callbacks fall ever further behind
    # the triggers, and the rows are still the scene at consecutive triggers
    slow = ClockScene(delay_s=0.013)
    with LjxSceneServer(slow) as server, \
            LjxProfiler("profiler", _device(library, monkeypatch, server.endpoint)) as p:
        p.configure(z_center_mm=-1.5, z_range_mm=4.25, frequency_hz=F_S)
        batch = _sweep(p, 0.25)
    rendered = slow.rendered_s(batch.height_raw)
    groups = batch.host_time_s[::PER_CALLBACK]
    due = rendered[PER_CALLBACK - 1::PER_CALLBACK]           # each group's last trigger
    assert groups[-1] - due[-1] > 0.02                        # the stream fell behind
    assert_rows_are_the_scene_at_consecutive_triggers(batch, slow, F_S)


def test_the_stop_still_delivers_every_group_measured_before_it(
        library: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # 20 ms per 10 ms group: at the stop half the measured groups are still being rendered
    slow = ClockScene(delay_s=0.02)
    with LjxSceneServer(slow) as server, \
            LjxProfiler("profiler", _device(library, monkeypatch, server.endpoint)) as p:
        p.configure(z_center_mm=-1.5, z_range_mm=4.25, frequency_hz=F_S)
        p.start_high_speed()
        time.sleep(0.3)
        stop_at = time.monotonic()
        batch = p.stop_high_speed()
        stopped = time.monotonic()
    rendered = slow.rendered_s(batch.height_raw)
    measured = (stop_at - rendered[0]) * F_S             # profiles triggered before the stop
    assert len(rendered) > 0.9 * measured                 # not the ~half rendered by then
    assert rendered[-1] <= stop_at                        # nothing triggered after it
    # the stop waited for the backlog: groups were still rendered after it was asked for
    assert any(stop_at < t <= stopped for t in slow.answered)


def test_the_window_the_adapter_configured_reaches_the_scene(
        profiler: LjxProfiler, scene: ClockScene) -> None:
    # the plan's centre w = 8 mm with device Z = 0 at w = 10 mm: device Z -2 mm
    profiler.configure(z_center_mm=8.0, z_range_mm=8.5, frequency_hz=20, z_offset_mm=10.0)
    started = time.monotonic()
    batch = profiler.acquire_batch(5)
    windows = {(round(c[2], 6), round(c[3], 6)) for c in scene.calls}
    assert windows == {(-2.0, 8.5)}
    # a batch is rendered too: row i triggered (i + 1) / f after StartMeasure, which came
    # after `started`
    rendered = scene.rendered_s(batch.height_raw)
    np.testing.assert_allclose(np.diff(rendered), 1.0 / 20, atol=1e-6)
    assert rendered[0] - 1.0 / 20 > started
    assert np.array_equal(batch.encoder_count, scene.encoder_counts(rendered))
    profiler.configure(z_center_mm=0.5, z_range_mm=4.25, frequency_hz=F_S)
    before = len(scene.calls)
    _sweep(profiler, 0.05)
    assert {(round(c[2], 6), round(c[3], 6)) for c in scene.calls[before:]} == {(0.5, 4.25)}


def test_a_scene_server_that_stops_mid_stream_is_an_interrupted_stream(
        profiler: LjxProfiler, server: LjxSceneServer) -> None:
    profiler.start_high_speed()
    time.sleep(0.1)
    server.stop()
    time.sleep(0.05)
    stopping = time.monotonic()
    with pytest.raises(DeviceFault, match=r"interrupted \(notification 0x1\) after [1-9]\d* "
                                          "profiles") as caught:
        profiler.stop_high_speed()
    assert caught.value.code == 0x1
    assert time.monotonic() - stopping < 10.0           # reported, not a hang
    with pytest.raises(DeviceFault, match=r"GetBatchProfile failed: receive failed \(0x1003\)"):
        profiler.acquire_batch(10)


def test_a_new_scene_server_is_reached_after_a_lost_link(
        profiler: LjxProfiler, server: LjxSceneServer,
        monkeypatch: pytest.MonkeyPatch) -> None:
    server.stop()
    with pytest.raises(DeviceFault, match="interrupted"):
        _sweep(profiler, 0.05)
    again = ClockScene()
    with LjxSceneServer(again) as restarted:
        monkeypatch.setenv("FAKE_LJX_SCENE", restarted.endpoint)
        batch = _sweep(profiler, 0.1)
        assert restarted.requests >= len(batch.trigger_count) // PER_CALLBACK
    assert_rows_are_the_scene_at_consecutive_triggers(batch, again, F_S)


@pytest.mark.parametrize("reachable", [True, False], ids=["scene raises", "nothing listens"])
def test_a_scene_that_cannot_answer_is_a_lost_link_not_a_hang(
        library: Path, monkeypatch: pytest.MonkeyPatch, reachable: bool) -> None:
    with LjxSceneServer(FailingScene()) as server:
        endpoint = server.endpoint if reachable else f"127.0.0.1:{free_port()}"
        with LjxProfiler("profiler", _device(library, monkeypatch, endpoint)) as p:
            p.configure(z_center_mm=-1.5, z_range_mm=4.25, frequency_hz=F_S)
            with pytest.raises(DeviceFault, match="after 0 profiles") as caught:
                _sweep(p, 0.05)
        assert caught.value.code == 0x1
        assert server.requests == (1 if reachable else 0)


def test_raw_words_round_trip_through_the_height_map() -> None:
    # Ground truth: heights w (mm, region frame) over a 4.25 mm window at w = 8 mm with the
    # head's Z = 0 at w = 10 mm; a tenth of the points return nothing. Bound: 0.005 µm.
    rng = np.random.default_rng(7)
    w = rng.uniform(5.0, 11.0, (60, 200))
    returns = rng.random(w.shape) > 0.1
    w[~returns] = np.nan
    raw = raw_words(w, returns, z_offset_mm=10.0)
    assert raw.dtype == np.int32
    batch = LjxBatch(x_start=X_START, x_pitch=X_PITCH, height_raw=raw,
                     trigger_count=np.arange(1, 61, dtype=np.uint32),
                     encoder_count=np.zeros(60, dtype=np.int32))
    hm = ljx_height_map(batch, pitch_v_mm=0.025, origin_v_mm=0.0, z_center_mm=8.0,
                        z_range_mm=4.25, region_id="top", calibration_id="cal-1",
                        z_offset_mm=10.0)
    assert np.array_equal(hm.code == ReturnCode.INVALID, ~returns)
    inside = returns & (np.abs(w - 8.0) <= 2.125 - 1e-5)
    assert np.all(hm.code[inside] == ReturnCode.VALID)
    assert np.all(hm.code[returns & (w < 8.0 - 2.125 - 1e-5)] == ReturnCode.BELOW_RANGE)
    assert np.all(hm.code[returns & (w > 8.0 + 2.125 + 1e-5)] == ReturnCode.ABOVE_RANGE)
    assert np.max(np.abs(hm.height[inside] - w[inside])) <= 0.5e-5 + 1e-9


def test_raw_words_refuse_what_no_controller_could_send() -> None:
    with pytest.raises(ValueError, match="differ in shape"):
        raw_words(np.zeros((2, 3)), np.ones((3, 2), dtype=bool), 0.0)
    with pytest.raises(ValueError, match="not finite"):
        raw_words(np.array([[np.nan]]), np.array([[True]]), 0.0)
    with pytest.raises(ValueError, match="int32 height range"):
        raw_words(np.array([[-30_000.0]]), np.array([[True]]), 0.0)
