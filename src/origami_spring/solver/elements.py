"""Bar and hinge element laws: energy, gradient and Hessian of every element at once (compiled kernels).

One law per element type, evaluated for every element of a set by the kernels of :mod:`.kernels` (energy,
gradient, Hessian); their numpy formulation is the tests' reference (``tests/element_reference.py``, checked by
finite differences, each kernel equal to it to 1e-12 relative). Units: mm, N, N mm = mJ.

Bar (axial truss, Filipov et al. 2017 Eq. 1; Liu & Paulino 2017 "MERLIN")::

    U = 1/2 (EA / L0) (L - L0)^2,   L = |x_2 - x_1|

Hinge (rotational spring about the edge j-k between the triangles (i, j, k) and (j, k, l); Liu &
Paulino 2017, "Nonlinear mechanics of non-rigid origami: an efficient computational approach",
Proc. R. Soc. A 473, Eqs. 3-9)::

    U = 1/2 kappa L (theta - theta0)^2

with ``kappa`` the stiffness per unit length (N mm / rad / mm), L the hinge's rest length and the
dihedral angle theta in (0, 2 pi), pi when flat, computed robustly through flat and past it::

    r_ij = x_i - x_j, r_kj = x_k - x_j, r_kl = x_k - x_l
    m = r_ij x r_kj, n = r_kj x r_kl
    theta = atan2((m . r_kl) |r_kj|, m . n)  mod 2 pi            (= eta arccos(m.n/|m||n|))

Gradient (Liu & Paulino 2017 Eq. 9)::

    d theta/d x_i =  |r_kj| / |m|^2 m
    d theta/d x_l = -|r_kj| / |n|^2 n
    d theta/d x_j = (r_ij.r_kj/|r_kj|^2 - 1) d theta/d x_i - (r_kl.r_kj/|r_kj|^2) d theta/d x_l
    d theta/d x_k = (r_kl.r_kj/|r_kj|^2 - 1) d theta/d x_l - (r_ij.r_kj/|r_kj|^2) d theta/d x_i

The Hessian of theta is the exact derivative of these expressions (the product rule, forward mode by
hand); it equals Liu & Paulino's closed-form blocks (Eq. 10).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "BarSet",
    "ElementValues",
    "HingeSet",
    "bar_energy",
    "bar_lengths",
    "dihedral_angles",
    "hinge_energy",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class BarSet:
    """Axial bars.

    Attributes
    ----------
    nodes : (B, 2) int, node ids.
    rest_length_mm : (B,) float, L0, mm.
    ea_N : (B,) float, axial rigidity E A, N.
    """

    nodes: IntArray
    rest_length_mm: FloatArray
    ea_N: FloatArray


@dataclass(frozen=True)
class HingeSet:
    """Rotational springs.

    Attributes
    ----------
    nodes : (H, 4) int, node ids (i, j, k, l); the axis is j-k, i and l the two wings.
    rest_angle : (H,) float, theta0, rad in (0, 2 pi); pi is flat.
    length_mm : (H,) float, the hinge's rest length L, mm.
    stiffness_per_length : (H,) float, kappa, N mm / rad / mm (= N / rad).
    """

    nodes: IntArray
    rest_angle: FloatArray
    length_mm: FloatArray
    stiffness_per_length: FloatArray


@dataclass(frozen=True)
class ElementValues:
    """Per-element energy, gradient and (optionally) Hessian.

    Attributes
    ----------
    energy_mJ : (N,) float, N mm = mJ.
    gradient : (N, d) float, N; d = 6 for bars (x_1, x_2), 12 for hinges (i, j, k, l).
    hessian : (N, d, d) float, N/mm, or ``None`` when not requested.
    """

    energy_mJ: FloatArray
    gradient: FloatArray
    hessian: FloatArray | None


def bar_lengths(x: FloatArray, bars: BarSet) -> FloatArray:
    """(B,) float, mm: current bar lengths for node coordinates ``x`` (N, 3) mm."""
    return np.asarray(np.linalg.norm(x[bars.nodes[:, 1]] - x[bars.nodes[:, 0]], axis=1))


def bar_energy(x: FloatArray, bars: BarSet, *, hessian: bool = True) -> ElementValues:
    """Energy U = 1/2 (EA/L0)(L - L0)^2 of every bar at node coordinates ``x`` (N, 3) mm, its gradient
    (B, 6) ordered (x_1, x_2) and, with ``hessian``, its Hessian (B, 6, 6) ``[[K, -K], [-K, K]]``,
    ``K = (EA/L0) [u u^T + (1 - L0/L)(I - u u^T)]``, u the unit axis (:class:`.terms.BarTerm`'s kernel)."""
    from origami_spring.solver.terms import BarTerm  # the compiled kernels load with the first evaluation

    e, g, h = BarTerm.of(bars).evaluate(x, 2 if hessian else 1)
    return ElementValues(e, g, h if hessian else None)


def dihedral_angles(x: FloatArray, nodes: IntArray) -> FloatArray:
    """(H,) float, rad in [0, 2 pi): dihedral angle of each hinge (i, j, k, l); pi when flat.

    ``theta = atan2((m . r_kl) |r_kj|, m . n) mod 2 pi`` (Liu & Paulino 2017, Eq. 3 in atan2 form,
    accurate at and through flat where the arccos form loses half its digits).
    """
    xi, xj, xk, xl = (x[nodes[:, c]] for c in range(4))
    rij, rkj, rkl = xi - xj, xk - xj, xk - xl
    m, n = np.cross(rij, rkj), np.cross(rkj, rkl)
    c = np.sqrt(np.einsum("hi,hi->h", rkj, rkj))
    return np.asarray(np.mod(np.arctan2(np.einsum("hi,hi->h", m, rkl) * c, np.einsum("hi,hi->h", m, n)), 2.0 * np.pi))


def hinge_energy(x: FloatArray, hinges: HingeSet, *, hessian: bool = True) -> ElementValues:
    """Energy U = 1/2 kappa L (theta - theta0)^2 of every hinge at node coordinates ``x`` (N, 3) mm, its
    gradient (H, 12) ``kappa L (theta - theta0) grad theta`` and, with ``hessian``, its Hessian (H, 12, 12)
    ``kappa L (grad theta grad theta^T + (theta - theta0) hess theta)`` (:class:`.terms.HingeTerm`'s kernel)."""
    from origami_spring.solver.terms import HingeTerm  # the compiled kernels load with the first evaluation

    term = HingeTerm(hinges.nodes, hinges.rest_angle, hinges.stiffness_per_length * hinges.length_mm)
    e, g, h = term.evaluate(x, 2 if hessian else 1)
    return ElementValues(e, g, h if hessian else None)
