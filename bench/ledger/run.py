"""The ledger benchmark: append, append latency as the table grows, replay, and the raw reference.

On each back-end, in a scratch database: the ledger is grown by batched appends to each size
of `--sizes` (10 k and 100 k by default, about a minute for both back-ends; `--full` adds
1 M), and at each size one-event appends (throughput, p50, p99) and batched appends are timed;
at the largest size the whole ledger is replayed by position pages. The raw reference (see
`bench.ledger.raw`) is measured in the same run on the same server, and the ledger's figures are
printed as ratios of it, then the issue's targets and what bounds each figure.

    .venv/bin/python -m bench.ledger [--full] [--sizes 10000,100000] [--repeats 3]
                                     [--backends sqlite,postgresql]

Prints figures; asserts nothing about wall time (DESIGN §9).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from sqlalchemy import create_engine, text
from sqlalchemy.pool import NullPool

from app.ledger import Ledger
from bench.databases import BACKENDS, libpq_url, scratch_database
from bench.ledger import bounds
from bench.ledger.figures import Spread, figure, num, percentile, spread, target
from bench.ledger.raw import RawTable
from bench.ledger.workload import REPLAY_PAGE, Writer, replay

DEFAULT_SIZES = (10_000, 100_000)
FULL_SIZES = (10_000, 100_000, 1_000_000)
TARGET_BATCHED = 5_000.0        # events/s, PostgreSQL
TARGET_P50_MS = 1.0             # single append at 1 M rows
TARGET_P50_ROWS = 1_000_000
TARGET_REPLAY = 50_000.0        # events/s


@dataclass(frozen=True)
class Options:
    """What to run and how much."""

    backends: tuple[str, ...]
    sizes: tuple[int, ...]
    repeats: int
    appends: int       # one-event appends per repeat
    batches: int       # batched appends per repeat
    batch: int         # events per batched append


@dataclass
class Figures:
    """What one back-end reached, kept for the ratios, the bounds and the targets."""

    backend: str
    reached: int = 0
    single: dict[int, tuple[Spread, Spread, Spread]] = field(default_factory=dict)  # rate,p50,p99
    batched: dict[int, Spread] = field(default_factory=dict)
    replay: Spread | None = None
    bounds: dict[str, float] = field(default_factory=dict)   # seconds, or a count
    raw: dict[str, Spread] = field(default_factory=dict)


def _rate(count: int, seconds: float) -> float:
    return count / seconds if seconds > 0 else float("inf")


def measure_at_size(writer: Writer, size: int, opts: Options, out: Figures) -> None:
    """Single and batched appends timed on a ledger that holds about `size` events."""
    rates, p50s, p99s, batched = [], [], [], []
    for _ in range(opts.repeats):
        seconds = writer.single(opts.appends)
        rates.append(_rate(len(seconds), sum(seconds)))
        p50s.append(percentile(seconds, 50) * 1e3)
        p99s.append(percentile(seconds, 99) * 1e3)
        batched.append(_rate(opts.batches * opts.batch, writer.batched(opts.batches)))
    out.single[size] = (spread(rates), spread(p50s), spread(p99s))
    out.batched[size] = spread(batched)
    at = f"@ {size:,}"
    print(figure(f"append single {at}", out.single[size][0], "events/s"))
    print(figure(f"append single p50 {at}", out.single[size][1], "ms"))
    print(figure(f"append single p99 {at}", out.single[size][2], "ms"))
    print(figure(f"append batched ({opts.batch}/append) {at}", out.batched[size], "events/s"))


def measure_ledger(url: str, opts: Options, out: Figures) -> None:
    """Grow the ledger through the sizes, timing appends at each, then replay it."""
    ledger = Ledger(url)
    try:
        writer = Writer(ledger, opts.batch)
        for size in opts.sizes:
            added, seconds = writer.grow_to(size)
            if added:
                print(f"  grew to {writer.written:,} events by batched appends in {seconds:.1f} s "
                      f"({num(_rate(added, seconds))} events/s)")
            measure_at_size(writer, size, opts, out)
        out.reached = writer.written
        runs = [replay(ledger) for _ in range(opts.repeats)]
        out.replay = spread([_rate(n, s) for n, s in runs])
        print(figure(f"replay ({REPLAY_PAGE}/page) @ {runs[0][0]:,}", out.replay, "events/s"))
        out.bounds["statements"] = bounds.statements_per_append(writer)
        out.bounds["checkout"] = bounds.checkout_seconds(ledger)
    finally:
        ledger.dispose()
    out.bounds["chaining"] = bounds.chaining_seconds()
    out.bounds["decoding"] = bounds.decoding_seconds()


def measure_raw(raw: RawTable, opts: Options, out: Figures) -> None:
    """The raw reference, on the same server and in the same run as the ledger's figures."""
    singles, p50s, many, copies, scans = [], [], [], [], []
    for _ in range(opts.repeats):
        seconds = raw.single(opts.appends)
        singles.append(_rate(len(seconds), sum(seconds)))
        p50s.append(percentile(seconds, 50) * 1e3)
        many.append(_rate(opts.batches * opts.batch, raw.executemany(opts.batches, opts.batch)))
        if raw.is_postgres:
            copies.append(_rate(opts.batches * opts.batch, raw.copy(opts.batches, opts.batch)))
    # Fill to the ledger's size untimed, so the paged read covers as many rows.
    while raw.position < out.reached:
        raw.executemany(1, min(1000, out.reached - raw.position))
    for _ in range(opts.repeats):
        n, elapsed = raw.scan()
        scans.append(_rate(n, elapsed))
    out.bounds["round_trip"] = raw.round_trip()
    kind = "psycopg" if raw.is_postgres else "sqlite3"
    out.raw["single"], out.raw["single_p50"] = spread(singles), spread(p50s)
    out.raw[f"{kind} executemany"] = spread(many)
    if copies:
        out.raw["COPY"] = spread(copies)
    out.raw["paged SELECT"] = spread(scans)
    print(figure("raw single insert + commit", out.raw["single"], "rows/s"))
    print(figure("raw single insert + commit p50", out.raw["single_p50"], "ms"))
    print(figure(f"raw {kind} executemany ({opts.batch}/txn)", spread(many), "rows/s"))
    if copies:
        print(figure(f"raw COPY ({opts.batch}/txn)", out.raw["COPY"], "rows/s"))
    print(figure(f"raw paged SELECT ({REPLAY_PAGE}/page) @ {raw.position:,}", spread(scans),
                 "rows/s"))


