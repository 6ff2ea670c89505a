"""The preflight of a cell (`frame cell check`): every device probed, the config cross-checked.

An integrator runs it before the workers: each device of the configuration is asked, through
its own adapter's `probe`, for its state and version, and the configuration is checked for what
no single device can see (two devices on one endpoint, two RealSense cameras without serials, a
segmenter without the homography its masks need, part families without LOOK poses).

Adapters are imported only for the backends the config uses, so a cell without a RealSense
needs no `pyrealsense2`; a missing or broken adapter is a failed row, not a crash. The probes
run at once, each in a daemon thread with its own deadline: a device that accepts a connection
and never answers is cut off and named, and cannot hold the process open (a thread pool's
workers are joined at exit, a daemon thread is not). Probes should not raise; whatever one does
anyway becomes that device's failed row.
"""

from __future__ import annotations

import importlib
import socket
import threading
import time
from collections.abc import Callable, Collection, Iterable, Mapping
from dataclasses import replace
from pathlib import Path
from urllib.parse import urlsplit

import yaml
from pydantic import BaseModel

from app.cell.config import (
    ArmDevice,
    CameraDevice,
    CellConfig,
    Devices,
    ProfilerDevice,
    SegmenterDevice,
    VlaDevice,
    VlmDevice,
)
from app.cell.devices import DeviceReport
from app.domain.spec import SpecificationInvalid, parse_specification

SHIPPED_SPECS = Path(__file__).resolve().parent.parent.parent / "specs"

# backend -> the adapter module whose `probe(name, cfg) -> DeviceReport` checks it
ADAPTERS: dict[str, str] = {
    "xarm": "app.cell.xarm",
    "ljx8000": "app.cell.ljx",
    "realsense": "app.cell.realsense",
    "openpi": "app.cell.openpi",
    "openai": "app.cell.vlm",
    "http": "app.cell.segmentation",
}
OFFLINE_BACKENDS = ("sim", "none")   # nothing to connect to
CONFIG_ROW = "config"

Probe = Callable[[str, BaseModel], DeviceReport]


def endpoint(device: BaseModel) -> str:
    """Where a device is reached, as the preflight prints it ("-" for sim and none)."""
    backend = getattr(device, "backend", "none")
    if backend in OFFLINE_BACKENDS:
        return "-"
    if isinstance(device, ArmDevice):
        return f"{device.host}:{device.command_port}"
    if isinstance(device, ProfilerDevice):
        return f"{device.host}:{device.command_port}"
    if isinstance(device, CameraDevice):
        return f"serial {device.serial}" if device.serial else "the only RealSense attached"
    if isinstance(device, VlaDevice):
        return device.url
    if isinstance(device, VlmDevice):
        return device.base_url or "-"
    if isinstance(device, SegmenterDevice):
        return device.url or "-"
    raise TypeError(f"not a device section: {type(device).__name__}")


def _network_endpoints(device: BaseModel) -> list[str]:
    """What a real device occupies on the network (an arm its host, a profiler its two
    host:ports, a server its URL's host:port), for the clash check."""
    if getattr(device, "backend", "none") in OFFLINE_BACKENDS:
        return []
    if isinstance(device, ArmDevice):
        # an xArm controller owns its address: the SDK always dials its fixed ports on it
        return [device.host.lower()]
    if isinstance(device, ProfilerDevice):
        return [f"{device.host.lower()}:{p}"
                for p in (device.command_port, device.high_speed_port)]
    url = getattr(device, "url", None) or getattr(device, "base_url", None)
    if not url:
        return []
    parts = urlsplit(url)
    try:
        port = parts.port
    except ValueError:
        return []
    default = 443 if parts.scheme in ("https", "wss") else 80
    return [f"{(parts.hostname or '').lower()}:{port or default}"]


def look_views_of(specs_dir: Path = SHIPPED_SPECS) -> dict[str, set[str]]:
    """Part family -> the LOOK view ids its specifications in `specs_dir` use.

    Files that are not valid `frame-spec/1` documents (specimens, world files) are skipped:
    the preflight is about the cell, not the specification library.
    """
    views: dict[str, set[str]] = {}
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)   # libyaml: ten times faster
    for path in sorted(specs_dir.glob("*.yaml")):
        try:
            document = yaml.load(path.read_text(encoding="utf-8"), Loader=loader)  # noqa: S506
        except (OSError, yaml.YAMLError):
            continue
        if not isinstance(document, dict) or document.get("schema") != "frame-spec/1":
            continue
        try:
            spec = parse_specification(document)
        except SpecificationInvalid:
            continue
        views.setdefault(spec.family, set()).update(v.id for v in spec.presentation.looks)
    return views


