"""Content-addressed blob stores (height maps, images): the name of a blob is its sha256."""

from __future__ import annotations

import hashlib
import os
import re
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Protocol

from app.ledger.errors import BlobCorrupted, BlobNotFound

_HEX64 = re.compile(r"[0-9a-f]{64}")


def sha256_hex(data: bytes) -> str:
    """The lowercase hex sha256 of `data`, which is the blob's name."""
    return hashlib.sha256(data).hexdigest()


def _checked_name(sha256: str) -> str:
    name = sha256.lower() if isinstance(sha256, str) else ""
    if not _HEX64.fullmatch(name):
        raise ValueError(f"{sha256!r} is not a sha256 hex digest")
    return name


class BlobStore(Protocol):
    """Port for raw data referenced from events by hash."""

    def put(self, data: bytes) -> str:
        """Store `data` and return its sha256 (idempotent)."""
        ...

    def get(self, sha256: str) -> bytes:
        """Return the bytes named `sha256`; raise BlobNotFound or BlobCorrupted."""
        ...

    def exists(self, sha256: str) -> bool:
        """True when a blob of that name is stored (without re-hashing it)."""
        ...

    def iter_hashes(self) -> Iterator[str]:
        """Yield the name of every stored blob."""
        ...


class FileBlobStore:
    """Blobs as files `root/ab/cd/<sha256>`, written atomically (temporary file + os.replace)."""

    def __init__(self, root: Path) -> None:
        self.root = Path(root)

    def _path(self, name: str) -> Path:
        return self.root / name[:2] / name[2:4] / name

    def put(self, data: bytes) -> str:
        """Store `data` and return its sha256; an altered copy already there is replaced."""
        name = sha256_hex(data)
        path = self._path(name)
        if path.is_file() and sha256_hex(path.read_bytes()) == name:
            return name
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-")
        try:
            with os.fdopen(fd, "wb") as handle:
                handle.write(data)
                handle.flush()
                os.fsync(handle.fileno())
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return name

    def get(self, sha256: str) -> bytes:
        """Return the blob after re-hashing it."""
        name = _checked_name(sha256)
        try:
            data = self._path(name).read_bytes()
        except FileNotFoundError:
            raise BlobNotFound(name) from None
        actual = sha256_hex(data)
        if actual != name:
            raise BlobCorrupted(name, actual)
        return data

    def exists(self, sha256: str) -> bool:
        """True when the blob's file is there."""
        return self._path(_checked_name(sha256)).is_file()

    def iter_hashes(self) -> Iterator[str]:
        """Yield every blob name, skipping temporary and misplaced files."""
        if not self.root.is_dir():
            return
        for path in sorted(self.root.glob("??/??/*")):
            name = path.name
            if _HEX64.fullmatch(name) and path == self._path(name) and path.is_file():
                yield name


class MemoryBlobStore:
    """The in-memory adapter with the same contract, for tests."""

    def __init__(self) -> None:
        self.data: dict[str, bytes] = {}

    def put(self, data: bytes) -> str:
        """Store `data` and return its sha256."""
        name = sha256_hex(data)
        self.data[name] = bytes(data)
        return name

    def get(self, sha256: str) -> bytes:
        """Return the blob after re-hashing it."""
        name = _checked_name(sha256)
        if name not in self.data:
            raise BlobNotFound(name)
        data = self.data[name]
        actual = sha256_hex(data)
        if actual != name:
            raise BlobCorrupted(name, actual)
        return data

    def exists(self, sha256: str) -> bool:
        """True when the blob is held."""
        return _checked_name(sha256) in self.data

    def iter_hashes(self) -> Iterator[str]:
        """Yield every blob name."""
        yield from sorted(self.data)
