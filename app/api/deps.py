"""Dependencies shared by the routers, as named Annotated aliases."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Request

from app.bootstrap import Container


def get_container(request: Request) -> Container:
    """The process's composition root, attached to the app at creation."""
    container: Container = request.app.state.container
    return container


ContainerDep = Annotated[Container, Depends(get_container)]
