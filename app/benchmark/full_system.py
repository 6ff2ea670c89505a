"""`frame bench full-system`: FRAME against exhaustive inspection and direct VLM control.

Every unit of a manifest is run by every method with its reference-PASS and reference-FAIL
specification through the production service and workers (`InProcessCell`: the worker code of
the three roles on one ledger, one command at a time) on the simulated cell, with the manifest's
fault profile and budgets. Each episode's ground truth (R*, the reference statuses and verdict
under the specification it ran with, the regions each requirement depends on and the region the
profiler really saw on every scan) is recorded in the ledger next to it, then the episode is
scored and the false-accept risk decomposed by `app.domain.risk`, the same code `GET /v1/risk`
runs. Units are processed in (object, placement) groups on a pool of processes, each with its own
SQLite ledger; a unit's height maps are discarded once it is scored (they are reproducible from
the manifest) so that the run's disk use stays bounded.

The results folder gets `records.jsonl` (one line per episode: unit, method, specification kind,
outcome, score, time, ground truth), `risk.json`, `full_system.png` and `report.md`.
"""

from __future__ import annotations

import gzip
import hashlib
import json
import multiprocessing as mp
import os
import shutil
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from app.benchmark.manifest import REPO, Manifest, Unit, load_manifest
from app.benchmark.timing import autonomous_seconds, manual_seconds
from app.domain.conformance import evaluate
from app.domain.risk import EpisodeFacts, GroundTruth, decompose, score
from app.domain.spec import SpecIndex, parse_specification
from app.harness import InProcessCell
from app.risk_service import record_ground_truth
from app.service import stream_of
from app.world import Workpiece, load_world, scope_levels

MAX_STEPS = 2000


@dataclass(frozen=True)
class Job:
    """One (object, placement) group of units for a worker process."""

    manifest: Path
    units: tuple[str, ...]
    workdir: Path


def ground_truth(w: Workpiece, unit: Unit, spec_doc: dict[str, Any],
                 events: list[tuple[str, dict[str, Any]]]) -> GroundTruth:
    """What the simulator knows about an episode: R*, y*, F(r) and the regions really scanned."""
    ix = SpecIndex(parse_specification(spec_doc))
    statuses = {r: evaluate(ix.requirements[r], w.reference[r]).conforming for r in unit.required}
    regions = {r: tuple(sorted(scope_levels(ix, (r,))[0])) for r in unit.required}
    scanned = {str(p["command_id"]): str(p["provenance"]["sim_physical_region"])
               for kind, p in events if kind == "ScanAcquired"
               and "sim_physical_region" in p.get("provenance", {})}
    return GroundTruth(required=tuple(unit.required), statuses=statuses,
                       verdict="PASS" if all(statuses.values()) else "NO-PASS",
                       regions=regions, scanned=scanned)


@lru_cache(maxsize=2)
def _loaded(path: Path) -> tuple[Manifest, dict[str, Workpiece]]:
    """The manifest and the world, read once per worker process."""
    world = load_world()
    return load_manifest(path, world), {w.name: w for w in world}


