"""The audit report as a PDF (fpdf2, pure Python), for the paper file an auditor signs.

It carries the same content as the HTML page: the verdict and its authority, work order, scope,
requirements with limits, measured values and the failure codes of rejected attempts, the
provenance of each value, the action timeline, the correspondence decisions, and the plots as
PNG images. Every page's footer names the ledger range, the chain head and the specification
revision, so any single printed page can be checked against the ledger. DejaVu Sans (shipped
with matplotlib) is embedded for ±, µ, ≤ and the like. The creation date is the last event's
recorded time, not the clock: the same ledger gives the same PDF bytes.
"""

from __future__ import annotations

import io
import struct
from pathlib import Path
from typing import Any

import matplotlib
from fpdf import FPDF
from fpdf.fonts import FontFace

from app.reports.audit import AuditReport, limit_text, num_text
from app.reports.plots import DPI, deviation_figure, deviation_rows, height_map_figure, render

FONTS = Path(matplotlib.get_data_path()) / "fonts" / "ttf"
_SANS, _MONO = "DejaVu", "DejaVuMono"
_VERDICT_FILL = {"PASS": (232, 245, 233), "NO-PASS": (255, 235, 238),
                 "UNRESOLVED": (255, 243, 224)}
_PNG_DPI = 150




def png_height_mm(data: bytes, width_mm: float) -> float:
    """Printed height of a PNG drawn ``width_mm`` wide (from its IHDR chunk)."""
    width_px, height_px = struct.unpack(">II", data[16:24])
    return width_mm * height_px / width_px


class _ReportPDF(FPDF):
    """A4 portrait with the ledger footer on every page."""

    def __init__(self, report: dict[str, Any]) -> None:
        super().__init__(orientation="P", unit="mm", format="A4")
        self.report = report
        self.set_auto_page_break(auto=True, margin=20)
        self.set_margins(12, 12, 12)
        self.add_font(_SANS, "", FONTS / "DejaVuSans.ttf")
        self.add_font(_SANS, "B", FONTS / "DejaVuSans-Bold.ttf")
        self.add_font(_MONO, "", FONTS / "DejaVuSansMono.ttf")

    def footer(self) -> None:
        """Ledger range, chain head and spec revision, and the page number."""
        r, led = self.report, self.report["ledger"]
        self.set_y(-16)
        self.set_draw_color(158, 158, 158)
        self.line(self.l_margin, self.get_y(), self.w - self.r_margin, self.get_y())
        self.set_font(_SANS, size=6.5)
        self.set_text_color(66, 66, 66)
        self.multi_cell(0, 3, f"episode {r['episode_id']} · ledger {led.get('stream')} "
                              f"positions {led.get('first_position')}–{led.get('last_position')}"
                              f" · page {self.page_no()}/{{nb}}", new_x="LMARGIN",
                        new_y="NEXT")
        self.set_font(_MONO, size=6)
        self.multi_cell(0, 3, f"chain head {led.get('chain_head_hash')}\n"
                              f"spec rev.  {r['specification']['revision']}",
                        new_x="LMARGIN", new_y="NEXT")
        self.set_text_color(0, 0, 0)

    def heading(self, text: str) -> None:
        """A section heading."""
        if self.get_y() > self.h - 50:
            self.add_page()
        self.ln(3)
        self.set_font(_SANS, "B", 11)
        self.cell(0, 6, text, new_x="LMARGIN", new_y="NEXT")
        self.set_draw_color(66, 66, 66)
        self.line(self.l_margin, self.get_y(), self.w - self.r_margin, self.get_y())
        self.ln(1.5)
        self.set_font(_SANS, size=8)

    def text_line(self, text: str, size: float = 8, bold: bool = False) -> None:
        """A wrapped paragraph."""
        self.set_font(_SANS, "B" if bold else "", size)
        self.multi_cell(0, size * 0.45, text, new_x="LMARGIN", new_y="NEXT")

    def grid(self, rows: list[list[str]], widths: tuple[float, ...], size: float = 6.5) -> None:
        """A table whose first row is the heading (repeated after a page break)."""
        self.set_font(_SANS, size=size)
        heading = FontFace(emphasis="BOLD", fill_color=(238, 238, 238))
        with self.table(col_widths=widths, headings_style=heading, line_height=size * 0.5,
                        text_align="LEFT", padding=0.8, repeat_headings=1) as table:
            for cells in rows:
                row = table.row()
                for cell in cells:
                    row.cell(cell)
        self.ln(1)

    def keep(self, height_mm: float) -> None:
        """Start a new page unless ``height_mm`` more fits on this one."""
        if self.get_y() + height_mm > self.page_break_trigger:
            self.add_page()

    def png(self, data: bytes, width_mm: float) -> None:
        """A plot, on a new page when it does not fit."""
        self.keep(png_height_mm(data, width_mm))
        self.image(io.BytesIO(data), w=width_mm, x=(self.w - width_mm) / 2)
        self.ln(2)


