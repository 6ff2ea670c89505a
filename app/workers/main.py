"""`frame worker --role ...`: build one role's worker from the composition root and run it."""

from __future__ import annotations

import logging
import os
import socket
from collections.abc import Mapping
from typing import Any

from app.bootstrap import Container
from app.cell.config import CellConfig
from app.cell.workers import cell_handlers
from app.observability import configure_logging
from app.sim.cell import SimCell
from app.sim.world import SimWorld
from app.workers.model import EmbeddedModels
from app.workers.notifier import CallbackPolicy, Notifier
from app.workers.profiler import SimProfiler
from app.workers.robot import SimRobot
from app.workers.runner import Handler, Worker
from app.workers.vlm import VlmModels

ROLES = ("robot", "profiler", "model", "notifier")


def handlers_for(role: str, container: Container, backend: str = "sim",
                 cell_config: CellConfig | None = None,
                 camera_devices: Mapping[str, Any] | None = None) -> dict[str, Handler]:
    """The handlers of a role on a backend: `sim` for every role, `openai` for the model role;
    with a cell configuration, on the backends it names per device (`camera_devices`: see
    `cell_handlers`)."""
    if cell_config is not None:
        if backend != "sim":
            raise ValueError(f"backend '{backend}' and a cell configuration both choose the "
                             "backends; give only the cell configuration")
        return cell_handlers(role, cell_config, container, camera_devices=camera_devices)
    if camera_devices:
        raise ValueError("camera_devices need a cell configuration that names the cameras")
    if role == "model" and backend == "openai":
        return VlmModels.from_settings(container.settings, container.blobs,
                                       container.catalog).handlers()
    if role == "notifier":
        raise ValueError("role 'notifier' has no command handlers: build_worker runs a Notifier")
    if backend != "sim":
        choices = "'sim' or 'openai'" if role == "model" else "'sim'"
        raise ValueError(f"backend '{backend}' is not available for role '{role}'; use {choices}")
    cell = SimCell(SimWorld(container.settings.world_path))
    scale = container.settings.sim_time_scale
    if role == "robot":
        return SimRobot(cell, container.blobs, scale).handlers()
    if role == "profiler":
        return SimProfiler(cell, container.blobs, scale).handlers()
    if role == "model":
        return EmbeddedModels(cell, container.blobs, container.catalog).handlers()
    raise ValueError(f"unknown role '{role}'; expected one of {', '.join(ROLES)}")


def build_worker(role: str, container: Container, backend: str = "sim",
                 worker_id: str | None = None, cell_config: CellConfig | None = None,
                 camera_devices: Mapping[str, Any] | None = None) -> Worker | Notifier:
    """A ready-to-run worker for one role (the notifier delivers MES callbacks over HTTP)."""
    wid = worker_id or f"{role}@{socket.gethostname()}:{os.getpid()}"
    settings = container.settings
    if role == "notifier":
        if backend != "sim":
            raise ValueError(f"backend '{backend}' is not available for role 'notifier'; "
                             "it has none to choose")
        return Notifier(wid, container.ledger, container.service,
                        CallbackPolicy.from_settings(settings),
                        lease_seconds=settings.lease_seconds,
                        poll_seconds=settings.poll_seconds,
                        concurrency=settings.callback_concurrency,
                        heartbeat_seconds=settings.heartbeat_seconds)
    return Worker(role, wid, container.ledger, container.service,
                  handlers_for(role, container, backend, cell_config, camera_devices),
                  lease_seconds=container.settings.lease_seconds,
                  poll_seconds=container.settings.poll_seconds,
                  heartbeat_seconds=container.settings.heartbeat_seconds)


def run_worker(role: str, container: Container, backend: str = "sim",
               cell_config: CellConfig | None = None,
               camera_devices: Mapping[str, Any] | None = None) -> None:
    """Run a worker in this process until SIGTERM/SIGINT."""
    configure_logging(container.settings.log_format, container.settings.log_level)
    worker = build_worker(role, container, backend, cell_config=cell_config,
                          camera_devices=camera_devices)
    worker.install_signal_handlers()
    try:
        worker.run()
    finally:
        if isinstance(worker, Notifier):
            worker.close()
        else:   # a real cell's handlers hold device sessions: release them before exiting
            owners = {id(o): o for h in worker.handlers.values()
                      if (o := getattr(h, "__self__", None)) is not None}
            for owner in owners.values():
                close = getattr(owner, "close", None)
                if callable(close):
                    try:
                        close()
                    except Exception:
                        logging.getLogger(__name__).warning(
                            "%s: closing %s failed", role, type(owner).__name__, exc_info=True)
        container.close()
