"""The openpi policy client against a real websocket server running a scripted policy on loopback
(tests/fakes/openpi_server.py): wire format, skills to done and to their time limit, metadata
checks, error frames, reconnects, timeouts and the preflight probe."""

from __future__ import annotations

import socket
import time
from collections.abc import Callable, Iterator
from typing import Any

import msgpack
import numpy as np
import pytest

from app.cell.config import VlaDevice
from app.cell.devices import DeviceFault, DeviceUnreachable
from app.cell.openpi import (
    MetadataMismatch,
    OpenPiClient,
    PolicyServerError,
    check_metadata,
    pack,
    probe,
    unpack,
)
from app.cell.skills import SkillOutcome, build_observation, resize_with_pad, run_skill
from app.processes import free_port
from tests.fakes import openpi_server as fake
from tests.fakes.openpi_server import OpenPiServer, ScriptedPolicy, expected_chunk, openpi_server

HORIZON, DIM = 4, 7
FAST_HZ = 500.0


def vla(url: str, **overrides: Any) -> VlaDevice:
    """The cell config's VLA section for a server at `url` (the defaults match the fake)."""
    return VlaDevice(backend="openpi", url=url, connect_timeout_s=2.0, **overrides)


@pytest.fixture
def server() -> Iterator[OpenPiServer]:
    """A scripted server: "flip the part" is done on its 3rd request, "spin" never."""
    with openpi_server(done_after={"flip the part": 3}, horizon=HORIZON, action_dim=DIM) as s:
        yield s


@pytest.fixture
def client(server: OpenPiServer) -> Iterator[OpenPiClient]:
    """A client of `server`."""
    with OpenPiClient(vla(server.url)) as c:
        yield c


def camera_images() -> dict[str, np.ndarray]:
    """A wrist and a top image at the RealSense's 480 x 640, not the policy's 224 x 224."""
    rng = np.random.default_rng(7)
    return {"wrist": rng.integers(0, 256, (480, 640, 3), dtype=np.uint8),
            "top": rng.integers(0, 256, (480, 640, 3), dtype=np.uint8)}


def observer(cfg: VlaDevice, prompt: str) -> Callable[[], dict[str, Any]]:
    """An `observe` callback building real observations from synthetic camera frames."""
    images = camera_images()
    return lambda: build_observation(cfg, images, np.arange(8, dtype=np.float64), prompt)


def run(client: OpenPiClient, prompt: str, executed: list[np.ndarray] | None = None,
        **kwargs: Any) -> SkillOutcome:
    """run_skill with a recording `act`."""
    sink = executed if executed is not None else []
    kwargs.setdefault("control_hz", FAST_HZ)
    kwargs.setdefault("time_limit_s", 10.0)
    return run_skill(client, "flip", prompt, observer(client.cfg, prompt), sink.append, **kwargs)


# ---- wire format --------------------------------------------------------------------------------


def test_an_array_is_packed_as_openpis_ndarray_map() -> None:
    image = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)
    packed = pack(image)
    assert msgpack.unpackb(packed) == {b"__ndarray__": True, b"data": image.tobytes(),
                                       b"dtype": "|u1", b"shape": [2, 3, 3]}
    assert packed == msgpack.packb({b"__ndarray__": True, b"data": image.tobytes(),
                                    b"dtype": "|u1", b"shape": (2, 3, 3)})
    assert msgpack.unpackb(pack(np.float32(1.5))) == {b"__npgeneric__": True, b"data": 1.5,
                                                      b"dtype": "<f4"}


def test_nested_observations_round_trip_through_ours_and_openpis_codec() -> None:
    obs = {"observation/image": np.full((224, 224, 3), 200, np.uint8),
           "observation/state": np.linspace(-1, 1, 8, dtype=np.float32),
           "nested": {"step": np.int64(12), "flag": np.bool_(True), "gain": 0.25,
                      "names": ["a", "b"]},
           "prompt": "flip the part"}
    for decoded in (unpack(pack(obs)), fake.unpackb(pack(obs))):
        assert decoded["prompt"] == "flip the part"
        image, state = decoded["observation/image"], decoded["observation/state"]
        assert image.dtype == np.uint8 and image.shape == (224, 224, 3) and image[5, 7, 1] == 200
        np.testing.assert_array_equal(state, obs["observation/state"])
        assert state.dtype == np.float32
        assert decoded["nested"]["step"] == 12 and type(decoded["nested"]["step"]) is np.int64
        assert type(decoded["nested"]["flag"]) is np.bool_ and decoded["nested"]["flag"]
        assert decoded["nested"]["gain"] == 0.25 and decoded["nested"]["names"] == ["a", "b"]
    chunk = expected_chunk(2, HORIZON, DIM)
    np.testing.assert_array_equal(unpack(fake.Packer().pack({"actions": chunk}))["actions"], chunk)


