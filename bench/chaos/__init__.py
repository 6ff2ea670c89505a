"""The chaos run (issue 8): concurrent episodes on PostgreSQL while processes are SIGKILLed.

`plan` draws the schedule from one seed (orders, part seeds, kill moments and targets, the
PostgreSQL restart); `service` runs the API and one worker per role as OS processes and carries
out the faults; `run` drives the MES side over HTTP during the faults; `reference` runs each
episode without faults in one process; `audit` holds the ledger against the reference (verdicts,
evidence by requirement, one completion per command) and runs `frame ledger verify`.

    .venv/bin/python -m bench.chaos [--episodes 20 --kills 50 --seed S]
"""
