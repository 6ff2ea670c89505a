"""LOOK-based surface correspondence in the simulated cell: direct VLM judgment vs the gate.

The paper's protocol (Active Surface Correspondence, tab:surface-correspondence) over the
benchmark world (`specs/world/`): one L1 and two L2 workpieces of each family (cube/block,
stepped block, cylinder, bracket); each presented in its five (cube, stepped block) or two
(cylinder, bracket) benchmark configurations, three executions each: 42 L1 and 84 L2 trials.
In every execution a part is placed and the compiled LOOK set (eq. 11) is run once through the
simulated wrist camera (`SimCell.look`); both methods are given the SAME images and query the
region-matching VLM (`SimCell.match`, confusion model on) as the paper's methods do:

- direct VLM judgment: all selected images go into one prompt (`views_in_prompt`), so each
  confusion mode is multiplied by the multi-view penalty per extra image; the VLM's reading
  of each image (its top region) is taken as that view's assignment. The prediction is a
  configuration only when the readings are mutually consistent (views of different slots read
  different regions) and some legal configuration shows each reading in its view's slots (the
  first such, in declaration order); otherwise the assignment is incoherent and wrong. It is
  always released;
- gated: one VLM call per image gives per-view region scores; `gate` (eq. 12-13) ranks the legal
  configurations and releases the best one only if its score, top-two margin and anchor check
  pass; a failed gate abstains (no further LOOK).

A candidate is correct when it is in the declared equivalence class of the true configuration.
Everything is seeded: two runs with the same `--seed` print identical tables.

    .venv/bin/python -m bench.correspondence.run [--seed 7]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from app.benchmark.stats import percent
from app.domain.correspondence import compile_look_set, gate
from app.domain.spec import SpecIndex
from app.sim.cell import SimCell
from app.sim.world import SimFaults, SimWorld, new_part
from app.world import Workpiece, load_world

EXECUTIONS = 3
# tab:surface-correspondence: candidate acc., wrong release / trial, abstention, released
# accuracy, in %; None where the paper marks "not applicable".
PAPER: dict[str, dict[str, tuple[float, float, float | None, float | None]]] = {
    "L1": {"direct VLM judgment": (54.8, 45.2, None, None),
           "gated (FRAME)": (92.9, 2.4, 9.5, 97.4)},
    "L2": {"direct VLM judgment": (52.4, 47.6, None, None),
           "gated (FRAME)": (82.1, 3.6, 19.0, 95.6)},
}
GOALS = {"L1": (1.0, 10.0), "L2": (1.0, 15.0)}   # wrong release, abstention (%)


@dataclass(frozen=True)
class Trial:
    """One execution: the truth, and what each method proposed and released."""

    workpiece: str
    tier: str
    truth: str
    direct: str | None
    gated_best: str
    gated_released: str | None
    reason: str

    def correct(self, index: SpecIndex, x: str | None) -> bool:
        """Whether `x` is the true configuration up to declared equivalence."""
        return x is not None and x in index.equivalence_class(self.truth)


def direct_judgment(index: SpecIndex, observed: Mapping[str, Mapping[str, float]]) -> str | None:
    """The VLM's whole assignment taken as is: its top region per view, bound without a gate."""
    read = {v: max(sorted(s), key=lambda r: s[r]) for v, s in observed.items() if s}
    views = list(read)
    for i, a in enumerate(views):
        for b in views[i + 1:]:
            disjoint = not set(index.looks[a].target_slots) & set(index.looks[b].target_slots)
            if disjoint and read[a] == read[b]:
                return None          # two physical faces assigned to one specification face
    for x, cfg in index.configurations.items():
        if all(r in {cfg.assignment[s] for s in index.looks[v].target_slots}
               for v, r in read.items()):
            return x
    return None


