"""Physically meaningful ranges of the numeric parameters (both ends), checked once at the boundary.

Each range keeps the results finite with margin (no overflow, underflow to zero or division by a
denormal): e.g. ``k_c = 1e308`` overflowed to inf in the energy, ``z~0 = 1e-320`` divided by a
denormal in the exponents.
"""

from __future__ import annotations

import math

import numpy as np

from origami_spring.errors import invalid

__all__ = [
    "CONSTANT_RANGE",
    "FRICTION_RANGE",
    "LENGTH_RANGE_MM",
    "MASS_RANGE_G",
    "MAX_CYCLES",
    "Z0_RANGE",
    "check_count",
    "check_index",
    "check_number",
]

#: Free extension ratio z~0: Table S2 has 0.239 ... 0.385; both ends keep xi = -A1/A2 finite.
Z0_RANGE: tuple[float, float] = (1e-3, 0.999)
#: Model constants k_c (N/mm), k_F and k_B (N/rad): Table S2 has 0.009 ... 4.6; 0 means "no term".
CONSTANT_RANGE: tuple[float, float] = (0.0, 1e6)
#: Crawl cycles: one array operation each; 10^5 cycles take ~1 s (``benchmarks/bench_limits.py``).
MAX_CYCLES = 100_000
#: Masses (projectile, spring), g: a microgram to a tonne.
MASS_RANGE_G: tuple[float, float] = (1e-6, 1e6)
#: Friction coefficient mu, dimensionless. Real surfaces stay below ~10, but ERRATA 13 shows that
#: Fig. 4a's x/z0 ~ 3 needs mu > 10, so the model accepts up to 1e6 (results stay finite).
FRICTION_RANGE: tuple[float, float] = (1e-6, 1e6)
#: Lengths such as a support or a wheel radius, mm (the size range of a design).
LENGTH_RANGE_MM: tuple[float, float] = (1e-3, 1e6)


def check_count(name: str, value: object, lo: int, hi: int, note: str = "") -> int:
    """``value`` as an int in [lo, hi] (no bools, no floats like 2.5), else :class:`InvalidParameterError`
    naming ``name``, the value and the range (``note`` appended to it)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not lo <= int(value) <= hi:
        raise invalid(name, value, f"an integer in [{lo}, {hi}]{note}")
    return int(value)


def check_index(name: str, value: object, count: int, what: str) -> int:
    """``value`` as an int naming one of ``count`` items (``what``: "folded states", "recorded points"), negative
    counting from the end as in Python, else :class:`InvalidParameterError` naming ``name``, the value and the
    range. ``count`` >= 1 (the caller says what an empty sequence means)."""
    return check_count(name, value, -count, count - 1, f" (one of the {count} {what}; negative counts from the end)")


def check_number(name: str, value: object, bounds: tuple[float, float], what: str = "a number") -> float:
    """``value`` as a float in the closed range ``bounds``, else :class:`InvalidParameterError`
    naming ``name``, the value and the range (bools, strings, None, complex and NaN refused)."""
    allowed = f"{what} in [{bounds[0]:g}, {bounds[1]:g}]"
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise invalid(name, value, allowed)
    x = float(value)
    if not (math.isfinite(x) and bounds[0] <= x <= bounds[1]):
        raise invalid(name, value, allowed)
    return x
