"""Shared fixtures and hypothesis settings."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile("ci", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", max_examples=25, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Tests marked ``slow`` run first (each part keeps its order), so that the two xdist workers end
    together instead of one running a long test alone at the end; ``make test`` still runs them all."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)


def pytest_xdist_setupnodes(config: pytest.Config) -> None:
    """Under xdist, before the workers start: compile the solver's numba kernels into their cache once,
    in two processes at once, when the cache is cold (a fresh clone), instead of in every worker that
    reaches a contact test (:mod:`numba_warmup`)."""
    import subprocess
    import sys

    from numba_warmup import PARTS, cache_is_cold

    if not cache_is_cold():
        return
    script = str(Path(__file__).with_name("numba_warmup.py"))
    procs = [subprocess.Popen([sys.executable, script, part]) for part in PARTS]
    for proc in procs:
        if proc.wait() != 0:  # the tests that need the kernels will fail and say why
            print(f"numba_warmup {proc.args[-1]} exited {proc.returncode}", file=sys.stderr)
