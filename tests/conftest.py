"""Shared fixtures and hypothesis settings."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile("ci", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", max_examples=25, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

#: The test modules that call the compiled contact kernels (``solver.contact``: numba, ``cache=True``).
#: Under ``--dist loadgroup`` they run on one xdist worker: on a fresh clone (cold numba cache) the kernels
#: are then compiled once, by that worker (~55 s of CPU for the penalty kernels, ~7 s more for the barrier
#: ones), instead of by both workers side by side at the start of the run, while the other worker runs the
#: rest. Their tests take ~60 s of CPU with a warm cache, less than half the suite's.
CONTACT_MODULES = frozenset(
    {
        "test_solver_arclength_contact.py",
        "test_solver_contact.py",
        "test_solver_contact_barrier.py",
        "test_solver_contact_edges.py",
        "test_solver_contact_kernels.py",
        "test_solver_contact_narrow.py",
        "test_solver_contact_tangent.py",
        "test_solver_sliding.py",
    }
)
if missing := sorted(name for name in CONTACT_MODULES if not Path(__file__).with_name(name).is_file()):
    raise pytest.UsageError(f"conftest.CONTACT_MODULES names no test module: {missing}")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """The type check first (``test_typecheck.py``: a minute of CPU on a fresh clone), then the tests marked
    ``slow`` (each part keeps its order), so that the two xdist workers end together instead of one running a
    long test alone at the end; ``make test`` still runs them all. The tests of :data:`CONTACT_MODULES` join
    the xdist group ``contact``."""
    items.sort(key=lambda item: (item.path.name != "test_typecheck.py", item.get_closest_marker("slow") is None))
    for item in items:
        if item.path.name in CONTACT_MODULES:
            item.add_marker(pytest.mark.xdist_group("contact"))