def _verdict_box(pdf: _ReportPDF, r: dict[str, Any]) -> None:
    outcome = r["outcome"] or "open"
    pdf.set_fill_color(*_VERDICT_FILL.get(outcome, (245, 245, 245)))
    pdf.set_font(_SANS, "B", 18)
    pdf.cell(0, 10, outcome, border=1, fill=True, new_x="LMARGIN", new_y="NEXT")
    v = r["verdict"]
    if v:
        pdf.text_line(f"Verdict {v['verdict']} under rule {v['rule']}, authorized by "
                      f"{v['authorized_by']}: {v['authority']}")
        if v["nonconforming"]:
            pdf.text_line("Nonconforming: " + ", ".join(v["nonconforming"]), bold=True)
    else:
        pdf.text_line(r["authority"]["description"])
    pdf.text_line(f"Part sorted to {r['sorted_to'] or '–'}")


def _requirements(pdf: _ReportPDF, r: dict[str, Any]) -> None:
    pdf.heading("Requirements")
    rows = [["Requirement", "Characteristic", "Region / feature", "Nominal ± tol / limit, mm",
             "Measured, mm", "Dev/tol", "Status", "Rejected attempts: failure codes"]]
    for q in r["requirements"]:
        where = (f"relation of {', '.join(q['relates'])}" if q["relates"]
                 else f"{q['region']}" + (f" / {q['feature']}" if q["feature"] else ""))
        dev = q.get("normalized_deviation")
        rejected = "; ".join(", ".join(a["failures"]) for a in q["attempts"]
                             if not a["admissible"]) or "–"
        rows.append([q["id"], q["characteristic"], where, limit_text(q), num_text(q["measured_mm"]),
                     "–" if dev is None else f"{dev:+.2f}", q["status"], rejected])
    pdf.grid(rows, (20, 22, 24, 28, 18, 13, 24, 37))
    pdf.heading("Measurement attempts and evidence provenance")
    rows = [["Requirement", "Scan command", "Value, mm", "Result", "Failure codes",
             "Slot → region / configuration", "Gate score / margin"]]
    for q in r["requirements"]:
        e = q["evidence"] or {}
        for a in q["attempts"]:
            chosen = e.get("scan_command_id") == a["scan_command_id"] and a["admissible"]
            where = (f"{e['physical_slot']} → {e['spec_region']} / {e['configuration']}"
                     if chosen else f"{a.get('region')} / {a.get('configuration')}")
            gate = e.get("gate", {}) if chosen else {}
            rows.append([q["id"], a["scan_command_id"].rsplit(".", 1)[-1],
                         num_text(a["value_mm"]), "admitted" if a["admissible"] else "rejected",
                         ", ".join(a["failures"]) or "–", where,
                         f"{num_text(gate.get('score'), 3)} / {num_text(gate.get('margin'), 3)}"
                         if gate else "–"])
        if "relation_of" in e:
            rows.append([q["id"], "relation of " + ", ".join(e["relation_of"]),
                         num_text(q["measured_mm"]), "evaluated", ", ".join(e["failures"]) or "–",
                         "–", "–"])
    pdf.grid(rows, (20, 20, 18, 16, 40, 46, 26))
    scans = {e["scan_command_id"]: e["scan_sha256"] for q in r["requirements"]
             for e in [q["evidence"] or {}] if "scan_sha256" in e}
    pdf.set_font(_MONO, size=6)
    for command, sha in sorted(scans.items()):
        pdf.multi_cell(0, 3, f"{command}  sha256 {sha}", new_x="LMARGIN", new_y="NEXT")


