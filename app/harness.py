"""A whole cell inside one process: the real workers' code, run one command at a time.

The workers are the production `Worker` objects with the simulated backends; only the process
boundary is missing. Tests and benchmarks use it to drive episodes deterministically.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from app.bootstrap import Container, Settings, bootstrap
from app.domain.episode import events as ev
from app.service import Episode, episode_id_for
from app.sim.world import SimFaults, SimWorld, new_part
from app.workers.main import ROLES, build_worker

SPECS = Path(__file__).resolve().parent.parent / "specs"


def spec_document(name: str = "cube-l1") -> dict[str, Any]:
    """A shipped specification document."""
    return dict(yaml.safe_load((SPECS / f"{name}.yaml").read_text(encoding="utf-8")))


def specimen_document(kind: str = "conforming") -> dict[str, Any]:
    """A shipped cube-l1 specimen document."""
    path = SPECS / f"cube-l1.specimen-{kind}.yaml"
    return dict(yaml.safe_load(path.read_text(encoding="utf-8")))

INSTRUCTION = "Verify the bolt pattern is ready for assembly"


class InProcessCell:
    """Ledger + service + one worker per role, driven step by step."""

    def __init__(self, data_dir: Path, database_url: str | None = None) -> None:
        self.container: Container = bootstrap(Settings(data_dir=data_dir,
                                                       database_url=database_url))
        self.world = SimWorld(self.container.settings.world_path)
        self.workers = {r: build_worker(r, self.container, worker_id=f"test-{r}") for r in ROLES}

    def close(self) -> None:
        """Release the ledger."""
        self.container.close()

    def register(self, spec_name: str | dict[str, Any] = "cube-l1") -> str:
        """Store a shipped specification (by name) or a document; returns its revision."""
        doc = spec_name if isinstance(spec_name, dict) else spec_document(spec_name)
        stored, _ = self.container.catalog.register(doc)
        return stored.revision

    def start(self, order_id: str, *, spec: str | dict[str, Any] = "cube-l1",
              specimen: str | dict[str, Any] = "conforming",
              configuration: str = "A-up.E-left", seed: int = 11,
              faults: dict[str, Any] | None = None, instruction: str = INSTRUCTION,
              budgets: ev.Budgets | None = None, method: ev.Method = "frame") -> str:
        """Place a part and accept a work order for it; returns the episode id."""
        rev = self.register(spec)
        serial = f"P-{order_id}"
        built = specimen if isinstance(specimen, dict) else specimen_document(specimen)
        doc = spec if isinstance(spec, dict) else spec_document(spec)
        self.world.place(new_part(serial, doc, built,
                                  configuration, seed, SimFaults(**(faults or {}))))
        order = ev.WorkOrderAccepted(
            episode_id=episode_id_for(order_id), order_id=order_id, specification=rev,
            specification_id=str(doc["id"]), instruction=instruction, part_serial=serial,
            budgets=budgets or ev.Budgets(), method=method)
        episode_id, _ = self.container.service.accept(order)
        return episode_id

    def run(self, episode_id: str, max_steps: int = 400) -> Episode:
        """Let the workers execute commands until the episode closes."""
        for _ in range(max_steps):
            progressed = False
            for worker in self.workers.values():
                progressed |= worker.run_once()
            ep = self.container.service.read(episode_id)
            if ep.state.closed:
                return ep
            if not progressed:
                raise AssertionError(f"episode {episode_id} stalled in phase {ep.state.phase}")
        raise AssertionError(f"episode {episode_id} did not close in {max_steps} steps")

