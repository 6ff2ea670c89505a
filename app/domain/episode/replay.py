"""Replay: re-run every deterministic decision of a recorded episode and report divergences."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from app.domain.episode import events as ev
from app.domain.episode.decide import Decision, EpisodeContext, decide
from app.domain.episode.state import EpisodeState, evolve
from app.domain.grounding import embedded
from app.domain.grounding.lexicon import Lexicon
from app.domain.metrology.scan import HeightMap

FLOAT_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Divergence:
    """A recorded decision that the current code does not reproduce from the same inputs."""

    version: int  # stream version of the input whose consequences differ
    input_type: str
    message: str


@dataclass(frozen=True)
class ReplayReport:
    """Result of replaying one episode."""

    events: int
    inputs: int
    decisions_checked: int
    divergences: tuple[Divergence, ...]
    state: EpisodeState


def same(a: Any, b: Any, path: str = "") -> str | None:
    """First difference between two JSON values (floats within FLOAT_TOLERANCE), or None."""
    if isinstance(a, float | int) and isinstance(b, float | int) and not isinstance(a, bool):
        if isinstance(b, bool) or not math.isclose(a, b, rel_tol=0, abs_tol=FLOAT_TOLERANCE):
            return f"{path}: {a!r} != {b!r}"
        return None
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{path}.{k}: present on one side only"
            diff = same(a[k], b[k], f"{path}.{k}")
            if diff:
                return diff
        return None
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        if len(a) != len(b):
            return f"{path}: length {len(a)} != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            diff = same(x, y, f"{path}[{i}]")
            if diff:
                return diff
        return None
    return None if a == b else f"{path}: {a!r} != {b!r}"


def replay(
    ctx: EpisodeContext, recorded: Sequence[ev.Event],
    load_scans: Callable[[ev.ScanAcquired], Sequence[HeightMap]],
    load_lexicon: Callable[[str], Lexicon] | None = None,
) -> ReplayReport:
    """Fold the recorded events; at every input, decide again and compare with what followed.

    With `load_lexicon` (a lexicon revision by its recorded label; LookupError when it is not
    available), every embedded grounding is read again with the revision it pinned."""
    state = EpisodeState()
    divergences: list[Divergence] = []
    inputs = checked = 0
    i = 0
    while i < len(recorded):
        e = recorded[i]
        if not e.is_input:
            divergences.append(
                Divergence(i + 1, e.type_name(), "decision event without a preceding input")
            )
            state = evolve(state, e)
            i += 1
            continue
        j = i + 1
        while j < len(recorded) and not recorded[j].is_input:
            j += 1
        followed = recorded[i + 1 : j]
        inputs += 1
        if isinstance(e, ev.InstructionGrounded) and state.order is not None and load_lexicon:
            _regrounded(i + 1, ctx, e, state.order.instruction, load_lexicon, divergences)
        scans = load_scans(e) if isinstance(e, ev.ScanAcquired) else ()
        decided: Decision = decide(ctx, state, e, scans)
        checked += len(followed)
        _compare(i + 1, e, decided.events, followed, divergences)
        state = evolve(state, e)
        for d in followed:
            state = evolve(state, d)
        i = j
    return ReplayReport(len(recorded), inputs, checked, tuple(divergences), state)


def _regrounded(version: int, ctx: EpisodeContext, e: ev.InstructionGrounded,
                instruction: str, load_lexicon: Callable[[str], Lexicon],
                out: list[Divergence]) -> None:
    """An embedded grounding is itself a deterministic decision: read the instruction again
    with the lexicon revision the event pinned and compare. (Older grounders' and remote
    grounders' outputs are inputs, as recorded.)"""
    if e.grounder != embedded.NAME or e.lexicon is None:
        return
    try:
        lexicon = load_lexicon(e.lexicon)
    except LookupError as exc:
        out.append(Divergence(version, e.type_name(), f"cannot re-ground: {exc}"))
        return
    g = embedded.Grounder(ctx.index, lexicon).ground(instruction)
    recorded = {"concepts": list(e.concepts), "requirements": list(e.requirements),
                "explanation": list(e.explanation), "abstained": e.abstained,
                "unexplained": list(e.unexplained)}
    again = {"concepts": list(g.concepts), "requirements": list(g.requirements),
             "explanation": [s.as_dict() for s in g.explanation], "abstained": g.abstained,
             "unexplained": list(g.unexplained)}
    diff = same(recorded, again, "grounding")
    if diff:
        out.append(Divergence(version, e.type_name(), f"re-grounded differently: {diff}"))


def _compare(
    version: int,
    e: ev.Event,
    decided: Sequence[ev.Event],
    followed: Sequence[ev.Event],
    out: list[Divergence],
) -> None:
    name = e.type_name()
    if len(decided) != len(followed):
        out.append(
            Divergence(
                version,
                name,
                f"{len(followed)} recorded decisions, "
                f"{len(decided)} re-derived: "
                f"{[d.type_name() for d in followed]} vs "
                f"{[d.type_name() for d in decided]}",
            )
        )
        return
    for k, (a, b) in enumerate(zip(followed, decided, strict=True)):
        if a.type_name() != b.type_name():
            out.append(
                Divergence(
                    version,
                    name,
                    f"decision {k + 1}: recorded {a.type_name()}, re-derived {b.type_name()}",
                )
            )
            return
        diff = same(ev.to_payload(a), ev.to_payload(b), a.type_name())
        if diff:
            out.append(Divergence(version, name, f"decision {k + 1}: {diff}"))