def _timeline(pdf: _ReportPDF, r: dict[str, Any]) -> None:
    pdf.heading(f"Action timeline (modelled durations sum to {r['total_duration_s']:.2f} s)")
    rows = [["#", "Action", "Target", "Role", "Duration, s", "Result"]]
    for i, t in enumerate(r["timeline"], start=1):
        result = t["result"] + (f" ({', '.join(t['failures'])})" if t["failures"] else "")
        if "error" in t:
            result += f" {t['error']}"
        rows.append([str(i), t["kind"], str(t["target"] or "–"), t["role"],
                     num_text(t["duration_s"], 2), result])
    pdf.grid(rows, (8, 30, 34, 18, 18, 78))
    pdf.heading("Correspondence decisions")
    rows = [["Round", "Decision", "Configuration", "Score", "Margin", "Runner-up", "Released",
             "Reason"]]
    for c in r["correspondence"]:
        rows.append(["–" if c.get("round") is None else str(c["round"]), c["decision"],
                     str(c.get("configuration") or "–"), num_text(c.get("score"), 3),
                     num_text(c.get("margin"), 3), str(c.get("runner_up") or "–"),
                     "yes" if c.get("released") else "no", str(c.get("reason") or "–")])
    if len(rows) == 1:
        rows.append(["–", "no correspondence decision", "", "", "", "", "", ""])
    pdf.grid(rows, (12, 34, 26, 14, 14, 26, 14, 46))


def render_pdf(report: AuditReport) -> bytes:
    """The report as PDF bytes; the same report gives the same bytes."""
    r = report.data
    pdf = _ReportPDF(r)
    pdf.set_title(f"FRAME audit report {r['order_id']}")
    pdf.set_subject(f"episode {r['episode_id']} chain head {r['ledger'].get('chain_head_hash')}")
    pdf.set_author("FRAME service")
    pdf.set_creator("FRAME service")
    pdf.set_creation_date(report.recorded_at)
    pdf.alias_nb_pages()
    pdf.add_page()
    pdf.set_font(_SANS, "B", 14)
    pdf.multi_cell(0, 7, f"FRAME audit report — {r['specification']['title']}",
                   new_x="LMARGIN", new_y="NEXT")
    wo = r.get("work_order") or {}
    pdf.text_line(f"Episode {r['episode_id']} · order {r['order_id']} · part "
                  f"{r['part_serial']} · specification {r['specification']['id']} revision "
                  f"{r['specification']['revision']}", size=7.5)
    pdf.ln(2)
    _verdict_box(pdf, r)
    pdf.heading("Work order")
    pdf.grid([["Field", "Value"], ["Instruction", f"“{r['instruction']}”"],
              ["Order id", str(r["order_id"])], ["Part serial", str(r["part_serial"])],
              ["Cell", str(wo.get("cell") or "–")], ["Method", str(r["method"])],
              ["Accepted by key", str(wo.get("accepted_by") or "–")],
              ["Specification", f"{r['specification']['id']} — {r['specification']['title']}"]],
             (40, 146), size=7.5)
    pdf.heading("Scope")
    names = r["scope"].get("concept_names", {})
    pdf.text_line("Grounded concepts: " + ", ".join(
        f"{c} ({names[c]})" if c in names else c for c in r["scope"]["concepts"]))
    grounding = r["scope"].get("grounding") or {}
    if grounding.get("spans"):
        pdf.text_line(f"How the instruction was read ({grounding['grounder']}, lexicon "
                      f"{grounding.get('lexicon') or '–'}):", size=7.5)
        pdf.grid([["Words", "Read as", "Selects"]]
                 + [[f"“{s['span']}”", str(s["as"]), ", ".join(s["targets"]) or "–"]
                    for s in grounding["spans"]], (60, 30, 96), size=7)
    if grounding.get("abstained"):
        pdf.text_line(f"Grounding abstained: {grounding['abstained']}", bold=True)
    pdf.grid([["Requirement", "Brought in by concept"]]
             + [[s["id"], str(s["via"] or "–")] for s in r["scope"]["requirements"]],
             (60, 126))
    _requirements(pdf, r)
    pdf.png(render(deviation_figure(deviation_rows(r)), "png", _PNG_DPI), 170)
    _timeline(pdf, r)
    for view in report.scans:
        image = (render(height_map_figure(view), "png", _PNG_DPI)
                 if view.image is not None else None)
        pdf.keep(22 + (png_height_mm(image, 150) if image else 0))   # heading with its plot
        pdf.heading(f"Admitted scan {view.data['scan_command_id']} ({view.data['region']})")
        if image is None:
            pdf.text_line(str(view.data["error"]), bold=True)
            continue
        pdf.text_line(f"Admitted: {', '.join(view.data['requirements'])}. Dashed: nominal "
                      "outlines; orange: fitted features; arrows: datum frame axes.", size=7)
        pdf.png(image, 150)
    return bytes(pdf.output())


__all__ = ["DPI", "render_pdf"]
