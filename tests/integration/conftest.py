"""Fixtures for the ledger integration tests: raw database access for tampering."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from sqlalchemy import Engine, create_engine


@pytest.fixture
def raw_db(ledger_url: str) -> Iterator[Engine]:
    """A plain engine on the ledger's database, bypassing the Ledger (to tamper with rows)."""
    engine = create_engine(ledger_url)
    yield engine
    engine.dispose()
