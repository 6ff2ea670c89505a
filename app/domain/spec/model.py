"""The structured specification S of eq. 1 as frozen pydantic models.

S = (C, F, R_all, D, A, Psi) plus the part family's presentation model (stable configurations
X_c with their region assignments M_x, reorientation skills and the LOOK library). Structural
checks that cross-reference identifiers live in `validate.py`; this module only describes shapes.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, StringConstraints

Identifier = Annotated[str, StringConstraints(pattern=r"^[A-Za-z][A-Za-z0-9_.\-]{0,63}$")]
Slot = Annotated[str, StringConstraints(pattern=r"^[a-z][a-z0-9_]{0,31}$")]
PositiveMm = Annotated[float, Field(gt=0, lt=10_000)]

SPEC_SCHEMA = "frame-spec/1"


class _Frozen(BaseModel):
    # NaN and infinities (which JSON parsers accept) are no dimension, tolerance or weight
    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)


class Concept(_Frozen):
    """A task concept: a feature, group, functional role or region, with its declared expansion."""

    id: Identifier
    kind: Literal["feature", "group", "function", "region"]
    name: str = Field(min_length=1, max_length=200)
    aliases: tuple[str, ...] = ()
    requirements: tuple[Identifier, ...] = ()
    includes: tuple[Identifier, ...] = ()


class Signature(_Frozen):
    """Appearance signature of a region: what a camera can tell it by (type, count, layout)."""

    features: dict[str, int] = Field(default_factory=dict)
    layout: str = "none"


class Region(_Frozen):
    """A surface region f in F, with its extent in the region frame (u, v) in mm.

    A rectangle spans ``[0, size_u] x [0, size_v]``; a circle (a cylinder's end face) is the
    disc inscribed in that square (``size_u == size_v`` = its diameter), centred at
    ``(size_u / 2, size_v / 2)``.
    """

    id: Identifier
    description: str = Field(min_length=1, max_length=500)
    shape: Literal["rectangle", "circle"] = "rectangle"
    size_u_mm: PositiveMm
    size_v_mm: PositiveMm
    height_mm: PositiveMm
    signature: Signature = Signature()


FeatureType = Literal["hole", "counterbore", "groove", "step"]


class Feature(_Frozen):
    """A designed feature on a region; `center_*` are basic locations in the region frame.

    hole: diameter_mm, depth_mm (None = through). counterbore: outer_diameter_mm and
    seat_depth_mm of the seat, diameter_mm and depth_mm of the inner bore (depths from the host
    surface; depth None = through). groove: length_mm x width_mm footprint, major axis at
    angle_deg from +u, depth_mm. step: the region beyond `boundary_mm` along `axis` is a lower
    tread `height_mm` below the host.
    """

    id: Identifier
    type: FeatureType
    region: Identifier
    center_u_mm: float | None = None
    center_v_mm: float | None = None
    diameter_mm: PositiveMm | None = None
    depth_mm: PositiveMm | None = None
    outer_diameter_mm: PositiveMm | None = None
    seat_depth_mm: PositiveMm | None = None
    length_mm: PositiveMm | None = None
    width_mm: PositiveMm | None = None
    angle_deg: float = Field(default=0.0, ge=-180, le=180)
    axis: Literal["u", "v"] | None = None
    boundary_mm: PositiveMm | None = None
    height_mm: PositiveMm | None = None


class Datum(_Frozen):
    """A datum in D on a region: its primary plane and what fixes the in-plane frame.

    A rectangular region is framed plane | edge v_min | edge u_min (3-2-1). A circular region
    is framed plane | axis | feature: the axis of its circular boundary fixes the origin (the
    region-frame point at its centre), and a designed feature's axis (`feature`) fixes the
    clocking, the direction from the centre to that feature's nominal location.
    """

    id: Identifier
    primitive: Literal["plane", "edge", "axis", "feature"]
    region: Identifier
    edge: Literal["v_min", "u_min"] | None = None
    feature: Identifier | None = None


Characteristic = Literal[
    "diameter", "depth", "true_position", "flatness", "outer_diameter", "inner_diameter",
    "seat_depth", "inner_depth", "coaxiality", "groove_length", "groove_width", "groove_depth",
    "parallelism", "step_height", "defect_depth", "consistency", "spacing",
]
FEATURE_CHARACTERISTICS: dict[str, frozenset[str]] = {
    "hole": frozenset({"diameter", "depth", "true_position"}),
    "counterbore": frozenset({"outer_diameter", "inner_diameter", "seat_depth", "inner_depth",
                              "coaxiality", "true_position"}),
    "groove": frozenset({"groove_length", "groove_width", "groove_depth", "parallelism"}),
    "step": frozenset({"step_height"}),
}
REGION_CHARACTERISTICS = frozenset({"flatness", "defect_depth"})
RELATION_CHARACTERISTICS = frozenset({"consistency", "spacing"})
UPPER_LIMIT_CHARACTERISTICS = frozenset({"true_position", "flatness", "coaxiality", "parallelism",
                                         "defect_depth", "consistency"})


class Requirement(_Frozen):
    """A leaf requirement r in R_all: bilateral (eq. 20) or upper limit (eq. 21).

    A relation (consistency, spacing) names the two requirements it relates instead of a
    region: it is evaluated from their admitted records, and its regions are theirs.
    """

    id: Identifier
    characteristic: Characteristic
    region: Identifier | None = None
    feature: Identifier | None = None
    relates: tuple[Identifier, ...] = ()
    nominal_mm: float | None = None
    tolerance_mm: Annotated[float, Field(gt=0, lt=1000)] | None = None
    upper_limit_mm: Annotated[float, Field(gt=0, lt=1000)] | None = None
    datums: tuple[Identifier, ...] = ()
    description: str = ""


class AdmissibilityDefaults(_Frozen):
    """Admissibility parameters A that a specification may tighten (defaults are the service's)."""

    min_valid_density: float = Field(default=0.90, gt=0, le=1)
    max_plane_rms_mm: float = Field(default=0.05, gt=0)
    association_radius_mm: float = Field(default=1.0, gt=0)
    max_circle_rms_mm: float = Field(default=0.010, gt=0)
    min_arc_coverage: float = Field(default=0.85, gt=0, le=1)
    z_margin_mm: float = Field(default=0.5, ge=0)
    patch_margin_mm: float = Field(default=2.0, ge=0)


class VerdictRule(_Frozen):
    """Psi: PASS iff every requirement in scope conforms (the only rule the paper evaluates)."""

    type: Literal["all_conform"] = "all_conform"


class Configuration(_Frozen):
    """A support-stable configuration x in X_c: physical slot -> specification region (M_x)."""

    id: Identifier
    assignment: dict[Slot, Identifier]


class Skill(_Frozen):
    """A reorientation skill as a permutation of slots (the region at key moves to value)."""

    id: Identifier
    prompt: str = Field(min_length=1, max_length=300)
    moves: dict[Slot, Slot]


class LookView(_Frozen):
    """A pre-calibrated LOOK skill v_i: the slots it observes and its reliability weight w_i."""

    id: Identifier
    target_slots: tuple[Slot, ...] = Field(min_length=1)
    weight: float = Field(default=1.0, gt=0, le=10)


class CorrespondenceGate(_Frozen):
    """Thresholds of the correspondence gate (eq. 13) and the upper-region anchor check."""

    min_score: float = Field(default=0.70, ge=0, le=1)
    min_margin: float = Field(default=0.10, ge=0, le=1)
    anchor_slot: Slot = "up"
    anchor_strength: float = Field(default=0.85, ge=0, le=1)


class Presentation(_Frozen):
    """The part family's presentation model: slots, configurations, skills and LOOK library."""

    slots: tuple[Slot, ...] = Field(min_length=1)
    scan_slots: tuple[Slot, ...] = Field(min_length=1)
    configurations: tuple[Configuration, ...] = Field(min_length=1)
    equivalent: tuple[tuple[Identifier, ...], ...] = ()
    skills: tuple[Skill, ...] = ()
    looks: tuple[LookView, ...] = Field(min_length=1)
    gate: CorrespondenceGate = CorrespondenceGate()


class Specification(_Frozen):
    """A whole specification document, as uploaded by a quality engineer."""

    schema_: Literal["frame-spec/1"] = Field(alias="schema")
    id: Identifier
    title: str = Field(min_length=1, max_length=200)
    family: Literal["cube", "cylinder", "bracket", "stepped_block"]
    units: Literal["mm"] = "mm"
    concepts: tuple[Concept, ...] = Field(min_length=1)
    regions: tuple[Region, ...] = Field(min_length=1)
    features: tuple[Feature, ...] = ()
    datums: tuple[Datum, ...] = ()
    requirements: tuple[Requirement, ...] = Field(min_length=1)
    admissibility: AdmissibilityDefaults = AdmissibilityDefaults()
    verdict_rule: VerdictRule = VerdictRule()
    presentation: Presentation

    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True,
                              allow_inf_nan=False)
