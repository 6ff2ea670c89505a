"""The service under fault: the API and one worker per role as OS processes, killed on demand.

`ChaosService` owns the processes (started with `app.processes`, as `frame serve` and
`frame worker` run in production) and carries out the plan's faults: SIGKILL a process and start
a fresh one in its place (the API on the same port, so clients find it again), or restart the
PostgreSQL cluster that holds the ledger with `pg_ctlcluster`. Each fault is recorded with what
it interrupted: the command the killed worker held, read from the commands table by the worker's
id (`role@host:pid`).
"""

from __future__ import annotations

import shutil
import signal
import socket
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import httpx
from sqlalchemy import select
from sqlalchemy.engine import make_url

from app.access import LOCAL_OPERATOR, AccessService
from app.access import ROLES as KEY_ROLES
from app.ledger import Ledger
from app.ledger.tables import commands
from app.processes import free_port, service_env, start_api, start_worker, stop
from app.workers.main import ROLES
from bench.chaos.plan import API

RECONNECT_TIMEOUT_S = 90.0


@dataclass(frozen=True)
class Kill:
    """One SIGKILL and the restart that followed it."""

    at_s: float
    target: str
    pid: int
    interrupted: str | None    # "Type command-id" the killed worker held, if any
    restart_s: float           # until the replacement was started (the API: answering)


@dataclass(frozen=True)
class PostgresRestart:
    """The PostgreSQL restart and how the API came back from it."""

    at_s: float
    cluster: str
    restart_s: float                   # pg_ctlcluster's own duration
    api_reconnected_s: float | None    # until an API read of the ledger worked again; None: never
    api_log_tail: str                  # the API log around the restart, when it did not reconnect


class PostgresRestartUnavailable(RuntimeError):
    """The cluster holding the ledger cannot be restarted from here (the reason is the text)."""


def find_cluster(database_url: str) -> tuple[str, str]:
    """(version, name) of the local cluster serving the ledger's port, from `pg_lsclusters`."""
    if shutil.which("pg_lsclusters") is None or shutil.which("pg_ctlcluster") is None:
        raise PostgresRestartUnavailable("pg_lsclusters/pg_ctlcluster are not installed")
    url = make_url(database_url)
    if url.host not in (None, "", "127.0.0.1", "localhost", "::1"):
        raise PostgresRestartUnavailable(f"the ledger's server {url.host} is not local")
    port = str(url.port or 5432)
    listing = subprocess.run(["pg_lsclusters", "--no-header"], capture_output=True, text=True,
                             check=False)
    for line in listing.stdout.splitlines():
        fields = line.split()
        if len(fields) >= 4 and fields[2] == port and fields[3] == "online":
            return fields[0], fields[1]
    raise PostgresRestartUnavailable(f"no online cluster on port {port} in pg_lsclusters: "
                                     f"{listing.stdout.strip() or listing.stderr.strip()}")


