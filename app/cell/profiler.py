"""The profiler role on real hardware: SCAN sweeps the LJ-X8000 over the scan station with the
measurement arm and stores each sweep as a `frame-scan` height map with its pose log.

Region frame -> station: the acquisition plan's patch runs along v from `patch_v_mm[0]` to
`patch_v_mm[1]` (plus `lead_mm` of run-up and run-out on each side). The part lies on the scan
station with the centre of that patch under the midpoint of `poses.scan.start`/`end`, and v runs
along `poses.scan.sweep_axis`; so the TCP is at `M + a (v - v_mid)` (M the station midpoint, a the
axis unit vector, v_mid the patch centre), at the station start's height and orientation. A sweep
longer than the station (start to end) is refused before anything moves.

One sweep: approach its start at the arm's own speed, start the profiler's high-speed stream and
a thread logging the arm's pose (~50 Hz, host monotonic clock, the clock the profiler callbacks
are stamped with), move to the sweep's end at the plan's v_s, stop both. The profiler streams
from before the arm starts until after it stops, so only the profiles whose logged v lies inside
the patch are kept: the map's commanded grid starts at `patch_v_mm[0]`, and its `row_time_s` and
the pose log let the measurement place each kept row at its true v (`sweep.synchronize_sweep`).
A two-direction plan sweeps back the same way. Faults from the arm or the profiler propagate
(the worker records ActionFailed); the stream and the pose log are stopped first.
"""

from __future__ import annotations

import threading
import time
from contextlib import suppress
from dataclasses import replace
from typing import Any

import numpy as np

from app.cell.config import CellConfig, Pose
from app.cell.devices import Arm, DeviceFault
from app.cell.ljx import LjxProfiler, TimedLjxBatch
from app.domain.acquisition import AcquisitionPlan
from app.domain.episode import events as ev
from app.domain.episode.measurement import plan_from_dict
from app.domain.metrology.ljx import ljx_height_map
from app.domain.metrology.scan import HeightMap, scan_to_bytes
from app.ledger import BlobStore, ClaimedCommand
from app.workers.runner import DeviceError, Handler

AXES = {"x": (1.0, 0.0), "-x": (-1.0, 0.0), "y": (0.0, 1.0), "-y": (0.0, -1.0)}


class PoseLog:
    """A daemon thread sampling `arm.position()` into (host time s, v mm) pairs until stopped.

    Each sample is stamped at the midpoint of its request; a failed read ends the log and is
    re-raised by `stop()`.
    """

    def __init__(self, arm: Arm, to_v: Any, hz: float = 50.0) -> None:
        if hz <= 0:
            raise ValueError("the pose log rate must be positive")
        self.arm, self.to_v, self.period = arm, to_v, 1.0 / hz
        self.times: list[float] = []
        self.v: list[float] = []
        self._stop = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name=f"pose-log-{arm.name}",
                                        daemon=True)

    def start(self) -> PoseLog:
        """Take the first sample now, then keep sampling from the thread."""
        self._sample()
        self._thread.start()
        return self

    def _sample(self) -> None:
        before = time.monotonic()
        pose = self.arm.position()
        stamp = 0.5 * (before + time.monotonic())
        if not self.times or stamp > self.times[-1]:
            self.times.append(stamp)
            self.v.append(float(self.to_v(pose)))

    def _run(self) -> None:
        while not self._stop.wait(self.period):
            try:
                self._sample()
            except BaseException as exc:  # re-raised in stop(): the sweep then fails
                self._error = exc
                return

    def stop(self) -> tuple[np.ndarray, np.ndarray]:
        """End the log after one last sample; ((K,) times s, (K,) v mm)."""
        self._stop.set()
        self._thread.join()
        if self._error is not None:
            raise self._error
        self._sample()
        return np.array(self.times, dtype=np.float64), np.array(self.v, dtype=np.float64)


