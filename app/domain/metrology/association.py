"""Deterministic feature association by basic location only, paper eq. 17.

For a circular opening on a planar patch, ``d_r`` is the DRF (u, v) distance between a
candidate's fitted centre and the basic centre; candidates must have the required primitive type
and lie inside the neighbourhood ``N_r`` (a disc of radius ``association_radius_mm``). Counterbores
are circular openings at their outer contour. A groove's ``N_r`` is its basic footprint grown by
the association radius, so that pieces of a fragmented groove are all seen (``openings.py``). The
characteristic under test (diameter, depth, form, conformance) is never an input here, so an
out-of-tolerance feature cannot be swapped for a candidate that happens to be closer to nominal.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.domain.metrology import failures as F

CIRCULAR_OPENING = "circular_opening"
GROOVE = "groove"
PROTRUSION = "protrusion"


@dataclass(frozen=True)
class Candidate:
    """DRF descriptor ``xi_j`` of a geometrically valid candidate: type and centre (mm)."""

    ftype: str
    center_u_mm: float
    center_v_mm: float


@dataclass(frozen=True)
class Association:
    """Result of eq. 17: the selected candidate index (or None) and why not."""

    index: int | None
    distance_mm: float | None
    n_in_neighbourhood: int
    failures: tuple[str, ...]


def associate(
    basic_u_mm: float,
    basic_v_mm: float,
    ftype: str,
    candidates: Sequence[Candidate],
    radius_mm: float,
) -> Association:
    """Select the candidate nearest the basic centre within ``radius_mm`` (eq. 17).

    More than one candidate of the required type inside ``N_r`` is ``AMBIGUOUS_ASSOCIATION``:
    choosing between them would need information the specification does not give.
    """
    typed = [i for i, c in enumerate(candidates) if c.ftype == ftype]
    if not typed:
        return Association(None, None, 0, (F.NO_CANDIDATE,))
    centres = np.array([[candidates[i].center_u_mm, candidates[i].center_v_mm] for i in typed])
    distances = np.hypot(centres[:, 0] - basic_u_mm, centres[:, 1] - basic_v_mm)
    inside = np.flatnonzero(distances <= radius_mm)
    if len(inside) == 0:
        return Association(None, None, 0, (F.NO_CANDIDATE,))
    nearest = int(inside[np.argmin(distances[inside])])
    failures = (F.AMBIGUOUS_ASSOCIATION,) if len(inside) > 1 else ()
    return Association(typed[nearest], float(distances[nearest]), int(len(inside)), failures)