def observe(cell: SimCell, index: SpecIndex, looks: tuple[str, ...], serial: str,
            joint: bool = True) -> tuple[dict[str, dict[str, float]], dict[str, dict[str, float]]]:
    """Run the LOOK set once; the VLM's per-view scores and (`joint`) its joint-prompt scores."""
    regions = index.region_descriptions()
    per_view: dict[str, dict[str, float]] = {}
    together: dict[str, dict[str, float]] = {}
    for v in looks:
        obs = cell.look(serial, v, list(index.looks[v].target_slots), 1, f"{serial}-look-{v}")
        scores = cell.match(serial, obs.image, regions, f"{serial}-match-{v}")
        per_view[v] = {k: float(s) for k, s in scores.items()}
        if joint:
            scores = cell.match(serial, obs.image, regions, f"{serial}-joint-{v}",
                                views_in_prompt=len(looks))
            together[v] = {k: float(s) for k, s in scores.items()}
    return per_view, together


def run(world: list[Workpiece], faults: SimFaults, seed: int, workdir: Path) -> list[Trial]:
    """All trials of every workpiece, seeded."""
    cell = SimCell(SimWorld(workdir / "world.sqlite"))
    rng = np.random.default_rng(seed)
    trials: list[Trial] = []
    for w in world:
        looks = compile_look_set(w.index)
        for truth in w.entry.configurations:
            for e in range(EXECUTIONS):
                serial = f"SC-{w.name}-{truth}-{e}"
                cell.world.place(new_part(serial, dict(w.spec_document),
                                          dict(w.specimen_document), truth,
                                          int(rng.integers(2**31)), faults))
                observed, joint = observe(cell, w.index, looks, serial)
                decision = gate(w.index, observed)
                trials.append(Trial(w.name, w.entry.tier, truth,
                                    direct_judgment(w.index, joint), decision.best,
                                    decision.configuration, decision.reason))
    return trials


def paper_cell(value: float | None) -> str:
    """A paper percentage, or '-' where it is not applicable."""
    return "-" if value is None else f"{value:.1f}"


def table(trials: list[Trial], indexes: Mapping[str, SpecIndex], tier: str) -> list[str]:
    """The paper's four metrics per method for one tier, with the paper's row beside them."""
    ts = [t for t in trials if t.tier == tier]
    n = len(ts)
    head = (f"{'method':<21}{'cand. acc.':<26}{'wrong rel./trial':<26}{'abstain':<26}"
            f"{'released acc.':<26}paper {tier} (%)")
    lines = [f"{tier}: {n} trials", head, "-" * len(head)]
    for method, paper in PAPER[tier].items():
        gated = method.startswith("gated")
        cand = sum(t.correct(indexes[t.workpiece], t.gated_best if gated else t.direct)
                   for t in ts)
        released = [t for t in ts if not gated or t.gated_released is not None]
        right = sum(t.correct(indexes[t.workpiece], t.gated_released if gated else t.direct)
                    for t in released)
        abstain = percent(n - len(released), n) if gated else "-"
        rel_acc = percent(right, len(released)) if gated else "-"
        lines.append(f"{method:<21}{percent(cand, n):<26}{percent(len(released) - right, n):<26}"
                     f"{abstain:<26}{rel_acc:<26}{' / '.join(paper_cell(v) for v in paper)}")
    return lines


