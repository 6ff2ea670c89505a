"""The audit report as one self-contained, printable HTML page.

Everything the page shows is inline: the stylesheet, and the plots as SVG data URIs, so the file
can be mailed, archived or printed without the service and never fetches anything. The template
is rendered with autoescaping on: identifiers, instructions and model outputs are text, never
markup.
"""

from __future__ import annotations

import base64
from pathlib import Path

from jinja2 import Environment, FileSystemLoader, StrictUndefined, select_autoescape

from app.reports.audit import AuditReport, limit_text, num_text, render_plots
from app.reports.plots import STATUS_COLOURS

TEMPLATES = Path(__file__).resolve().parent / "templates"



def _signed(value: float | None, digits: int = 2) -> str:
    return "–" if value is None else f"{value:+.{digits}f}"


def _seconds(value: float | None) -> str:
    return "–" if value is None else f"{value:.2f}"



def _environment() -> Environment:
    env = Environment(loader=FileSystemLoader(TEMPLATES), autoescape=select_autoescape(
        enabled_extensions=("j2", "html"), default_for_string=True, default=True),
        undefined=StrictUndefined, trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True)
    env.filters.update(mm=num_text, signed=_signed, seconds=_seconds, limit=limit_text)
    return env


_ENV = _environment()


def render_html(report: AuditReport) -> bytes:
    """The report page (UTF-8): the same report gives the same bytes."""
    plots = {name: "data:image/svg+xml;base64," + base64.b64encode(svg).decode("ascii")
             for name, svg in render_plots(report, "svg").items()}
    data = report.data
    page = _ENV.get_template("report.html.j2").render(
        r=data, plots=plots, scans=data["plots"]["scans"], colours=STATUS_COLOURS)
    return page.encode("utf-8")
