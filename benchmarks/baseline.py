"""The previous release (v0.1.0, commit 441ed73) that every benchmark measures against, in the same run.

:func:`checkout` returns its checkout with its own venv: /tmp/v010 when that exists (with the dev tools
when asked), otherwise a new ``git worktree add`` of the commit into a temporary folder, a venv and
``pip install -e`` there. Import it from a benchmark (``python benchmarks/NAME.py`` puts this folder first
on ``sys.path``).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

V010_COMMIT = "441ed73"
REPO = Path(__file__).resolve().parents[1]
FIXED = Path("/tmp/v010")


def checkout(dev: bool = False) -> Path:
    """The v0.1.0 checkout whose ``.venv`` has the package installed (and pytest etc. with ``dev``)."""
    needed = ".venv/bin/pytest" if dev else ".venv/bin/origami-spring"
    if (FIXED / needed).exists():
        return FIXED
    where = Path(tempfile.mkdtemp(prefix="origami-v010-")) / "v010"
    subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", str(where), V010_COMMIT], check=True)
    subprocess.run([sys.executable, "-m", "venv", str(where / ".venv")], check=True)
    target = f"{where}[dev]" if dev else str(where)
    subprocess.run([str(where / ".venv/bin/pip"), "install", "-q", "-e", target], check=True)
    return where


def python() -> str:
    """The v0.1.0 interpreter."""
    return str(checkout() / ".venv" / "bin" / "python")
