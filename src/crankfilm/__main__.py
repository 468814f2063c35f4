"""``python -m crankfilm`` runs the command line."""

from crankfilm.cli import main

main()
