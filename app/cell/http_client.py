"""The HTTP client a model-service adapter talks through: its own, or one lent to it."""

from __future__ import annotations

from types import TracebackType
from typing import Self

import httpx


class OwnedHttpClient:
    """Holds an httpx client: the one passed in (its owner closes it), else a new one on
    `transport` (None: the network), closed with this object."""

    def __init__(self, client: httpx.Client | None,
                 transport: httpx.BaseTransport | None) -> None:
        if client is not None and transport is not None:
            raise ValueError("pass either an httpx.Client or a transport, not both")
        self._owns_client = client is None
        self._client = client or httpx.Client(transport=transport)

    def close(self) -> None:
        """Close the HTTP client, unless it was passed in (then its owner closes it)."""
        if self._owns_client:
            self._client.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()
