"""Tables, the figure and the Markdown report of the full-system experiment."""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from app.benchmark.stats import wilson
from app.domain.risk import clopper_pearson_upper

TIERS = ("L1", "L2", "CNC")
METHOD_NAMES = {"frame": "FRAME", "exhaustive": "Full-part exhaustive",
                "vlm_direct": "VLM without FRAME", "manual": "Manual part/task-specific"}
PASS_CATEGORIES = ("correct_pass", "unsupported_pass", "false_reject", "unresolved")
FAIL_CATEGORIES = ("correct_fail", "unsupported_fail", "false_accept", "unresolved")


def pairs(records: Iterable[Mapping[str, Any]]) -> dict[tuple[str, str], dict[str, Any]]:
    """(unit, method) -> {tier, pass record, fail record}."""
    out: dict[tuple[str, str], dict[str, Any]] = defaultdict(dict)
    for r in records:
        p = out[(r["unit"], r["method"])]
        p["tier"] = r["tier"]
        p[r["spec"]] = r
    return dict(out)


def paired_success(records: Sequence[Mapping[str, Any]], methods: Iterable[str]
                   ) -> dict[str, dict[str, tuple[int, int]]]:
    """method -> tier (and 'all') -> (successful pairs, pairs)."""
    table: dict[str, dict[str, list[int]]] = {m: defaultdict(lambda: [0, 0]) for m in methods}
    for (_, method), p in pairs(records).items():
        if method not in table or "pass" not in p or "fail" not in p:
            continue
        ok = int(p["pass"]["success"] and p["fail"]["success"])
        for key in (p["tier"], "all"):
            table[method][key][0] += ok
            table[method][key][1] += 1
    return {m: {k: (v[0], v[1]) for k, v in t.items()} for m, t in table.items()}


def mean_times(records: Sequence[Mapping[str, Any]], methods: Iterable[str]
               ) -> dict[str, dict[str, float]]:
    """method (and 'manual') -> tier (and 'all') -> mean completion time, s."""
    sums: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    seen_units: set[str] = set()
    for r in records:
        for key in (r["tier"], "all"):
            sums[r["method"]][key].append(float(r["time_s"]))
        if r["unit"] not in seen_units:
            seen_units.add(r["unit"])
            for key in (r["tier"], "all"):
                sums["manual"][key].append(float(r["manual_s"]))
    return {m: {k: sum(v) / len(v) for k, v in t.items()} for m, t in sums.items()
            if m in (*methods, "manual")}


def outcomes(records: Sequence[Mapping[str, Any]], methods: Iterable[str], spec: str
             ) -> dict[str, dict[str, int]]:
    """method -> category -> count, over the PASS-spec or FAIL-spec episodes."""
    cats = PASS_CATEGORIES if spec == "pass" else FAIL_CATEGORIES
    table = {m: dict.fromkeys(cats, 0) for m in methods}
    for r in records:
        if r["spec"] == spec and r["method"] in table:
            table[r["method"]][r["category"]] += 1
    return table


def _pct(k: int, n: int) -> str:
    lo, hi = wilson(k, n)
    return "–" if n == 0 else f"{k}/{n} = {100 * k / n:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}]"


def _fmt(x: Any, digits: int = 4) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    return f"{x:.{digits}f}" if isinstance(x, float) else str(x)


