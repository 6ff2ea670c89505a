"""Whole episodes in the simulated cell: measured values against the specimens' as-built values.

Runs N seeded episodes per specimen (conforming and nonconforming, PASS and FAIL specs, varied
initial configurations) through the real service and worker code on an embedded SQLite ledger,
and prints per-characteristic errors (µm) against m_ref, verdict agreement with the reference
verdict (S applied to m_ref), and time figures. Figures, not assertions.

    .venv/bin/python bench/episode_accuracy.py [--episodes-per-case 3]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from app.domain.conformance import evaluate
from app.domain.episode import events as ev
from app.domain.spec import SpecIndex, parse_specification
from app.harness import InProcessCell, spec_document, specimen_document
from app.sim.specimen import parse_specimen, reference_values

CASES = [("cube-l1", "conforming"), ("cube-l1-fail", "conforming"),
         ("cube-l1", "nonconforming")]
CONFIGS = ["A-up.E-left", "B-up.E-left", "F-up.C-left", "E-up.D-left"]


def reference_verdict(index: SpecIndex, ref: dict[str, float], scope: tuple[str, ...]) -> str:
    ok = all(evaluate(index.requirements[r], ref[r]).conforming for r in scope)
    return "PASS" if ok else "NO-PASS"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes-per-case", type=int, default=3)
    args = parser.parse_args()
    errors: dict[str, list[float]] = defaultdict(list)
    agree = total = 0
    walls, actions, sim_seconds = [], [], []
    outcomes: dict[str, int] = defaultdict(int)
    with tempfile.TemporaryDirectory() as tmp:
        cell = InProcessCell(Path(tmp))
        try:
            n = 0
            for spec_name, kind in CASES:
                index = SpecIndex(parse_specification(spec_document(spec_name)))
                ref = reference_values(index, parse_specimen(specimen_document(kind), index))
                for k in range(args.episodes_per_case):
                    n += 1
                    cfg = CONFIGS[k % len(CONFIGS)]
                    t0 = time.perf_counter()
                    ep = cell.run(cell.start(f"B-{n}", spec=spec_name, specimen=kind,
                                             configuration=cfg, seed=100 + n))
                    walls.append(time.perf_counter() - t0)
                    outcomes[ep.state.outcome or "?"] += 1
                    total += 1
                    expected = reference_verdict(index, ref, ep.state.scope)
                    agree += ep.state.outcome == expected
                    dispatched = [e for e in ep.events if isinstance(e, ev.ActionDispatched)]
                    actions.append(sum(e.role != "model" for e in dispatched))
                    sim_seconds.append(sum(getattr(e, "duration_s", 0.0) for e in ep.events
                                           if e.is_input))
                    for e in ep.events:
                        if isinstance(e, ev.EvidenceAdmitted):
                            ch = index.requirements[e.requirement].characteristic
                            errors[ch].append(1000.0 * (e.value_mm - ref[e.requirement]))
        finally:
            cell.close()
    print(f"episode accuracy: {total} episodes, outcomes {dict(outcomes)}")
    print(f"verdict = reference verdict (S applied to m_ref): {agree}/{total}")
    print(f"{'characteristic':<15}{'n':>5}{'mean µm':>10}{'std µm':>9}{'max|e| µm':>11}")
    for name, errs in sorted(errors.items()):
        sd = statistics.stdev(errs) if len(errs) > 1 else 0.0
        print(f"{name:<15}{len(errs):>5}{statistics.fmean(errs):>10.2f}{sd:>9.2f}"
              f"{max(abs(e) for e in errs):>11.2f}")
    print(f"wall time per episode: mean {statistics.fmean(walls):.2f} s, max {max(walls):.2f} s")
    print(f"robot/profiler actions per episode: mean {statistics.fmean(actions):.1f}")
    print(f"modelled cell time per episode: mean {statistics.fmean(sim_seconds):.1f} s")


if __name__ == "__main__":
    main()
