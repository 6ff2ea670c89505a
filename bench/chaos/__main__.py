"""`python -m bench.chaos`: one chaos run on a fresh PostgreSQL database; prints the counts.

Exits 1 when an invariant broke (each is printed), 0 when all held. The database is created on
the server of FRAME_TEST_PG_URL (default: the local `test` server) and dropped afterwards unless
--keep is given, which also keeps the data folder (logs, blobs, sim world) and prints both.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import uuid
from pathlib import Path

from sqlalchemy import create_engine, text
from sqlalchemy.engine import make_url

from bench.chaos.plan import make_plan
from bench.chaos.run import run_chaos

DEFAULT_PG_URL = "postgresql+psycopg://postgres@127.0.0.1:5432/test"


def create_database(server_url: str) -> str:
    """Create an empty database on the server; returns its URL."""
    name = f"frame_chaos_{uuid.uuid4().hex[:12]}"
    admin = create_engine(server_url, isolation_level="AUTOCOMMIT")
    try:
        with admin.connect() as conn:
            conn.execute(text(f'CREATE DATABASE "{name}"'))
    finally:
        admin.dispose()
    return make_url(server_url).set(database=name).render_as_string(hide_password=False)


def drop_database(server_url: str, url: str) -> None:
    """Drop a database made by `create_database`."""
    admin = create_engine(server_url, isolation_level="AUTOCOMMIT")
    try:
        with admin.connect() as conn:
            conn.execute(text(f'DROP DATABASE IF EXISTS "{make_url(url).database}" WITH (FORCE)'))
    finally:
        admin.dispose()


def main(argv: list[str] | None = None) -> int:
    """Parse the options, run, print the figures; the exit code says whether all held."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--kills", type=int, default=50)
    parser.add_argument("--seed", type=int, default=int.from_bytes(os.urandom(3), "big"))
    parser.add_argument("--window", type=float, default=None,
                        help="seconds over which orders and kills are spread (default 3 s/kill)")
    parser.add_argument("--time-scale", type=float, default=0.1,
                        help="FRAME_SIM_TIME_SCALE of the workers (fraction of modelled time)")
    parser.add_argument("--no-pg-restart", action="store_true",
                        help="do not restart PostgreSQL (it is shared with other users)")
    parser.add_argument("--drain-timeout", type=float, default=600.0)
    parser.add_argument("--keep", action="store_true", help="keep the database and data folder")
    args = parser.parse_args(argv)
    plan = make_plan(args.seed, args.episodes, args.kills, args.window or 3.0 * args.kills,
                     restart_postgres=not args.no_pg_restart)
    print(f"chaos run, seed {args.seed}: {len(plan.episodes)} episodes, {plan.kills} kills "
          f"over {args.window or 3.0 * args.kills:.0f} s, time scale {args.time_scale}",
          flush=True)
    server = os.environ.get("FRAME_TEST_PG_URL", DEFAULT_PG_URL)
    url = create_database(server)
    data_dir = Path(tempfile.mkdtemp(prefix="frame-chaos-"))
    try:
        report = run_chaos(plan, data_dir, url, time_scale=args.time_scale,
                           drain_timeout_s=args.drain_timeout,
                           echo=lambda line: print(line, flush=True))
    finally:
        if args.keep:
            print(f"kept database {url} and data folder {data_dir}")
        else:
            drop_database(server, url)
            shutil.rmtree(data_dir, ignore_errors=True)
    for line in report.lines():
        print(line)
    for problem in report.problems:
        print(f"INVARIANT BROKEN: {problem}")
    print("all invariants held" if not report.problems else
          f"{len(report.problems)} invariants broken")
    return 1 if report.problems else 0


if __name__ == "__main__":
    sys.exit(main())
