"""The xArm adapter through the real xarm-python-sdk against a fake controller on loopback.

The fake (tests/fakes/xarm_controller.py) speaks the SDK's Modbus-TCP framing on port 502 and
streams report frames on 30001, each fake on an address of its own in 127/8. Its motions take
distance / speed * 0.05 s, so a 100 mm move at 100 mm/s lasts 50 ms.
"""

from __future__ import annotations

import json
import math
import socket
import subprocess
import sys
import textwrap
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from app.cell.config import ArmDevice, Pose, Workspace
from app.cell.devices import DeviceFault, DeviceUnreachable, WorkspaceViolation
from app.cell.xarm import XArm, probe
from tests.fakes.xarm_controller import FakeXArm, free_loopback_host

REPO = Path(__file__).resolve().parents[2]
BOX = Workspace(x=(150, 650), y=(-400, 400), z=(40, 600))
TIME_FACTOR = 0.05


def arm_config(host: str, **overrides: object) -> ArmDevice:
    """An xarm-backend arm section pointing at `host`, with short timeouts for the tests."""
    fields: dict[str, object] = {"backend": "xarm", "host": host, "gripper": "g2",
                                 "workspace": BOX, "connect_timeout_s": 2.0,
                                 "motion_timeout_s": 5.0}
    fields.update(overrides)
    return ArmDevice.model_validate(fields)


def subsequence(needle: list[str], haystack: list[str]) -> bool:
    """Whether `needle` occurs in `haystack` in order (other items may come between)."""
    it = iter(haystack)
    return all(any(h == n for h in it) for n in needle)


@pytest.fixture(scope="module")
def fake() -> Iterator[FakeXArm]:
    with FakeXArm(time_factor=TIME_FACTOR) as controller:
        yield controller


@pytest.fixture(scope="module")
def connected(fake: FakeXArm) -> Iterator[XArm]:
    arm = XArm("manipulator", arm_config(fake.host))
    arm.connect()
    yield arm
    arm.close()


@pytest.fixture
def arm(connected: XArm, fake: FakeXArm) -> XArm:
    """The module's connected arm, re-enabled if an earlier test left it stopped or in error."""
    if fake.state == 4:
        connected.recover()
    return connected


def test_connect_runs_the_enable_sequence_in_order() -> None:
    with FakeXArm(time_factor=TIME_FACTOR) as controller:
        arm = XArm("manipulator", arm_config(controller.host))
        arm.connect()
        try:
            names = controller.names()
            assert subsequence(["GET_VERSION", "MOTION_EN", "SET_MODE", "SET_STATE"], names)
            by_name = {r.name: r.params for r in controller.requests}
            assert by_name["MOTION_EN"] == bytes([8, 1])       # all joints, enable
            assert by_name["SET_MODE"][0] == 0                  # position mode
            assert by_name["SET_STATE"] == bytes([0])           # ready to move
            assert "MOVE_LINE" not in names
            assert not controller.unknown           # the fake answers all the SDK asked
            assert controller.state == 2
            assert arm.status()["version"] == "1.12.10"
            # the SDK's socket.setdefaulttimeout(1) does not outlive the connect
            assert socket.getdefaulttimeout() is None
        finally:
            arm.close()


def test_move_to_waits_until_the_pose_is_reached(arm: XArm, fake: FakeXArm) -> None:
    start = arm.position()
    target = Pose(x=start.x + 60.0, y=start.y - 80.0, z=start.z - 50.0)
    arm.move_to(target, speed_mm_s=100.0)
    returned = fake.clock()
    # the motion the fake modelled had ended when move_to returned (an order, not a duration)
    ended = fake.last_motion_end()
    assert ended is not None and ended <= returned
    x, y, z = fake.pose[:3]
    assert math.dist((x, y, z), (target.x, target.y, target.z)) < 0.1
    reached = arm.position()
    assert math.dist((reached.x, reached.y, reached.z), (target.x, target.y, target.z)) < 0.1
    assert reached.roll == pytest.approx(180.0, abs=0.01)


@pytest.fixture
def still() -> Iterator[tuple[XArm, FakeXArm]]:
    """A fresh controller and arm, at rest: no earlier test's motion (or the stop of one
    that failed) is still under way, in whatever order the tests run."""
    with FakeXArm(time_factor=TIME_FACTOR) as controller:
        arm = XArm("manipulator", arm_config(controller.host))
        arm.connect()
        try:
            yield arm, controller
        finally:
            arm.close()


