"""The MES load run: many concurrent MES clients post work orders to the API on PostgreSQL.

C clients (asyncio tasks, each with its own HTTP connection) share N posts: 90 % new work
orders, 10 % retries of an order some client posted earlier, with the same order id and body,
as an MES does when a reply is lost. A retry may even be sent while its original is still in
flight. Afterwards every distinct order's inspection report is fetched by the same C clients.

The run holds when nothing is lost (every order id has exactly one episode in the ledger, whose
report names it), nothing is duplicated (one WorkOrderAccepted per order id, exactly one 201
per order id and 200 with the same episode for every other post of it) and the ledger verifies.
It prints p50/p99 latency of POST /v1/work-orders and GET /v1/episodes/{id}/report.

No workers run: the reports fetched are of episodes just accepted (open, their first command
waiting in the outbox), so the GET figure is the cost of reading and folding a short episode
and building its report, not of re-measuring scans.

    .venv/bin/python -m bench.load [--clients 100] [--orders 10000] [--backend postgresql]

`tests/e2e/test_load.py` runs 10 clients x 200 orders on PostgreSQL.
"""