def _run_job(job: Job) -> list[dict[str, Any]]:
    """Run every unit of a group by every method with both specifications."""
    manifest, world = _loaded(job.manifest)
    units = {u.id: u for u in manifest.units}
    out: list[dict[str, Any]] = []
    job.workdir.mkdir(parents=True, exist_ok=True)
    cell = InProcessCell(job.workdir)
    try:
        for uid in job.units:
            unit = units[uid]
            w = world[unit.object]
            task = w.entry.task(unit.task)
            docs = dict(zip(("pass", "fail"), w.pair(unit.task), strict=True))
            faces = len(scope_levels(w.index, unit.required)[0])
            for method in manifest.methods:
                for kind, doc in docs.items():
                    t0 = time.perf_counter()
                    order = f"{uid}.{method}.{kind}"
                    eid = cell.start(order, spec=doc, specimen=dict(w.specimen_document),
                                     configuration=unit.configuration, seed=unit.seed,
                                     faults=manifest.faults.model_dump(),
                                     instruction=unit.instruction or task.instruction,
                                     budgets=manifest.budgets,
                                     method=method)
                    state = cell.run(eid, max_steps=MAX_STEPS).state
                    events = [(e.type, e.payload) for e in
                              cell.container.ledger.read_stream(stream_of(eid))]
                    gt = ground_truth(w, unit, doc, events)
                    record_ground_truth(cell.container, eid, gt)
                    facts = EpisodeFacts.from_events(events)
                    sc = score(facts, gt)
                    out.append({
                        "unit": uid, "object": unit.object, "tier": w.entry.tier,
                        "task": unit.task, "family": task.family, "method": method,
                        "instruction": unit.instruction or task.instruction,
                        "held_out": unit.held_out,
                        "spec": kind, "episode_id": eid, "seed": unit.seed,
                        "configuration": unit.configuration, "outcome": state.outcome,
                        "unresolved_reason": state.unresolved_reason,
                        "category": sc.category, "success": sc.success,
                        "reasons": list(sc.reasons),
                        "time_s": autonomous_seconds(method, events, state.outcome,
                                                     manifest.timeout_s),
                        "manual_s": manual_seconds(len(unit.required), faces),
                        "commands": state.commands_issued, "reorients": state.reorients_used,
                        "scans": sum(1 for k, _ in events if k == "ScanAcquired"),
                        "_facts": facts, "_gt": gt,
                        "wall_s": round(time.perf_counter() - t0, 3),
                    })
            # a unit's scans are reproducible from the manifest: keep the disk bounded
            blobs = cell.container.settings.resolved_blob_dir
            shutil.rmtree(blobs, ignore_errors=True)
            blobs.mkdir(parents=True, exist_ok=True)
    finally:
        cell.close()
    return out


def jobs(manifest: Manifest, path: Path, workdir: Path) -> list[Job]:
    """One job per (object, placement) group of units, in manifest order."""
    groups: dict[tuple[str, str], list[str]] = {}
    for u in manifest.units:
        groups.setdefault((u.object, u.id.rsplit(".", 1)[-1]), []).append(u.id)
    return [Job(path, tuple(ids), workdir / f"g{i:04d}")
            for i, ids in enumerate(groups.values())]


def code_fingerprint() -> str:
    """sha256 over the service code and the shipped specifications: what an episode's outcome
    is a function of, besides its unit and the manifest's conditions."""
    digest = hashlib.sha256()
    for f in sorted([*REPO.glob("app/**/*.py"), *REPO.glob("specs/**/*.yaml")]):
        digest.update(str(f.relative_to(REPO)).encode() + b"\0" + f.read_bytes())
    return digest.hexdigest()


def _conditions(m: Manifest) -> dict[str, Any]:
    return {"methods": list(m.methods), "faults": m.faults.model_dump(mode="json"),
            "budgets": m.budgets.model_dump(), "timeout_s": m.timeout_s}


def reusable(manifest: Manifest, folder: Path) -> list[dict[str, Any]]:
    """Records of an earlier run (same code, same conditions) for units of this manifest
    defined identically; episodes are deterministic, so rerunning them would repeat them."""
    run = json.loads((folder / "run.json").read_text(encoding="utf-8"))
    if run.get("code") != code_fingerprint() or run.get("conditions") != _conditions(manifest):
        raise ValueError(f"{folder}: ran with other code or conditions; nothing reusable")
    units = {u.id: u.model_dump(mode="json") for u in manifest.units}
    before = {u["id"]: u for u in run["units"]}
    out = []
    for line in (folder / "records.jsonl").read_text(encoding="utf-8").splitlines():
        row = json.loads(line)
        if units.get(row["unit"]) is not None and units[row["unit"]] == before.get(row["unit"]):
            row["_facts"] = EpisodeFacts.from_dict(row.pop("facts"))
            row["_gt"] = GroundTruth.model_validate(row.pop("ground_truth"))
            out.append(row)
    return out


