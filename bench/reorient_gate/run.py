"""Post-reorientation state admission in the simulated cell, with and without the gate.

The paper's protocol (Active Surface Correspondence, tab:correspondence-gate) on cube-l1 and its
conforming specimen: each trial starts from a random admissible configuration in which a required
region (face_A or face_B) is not scannable, commands the first skill of the shortest legal path
(`skill_path`), lets the simulated VLA execute it with a realistic outcome mix, runs the compiled
LOOK set through the simulated wrist camera and region-matching VLM, and asks two questions:

- gated: does `gate` release a configuration equivalent to the candidate (the commanded skill
  applied to the start) in which the target is scannable? (`steps.run_gate`'s rule);
- ungated: did the VLA report success?

Trials are classified by the world's true configuration after the motion: correct-face when the
target is scannable there. Starts are drawn only where one skill exposes the target, the case in
which the episode verifies the target region itself (`verify_region`); a first step of a longer
path is verified against its intermediate configuration only. Class sizes follow the paper by
quota sampling: trials are drawn until each class has its share of `--trials` (15/25 of 40);
draws of an already full class are discarded and counted. Everything is seeded.

    .venv/bin/python -m bench.reorient_gate.run [--trials 40] [--seed 7]
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from app.domain.correspondence import compile_look_set, gate
from app.domain.episode.route import skill_path
from app.domain.spec import SpecIndex, parse_specification
from app.harness import spec_document, specimen_document
from app.sim.cell import SimCell
from app.sim.world import SimFaults, SimWorld, new_part

TARGETS = ("face_A", "face_B")  # the cube-l1 regions that carry requirements
OUTCOMES = ("success", "wrong_flip", "noop", "drop")
PAPER = {"w/o correspondence gate": ((15, 15), (25, 25)),
         "w/ correspondence gate": ((14, 15), (2, 25))}
PAPER_TEXT = ("paper: \"the ungated variant accepts all 15 correct-face states but also all 25 "
              "wrong-face states. The gate retains 14 of 15 correct states while reducing "
              "wrong-face admission to 2 of 25.\" (matched L2 executions)")


@dataclass(frozen=True)
class Trial:
    """One post-reorientation trial: what was commanded, what happened, what each arm accepted."""

    start: str
    target: str
    skill: str
    outcome: str
    correct_face: bool
    ungated: bool
    gated: bool
    abstained: bool


def wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score 95 % interval for k successes in n trials ((nan, nan) when n = 0)."""
    if n == 0:
        return math.nan, math.nan
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def one_step_starts(index: SpecIndex) -> list[tuple[str, str, str]]:
    """(start, target, skill) where the target is not scannable and one skill exposes it."""
    pairs = []
    for target in TARGETS:
        for x in index.configurations:
            if target in index.scannable(x):
                continue
            found = skill_path(index, x, [target], frozenset())
            if found is not None and len(found[0]) == 1:
                pairs.append((x, target, found[0][0]))
    return pairs


def run_trial(cell: SimCell, index: SpecIndex, looks: tuple[str, ...], serial: str,
              start: str, target: str, skill: str) -> Trial:
    """Execute the commanded skill, LOOK, match, gate; classify by the simulated truth."""
    reported, _ = cell.reorient(serial, skill, f"{serial}-reorient")
    truth = cell.world.get(serial)
    outcome = truth.applied[f"{serial}-reorient"]
    correct = truth.location == "stage" and target in index.scannable(truth.configuration)
    regions: list[dict[str, Any]] = [
        {"id": r.id, "description": r.description,
         "signature": r.signature.model_dump(mode="json")}
        for r in index.spec.regions
    ]
    observed: dict[str, dict[str, float]] = {}
    for v in looks:
        obs = cell.look(serial, v, list(index.looks[v].target_slots), 1, f"{serial}-look-{v}")
        scores = cell.match(serial, obs.image, regions, f"{serial}-match-{v}")
        observed[v] = {k: float(s) for k, s in scores.items()}
    decision = gate(index, observed)
    candidate = index.apply_skill(start, skill)
    verified = (decision.configuration is not None and candidate is not None
                and decision.configuration in index.equivalence_class(candidate)
                and target in index.scannable(decision.configuration))
    ungated = reported == "succeeded"
    return Trial(start, target, skill, outcome, correct, ungated, ungated and verified,
                 not decision.released)


