"""Starting the service's own processes (API server, workers) as real OS processes."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Mapping
from pathlib import Path

import httpx


def free_port() -> int:
    """An unused TCP port on the loopback interface."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def service_env(data_dir: Path, database_url: str | None = None,
                extra: Mapping[str, str] | None = None) -> dict[str, str]:
    """Environment for a child process of this service."""
    env = dict(os.environ)
    env["FRAME_DATA_DIR"] = str(data_dir)
    if database_url:
        env["FRAME_DATABASE_URL"] = database_url
    env.update(extra or {})
    return env


def spawn(args: list[str], env: Mapping[str, str], log: Path) -> subprocess.Popen[bytes]:
    """Run `python -m app <args>` with output to a log file."""
    log.parent.mkdir(parents=True, exist_ok=True)
    out = open(log, "ab")  # noqa: SIM115 - handed to the child, closed with it
    try:
        return subprocess.Popen([sys.executable, "-m", "app", *args], env=dict(env),
                                stdout=out, stderr=subprocess.STDOUT)
    finally:
        out.close()


def start_api(env: Mapping[str, str], log: Path, port: int | None = None
              ) -> tuple[subprocess.Popen[bytes], str]:
    """Start `frame serve` and wait until it answers; returns the process and its base URL."""
    port = port or free_port()
    proc = spawn(["serve", "--host", "127.0.0.1", "--port", str(port)], env, log)
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"API exited with {proc.returncode}; see {log}")
        try:
            if httpx.get(base + "/healthz", timeout=2).status_code == 200:
                return proc, base
        except httpx.HTTPError:
            pass
        time.sleep(0.2)
    stop(proc)
    raise RuntimeError(f"API did not start within 60 s; see {log}")


def start_worker(role: str, env: Mapping[str, str], log: Path) -> subprocess.Popen[bytes]:
    """Start `frame worker --role ROLE`."""
    return spawn(["worker", "--role", role], env, log)


def stop(proc: subprocess.Popen[bytes], timeout: float = 15.0) -> int:
    """SIGTERM, then SIGKILL if it does not exit in time."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return proc.returncode
