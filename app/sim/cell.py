"""Behaviour of the simulated cell: wrist camera, region-matching VLM, VLA and profiler.

Each method is a device or model as a worker would drive it; randomness comes only from
`world.draw(part seed, purpose, command ordinal)`, so a re-delivered command reproduces its
draw, and two episodes of one part seed that issue the same commands (a benchmark unit's
PASS-spec and FAIL-spec runs) see the same VLM, VLA and profiler behaviour.
"""

from __future__ import annotations

import json
import re
import time
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Any

import numpy as np

from app.domain.acquisition import AcquisitionPlan
from app.domain.metrology.scan import HeightMap
from app.domain.spec import SpecIndex, parse_specification
from app.sim.asbuilt import FaceAsBuilt
from app.sim.profiler import Placement, ProfilerModel, simulate_scan
from app.sim.specimen import face_as_built, parse_specimen
from app.sim.world import PartState, SimWorld, draw, random_placement

LOOK_SECONDS, MATCH_SECONDS, REORIENT_SECONDS, SORT_SECONDS = 2.0, 0.8, 12.0, 8.0
# One decision of the vlm_direct controller: a prompt carrying S, its notes and up to three
# LOOK images, answered with a structured action (the region matcher's prompt is one image).
CHOOSE_SECONDS = 6.0


# The cell's profiler: the LJ-X8200 model with a measurement arm whose sweep speed varies by 1 %
# rms (the commanded-speed grid is then wrong by tens of µm; the pose log corrects it).
DEFAULT_PROFILER = ProfilerModel(sweep_jitter=0.01)


_ORDINAL = re.compile(r"\.(c\d+)$")


def draw_key(command_id: str) -> str:
    """The part of a command id a draw is keyed on: its ordinal in the episode (`c0007`).

    The episode prefix is left out so that one part seed and one command sequence always draw
    alike; an id of another form is used whole.
    """
    m = _ORDINAL.search(command_id)
    return m.group(1) if m else command_id


@lru_cache(maxsize=32)
def _sweep(face: FaceAsBuilt, placement: Placement, plan: AcquisitionPlan,
           model: ProfilerModel, seed: int, key: str, direction: int,
           shrink: float) -> HeightMap:
    """One simulated sweep, a pure function of its arguments (memoized: the PASS-spec and
    FAIL-spec episodes of a benchmark unit sweep the same face with the same draw)."""
    hm = simulate_scan(face, placement, plan, model, draw(seed, "scan", key, direction),
                       patch_shrink_mm=shrink, direction=direction)
    for name in ("height", "code", "row_time_s", "pose_time_s", "pose_v_mm", "v_axis_mm"):
        array = getattr(hm, name, None)
        if array is not None:
            array.flags.writeable = False       # shared between callers: read-only
    return hm


def pace(time_scale: float, seconds: float) -> None:
    """Let a modelled action take `time_scale` of its duration in wall time (0: instant)."""
    if time_scale > 0:
        time.sleep(seconds * time_scale)


def _similarity(true_sig: dict[str, Any], sig: dict[str, Any]) -> float:
    """How alike two appearance signatures look to the simulated VLM."""
    if true_sig == sig:
        return 0.93
    if true_sig.get("features") == sig.get("features"):
        return 0.45
    if set(true_sig.get("features", {})) == set(sig.get("features", {})):
        return 0.25
    return 0.08


# A miscounted region (same feature types, a count off by one) scores this far below a true match;
# a side view that also shows the top face (one spec face for two physical faces) scores its own
# region this far below the top's.
MISCOUNT_GAP, DUPLICATE_GAP = 0.02, 0.10


def _miscounted(read: dict[str, Any], sig: dict[str, Any]) -> bool:
    """Whether `sig` has the feature types of `read` with one count off by exactly one."""
    a, b = read.get("features", {}), sig.get("features", {})
    if not a or set(a) != set(b):
        return False
    diffs = sorted(abs(a[k] - b[k]) for k in a)
    return diffs[-1] == 1 and sum(diffs) == 1


def _without_counterbores(sig: dict[str, Any]) -> dict[str, Any]:
    """A signature as read by a VLM that sees each counterbore as a plain hole."""
    features = dict(sig.get("features", {}))
    n = features.pop("counterbore", 0)
    if n:
        features["hole"] = features.get("hole", 0) + n
    return {**sig, "features": features}


