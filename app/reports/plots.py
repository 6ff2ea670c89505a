"""The audit report's plots: requirement deviations against their bands, and scan height maps.

Figures are built on matplotlib's object API (``Figure``, no pyplot state), rendered by Agg,
and written without dates, software stamps or random SVG ids, so that the same report renders
to the same bytes: a printed report can be regenerated and compared. Deviations are normalized
by each requirement's tolerance (the band is [-1, 1] for a bilateral tolerance, eq. 20, and
[0, 1] for an upper limit, eq. 21), which puts a diameter in µm and a position in mm on one
axis.
"""

from __future__ import annotations

import io
import math
import threading
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any, Literal

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

if TYPE_CHECKING:
    from app.reports.audit import ScanView

DPI = 110
STATUS_COLOURS = {"CONFORMING": "#2e7d32", "NONCONFORMING": "#c62828",
                  "MEASURED": "#1565c0", "NO_EVIDENCE": "#9e9e9e"}
_BAND = "#c8e6c9"
_FITTED = "#ff6f00"
_NOMINAL = "#ffffff"
_RENDER = threading.Lock()   # rc_context is process-global: one render at a time


@dataclass(frozen=True)
class DeviationRow:
    """One requirement on the deviation plot; ``normalized`` is None without a value."""

    requirement: str
    characteristic: str
    status: str
    kind: Literal["bilateral", "upper_limit"]
    measured_mm: float | None
    nominal_mm: float | None
    lower_mm: float | None
    upper_mm: float | None
    normalized: float | None
    band: tuple[float, float]

    @property
    def beyond_band(self) -> bool:
        """Whether the value lies outside the tolerance band."""
        n = self.normalized
        return n is not None and not self.band[0] <= n <= self.band[1]

    def as_dict(self) -> dict[str, Any]:
        """JSON-safe form (with ``beyond_band``)."""
        return {**asdict(self), "band": list(self.band), "beyond_band": self.beyond_band}


def deviation_rows(report: Mapping[str, Any]) -> list[DeviationRow]:
    """The deviation plot's rows, one per requirement of the report, in report order."""
    rows = []
    for r in report["requirements"]:
        upper_limit = r["upper_limit_mm"] is not None
        measured, nominal = r["measured_mm"], r["nominal_mm"]
        normalized: float | None = None
        if measured is not None:
            if upper_limit:
                normalized = measured / r["upper_limit_mm"]
            elif nominal is not None and r["tolerance_mm"]:
                normalized = (measured - nominal) / r["tolerance_mm"]
        rows.append(DeviationRow(
            requirement=r["id"], characteristic=r["characteristic"], status=r["status"],
            kind="upper_limit" if upper_limit else "bilateral", measured_mm=measured,
            nominal_mm=nominal,
            lower_mm=None if upper_limit or nominal is None else nominal - r["tolerance_mm"],
            upper_mm=r["upper_limit_mm"] if upper_limit else (
                None if nominal is None else nominal + r["tolerance_mm"]),
            normalized=normalized, band=(0.0, 1.0) if upper_limit else (-1.0, 1.0)))
    return rows


def deviation_figure(rows: Sequence[DeviationRow]) -> Figure:
    """Horizontal bars of normalized deviation per requirement over its band, by status."""
    n = max(1, len(rows))
    fig = Figure(figsize=(7.0, 1.0 + 0.28 * n), dpi=DPI)
    ax = fig.add_subplot()
    values = [abs(r.normalized) for r in rows if r.normalized is not None]
    reach = max(1.5, min(4.0, 1.15 * max(values, default=1.0)))
    for i, row in enumerate(rows):
        y = n - 1 - i
        lo, hi = row.band
        ax.add_patch(Rectangle((lo, y - 0.4), hi - lo, 0.8, color=_BAND, lw=0))
        colour = STATUS_COLOURS.get(row.status, "#000000")
        if row.normalized is None:
            ax.text(0.02, y, "no admitted value", va="center", ha="left", color=colour,
                    fontsize=7)
            continue
        shown = max(-reach, min(reach, row.normalized))
        ax.barh(y, shown, height=0.5, color=colour)
        if shown != row.normalized:              # clipped: mark the bar as running off
            ax.plot([shown], [y], marker=">" if shown > 0 else "<", color=colour, ms=6)
        value = f"{row.measured_mm:.4f} mm ({row.normalized:+.2f})"
        ax.text(shown + (0.05 if shown >= 0 else -0.05), y, value, va="center",
                ha="left" if shown >= 0 else "right", fontsize=6.5)
    ax.set_yticks(range(n), [r.requirement for r in reversed(rows)] or [""])
    ax.set_ylim(-0.6, n - 0.4)
    ax.set_xlim(-reach - 0.9, reach + 0.9)
    for x in (-1.0, 0.0, 1.0):
        ax.axvline(x, color="#616161", lw=0.6, ls="-" if x == 0 else ":")
    ax.set_xlabel("deviation / tolerance   (band: ±1 bilateral, 0…1 upper limit)")
    ax.set_title("Deviation per requirement against its tolerance band")
    fig.tight_layout()
    return fig


