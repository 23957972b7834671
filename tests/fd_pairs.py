"""Shared finite-difference check of pairwise contact energies (4 nodes x 3 coordinates per pair)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

PairEnergy = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray | None, np.ndarray | None]]


def check_pair_derivatives(
    energy: PairEnergy,
    x: np.ndarray,
    pairs: np.ndarray,
    stiffness_N_per_mm: float,
    d0_mm: float,
    differenced: PairEnergy | None = None,
) -> None:
    """Analytic (P, 12) gradients and (P, 12, 12) Hessians of ``energy(x)`` against central differences.

    ``energy(x) -> (e, g, h)`` evaluates every pair at node positions x; pair p involves nodes
    ``pairs[p, 0:4]``; ``differenced`` (default ``energy``) is the cheaper call whose energies and
    gradients are differenced (five-point stencil). Central differences err by ~eps^2 kappa/d0 (the barrier's third
    derivative is -2 kappa/d0), which sets an absolute floor on the tolerances.
    """
    fd = energy if differenced is None else differenced
    _, g, h = energy(x)
    assert g is not None and h is not None
    eps = 1e-6
    g_fd, h_fd = np.zeros_like(g), np.zeros_like(h)
    for k in range(12):
        v, i = divmod(k, 3)
        d_e, d_g = [], []
        for step in (eps, 2 * eps):  # five-point stencil: truncation ~eps^4 (thin triangles curve hard)
            xp, xm = x.copy(), x.copy()
            xp[pairs[:, v], i] += step
            xm[pairs[:, v], i] -= step
            ep, gp, _ = fd(xp)
            em, gm, _ = fd(xm)
            assert gp is not None and gm is not None
            d_e.append((ep - em) / (2 * step))
            d_g.append((gp - gm) / (2 * step))
        g_fd[:, k] = (4 * d_e[0] - d_e[1]) / 3
        h_fd[:, :, k] = (4 * d_g[0] - d_g[1]) / 3
    gs = max(float(np.abs(g).max()), 1e-12)
    hs = max(float(np.abs(h).max()), 1e-12)
    floor = 10 * eps**2 * stiffness_N_per_mm / d0_mm
    assert np.abs(g - g_fd).max() <= 1e-5 * gs + floor
    assert np.abs(h - h_fd).max() <= 1e-4 * hs + floor / eps**0.5
    np.testing.assert_allclose(h, h.transpose(0, 2, 1), atol=1e-9 * hs)
