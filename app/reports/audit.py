"""The audit report: one model that the JSON, HTML and PDF forms all render.

The model is `build_report` (the ledger's projection of the episode) plus what the plots need.
For each admitted scan that is a re-measurement: the stored sweeps are registered and
reconstructed by the same code the episode ran (`reconstruct_scene`), so the datum frame and
the fitted circles and groove footprints drawn on the height map are the ones the evidence came
from, recomputed from the blobs an auditor holds rather than copied from the events. Geometry is
given both in the datum frame (where the specification's basic locations live) and in the scan
frame (where the height map is drawn). The height map itself is kept out of the JSON: it is
downsampled for display and carried beside the model.

Nothing here reads a clock: the same events and blobs give the same model, byte for byte.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from datetime import datetime
from typing import Any, Literal

import numpy as np

from app.domain.episode import events as ev
from app.domain.episode.measurement import admissibility, region_geometry, register
from app.domain.metrology.counterbore import evaluate_counterbore
from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.groove import evaluate_groove
from app.domain.metrology.measure import reconstruct_scene
from app.domain.metrology.model import RegionGeometry
from app.domain.metrology.openings import locate_circular, locate_groove
from app.domain.metrology.scan import HeightMap, ScanFormatError
from app.domain.metrology.scene import Scene
from app.domain.report import build_report
from app.domain.spec import SpecIndex
from app.ledger import BlobCorrupted, BlobNotFound
from app.service import Episode

MAX_DISPLAY_PX = 600          # long side of a displayed height map
_CIRCLE_POINTS = 73
ScanLoader = Callable[[ev.ScanAcquired], Sequence[HeightMap]]
Pair = list[float]


@dataclass(frozen=True, eq=False)
class ScanView:
    """One admitted acquisition as its plot draws it.

    ``data`` is the JSON-safe overlay (in the report); ``image`` the ``(Nv, Nu)`` residual
    height over datum plane A in mm (NaN = no return), downsampled to at most
    ``MAX_DISPLAY_PX`` on its long side; ``extent`` its (u_min, u_max, v_min, v_max) in the
    scan frame, mm. ``image`` is None when the scan could not be read back.
    """

    name: str
    data: dict[str, Any]
    image: np.ndarray | None
    extent: tuple[float, float, float, float]


@dataclass(frozen=True, eq=False)
class AuditReport:
    """The audit report model (``data``, JSON-safe) and the scans its plots draw."""

    data: dict[str, Any]
    scans: tuple[ScanView, ...]

    @property
    def recorded_at(self) -> datetime | None:
        """When the last event of the report was recorded (the report's own date)."""
        stamp = self.data.get("ledger", {}).get("last_recorded_at")
        return datetime.fromisoformat(stamp) if stamp else None

    def plot_names(self) -> list[str]:
        """Every plot of the report: the deviation bars, then one height map per scan."""
        return ["deviations", *(s.name for s in self.scans)]


def ledger_range(ep: Episode) -> dict[str, Any]:
    """Where the episode sits in the ledger, so a printed report can be checked against it.

    ``chain_head_hash`` is the hash-chain link of the episode's last event (position
    ``last_position``): it covers every earlier event of the whole ledger, so `frame ledger
    verify` and that one row prove the report's events unaltered.
    """
    first, last = ep.recorded[0], ep.recorded[-1]
    return {"stream": f"episode-{ep.episode_id}", "first_position": first.position,
            "last_position": last.position, "last_hash": last.hash,
            "chain_head_hash": last.hash, "first_prev_hash": first.prev_hash,
            "events": len(ep.recorded), "first_recorded_at": first.recorded_at.isoformat(),
            "last_recorded_at": last.recorded_at.isoformat()}


def _pair(u: Any, v: Any) -> Pair:
    return [round(float(u), 6), round(float(v), 6)]


def _to_scan(frame: DatumFrame, points: Sequence[tuple[float, float]]) -> list[Pair]:
    """DRF points (mm) in the scan frame (mm), eq. 16 inverted."""
    arr = np.asarray(points, dtype=float).reshape(-1, 2)
    u, v = frame.from_drf(arr[:, 0], arr[:, 1])
    return [_pair(a, b) for a, b in zip(np.atleast_1d(u), np.atleast_1d(v), strict=True)]


def _circle(cu: float, cv: float, r: float) -> list[tuple[float, float]]:
    t = np.linspace(0.0, 2.0 * math.pi, _CIRCLE_POINTS)
    return [(cu + r * math.cos(a), cv + r * math.sin(a)) for a in t]


def _rectangle(cu: float, cv: float, length: float, width: float, angle_deg: float
               ) -> list[tuple[float, float]]:
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    corners = [(-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1)]
    return [(cu + c * a * length / 2 - s * b * width / 2, cv + s * a * length / 2
             + c * b * width / 2) for a, b in corners]


def _outline(region: RegionGeometry) -> list[tuple[float, float]]:
    if region.circular:
        cu, cv = region.center_mm
        return _circle(cu, cv, region.radius_mm)
    su, sv = region.size_u_mm, region.size_v_mm
    return [(0.0, 0.0), (su, 0.0), (su, sv), (0.0, sv), (0.0, 0.0)]


def _datum_frame(scene: Scene) -> dict[str, Any]:
    """The datum frame the evidence was located in, with its axes drawn in the scan frame."""
    drf, frame, region = scene.drf, scene.frame, scene.region
    length = 0.25 * min(region.size_u_mm, region.size_v_mm)
    origin = region.center_mm if region.circular else (0.0, 0.0)
    ou, ov = origin
    axes = _to_scan(frame, [origin, (ou + length, ov), (ou, ov + length)])
    return {"valid": drf.valid, "clocked": drf.clocked, "failures": list(drf.failures),
            "fallback": not drf.valid, "yaw_rad": round(frame.yaw_rad, 9),
            "origin_drf_mm": _pair(ou, ov), "origin_scan_mm": axes[0],
            "u_axis_scan_mm": axes[1], "v_axis_scan_mm": axes[2],
            "summary": {k: round(float(x), 9) for k, x in sorted(drf.summary().items())}}


def _fitted_circle(frame: DatumFrame, cu: float, cv: float, r: float) -> dict[str, Any]:
    return {"center_drf_mm": _pair(cu, cv), "radius_mm": round(r, 6),
            "center_scan_mm": _to_scan(frame, [(cu, cv)])[0],
            "outline_scan_mm": _to_scan(frame, _circle(cu, cv, r))}


def _features(scene: Scene, wanted: dict[str, list[str]]) -> list[dict[str, Any]]:
    """Every designed feature of the region: basic geometry, and what the scan fitted to it."""
    region, frame, params = scene.region, scene.frame, scene.params
    grid, plane = scene.grid, scene.coefficients
    out: list[dict[str, Any]] = []
    for hole in region.holes:
        item = locate_circular(hole.feature_id, hole.center_u_mm, hole.center_v_mm,
                               hole.radius_mm, scene.openings, grid, frame, params)
        fit = item.opening.fit if item.opening is not None else None
        out.append({"feature_id": hole.feature_id, "type": "hole",
                    "nominal_drf_mm": _pair(hole.center_u_mm, hole.center_v_mm),
                    "nominal_radius_mm": hole.radius_mm,
                    "nominal_outline_scan_mm": _to_scan(frame, _circle(
                        hole.center_u_mm, hole.center_v_mm, hole.radius_mm)),
                    "fitted": None if fit is None else _fitted_circle(
                        frame, fit.circle.center_u_mm, fit.circle.center_v_mm,
                        fit.circle.radius_mm),
                    "location_failures": sorted(item.failures)})
    for bore in region.counterbores:
        item = locate_circular(bore.feature_id, bore.center_u_mm, bore.center_v_mm,
                               bore.outer_radius_mm, scene.openings, grid, frame, params)
        row: dict[str, Any] = {
            "feature_id": bore.feature_id, "type": "counterbore",
            "nominal_drf_mm": _pair(bore.center_u_mm, bore.center_v_mm),
            "nominal_radius_mm": bore.outer_radius_mm,
            "nominal_outline_scan_mm": _to_scan(frame, _circle(
                bore.center_u_mm, bore.center_v_mm, bore.outer_radius_mm)),
            "fitted": None, "inner_fitted": None, "location_failures": sorted(item.failures)}
        if item.opening is not None and plane is not None:
            evaluation = evaluate_counterbore(grid, scene.segmentation, item.opening, bore,
                                              frame, scene.populations, plane, params)
            for key, fit in (("fitted", evaluation.outer), ("inner_fitted", evaluation.inner)):
                if fit is not None:
                    row[key] = _fitted_circle(frame, fit.circle.center_u_mm,
                                              fit.circle.center_v_mm, fit.circle.radius_mm)
        out.append(row)
    for groove in region.grooves:
        item = locate_groove(groove, scene.openings, grid, frame, params)
        row = {"feature_id": groove.feature_id, "type": "groove",
               "nominal_drf_mm": _pair(groove.center_u_mm, groove.center_v_mm),
               "nominal_outline_scan_mm": _to_scan(frame, _rectangle(
                   groove.center_u_mm, groove.center_v_mm, groove.length_mm, groove.width_mm,
                   groove.angle_deg)),
               "fitted": None, "location_failures": sorted(item.failures)}
        if item.opening is not None and plane is not None:
            g = evaluate_groove(grid, scene.segmentation, item.opening, frame,
                                scene.populations, plane, params)
            row["fitted"] = {"center_drf_mm": _pair(g.center_u_mm, g.center_v_mm),
                             "center_scan_mm": _to_scan(frame, [(g.center_u_mm,
                                                                 g.center_v_mm)])[0],
                             "angle_deg": round(g.angle_deg, 6),
                             "length_mm": round(g.length_mm, 6),
                             "width_mm": round(g.width_mm, 6),
                             "outline_scan_mm": _to_scan(frame, _rectangle(
                                 g.center_u_mm, g.center_v_mm, g.length_mm, g.width_mm,
                                 g.angle_deg))}
        out.append(row)
    for step in region.steps:
        b = step.boundary_mm
        line = ([(b, 0.0), (b, region.size_v_mm)] if step.axis == "u"
                else [(0.0, b), (region.size_u_mm, b)])
        out.append({"feature_id": step.feature_id, "type": "step",
                    "nominal_drf_mm": _pair(*line[0]), "fitted": None,
                    "nominal_outline_scan_mm": _to_scan(frame, line), "location_failures": []})
    for row in out:
        row["requirements"] = wanted.get(row["feature_id"], [])
    return out


def _display(scene: Scene) -> tuple[np.ndarray, tuple[float, float, float, float]]:
    """The residual map over datum plane A, strided down to ``MAX_DISPLAY_PX`` (raw heights
    when no plane could be fitted)."""
    grid = scene.grid
    image = scene.populations.residual if scene.coefficients is not None else grid.height
    step = max(1, math.ceil(max(image.shape) / MAX_DISPLAY_PX))
    u, v = grid.u_coords(), grid.v_coords()
    extent = (float(u[0]), float(u[-1]), float(v[0]), float(v[-1]))
    return np.array(image[::step, ::step], dtype=np.float32), extent


def scan_view(index: SpecIndex, acquisition: ev.ScanAcquired, ordinal: int,
              maps: Sequence[HeightMap], admitted: Sequence[ev.EvidenceAdmitted]) -> ScanView:
    """Re-measure one admitted acquisition and describe what its plot draws."""
    geometry = region_geometry(index, acquisition.region)
    scene = reconstruct_scene(register(maps), geometry, admissibility(index))
    wanted: dict[str, list[str]] = {}
    for e in admitted:
        fid = index.requirements[e.requirement].feature
        if fid is not None:
            wanted.setdefault(fid, []).append(e.requirement)
    image, extent = _display(scene)
    name = f"scan-{ordinal}-{acquisition.region}"
    data = {
        "name": name, "scan_command_id": acquisition.command_id, "region": acquisition.region,
        "sweeps": list(acquisition.sweeps), "configuration": admitted[0].configuration,
        "requirements": [e.requirement for e in admitted],
        "scan_level_failures": sorted(scene.scan_failures),
        "extent_scan_mm": [round(x, 6) for x in extent],
        "display_shape": [int(image.shape[0]), int(image.shape[1])],
        "drf": _datum_frame(scene),
        "outline_scan_mm": _to_scan(scene.frame, _outline(geometry)),
        "features": _features(scene, wanted),
        "error": None,
    }
    return ScanView(name, data, image, extent)


def _unreadable(acquisition: ev.ScanAcquired, ordinal: int, admitted: Sequence[
        ev.EvidenceAdmitted], error: str) -> ScanView:
    name = f"scan-{ordinal}-{acquisition.region}"
    return ScanView(name, {"name": name, "scan_command_id": acquisition.command_id,
                           "region": acquisition.region, "sweeps": list(acquisition.sweeps),
                           "requirements": [e.requirement for e in admitted],
                           "error": error}, None, (0.0, 1.0, 0.0, 1.0))


def scan_views(index: SpecIndex, events: Sequence[ev.Event], load: ScanLoader
               ) -> tuple[ScanView, ...]:
    """One view per acquisition that admitted evidence, in the order they were acquired.

    A blob that is missing or altered does not stop the report: its view says so, as
    `frame ledger verify` would.
    """
    acquired = {e.command_id: e for e in events if isinstance(e, ev.ScanAcquired)}
    admitted: dict[str, list[ev.EvidenceAdmitted]] = {}
    for e in events:
        if isinstance(e, ev.EvidenceAdmitted) and e.scan_command_id in acquired:
            admitted.setdefault(e.scan_command_id, []).append(e)
    views = []
    for ordinal, (command_id, records) in enumerate(admitted.items(), start=1):
        acquisition = acquired[command_id]
        try:
            maps = load(acquisition)
        except (BlobNotFound, BlobCorrupted, ScanFormatError) as exc:
            views.append(_unreadable(acquisition, ordinal, records, f"scan unreadable: {exc}"))
            continue
        views.append(scan_view(index, acquisition, ordinal, maps, records))
    return tuple(views)


def audit_report(index: SpecIndex, ep: Episode, load: ScanLoader) -> AuditReport:
    """The audit report of an episode read from the ledger, with its scans re-measured."""
    from app.reports.plots import deviation_rows

    data = build_report(index, ep.events, ledger_range(ep))
    scans = scan_views(index, ep.events, load)
    data["plots"] = {"deviations": [row.as_dict() for row in deviation_rows(data)],
                     "scans": [s.data for s in scans]}
    return AuditReport(data, scans)


def render_plots(report: AuditReport, fmt: Literal["svg", "png"]) -> dict[str, bytes]:
    """Every plot of the report, by name, as SVG or PNG bytes (deterministic)."""
    from app.reports import plots

    out = {"deviations": plots.render(plots.deviation_figure(
        plots.deviation_rows(report.data)), fmt)}
    for view in report.scans:
        out[view.name] = plots.render(plots.height_map_figure(view), fmt)
    return out


def render_plot(report: AuditReport, name: str, fmt: Literal["svg", "png"]) -> bytes | None:
    """One plot by name, or None if the report has no plot of that name."""
    from app.reports import plots

    if name == "deviations":
        return plots.render(plots.deviation_figure(plots.deviation_rows(report.data)), fmt)
    view = next((s for s in report.scans if s.name == name), None)
    return None if view is None else plots.render(plots.height_map_figure(view), fmt)


# ---- text both printed forms show (HTML and PDF format values identically) -------------------


def num_text(value: float | None, digits: int = 4) -> str:
    """A decimal value (mm, s, a score) to `digits` places, or an en dash when there is none."""
    return "–" if value is None else f"{value:.{digits}f}"


def limit_text(r: dict[str, Any]) -> str:
    """A requirement's limit: `≤ upper` or `nominal ± tolerance`."""
    if r["upper_limit_mm"] is not None:
        return f"≤ {r['upper_limit_mm']:.4f}"
    if r["nominal_mm"] is None or r["tolerance_mm"] is None:
        return "–"
    return f"{r['nominal_mm']:.4f} ± {r['tolerance_mm']:.4f}"
