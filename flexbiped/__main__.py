"""``python -m flexbiped`` runs the CLI."""

from flexbiped.cli import main

main()
