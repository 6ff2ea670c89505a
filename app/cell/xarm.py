"""The UFACTORY xArm 6 adapter: one `XArm` per configured arm, over `xarm-python-sdk`'s XArmAPI.

The SDK speaks the controller's private Modbus-TCP framing on port 502 and reads its state
from a report stream (30001 "normal" or 30002 "rich"; 30003 carries no error codes, so it is
not accepted). It takes no port arguments: `XCONF.SocketConf` fixes the port numbers, and the
report parser is chosen by comparing against the literal defaults, so patching those class
attributes would silently break report parsing. The supported way is the controller's own
ports; the config's `report_port` only selects the report type, and a `command_port` other than
502 is refused with a message saying so. (The test fakes bind the real ports on an address of
their own in 127/8.)

Traps handled here, each learned from the SDK's source:
- Every motion blocks (`Base.__wait_sync`, no timeout) until a report frame has arrived, so
  `connect` waits for one within `connect_timeout_s` and every motion first checks that the
  stream is still alive; a silent report stream is a `DeviceFault`, never a hang.
- The SDK sets a process-wide `socket.setdefaulttimeout(1)` whenever it opens a socket. The
  adapter puts the previous default back after it connects, but the SDK's report thread may set
  it again on a reconnect, so each arm still belongs in its own worker process.
- A failed connect raises a bare `Exception("connect socket failed")` and hides the OS error;
  the adapter turns it into `DeviceUnreachable` naming host:port and the OS error it finds.
- The first version query retries up to 100 times; `connect` is bounded by a deadline instead.

An arm error (a controller error code in the reports, or a non-zero SDK return code) becomes a
`DeviceFault` whose `code` is the controller's error code (int, with the SDK's description), or
for an SDK-side failure the `APIState` name (str, e.g. "WAIT_FINISH_TIMEOUT"). Nothing here
retries a motion: after a fault the episode re-verifies with LOOK, and `recover()` (clean_error,
clean_warn, motion_enable, set_mode(0), set_state(0)) runs only when the task manager asks.
Units: mm and degrees (`is_radian=False`), poses in the arm's base frame.

    DeviceFault             controller error, motion not finished or not reached, no reports
     +-- DeviceUnreachable  nothing answers at host:502 (or it stops answering)
     +-- WorkspaceViolation the target is outside the configured workspace; nothing was sent
"""

from __future__ import annotations

import math
import socket
import threading
import time
from typing import Any

from xarm.core.config.x_code import ControllerError, ControllerWarn, GripperError
from xarm.wrapper import XArmAPI
from xarm.x3.code import APIState

from app.cell.config import ArmDevice, Pose
from app.cell.devices import DeviceFault, DeviceReport, DeviceUnreachable, WorkspaceViolation
from app.cell.xarm_realtime import RealtimeLog, probe_realtime

_CONNECT_LOCK = threading.Lock()

BACKEND = "xarm"
SDK_COMMAND_PORT = 502
REPORT_TYPES = {30001: "normal", 30002: "rich"}
STATES = {0: "ready", 1: "moving", 2: "ready", 3: "paused", 4: "stopped", 5: "not ready"}
G2_OPEN_MM, G2_CLOSED_MM = 84.0, 0.0
REPORT_STALE_S = 2.0   # reports arrive at 5 Hz or faster; this much silence means the stream died

_API_NAMES: dict[int, str] = {}
for _name, _value in vars(APIState).items():
    if _name.isupper() and isinstance(_value, int):
        _API_NAMES.setdefault(_value, _name)


def controller_error(code: int) -> str:
    """The SDK's title for a controller error code, e.g. 31 -> 'Collision Caused Abnormal
    Current'."""
    return str(ControllerError(code).title["en"])


def _fmt(pose: Pose) -> str:
    return (f"({pose.x:.1f}, {pose.y:.1f}, {pose.z:.1f} mm; {pose.roll:.1f}, {pose.pitch:.1f}, "
            f"{pose.yaw:.1f} deg)")


