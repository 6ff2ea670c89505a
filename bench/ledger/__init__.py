"""Ledger performance: append throughput and latency as the table grows, replay, raw reference.

Run with ``python -m bench.ledger`` (see `bench.ledger.run`).
"""