def test_the_fake_remembers_where_the_arm_was_for_a_sensor_model(
        still: tuple[XArm, FakeXArm]) -> None:
    arm, fake = still
    start = arm.position()
    arm.move_to(Pose(x=start.x + 40.0, y=start.y, z=start.z), speed_mm_s=100.0)
    # 40 mm at 100 mm/s ramping at the configured 2000 mm/s^2: (0.4 + 0.05) s * TIME_FACTOR,
    # symmetric about its midpoint; 1.25 mm into the ramp-up after a quarter of the ramp
    duration, ramp = 0.45 * TIME_FACTOR, 0.05 * TIME_FACTOR
    # the first move's start on the fake's clock, from its own end (not from when the
    # request arrived: the fake may plan the motion a moment later on a busy host)
    end = fake.last_motion_end()
    assert end is not None
    sent = end - duration
    t1 = time.monotonic()
    arm.move_to(Pose(x=start.x + 40.0, y=start.y + 20.0, z=start.z), speed_mm_s=100.0)
    # where the fake was when the move began (the SDK's own reading can lag a report
    # behind when an earlier test's motion has just ended)
    x0, y0 = fake.pose_at(sent)[:2]
    assert fake.pose_at(sent + duration / 2)[0] == pytest.approx(x0 + 20.0, abs=0.5)
    assert fake.pose_at(sent + duration / 2)[1] == pytest.approx(y0, abs=1e-6)
    early = fake.pose_at(sent + ramp / 2)[0] - x0      # 0.5 a (r/2)^2, r = 0.05 s
    assert early == pytest.approx(0.5 * 2000 * 0.025 ** 2, rel=0.2)
    assert fake.pose_at(t1)[:2] == pytest.approx([start.x + 40.0, start.y], abs=0.5)
    assert fake.pose_at(time.monotonic())[:2] == pytest.approx([start.x + 40, start.y + 20],
                                                               abs=1e-3)
    assert fake.pose_at(sent - 10.0)[3] == pytest.approx(180.0)


def test_a_pose_outside_the_workspace_is_refused_before_anything_is_sent(
        arm: XArm, fake: FakeXArm) -> None:
    before = len(fake.requests)
    with pytest.raises(WorkspaceViolation, match=r"z = 700.0 mm is outside \[40.0, 600.0\]"):
        arm.move_to(Pose(x=300, y=0, z=700))
    assert len(fake.requests) == before


def test_an_error_mid_motion_is_a_typed_fault_and_the_motion_is_not_resent(
        arm: XArm, fake: FakeXArm) -> None:
    home = arm.position()
    target = Pose(x=home.x + 100.0, y=home.y, z=home.z)
    moves = fake.motion_count()
    fake.fail_next_motion(31, at_fraction=0.5)
    with pytest.raises(DeviceFault) as failed:
        arm.move_to(target)
    assert failed.value.code == 31
    assert "Collision" in str(failed.value)
    assert fake.motion_count() == moves + 1
    assert abs(fake.pose[0] - (home.x + 50.0)) < 1.0       # stopped half-way, not at the target
    # the next motion is refused while the error stands, and nothing is sent
    with pytest.raises(DeviceFault) as refused:
        arm.move_to(target)
    assert refused.value.code == 31
    assert fake.motion_count() == moves + 1

    mark = len(fake.requests)
    arm.recover()
    assert subsequence(["CLEAN_ERR", "CLEAN_WAR", "MOTION_EN", "SET_MODE", "SET_STATE"],
                       fake.names()[mark:])
    assert fake.motion_count() == moves + 1                 # recover does not resend
    arm.move_to(target)
    assert abs(fake.pose[0] - target.x) < 0.1
    assert fake.motion_count() == moves + 2
    assert not fake.unknown


def test_a_motion_that_overruns_its_timeout_is_stopped_not_left_running(fake: FakeXArm) -> None:
    arm = XArm("manipulator", arm_config(fake.host, motion_timeout_s=0.5))
    arm.connect()
    try:
        home = arm.position()
        target = Pose(x=home.x, y=home.y - 100.0, z=home.z)  # 20 s at 5 mm/s -> 1 s here
        with pytest.raises(DeviceFault, match="did not finish within 0.5 s") as failed:
            arm.move_to(target, speed_mm_s=5.0)
        assert failed.value.code == "WAIT_FINISH_TIMEOUT"
        assert fake.state == 4
        stopped_at = fake.pose[1]
        time.sleep(0.2)
        assert fake.pose[1] == stopped_at > target.y + 10.0
    finally:
        arm.close()


