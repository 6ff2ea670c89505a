"""Request and response schemas of the HTTP API (never the ledger's tables)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import AnyHttpUrl, BaseModel, ConfigDict, Field, UrlConstraints, field_validator

from app.domain.episode.events import Budgets, Method


class WorkOrderCreate(BaseModel):
    """A work order as the MES posts it."""

    model_config = ConfigDict(extra="forbid")
    order_id: str = Field(min_length=1, max_length=128, pattern=r"^[A-Za-z0-9][A-Za-z0-9_.:\-/]*$")
    specification: str = Field(pattern=r"^[0-9a-f]{64}$",
                               description="revision hash returned by POST /v1/specifications")
    instruction: str = Field(min_length=1, max_length=2000)
    part_serial: str = Field(min_length=1, max_length=128, pattern=r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")
    cell: str = Field(default="sim", min_length=1, max_length=64)
    budgets: Budgets = Budgets()
    method: Method = Field(default="frame", description=(
        "frame (production), or one of the benchmark baselines: exhaustive (acquire every "
        "registered requirement, report the requested ones), vlm_direct (one VLM drives the "
        "cell with none of FRAME's gates)"))
    callback_url: Annotated[AnyHttpUrl, UrlConstraints(max_length=2000)] | None = Field(
        default=None, description=(
            "http(s) URL the outcome is POSTed to when the episode closes, retried with backoff "
            "until a 2xx; each delivery carries an Idempotency-Key header"))

    @field_validator("instruction", "cell")
    @classmethod
    def _printable(cls, text: str) -> str:
        # stored for good and shown in reports: no control characters or lone surrogates
        bad = next((c for c in text if (ord(c) < 32 and c not in "\n\t")
                    or 0x7F <= ord(c) < 0xA0 or 0xD800 <= ord(c) <= 0xDFFF), None)
        if bad is not None:
            raise ValueError(f"contains the control character U+{ord(bad):04X}")
        return text

    @field_validator("callback_url")
    @classmethod
    def _no_credentials(cls, url: AnyHttpUrl | None) -> AnyHttpUrl | None:
        # The URL is stored in the ledger for good, where a password could never be erased.
        if url is not None and (url.username or url.password):
            raise ValueError("must not carry credentials (user:password@)")
        return url


class WorkOrderPublic(BaseModel):
    """The episode a work order started."""

    episode_id: str
    order_id: str
    created: bool
    episode_url: str


class SpecificationPublic(BaseModel):
    """A stored specification."""

    id: str
    revision: str
    title: str
    family: str
    created: bool | None = None
    document: dict[str, Any] | None = None


class EpisodePublic(BaseModel):
    """An episode's state, as a quality engineer or the MES polls it."""

    episode_id: str
    order_id: str | None
    specification: str | None
    phase: str
    closed: bool
    outcome: str | None
    unresolved_reason: str | None
    configuration: str | None
    scope: list[str]
    uncovered: list[str]
    admitted: int
    rejected_attempts: int
    sorted_to: str | None
    events: int


class EventPublic(BaseModel):
    """One ledger event of an episode."""

    position: int
    version: int
    type: str
    schema_version: int
    recorded_at: str
    payload: dict[str, Any]
    hash: str

AttemptResult = Literal["failed", "delivered", "abandoned"]
CallbackState = Literal["none", "awaiting-close", "pending", "delivered", "abandoned"]


class CallbackAttemptPublic(BaseModel):
    """One recorded delivery attempt of a callback (or its abandonment)."""

    attempt: int
    result: AttemptResult
    recorded_at: str
    attempted_at: str | None
    status_code: int | None
    error: str | None
    next_attempt_in_s: float | None
    reason: str | None
    position: int


class CallbacksPublic(BaseModel):
    """An episode's callback: where it goes, its state and every attempt so far."""

    episode_id: str
    order_id: str | None
    url: str | None
    delivery_id: str | None
    state: CallbackState
    attempts: list[CallbackAttemptPublic]


class WorkOrderDetailPublic(BaseModel):
    """A work order looked up by the MES's own order id, with its episode and callback."""

    order_id: str
    episode_id: str
    episode_url: str
    report_url: str
    specification: str
    specification_id: str
    part_serial: str
    cell: str
    method: str
    accepted_at: str
    phase: str
    closed: bool
    outcome: str | None
    sorted_to: str | None
    callback_url: str | None
    callback_state: CallbackState
    callbacks: list[CallbackAttemptPublic]
