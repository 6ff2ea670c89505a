"""Orchestration overhead per action of an episode, on SQLite and PostgreSQL.

Run with ``python -m bench.orchestration`` (see `bench.orchestration.run`).
"""