@dataclass(frozen=True)
class Observation:
    """What one simulated LOOK returns: the image bytes and where its draws came from."""

    image: bytes
    provenance: dict[str, Any]


class SimCell:
    """The simulated inspection cell over a shared SimWorld."""

    def __init__(self, world: SimWorld, profiler: ProfilerModel | None = None) -> None:
        self.world = world
        self.profiler = profiler or DEFAULT_PROFILER
        self._index: dict[str, SpecIndex] = {}

    def index(self, part: PartState) -> SpecIndex:
        """The specification index of a part (cached per serial)."""
        ix = self._index.get(part.serial)
        if ix is None:
            ix = SpecIndex(parse_specification(part.specification))
            self._index[part.serial] = ix
        return ix

    def _provenance(self, part: PartState, command_id: str) -> dict[str, Any]:
        return {"sim_seed": part.seed, "draw": command_id, "specimen": part.specimen["id"]}

    def look(self, serial: str, view: str, slots: list[str], rnd: int,
             command_id: str) -> Observation:
        """Wrist-camera image of the given slots (a JSON rendering of what is visible)."""
        part = self.world.get(serial)
        ix = self.index(part)
        visible = []
        if part.location == "stage":
            assignment = ix.configurations[part.configuration].assignment
            for slot in slots:
                region = assignment[slot]
                visible.append({"slot": slot, "region": region,
                                "signature": ix.regions[region].signature.model_dump()})
        blurred = rnd <= part.faults.ambiguous_look_rounds and "up" not in slots
        image = {"camera": "sim-wrist", "view": view, "part_present": part.location == "stage",
                 "quality": "blurred" if blurred else "sharp", "visible": visible}
        data = json.dumps(image, sort_keys=True).encode()
        return Observation(data, self._provenance(part, command_id))

    def match(self, serial: str, image: bytes, regions: list[dict[str, Any]],
              command_id: str, views_in_prompt: int = 1) -> dict[str, Any]:
        """Per-region scores m_i(f) (eq. 12) from the simulated VLM, with its noise model.

        `views_in_prompt` > 1 models a prompt that carries this image together with others
        (direct whole-assignment judgment): every confusion mode's rate is multiplied by the
        multi-view penalty once more per extra image, as it is per extra visible slot.
        """
        part = self.world.update(serial, lambda p: p.model_copy(update={"matches": p.matches + 1}))
        f = part.faults
        if part.matches <= f.invalid_match_outputs:
            return {"face_Z9": 0.9, "not-a-region": 0.8}
        seen = json.loads(image)
        rng = draw(part.seed, "vlm", draw_key(command_id))
        # The noise and the swap come first in the stream, so with the confusion modes below
        # off (their rates 0 draw nothing) every score is what it was before they existed.
        noise = [rng.normal(0.0, f.vlm_noise) for _ in regions]
        visible = seen["visible"]
        extra = 1.0 + f.vlm_multiview_penalty * (max(0, len(visible) - 1)
                                                 + max(0, views_in_prompt - 1))
        ids = sorted({reg["id"] for reg in regions})
        swap = None
        if visible and rng.random() < min(1.0, f.vlm_confusion_rate * extra):
            swap = rng.choice(len(ids), size=2, replace=False)
        reads = [(v["signature"], 0.0) for v in visible]
        if visible and f.vlm_duplicate_face_rate > 0:
            ix = self.index(part)
            anchor = ix.spec.presentation.gate.anchor_slot
            if (anchor not in {v["slot"] for v in visible}
                    and rng.random() < min(1.0, f.vlm_duplicate_face_rate * extra)):
                top = ix.configurations[part.configuration].assignment[anchor]
                reads = [(ix.regions[top].signature.model_dump(), 0.0),
                         *((r, DUPLICATE_GAP) for r, _ in reads)]
        if f.vlm_missed_counterbore_rate > 0:
            reads = [(_without_counterbores(r), d) if "counterbore" in r.get("features", {})
                     and rng.random() < min(1.0, f.vlm_missed_counterbore_rate * extra)
                     else (r, d) for r, d in reads]
        miscount = (visible and f.vlm_miscount_rate > 0
                    and rng.random() < min(1.0, f.vlm_miscount_rate * extra))
        scores: dict[str, Any] = {}
        for reg, e in zip(regions, noise, strict=True):
            if not visible:
                base = 0.05
            elif seen["quality"] == "blurred":
                base = 0.5
            else:
                sig = reg["signature"]
                base = max(_similarity(r, sig) - d for r, d in reads)
                if miscount and any(_miscounted(r, sig) for r, _ in reads):
                    base = max(base, _similarity(sig, sig) - MISCOUNT_GAP)
            scores[reg["id"]] = float(np.clip(base + e, 0.0, 1.0))
        if swap is not None:
            a, b = ids[int(swap[0])], ids[int(swap[1])]
            scores[a], scores[b] = scores[b], scores[a]
        return scores

    def reorient(self, serial: str, skill: str, command_id: str) -> tuple[str, dict[str, Any]]:
        """Run the VLA skill; returns what the policy reports and the (hidden) outcome."""
        def act(p: PartState) -> PartState:
            if command_id in p.applied:
                return p
            ix = self.index(p)
            f = p.faults
            rng = draw(p.seed, "vla", draw_key(command_id))
            if p.reorients < len(f.reorient_outcomes):
                outcome = f.reorient_outcomes[p.reorients]
            else:
                u = rng.random()
                outcome = ("drop" if u < f.vla_drop_rate else
                           "noop" if u < f.vla_drop_rate + f.vla_noop_rate else
                           "wrong_flip" if u < f.vla_drop_rate + f.vla_noop_rate
                           + f.vla_wrong_flip_rate else "success")
            config, location = p.configuration, p.location
            if outcome == "success":
                config = ix.apply_skill(config, skill) or config
            elif outcome == "wrong_flip":
                others = [s for s in ix.skills if s != skill and ix.apply_skill(config, s)]
                if others:
                    config = ix.apply_skill(config, others[int(rng.integers(len(others)))]) \
                        or config
            elif outcome == "drop":
                location = "floor"
            placement = random_placement(p.seed, f, "reorient", draw_key(command_id))
            return p.model_copy(update={
                "configuration": config, "location": location, "placement": placement,
                "reorients": p.reorients + 1, "applied": {**p.applied, command_id: outcome}})

        part = self.world.update(serial, act)
        outcome = part.applied[command_id]
        reported = "failed" if outcome == "drop" else "succeeded"
        return reported, {**self._provenance(part, command_id), "sim_outcome": outcome}

    def sort(self, serial: str, bin_name: str, command_id: str) -> dict[str, Any]:
        """Pick the part and place it in a bin (verifying first where it already is)."""
        def act(p: PartState) -> PartState:
            if p.location == bin_name:
                return p
            return p.model_copy(update={"location": bin_name,
                                        "applied": {**p.applied, command_id: "sorted"}})

        part = self.world.update(serial, act)
        return self._provenance(part, command_id)

    def scan(self, serial: str, plan: AcquisitionPlan, command_id: str, direction: int = 1
             ) -> tuple[HeightMap, dict[str, Any], float]:
        """Sweep the profiler over the face in the scan slot; returns map, provenance, seconds."""
        part = self.world.update(serial, lambda p: p.model_copy(update={"scans": p.scans + 1}))
        ix = self.index(part)
        specimen = parse_specimen(part.specimen, ix)
        up = ix.spec.presentation.scan_slots[0]
        region = ix.configurations[part.configuration].assignment[up]
        face = face_as_built(ix, specimen, region)
        f = part.faults
        shrink = f.patch_shrink_mm if part.scans <= f.patch_shrink_scans else 0.0
        model = replace(self.profiler, missing_rate=f.missing_rate)
        placement = Placement(**part.placement)
        hm = _sweep(face, placement, plan, model, part.seed, draw_key(command_id), direction,
                    shrink)
        length = plan.patch_v_mm[1] - plan.patch_v_mm[0] + 2 * plan.lead_mm
        seconds = 3.0 + length / plan.v_s_mm_s
        prov = {**self._provenance(part, command_id), "sim_physical_region": region,
                "sim_placement": part.placement, "sim_patch_shrink_mm": shrink}
        return hm, prov, seconds