def print_ratios(out: Figures) -> None:
    """The ledger's figures at the largest size as ratios of the raw reference."""
    largest = max(out.single)
    print("  ratios, ledger / raw (medians):")
    batched = out.batched[largest].median
    ratios = [("append single / raw single insert + commit",
               out.single[largest][0].median / out.raw["single"].median)]
    ratios += [(f"append batched / raw {name}", batched / out.raw[name].median)
               for name in out.raw if "executemany" in name or name == "COPY"]
    if out.replay is not None:
        ratios.append(("replay / raw paged SELECT",
                       out.replay.median / out.raw["paged SELECT"].median))
    for label, value in ratios:
        print(f"    ratio {label:<48} {value:.3f}")


def print_bounds(out: Figures) -> None:
    """Where the time of an append and of a replayed event goes, from the measurements."""
    b = out.bounds
    largest = max(out.single)
    p50 = out.single[largest][1].median * 1e-3
    commit = out.raw["single_p50"].median * 1e-3
    extra = (b["statements"] - 1) * b["round_trip"]
    _breakdown(f"single append p50 @ {largest:,}", p50, "ms", 1e3, [
        ("raw insert + commit p50 (the commit floor)", commit),
        (f"{b['statements'] - 1:.0f} more statements x round trip "
         f"{b['round_trip'] * 1e3:.3f} ms", extra),
        ("pool checkout (pre-ping on PostgreSQL)", b["checkout"]),
        ("canonical JSON + hash chaining (CPU, in lock)", b["chaining"])])
    raw_event = 1 / max(v.median for k, v in out.raw.items() if "executemany" in k)
    _breakdown(f"batched append per event @ {largest:,}", 1 / out.batched[largest].median,
               "µs", 1e6, [("raw executemany per row", raw_event),
                           ("canonical JSON + hash chaining (CPU, in lock)", b["chaining"])])
    if out.replay is not None:
        _breakdown("replay per event", 1 / out.replay.median, "µs", 1e6, [
            ("raw paged SELECT per row", 1 / out.raw["paged SELECT"].median),
            ("JSON payload + timestamp decoding (CPU)", b["decoding"])])


def _breakdown(what: str, total: float, unit: str, scale: float,
               parts: Sequence[tuple[str, float]]) -> None:
    print(f"  what bounds {what}: {total * scale:.3f} {unit}")
    for label, seconds in parts:
        print(f"    {label:<56} {seconds * scale:9.3f} {unit}")
    rest = total - sum(seconds for _, seconds in parts)
    print(f"    {'rest (SQLAlchemy, Python objects, scheduling)':<56} {rest * scale:9.3f} {unit}")