def _polyline(ax: Any, points: Sequence[Sequence[float]], **style: Any) -> None:
    if points:
        arr = np.asarray(points, dtype=float)
        ax.plot(arr[:, 0], arr[:, 1], **style)


def height_map_figure(view: ScanView) -> Figure:
    """The scan's height map with the datum frame, nominal outlines and fitted features."""
    data = view.data
    u0, u1, v0, v1 = view.extent
    aspect = (v1 - v0) / (u1 - u0) if u1 > u0 else 1.0
    fig = Figure(figsize=(6.4, max(3.0, min(8.0, 5.4 * aspect + 0.9))), dpi=DPI)
    ax = fig.add_subplot()
    title = f"{data['region']}: scan {data['scan_command_id'].rsplit('.', 1)[-1]}"
    if view.image is None:
        ax.text(0.5, 0.5, str(data.get("error")), ha="center", va="center", wrap=True)
        ax.set_axis_off()
        ax.set_title(title)
        return fig
    image = view.image
    finite = image[np.isfinite(image)]
    lo, hi = (np.percentile(finite, [1.0, 99.0]) if finite.size else (0.0, 1.0))
    if not hi > lo:
        lo, hi = lo - 0.01, hi + 0.01
    cmap = matplotlib.colormaps["viridis"].with_extremes(bad="#d0d0d0")
    shown = ax.imshow(image, origin="lower", extent=(u0, u1, v0, v1), cmap=cmap,
                      vmin=float(lo), vmax=float(hi), interpolation="nearest")
    fig.colorbar(shown, ax=ax, label="height over datum plane A, mm", shrink=0.85)
    _polyline(ax, data["outline_scan_mm"], color=_NOMINAL, lw=0.8, ls="--")
    for f in data["features"]:
        _polyline(ax, f["nominal_outline_scan_mm"], color=_NOMINAL, lw=0.6, ls=":")
        for key in ("fitted", "inner_fitted"):
            fit = f.get(key)
            if fit:
                _polyline(ax, fit["outline_scan_mm"], color=_FITTED, lw=1.0)
                cu, cv = fit["center_scan_mm"]
                ax.plot([cu], [cv], marker="+", color=_FITTED, ms=6, mew=1.0)
        anchor = (f["fitted"] or {}).get("center_scan_mm") or f["nominal_outline_scan_mm"][0]
        label = f["feature_id"] + (f" ({', '.join(f['requirements'])})"
                                   if f["requirements"] else "")
        ax.annotate(label, anchor, xytext=(6, 6), textcoords="offset points", fontsize=6,
                    color="#000000", bbox={"boxstyle": "round,pad=0.15", "fc": "#ffffffcc",
                                           "lw": 0})
    drf = data["drf"]
    (ou, ov), (au, av), (bu, bv) = (drf["origin_scan_mm"], drf["u_axis_scan_mm"],
                                    drf["v_axis_scan_mm"])
    for (eu, ev), colour, name in (((au, av), "#d50000", "u"), ((bu, bv), "#2962ff", "v")):
        ax.annotate("", (eu, ev), (ou, ov),
                    arrowprops={"arrowstyle": "->", "color": colour, "lw": 1.4})
        ax.text(eu, ev, f" {name} (DRF)", color=colour, fontsize=7, fontweight="bold")
    ax.plot([ou], [ov], marker="o", color="#000000", ms=3)
    state = "DRF valid" if drf["valid"] else "DRF invalid: commanded/fallback frame"
    ax.set_title(f"{title}   ({state}; yaw {math.degrees(drf['yaw_rad']):+.3f}°)")
    ax.set_xlabel("u (scan frame), mm")
    ax.set_ylabel("v (scan frame), mm")
    ax.set_xlim(u0, u1)
    ax.set_ylim(v0, v1)
    fig.tight_layout()
    return fig


def render(fig: Figure, fmt: Literal["svg", "png"], dpi: int = DPI) -> bytes:
    """Write a figure as SVG or PNG bytes, with nothing in them that changes run to run."""
    buf = io.BytesIO()
    metadata: dict[str, Any] = ({"Date": None, "Creator": None} if fmt == "svg"
                                else {"Software": None})
    with _RENDER, matplotlib.rc_context({"svg.hashsalt": "frame-audit-report",
                                         "svg.fonttype": "path"}):
        fig.savefig(buf, format=fmt, dpi=dpi, metadata=metadata)
    return buf.getvalue()