def _os_error(host: str, port: int, timeout_s: float) -> str:
    """Why a plain TCP connect to host:port fails (the SDK swallows the reason)."""
    try:
        with socket.create_connection((host, port), timeout=timeout_s):
            return "the port accepts connections but the SDK could not open its session"
    except OSError as exc:
        return str(exc) or type(exc).__name__


class XArm:
    """An xArm 6 (and its optional Gripper G2) behind the `Arm` protocol."""

    def __init__(self, name: str, cfg: ArmDevice, *, reach_tolerance_mm: float = 1.0,
                 gripper_speed: int = 100, gripper_force: int = 50,
                 gripper_timeout_s: float = 5.0) -> None:
        if cfg.command_port != SDK_COMMAND_PORT:
            raise DeviceFault(name, f"command_port {cfg.command_port}: xarm-python-sdk connects "
                                    f"only to port {SDK_COMMAND_PORT}; use the controller's "
                                    "address with its default ports")
        if cfg.report_port not in REPORT_TYPES:
            raise DeviceFault(name, f"report_port {cfg.report_port}: use 30001 (normal report) "
                                    "or 30002 (rich report); 30003 carries no error codes")
        self.name, self.cfg = name, cfg
        self.endpoint = f"{cfg.host}:{cfg.command_port}"
        self.reach_tolerance_mm = reach_tolerance_mm
        self.gripper_speed, self.gripper_force = gripper_speed, gripper_force
        self.gripper_timeout_s = gripper_timeout_s
        self._api: XArmAPI | None = None
        self._report_lock = threading.Lock()
        self._last_report = 0.0

    # ---- connection -----------------------------------------------------------------------

    def connect(self, *, enable: bool = True) -> None:
        """Open the session (unless open), wait for the first report frame, and (with `enable`)
        run the enable sequence motion_enable -> set_mode(0) -> set_state(0). A controller error
        present at connect raises DeviceFault with its code and leaves the session open, for
        `recover()` or `close()`."""
        if self._api is None:
            api = XArmAPI(self.cfg.host, is_radian=False, do_not_open=True, forbid_uds=True,
                          report_type=REPORT_TYPES[self.cfg.report_port])
            api.register_report_callback(self._on_report, report_joints=False,
                                         report_mtable=False, report_mtbrake=False,
                                         report_cmd_num=False)
            self._open(api)
            self._api = api
            if not self._await_report(after=0.0):
                self.close()
                raise DeviceFault(self.name, f"no report frame from {self.cfg.host}:"
                                             f"{self.cfg.report_port} within "
                                             f"{self.cfg.connect_timeout_s:g} s; the SDK blocks "
                                             "every motion until one arrives", code="NO_REPORT")
        if enable:
            self._check_no_error("connect")
            self._enable()

    def _open(self, api: XArmAPI) -> None:
        """api.connect() under a deadline, with the process's default socket timeout restored."""
        outcome: list[BaseException] = []

        def run() -> None:
            try:
                api.connect()
            except Exception as exc:  # the SDK raises a bare Exception on a failed connect
                outcome.append(exc)

        # One connect at a time per process: the SDK sets the process-wide default socket
        # timeout while it connects, and two overlapping save/restore pairs would leave its 1 s
        # behind for every later socket of the process.
        with _CONNECT_LOCK:
            previous = socket.getdefaulttimeout()
            worker = threading.Thread(target=run, name=f"xarm-connect-{self.name}", daemon=True)
            worker.start()
            worker.join(self.cfg.connect_timeout_s)
            socket.setdefaulttimeout(previous)
        if worker.is_alive():
            api.disconnect()
            raise DeviceUnreachable(self.name, f"{self.endpoint} accepted the connection but did "
                                               f"not answer within "
                                               f"{self.cfg.connect_timeout_s:g} s")
        if outcome or not api.connected:
            api.disconnect()
            reason = _os_error(self.cfg.host, self.cfg.command_port,
                               min(self.cfg.connect_timeout_s, 2.0))
            sdk = f"{outcome[0]}; " if outcome else ""
            raise DeviceUnreachable(self.name, f"cannot connect to {self.endpoint}: {sdk}{reason}")

    def _enable(self) -> None:
        api = self._require()
        steps = (("motion_enable", lambda: api.motion_enable(enable=True)),
                 ("set_mode(0)", lambda: api.set_mode(0)),
                 ("set_state(0)", lambda: api.set_state(0)))
        for what, call in steps:
            code = call()
            if code != 0:
                raise self._fault(f"{what} failed", code)
        code, state = api.get_state()
        if code != 0 or state in (4, 5):
            raise self._fault(f"the arm did not become ready after set_state(0) (state {state})",
                              code)
        # the SDK syncs its motion bookkeeping on the first report showing a ready arm
        if not self._await_report(after=time.monotonic()):
            raise DeviceFault(self.name, f"no report frame from {self.cfg.host}:"
                                         f"{self.cfg.report_port} after enabling",
                              code="NO_REPORT")

    def close(self) -> None:
        """Release the connection (idempotent)."""
        api, self._api = self._api, None
        if api is not None:
            api.release_report_callback(self._on_report)
            # SDK 1.18 race: disconnect() closes the report stream while `connected` is still
            # true, and the report thread may then reopen it 2 s later (another socket to the
            # controller, another setdefaulttimeout(1)). With reporting off it just exits.
            core = getattr(api, "_arm", None)
            if core is not None and hasattr(core, "_enable_report"):
                core._enable_report = False
            api.disconnect()

    def recover(self) -> None:
        """Clear the controller's error and warning and re-enable the arm, only when the task
        manager asks; the interrupted motion is not resent."""
        api = self._require()
        for what, call in (("clean_error", api.clean_error), ("clean_warn", api.clean_warn)):
            code = call()
            if code != 0:
                raise self._fault(f"{what} failed", code)
        self._check_no_error("recover")
        self._enable()

    # ---- the Arm protocol -----------------------------------------------------------------

    def move_to(self, pose: Pose, *, speed_mm_s: float | None = None) -> None:
        """Move linearly to `pose` and wait until it is reached; a motion still running after
        `motion_timeout_s` is stopped and raises. Sent once, never retried."""
        why = self.cfg.workspace.violation(pose)
        if why:
            raise WorkspaceViolation(self.name, f"target {_fmt(pose)} is outside the safe "
                                                f"workspace: {why}; nothing was sent")
        speed = self.cfg.speed_mm_s if speed_mm_s is None else speed_mm_s
        if not 0 < speed <= 1000:
            raise DeviceFault(self.name, f"speed {speed:g} mm/s is outside (0, 1000]; "
                                         "nothing was sent")
        api = self._require()
        self._require_reports()
        self._check_no_error("move")
        code = api.set_position(*pose.as_list(), speed=speed, mvacc=self.cfg.acc_mm_s2,
                                wait=True, timeout=self.cfg.motion_timeout_s)
        if code == APIState.WAIT_FINISH_TIMEOUT:
            # not left running toward a target while the episode re-verifies with LOOK
            api.set_state(4)
            raise DeviceFault(self.name, f"move to {_fmt(pose)} did not finish within "
                                         f"{self.cfg.motion_timeout_s:g} s; the arm was stopped "
                                         "(recover() re-enables it)", code="WAIT_FINISH_TIMEOUT")
        if code != 0:
            raise self._fault(f"move to {_fmt(pose)} failed", code)
        reached = self.position()
        off = math.dist((reached.x, reached.y, reached.z), (pose.x, pose.y, pose.z))
        if off > self.reach_tolerance_mm:
            raise DeviceFault(self.name, f"move to {_fmt(pose)} ended at {_fmt(reached)}, "
                                         f"{off:.2f} mm from the target", code="NOT_REACHED")

    def position(self) -> Pose:
        """The current TCP pose, read from the controller."""
        api = self._require()
        code, p = api.get_position(is_radian=False)
        if code != 0:
            raise self._fault("get_position failed", code)
        return Pose(x=p[0], y=p[1], z=p[2], roll=p[3], pitch=p[4], yaw=p[5])

    def pose_log(self) -> RealtimeLog:
        """A pose log from the controller's real-time report (port 30000, firmware 2.1.0 or
        later), stamped by the controller's clock."""
        return RealtimeLog(self.name, self.cfg.host, connect_timeout_s=self.cfg.connect_timeout_s)

    def output_at(self, io: int, value: int, pose: Pose, radius_mm: float) -> None:
        """Arm controller output `io` (0-7 CO, 8-15 DO) to switch to `value` when the TCP
        comes within `radius_mm` of `pose`'s position (`set_cgpio_digital_with_xyz`)."""
        code = self._require().set_cgpio_digital_with_xyz(io, int(value),
                                                          [pose.x, pose.y, pose.z], radius_mm)
        if code != 0:
            raise self._fault(f"arming output {io} at {_fmt(pose)} failed", code)

    def set_output(self, io: int, value: int) -> None:
        """Set controller output `io` to `value` (`set_cgpio_digital`, in the motion queue)."""
        code = self._require().set_cgpio_digital(io, int(value))
        if code != 0:
            raise self._fault(f"setting output {io} to {value} failed", code)

    def grip(self, closed: bool) -> None:
        """Close (0 mm) or open (84 mm) the Gripper G2 and wait until it stops."""
        if self.cfg.gripper == "none":
            raise DeviceFault(self.name, "no gripper is configured for this arm (gripper: none)")
        api = self._require()
        target = G2_CLOSED_MM if closed else G2_OPEN_MM
        # the SDK packs speed (mm/s, 15..225) and force (%, 1..100) as int16
        code = api.set_gripper_g2_position(target, speed=int(self.gripper_speed),
                                           force=int(self.gripper_force), wait=True,
                                           timeout=self.gripper_timeout_s)
        if code != 0:
            gripper_code = int(api.gripper_error_code or 0)
            if gripper_code:
                title = GripperError(gripper_code).title["en"]
                raise DeviceFault(self.name, f"gripper {'close' if closed else 'open'} failed: "
                                             f"gripper error {gripper_code} ({title})",
                                  code=f"gripper:{gripper_code}")
            raise self._fault(f"gripper {'close' if closed else 'open'} failed", code)

    def stop(self) -> None:
        """Emergency stop (state 4); the arm needs `recover()` before it moves again."""
        api = self._require()
        api.emergency_stop()
        code, state = api.get_state()
        if code != 0 or state != 4:
            raise self._fault(f"emergency stop not confirmed (state {state})", code)

    # ---- status ---------------------------------------------------------------------------

    def status(self) -> dict[str, Any]:
        """Firmware version, serial, state and error/warning codes, read from the controller."""
        api = self._require()
        code, state = api.get_state()
        if code != 0:
            raise self._fault("get_state failed", code)
        code, (error, warn) = api.get_err_warn_code()
        if code != 0:
            raise self._fault("get_err_warn_code failed", code)
        major, minor, rev = api.version_number
        return {"version": f"{major}.{minor}.{rev}", "detail": api.version, "sn": api.sn,
                "state": int(state), "error": int(error), "warn": int(warn)}

    def _on_report(self, _item: dict[str, Any]) -> None:
        with self._report_lock:
            self._last_report = time.monotonic()

    def _await_report(self, after: float) -> bool:
        deadline = time.monotonic() + self.cfg.connect_timeout_s
        while time.monotonic() < deadline:
            with self._report_lock:
                if self._last_report > after:
                    return True
            time.sleep(0.01)
        return False

    def _require(self) -> XArmAPI:
        api = self._api
        if api is None:
            raise DeviceUnreachable(self.name, f"not connected to {self.endpoint}")
        if not api.connected:
            raise DeviceUnreachable(self.name, f"the connection to {self.endpoint} was lost")
        return api

    def _require_reports(self) -> None:
        with self._report_lock:
            silent = time.monotonic() - self._last_report
        if silent > max(REPORT_STALE_S, self.cfg.connect_timeout_s):
            raise DeviceFault(self.name, f"no report frame from {self.cfg.host}:"
                                         f"{self.cfg.report_port} for {silent:.1f} s; nothing "
                                         "was sent", code="NO_REPORT")

    def _check_no_error(self, before: str) -> None:
        code, (error, _warn) = self._require().get_err_warn_code()
        if code != 0:
            raise self._fault(f"reading the error code before {before} failed", code)
        if error:
            raise DeviceFault(self.name, f"controller error {error} ({controller_error(error)}) "
                                         f"before {before}; recover() clears it", code=int(error))

    def _fault(self, what: str, sdk_code: int) -> DeviceFault:
        """A DeviceFault for a failed SDK call, carrying the controller's error code if it has
        one, else the SDK's return code name."""
        api = self._api
        if api is None or not api.connected:
            return DeviceUnreachable(self.name, f"{what}: the connection to {self.endpoint} was "
                                                f"lost (SDK code {sdk_code})")
        code, (error, warn) = api.get_err_warn_code()
        if code == 0 and error:
            return DeviceFault(self.name, f"{what}: controller error {error} "
                                          f"({controller_error(error)})", code=int(error))
        name = _API_NAMES.get(sdk_code, "SDK_ERROR")
        detail = f"{what}: {name} (SDK code {sdk_code})"
        if sdk_code in (APIState.STATE_NOT_READY, APIState.EMERGENCY_STOP, APIState.NOT_READY):
            state = api.state
            detail += (f"; the arm is {STATES.get(state, f'in state {state}')} (state {state}), "
                       "recover() re-enables it")
        if code == 0 and warn:
            detail += f"; controller warning {warn} ({ControllerWarn(warn).title['en']})"
        return DeviceFault(self.name, detail, code=name)


