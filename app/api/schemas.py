"""Request and response schemas of the HTTP API (never the ledger's tables)."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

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
