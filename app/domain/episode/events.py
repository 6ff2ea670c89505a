"""Episode events: past-tense facts, typed and schema-versioned, stored as JSON by type name.

Inputs enter from outside the domain (the MES, devices, models); every other event is a decision
that `decide` derives from them, so replaying the inputs must reproduce the decisions exactly.
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field


class Event(BaseModel):
    """Base of all episode events."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    schema_version: ClassVar[int] = 1
    is_input: ClassVar[bool] = False

    @classmethod
    def type_name(cls) -> str:
        """The stable type name stored in the ledger."""
        return cls.__name__


class Budgets(BaseModel):
    """Execution and recovery budgets B of eq. 9, fixed when the work order is accepted."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    look_rounds: int = Field(default=8, ge=1, le=20)
    reorients: int = Field(default=6, ge=0, le=20)
    reacquires_per_region: int = Field(default=2, ge=0, le=10)
    grounding_attempts: int = Field(default=2, ge=1, le=10)
    model_retries: int = Field(default=2, ge=0, le=10)
    sort_attempts: int = Field(default=2, ge=1, le=10)


# ---- inputs ---------------------------------------------------------------------------------


class _Input(Event):
    is_input: ClassVar[bool] = True


# How an episode is run: FRAME, or one of the paper's two autonomous baselines, which use the same
# cell, workers, operators and budgets (the benchmark compares them on identical work orders).
Method = Literal["frame", "exhaustive", "vlm_direct"]


class WorkOrderAccepted(_Input):
    episode_id: str
    order_id: str
    specification: str  # revision hash of S
    specification_id: str
    instruction: str
    part_serial: str
    cell: str = "sim"
    budgets: Budgets = Budgets()
    method: Method = "frame"
    accepted_by: str | None = None   # the API key id that posted the order (audit only)
    callback_url: str | None = None  # where the MES wants the outcome POSTed when it closes


class _Outcome(_Input):
    command_id: str
    backend: str = "sim"
    duration_s: float = 0.0
    provenance: dict[str, Any] = Field(default_factory=dict)


class InstructionGrounded(_Outcome):
    """A grounder's reading of the instruction: concepts and requirements of S, unvalidated.

    The embedded grounder (embedded-v2) also records how it read every span (`explanation`:
    span, character offsets, what it was read as, what it selects), the lexicon revision it
    read with (`lexicon`, r<N>:<hash>, so replay re-reads with exactly that revision), and,
    when it offers no scope, why (`abstained`) and the words it could not account for.
    Events of older grounders carry only concepts and matched.
    """

    grounder: str
    concepts: list[Any]  # unvalidated model output; checked against S by decide
    matched: dict[str, str] = Field(default_factory=dict)
    requirements: list[Any] = Field(default_factory=list)  # leaf requirements selected directly
    explanation: list[dict[str, Any]] = Field(default_factory=list)
    lexicon: str | None = None
    abstained: str | None = None
    unexplained: list[str] = Field(default_factory=list)


class LookObserved(_Outcome):
    view: str
    round: int
    image_sha256: str


class RegionsMatched(_Outcome):
    view: str
    round: int
    scores: dict[str, Any]  # unvalidated model output
    model: str


class ScanAcquired(_Outcome):
    region: str
    scan_sha256: str
    shape: tuple[int, int]
    reverse_scan_sha256: str | None = None     # the reverse sweep of a two-direction plan

    @property
    def sweeps(self) -> tuple[str, ...]:
        """The blob names of the acquisition: the forward sweep, then the reverse one if any."""
        rev = self.reverse_scan_sha256
        return (self.scan_sha256,) + ((rev,) if rev else ())


class ReorientCompleted(_Outcome):
    skill: str
    reported: Literal["succeeded", "failed"]


class ReorientInterrupted(_Outcome):
    skill: str
    reason: str


class PartSorted(_Outcome):
    bin: str


class ActionChosen(_Outcome):
    """vlm_direct: the controlling VLM's next action and its running notes (its context).

    `action` is LOOK, REORIENT {skill}, SCAN {region, requirements} or FINISH {verdict, statuses,
    based_on, constituents}; `scope` is the requirement set it decided to report on.
    """

    model: str
    action: str
    args: dict[str, Any] = Field(default_factory=dict)
    scope: list[str] = Field(default_factory=list)
    believed_configuration: str | None = None
    notes: dict[str, Any] = Field(default_factory=dict)
    rationale: str = ""


class ActionFailed(_Outcome):
    action: str
    error: str


# ---- decisions ------------------------------------------------------------------------------


class ActionDispatched(Event):
    command_id: str
    action: str
    role: str
    request: dict[str, Any]  # g_next of eq. 9: action class, targets, constraints
    payload: dict[str, Any]


class GroundingRejected(Event):
    command_id: str
    unknown: list[str]
    reason: str


class ScopeGrounded(Event):
    """The validated grounding: concepts of S, and requirements a grounder selected directly."""

    concepts: list[str]
    grounder: str
    requirements: list[str] = Field(default_factory=list)


class ScopeExpanded(Event):
    requirements: list[str]
    via: dict[str, str]
    # The requested scope R-hat when the acquisition scope is wider (exhaustive inspection
    # acquires every registered requirement and reports these); empty: the same as requirements.
    report: list[str] = Field(default_factory=list)


class ModelOutputRejected(Event):
    command_id: str
    view: str
    unknown: list[str]
    reason: str


class CorrespondenceReleased(Event):
    round: int
    configuration: str
    score: float
    margin: float
    runner_up: str | None
    assignment: dict[str, str]
    observed_slots: list[str]
    top: list[tuple[str, float]]


class CorrespondenceAbstained(Event):
    round: int
    reason: str
    best: str | None
    score: float
    margin: float
    top: list[tuple[str, float]]


class ReorientVerified(Event):
    reorient_command_id: str
    configuration: str
    target_region: str


class ReorientUnverified(Event):
    reorient_command_id: str
    expected: str | None
    observed: str
    target_region: str
    reason: str


class EvidenceAdmitted(Event):
    requirement: str
    value_mm: float
    scan_command_id: str
    scan_sha256: str
    region: str
    slot: str
    configuration: str
    gate: dict[str, float]
    details: dict[str, float | None]


class EvidenceRejected(Event):
    requirement: str
    value_mm: float | None
    failures: list[str]
    scan_command_id: str
    scan_sha256: str
    region: str
    configuration: str
    details: dict[str, float | None]


class RelationEvaluated(Event):
    requirement: str
    value_mm: float | None
    constituents: list[str]
    failures: list[str]


class ScanDiagnosed(Event):
    scan_command_id: str
    region: str
    diagnosis: Literal["ADMITTED", "REACQUIRE", "CHANGE_ACCESS", "UNRESOLVED"]
    failures: list[str]
    fix: dict[str, Any] | None
    reason: str
    scan_level_failures: list[str] = Field(default_factory=list)
    plane: dict[str, float | None] = Field(default_factory=dict)
    drf: dict[str, float | None] = Field(default_factory=dict)


class ConformanceEvaluated(Event):
    statuses: list[dict[str, Any]]


class VerdictAuthorized(Event):
    verdict: Literal["PASS", "NO-PASS"]
    rule: str
    nonconforming: list[str]
    authorized_by: str = "deterministic-evaluator"


class ReadingsTaken(Event):
    """vlm_direct: what the geometric operators returned for a scan, none of it gated.

    `admissible` is what the deterministic admissibility checks would have said; the VLM is
    given the values and decides for itself.
    """

    scan_command_id: str
    region: str
    configuration: str | None
    readings: list[dict[str, Any]]


class DirectVerdictReleased(Event):
    """vlm_direct: the verdict, statuses and report the VLM released (no evaluator, no audit)."""

    verdict: Literal["PASS", "NO-PASS"]
    scope: list[str]
    statuses: dict[str, bool]
    based_on: dict[str, str | None]
    constituents: dict[str, list[str]] = Field(default_factory=dict)
    model: str = ""


class EpisodeUnresolved(Event):
    reason: str
    uncovered: list[str]


class EpisodeClosed(Event):
    outcome: Literal["PASS", "NO-PASS", "UNRESOLVED"]
    sorted_to: str | None


EVENT_TYPES: dict[str, type[Event]] = {
    cls.type_name(): cls
    for cls in (
        WorkOrderAccepted,
        InstructionGrounded,
        LookObserved,
        RegionsMatched,
        ScanAcquired,
        ReorientCompleted,
        ReorientInterrupted,
        PartSorted,
        ActionFailed,
        ActionChosen,
        ActionDispatched,
        GroundingRejected,
        ScopeGrounded,
        ScopeExpanded,
        ModelOutputRejected,
        CorrespondenceReleased,
        CorrespondenceAbstained,
        ReorientVerified,
        ReorientUnverified,
        EvidenceAdmitted,
        RelationEvaluated,
        EvidenceRejected,
        ScanDiagnosed,
        ConformanceEvaluated,
        VerdictAuthorized,
        ReadingsTaken,
        DirectVerdictReleased,
        EpisodeUnresolved,
        EpisodeClosed,
    )
}


class UnknownEventType(ValueError):
    """A stored event names a type (or schema version) this code does not know."""


def to_payload(event: Event) -> dict[str, Any]:
    """JSON-safe payload of an event."""
    return event.model_dump(mode="json")


def from_payload(type_name: str, schema_version: int, payload: dict[str, Any]) -> Event:
    """Rebuild a typed event from its stored form, upcasting older schema versions."""
    cls = EVENT_TYPES.get(type_name)
    if cls is None:
        raise UnknownEventType(f"unknown event type '{type_name}'")
    if schema_version > cls.schema_version:
        raise UnknownEventType(
            f"event '{type_name}' has schema version {schema_version}; "
            f"this code reads up to {cls.schema_version}"
        )
    return cls.model_validate(payload)