def report(trials: list[Trial], world: list[Workpiece], faults: SimFaults, seed: int) -> None:
    """Print the per-tier tables, the goals, and a per-workpiece breakdown."""
    indexes = {w.name: w.index for w in world}
    print(f"{len(world)} workpieces x their benchmark configurations x {EXECUTIONS} executions"
          f" = {len(trials)} trials; seed {seed}")
    print(f"VLM: noise {faults.vlm_noise}, score swap {faults.vlm_confusion_rate}, miscount "
          f"{faults.vlm_miscount_rate}, missed counterbore {faults.vlm_missed_counterbore_rate},"
          f" duplicate face {faults.vlm_duplicate_face_rate}, multi-view penalty "
          f"{faults.vlm_multiview_penalty} per extra visible slot or image in the prompt")
    print("cells: k/n  % [Wilson 95 %]\n")
    for tier in ("L1", "L2"):
        for line in table(trials, indexes, tier):
            print(line)
        ts = [t for t in trials if t.tier == tier]
        wrong = sum(t.gated_released is not None
                    and not t.correct(indexes[t.workpiece], t.gated_released) for t in ts)
        abstain = sum(t.gated_released is None for t in ts)
        goal_wrong, goal_abstain = GOALS[tier]
        met = (100 * wrong / len(ts) <= goal_wrong and 100 * abstain / len(ts) <= goal_abstain)
        print(f"goal {tier}: wrong release <= {goal_wrong:.0f} %, abstention <= "
              f"{goal_abstain:.0f} %: {'met' if met else 'NOT met'}\n")
    print(f"{'workpiece':<14}{'tier':<5}{'LOOK set':<40}{'n':>3}{'direct ok':>11}"
          f"{'gated cand ok':>15}{'released':>10}{'released ok':>13}")
    for w in world:
        ix = w.index
        ts = [t for t in trials if t.workpiece == w.name]
        print(f"{w.name:<14}{w.entry.tier:<5}{','.join(compile_look_set(ix)):<40}{len(ts):>3}"
              f"{sum(t.correct(ix, t.direct) for t in ts):>11}"
              f"{sum(t.correct(ix, t.gated_best) for t in ts):>15}"
              f"{sum(t.gated_released is not None for t in ts):>10}"
              f"{sum(t.correct(ix, t.gated_released) for t in ts):>13}")
    for t in trials:
        if t.gated_released is not None and not t.correct(indexes[t.workpiece],
                                                          t.gated_released):
            print(f"gated wrong release: {t.workpiece} truth {t.truth} released "
                  f"{t.gated_released}")


def main() -> None:
    """Parse arguments, run the seeded trials in a temporary world and print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--vlm-noise", type=float, default=SimFaults().vlm_noise)
    parser.add_argument("--confusion", type=float, default=0.02, help="random score swap")
    parser.add_argument("--miscount", type=float, default=0.05)
    parser.add_argument("--missed-counterbore", type=float, default=0.05)
    parser.add_argument("--duplicate-face", type=float, default=0.30)
    parser.add_argument("--multiview-penalty", type=float, default=1.0)
    parser.add_argument("--repeat", type=int, default=1,
                        help="also summarize the gate over this many consecutive seeds")
    args = parser.parse_args()
    faults = SimFaults(vlm_noise=args.vlm_noise, vlm_confusion_rate=args.confusion,
                       vlm_miscount_rate=args.miscount,
                       vlm_missed_counterbore_rate=args.missed_counterbore,
                       vlm_duplicate_face_rate=args.duplicate_face,
                       vlm_multiview_penalty=args.multiview_penalty)
    world = load_world()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="correspondence-") as tmp:
        trials = run(world, faults, args.seed, Path(tmp))
    report(trials, world, faults, args.seed)
    if args.repeat > 1:
        summarize(world, faults, range(args.seed, args.seed + args.repeat))
    print(f"\nrun time {time.perf_counter() - t0:.1f} s")


def summarize(world: list[Workpiece], faults: SimFaults, seeds: range) -> None:
    """Pooled rates over several seeds: direct accuracy, gated wrong release and abstention."""
    indexes = {w.name: w.index for w in world}
    pooled: list[Trial] = []
    for seed in seeds:
        with tempfile.TemporaryDirectory(prefix="correspondence-") as tmp:
            pooled += run(world, faults, seed, Path(tmp))
    print(f"\npooled over seeds {seeds.start}..{seeds.stop - 1}:")
    for tier in ("L1", "L2"):
        ts = [t for t in pooled if t.tier == tier]
        direct = sum(t.correct(indexes[t.workpiece], t.direct) for t in ts)
        wrong = sum(t.gated_released is not None
                    and not t.correct(indexes[t.workpiece], t.gated_released) for t in ts)
        abstain = sum(t.gated_released is None for t in ts)
        print(f"  {tier}: direct cand. acc. {percent(direct, len(ts))}; gated wrong release "
              f"{percent(wrong, len(ts))}; abstention {percent(abstain, len(ts))}")


if __name__ == "__main__":
    main()
