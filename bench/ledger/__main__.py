"""``python -m bench.ledger``: run the ledger benchmark."""

from bench.ledger.run import main

main()
