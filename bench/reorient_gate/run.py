"""Post-reorientation state admission in the simulated cell, with and without the gate.

The paper's protocol (Active Surface Correspondence, tab:correspondence-gate) over the eight L2
workpieces of the benchmark world and their five task families, one execution per object-task
pair (40 trials): the task is the family's first instruction and its expected face f_exp the
first region of its ground-truth scope. Each trial starts from a random admissible configuration
(any declared one) in which f_exp is not scannable and one skill exposes it, commands that skill,
lets the simulated VLA execute it, runs the compiled LOOK set through the simulated wrist camera
and region-matching VLM, and asks two questions:

- gated: does `gate` release a configuration equivalent to the candidate (the commanded skill
  applied to the start) in which f_exp is scannable? (`steps.run_gate`'s rule);
- ungated: did the VLA report a completed action? (every completed action is admitted)

Trials are classified by the world's true configuration after the motion: correct-face when
f_exp is scannable there. The VLA's outcomes follow the paper's class sizes: a seeded
permutation makes `--successes` (15) of the 40 executions succeed and the others fail as a
wrong flip or no motion in the given mix (a wrong flip that happens to expose f_exp counts as
correct-face). Everything is seeded.

    .venv/bin/python -m bench.reorient_gate.run [--seed 7]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from app.benchmark.stats import rate
from app.domain.correspondence import compile_look_set, gate
from app.domain.episode.route import skill_path
from app.domain.spec import SpecIndex
from app.sim.cell import SimCell
from app.sim.world import SimFaults, SimWorld, new_part
from app.world import TASK_FAMILIES, Workpiece, load_world
from bench.correspondence.run import observe

OUTCOMES = ("success", "wrong_flip", "noop", "drop")
PAPER = {"w/o correspondence gate": ((15, 15), (25, 25)),
         "w/ correspondence gate": ((14, 15), (2, 25))}
PAPER_TEXT = ("paper: \"the ungated variant accepts all 15 correct-face states but also all 25 "
              "wrong-face states. The gate retains 14 of 15 correct states while reducing "
              "wrong-face admission to 2 of 25.\" (matched L2 executions)")
GOAL = "goal: wrong-face admission <= 1/25 with correct-face acceptance >= 14/15"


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


def one_step_starts(index: SpecIndex, target: str) -> list[tuple[str, str]]:
    """(start, skill) where the target is not scannable and one skill exposes it."""
    starts = []
    for x in index.configurations:
        if target in index.scannable(x):
            continue
        found = skill_path(index, x, [target], frozenset())
        if found is not None and len(found[0]) == 1:
            starts.append((x, found[0][0]))
    return starts


def run_trial(cell: SimCell, index: SpecIndex, looks: tuple[str, ...], serial: str,
              start: str, target: str, skill: str) -> Trial:
    """Execute the commanded skill, LOOK, match, gate; classify by the simulated truth."""
    reported, _ = cell.reorient(serial, skill, f"{serial}-reorient")
    truth = cell.world.get(serial)
    outcome = truth.applied[f"{serial}-reorient"]
    correct = truth.location == "stage" and target in index.scannable(truth.configuration)
    observed, _ = observe(cell, index, looks, serial, joint=False)
    decision = gate(index, observed)
    candidate = index.apply_skill(start, skill)
    verified = (decision.configuration is not None and candidate is not None
                and decision.configuration in index.equivalence_class(candidate)
                and target in index.scannable(decision.configuration))
    ungated = reported == "succeeded"
    return Trial(start, target, skill, outcome, correct, ungated, ungated and verified,
                 not decision.released)


def outcomes(args: argparse.Namespace, n: int, rng: np.random.Generator) -> list[str]:
    """The VLA outcome of each of n executions: `successes` successes, the rest failures."""
    mix = np.array([args.wrong_flip, args.noop, args.drop], dtype=float)
    failures = rng.choice(["wrong_flip", "noop", "drop"], size=n - args.successes,
                          p=mix / mix.sum())
    forced = ["success"] * args.successes + [str(o) for o in failures]
    return [forced[i] for i in rng.permutation(n)]


def sample(args: argparse.Namespace, workdir: Path) -> list[Trial]:
    """One trial per L2 object and task family."""
    pieces: list[Workpiece] = [w for w in load_world() if w.entry.tier == "L2"]
    units = [(w, next(t for t in w.entry.tasks if t.family == fam))
             for w in pieces for fam in TASK_FAMILIES]
    rng = np.random.default_rng(args.seed)
    forced = outcomes(args, len(units), rng)
    cell = SimCell(SimWorld(workdir / "world.sqlite"))
    trials = []
    for i, ((w, task), outcome) in enumerate(zip(units, forced, strict=True)):
        target = next(r for r in (w.index.requirements[q].region for q in task.scope) if r)
        starts = one_step_starts(w.index, target)
        start, skill = starts[int(rng.integers(len(starts)))]
        faults = SimFaults(reorient_outcomes=(outcome,), vlm_noise=args.vlm_noise,
                           vlm_confusion_rate=args.confusion,
                           vlm_miscount_rate=args.miscount,
                           vlm_missed_counterbore_rate=args.missed_counterbore,
                           vlm_duplicate_face_rate=args.duplicate_face,
                           vlm_multiview_penalty=args.multiview_penalty)
        serial = f"RG-{i:03d}-{w.name}-{task.id}"
        cell.world.place(new_part(serial, dict(w.spec_document), dict(w.specimen_document),
                                  start, int(rng.integers(2**31)), faults))
        trials.append(run_trial(cell, w.index, compile_look_set(w.index), serial, start,
                                target, skill))
    return trials


def report(trials: list[Trial], args: argparse.Namespace) -> None:
    """Print the admission table beside the paper's, the outcome breakdown and abstentions."""
    correct = [t for t in trials if t.correct_face]
    wrong = [t for t in trials if not t.correct_face]
    print(f"{len(trials)} trials (8 L2 workpieces x T1-T5); VLA: {args.successes} successes, "
          f"failures wrong_flip:noop:drop = {args.wrong_flip}:{args.noop}:{args.drop}; VLM noise "
          f"{args.vlm_noise:.3f}, swap {args.confusion}, miscount {args.miscount}, missed "
          f"counterbore {args.missed_counterbore}, duplicate face {args.duplicate_face}, "
          f"multi-view penalty {args.multiview_penalty}; seed {args.seed}")
    print(f"correct-face {len(correct)}, wrong-face {len(wrong)}\n")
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
    print(f"\n{PAPER_TEXT}\n{GOAL}\n")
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
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--successes", type=int, default=15, help="VLA successes of 40")
    parser.add_argument("--wrong-flip", type=float, default=0.6)
    parser.add_argument("--noop", type=float, default=0.4)
    parser.add_argument("--drop", type=float, default=0.0)
    parser.add_argument("--vlm-noise", type=float, default=SimFaults().vlm_noise)
    parser.add_argument("--confusion", type=float, default=0.02, help="random score swap")
    parser.add_argument("--miscount", type=float, default=0.05)
    parser.add_argument("--missed-counterbore", type=float, default=0.05)
    parser.add_argument("--duplicate-face", type=float, default=0.30)
    parser.add_argument("--multiview-penalty", type=float, default=1.0)
    args = parser.parse_args()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="reorient-gate-") as tmp:
        trials = sample(args, Path(tmp))
    report(trials, args)
    print(f"run time {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