def test_the_rich_report_stream_works_too() -> None:
    with FakeXArm(time_factor=TIME_FACTOR) as controller:
        arm = XArm("manipulator", arm_config(controller.host, report_port=30002))
        arm.connect()
        try:
            arm.move_to(Pose(x=350, y=20, z=380))
            assert controller.pose[:3] == pytest.approx([350, 20, 380], abs=0.1)
        finally:
            arm.close()


def test_the_gripper_closes_and_opens(arm: XArm, fake: FakeXArm) -> None:
    arm.grip(True)
    assert fake.gripper_mm < 1.0
    arm.grip(False)
    assert fake.gripper_mm == pytest.approx(84.0, abs=1.0)
    assert "RS485_RTU" in fake.names()


def test_an_arm_without_a_gripper_refuses_to_grip(fake: FakeXArm) -> None:
    arm = XArm("measurement_arm", arm_config(fake.host, gripper="none"))
    with pytest.raises(DeviceFault, match="no gripper"):
        arm.grip(True)


def test_emergency_stop_interrupts_a_motion(arm: XArm, fake: FakeXArm) -> None:
    home = arm.position()
    target = Pose(x=home.x, y=home.y + 150.0, z=home.z)     # 3 s at 50 mm/s -> 150 ms here
    outcome: list[BaseException] = []

    def move() -> None:
        try:
            arm.move_to(target, speed_mm_s=5.0)              # 30 s -> 1.5 s here
        except BaseException as exc:
            outcome.append(exc)

    mover = threading.Thread(target=move)
    mover.start()
    deadline = time.monotonic() + 5
    while fake.state != 1 and time.monotonic() < deadline:
        time.sleep(0.01)
    arm.stop()
    mover.join(timeout=10)
    assert not mover.is_alive()
    assert fake.state == 4
    assert len(outcome) == 1 and isinstance(outcome[0], DeviceFault)
    assert outcome[0].code == "EMERGENCY_STOP"
    assert fake.pose[1] < target.y - 10.0
    set_states = [r.params for r in fake.requests if r.name == "SET_STATE"]
    assert bytes([4]) in set_states
    with pytest.raises(DeviceFault, match="stopped"):
        arm.move_to(target)


def test_probe_reports_a_live_controller_without_enabling_it() -> None:
    with FakeXArm(time_factor=TIME_FACTOR) as controller:
        report = probe("manipulator", arm_config(controller.host))
        assert report.ok, report
        assert report.version == "1.12.10"
        assert report.state == "stopped"
        assert report.endpoint == f"{controller.host}:502"
        assert report.extra["sn"] == "XI1304"
        assert "MOTION_EN" not in controller.names()
        controller.set_error(22)
        failed = probe("manipulator", arm_config(controller.host))
        assert not failed.ok and failed.state == "error 22"
        assert "Self-Collision" in failed.detail


def test_probe_reads_the_real_time_report_and_fails_a_sweeping_arm_without_it() -> None:
    with FakeXArm(time_factor=TIME_FACTOR) as current:
        report = probe("measurement_arm", arm_config(current.host))
        assert report.ok, report
        assert report.extra["realtime"] == "30000"
    # firmware before 2.1.0 serves no port 30000: the manipulator does without it, the
    # measurement arm cannot date a sweep's rows and fails, naming the port and the firmware
    with FakeXArm(time_factor=TIME_FACTOR, realtime=False) as old:
        manipulator = probe("manipulator", arm_config(old.host))
        assert manipulator.ok, manipulator
        assert manipulator.extra["realtime"] == "unavailable"
        sweeping = probe("measurement_arm", arm_config(old.host))
        assert not sweeping.ok
        assert sweeping.state == "no real-time report"
        assert f"{old.host}:30000" in sweeping.detail
        assert "firmware 2.1.0" in sweeping.detail


def test_probe_on_a_closed_port_names_the_endpoint() -> None:
    host = free_loopback_host()
    report = probe("measurement_arm", arm_config(host))
    assert not report.ok
    assert report.state == "unreachable"
    assert f"{host}:502" in report.detail
    assert "refused" in report.detail


def test_a_controller_that_refuses_connections_is_unreachable() -> None:
    with FakeXArm(time_factor=TIME_FACTOR) as controller:
        controller.refuse()
        arm = XArm("manipulator", arm_config(controller.host))
        with pytest.raises(DeviceUnreachable, match=f"{controller.host}:502"):
            arm.connect()