# the arm that sweeps the profiler (the cell config's device name): its preflight also needs
# the real-time report, which the sweep's pose log is read from (app/cell/xarm_realtime.py)
SWEEP_ARM = "measurement_arm"


def probe(name: str, cfg: ArmDevice) -> DeviceReport:
    """Preflight: connect without enabling the motors, read version, state and error/warning
    codes, disconnect, then read one frame of the real-time report (port 30000; a failure
    fails the measurement arm only). Never raises."""
    endpoint = f"{cfg.host}:{cfg.command_port}"
    try:
        arm = XArm(name, cfg)
    except DeviceFault as exc:
        return DeviceReport(name, BACKEND, endpoint, ok=False, state="misconfigured",
                            detail=str(exc))
    try:
        arm.connect(enable=False)
        st = arm.status()
    except DeviceUnreachable as exc:
        return DeviceReport(name, BACKEND, endpoint, ok=False, state="unreachable",
                            detail=str(exc))
    except DeviceFault as exc:
        return DeviceReport(name, BACKEND, endpoint, ok=False, state="no reports"
                            if exc.code == "NO_REPORT" else "fault", detail=str(exc))
    except Exception as exc:  # a probe reports, it does not crash the preflight
        return DeviceReport(name, BACKEND, endpoint, ok=False, state="fault",
                            detail=f"{type(exc).__name__}: {exc}")
    finally:
        arm.close()
    extra = {"sn": str(st["sn"]), "firmware": str(st["detail"]),
             "report": f"{cfg.report_port} ({REPORT_TYPES[cfg.report_port]})"}
    detail = ""
    try:
        probe_realtime(name, cfg.host, timeout_s=cfg.connect_timeout_s)
        extra["realtime"] = "30000"
    except DeviceFault as exc:
        extra["realtime"] = "unavailable"
        if name == SWEEP_ARM:
            return DeviceReport(name, BACKEND, endpoint, ok=False, state="no real-time report",
                                version=st["version"], extra=extra,
                                detail=f"{exc} — the scan sweep dates profile rows by it")
    if st["warn"]:
        extra["warn"] = str(st["warn"])
        detail = f"controller warning {st['warn']} ({ControllerWarn(st['warn']).title['en']})"
    if st["error"]:
        return DeviceReport(name, BACKEND, endpoint, ok=False, state=f"error {st['error']}",
                            version=st["version"], extra=extra,
                            detail=f"controller error {st['error']} "
                                   f"({controller_error(st['error'])}); recover before use")
    return DeviceReport(name, BACKEND, endpoint, ok=True,
                        state=STATES.get(st["state"], f"state {st['state']}"),
                        version=st["version"], detail=detail, extra=extra)
