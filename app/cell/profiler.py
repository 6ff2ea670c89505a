"""The profiler role on real hardware: SCAN sweeps the LJ-X8000 over the scan station with the
measurement arm and stores each sweep as a `frame-scan` height map with its pose log.

Region frame -> station. The manipulator presents the part with the scanned face centred on the
scan station: the face's centre (u_c, v_c) = (size_u / 2, size_v / 2) (its region's extent in
the specification) lies under the midpoint M of `poses.scan.start`/`end`, v runs along
`poses.scan.sweep_axis` (unit a) and u across it (unit b, so that u, v and the table normal are
right-handed). This is the convention the simulated cell places parts by (about the face centre,
with a small as-placed deviation the measurement finds in the datum frame). The head's X = 0
lies `u_offset_mm` from the TCP along +u (calibrated at the station). For a patch
[u0, u1] x [v0, v1] the arm centres the head over the patch laterally, u_h = (u0 + u1) / 2, and
sweeps v: the TCP is at `M + a (v - v_c) + b (u_h - u_offset - u_c)`, at the station start's
height and orientation. A sweep that leaves the station (start to end) is refused before
anything moves. Profile column j is at u = u_h + X_j; only the columns over [u0, u1] are kept.

One sweep, dated by the devices' own clocks, never by when data reaches the host:
1. approach the sweep's start; arm the measurement arm's controller output `sync_output` to
   switch on when the TCP comes within `sync_radius_mm` of the patch's leading edge
   (`set_cgpio_digital_with_xyz`); that output is wired to the profiler's encoder input, so
   the encoder count in each profile's header tells which profiles were taken after the arm
   passed that point;
2. start the arm's real-time pose log (port 30000: every sample stamped by the arm
   controller's clock, `app/cell/xarm_realtime.py`) and the profiler's high-speed stream; move
   to the sweep's end at the plan's v_s; stop both and switch the output off again;
3. date the profiles on the arm's clock: the first profile whose encoder count changed was
   triggered within one sampling period after the edge, so profile k is at
   `t_edge + (trigger_k - trigger_edge + 1/2) / f`, where t_edge is when the (cleaned, steady)
   pose log passed the point the output fired at, plus the calibrated `sync_lag_s`. The
   half-period is the edge's unknown phase: at most half a row pitch in v either way.

Only the profiles whose v lies inside the patch are kept: the map's commanded grid starts at
`patch_v_mm[0]`, and its `row_time_s` and the pose log let the measurement place each kept row
at its true v (`sweep.synchronize_sweep`). A two-direction plan sweeps back the same way. A
stream whose encoder count never changes (the sync edge did not arrive: wiring, or the encoder
input not counting) or changes more than once is a DeviceFault naming it. Faults from the arm
or the profiler propagate (the worker records ActionFailed); the stream and the log are
stopped first.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from contextlib import suppress
from dataclasses import replace
from typing import Any

import numpy as np

from app.cell.config import CellConfig, Pose
from app.cell.devices import DeviceFault, SweepArm
from app.cell.ljx import LjxProfiler, TimedLjxBatch
from app.cell.pose_log import CleanedLog, clean_pose_log, time_at
from app.domain.acquisition import AcquisitionPlan
from app.domain.episode import events as ev
from app.domain.episode.measurement import plan_from_dict
from app.domain.metrology.ljx import UNIT_MM, ljx_height_map
from app.domain.metrology.scan import HeightMap, scan_to_bytes
from app.ledger import BlobStore, ClaimedCommand
from app.workers.runner import DeviceError, Handler

AXES = {"x": (1.0, 0.0), "-x": (-1.0, 0.0), "y": (0.0, 1.0), "-y": (0.0, -1.0)}


def cross_axis(axis: np.ndarray) -> np.ndarray:
    """The table direction of +u for sweep (v) direction `axis`: u x v = +z."""
    return np.array([axis[1], -axis[0]])


class CellProfiler:
    """The measurement arm and the LJ-X8000 behind the SCAN command."""

    def __init__(self, cfg: CellConfig, arm: SweepArm, ljx: LjxProfiler, blobs: BlobStore, *,
                 face_centre: Callable[[str, str], tuple[float, float]],
                 z_offset_mm: float = 0.0, u_offset_mm: float = 0.0,
                 pose_smoothing_s: float = 0.04) -> None:
        """`face_centre(specification, region)` is the region's centre (u_c, v_c) in its frame
        (the catalogue's region extent, in production); `z_offset_mm`: the calibrated
        region-frame w of the head's Z = 0; `u_offset_mm`: the head's X = 0 from the TCP along
        +u; `pose_smoothing_s`: the window the arm's pose log is smoothed over
        (app/cell/pose_log.py). The sweep synchronisation comes from `cfg.poses.scan`."""
        self.cfg, self.arm, self.ljx, self.blobs = cfg, arm, ljx, blobs
        self.face_centre = face_centre
        self.z_offset_mm, self.u_offset_mm = z_offset_mm, u_offset_mm
        self.pose_smoothing_s = pose_smoothing_s
        station = cfg.poses.scan
        self.axis = np.array(AXES[station.sweep_axis])
        self.cross = cross_axis(self.axis)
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

    @staticmethod
    def head_u(plan: AcquisitionPlan) -> float:
        """Region-frame u of the head's X = 0 during the plan's sweeps: the patch's centre."""
        return 0.5 * (plan.patch_u_mm[0] + plan.patch_u_mm[1])

    def pose_at(self, v_mm: float, plan: AcquisitionPlan, centre: tuple[float, float]) -> Pose:
        """The TCP pose with the head over region-frame (head_u(plan), v_mm) of a face whose
        centre `centre` (u_c, v_c) lies at the station midpoint."""
        u_c, v_c = centre
        x, y = (self.mid + self.axis * (v_mm - v_c)
                + self.cross * (self.head_u(plan) - self.u_offset_mm - u_c))
        return self.cfg.poses.scan.start.model_copy(update={"x": float(x), "y": float(y)})

    def v_of(self, pose: Pose, centre: tuple[float, float]) -> float:
        """Region-frame v (mm) of a TCP pose: its offset along the sweep axis."""
        return centre[1] + float(np.dot(np.array([pose.x, pose.y]) - self.mid, self.axis))

    # ---- SCAN -----------------------------------------------------------------------------

    def scan(self, cmd: ClaimedCommand) -> ev.Event:
        """Sweep the planned patch (twice for a two-direction plan) and store the height maps."""
        p = cmd.payload
        plan = plan_from_dict(p["plan"])
        centre = self.face_centre(p["specification"], p["region"])
        v0, v1 = plan.patch_v_mm
        half = 0.5 * self.station_length + 1e-6
        reach = max(abs(v0 - plan.lead_mm - centre[1]), abs(v1 + plan.lead_mm - centre[1]))
        if reach > half:
            raise DeviceError(f"the sweep over v {v0 - plan.lead_mm:g}..{v1 + plan.lead_mm:g} "
                              f"mm (patch {v0:g}..{v1:g} mm plus {plan.lead_mm:g} mm lead) "
                              f"reaches {reach:.1f} mm from the face centre v = "
                              f"{centre[1]:g} mm; the scan station (poses.scan) reaches "
                              f"{0.5 * self.station_length:.1f} mm either side of its midpoint")
        started = time.monotonic()
        self.ljx.open()
        held = self.ljx.configure(plan.window.center_mm, plan.window.range_mm, plan.f_s_hz,
                                  z_offset_mm=self.z_offset_mm)
        maps: list[HeightMap] = []
        sweeps: list[dict[str, Any]] = []
        for direction in (1, -1)[:plan.directions]:
            hm, info = self._sweep(plan, p["region"], centre, direction)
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

    def _sweep(self, plan: AcquisitionPlan, region: str, centre: tuple[float, float],
               direction: int) -> tuple[HeightMap, dict[str, Any]]:
        v0, v1 = plan.patch_v_mm
        ends = (v0 - plan.lead_mm, v1 + plan.lead_mm)
        first, last = (ends if direction == 1 else ends[::-1])
        start, end = self.pose_at(first, plan, centre), self.pose_at(last, plan, centre)
        station = self.cfg.poses.scan
        io = station.sync_output
        sync_v = v0 if direction == 1 else v1          # the patch's leading edge
        self.arm.move_to(start)
        self.arm.set_output(io, 0)
        self.arm.output_at(io, 1, self.pose_at(sync_v, plan, centre), station.sync_radius_mm)
        log = self.arm.pose_log().start()
        streaming, logging = False, True
        try:
            self.ljx.start_high_speed()
            streaming = True
            self.arm.move_to(end, speed_mm_s=plan.v_s_mm_s)
            logging = False
            times, poses = log.stop()
            streaming = False
            batch = self.ljx.stop_high_speed()
        finally:
            if streaming:
                with suppress(DeviceFault):   # the motion's own fault is the one to report
                    self.ljx.stop_high_speed()
            if logging:
                with suppress(Exception):     # likewise: the motion's fault is reported
                    log.stop(await_settled=False)
            with suppress(DeviceFault):
                self.arm.set_output(io, 0)
        vs = np.array([self.v_of(pose, centre) for pose in poses])
        steady = self._steady(plan, ends)
        cleaned = clean_pose_log(times, vs, self.pose_smoothing_s, steady)
        # the TCP enters the output's radius this far before the point it was armed at
        edge_v = sync_v - direction * station.sync_radius_mm
        row_t, k_edge, t_edge = self._row_times(batch, plan, cleaned, edge_v, direction,
                                                steady)
        kept = self._over_patch(row_t, cleaned, plan, direction)
        tc = batch.trigger_count.astype(np.int64)
        u_head = self.head_u(plan)
        sub = _columns(_rows(batch, kept), u_head, plan.patch_u_mm, self.ljx.name)
        hm = ljx_height_map(sub, pitch_v_mm=plan.pitch_v_mm, origin_v_mm=v0,
                            z_center_mm=plan.window.center_mm, z_range_mm=plan.window.range_mm,
                            region_id=region, calibration_id=self.cfg.cell_id,
                            direction=direction, z_offset_mm=self.z_offset_mm,
                            u_offset_mm=u_head, trigger_hz=plan.f_s_hz,
                            first_trigger_s=float(row_t[kept.start]))
        hm = replace(hm, pose_time_s=cleaned.times, pose_v_mm=cleaned.v)
        info = {"direction": direction, "start": start.model_dump(), "end": end.model_dump(),
                "head_u_mm": u_head, "columns_kept": int(sub.height_raw.shape[1]),
                "v_s_mm_s": plan.v_s_mm_s, "profiles_received": int(len(tc)),
                "profiles_kept": kept.stop - kept.start,
                "first_trigger_count": int(tc[kept.start]), "pose_samples": int(len(times)),
                "pose_samples_trimmed": cleaned.trimmed,
                "sync": {"output": io, "v_mm": edge_v, "trigger_count": int(tc[k_edge]),
                         "arm_time_s": t_edge, "lag_s": station.sync_lag_s}}
        return hm, info

    def _row_times(self, batch: TimedLjxBatch, plan: AcquisitionPlan, log: CleanedLog,
                   edge_v: float, direction: int,
                   steady: tuple[float, float]) -> tuple[np.ndarray, int, float]:
        """Each profile's trigger instant on the arm's clock ((N,) s), the index of the first
        profile after the sync edge, and the edge's arm time (see the module docstring).
        `steady` is the stretch of v crossed at constant speed (the log's kept range): a sync
        point in it before the log's first sample there is dated at that speed."""
        enc = batch.encoder_count.astype(np.int64)
        changed = np.flatnonzero(enc != enc[0])
        io = self.cfg.poses.scan.sync_output
        if len(changed) == 0:
            raise DeviceFault(self.ljx.name, f"the encoder count stayed {int(enc[0])} through "
                                             f"all {len(enc)} profiles: the sync edge of the "
                                             f"measurement arm's output {io} never reached the "
                                             "profiler's encoder input (its wiring, or the "
                                             "encoder input setting)")
        k = int(changed[0])
        if np.any(enc[k:] != enc[k]):
            values = sorted({int(e) for e in enc})
            raise DeviceFault(self.ljx.name, f"the encoder count took {len(values)} values "
                                             f"({values[:5]}) during one sweep; one sync edge "
                                             "was expected")
        start = steady[0] if direction > 0 else -steady[1]
        at = time_at(CleanedLog(log.times, log.v * direction), edge_v * direction, start)
        if at is None:
            raise DeviceFault(self.arm.name, f"the pose log's steady stretch does not reach the "
                                             f"sync point v = {edge_v:g} mm")
        t_edge = at + self.cfg.poses.scan.sync_lag_s
        ticks = batch.trigger_count.astype(np.int64) - int(batch.trigger_count[k])
        return t_edge + (ticks + 0.5) / plan.f_s_hz, k, t_edge

    def _steady(self, plan: AcquisitionPlan, ends: tuple[float, float]) -> tuple[float, float]:
        """The stretch of v the sweep crosses at its commanded speed: its ends less the
        distance the arm needs to reach v_s at its configured acceleration (and a millimetre),
        but never cutting into the patch."""
        accel = self.cfg.devices.measurement_arm.acc_mm_s2
        ramp = plan.v_s_mm_s ** 2 / (2 * accel) + 1.0
        margin = min(ramp, max(0.0, plan.lead_mm - 0.5))
        return ends[0] + margin, ends[1] - margin

    def _over_patch(self, row_t: np.ndarray, log: CleanedLog, plan: AcquisitionPlan,
                    direction: int) -> slice:
        """The contiguous profiles taken while the logged v moved through the patch."""
        row_v = np.interp(row_t, log.times, log.v)
        inside = ((row_t >= log.times[0]) & (row_t <= log.times[-1])
                  & (row_v >= plan.patch_v_mm[0]) & (row_v <= plan.patch_v_mm[1]))
        moving = np.diff(row_v, prepend=np.nan) * direction > 0
        idx = np.flatnonzero(inside & moving)
        if len(idx) < 2:
            raise DeviceFault(self.ljx.name, f"{len(idx)} of {len(row_t)} profiles were taken "
                                             f"while the arm crossed the patch "
                                             f"{plan.patch_v_mm[0]:g}..{plan.patch_v_mm[1]:g} mm")
        return slice(int(idx[0]), int(idx[-1]) + 1)


def _columns(batch: TimedLjxBatch, u_head: float, patch_u: tuple[float, float],
             device: str) -> TimedLjxBatch:
    """The batch restricted to the profile columns over the patch's u range (the head's field
    of view is wider than most patches); DeviceFault if fewer than two columns fall in it."""
    x = u_head + (batch.x_start + batch.x_pitch * np.arange(batch.height_raw.shape[1])) * UNIT_MM
    tol = 1e-6 + 1e-9 * abs(u_head)
    idx = np.flatnonzero((x >= patch_u[0] - tol) & (x <= patch_u[1] + tol))
    if len(idx) < 2:
        raise DeviceFault(device, f"the profile spans u {x[0]:g}..{x[-1]:g} mm, which does not "
                                  f"cover the patch u {patch_u[0]:g}..{patch_u[1]:g} mm")
    cols = slice(int(idx[0]), int(idx[-1]) + 1)
    lum = batch.luminance
    return replace(batch, height_raw=batch.height_raw[:, cols],
                   luminance=None if lum is None else lum[:, cols],
                   x_start=int(batch.x_start + batch.x_pitch * cols.start))


def _rows(batch: TimedLjxBatch, rows: slice) -> TimedLjxBatch:
    """The batch restricted to a contiguous range of profiles."""
    lum = batch.luminance
    return replace(batch, height_raw=batch.height_raw[rows],
                   trigger_count=batch.trigger_count[rows], encoder_count=batch.encoder_count[rows],
                   luminance=None if lum is None else lum[rows],
                   host_time_s=batch.host_time_s[rows])
