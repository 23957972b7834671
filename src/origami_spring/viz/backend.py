"""Matplotlib, loaded on first use with the non-interactive Agg backend (files only, no display).

Every module that draws calls :func:`pyplot` inside the function that draws, so that importing it
(and ``origami-spring shape ...``) does not load matplotlib (~0.5 s).
"""

from __future__ import annotations

from types import ModuleType

__all__ = ["pyplot"]


def pyplot() -> ModuleType:
    """``matplotlib.pyplot`` with the Agg backend selected (imported once, then cached by Python)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