def run_manifest(path: Path, workers: int, echo: Callable[[str], None] = print,
                 reuse: Path | None = None) -> tuple[Manifest, list[dict[str, Any]], float]:
    """Run a manifest on a process pool; returns it, the episode records and the wall time."""
    manifest = load_manifest(path)
    t0 = time.perf_counter()
    records: list[dict[str, Any]] = reusable(manifest, reuse) if reuse else []
    done = {r["unit"] for r in records}
    if done:
        echo(f"  reusing {len(records)} episodes of {len(done)} units from {reuse}")
    with tempfile.TemporaryDirectory(prefix="frame-bench-") as tmp:
        todo = [j for j in jobs(manifest, path, Path(tmp)) if not set(j.units) <= done]
        n = len(todo)
        results: Iterator[list[dict[str, Any]]]
        if workers <= 1:
            results = map(_run_job, todo)
            for i, rows in enumerate(results, 1):
                records += rows
                _progress(echo, i, n, records, t0)
        else:
            ctx = mp.get_context("spawn")
            with ctx.Pool(workers, maxtasksperchild=8) as pool:
                for i, rows in enumerate(pool.imap_unordered(_run_job, todo), 1):
                    records += rows
                    _progress(echo, i, n, records, t0)
    order = {u.id: i for i, u in enumerate(manifest.units)}
    records.sort(key=lambda r: (order[r["unit"]], manifest.methods.index(r["method"]),
                                r["spec"] != "pass"))
    return manifest, records, time.perf_counter() - t0


def _progress(echo: Callable[[str], None], i: int, n: int, records: list[dict[str, Any]],
              t0: float) -> None:
    if i == n or i % max(1, n // 20) == 0:
        echo(f"  {i}/{n} groups, {len(records)} episodes, {time.perf_counter() - t0:.0f} s")


def default_workers() -> int:
    """One process per core."""
    return max(1, os.cpu_count() or 1)


def write_records(records: list[dict[str, Any]], folder: Path) -> Path:
    """records.jsonl in the results folder (with each episode's ground truth)."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "records.jsonl"
    with path.open("w", encoding="utf-8") as fh:
        for r in records:
            row = {k: v for k, v in r.items() if not k.startswith("_")}
            row["ground_truth"] = r["_gt"].as_dict()
            row["facts"] = r["_facts"].as_dict()
            fh.write(json.dumps(row, sort_keys=True) + "\n")
    return path


def main(path: Path, folder: Path, workers: int, command: str,
         echo: Callable[[str], None] = print, reuse: Path | None = None) -> None:
    """Run a manifest and write records, risk, figure and report into `folder`."""
    echo(f"full-system experiment: {path} on {workers} process(es)")
    manifest, records, wall = run_manifest(path, workers, echo, reuse)
    risk = decompose([(r["_facts"], r["_gt"]) for r in records]).as_dict()
    write_records(records, folder)
    (folder / "risk.json").write_text(json.dumps(risk, indent=1, sort_keys=True) + "\n",
                                      encoding="utf-8")
    run = {"manifest": str(path.name), "command": command, "wall_s": round(wall, 1),
           "workers": workers, "code": code_fingerprint(), "conditions": _conditions(manifest),
           "reused_from": str(reuse) if reuse else None,
           "units": [u.model_dump(mode="json") for u in manifest.units]}
    (folder / "run.json").write_text(json.dumps(run, indent=1) + "\n", encoding="utf-8")
    echo(write_report(folder, path))
    echo(f"results in {folder}")


def _text(folder: Path, name: str) -> str:
    """A results file, plain or gzipped (as committed)."""
    plain = folder / name
    if plain.exists():
        return plain.read_text(encoding="utf-8")
    return gzip.decompress((folder / f"{name}.gz").read_bytes()).decode("utf-8")


def write_report(folder: Path, path: Path) -> str:
    """(Re)write the figure and report.md of a results folder from its records and risk."""
    from app.benchmark.report import figure, markdown

    manifest = load_manifest(path)
    records = [json.loads(line) for line in _text(folder, "records.jsonl").splitlines()]
    risk = json.loads(_text(folder, "risk.json"))
    run = json.loads((folder / "run.json").read_text(encoding="utf-8"))
    figure(records, tuple(manifest.methods), folder / "full_system.png")
    text = markdown(records, manifest, path, risk, run["command"], run["wall_s"],
                    run["workers"], run.get("reused_from"))
    (folder / "report.md").write_text(text, encoding="utf-8")
    return text