def test_a_silent_report_stream_fails_connect_within_the_timeout() -> None:
    with FakeXArm(time_factor=TIME_FACTOR) as controller:
        controller.silent_reports = True
        arm = XArm("manipulator", arm_config(controller.host, connect_timeout_s=1.0))
        t0 = time.monotonic()
        with pytest.raises(DeviceFault, match="no report frame") as failed:
            arm.connect()
        assert failed.value.code == "NO_REPORT"
        assert time.monotonic() - t0 < 1.0 + 3.5       # its 1 s, not the 5 s default
        assert "MOVE_LINE" not in controller.names()


def test_a_report_stream_that_goes_silent_fails_the_motion_without_sending_it() -> None:
    with FakeXArm(time_factor=TIME_FACTOR) as controller:
        arm = XArm("manipulator", arm_config(controller.host, connect_timeout_s=1.0))
        arm.connect()
        try:
            controller.silent_reports = True
            time.sleep(2.3)
            t0 = time.monotonic()
            with pytest.raises(DeviceFault, match="no report frame") as failed:
                arm.move_to(Pose(x=300, y=50, z=400))
            assert failed.value.code == "NO_REPORT"
            assert time.monotonic() - t0 < 30.0        # refused, not stuck in the SDK's wait
            assert controller.motion_count() == 0
        finally:
            arm.close()


def test_a_controller_that_never_answers_fails_connect_within_the_timeout() -> None:
    with FakeXArm(time_factor=TIME_FACTOR) as controller:
        controller.mute_commands = True
        arm = XArm("manipulator", arm_config(controller.host, connect_timeout_s=1.0))
        t0 = time.monotonic()
        with pytest.raises(DeviceUnreachable, match="did not answer within 1 s"):
            arm.connect()
        assert time.monotonic() - t0 < 1.0 + 3.5       # its 1 s, not the 5 s default


def test_a_dropped_connection_fails_the_next_motion_without_hanging() -> None:
    with FakeXArm(time_factor=TIME_FACTOR) as controller:
        arm = XArm("manipulator", arm_config(controller.host))
        arm.connect()
        try:
            controller.refuse()
            controller.drop_connections()
            t0 = time.monotonic()
            with pytest.raises(DeviceFault):
                arm.move_to(Pose(x=300, y=50, z=400))
            assert time.monotonic() - t0 < 30.0        # a fault, not a hang
            assert controller.motion_count() == 0
        finally:
            arm.close()


def test_a_command_port_other_than_the_sdks_is_a_configuration_error() -> None:
    with pytest.raises(DeviceFault, match="only to port 502"):
        XArm("manipulator", arm_config("127.0.0.1", command_port=1502))
    report = probe("manipulator", arm_config("127.0.0.1", report_port=30003))
    assert not report.ok and report.state == "misconfigured"
    assert "30003" in report.detail


ARM_PROCESS = textwrap.dedent("""
    import json, socket, sys
    from app.cell.config import ArmDevice, Pose
    from app.cell.devices import DeviceFault
    from app.cell.xarm import XArm

    cfg = ArmDevice.model_validate(json.loads(sys.argv[1]))
    arm = XArm(sys.argv[2], cfg)
    arm.connect()
    result = {"default_timeout": socket.getdefaulttimeout()}
    try:
        arm.move_to(Pose(x=420, y=-60, z=350))
        result["reached"] = arm.position().model_dump()
    except DeviceFault as exc:
        result["fault"] = exc.code
    arm.close()
    print("RESULT " + json.dumps(result))
""")


def test_two_arms_in_two_processes_do_not_disturb_each_other() -> None:
    with (FakeXArm(time_factor=TIME_FACTOR) as failing,
          FakeXArm(time_factor=TIME_FACTOR) as healthy):
        failing.fail_next_motion(31)
        children = {
            fake.host: subprocess.Popen(
                [sys.executable, "-c", ARM_PROCESS, arm_config(fake.host).model_dump_json(),
                 name], cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            for fake, name in ((failing, "manipulator"), (healthy, "measurement_arm"))}
        results = {}
        for host, child in children.items():
            out, _ = child.communicate(timeout=60)
            assert child.returncode == 0, out
            line = next(ln for ln in out.splitlines() if ln.startswith("RESULT "))
            results[host] = json.loads(line.removeprefix("RESULT "))
        assert results[failing.host]["fault"] == 31
        reached = results[healthy.host]["reached"]
        assert (reached["x"], reached["y"], reached["z"]) == pytest.approx((420, -60, 350),
                                                                           abs=0.1)
        assert failing.motion_count() == 1 and healthy.motion_count() == 1
        assert all(r["default_timeout"] is None for r in results.values())
