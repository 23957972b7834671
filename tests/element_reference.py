"""Numpy reference of the bar and hinge laws (energy, gradient, Hessian), vectorised over elements.

The laws are those of :mod:`origami_spring.solver.elements` (its module docstring has the equations); the solver
evaluates them with the compiled kernels of :mod:`origami_spring.solver.kernels`. The tests check these functions
by central differences and each kernel equal to them to 1e-12 relative.

The Hessian of theta is the exact derivative of the gradient (Liu & Paulino 2017 Eq. 9), formed by the product
rule with the Jacobians of m, n, |r_kj| and the two projection ratios carried along (forward mode by hand); it
equals Liu & Paulino's closed-form blocks (Eq. 10).
"""

from __future__ import annotations

import numpy as np

from origami_spring.solver.elements import BarSet, ElementValues, HingeSet

FloatArray = np.ndarray
IntArray = np.ndarray

_I3 = np.eye(3)
_Z3 = np.zeros((3, 3))
#: d r_ij / d x, d r_kj / d x, d r_kl / d x for the hinge's 12 dofs (i, j, k, l), each (3, 12).
_D_IJ = np.hstack([_I3, -_I3, _Z3, _Z3])
_D_KJ = np.hstack([_Z3, -_I3, _I3, _Z3])
_D_KL = np.hstack([_Z3, _Z3, _I3, -_I3])


def bar_energy(x: FloatArray, bars: BarSet, *, hessian: bool = True) -> ElementValues:
    """Energy U = 1/2 (EA/L0)(L - L0)^2 of every bar at node coordinates ``x`` (N, 3) mm, its gradient
    (B, 6) ordered (x_1, x_2) and, with ``hessian``, its Hessian (B, 6, 6) ``[[K, -K], [-K, K]]``,
    ``K = (EA/L0) [u u^T + (1 - L0/L)(I - u u^T)]``, u the unit axis."""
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
    """Energy U = 1/2 kappa L (theta - theta0)^2 of every hinge at node coordinates ``x`` (N, 3) mm, its
    gradient (H, 12) ``kappa L (theta - theta0) grad theta`` and, with ``hessian``, its Hessian (H, 12, 12)
    ``kappa L (grad theta grad theta^T + (theta - theta0) hess theta)``."""
    theta, g, h = dihedral_gradient_hessian(x, hinges.nodes, hessian=hessian)
    stiff = hinges.stiffness_per_length * hinges.length_mm
    dtheta = theta - hinges.rest_angle
    energy = 0.5 * stiff * dtheta**2
    grad = (stiff * dtheta)[:, None] * g
    hess = None
    if h is not None:
        hess = stiff[:, None, None] * (g[:, :, None] * g[:, None, :] + dtheta[:, None, None] * h)
    return ElementValues(energy, grad, hess)