class ChaosService:
    """API + workers on one ledger and data folder, with the means to kill and restart them."""

    def __init__(self, data_dir: Path, database_url: str, time_scale: float,
                 lease_seconds: float = 3.0) -> None:
        self.data_dir, self.database_url = data_dir, database_url
        self.logs = data_dir / "logs"
        self.port = free_port()
        self.env = service_env(data_dir, database_url, {
            "FRAME_LEASE_SECONDS": str(lease_seconds), "FRAME_POLL_SECONDS": "0.2",
            "FRAME_HEARTBEAT_SECONDS": "1", "FRAME_SIM_TIME_SCALE": str(time_scale),
            "FRAME_PUBLIC_BASE_URL": f"http://127.0.0.1:{self.port}"})
        self.ledger = Ledger(database_url)     # migrates the fresh database before anyone starts
        self.api_start_failures = 0
        self.api, self.base = start_api(self.env, self.logs / "api.log", self.port)
        self.token = AccessService(self.ledger).issue(KEY_ROLES, "chaos", LOCAL_OPERATOR)[1]
        self.workers = {role: self._start_worker(role) for role in ROLES}
        self._host = socket.gethostname()

    def client(self, timeout: float = 10.0) -> httpx.Client:
        """An HTTP client on the API with a key of every role."""
        return httpx.Client(base_url=self.base, timeout=timeout,
                            headers={"authorization": f"Bearer {self.token}"})

    def _start_api(self, attempts: int = 3) -> subprocess.Popen[bytes]:
        # start_api gives up after 60 s; on a loaded machine a start can take that long, which
        # is counted (and printed), not a broken invariant.
        for _ in range(attempts - 1):
            try:
                return start_api(self.env, self.logs / "api.log", self.port)[0]
            except RuntimeError:
                self.api_start_failures += 1
        return start_api(self.env, self.logs / "api.log", self.port)[0]

    def _start_worker(self, role: str) -> subprocess.Popen[bytes]:
        return start_worker(role, self.env, self.logs / f"{role}.log")

    def kill(self, target: str, at_s: float, aim_s: float = 0.0) -> Kill:
        """SIGKILL the process of `target` (a role or the API) and start its replacement.

        A worker found idle is given up to `aim_s` seconds to claim a command first, so that
        kills land mid-command rather than between episodes; it is killed either way.
        """
        proc = self.api if target == API else self.workers[target]
        held = None
        if target != API:
            worker_id = f"{target}@{self._host}:{proc.pid}"
            deadline = time.monotonic() + aim_s
            while (held := self._held_by(worker_id)) is None and time.monotonic() < deadline:
                time.sleep(0.05)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        t0 = time.monotonic()
        if target == API:
            self.api = self._start_api()
        else:
            self.workers[target] = self._start_worker(target)
        return Kill(at_s, target, proc.pid, held, round(time.monotonic() - t0, 3))

    def _held_by(self, worker_id: str) -> str | None:
        query = select(commands.c.type, commands.c.command_id).where(
            commands.c.worker_id == worker_id, commands.c.status == "claimed")
        try:
            with self.ledger.engine.connect() as conn:
                row = conn.execute(query).first()
        except Exception as exc:   # the database may be the thing restarting
            return f"(unknown: {type(exc).__name__})"
        return f"{row.type} {row.command_id}" if row else None

    def restart_postgres(self, cluster: tuple[str, str], at_s: float) -> PostgresRestart:
        """Restart the cluster, then wait for the API to read the ledger again."""
        log = self.logs / "api.log"
        mark = log.stat().st_size if log.exists() else 0
        t0 = time.monotonic()
        subprocess.run(["pg_ctlcluster", *cluster, "restart"], check=True,
                       capture_output=True, text=True, timeout=120)
        restart_s = time.monotonic() - t0
        reconnected = None
        with self.client(timeout=5.0) as http:
            while time.monotonic() - t0 < RECONNECT_TIMEOUT_S:
                try:
                    if http.get("/v1/episodes", params={"limit": 1}).status_code == 200:
                        reconnected = time.monotonic() - t0
                        break
                except httpx.HTTPError:
                    pass
                time.sleep(0.2)
        tail = "" if reconnected is not None else log.read_bytes()[mark:][-4000:].decode(
            "utf-8", "replace")
        return PostgresRestart(at_s, "/".join(cluster), round(restart_s, 3),
                               None if reconnected is None else round(reconnected, 3), tail)

    def crashed(self) -> dict[str, int]:
        """Processes that exited on their own (not by our kill): name -> exit code."""
        procs = {API: self.api, **self.workers}
        return {name: p.returncode for name, p in procs.items() if p.poll() is not None}

    def close(self) -> None:
        """Stop every process (SIGTERM, then SIGKILL) and release the observer's connections."""
        for proc in self.workers.values():
            stop(proc)
        stop(self.api)
        self.ledger.dispose()
