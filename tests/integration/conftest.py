"""Fixtures for the integration tests: raw database access for tampering (ledger tests), the
cube specification and a fake OpenAI-compatible chat server speaking for it (VLM adapters)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from sqlalchemy import Engine, create_engine

from app.domain.spec import Specification
from tests.factories import cube_spec
from tests.vlm_fake import FakeChatServer, fake_chat_server


@pytest.fixture
def raw_db(ledger_url: str) -> Iterator[Engine]:
    """A plain engine on the ledger's database, bypassing the Ledger (to tamper with rows)."""
    engine = create_engine(ledger_url)
    yield engine
    engine.dispose()


@pytest.fixture
def spec() -> Specification:
    """The cube-l1 specification."""
    return cube_spec()


@pytest.fixture
def fake(spec: Specification) -> Iterator[FakeChatServer]:
    """A fake chat server whose grounding schema must enumerate the cube's concepts."""
    with fake_chat_server(concept_ids=[c.id for c in spec.concepts]) as server:
        yield server
