"""The origami spring crawler (paper Fig. 5, Fig. S12).

Each cycle (paper, "Origami spring crawler"): one motor stretches the spring from its free state to
the target extension ratio (z~ = 0.8) with the **tail** fixed, so the head moves forward; then the
other motor lets the spring recover to its free state with the **head** fixed, so the tail follows.
Body length is the spring's extension ``L(z~)`` in the chosen description (``paper``: Eq. 5,
``lambda l_f z~``; ``geometric``: the vertex lattice, ERRATA 6).

Elastic recovery (Fig. 5a): after each stretch the free extension may drift. With recovery ratio
``rho`` (1 = perfect recovery) the free extension after stretch i is::

    f_{i+1} = z_t - rho (z_t - f_i)

so ``rho`` is the fraction of the stretch that is recovered. It can be given or fitted to measured
free extensions (:func:`fit_recovery_ratio`). With ``rho = 1`` every cycle advances head, tail and
centre by ``L(z_t) - L(f_0)``.

The energy per cycle is the work to stretch from the current free state to the target,
``energy_mJ(design, params, f_i, z_t, description)`` of the mechanics model (Eqs. 6-8).

Cliff crossing (Fig. 5c, step by step): two bounds on the largest gap G, both in mm and in units
of the free body length ``L0 = L(f_0)``, with a support length ``s`` needed on each ledge:

* reach: the stretched body must span the gap and rest on both ledges, ``G <= L(z_t) - 2 s``;
* balance (no external support, mass spread uniformly along the body): while the head hangs over
  the gap the body's midpoint must stay above the near ledge; starting with the head at the edge,
  ``G <= min(L(z_t), 2 L0) - L0 - s``. Recovery with the head on the far ledge is the mirror image.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import Description, check_description, check_z, kinematics
from origami_spring.mechanics import MechanicsParams
from origami_spring.mechanics.model import reduced_energy
from origami_spring.ranges import LENGTH_RANGE_MM, MAX_CYCLES, check_count, check_number

__all__ = [
    "MAX_CYCLES",
    "CliffCrossing",
    "CrawlResult",
    "Description",
    "body_length_mm",
    "cliff_crossing",
    "crawl",
    "fit_recovery_ratio",
    "free_extensions",
]

FloatArray = NDArray[np.float64]


def body_length_mm(design: Design, z: ArrayLike, description: Description = "paper") -> FloatArray:
    """Body length L(z~) of the spring, mm, shape (m,): Eq. 5 (``paper``) or the lattice rise (``geometric``)."""
    return kinematics(design, z).length_mm(description)


def free_extensions(z_free0: float, target_z: float, cycles: int, recovery_ratio: float) -> FloatArray:
    """Free extension ratio before each cycle and after the last, shape (cycles + 1,).

    ``f_0 = z_free0``, ``f_{i+1} = target_z - recovery_ratio (target_z - f_i)``.
    """
    check_count("cycles", cycles, 1, MAX_CYCLES)
    if not (math.isfinite(recovery_ratio) and 0.0 <= recovery_ratio <= 1.0):
        raise invalid("recovery_ratio", recovery_ratio, "a number in [0, 1] (1 = perfect recovery)")
    f0 = float(check_z(z_free0, "z_free")[0])
    zt = float(check_z(target_z, "target_z")[0])
    if not zt > f0:
        raise invalid("target_z", target_z, f"a stretch beyond the free extension z~0 = {f0:.4g}, below 1")
    i = np.arange(cycles + 1)
    return np.asarray(zt - (zt - f0) * recovery_ratio**i, dtype=np.float64)


def fit_recovery_ratio(measured_free_z: ArrayLike, target_z: float) -> float:
    """Least-squares recovery ratio from measured free extensions f_0, f_1, ... (Fig. 5a).

    Fits ``(z_t - f_{i+1}) = rho (z_t - f_i)`` through the origin: ``rho = sum d_i d_{i+1} / sum d_i^2``,
    clipped to [0, 1]. Needs at least two values, all below ``target_z``.
    """
    f = check_z(measured_free_z, "measured_free_z")
    zt = float(check_z(target_z, "target_z")[0])
    if f.size < 2:
        raise invalid("measured_free_z", f.tolist(), "at least two free extensions, in cycle order")
    if np.any(f >= zt):
        raise invalid("measured_free_z", f.tolist(), f"free extensions below the target z~ = {zt}")
    d = zt - f
    rho = float(np.dot(d[:-1], d[1:]) / np.dot(d[:-1], d[:-1]))
    return min(max(rho, 0.0), 1.0)


@dataclass(frozen=True)
class CrawlResult:
    """A crawl of N cycles. Positions are along the crawl direction, mm; tail starts at 0.

    Attributes
    ----------
    design : Design
    description : 'paper' or 'geometric', the length description used.
    target_z : z~ reached by each stretch.
    recovery_ratio : rho.
    free_z : (N+1,) free extension ratio before each cycle (and after the last).
    z0_mm : free body length at the start L(f_0), mm (the z0 of Fig. 5b's u/z0).
    stretched_length_mm : L(target_z), mm.
    cycle : (N+1,) 0 ... N.
    head_mm, tail_mm, centre_mm : (N+1,) positions after each full cycle (index 0 = start), mm.
    phase_time : (2N+1,) half-cycle counter 0, 0.5, 1, ... (stretch ends at i + 0.5).
    phase_head_mm, phase_tail_mm, phase_centre_mm : (2N+1,) positions at every half cycle, mm.
    step_mm : (N,) centre displacement in each cycle, mm.
    energy_per_cycle_mJ : (N,) stretch work per cycle from the mechanics model, mJ, or None when
        the mechanics parameters were not supplied.
    """

    design: Design
    description: Description
    target_z: float
    recovery_ratio: float
    free_z: FloatArray
    z0_mm: float
    stretched_length_mm: float
    cycle: NDArray[np.int64]
    head_mm: FloatArray
    tail_mm: FloatArray
    centre_mm: FloatArray
    phase_time: FloatArray
    phase_head_mm: FloatArray
    phase_tail_mm: FloatArray
    phase_centre_mm: FloatArray
    step_mm: FloatArray
    energy_per_cycle_mJ: FloatArray | None

    @property
    def u_over_z0(self) -> dict[str, FloatArray]:
        """Displacement u / z0 of head, tail and centre after each cycle (Fig. 5b), (N+1,) each."""
        ends = (("head", self.head_mm), ("tail", self.tail_mm), ("centre", self.centre_mm))
        return {name: (x - x[0]) / self.z0_mm for name, x in ends}

    def to_record(self) -> dict[str, Any]:
        """JSON-ready dict (the ``crawl --json`` output)."""
        u = self.u_over_z0
        return {
            "type": self.design.name,
            "r0_mm": self.design.r0_mm,
            "side_mm": self.design.side_mm,
            "cells": self.design.cells,
            "description": self.description,
            "target_z": self.target_z,
            "recovery_ratio": self.recovery_ratio,
            "z0_mm": self.z0_mm,
            "stretched_length_mm": self.stretched_length_mm,
            **{name: getattr(self, name).tolist() for name in ("free_z", "cycle", "head_mm", "tail_mm", "centre_mm")},
            "u_over_z0": {k: v.tolist() for k, v in u.items()},
            "step_mm": self.step_mm.tolist(),
            "distance_mm": float(self.centre_mm[-1] - self.centre_mm[0]),
            "energy_per_cycle_mJ": None if self.energy_per_cycle_mJ is None else self.energy_per_cycle_mJ.tolist(),
            "energy_source": None
            if self.energy_per_cycle_mJ is None
            else "stretch work f_i -> target, mechanics energy_mJ (Eqs. 6-8, Table S2 presets)",
        }


def crawl(
    design: Design,
    *,
    z_free: float,
    cycles: int = 5,
    target_z: float = 0.8,
    recovery_ratio: float = 1.0,
    description: Description = "paper",
    params: MechanicsParams | None = None,
) -> CrawlResult:
    """Simulate N = ``cycles`` >= 1 crawl cycles (Fig. 5b) from the free extension ratio ``z_free``.

    Each stretch reaches ``target_z`` (0.8 in the paper, above ``z_free``); ``recovery_ratio`` is
    rho in [0, 1] (module docstring); lengths in one ``description``, never mixed. With ``params``
    the stretch work per cycle (``energy_per_cycle_mJ``) comes from the mechanics model.
    """
    desc = check_description(description)
    free = free_extensions(z_free, target_z, cycles, recovery_ratio)
    lengths = body_length_mm(design, free, desc)
    l_t = float(body_length_mm(design, target_z, desc)[0])
    n = cycles
    head, tail = np.empty(n + 1), np.empty(n + 1)
    head[0], tail[0] = lengths[0], 0.0
    for i in range(n):  # stretch with the tail fixed, then recover to the free length with the head fixed
        head[i + 1] = tail[i] + l_t
        tail[i + 1] = head[i + 1] - lengths[i + 1]
    ph_head, ph_tail = np.repeat(head, 2)[1:], np.repeat(tail, 2)[:-1]  # after half cycle i + 1/2 the head has moved
    ph_centre = 0.5 * (ph_head + ph_tail)
    centre = ph_centre[::2]
    energy: FloatArray | None = None
    if params is not None:
        # work f_i -> target = 2 a n n_pr [E~(target) - E~(f_i)]: one array operation over the cycles
        e = reduced_energy(design, params, np.append(free[:-1], float(target_z)), desc)
        energy = np.asarray((e[-1] - e[:-1]) * design.primary_crease_length_mm, dtype=np.float64)
    return CrawlResult(
        design=design,
        description=desc,
        target_z=float(target_z),
        recovery_ratio=float(recovery_ratio),
        free_z=free,
        z0_mm=float(lengths[0]),
        stretched_length_mm=l_t,
        cycle=np.arange(n + 1),
        head_mm=head,
        tail_mm=tail,
        centre_mm=centre,
        phase_time=np.arange(2 * n + 1) / 2.0,
        phase_head_mm=ph_head,
        phase_tail_mm=ph_tail,
        phase_centre_mm=ph_centre,
        step_mm=np.diff(centre),
        energy_per_cycle_mJ=energy,
    )


@dataclass(frozen=True)
class CliffCrossing:
    """Largest gap a step-by-step crawl can bridge (Fig. 5c); lengths mm, ratios in units of L0.

    Attributes
    ----------
    body_length_mm : free body length L0, mm.
    stretched_length_mm : L(target_z), mm.
    support_mm : length needed on each ledge, mm.
    gap_reach_mm, gap_balance_mm : the two bounds (module docstring), mm (>= 0).
    gap_reach_ratio, gap_balance_ratio : the same over L0.
    """

    body_length_mm: float
    stretched_length_mm: float
    support_mm: float
    gap_reach_mm: float
    gap_balance_mm: float

    @property
    def gap_reach_ratio(self) -> float:
        return self.gap_reach_mm / self.body_length_mm

    @property
    def gap_balance_ratio(self) -> float:
        return self.gap_balance_mm / self.body_length_mm

    def to_record(self) -> dict[str, float]:
        return {
            "body_length_mm": self.body_length_mm,
            "stretched_length_mm": self.stretched_length_mm,
            "support_mm": self.support_mm,
            "gap_reach_mm": self.gap_reach_mm,
            "gap_reach_over_body_length": self.gap_reach_ratio,
            "gap_balance_mm": self.gap_balance_mm,
            "gap_balance_over_body_length": self.gap_balance_ratio,
        }


def cliff_crossing(
    design: Design,
    *,
    z_free: float,
    target_z: float = 0.8,
    support_mm: float = 0.0,
    description: Description = "paper",
) -> CliffCrossing:
    """Bounds on the largest gap bridged step by step, given the body length reached at ``target_z``."""
    check_number("support", support_mm, (0.0, LENGTH_RANGE_MM[1]), "a length in mm")
    free_extensions(z_free, target_z, 1, 1.0)  # validates z_free < target_z
    l0 = float(body_length_mm(design, z_free, description)[0])
    lt = float(body_length_mm(design, target_z, description)[0])
    reach = max(lt - 2.0 * support_mm, 0.0)
    balance = max(min(lt, 2.0 * l0) - l0 - support_mm, 0.0)
    return CliffCrossing(l0, lt, float(support_mm), reach, balance)
