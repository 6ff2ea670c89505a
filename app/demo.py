"""`frame demo`: one real episode through the HTTP API and worker processes in the sim cell."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import httpx
import yaml

from app.access import AccessService
from app.ledger import Ledger
from app.processes import service_env, start_api, start_worker, stop
from app.sim.world import SimWorld, new_part

SPECIMENS = {"conforming": "cube-l1.specimen-conforming.yaml",
             "nonconforming": "cube-l1.specimen-nonconforming.yaml"}


def run_demo(data_dir: Path, specs: Path, *, specimen: str, fail_spec: bool, instruction: str,
             configuration: str, seed: int, timeout: float, order_id: str,
             echo: Callable[[str], None] = print) -> int:
    """Run the sample order; print the verdict and where the report is. Returns an exit code."""
    if specimen not in SPECIMENS:
        echo(f"unknown specimen '{specimen}': choose {' or '.join(SPECIMENS)}")
        return 2
    data_dir.mkdir(parents=True, exist_ok=True)
    spec_path = specs / ("cube-l1-fail.yaml" if fail_spec else "cube-l1.yaml")
    spec_text = spec_path.read_text(encoding="utf-8")
    part_doc = yaml.safe_load((specs / SPECIMENS[specimen]).read_text(encoding="utf-8"))
    serial = f"{part_doc['id']}-{seed}"
    SimWorld(data_dir / "sim-world.sqlite").place(
        new_part(serial, yaml.safe_load(spec_text), part_doc, configuration, seed))
    echo(f"data folder {data_dir} (SQLite ledger); part {serial} placed in {configuration}")
    env = service_env(data_dir)
    ledger = Ledger(f"sqlite:///{(data_dir / 'ledger.sqlite').resolve()}")
    try:    # the demo acts as the MES and as the engineer who uploads the specification
        token = AccessService(ledger).issue(["mes", "engineer"], "frame demo", "frame-demo")[1]
    finally:
        ledger.dispose()
    logs = data_dir / "logs"
    api, base = start_api(env, logs / "api.log")
    workers = [start_worker(role, env, logs / f"worker-{role}.log")
               for role in ("robot", "profiler", "model")]
    try:
        with httpx.Client(base_url=base, timeout=30,
                          headers={"authorization": f"Bearer {token}"}) as http:
            r = http.post("/v1/specifications", content=spec_text,
                          headers={"content-type": "application/yaml"})
            r.raise_for_status()
            revision = r.json()["revision"]
            echo(f"specification {r.json()['id']} revision {revision[:12]}…")
            r = http.post("/v1/work-orders", json={
                "order_id": order_id, "specification": revision, "instruction": instruction,
                "part_serial": serial})
            r.raise_for_status()
            episode = r.json()["episode_id"]
            echo(f"work order {order_id} -> episode {episode}: \"{instruction}\"")
            state = _wait(http, episode, timeout)
            if state is None:
                echo(f"episode did not finish within {timeout:.0f} s; see {logs}")
                return 1
            report = http.get(f"/v1/episodes/{episode}/report").json()
            rendered = {}
            for form in ("html", "pdf"):
                r = http.get(f"/v1/episodes/{episode}/report.{form}", timeout=120)
                r.raise_for_status()
                rendered[form] = r.content
        path = data_dir / "reports" / f"{episode}.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(report, indent=2, sort_keys=True), encoding="utf-8")
        for form, body in rendered.items():
            path.with_suffix(f".{form}").write_bytes(body)
        _print_report(report, echo)
        echo(f"report: {path}")
        echo(f"        {path.with_suffix('.html')} (printable), {path.with_suffix('.pdf')}")
        echo(f"audit:  frame replay {episode} --data-dir {data_dir}; "
             f"frame ledger verify --data-dir {data_dir}")
        return 0
    finally:
        for w in workers:
            stop(w)
        stop(api)


def _wait(http: httpx.Client, episode: str, timeout: float) -> dict[str, Any] | None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        state = http.get(f"/v1/episodes/{episode}").json()
        if state["closed"]:
            return dict(state)
        time.sleep(0.3)
    return None


def _print_report(report: dict[str, Any], echo: Callable[[str], None]) -> None:
    echo("")
    echo(f"scope: concepts {', '.join(report['scope']['concepts'])}; "
         f"{len(report['requirements'])} requirements")
    actions = [f"{t['kind']}({t['target']})" for t in report["timeline"]
               if t["kind"] in ("LOOK", "SCAN", "REACQUIRE", "REORIENT", "SORT")]
    echo("actions: " + " → ".join(actions))
    echo(f"{'requirement':12s} {'measured mm':>12s} {'limit':>18s}  status")
    for r in report["requirements"]:
        limit = (f"≤ {r['upper_limit_mm']:.3f}" if r["upper_limit_mm"] is not None else
                 f"{r['nominal_mm']:.3f} ± {r['tolerance_mm']:.3f}")
        value = "-" if r["measured_mm"] is None else f"{r['measured_mm']:.4f}"
        echo(f"{r['id']:12s} {value:>12s} {limit:>18s}  {r['status']}")
    v = report["verdict"]
    echo("")
    if v:
        echo(f"VERDICT: {v['verdict']} (rule {v['rule']}, authorized by {v['authorized_by']}); "
             f"part sorted to {report['sorted_to']}")
    else:
        echo(f"VERDICT: UNRESOLVED — {report['unresolved_reason']}; part sorted to "
             f"{report['sorted_to']} for manual review")