@pytest.mark.parametrize("value", [np.array([1 + 2j]), np.array([object()], dtype=object),
                                   np.zeros(2, dtype="V4"),
                                   np.complex64(1j)])
def test_complex_object_and_void_dtypes_are_refused(value: Any) -> None:
    with pytest.raises(ValueError, match="unsupported dtype"):
        pack({"x": value})


def test_a_reply_declaring_an_object_array_is_refused() -> None:
    crafted = msgpack.packb({b"__ndarray__": True, b"data": b"\0" * 8, b"dtype": "|O",
                             b"shape": [1]})
    with pytest.raises(ValueError, match="unsupported dtype"):
        unpack(crafted)


# ---- observations -------------------------------------------------------------------------------


def test_images_are_resized_keeping_aspect_and_padded_as_openpi_does() -> None:
    out = resize_with_pad(np.full((480, 640, 3), 255, np.uint8), 224, 224)
    # 640 x 480 scaled by 224/640 is 224 x 168, centred: 28 black rows above and below
    assert out.shape == (224, 224, 3) and out.dtype == np.uint8
    assert (out[:28] == 0).all() and (out[28:196] == 255).all() and (out[196:] == 0).all()


def test_build_observation_names_what_is_wrong() -> None:
    cfg = vla("ws://127.0.0.1:1")
    good = camera_images()
    obs = build_observation(cfg, good, np.zeros(8), "flip")
    assert set(obs) == {"observation/image", "observation/wrist_image", "observation/state",
                        "prompt"}
    assert obs["observation/state"].dtype == np.float32
    assert obs["observation/image"].shape == (224, 224, 3)
    with pytest.raises(ValueError, match="observation/image: no top camera image"):
        build_observation(cfg, {"wrist": good["wrist"]}, np.zeros(8), "flip")
    with pytest.raises(ValueError, match="observation/wrist_image: .* uint8"):
        build_observation(cfg, {**good, "wrist": good["wrist"].astype(np.float32)},
                          np.zeros(8), "flip")
    with pytest.raises(ValueError, match=r"\(H, W, 3\)"):
        build_observation(cfg, {**good, "top": good["top"][..., 0]}, np.zeros(8), "flip")
    with pytest.raises(ValueError, match="observation/state: .*non-finite"):
        build_observation(cfg, good, np.array([0.0, np.nan]), "flip")
    with pytest.raises(ValueError, match="prompt"):
        build_observation(cfg, good, np.zeros(8), " ")


# ---- skills -------------------------------------------------------------------------------------


def test_a_skill_runs_to_done_executing_every_chunk_in_order(server: OpenPiServer,
                                                              client: OpenPiClient) -> None:
    executed: list[np.ndarray] = []
    outcome = run(client, "flip the part", executed)
    assert (outcome.status, outcome.reported) == ("done", "succeeded")
    assert (outcome.requests, outcome.actions) == (3, 3 * HORIZON)
    np.testing.assert_array_equal(
        np.stack(executed), np.concatenate([expected_chunk(n, HORIZON, DIM) for n in (1, 2, 3)]))
    assert [(r.prompt, r.per_prompt) for r in server.requests] == [
        ("flip the part", 1), ("flip the part", 2), ("flip the part", 3)]
    assert server.requests[0].keys == ("observation/wrist_image", "observation/image",
                                       "observation/state", "prompt")
    assert server.connections == 1


def test_a_skill_the_policy_never_ends_returns_time_limit(client: OpenPiClient) -> None:
    limit, hz = 0.4, 50.0
    outcome = run(client, "spin", time_limit_s=limit, control_hz=hz)
    assert (outcome.status, outcome.reported) == ("time_limit", "failed")
    assert "0.4 s" in outcome.detail
    # never early, and at most one chunk past the limit (counted, so a loaded host, which only
    # fits fewer actions in the limit, cannot break it)
    assert limit <= outcome.duration_s
    assert HORIZON <= outcome.actions <= round(limit * hz) + HORIZON and outcome.requests >= 1