def run_backend(backend: str, folder: Path, opts: Options) -> Figures:
    """Every figure of one back-end, in a scratch database dropped afterwards."""
    out = Figures(backend)
    with scratch_database(backend, folder) as url:
        print(f"\n[{backend}] {_describe(url)}")
        started = time.perf_counter()
        measure_ledger(url, opts, out)
        raw = (RawTable.postgres(libpq_url(url)) if backend == "postgresql"
               else RawTable.sqlite(folder / "raw.sqlite"))
        try:
            measure_raw(raw, opts, out)
        finally:
            raw.close()
        print_ratios(out)
        print_bounds(out)
        print(f"  ({backend} took {time.perf_counter() - started:.0f} s)")
    return out


def _describe(url: str) -> str:
    if not url.startswith("postgresql"):
        return f"SQLite file {url.rsplit('/', 1)[-1]} in a temporary folder (WAL)"
    engine = create_engine(url, poolclass=NullPool)
    try:
        with engine.connect() as conn:
            version = conn.execute(text("SHOW server_version")).scalar_one()
            sync = conn.execute(text("SHOW synchronous_commit")).scalar_one()
    finally:
        engine.dispose()
    name = url.rsplit("/", 1)[-1]
    return f"PostgreSQL {version}, synchronous_commit={sync}, scratch database {name}"


def print_targets(results: Sequence[Figures]) -> None:
    """The issue's targets next to what was reached."""
    print("\ntargets (issue 8):")
    for out in results:
        size = max(out.single)
        if out.backend == "postgresql":
            rate = out.batched[size].median
            print(target("batched append >= 5,000 events/s (postgresql)", rate, "events/s",
                         rate >= TARGET_BATCHED))
        p50 = out.single[size][1].median
        note = "" if size >= TARGET_P50_ROWS else f" (at {size:,} events only; --full for 1 M)"
        print(target(f"single append p50 < 1 ms at 1 M ({out.backend})", p50, "ms" + note,
                     p50 < TARGET_P50_MS))
        if out.replay is not None:
            print(target(f"replay >= 50,000 events/s ({out.backend})", out.replay.median,
                         "events/s", out.replay.median >= TARGET_REPLAY))


def parse(argv: Sequence[str] | None = None) -> Options:
    """Command-line options."""
    parser = argparse.ArgumentParser(prog="python -m bench.ledger",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="sizes 10 k, 100 k and 1 M")
    parser.add_argument("--sizes", help="comma-separated table sizes (default 10000,100000)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--appends", type=int, default=300, help="single appends per repeat")
    parser.add_argument("--batches", type=int, default=20, help="batched appends per repeat")
    parser.add_argument("--batch", type=int, default=100, help="events per batched append")
    parser.add_argument("--backends", default=",".join(BACKENDS))
    args = parser.parse_args(argv)
    if args.full and args.sizes:
        parser.error("give --full or --sizes, not both")
    sizes = FULL_SIZES if args.full else (
        tuple(int(s) for s in args.sizes.split(",")) if args.sizes else DEFAULT_SIZES)
    backends = tuple(b.strip() for b in args.backends.split(","))
    unknown = [b for b in backends if b not in BACKENDS]
    if unknown:
        parser.error(f"unknown backend(s) {', '.join(unknown)}; choose from {', '.join(BACKENDS)}")
    if min(args.repeats, args.appends, args.batches, args.batch, *sizes) < 1:
        parser.error("counts and sizes must be positive")
    return Options(backends, tuple(sorted(sizes)), args.repeats, args.appends, args.batches,
                   args.batch)


def main(argv: Sequence[str] | None = None) -> None:
    """Run the benchmark on each back-end and print its figures and the targets."""
    opts = parse(argv)
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores at the start")
    print(f"ledger benchmark: sizes {', '.join(f'{s:,}' for s in opts.sizes)}; "
          f"{opts.repeats} repeats of {opts.appends} single and {opts.batches} batched "
          f"appends ({opts.batch} events each); figures are min / median / max over repeats")
    with tempfile.TemporaryDirectory(prefix="frame-bench-") as tmp:
        results = [run_backend(b, Path(tmp), opts) for b in opts.backends]
    reached = ", ".join(f"{r.backend} {r.reached:,}" for r in results)
    print(f"\nlargest ledger reached: {reached} events")
    print_targets(results)