def _look_warnings(configured: Mapping[str, Mapping[str, object]],
                   look_views: Mapping[str, Collection[str]]) -> list[str]:
    """Part families the specifications use without LOOK poses here, views a calibrated family
    lacks, and families calibrated that no specification uses."""
    warnings: list[str] = []
    absent = sorted(f for f in look_views if not configured.get(f))
    if absent:
        warnings.append(f"no LOOK poses for the part families {', '.join(absent)}")
    for family in sorted(set(look_views) & set(configured)):
        missing = sorted(set(look_views[family]) - set(configured[family]))
        if missing and configured[family]:
            warnings.append(f"poses.look.{family} lacks the views {', '.join(missing)}")
    unknown = sorted(set(configured) - set(look_views))
    if unknown:
        warnings.append(f"LOOK poses for families no specification uses: {', '.join(unknown)}")
    return warnings


def static_check(config: CellConfig,
                 look_views: Mapping[str, Collection[str]]) -> DeviceReport:
    """The config row (its endpoint the cell id): misconfigurations (ok=False) and warnings
    no device probe can see."""
    devices = config.devices
    errors: list[str] = []
    warnings: list[str] = []

    owners: dict[str, list[str]] = {}
    for name in Devices.model_fields:
        for ep in _network_endpoints(getattr(devices, name)):
            owners.setdefault(ep, [])
            if name not in owners[ep]:
                owners[ep].append(name)
    errors += [f"{' and '.join(names)} share the endpoint {ep}"
               for ep, names in owners.items() if len(names) > 1]

    cameras = [(n, getattr(devices, n)) for n in ("wrist_camera", "top_camera")]
    real = [(n, c) for n, c in cameras if c.backend == "realsense"]
    if len(real) == 2:
        if not all(c.serial for _, c in real):
            errors.append("wrist_camera and top_camera are both realsense: each needs its "
                          "serial (devices.<camera>.serial) to tell them apart")
        elif real[0][1].serial == real[1][1].serial:
            errors.append(f"wrist_camera and top_camera have the same serial "
                          f"{real[0][1].serial}")

    if devices.segmenter.backend == "http" and config.calibration.table_homography is None:
        errors.append("calibration.table_homography is missing: the http segmenter's masks "
                      "are mapped to scan windows through it")
    if devices.wrist_camera.backend == "realsense" and config.calibration.wrist_hand_eye is None:
        warnings.append("calibration.wrist_hand_eye is missing for the realsense wrist camera")
    if devices.top_camera.backend == "realsense" and config.calibration.top_camera_to_base is None:
        warnings.append("calibration.top_camera_to_base is missing for the realsense top camera")

    if look_views:    # without specifications there is nothing to hold the LOOK poses to
        warnings += _look_warnings(config.poses.look, look_views)

    detail = "; ".join(errors + [f"warning: {w}" for w in warnings])
    state = "misconfigured" if errors else ("warnings" if warnings else "consistent")
    return DeviceReport(device=CONFIG_ROW, backend="-", endpoint=config.cell_id,
                        ok=not errors, state=state, detail=detail,
                        extra={"errors": str(len(errors)), "warnings": str(len(warnings))})


def _bounded(device: BaseModel, timeout_s: float) -> BaseModel:
    """The device section with its own connect/answer timeout capped at the preflight's."""
    updates: dict[str, float | int] = {}
    for field in ("connect_timeout_s", "timeout_s"):
        if hasattr(device, field):
            updates[field] = min(float(getattr(device, field)), timeout_s)
    if isinstance(device, ProfilerDevice):
        updates["timeout_ms"] = max(1, min(device.timeout_ms, int(timeout_s * 1000)))
    return device.model_copy(update=updates)


def _load_probe(backend: str) -> Probe:
    """The adapter's probe; ImportError (or whatever the import raised) if it is unusable."""
    module = importlib.import_module(ADAPTERS[backend])
    probe = getattr(module, "probe", None)
    if not callable(probe):
        raise ImportError(f"{ADAPTERS[backend]} has no probe function")
    return probe  # type: ignore[no-any-return]


def _failed(name: str, device: BaseModel, state: str, detail: str) -> DeviceReport:
    return DeviceReport(device=name, backend=str(getattr(device, "backend", "?")),
                        endpoint=endpoint(device), ok=False, state=state, detail=detail)


