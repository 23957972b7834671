"""Bar and hinge element laws: energy, gradient and Hessian, analytic and vectorised.

One law per element type, lifted to every element at once by gathering node coordinates with an
index array (the jax-md ``smap.bond`` idea: ``Ra = R[bonds[:, 0]]``). Units: mm, N, N mm = mJ.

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

The Hessian of theta is the exact derivative of these expressions, formed by the product rule with
the Jacobians of m, n, |r_kj| and the two projection ratios carried along (forward mode by hand);
it equals Liu & Paulino's closed-form blocks (Eq. 10) and is checked against finite differences in
the tests.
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
    "dihedral_gradient_hessian",
    "hinge_energy",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

_I3 = np.eye(3)
_Z3 = np.zeros((3, 3))
#: d r_ij / d x, d r_kj / d x, d r_kl / d x for the hinge's 12 dofs (i, j, k, l), each (3, 12).
_D_IJ = np.hstack([_I3, -_I3, _Z3, _Z3])
_D_KJ = np.hstack([_Z3, -_I3, _I3, _Z3])
_D_KL = np.hstack([_Z3, _Z3, _I3, -_I3])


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
    d = x[bars.nodes[:, 1]] - x[bars.nodes[:, 0]]
    return np.asarray(np.sqrt(np.einsum("bi,bi->b", d, d)))


def bar_energy(x: FloatArray, bars: BarSet, *, hessian: bool = True) -> ElementValues:
    """Energy U = 1/2 (EA/L0)(L - L0)^2 of every bar, its gradient and Hessian.

    Parameters
    ----------
    x : (N, 3) float, node coordinates, mm.
    bars : BarSet
    hessian : bool, whether to form the (B, 6, 6) Hessians.

    Returns
    -------
    ElementValues with gradient (B, 6) ordered (x_1, x_2) and Hessian
    ``[[K, -K], [-K, K]]``, ``K = (EA/L0) [u u^T + (1 - L0/L)(I - u u^T)]``, u the unit axis.
    """
    d = x[bars.nodes[:, 1]] - x[bars.nodes[:, 0]]
    length = np.sqrt(np.einsum("bi,bi->b", d, d))
    u = d / length[:, None]
    stiff = bars.ea_N / bars.rest_length_mm
    stretch = length - bars.rest_length_mm
    energy = 0.5 * stiff * stretch**2
    f = (stiff * stretch)[:, None] * u
    grad = np.concatenate([-f, f], axis=1)
    hess = None
    if hessian:
        uu = u[:, :, None] * u[:, None, :]
        ratio = (stretch / length)[:, None, None]
        block = stiff[:, None, None] * (uu + ratio * (_I3[None] - uu))
        hess = np.block([[block, -block], [-block, block]])
    return ElementValues(energy, grad, hess)


def _skew(v: FloatArray) -> FloatArray:
    """(..., 3, 3) cross-product matrices: skew(a) b = a x b."""
    s = np.zeros((*v.shape[:-1], 3, 3))
    s[..., 0, 1], s[..., 0, 2] = -v[..., 2], v[..., 1]
    s[..., 1, 0], s[..., 1, 2] = v[..., 2], -v[..., 0]
    s[..., 2, 0], s[..., 2, 1] = -v[..., 1], v[..., 0]
    return s


def dihedral_angles(x: FloatArray, nodes: IntArray) -> FloatArray:
    """(H,) float, rad in [0, 2 pi): dihedral angle of each hinge (i, j, k, l); pi when flat.

    ``theta = atan2((m . r_kl) |r_kj|, m . n) mod 2 pi`` (Liu & Paulino 2017, Eq. 3 in atan2 form,
    accurate at and through flat where the arccos form loses half its digits).
    """
    return dihedral_gradient_hessian(x, nodes, hessian=False)[0]


def dihedral_gradient_hessian(
    x: FloatArray, nodes: IntArray, *, hessian: bool = True
) -> tuple[FloatArray, FloatArray, FloatArray | None]:
    """theta (H,), d theta/dx (H, 12) and d^2 theta/dx^2 (H, 12, 12) of every hinge.

    Dofs are ordered (x_i, x_j, x_k, x_l), three each. Formulas in the module docstring.
    """
    xi, xj, xk, xl = (x[nodes[:, c]] for c in range(4))
    rij, rkj, rkl = xi - xj, xk - xj, xk - xl
    m = np.cross(rij, rkj)
    n = np.cross(rkj, rkl)
    mm = np.einsum("hi,hi->h", m, m)
    nn = np.einsum("hi,hi->h", n, n)
    c2 = np.einsum("hi,hi->h", rkj, rkj)
    c = np.sqrt(c2)
    theta = np.mod(np.arctan2(np.einsum("hi,hi->h", m, rkl) * c, np.einsum("hi,hi->h", m, n)), 2.0 * np.pi)
    gi = (c / mm)[:, None] * m
    gl = -(c / nn)[:, None] * n
    pij = np.einsum("hi,hi->h", rij, rkj)
    pkl = np.einsum("hi,hi->h", rkl, rkj)
    a = pij / c2
    b = pkl / c2
    gj = (a - 1.0)[:, None] * gi - b[:, None] * gl
    gk = (b - 1.0)[:, None] * gl - a[:, None] * gi
    grad = np.concatenate([gi, gj, gk, gl], axis=1)
    if not hessian:
        return theta, grad, None
    # Jacobians with respect to the 12 dofs
    dm = _skew(rij) @ _D_KJ - _skew(rkj) @ _D_IJ  # (H, 3, 12)
    dn = _skew(rkj) @ _D_KL - _skew(rkl) @ _D_KJ
    dc = (rkj / c[:, None]) @ _D_KJ  # (H, 12)
    dmm = 2.0 * np.einsum("hi,hij->hj", m, dm)
    dnn = 2.0 * np.einsum("hi,hij->hj", n, dn)
    dc2 = 2.0 * (rkj @ _D_KJ)
    dgi = m[:, :, None] * (dc / mm[:, None] - (c / mm**2)[:, None] * dmm)[:, None, :] + (c / mm)[:, None, None] * dm
    dgl = -(n[:, :, None] * (dc / nn[:, None] - (c / nn**2)[:, None] * dnn)[:, None, :] + (c / nn)[:, None, None] * dn)
    dpij = rkj @ _D_IJ + rij @ _D_KJ
    dpkl = rkj @ _D_KL + rkl @ _D_KJ
    da = dpij / c2[:, None] - (pij / c2**2)[:, None] * dc2
    db = dpkl / c2[:, None] - (pkl / c2**2)[:, None] * dc2
    dgj = (
        gi[:, :, None] * da[:, None, :]
        + (a - 1.0)[:, None, None] * dgi
        - gl[:, :, None] * db[:, None, :]
        - b[:, None, None] * dgl
    )
    dgk = (
        gl[:, :, None] * db[:, None, :]
        + (b - 1.0)[:, None, None] * dgl
        - gi[:, :, None] * da[:, None, :]
        - a[:, None, None] * dgi
    )
    hess = np.concatenate([dgi, dgj, dgk, dgl], axis=1)
    hess = 0.5 * (hess + np.swapaxes(hess, 1, 2))
    return theta, grad, hess


def hinge_energy(x: FloatArray, hinges: HingeSet, *, hessian: bool = True) -> ElementValues:
    """Energy U = 1/2 kappa L (theta - theta0)^2 of every hinge, its gradient and Hessian.

    Parameters
    ----------
    x : (N, 3) float, node coordinates, mm.
    hinges : HingeSet
    hessian : bool, whether to form the (H, 12, 12) Hessians.

    Returns
    -------
    ElementValues: gradient ``kappa L (theta - theta0) grad theta``, Hessian
    ``kappa L (grad theta grad theta^T + (theta - theta0) hess theta)``.
    """
    theta, g, h = dihedral_gradient_hessian(x, hinges.nodes, hessian=hessian)
    stiff = hinges.stiffness_per_length * hinges.length_mm
    dtheta = theta - hinges.rest_angle
    energy = 0.5 * stiff * dtheta**2
    grad = (stiff * dtheta)[:, None] * g
    hess = None
    if h is not None:
        hess = stiff[:, None, None] * (g[:, :, None] * g[:, None, :] + dtheta[:, None, None] * h)
    return ElementValues(energy, grad, hess)
