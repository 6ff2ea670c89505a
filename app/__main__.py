"""`python -m app` is the `frame` command."""

from app.cli import main

main()
