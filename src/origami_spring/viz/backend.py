"""Matplotlib, loaded on first use with the non-interactive Agg backend (files only, no display).

Every module that draws calls :func:`pyplot` inside the function that draws, so that importing it
(and ``origami-spring shape ...``) does not load matplotlib (~0.5 s).
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

from origami_spring.io import atomic_path, check_output_path

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["pyplot", "save_figure"]


def pyplot() -> ModuleType:
    """``matplotlib.pyplot`` with the Agg backend selected (imported once, then cached by Python)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Figure, path: str | Path, dpi: int = 150) -> Path:
    """Save a figure atomically (format from the suffix: .png, .pdf, .svg) and close it, also when saving fails.
    The figure is laid out already (``fig.tight_layout()`` or ``fig.subplots_adjust``), so it is saved at its
    own size: a tight bounding box would lay it out a second time (about a tenth of the saving time) to trim a
    few pixels of margin."""
    p = check_output_path(path, (".png", ".pdf", ".svg"))
    try:
        with atomic_path(p) as tmp:
            fig.savefig(tmp, dpi=dpi, format=p.suffix.lstrip(".").lower())
    finally:
        pyplot().close(fig)
    return p
