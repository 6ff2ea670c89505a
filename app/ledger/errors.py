"""Errors raised by the ledger.

LedgerError
 +-- ConcurrencyConflict   the stream moved on since the caller read it
 +-- LeaseLost             the lease token no longer holds the command
 +-- UnknownCommand        no command with that id was ever enqueued
 +-- DuplicateCommand      a command id was enqueued again with other content
 +-- BlobError
      +-- BlobNotFound     no blob with that hash in the store
      +-- BlobCorrupted    the stored bytes no longer hash to their name
"""

from __future__ import annotations


class LedgerError(Exception):
    """Base class of every error the ledger raises on purpose."""


class ConcurrencyConflict(LedgerError):
    """The stream is not at the version the writer expected."""

    def __init__(self, stream_id: str, expected_version: int, actual_version: int) -> None:
        super().__init__(
            f"stream {stream_id!r} is at version {actual_version}, "
            f"the append expected version {expected_version}"
        )
        self.stream_id = stream_id
        self.expected_version = expected_version
        self.actual_version = actual_version


class LeaseLost(LedgerError):
    """The lease token no longer holds the command (reclaimed, failed or already done)."""

    def __init__(self, command_id: str, reason: str = "") -> None:
        detail = f": {reason}" if reason else ""
        super().__init__(f"lease on command {command_id!r} is lost{detail}")
        self.command_id = command_id


class UnknownCommand(LedgerError):
    """No command with this id exists."""

    def __init__(self, command_id: str) -> None:
        super().__init__(f"no command {command_id!r}")
        self.command_id = command_id


class DuplicateCommand(LedgerError):
    """A command id was enqueued again with a different stream, role, type or payload."""

    def __init__(self, command_id: str) -> None:
        super().__init__(f"command {command_id!r} already exists with different content")
        self.command_id = command_id


class BlobError(LedgerError):
    """Base class of blob store errors."""

    def __init__(self, sha256: str, message: str) -> None:
        super().__init__(message)
        self.sha256 = sha256


class BlobNotFound(BlobError):
    """No blob with this hash is stored."""

    def __init__(self, sha256: str) -> None:
        super().__init__(sha256, f"blob {sha256} not found")


class BlobCorrupted(BlobError):
    """The stored bytes of a blob no longer hash to its name."""

    def __init__(self, sha256: str, actual: str) -> None:
        super().__init__(sha256, f"blob {sha256} is altered: its content hashes to {actual}")
        self.actual = actual
