"""The blob store contract, run against FileBlobStore and MemoryBlobStore."""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from pathlib import Path

import pytest

from app.ledger import BlobCorrupted, BlobNotFound, BlobStore, FileBlobStore, MemoryBlobStore


def corrupt_file(store: BlobStore, sha: str) -> None:
    assert isinstance(store, FileBlobStore)
    (store.root / sha[:2] / sha[2:4] / sha).write_bytes(b"tampered")


def corrupt_memory(store: BlobStore, sha: str) -> None:
    assert isinstance(store, MemoryBlobStore)
    store.data[sha] = b"tampered"


Corrupt = Callable[[BlobStore, str], None]


@pytest.fixture(params=["file", "memory"])
def adapter(request: pytest.FixtureRequest, tmp_path: Path) -> tuple[BlobStore, Corrupt]:
    if request.param == "file":
        return FileBlobStore(tmp_path / "blobs"), corrupt_file
    return MemoryBlobStore(), corrupt_memory


@pytest.fixture
def blobs(adapter: tuple[BlobStore, Corrupt]) -> BlobStore:
    return adapter[0]


def test_a_blob_is_named_by_its_sha256_and_reads_back(blobs: BlobStore) -> None:
    data = bytes(range(256)) * 40

    sha = blobs.put(data)

    assert sha == hashlib.sha256(data).hexdigest()
    assert blobs.exists(sha)
    assert blobs.get(sha) == data
    assert blobs.get(sha.upper()) == data


def test_putting_the_same_bytes_twice_stores_one_blob(blobs: BlobStore) -> None:
    first = blobs.put(b"height map")
    second = blobs.put(b"height map")
    other = blobs.put(b"")

    assert first == second
    assert sorted(blobs.iter_hashes()) == sorted({first, other})


def test_a_missing_blob_raises_blob_not_found(blobs: BlobStore) -> None:
    absent = hashlib.sha256(b"never stored").hexdigest()

    assert not blobs.exists(absent)
    with pytest.raises(BlobNotFound) as caught:
        blobs.get(absent)
    assert caught.value.sha256 == absent


def test_an_altered_blob_raises_blob_corrupted_naming_it(
    adapter: tuple[BlobStore, Corrupt],
) -> None:
    blobs, corrupt = adapter
    sha = blobs.put(b"original scan")

    corrupt(blobs, sha)

    assert blobs.exists(sha)
    with pytest.raises(BlobCorrupted) as caught:
        blobs.get(sha)
    assert caught.value.sha256 == sha
    assert caught.value.actual == hashlib.sha256(b"tampered").hexdigest()


def test_putting_the_original_again_repairs_an_altered_blob(
    adapter: tuple[BlobStore, Corrupt],
) -> None:
    blobs, corrupt = adapter
    sha = blobs.put(b"original scan")
    corrupt(blobs, sha)

    blobs.put(b"original scan")

    assert blobs.get(sha) == b"original scan"


@pytest.mark.parametrize("name", ["../../etc/passwd", "abc", "g" * 64, ""])
def test_names_that_are_not_sha256_digests_are_rejected(blobs: BlobStore, name: str) -> None:
    with pytest.raises(ValueError):
        blobs.get(name)
    with pytest.raises(ValueError):
        blobs.exists(name)


def test_file_blobs_are_laid_out_by_hash_prefix_without_leftover_temporaries(
    tmp_path: Path,
) -> None:
    store = FileBlobStore(tmp_path)

    sha = store.put(b"profile")

    assert (tmp_path / sha[:2] / sha[2:4] / sha).read_bytes() == b"profile"
    assert [p.name for p in tmp_path.rglob("*") if p.is_file()] == [sha]


def test_file_store_ignores_temporaries_and_misplaced_files(tmp_path: Path) -> None:
    store = FileBlobStore(tmp_path)
    sha = store.put(b"profile")
    (tmp_path / sha[:2] / sha[2:4] / ".tmp-123").write_bytes(b"half written")
    stray = hashlib.sha256(b"x").hexdigest()
    (tmp_path / sha[:2] / sha[2:4] / stray).write_bytes(b"x")

    assert list(store.iter_hashes()) == [sha]


def test_an_empty_file_store_lists_nothing(tmp_path: Path) -> None:
    assert list(FileBlobStore(tmp_path / "not-yet").iter_hashes()) == []
