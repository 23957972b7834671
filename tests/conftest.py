"""Shared fixtures and hypothesis settings."""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile("ci", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", max_examples=25, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """The type check first (``test_typecheck.py``: a minute of CPU on a fresh clone), then the tests marked
    ``slow`` (each part keeps its order), so that the two xdist workers end together instead of one running a
    long test alone at the end; ``make test`` still runs them all. (The contact tests no longer share one
    worker: ``make test`` compiles the kernels ahead of time first, which also fills numba's cache, so no
    worker compiles them again.)"""
    items.sort(key=lambda item: (item.path.name != "test_typecheck.py", item.get_closest_marker("slow") is None))