def test_the_time_limit_comes_from_the_cell_config_per_skill(server: OpenPiServer) -> None:
    cfg = vla(server.url, skill_time_limits_s={"flip": 0.2}, default_time_limit_s=5.0,
              control_hz=FAST_HZ)
    with OpenPiClient(cfg) as c:
        outcome = run_skill(c, "flip", "spin", observer(cfg, "spin"), lambda a: None)
    assert outcome.status == "time_limit" and 0.2 <= outcome.duration_s < 0.2 + 3.5  # not 5 s


def test_an_error_frame_fails_the_skill_and_the_next_skill_reconnects(
        server: OpenPiServer, client: OpenPiClient) -> None:
    server.policy.fail_on = {2}
    executed: list[np.ndarray] = []
    failed = run(client, "flip the part", executed)
    assert (failed.status, failed.reported) == ("failed", "failed")
    assert "policy server error: RuntimeError: injected policy failure on request 2" in \
        failed.detail
    assert (failed.requests, len(executed)) == (1, HORIZON)
    again = run(client, "flip the part")
    assert again.status == "done" and again.requests == 2  # the policy's run went on: n = 2, 3
    assert client.connections == 2 and server.connections == 2


def test_an_error_frame_carries_the_servers_traceback(client: OpenPiClient) -> None:
    obs = build_observation(client.cfg, camera_images(), np.zeros(5), "flip the part")
    with pytest.raises(PolicyServerError) as caught:
        client.infer(obs)
    assert caught.value.code == 1011
    assert "observation/state: expected float32 (8,)" in str(caught.value)
    assert caught.value.traceback.startswith("Traceback (most recent call last)")


def test_a_closed_connection_is_reopened_for_the_next_request(server: OpenPiServer,
                                                              client: OpenPiClient) -> None:
    obs = observer(client.cfg, "spin")
    client.infer(obs())
    server.close_connections()   # returns once the closing handshake is done
    assert client.infer(obs())["actions"].shape == (HORIZON, DIM)
    assert client.connections == 2 and server.connections == 2


def test_a_late_reply_never_answers_the_next_request(server: OpenPiServer) -> None:
    server.policy.delay_s = 0.6
    with OpenPiClient(vla(server.url), request_timeout_s=0.15) as c:
        late = run(c, "spin")
        assert late.status == "failed" and "no reply within 0.15 s" in late.detail
        server.policy.delay_s = 0.0
        executed: list[np.ndarray] = []
        run(c, "spin", executed, time_limit_s=0.3)
    assert executed, "the skill after the timeout executed nothing"
    # the timed-out request was the policy's n = 1; what ran next is n = 2's chunk, not n = 1's
    np.testing.assert_array_equal(executed[0], expected_chunk(2, HORIZON, DIM)[0])
    assert c.connections == 2


def test_a_skill_the_server_does_not_declare_fails_before_any_request() -> None:
    with openpi_server(skills=("flip", "roll")) as s, OpenPiClient(vla(s.url)) as c:
        outcome = run_skill(c, "yaw", "yaw it", observer(c.cfg, "yaw it"), lambda a: None)
        assert outcome.status == "failed" and "does not declare skill 'yaw'" in outcome.detail
        assert s.requests == []


# ---- metadata -----------------------------------------------------------------------------------


@pytest.mark.parametrize(("declared", "named"), [
    ({"image_size": [256, 256]}, "image_size: the server expects [256, 256]"),
    ({"action_dim": 14}, "action_dim: the server produces 14, the cell config expects 7"),
    ({"observation_keys": ["observation/image", "observation/state", "prompt"]},
     "observation key 'observation/wrist_image': the cell config sends it"),
    ({"observation_keys": ["observation/image", "observation/wrist_image",
                           "observation/joints", "observation/state", "prompt"]},
     "observation key 'observation/joints': the server expects it"),
    ({"action_dim": None}, "action_dim: not declared by the server"),
])
def test_metadata_disagreeing_with_the_cell_config_is_refused_naming_it(
        declared: dict[str, Any], named: str) -> None:
    policy = ScriptedPolicy()
    metadata = {k: v for k, v in {**policy.truthful_metadata(), **declared}.items()
                if v is not None}
    policy.metadata = metadata
    with openpi_server(policy) as s, OpenPiClient(vla(s.url)) as c:
        with pytest.raises(MetadataMismatch) as caught:
            c.connect()
        assert named in str(caught.value)
        assert len(caught.value.problems) == 1
        outcome = run(c, "flip the part")
        assert outcome.status == "failed" and named in outcome.detail and s.requests == []


