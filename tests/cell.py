"""Helpers over the in-process cell for the episode tests."""

from __future__ import annotations

from typing import Any

from app.domain.episode import events as ev
from app.harness import INSTRUCTION, InProcessCell
from app.service import Episode

__all__ = ["INSTRUCTION", "InProcessCell", "actions", "of_type", "types"]


def types(ep: Episode) -> list[str]:
    """Event type names in stream order."""
    return [e.type_name() for e in ep.events]


def actions(ep: Episode) -> list[str]:
    """Dispatched action kinds (LOOK, SCAN, REACQUIRE, REORIENT, SORT, ...) in order."""
    return [e.request.get("action", e.action) for e in ep.events
            if isinstance(e, ev.ActionDispatched)]


def of_type(ep: Episode, cls: type[ev.Event]) -> list[Any]:
    """Events of one type."""
    return [e for e in ep.events if isinstance(e, cls)]
