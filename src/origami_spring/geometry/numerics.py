"""Small numerical helpers: complex-step derivatives of z~-functions."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.constants import COMPLEX_STEP

__all__ = ["complex_step"]


def complex_step(fn: Callable[[NDArray[Any]], NDArray[Any]], z: ArrayLike) -> NDArray[np.float64]:
    """Derivative of a real-analytic, complex-safe function by the complex step.

    ``f'(z) = Im f(z + i h) / h`` with ``h = 1e-30``: no subtractive cancellation, accurate to
    round-off (far better than the 1e-8 the mechanics model requires).

    Parameters
    ----------
    fn : callable
        Maps a complex array of z~ values to a complex array of the same leading shape. It must be
        written with complex-safe operations (no ``abs``, ``np.linalg.norm``, comparisons).
    z : (m,) float
        Points, dimensionless.

    Returns
    -------
    (m, ...) float
        ``d fn / d z~`` at each point.
    """
    zc = np.asarray(z, dtype=np.float64) + 1j * COMPLEX_STEP
    return np.asarray(np.imag(fn(zc)) / COMPLEX_STEP, dtype=np.float64)
