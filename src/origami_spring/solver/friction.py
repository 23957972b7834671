"""Regularised Coulomb friction on the node-triangle contact pairs, lagged per increment.

Incremental (lagged) friction potential in the manner of Li et al. 2020 (IPC, "Incremental
Potential Contact", ACM TOG 39(4), Sec. 5): at the last converged state each node-triangle pair
with contact force gets an anchor, the material point ``m = sum_i lambda_i x_i`` of the triangle
under the node (barycentric coordinates ``lambda`` frozen), the offset ``d* = p - m``, the unit
normal ``n*`` and the normal force ``N*`` (N, the normal component of the penalty force on the
node). During the increment the slip is the tangential part of the relative motion,

    u = (p - sum_i lambda_i x_i) - d*,     u_t = (I - n* n*^T) u,     s = |u_t|  (mm),

and the friction potential (mJ) is

    D = mu N* f0(s),   f0(s) = -s^3 / (3 eps^2) + s^2 / eps  (s < eps),   s - eps / 3  (s >= eps),

so the friction force ``-dD/du_t = -mu N* f1(s) u_t / s`` grows from zero (stick, stiffness
``2 mu N* / eps``) to the Coulomb limit ``mu N*`` at the slip ``eps`` (:data:`FRICTION_SLIP_MM`);
``f0`` is C2 and convex, its Hessian positive semidefinite. ``D >= 0`` is the work dissipated by
the pair over the increment (the anchors are renewed from the next converged state, dropping what
the regularisation held): :func:`dissipated_work_mJ` sums it along a path. The term has group
``"friction"`` (reported in ``EnergyParts.other_mJ``, which is then the work dissipated in that
increment, not stored energy).

Normal forces and anchors are frozen over an increment (the lag), so the friction limit follows the
contact force with one increment's delay; edge-edge pairs carry no friction.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from origami_spring.solver.contact import ContactLaw, NodeTriangleTerm, PairSet
from origami_spring.solver.terms import node_dofs

__all__ = ["FRICTION_SLIP_MM", "FrictionTerm", "dissipated_work_mJ", "friction_term"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Slip eps (mm) over which the friction force grows from 0 to the Coulomb limit mu N.
FRICTION_SLIP_MM: float = 0.02


@dataclass(frozen=True)
class FrictionTerm:
    """Lagged regularised Coulomb friction of node-triangle pairs (module docstring), group "friction".

    Attributes
    ----------
    pairs : (P, 4) int (node, a, b, c).
    weights : (P, 4) float, (1, -lambda_a, -lambda_b, -lambda_c): u + d* = sum_i weights_i x_i.
    offset_mm : (P, 3) float, d* at the anchor state, mm.
    normal : (P, 3) float, unit normal n* at the anchor state.
    normal_force_N : (P,) float, N* >= 0.
    mu : float, Coulomb coefficient.
    slip_mm : float, eps, mm.
    dofs : (P, 12) int (derived).
    """

    pairs: IntArray
    weights: FloatArray
    offset_mm: FloatArray
    normal: FloatArray
    normal_force_N: FloatArray
    mu: float
    slip_mm: float = FRICTION_SLIP_MM
    group: str = "friction"
    dofs: IntArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        p = np.ascontiguousarray(np.reshape(self.pairs, (-1, 4)), dtype=np.int64)
        object.__setattr__(self, "pairs", p)
        object.__setattr__(self, "dofs", node_dofs(p))

    def evaluate(self, x: FloatArray, order: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        m, eps = self.pairs.shape[0], self.slip_mm
        u = np.einsum("pv,pvi->pi", self.weights, x[self.pairs]) - self.offset_mm
        n = self.normal
        ut = u - np.einsum("pi,pi->p", u, n)[:, None] * n
        s = np.sqrt(np.einsum("pi,pi->p", ut, ut))
        scale = self.mu * self.normal_force_N
        stick = s < eps
        e = scale * np.where(stick, -(s**3) / (3.0 * eps**2) + s**2 / eps, s - eps / 3.0)
        g = np.zeros((m if order >= 1 else 0, 12))
        h = np.zeros((m if order >= 2 else 0, 12, 12))
        if order < 1 or m == 0:
            return e, g, h
        safe = np.where(s > 0.0, s, 1.0)
        phi = np.where(stick, 2.0 / eps - s / eps**2, 1.0 / safe)  # f1(s) / s
        g_u = (scale * phi)[:, None] * ut  # (P, 3)
        w = self.weights
        g[:] = (w[:, :, None] * g_u[:, None, :]).reshape(m, 12)
        if order < 2:
            return e, g, h
        proj = np.eye(3)[None] - n[:, :, None] * n[:, None, :]
        # d(phi)/ds / s: -1 / (eps^2 s) in stick, -1 / s^3 in slip; u_t u_t^T of it vanishes as s -> 0
        dphi = np.where(stick, -1.0 / (eps**2 * safe), -1.0 / safe**3)
        dphi = np.where(s > 0.0, dphi, 0.0)
        h_u = scale[:, None, None] * (phi[:, None, None] * proj + dphi[:, None, None] * ut[:, :, None] * ut[:, None, :])
        h[:] = (
            (w[:, :, None, None, None] * w[:, None, :, None, None] * h_u[:, None, None, :, :])
            .transpose(0, 1, 3, 2, 4)
            .reshape(m, 12, 12)
        )
        return e, g, h


def friction_term(
    nodes: PairSet, law: ContactLaw, x_anchor: FloatArray, mu: float, slip_mm: float = FRICTION_SLIP_MM
) -> FrictionTerm:
    """The friction term of the node-triangle pairs carrying contact force at ``x_anchor`` (N, 3) mm,
    the last converged state (module docstring)."""
    e, g, _ = NodeTriangleTerm(nodes.pairs, nodes.side, law).evaluate(x_anchor, 1)
    live = e > 0.0
    pairs = nodes.pairs[live]
    p, a, b, c = (x_anchor[pairs[:, i]] for i in range(4))
    nvec = np.cross(b - a, c - a)
    nn = np.einsum("pi,pi->p", nvec, nvec)
    r = p - a
    lam_b = np.einsum("pi,pi->p", nvec, np.cross(r, c - a)) / nn
    lam_c = np.einsum("pi,pi->p", nvec, np.cross(b - a, r)) / nn
    lam = np.stack([1.0 - lam_b - lam_c, lam_b, lam_c], axis=1)
    weights = np.concatenate([np.ones((pairs.shape[0], 1)), -lam], axis=1)
    offset = np.einsum("pv,pvi->pi", weights, x_anchor[pairs])
    unit = nvec / np.sqrt(nn)[:, None]
    force = np.abs(np.einsum("pi,pi->p", g[live, 0:3], unit))
    return FrictionTerm(pairs, weights, offset, unit, force, float(mu), slip_mm)


def dissipated_work_mJ(energy_other_mJ: FloatArray) -> FloatArray:
    """Cumulative friction work (m,) mJ along a path from the per-increment ``EnergyParts.other_mJ``
    (the friction potential at each converged point, module docstring); 0 at the free state."""
    w = np.asarray(energy_other_mJ, dtype=float).copy()
    w[0] = 0.0
    return np.cumsum(w)
