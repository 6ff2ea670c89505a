"""LOOK-based surface correspondence in the simulated cell: direct VLM judgment vs the gate.

The paper's protocol (Active Surface Correspondence, tab:surface-correspondence) on the
workpieces we ship, `cube-l1` and `validation-cube`, both of the cube family (the paper's L1 row
pools cube, stepped block, cylinder and bracket; we have only cubes). Per workpiece, five distinct
legal configurations are drawn; each is executed three times: a part is placed in it, the
compiled LOOK set (eq. 11) is run through the simulated wrist camera (`SimCell.look`) and the
region-matching VLM (`SimCell.match`) with its confusion model on. Both methods read the SAME
per-view scores:

- direct VLM judgment: the VLM's own reading of each view (its argmax region) is bound to the
  configuration whose predicted regions agree with the most of them, weighted by the LOOK weights
  of eq. 12 (ties in declaration order); it is always released;
- gated: `gate` (eq. 12-13) ranks the legal configurations and releases the best one only if its
  score, top-two margin and anchor check pass.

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
from typing import Any

import numpy as np

from app.domain.correspondence import compile_look_set, gate
from app.domain.spec import SpecIndex, parse_specification
from app.harness import spec_document
from app.sim.cell import SimCell
from app.sim.world import SimFaults, SimWorld, new_part
from bench.reorient_gate.run import rate

WORKPIECES = ("cube-l1", "validation-cube")
CONFIGURATIONS, EXECUTIONS = 5, 3
# tab:surface-correspondence, L1 (42 trials): candidate acc., wrong release / trial, abstention,
# released accuracy, in %; None where the paper marks "not applicable".
PAPER_L1: dict[str, tuple[float, float, float | None, float | None]] = {
    "direct VLM judgment": (54.8, 45.2, None, None),
    "gated (FRAME)": (92.9, 2.4, 9.5, 97.4),
}
PAPER_L2 = {"direct VLM judgment": (52.4, 47.6, None, None),
            "gated (FRAME)": (82.1, 3.6, 19.0, 95.6)}


@dataclass(frozen=True)
class Trial:
    """One execution: the truth, and what each method proposed and released."""

    workpiece: str
    truth: str
    direct: str
    gated_best: str
    gated_released: str | None
    reason: str

    def correct(self, index: SpecIndex, x: str | None) -> bool:
        """Whether `x` is the true configuration up to declared equivalence."""
        return x is not None and x in index.equivalence_class(self.truth)


def direct_judgment(index: SpecIndex, observed: Mapping[str, Mapping[str, float]]) -> str:
    """The configuration agreeing best with the argmax region of every view (no gate)."""
    read = {v: max(sorted(s), key=lambda r: s[r]) for v, s in observed.items() if s}
    best, best_agreement = next(iter(index.configurations)), -1.0
    for x, cfg in index.configurations.items():
        agreement = sum(index.looks[v].weight for v, r in read.items()
                        if r in {cfg.assignment[s] for s in index.looks[v].target_slots})
        if agreement > best_agreement:
            best, best_agreement = x, agreement
    return best


def observe(cell: SimCell, index: SpecIndex, looks: tuple[str, ...],
            serial: str) -> dict[str, dict[str, float]]:
    """Run the LOOK set once (round 1) and ask the VLM for per-region scores of every view."""
    regions: list[dict[str, Any]] = [
        {"id": r.id, "description": r.description,
         "signature": r.signature.model_dump(mode="json")} for r in index.spec.regions]
    observed: dict[str, dict[str, float]] = {}
    for v in looks:
        obs = cell.look(serial, v, list(index.looks[v].target_slots), 1, f"{serial}-look-{v}")
        scores = cell.match(serial, obs.image, regions, f"{serial}-match-{v}")
        observed[v] = {k: float(s) for k, s in scores.items()}
    return observed


def run(faults: SimFaults, seed: int, workdir: Path) -> tuple[list[Trial], dict[str, SpecIndex]]:
    """All trials of both workpieces, seeded; returns them and the index of each workpiece."""
    cell = SimCell(SimWorld(workdir / "world.sqlite"))
    rng = np.random.default_rng(seed)
    trials: list[Trial] = []
    indexes: dict[str, SpecIndex] = {}
    for name in WORKPIECES:
        spec = spec_document(name)
        index = indexes[name] = SpecIndex(parse_specification(spec))
        looks = compile_look_set(index)
        configs = list(index.configurations)
        chosen = rng.choice(len(configs), size=CONFIGURATIONS, replace=False)
        for ci in chosen:
            truth = configs[int(ci)]
            for e in range(EXECUTIONS):
                serial = f"SC-{name}-{truth}-{e}"
                # the specimen is never read by LOOK or match; the nominal is enough
                cell.world.place(new_part(serial, spec, {"id": f"{name}-nominal"}, truth,
                                          int(rng.integers(2**31)), faults))
                observed = observe(cell, index, looks, serial)
                decision = gate(index, observed)
                trials.append(Trial(name, truth, direct_judgment(index, observed),
                                    decision.best, decision.configuration, decision.reason))
    return trials, indexes


def paper_cell(value: float | None) -> str:
    """A paper percentage, or '-' where it is not applicable."""
    return "-" if value is None else f"{value:.1f}"


def report(trials: list[Trial], indexes: dict[str, SpecIndex], faults: SimFaults,
           seed: int) -> None:
    """Print the four metrics per method with Wilson intervals, beside the paper's L1 row."""
    n = len(trials)
    print(f"workpieces {', '.join(WORKPIECES)} (cube family only); {CONFIGURATIONS} "
          f"configurations x {EXECUTIONS} executions each = {n} trials; seed {seed}")
    for name, ix in indexes.items():
        print(f"  {name}: LOOK set {compile_look_set(ix)}; configurations "
              f"{sorted({t.truth for t in trials if t.workpiece == name})}")
    print(f"VLM: noise {faults.vlm_noise}, score swap {faults.vlm_confusion_rate}, miscount "
          f"{faults.vlm_miscount_rate}, missed counterbore {faults.vlm_missed_counterbore_rate},"
          f" duplicate face {faults.vlm_duplicate_face_rate}, multi-view penalty "
          f"{faults.vlm_multiview_penalty} per extra visible slot")
    widest = max(len(v.target_slots) for ix in indexes.values() for v in ix.looks.values())
    if widest == 1:
        print("  (every cube LOOK sees one slot, so the multi-view penalty never applies here; "
              "multi-view rounds are worse through the side-view duplicate-face mode)")
    print()
    head = (f"{'method':<21}{'cand. acc.':<26}{'wrong rel./trial':<26}{'abstain':<26}"
            f"{'released acc.':<26}paper L1 (%)")
    print(head)
    print("-" * len(head))
    for method in PAPER_L1:
        gated = method.startswith("gated")
        cand = sum(t.correct(indexes[t.workpiece], t.gated_best if gated else t.direct)
                   for t in trials)
        released = [t for t in trials if not gated or t.gated_released is not None]
        right = sum(t.correct(indexes[t.workpiece], t.gated_released if gated else t.direct)
                    for t in released)
        abstain = rate(n - len(released), n) if gated else "-"
        rel_acc = rate(right, len(released)) if gated else "-"
        paper = " / ".join(paper_cell(v) for v in PAPER_L1[method])
        print(f"{method:<21}{rate(cand, n):<26}{rate(len(released) - right, n):<26}"
              f"{abstain:<26}{rel_acc:<26}{paper}")
    print("paper L2 (%): " + "; ".join(f"{m} {' / '.join(paper_cell(v) for v in r)}"
                                       for m, r in PAPER_L2.items()))
    print("\ncells: k/n  rate [Wilson 95 %]\n")
    print(f"{'workpiece':<17}{'n':>3}{'direct ok':>11}{'gated cand ok':>15}{'released':>10}"
          f"{'released ok':>13}")
    for name, ix in indexes.items():
        ts = [t for t in trials if t.workpiece == name]
        print(f"{name:<17}{len(ts):>3}{sum(t.correct(ix, t.direct) for t in ts):>11}"
              f"{sum(t.correct(ix, t.gated_best) for t in ts):>15}"
              f"{sum(t.gated_released is not None for t in ts):>10}"
              f"{sum(t.correct(ix, t.gated_released) for t in ts):>13}")
    wrong = [t for t in trials if t.gated_released is not None
             and not t.correct(indexes[t.workpiece], t.gated_released)]
    for t in wrong:
        print(f"gated wrong release: {t.workpiece} truth {t.truth} released {t.gated_released}")


def main() -> None:
    """Parse arguments, run the seeded trials in a temporary world and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--vlm-noise", type=float, default=SimFaults().vlm_noise)
    parser.add_argument("--confusion", type=float, default=0.02, help="random score swap")
    parser.add_argument("--miscount", type=float, default=0.10)
    parser.add_argument("--missed-counterbore", type=float, default=0.10)
    parser.add_argument("--duplicate-face", type=float, default=0.50)
    parser.add_argument("--multiview-penalty", type=float, default=0.5)
    args = parser.parse_args()
    faults = SimFaults(vlm_noise=args.vlm_noise, vlm_confusion_rate=args.confusion,
                       vlm_miscount_rate=args.miscount,
                       vlm_missed_counterbore_rate=args.missed_counterbore,
                       vlm_duplicate_face_rate=args.duplicate_face,
                       vlm_multiview_penalty=args.multiview_penalty)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="correspondence-") as tmp:
        trials, indexes = run(faults, args.seed, Path(tmp))
    report(trials, indexes, faults, args.seed)
    print(f"\nrun time {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