def sample(args: argparse.Namespace, workdir: Path) -> tuple[list[Trial], int]:
    """Draw trials until both classes reach their quota; returns kept trials and discards."""
    spec, specimen = spec_document("cube-l1"), specimen_document("conforming")
    index = SpecIndex(parse_specification(spec))
    looks = compile_look_set(index)
    pairs = one_step_starts(index)
    faults = SimFaults(vla_wrong_flip_rate=args.wrong_flip, vla_noop_rate=args.noop,
                       vla_drop_rate=args.drop, vlm_noise=args.vlm_noise,
                       vlm_confusion_rate=args.confusion)
    cell = SimCell(SimWorld(workdir / "world.sqlite"))
    rng = np.random.default_rng(args.seed)
    quota = {True: round(args.trials * 15 / 40), False: args.trials - round(args.trials * 15 / 40)}
    kept: list[Trial] = []
    discarded = 0
    for i in range(args.max_draws):
        if all(sum(t.correct_face == c for t in kept) >= q for c, q in quota.items()):
            break
        start, target, skill = pairs[int(rng.integers(len(pairs)))]
        serial = f"RG-{i:04d}"
        cell.world.place(new_part(serial, spec, specimen, start, int(rng.integers(2**31)),
                                  faults))
        trial = run_trial(cell, index, looks, serial, start, target, skill)
        if sum(t.correct_face == trial.correct_face for t in kept) < quota[trial.correct_face]:
            kept.append(trial)
        else:
            discarded += 1
    return kept, discarded


def rate(k: int, n: int) -> str:
    """`k/n  rate [lo, hi]` with the Wilson 95 % interval."""
    lo, hi = wilson(k, n)
    return f"{k:>2}/{n:<2} {k / n if n else math.nan:5.2f} [{lo:.2f}, {hi:.2f}]"


def report(trials: list[Trial], discarded: int, args: argparse.Namespace) -> None:
    """Print the admission table beside the paper's, the outcome breakdown and abstentions."""
    correct = [t for t in trials if t.correct_face]
    wrong = [t for t in trials if not t.correct_face]
    print(f"outcome mix: success {1 - args.wrong_flip - args.noop - args.drop:.2f}, wrong_flip "
          f"{args.wrong_flip:.2f}, noop {args.noop:.2f}, drop {args.drop:.2f}; vlm_noise "
          f"{args.vlm_noise:.3f}, vlm_confusion_rate {args.confusion:.3f}; seed {args.seed}")
    print(f"trials kept {len(trials)} (correct-face {len(correct)}, wrong-face {len(wrong)}), "
          f"quota-sampled; {discarded} draws of a full class discarded\n")
    head = f"{'method':<26}{'correct-face acceptance':<30}{'wrong-face admission':<30}paper"
    print(head)
    print("-" * len(head))
    for name, attr in (("w/o correspondence gate", "ungated"),
                       ("w/ correspondence gate", "gated")):
        ok = sum(getattr(t, attr) for t in correct)
        bad = sum(getattr(t, attr) for t in wrong)
        (pk, pn), (qk, qn) = PAPER[name]
        print(f"{name:<26}{rate(ok, len(correct)):<30}{rate(bad, len(wrong)):<30}"
              f"{pk}/{pn}, {qk}/{qn}")
    print(f"\n{PAPER_TEXT}\n")
    print(f"{'VLA outcome':<12}{'n':>4}{'correct':>9}{'wrong':>7}{'ungated acc':>13}"
          f"{'gated acc':>11}{'abstained':>11}")
    by = Counter(t.outcome for t in trials)
    for o in OUTCOMES:
        ts = [t for t in trials if t.outcome == o]
        print(f"{o:<12}{by[o]:>4}{sum(t.correct_face for t in ts):>9}"
              f"{sum(not t.correct_face for t in ts):>7}{sum(t.ungated for t in ts):>13}"
              f"{sum(t.gated for t in ts):>11}{sum(t.abstained for t in ts):>11}")
    print(f"{'all':<12}{len(trials):>4}{len(correct):>9}{len(wrong):>7}"
          f"{sum(t.ungated for t in trials):>13}{sum(t.gated for t in trials):>11}"
          f"{sum(t.abstained for t in trials):>11}")
    rejected = sum(t.ungated and not t.gated and not t.abstained for t in trials)
    print(f"\ngate abstentions: {sum(t.abstained for t in trials)}; released but rejected "
          f"(mismatch with the candidate or target not scannable): {rejected}")


def main() -> None:
    """Parse arguments, run the seeded trials in a temporary world and print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=40, help="kept trials (15/40 correct)")
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--wrong-flip", type=float, default=0.25)
    parser.add_argument("--noop", type=float, default=0.10)
    parser.add_argument("--drop", type=float, default=0.05)
    parser.add_argument("--vlm-noise", type=float, default=SimFaults().vlm_noise)
    parser.add_argument("--confusion", type=float, default=0.05, help="vlm_confusion_rate")
    parser.add_argument("--max-draws", type=int, default=2000)
    args = parser.parse_args()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="reorient-gate-") as tmp:
        trials, discarded = sample(args, Path(tmp))
    report(trials, discarded, args)
    print(f"run time {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
