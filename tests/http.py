"""The real API app served by uvicorn on a loopback port inside the test process."""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import httpx
import uvicorn

from app.access import LOCAL_OPERATOR, ROLES, AccessService
from app.api.app import create_app
from app.bootstrap import Container
from app.processes import free_port


@contextmanager
def serving(app: Any, headers: dict[str, str] | None = None) -> Iterator[httpx.Client]:
    """Serve an ASGI app with uvicorn in a thread; yields a client bound to it."""
    port = free_port()
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port,
                                           log_level="warning", lifespan="off"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("uvicorn did not start")
        time.sleep(0.02)
    try:
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=30,
                          headers=headers or {}) as client:
            yield client
    finally:
        server.should_exit = True
        thread.join(10)


@contextmanager
def serve_in_thread(container: Container, roles: tuple[str, ...] = ROLES
                    ) -> Iterator[httpx.Client]:
    """Serve the API over real HTTP; yields a client bound to it, carrying a key with `roles`
    (every role unless told otherwise)."""
    headers = {"authorization": f"Bearer {issue_key(container, roles)}"} if roles else {}
    with serving(create_app(container), headers) as client:
        yield client


def issue_key(container: Container, roles: tuple[str, ...] = ROLES, label: str = "test") -> str:
    """A fresh API key's token, issued straight into the container's ledger."""
    return AccessService(container.ledger).issue(roles, label, LOCAL_OPERATOR)[1]