class CellProfiler:
    """The measurement arm and the LJ-X8000 behind the SCAN command."""

    def __init__(self, cfg: CellConfig, arm: Arm, ljx: LjxProfiler, blobs: BlobStore, *,
                 z_offset_mm: float = 0.0, u_offset_mm: float = 0.0,
                 pose_log_hz: float = 50.0) -> None:
        """`z_offset_mm` / `u_offset_mm`: the calibrated region-frame w of the head's Z = 0 and
        u of its X = 0 at the scan station (see `ljx_height_map`)."""
        self.cfg, self.arm, self.ljx, self.blobs = cfg, arm, ljx, blobs
        self.z_offset_mm, self.u_offset_mm = z_offset_mm, u_offset_mm
        self.pose_log_hz = pose_log_hz
        station = cfg.poses.scan
        self.axis = np.array(AXES[station.sweep_axis])
        self.mid = 0.5 * (np.array([station.start.x, station.start.y])
                          + np.array([station.end.x, station.end.y]))
        self.station_length = float(np.hypot(station.end.x - station.start.x,
                                             station.end.y - station.start.y))
        d = cfg.devices
        self.backend = f"{d.measurement_arm.backend}+{d.profiler.backend}"

    def handlers(self) -> dict[str, Handler]:
        """Command type -> handler."""
        return {"Scan": self.scan}

    def close(self) -> None:
        """Release the profiler and the measurement arm (when the worker stops)."""
        self.ljx.close()
        self.arm.close()

    # ---- geometry -------------------------------------------------------------------------

    def pose_at(self, v_mm: float, plan: AcquisitionPlan) -> Pose:
        """The TCP pose over region-frame v (mm) of the plan's patch."""
        v_mid = 0.5 * (plan.patch_v_mm[0] + plan.patch_v_mm[1])
        x, y = self.mid + self.axis * (v_mm - v_mid)
        return self.cfg.poses.scan.start.model_copy(update={"x": float(x), "y": float(y)})

    def v_of(self, pose: Pose, plan: AcquisitionPlan) -> float:
        """Region-frame v (mm) of a TCP pose: its offset along the sweep axis."""
        v_mid = 0.5 * (plan.patch_v_mm[0] + plan.patch_v_mm[1])
        return v_mid + float(np.dot(np.array([pose.x, pose.y]) - self.mid, self.axis))

    # ---- SCAN -----------------------------------------------------------------------------

    def scan(self, cmd: ClaimedCommand) -> ev.Event:
        """Sweep the planned patch (twice for a two-direction plan) and store the height maps."""
        p = cmd.payload
        plan = plan_from_dict(p["plan"])
        v0, v1 = plan.patch_v_mm
        length = v1 - v0 + 2 * plan.lead_mm
        if length > self.station_length + 1e-6:
            raise DeviceError(f"the sweep of {length:.1f} mm (patch {v0:g}..{v1:g} mm plus "
                              f"{plan.lead_mm:g} mm lead each side) is longer than the scan "
                              f"station's {self.station_length:.1f} mm (poses.scan)")
        started = time.monotonic()
        self.ljx.open()
        held = self.ljx.configure(plan.window.center_mm, plan.window.range_mm, plan.f_s_hz,
                                  z_offset_mm=self.z_offset_mm)
        maps: list[HeightMap] = []
        sweeps: list[dict[str, Any]] = []
        for direction in (1, -1)[:plan.directions]:
            hm, info = self._sweep(plan, p["region"], direction)
            maps.append(hm)
            sweeps.append(info)
        # The file names what was asked, not which command asked (as the simulated profiler).
        shas = [self.blobs.put(scan_to_bytes(hm, {"requested_region": p["region"]}))
                for hm in maps]
        prov = {"sweeps": sweeps, "profiler": self.ljx.name, "arm": self.arm.name,
                "held": {"z_center_mm": held.z_center_mm, "z_range_mm": held.z_range_mm,
                         "frequency_hz": held.frequency_hz},
                "z_offset_mm": self.z_offset_mm, "u_offset_mm": self.u_offset_mm}
        return ev.ScanAcquired(command_id=cmd.command_id, region=p["region"], scan_sha256=shas[0],
                               reverse_scan_sha256=shas[1] if len(shas) > 1 else None,
                               shape=maps[0].shape, backend=self.backend,
                               duration_s=round(time.monotonic() - started, 3), provenance=prov)

    def _sweep(self, plan: AcquisitionPlan, region: str, direction: int
               ) -> tuple[HeightMap, dict[str, Any]]:
        v0, v1 = plan.patch_v_mm
        ends = (v0 - plan.lead_mm, v1 + plan.lead_mm)
        first, last = (ends if direction == 1 else ends[::-1])
        start, end = self.pose_at(first, plan), self.pose_at(last, plan)
        self.arm.move_to(start)
        log = PoseLog(self.arm, lambda pose: self.v_of(pose, plan), self.pose_log_hz).start()
        streaming = False
        try:
            self.ljx.start_high_speed()
            streaming = True
            self.arm.move_to(end, speed_mm_s=plan.v_s_mm_s)
            streaming = False
            batch = self.ljx.stop_high_speed()
        finally:
            if streaming:
                with suppress(DeviceFault):   # the motion's own fault is the one to report
                    self.ljx.stop_high_speed()
            times, vs = log.stop()
        kept = self._over_patch(batch, times, vs, plan, direction)
        t0 = batch.first_trigger_s(plan.f_s_hz)
        tc = batch.trigger_count.astype(np.int64)
        sub = _rows(batch, kept)
        first_trigger = t0 + (int(tc[kept.start]) - int(tc[0])) / plan.f_s_hz
        hm = ljx_height_map(sub, pitch_v_mm=plan.pitch_v_mm, origin_v_mm=v0,
                            z_center_mm=plan.window.center_mm, z_range_mm=plan.window.range_mm,
                            region_id=region, calibration_id=self.cfg.cell_id,
                            direction=direction, z_offset_mm=self.z_offset_mm,
                            u_offset_mm=self.u_offset_mm, trigger_hz=plan.f_s_hz,
                            first_trigger_s=first_trigger)
        hm = replace(hm, pose_time_s=times, pose_v_mm=vs)
        info = {"direction": direction, "start": start.model_dump(), "end": end.model_dump(),
                "v_s_mm_s": plan.v_s_mm_s, "profiles_received": int(len(tc)),
                "profiles_kept": kept.stop - kept.start,
                "first_trigger_count": int(tc[kept.start]), "pose_samples": int(len(times))}
        return hm, info

    def _over_patch(self, batch: TimedLjxBatch, times: np.ndarray, vs: np.ndarray,
                    plan: AcquisitionPlan, direction: int) -> slice:
        """The contiguous profiles taken while the logged v moved through the patch."""
        t0 = batch.first_trigger_s(plan.f_s_hz)
        ticks = batch.trigger_count.astype(np.int64) - int(batch.trigger_count[0])
        row_t = t0 + ticks / plan.f_s_hz
        row_v = np.interp(row_t, times, vs)
        inside = ((row_t >= times[0]) & (row_t <= times[-1]) & (row_v >= plan.patch_v_mm[0])
                  & (row_v <= plan.patch_v_mm[1]))
        moving = np.diff(row_v, prepend=np.nan) * direction > 0
        idx = np.flatnonzero(inside & moving)
        if len(idx) < 2:
            raise DeviceFault(self.ljx.name, f"{len(idx)} of {len(row_t)} profiles were taken "
                                             f"while the arm crossed the patch "
                                             f"{plan.patch_v_mm[0]:g}..{plan.patch_v_mm[1]:g} mm")
        return slice(int(idx[0]), int(idx[-1]) + 1)


def _rows(batch: TimedLjxBatch, rows: slice) -> TimedLjxBatch:
    """The batch restricted to a contiguous range of profiles."""
    lum = batch.luminance
    return replace(batch, height_raw=batch.height_raw[rows],
                   trigger_count=batch.trigger_count[rows], encoder_count=batch.encoder_count[rows],
                   luminance=None if lum is None else lum[rows],
                   host_time_s=batch.host_time_s[rows])
