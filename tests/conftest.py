"""Shared test helpers."""

import os
import subprocess
import sys

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


def run_cli(*args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    """Run the flexbiped CLI in a subprocess, as a user would."""
    return subprocess.run(
        [sys.executable, "-c", "from flexbiped.cli import main; main()", *args],
        capture_output=True, text=True, timeout=timeout,
    )


@pytest.fixture
def cli():
    return run_cli
