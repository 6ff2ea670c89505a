"""Log integrity at scale: writer processes append while readers follow the global log.

W writer processes append E events each, in batches of 1-3, half of the batches to their own
stream and half to a few streams they all share (so appends race on stream versions and retry
after a `ConcurrencyConflict`). The main process follows the global log by position while they
write, folding every event into a `LogProjection` that refuses a gap, a repeat, a version jump,
a broken hash link or a writer's events out of the order it wrote them. Half-way through, a
second projection starts from position 0 and catches up while the writers are still going;
after they stop, a third is rebuilt from position 0 in large pages. All three must equal each
other and the ledger's own view (its stream list, stream versions and chain head).

    .venv/bin/python -m bench.log_integrity [--writers 10 --events 1000 --backend both]

`tests/integration/test_log_integrity.py` runs a CI-sized workload on SQLite and PostgreSQL.
"""