def test_the_state_dimension_is_checked_when_the_cell_config_names_it() -> None:
    truthful = ScriptedPolicy().truthful_metadata()
    check_metadata(vla("ws://127.0.0.1:1", state_dim=8), truthful)
    with pytest.raises(MetadataMismatch) as caught:
        check_metadata(vla("ws://127.0.0.1:1", state_dim=14), truthful)
    assert caught.value.problems == [
        "state_dim: the server expects 8, the cell config sends 14"]


def test_a_server_declaring_nothing_is_refused_naming_every_item() -> None:
    with pytest.raises(MetadataMismatch) as caught:
        check_metadata(vla("ws://127.0.0.1:1", skill_time_limits_s={"flip": 3}),
                       {"skills": ["roll"]})
    assert caught.value.problems == [
        "observation_keys: not declared by the server", "image_size: not declared by the server",
        "action_dim: not declared by the server",
        "skill 'flip' (skill_time_limits_s): the server does not declare it"]


# ---- unreachable, keys and the preflight --------------------------------------------------------


def test_a_server_that_is_down_is_unreachable_at_once() -> None:
    url = f"ws://127.0.0.1:{free_port()}"
    started = time.monotonic()
    with pytest.raises(DeviceUnreachable, match=f"{url}: ConnectionRefusedError"):
        OpenPiClient(vla(url)).connect()
    assert time.monotonic() - started < 30.0             # refused, no timeout waited out


def test_a_server_that_never_answers_is_unreachable_within_the_connect_timeout() -> None:
    with socket.create_server(("127.0.0.1", 0)) as silent:   # accepts, never speaks
        url = f"ws://127.0.0.1:{silent.getsockname()[1]}"
        started = time.monotonic()
        with pytest.raises(DeviceUnreachable, match=url):
            OpenPiClient(VlaDevice(backend="openpi", url=url, connect_timeout_s=0.4)).connect()
        assert 0.3 <= time.monotonic() - started < 0.4 + 3.5    # its 0.4 s, never early


def test_the_api_key_goes_in_the_handshake() -> None:
    with openpi_server(api_key="s3cret") as s:
        with pytest.raises(DeviceFault, match="HTTP 401") as caught:
            OpenPiClient(vla(s.url), api_key="wrong").connect()
        assert caught.value.code == 401 and not isinstance(caught.value, DeviceUnreachable)
        with OpenPiClient(vla(s.url), api_key="s3cret") as c:
            assert c.connect()["policy"] == "pi05_scripted"


def test_probe_reports_the_policy_and_its_version(server: OpenPiServer) -> None:
    report = probe("vla", vla(server.url))
    assert (report.ok, report.state, report.backend, report.endpoint) == (
        True, "ready", "openpi", server.url)
    assert report.version == "pi05_scripted 0.5.1-test"
    assert report.extra["action_horizon"] == str(HORIZON)


def test_probe_names_an_unreachable_endpoint() -> None:
    port = free_port()
    report = probe("vla", vla(f"ws://127.0.0.1:{port}"))
    assert (report.ok, report.state) == (False, "unreachable")
    assert f"127.0.0.1:{port}" in report.detail and "ConnectionRefusedError" in report.detail


def test_probe_names_a_mismatched_item() -> None:
    policy = ScriptedPolicy()
    policy.metadata = {**policy.truthful_metadata(), "action_dim": 8}
    with openpi_server(policy) as s:
        report = probe("vla", vla(s.url))
    assert (report.ok, report.state, report.version) == (False, "misconfigured",
                                                         "pi05_scripted 0.5.1-test")
    assert "action_dim: the server produces 8" in report.detail


def test_probe_of_the_simulated_policy_connects_to_nothing() -> None:
    report = probe("vla", VlaDevice())
    assert (report.ok, report.state) == (True, "simulated")
