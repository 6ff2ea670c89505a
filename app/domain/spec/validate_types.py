"""The error type of specification validation (shared by validate and checks)."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass


@dataclass(frozen=True)
class SpecError:
    """One problem in a specification document."""

    path: str
    message: str
    identifier: str | None = None


class SpecificationInvalid(ValueError):
    """The document is not a valid specification; `errors` lists every problem found."""

    def __init__(self, errors: Iterable[SpecError]) -> None:
        self.errors = tuple(errors)
        first = self.errors[0] if self.errors else SpecError("", "invalid")
        more = f" (and {len(self.errors) - 1} more)" if len(self.errors) > 1 else ""
        super().__init__(f"{first.path}: {first.message}{more}")
