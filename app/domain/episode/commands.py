"""Commands: imperatives the episode sends to worker roles through the outbox."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

ROLE_OF: dict[str, str] = {
    "GroundInstruction": "model",
    "MatchRegions": "model",
    "ChooseAction": "model",
    "Look": "robot",
    "Reorient": "robot",
    "Sort": "robot",
    "Scan": "profiler",
}


@dataclass(frozen=True)
class Command:
    """A command for one worker role; `payload` is JSON-safe and carries everything it needs."""

    command_id: str
    type: str
    payload: dict[str, Any]

    @property
    def role(self) -> str:
        """The worker role that executes this command."""
        return ROLE_OF[self.type]
