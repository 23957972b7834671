"""The type check of ``make test``: mypy on ``src/`` (the configuration in pyproject.toml).

It runs as one test of the suite, not beside it, so that pytest's two workers share its minute of CPU (no
cache on a fresh clone): run beside the suite at the lowest priority, mypy got few cycles while both workers
were busy and then ran alone on one core for about a minute after them.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_mypy_finds_no_errors_in_src() -> None:
    run = subprocess.run([sys.executable, "-m", "mypy", "src"], cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Success: no issues found" in run.stdout
