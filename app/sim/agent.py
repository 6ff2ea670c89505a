"""The simulated VLM controller of the `vlm_direct` baseline ("VLM without FRAME").

One model reads the instruction and S, looks, reorients, scans, reads the geometric operators'
values and decides completion, statuses, report and verdict. It is a competent agent: it follows
a sensible plan and uses the shared cell exactly as FRAME does. What it lacks are FRAME's
deterministic parts, and its errors are the kinds the paper reports for that baseline:

- scope: it takes the requirements the named concepts list directly (no deterministic
  expansion through groups, functions and relations), brings in a relation's constituents only
  with `agent_relation_expand_rate`, and with `agent_scope_omission_rate` drops one requirement;
- correspondence: it judges the whole configuration from the LOOK images in one joint prompt
  (the simulated VLM's direct judgment, with its multi-view penalty) and takes the best, with no
  score or margin threshold and no abstention; after a REORIENT it looks again and believes its
  own judgment, or with `agent_skip_look_rate` believes the VLA's report without looking;
- evidence: it uses every value the operators return, admissible or not; a missing value is
  re-scanned with `agent_rescan_rate`, otherwise the requirement is left unmeasured;
- completion: with `agent_premature_rate` after a scan it decides it has seen enough;
- conformance: it compares values with the limits of S itself and misjudges one with
  `agent_misjudge_rate`; what it did not measure it reports conforming.

Every draw comes from the part seed and the command's ordinal (`draw_key`), so the PASS-spec and
FAIL-spec episodes of a benchmark unit see the same controller behaviour.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from app.domain.conformance import EvidenceRecord, evaluate
from app.domain.episode.route import skill_path
from app.domain.relations import evaluate_relation
from app.domain.scope import ground_by_vocabulary
from app.domain.spec import SpecIndex
from app.sim.cell import SimCell, draw_key
from app.sim.world import SimFaults, draw

MODEL = "sim-vlm-controller-1"


def direct_scope(ix: SpecIndex, concepts: tuple[str, ...]) -> list[str]:
    """The requirements the named concepts (and their direct members) list: no expansion."""
    reached: list[str] = []
    for cid in concepts:
        concept = ix.concepts[cid]
        for c in (concept, *(ix.concepts[m] for m in concept.includes if m in ix.concepts)):
            reached += [r for r in c.requirements if r not in reached]
    return reached


class SimController:
    """Chooses the next action of a vlm_direct episode from its notes and latest observation."""

    def __init__(self, cell: SimCell) -> None:
        self.cell = cell

    def choose(self, ix: SpecIndex, payload: dict[str, Any], command_id: str,
               images: dict[str, bytes]) -> dict[str, Any]:
        """The ActionChosen fields (action, args, scope, believed_configuration, notes...)."""
        part = self.cell.world.get(payload["part_serial"])
        f = part.faults
        rng = draw(part.seed, "controller", draw_key(command_id))
        notes = dict(payload.get("notes") or {})
        obs = payload["observation"]
        kind = obs.get("kind")
        if kind == "start" or "plan" not in notes:
            notes = self._plan(ix, payload["instruction"], f, rng)
            return self._act(ix, notes, "LOOK", {}, "establish the part's pose")
        if kind == "look":
            notes["config"] = self._judge(ix, payload, command_id, images)
        elif kind == "reorient":
            x = notes.get("config")
            trust = obs.get("reported") == "completed" and rng.random() < f.agent_skip_look_rate
            notes["config"] = ix.apply_skill(x, obs["skill"]) if trust and x else None
        elif kind == "readings":
            stop = self._read(ix, notes, obs, f, rng)
            if stop is not None:
                return stop
            if notes["plan"] and rng.random() < f.agent_premature_rate:
                return self._finish(ix, notes, f, rng, "the evidence looks sufficient")
        elif kind == "failed":
            if obs.get("action") in ("Reorient", "Look"):
                notes["config"] = None
            elif obs.get("action") == "Scan":
                region = notes.get("target")
                notes["plan"] = [r for r in notes["plan"] if ix.requirements[r].region != region]
        elif kind == "refused":
            if obs.get("action") == "LOOK":
                return self._finish(ix, notes, f, rng, "no more observations allowed")
            notes["plan"] = notes["plan"][1:]
        return self._next(ix, notes, f, rng)

    # ---- planning ------------------------------------------------------------------------

    def _plan(self, ix: SpecIndex, instruction: str, f: SimFaults,
              rng: np.random.Generator) -> dict[str, Any]:
        concepts = ground_by_vocabulary(instruction, ix.spec).concepts
        scope = direct_scope(ix, tuple(concepts))
        if len(scope) > 1 and rng.random() < f.agent_scope_omission_rate:
            scope.pop(int(rng.integers(len(scope))))
        plan: list[str] = []
        for rid in scope:
            req = ix.requirements[rid]
            if not req.relates:
                plan.append(rid)
            elif rng.random() < f.agent_relation_expand_rate:
                plan += list(req.relates)
        plan = list(dict.fromkeys(plan))
        return {"scope": scope, "plan": plan, "config": None, "target": None, "readings": {}}

    def _judge(self, ix: SpecIndex, payload: dict[str, Any], command_id: str,
               images: dict[str, bytes]) -> str:
        """Direct whole-assignment judgment: the configuration best explaining the images."""
        regions = ix.region_descriptions()
        scores: dict[str, dict[str, float]] = {}
        for view, image in sorted(images.items()):
            scores[view] = self.cell.match(payload["part_serial"], image, regions,
                                           f"{draw_key(command_id)}:{view}",
                                           views_in_prompt=len(images))

        def fit(x: str) -> float:
            a = ix.configurations[x].assignment
            return sum(float(scores[v].get(a[slot], 0.0)) for v in scores
                       for slot in ix.looks[v].target_slots)

        return max(sorted(ix.configurations), key=fit)

    def _read(self, ix: SpecIndex, notes: dict[str, Any], obs: dict[str, Any], f: SimFaults,
              rng: np.random.Generator) -> dict[str, Any] | None:
        """Take in a scan's readings; returns a re-scan action when a value is missing."""
        region, cid = obs["region"], obs["scan_command_id"]
        missing = []
        for r in obs["readings"]:
            rid = r["requirement"]
            if r.get("value_mm") is None:
                missing.append(rid)
                continue
            d = r.get("details") or {}
            notes["readings"][rid] = {"value_mm": r["value_mm"], "scan": cid, "region": region,
                                      "u": d.get("center_u_mm"), "v": d.get("center_v_mm")}
        rescans = notes.setdefault("rescans", {})
        if missing and rescans.get(region, 0) < 1 and rng.random() < f.agent_rescan_rate:
            rescans[region] = rescans.get(region, 0) + 1
            return self._act(ix, notes, "SCAN", {"region": region, "requirements": missing},
                             f"no value for {', '.join(missing)}: scan again")
        done = set(notes["readings"]) | set(missing)
        notes["plan"] = [r for r in notes["plan"] if r not in done]
        return None

    def _next(self, ix: SpecIndex, notes: dict[str, Any], f: SimFaults,
              rng: np.random.Generator) -> dict[str, Any]:
        x = notes.get("config")
        if x is None:
            return self._act(ix, notes, "LOOK", {}, "pose unknown")
        while notes["plan"]:
            regions = [g for g in dict.fromkeys(ix.requirements[r].region
                                                for r in notes["plan"]) if g is not None]
            here = [g for g in regions if g in ix.scannable(x)]
            if here:
                g = here[0]
                notes["target"] = g
                todo = [r for r in notes["plan"] if ix.requirements[r].region == g]
                return self._act(ix, notes, "SCAN", {"region": g, "requirements": todo},
                                 f"{g} is up")
            found = skill_path(ix, x, regions, frozenset())
            if found is not None:
                path, _, g = found
                notes["target"] = g
                return self._act(ix, notes, "REORIENT", {"skill": path[0], "target_region": g},
                                 f"bring {g} up")
            notes["plan"] = [r for r in notes["plan"] if ix.requirements[r].region != regions[0]]
        return self._finish(ix, notes, f, rng, "every planned characteristic is read")

    def _finish(self, ix: SpecIndex, notes: dict[str, Any], f: SimFaults,
                rng: np.random.Generator, why: str) -> dict[str, Any]:
        readings = notes["readings"]
        statuses: dict[str, bool] = {}
        based_on: dict[str, str | None] = {r: v["scan"] for r, v in readings.items()}
        constituents: dict[str, list[str]] = {}
        records = {r: EvidenceRecord(r, v["value_mm"], v["region"], "", "", v["scan"],
                                     None if v["u"] is None or v["v"] is None
                                     else (v["u"], v["v"])) for r, v in readings.items()}
        for rid in notes["scope"]:
            req = ix.requirements[rid]
            based_on.setdefault(rid, None)
            value: float | None = None
            if req.relates:
                rel = evaluate_relation(req, records)
                if rel is not None and rel.value_mm is not None:
                    value, constituents[rid] = rel.value_mm, list(req.relates)
            elif rid in readings:
                value = float(readings[rid]["value_mm"])
            if value is None:
                statuses[rid] = True          # not measured: assumed conforming
                continue
            ok = evaluate(req, value).conforming
            statuses[rid] = (not ok) if rng.random() < f.agent_misjudge_rate else ok
        verdict = "PASS" if all(statuses.values()) else "NO-PASS"
        return self._act(ix, notes, "FINISH", {"verdict": verdict, "statuses": statuses,
                                               "based_on": based_on,
                                               "constituents": constituents}, why)

    @staticmethod
    def _act(ix: SpecIndex, notes: dict[str, Any], action: str, args: dict[str, Any],
             why: str) -> dict[str, Any]:
        return {"action": action, "args": args, "scope": list(notes["scope"]),
                "believed_configuration": notes.get("config"), "notes": notes,
                "rationale": why, "model": MODEL}