def _run_probes(pending: list[tuple[str, BaseModel, Probe]],
                timeout_s: float) -> dict[str, DeviceReport]:
    """Run the probes at once, each in a daemon thread, and collect what each one answered by
    the deadline; a probe still running then, or one that raised, is its device's failed row."""
    results: dict[str, DeviceReport | BaseException] = {}

    def run(name: str, device: BaseModel, probe: Probe) -> None:
        try:
            results[name] = probe(name, device)
        except BaseException as exc:  # a probe's failure is its row
            results[name] = exc

    threads = [threading.Thread(target=run, args=job, daemon=True, name=f"probe-{job[0]}")
               for job in pending]
    for thread in threads:
        thread.start()
    deadline = time.monotonic() + timeout_s
    reports: dict[str, DeviceReport] = {}
    for (name, device, _), thread in zip(pending, threads, strict=True):
        thread.join(max(0.0, deadline - time.monotonic()))
        outcome = results.get(name)
        if thread.is_alive() or outcome is None:
            reports[name] = _failed(name, device, "timeout",
                                    f"no answer within {timeout_s:g} s at {endpoint(device)}")
        elif isinstance(outcome, BaseException):
            reports[name] = _failed(name, device, "probe failed",
                                    f"{type(outcome).__name__}: {outcome}")
        elif not isinstance(outcome, DeviceReport):
            reports[name] = _failed(name, device, "probe failed",
                                    f"the probe returned {type(outcome).__name__}, "
                                    f"not a DeviceReport")
        else:
            reports[name] = replace(outcome, device=name)
    return reports


def check_cell(config: CellConfig, *, timeout_s: float = 5.0,
               look_views: Mapping[str, Collection[str]] | None = None,
               probes: Mapping[str, Probe] | None = None) -> list[DeviceReport]:
    """Probe every device of the cell concurrently, each within `timeout_s`, then add the
    config row; one report per device in the config's order, the config row last.

    `look_views` (family -> LOOK view ids) defaults to the shipped specifications'; `probes`
    (backend -> probe) replaces the adapters' own, for a cell with a custom adapter.
    """
    if timeout_s <= 0:
        raise ValueError(f"timeout_s must be positive, not {timeout_s}")
    reports: dict[str, DeviceReport] = {}
    pending: list[tuple[str, BaseModel, Probe]] = []
    loaded: dict[str, Probe | Exception] = dict(probes or {})
    for name in Devices.model_fields:
        device = getattr(config.devices, name)
        backend = device.backend
        if backend in OFFLINE_BACKENDS:
            state = "simulated" if backend == "sim" else "not used"
            reports[name] = DeviceReport(device=name, backend=backend, endpoint="-", ok=True,
                                         state=state)
            continue
        if backend not in loaded:
            # imported here, before the clock starts: importing cv2 or pyrealsense2 is slow
            try:
                loaded[backend] = _load_probe(backend)
            except Exception as exc:  # a broken adapter is a failed row
                loaded[backend] = exc
        probe = loaded[backend]
        if isinstance(probe, Exception):
            reports[name] = _failed(name, device, "adapter unavailable",
                                    f"{type(probe).__name__}: {probe}")
        else:
            pending.append((name, _bounded(device, timeout_s), probe))

    # xarm-python-sdk sets a process-wide default socket timeout whenever it connects; two
    # arms connecting at once leave it set, so the preflight puts the caller's back
    default_timeout = socket.getdefaulttimeout()
    try:
        reports.update(_run_probes(pending, timeout_s))
    finally:
        socket.setdefaulttimeout(default_timeout)

    views = look_views if look_views is not None else look_views_of()
    ordered = [reports[name] for name in Devices.model_fields]
    return ordered + [static_check(config, views)]


def failures(reports: Iterable[DeviceReport]) -> list[DeviceReport]:
    """The reports that make the preflight fail."""
    return [r for r in reports if not r.ok]


def failure_line(report: DeviceReport) -> str:
    """One failing report as the last lines of `frame cell check` name it."""
    where = (f"of cell {report.endpoint}" if report.device == CONFIG_ROW
             else f"({report.backend} at {report.endpoint})")
    reason = f"{report.state}: {report.detail}" if report.detail else report.state
    return f"FAIL {report.device} {where}: {reason}"


def render_table(reports: Iterable[DeviceReport]) -> str:
    """The reports as a fixed-width terminal table, the detail last and unclipped."""
    header = ("DEVICE", "BACKEND", "ENDPOINT", "OK", "STATE", "VERSION", "DETAIL")
    rows = [header] + [(r.device, r.backend, r.endpoint, "ok" if r.ok else "FAIL", r.state,
                        r.version or "-", r.detail) for r in reports]
    widths = [max(len(row[i]) for row in rows) for i in range(len(header) - 1)]
    lines = ["  ".join([c.ljust(w) for c, w in zip(row[:-1], widths, strict=True)]
                       + [row[-1]]).rstrip() for row in rows]
    return "\n".join(lines)