def figure(records: Sequence[Mapping[str, Any]], methods: tuple[str, ...], path: Path) -> None:
    """The paper's Fig. exp1: (a) paired success, (b) mean time, (c) PASS-spec, (d) FAIL-spec."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {"frame": "#1f77b4", "exhaustive": "#ff7f0e", "vlm_direct": "#2ca02c",
              "manual": "#7f7f7f"}
    ps, times = paired_success(records, methods), mean_times(records, methods)
    fig, axes = plt.subplots(2, 2, figsize=(11, 9))
    ax = axes[0][0]
    tiers = [t for t in TIERS if any(t in ps[m] for m in methods)]
    width = 0.8 / len(methods)
    for i, m in enumerate(methods):
        xs: list[float] = []
        ys: list[float] = []
        err: list[list[float]] = [[], []]
        for j, t in enumerate(tiers):
            k, n = ps[m].get(t, (0, 0))
            lo, hi = wilson(k, n)
            p = k / n if n else 0.0
            xs.append(j + (i - (len(methods) - 1) / 2) * width)
            ys.append(100 * p)
            err[0].append(max(0.0, 100 * (p - lo)) if n else 0.0)
            err[1].append(max(0.0, 100 * (hi - p)) if n else 0.0)
        ax.bar(xs, ys, width, yerr=err, capsize=3, label=METHOD_NAMES[m], color=colors[m])
    ax.set_xticks(range(len(tiers)), tiers)
    ax.set_ylabel("paired success, % (Wilson 95 %)")
    ax.set_ylim(0, 105)
    ax.set_title("(a) paired end-to-end success")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=3)
    ax = axes[0][1]
    shown = (*methods, "manual")
    ax.bar([METHOD_NAMES[m] for m in shown], [times[m]["all"] for m in shown],
           color=[colors[m] for m in shown])
    ax.set_ylabel("mean task-to-completion time, s")
    ax.set_title("(b) completion time (unresolved: common timeout)")
    ax.tick_params(axis="x", labelrotation=15, labelsize=8)
    for ax, spec, cats, title in ((axes[1][0], "pass", PASS_CATEGORIES, "(c) PASS-spec"),
                                  (axes[1][1], "fail", FAIL_CATEGORIES, "(d) FAIL-spec")):
        table = outcomes(records, methods, spec)
        shades = ["#2ca02c", "#bcbd22", "#d62728", "#7f7f7f"]
        bottom = [0.0] * len(methods)
        for c, shade in zip(cats, shades, strict=True):
            vals = []
            for m in methods:
                n = sum(table[m].values())
                vals.append(100 * table[m][c] / n if n else 0.0)
            ax.bar([METHOD_NAMES[m] for m in methods], vals, bottom=bottom, color=shade,
                   label=c.replace("_", " "))
            bottom = [b + v for b, v in zip(bottom, vals, strict=True)]
        ax.set_ylabel("% of episodes")
        ax.set_title(f"{title} terminal outcomes")
        ax.tick_params(axis="x", labelrotation=15, labelsize=8)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=4)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def markdown(records: Sequence[Mapping[str, Any]], manifest: Any, manifest_path: Path,
             risk: Mapping[str, Any], command: str, wall_s: float, workers: int,
             reused: str | None = None) -> str:
    """The report: conditions, the four panels as tables, the risk decomposition."""
    methods = tuple(manifest.methods)
    ps, times = paired_success(records, methods), mean_times(records, methods)
    units = {r["unit"] for r in records}
    lines = [
        f"# Full-system inspection performance — manifest `{manifest.name}` v{manifest.version}",
        "",
        f"Reproduce with `{command}` (manifest `{manifest_path.name}`, units sha256 "
        f"`{manifest.units_sha256}`). {len(units)} units × {len(methods)} methods × "
        f"(PASS-spec, FAIL-spec) = {len(records)} episodes in {wall_s / 60:.1f} min on "
        f"{workers} processes" + (f" (episodes of units run identically before reused from "
                                  f"`{reused}`)" if reused else "") + ".",
        "",
        "Every unit fixes the part and specimen, the instruction, its required scope R*, the "
        "initial configuration and the seed (listed in the manifest); both of its episodes and "
        "every method start from the same placement and see the same simulated VLM/VLA/profiler "
        "draws for the same command ordinals. Cell fault profile: "
        + ", ".join(f"`{k}` {v}" for k, v in manifest.faults.model_dump().items()
                    if k.startswith(("vla_", "vlm_", "agent_")) and v)
        + f". Budgets: {manifest.budgets.model_dump()}. Common timeout {manifest.timeout_s:g} s.",
        "",
        "## (a) Paired end-to-end success (both the PASS-spec and the FAIL-spec episode correct)",
        "",
        "| method | " + " | ".join(t for t in (*TIERS, "all")) + " |",
        "|---|" + "---|" * (len(TIERS) + 1),
    ]
    for m in methods:
        cells = [_pct(*ps[m].get(t, (0, 0))) for t in (*TIERS, "all")]
        lines.append(f"| {METHOD_NAMES[m]} | " + " | ".join(cells) + " |")
    lines += ["", "## (b) Mean task-to-completion time, s (unresolved episodes charged the "
              "timeout)", "", "| method | " + " | ".join((*TIERS, "all")) + " |",
              "|---|" + "---|" * (len(TIERS) + 1)]
    for m in (*methods, "manual"):
        lines.append(f"| {METHOD_NAMES[m]} | " + " | ".join(
            _fmt(times[m].get(t), 1) for t in (*TIERS, "all")) + " |")
    for spec, cats, title in (("pass", PASS_CATEGORIES, "(c) PASS-spec terminal outcomes"),
                              ("fail", FAIL_CATEGORIES, "(d) FAIL-spec terminal outcomes")):
        table = outcomes(records, methods, spec)
        lines += ["", f"## {title}", "", "| method | " + " | ".join(
            c.replace("_", " ") for c in cats) + " |", "|---|" + "---|" * len(cats)]
        for m in methods:
            n = sum(table[m].values())
            lines.append(f"| {METHOD_NAMES[m]} | " + " | ".join(
                _pct(table[m][c], n) for c in cats) + " |")
    fail_n = {m: sum(outcomes(records, methods, "fail")[m].values()) for m in methods}
    fa = {m: outcomes(records, methods, "fail")[m]["false_accept"] for m in methods}
    lines += ["", "Conditional false accepts over FAIL-spec episodes, with the one-sided 95 % "
              "Clopper–Pearson upper bound:", ""]
    for m in methods:
        lines.append(f"- {METHOD_NAMES[m]}: {fa[m]} of {fail_n[m]} "
                     f"(upper bound {100 * clopper_pearson_upper(fa[m], fail_n[m]):.2f} %)")
    lines += ["", "## False-accept risk decomposition (eq. 5–8), from the recorded episodes", "",
              _risk_table(risk, methods), "", "![full-system figure](full_system.png)", ""]
    return "\n".join(lines)


def _term(t: Mapping[str, Any], units: str | None = None) -> str:
    """`k/N = p (UCB u)` of a proportion; of a max term, the unit with the largest estimate and
    the unit with the largest upper bound (they differ when counts are small)."""
    if units is None:
        return f"{t['count']}/{t['trials']} = {_fmt(t['estimate'])} (UCB {_fmt(t['upper95'])})"
    best, widest = t.get("argmax"), t.get("argmax_upper")
    if best is None or widest is None:
        return "–"
    b, w = t[units][best], t[units][widest]
    return (f"{_fmt(t['estimate'])} at `{best}` ({b['count']}/{b['trials']}); UCB "
            f"{_fmt(t['upper95'])} at `{widest}` ({w['count']}/{w['trials']})")


def _risk_table(risk: Mapping[str, Any], methods: tuple[str, ...]) -> str:
    """Risk terms per method (denominators as the risk module states them)."""
    rows = ["| method | γ scope omission | δ wrong correspondence (max over f) | α metrological "
            "misclassification (max over r) | mean F_R | mean R* | bound: point / from UCBs | "
            "observed false accepts (joint) | applies |", "|---|" + "---|" * 8]
    for m in methods:
        r = risk["methods"].get(m)
        if r is None:
            continue
        b, obs = r["bound"], r["observed"]["joint"]
        rows.append(
            f"| {METHOD_NAMES[m]} | {_term(r['gamma'])} | {_term(r['delta'], 'regions')} | "
            f"{_term(r['alpha'], 'requirements')} | {_fmt(r['mean_required_regions'], 2)} | "
            f"{_fmt(r['mean_required'], 2)} | {_fmt(b['estimate'])} / {_fmt(b['upper95'])} | "
            f"{obs['count']}/{obs['trials']} = {_fmt(obs['estimate'])} | "
            f"{'yes' if r['applies'] else 'no: ' + str(len(r['unexplained'])) + ' unexplained'} |")
    notes = ["", "Denominators: " + "; ".join(f"{k}: {v}" for k, v in
                                              risk.get("denominators", {}).items()),
             "", "Traceability: `risk.json` lists, per method, the episode ids behind every "
             "count (γ's, each region's δ and each requirement's α), the false accepts and, for "
             "any false accept no G/D/A event explains, why."]
    for m in methods:
        r = risk["methods"].get(m)
        if r and r["unexplained"]:
            sample = r["unexplained"][:3]
            notes.append(f"- {METHOD_NAMES[m]}: {len(r['unexplained'])} false accepts outside "
                         "the bound's premise (PASS released without complete admissible "
                         "evidence), e.g. " + "; ".join(f"`{u['episode_id']}`: {u['reason']}"
                                                        for u in sample))
    return "\n".join(rows + notes)
