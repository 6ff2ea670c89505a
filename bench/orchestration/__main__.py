"""``python -m bench.orchestration``: run the orchestration benchmark."""

from bench.orchestration.run import main

main()
