"""Scope grounding with and without deterministic scope expansion (DSE), per task family.

The paper's scope figure (fig:exp4a) over the benchmark world (`specs/world/`, 12 objects x 10
instructions): for each instruction the embedded vocabulary grounder proposes concepts and two
scopes are formed from the same proposal:

- DSE: `expand` - the transitive closure over the concepts' declared `includes`, with every
  relation's constituents (what an episode uses);
- no expansion (the ablation): the proposed concepts and their direct members only, each with
  the requirements attached to it; no deeper members and no relation constituents - the
  grounder names the targets and their visible parts, but enumerates nothing the
  specification declares behind them.

A scope is correct at a level when it contains every ground-truth face, feature or leaf
requirement of the task (`app.world.scope_levels`). Rates are printed per task family with
Wilson 95 % intervals, and drawn as the paper's three panels.

    .venv/bin/python -m bench.grounding.run [--png bench/grounding/grounding.png]
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path

from app.benchmark.stats import percent
from app.domain.scope import expand, ground_by_vocabulary
from app.domain.spec import SpecIndex
from app.sim.agent import direct_scope
from app.world import LEVELS as PAPER_LEVELS
from app.world import TASK_FAMILIES, TASK_FAMILY_NAMES, load_world, scope_levels

LEVELS = ("face", "feature", "leaf")
METHODS = ("DSE", "no expansion")


def without_expansion(index: SpecIndex, concepts: tuple[str, ...]) -> list[str]:
    """The ablation: requirements of the proposed concepts and of their direct members (the
    scope the VLM-without-FRAME controller of the full-system experiment works from)."""
    return direct_scope(index, concepts)


def evaluate() -> dict[tuple[str, str, str], list[bool]]:
    """(method, task family, level) -> correctness of every instruction."""
    hits: dict[tuple[str, str, str], list[bool]] = defaultdict(list)
    for w in load_world():
        if w.entry.level not in PAPER_LEVELS:
            continue                      # the paper's figure: L1, L2A, L2B (CNC is separate)
        for task in w.entry.tasks:
            grounded = ground_by_vocabulary(task.instruction, w.spec).concepts
            truth = scope_levels(w.index, task.scope)
            scopes = {"DSE": list(expand(w.index, grounded)),
                      "no expansion": without_expansion(w.index, grounded)}
            for method, scope in scopes.items():
                got = scope_levels(w.index, scope)
                for level, want, have in zip(LEVELS, truth, got, strict=True):
                    hits[(method, task.family, level)].append(want <= have)
    return hits


def plot(hits: dict[tuple[str, str, str], list[bool]], path: Path) -> None:
    """Three panels (face, feature, leaf) of grouped bars per task family."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4), sharey=True)
    width = 0.38
    for ax, level, letter in zip(axes, LEVELS, "abc", strict=True):
        for k, method in enumerate(METHODS):
            values = [100 * sum(hits[(method, f, level)]) / len(hits[(method, f, level)])
                      for f in TASK_FAMILIES]
            ax.bar([i + (k - 0.5) * width for i in range(len(TASK_FAMILIES))], values, width,
                   label=method, color=("#1f77b4", "#bbbbbb")[k])
        ax.set_xticks(range(len(TASK_FAMILIES)), TASK_FAMILIES)
        ax.set_title(f"({letter}) {level} level")
        ax.set_ylim(0, 105)
    axes[0].set_ylabel("correct grounding (%)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)


def main() -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--png", type=Path, default=Path("bench/grounding/grounding.png"))
    args = parser.parse_args()
    hits = evaluate()
    world = [w for w in load_world() if w.entry.level in PAPER_LEVELS]
    n = sum(len(w.entry.tasks) for w in world)
    print(f"{len(world)} objects, {n} instructions; correct = the scope contains every "
          "ground-truth face / feature / leaf requirement")
    head = f"{'family':<32}{'level':<9}" + "".join(f"{m:<28}" for m in METHODS)
    print(head)
    print("-" * len(head))
    for family in TASK_FAMILIES:
        for level in LEVELS:
            cells = []
            for method in METHODS:
                got = hits[(method, family, level)]
                cells.append(percent(sum(got), len(got)))
            label = f"{family} {TASK_FAMILY_NAMES[family]}" if level == "face" else ""
            print(f"{label:<32}{level:<9}" + "".join(f"{c:<28}" for c in cells))
    print("paper (fig:exp4a): DSE and its ablation are similar at face and feature level and "
          "diverge at leaf level, most for composite, relational and functional-goal tasks")
    plot(hits, args.png)
    print(f"figure: {args.png}")


if __name__ == "__main__":
    main()
