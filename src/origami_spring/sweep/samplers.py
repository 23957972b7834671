"""Samplers: the design table of a sweep (grid, random, Latin hypercube), deterministic from the seed.

A design table holds one row per design: ``type`` (name), ``size`` (r0 or side, mm, as the spec
says), ``cells`` and ``material`` (name). The same spec and seed always give the same table, so a
resumed sweep evaluates exactly the designs of the interrupted one.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_spring.sweep.spec import Parameter, SweepSpec

__all__ = ["DesignTable", "sample"]


@dataclass(frozen=True)
class DesignTable:
    """Designs of a sweep, (D,) arrays.

    Attributes
    ----------
    types : (D,) str, type names (IOS-4, RIOS-6, ...).
    size_mm : (D,) float, r0 or side (``size_name``), mm.
    cells : (D,) int.
    materials : (D,) str, material names.
    size_name : "r0_mm" | "side_mm".
    first_id : int, design id of the first row (rows of a slice keep their ids).
    """

    types: NDArray[np.str_]
    size_mm: NDArray[np.float64]
    cells: NDArray[np.int64]
    materials: NDArray[np.str_]
    size_name: str
    first_id: int = 0

    def __len__(self) -> int:
        return int(self.types.shape[0])

    @property
    def ids(self) -> NDArray[np.int64]:
        """(D,) design ids."""
        return np.arange(self.first_id, self.first_id + len(self), dtype=np.int64)

    def slice(self, start: int, stop: int) -> DesignTable:
        """Rows [start, stop) with their ids."""
        return DesignTable(
            self.types[start:stop],
            self.size_mm[start:stop],
            self.cells[start:stop],
            self.materials[start:stop],
            self.size_name,
            self.first_id + start,
        )


def _grid_values(p: Parameter) -> list[object]:
    if p.values is not None:
        return list(p.values)
    assert p.interval is not None and p.interval.count is not None
    iv = p.interval
    if iv.count == 1:
        return [int(iv.lo) if p.integer else iv.lo]
    pts = np.linspace(iv.lo, iv.hi, iv.count or 1)
    if p.integer:
        return [int(v) for v in np.unique(np.round(pts).astype(np.int64))]
    return [float(v) for v in pts]


def _draw(p: Parameter, u: NDArray[np.float64]) -> NDArray[np.float64] | NDArray[np.object_]:
    """Map uniforms u in [0, 1) to values of ``p`` (inverse CDF: stratification is kept)."""
    if p.values is not None:
        idx = np.minimum((u * len(p.values)).astype(np.int64), len(p.values) - 1)
        return np.asarray(p.values, dtype=object)[idx]
    assert p.interval is not None
    lo, hi = p.interval.lo, p.interval.hi
    if p.integer:
        n = int(hi - lo + 1)
        return (lo + np.minimum((u * n).astype(np.int64), n - 1)).astype(np.float64)
    return lo + u * (hi - lo)


def sample(spec: SweepSpec) -> DesignTable:
    """The design table of ``spec``: the full grid, or ``samples`` random / Latin-hypercube draws.

    Grid order is type, size, cells, material (the last varies fastest). LHS: each parameter's
    [0, 1) range is cut into ``samples`` strata, one draw per stratum, strata permuted
    independently per parameter (seeded ``numpy.random.default_rng(seed)``).
    """
    params = (spec.types, spec.size, spec.cells, spec.materials)
    t: Any
    s: Any
    c: Any
    m: Any
    if spec.sampler == "grid":
        rows = list(itertools.product(*(_grid_values(p) for p in params)))
        cols = list(zip(*rows, strict=True))
        t, s, c, m = cols
    else:
        assert spec.samples is not None
        rng = np.random.default_rng(spec.seed)
        n = spec.samples
        if spec.sampler == "random":
            us = [rng.random(n) for _ in params]
        else:
            us = [(rng.permutation(n) + rng.random(n)) / n for _ in params]
        t, s, c, m = (_draw(p, u) for p, u in zip(params, us, strict=True))
    return DesignTable(
        types=np.asarray(t, dtype=str),
        size_mm=np.asarray(s, dtype=np.float64),
        cells=np.asarray(c, dtype=np.float64).astype(np.int64),
        materials=np.asarray(m, dtype=str),
        size_name=spec.size_name,
    )
