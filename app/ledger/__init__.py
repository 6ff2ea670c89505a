"""The ledger: hash-chained event store, leased command queue and content-addressed blobs."""

from app.ledger.blobs import BlobStore, FileBlobStore, MemoryBlobStore
from app.ledger.errors import (
    BlobCorrupted,
    BlobError,
    BlobNotFound,
    ConcurrencyConflict,
    DuplicateCommand,
    LeaseLost,
    LedgerError,
    UnknownCommand,
)
from app.ledger.lease import LeaseKeeper
from app.ledger.records import (
    AppendResult,
    ClaimedCommand,
    NewCommand,
    NewEvent,
    Problem,
    RecordedEvent,
    VerificationReport,
)
from app.ledger.store import Ledger

__all__ = [
    "AppendResult",
    "BlobCorrupted",
    "BlobError",
    "BlobNotFound",
    "BlobStore",
    "ClaimedCommand",
    "ConcurrencyConflict",
    "DuplicateCommand",
    "FileBlobStore",
    "LeaseKeeper",
    "LeaseLost",
    "Ledger",
    "LedgerError",
    "MemoryBlobStore",
    "NewCommand",
    "NewEvent",
    "Problem",
    "RecordedEvent",
    "UnknownCommand",
    "VerificationReport",
]
