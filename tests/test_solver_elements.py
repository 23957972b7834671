"""Bar and hinge element laws: finite-difference derivatives (of the library's compiled laws and of their numpy
reference, ``element_reference``) and patch tests."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import element_reference
from origami_spring.solver import elements
from origami_spring.solver.elements import BarSet, HingeSet, bar_energy, dihedral_angles, hinge_energy

#: The two formulations of each law the finite-difference tests check: the library's and the numpy reference.
IMPLEMENTATIONS = {"library": elements, "reference": element_reference}

EPS = 1e-6


def _fd_check(energy_fn, x: np.ndarray, grad: np.ndarray, hess: np.ndarray, gtol: float, htol: float) -> None:
    """Central differences of the energy (gradient) and of the analytic gradient (Hessian)."""
    flat = x.ravel()
    g_fd = np.zeros_like(flat)
    h_fd = np.zeros((flat.size, flat.size))
    for d in range(flat.size):
        xp, xm = flat.copy(), flat.copy()
        xp[d] += EPS
        xm[d] -= EPS
        ep, gp = energy_fn(xp.reshape(x.shape))
        em, gm = energy_fn(xm.reshape(x.shape))
        g_fd[d] = (ep - em) / (2 * EPS)
        h_fd[:, d] = (gp - gm) / (2 * EPS)
    scale_g = max(1.0, np.abs(grad).max())
    scale_h = max(1.0, np.abs(hess).max())
    assert np.abs(g_fd - grad).max() <= gtol * scale_g
    assert np.abs(h_fd - hess).max() <= htol * scale_h


coords = st.lists(st.floats(-2.0, 2.0), min_size=12, max_size=12)


def _hinge_set(theta0: float = 2.0, kappa: float = 1.7, length: float = 3.0) -> HingeSet:
    return HingeSet(np.array([[0, 1, 2, 3]]), np.array([theta0]), np.array([length]), np.array([kappa]))


def _nondegenerate(x: np.ndarray) -> bool:
    rij, rkj, rkl = x[0] - x[1], x[2] - x[1], x[2] - x[3]
    return (
        np.linalg.norm(np.cross(rij, rkj)) > 0.3
        and np.linalg.norm(np.cross(rkj, rkl)) > 0.3
        and np.linalg.norm(rkj) > 0.3
    )


@pytest.mark.parametrize("impl", IMPLEMENTATIONS)
@given(values=coords)
def test_hinge_gradient_and_hessian_match_finite_differences_random(impl: str, values: list[float]) -> None:
    law = IMPLEMENTATIONS[impl].hinge_energy
    x = np.asarray(values).reshape(4, 3)
    assume(_nondegenerate(x))
    hs = _hinge_set()
    theta = dihedral_angles(x, hs.nodes)[0]
    assume(min(theta, 2 * np.pi - theta) >= 0.05)  # away from the (0, 2 pi) branch cut: fully folded
    ev = law(x, hs)

    def fn(y: np.ndarray) -> tuple[float, np.ndarray]:
        e = law(y, hs, hessian=False)
        return float(e.energy_mJ[0]), e.gradient[0]

    _fd_check(fn, x, ev.gradient[0], ev.hessian[0], 1e-6, 1e-5)  # type: ignore[index]


@pytest.mark.parametrize("impl", IMPLEMENTATIONS)
@pytest.mark.parametrize("offset", [0.0, 1e-7, -1e-7, 1e-3, -1e-3])
def test_hinge_derivatives_near_and_through_flat(impl: str, offset: float) -> None:
    """theta passes through pi (flat) smoothly; derivatives stay exact there."""
    law = IMPLEMENTATIONS[impl].hinge_energy
    x = np.array([[0.3, 1.0, 0.0], [0.0, 0.0, 0.0], [1.2, 0.1, 0.0], [0.7, -1.1, offset]])
    hs = _hinge_set(theta0=np.pi - 0.2)
    theta = dihedral_angles(x, hs.nodes)
    assert abs(theta[0] - np.pi) < 2e-3
    ev = law(x, hs)

    def fn(y: np.ndarray) -> tuple[float, np.ndarray]:
        e = law(y, hs, hessian=False)
        return float(e.energy_mJ[0]), e.gradient[0]

    _fd_check(fn, x, ev.gradient[0], ev.hessian[0], 1e-6, 1e-5)  # type: ignore[index]


def test_dihedral_sign_past_flat() -> None:
    """Moving the wing l through the plane moves theta continuously from below pi to above pi."""
    base = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, -1.0, 0.0]])
    thetas = []
    for zl in (-0.2, 0.0, 0.2):
        x = base.copy()
        x[3, 2] = zl
        thetas.append(dihedral_angles(x, np.array([[0, 1, 2, 3]]))[0])
    assert thetas[1] == pytest.approx(np.pi)
    assert (thetas[0] - np.pi) * (thetas[2] - np.pi) < 0
    assert abs(thetas[0] - np.pi) == pytest.approx(abs(thetas[2] - np.pi))


@pytest.mark.parametrize("impl", IMPLEMENTATIONS)
@given(values=st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6))
def test_bar_gradient_and_hessian_match_finite_differences(impl: str, values: list[float]) -> None:
    law = IMPLEMENTATIONS[impl].bar_energy
    x = np.asarray(values).reshape(2, 3)
    assume(np.linalg.norm(x[1] - x[0]) >= 0.2)
    bars = BarSet(np.array([[0, 1]]), np.array([1.3]), np.array([50.0]))
    ev = law(x, bars)

    def fn(y: np.ndarray) -> tuple[float, np.ndarray]:
        e = law(y, bars, hessian=False)
        return float(e.energy_mJ[0]), e.gradient[0]

    _fd_check(fn, x, ev.gradient[0], ev.hessian[0], 1e-6, 1e-5)  # type: ignore[index]


def _random_rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def test_rigid_body_motion_gives_zero_force_and_energy() -> None:
    """Rest state = current state: zero energy and force before and after a rigid motion."""
    rng = np.random.default_rng(3)
    x = rng.normal(size=(4, 3))
    bars = BarSet(np.array([[0, 1], [1, 2], [2, 0], [1, 3], [2, 3]]), np.zeros(5), np.full(5, 10.0))
    bars = BarSet(bars.nodes, np.linalg.norm(x[bars.nodes[:, 1]] - x[bars.nodes[:, 0]], axis=1), bars.ea_N)
    nodes = np.array([[0, 1, 2, 3]])
    hs = HingeSet(nodes, dihedral_angles(x, nodes), np.array([1.0]), np.array([2.0]))
    y = x @ _random_rotation(rng).T + rng.normal(size=3)
    for pos in (x, y):
        b, h = bar_energy(pos, bars), hinge_energy(pos, hs)
        assert np.abs(b.energy_mJ).max() < 1e-20 and np.abs(h.energy_mJ).max() < 1e-20
        assert np.abs(b.gradient).max() < 1e-9 and np.abs(h.gradient).max() < 1e-9
    # a rotated, strained element: forces sum to zero and carry no moment
    hs2 = HingeSet(nodes, hs.rest_angle - 0.4, hs.length_mm, hs.stiffness_per_length)
    g = hinge_energy(y, hs2).gradient[0].reshape(4, 3)
    assert np.abs(g.sum(axis=0)).max() < 1e-10
    assert np.abs(np.cross(y, g).sum(axis=0)).max() < 1e-10


def test_single_hinge_closed_form_moment() -> None:
    """Two unit squares folded by theta: the moment about the axis is kappa L (theta - theta0).

    A wing node at distance h from the axis carries a force M / h normal to its panel.
    """
    kappa, length, theta0 = 0.8, 2.0, np.pi
    for theta in (np.pi - 0.7, np.pi + 0.5, 1.0):
        h = 1.5
        xi = np.array([0.5, h, 0.0])
        xl = np.array([0.5, h * np.cos(theta), h * np.sin(theta)])
        x = np.array([xi, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], xl])
        hs = HingeSet(np.array([[0, 1, 2, 3]]), np.array([theta0]), np.array([length]), np.array([kappa]))
        assert dihedral_angles(x, hs.nodes)[0] == pytest.approx(np.mod(theta, 2 * np.pi))
        g = hinge_energy(x, hs).gradient[0].reshape(4, 3)
        moment = kappa * length * (np.mod(theta, 2 * np.pi) - theta0)
        assert np.linalg.norm(g[0]) == pytest.approx(abs(moment) / h)
        assert np.linalg.norm(g[3]) == pytest.approx(abs(moment) / h)
        wing_moment = np.cross(x[0] - x[1], g[0])[0]  # on one panel, about the axis (x)
        assert abs(wing_moment) == pytest.approx(abs(moment))
        assert abs(np.cross(x - x[1], g).sum(axis=0)[0]) < 1e-12  # the two panels balance


def test_strip_under_tension_gives_EA_strain() -> None:
    """A chain of bars pulled by force P stretches each by P L0 / EA (small strain, exact for a bar)."""
    n, l0, ea, p = 5, 2.0, 300.0, 1.5
    nodes = np.stack([np.arange(n), np.arange(1, n + 1)], axis=1)
    bars = BarSet(nodes, np.full(n, l0), np.full(n, ea))
    strain = p / ea
    x = np.zeros((n + 1, 3))
    x[:, 0] = np.arange(n + 1) * l0 * (1 + strain)
    g = bar_energy(x, bars).gradient
    total = np.zeros((n + 1, 3))
    np.add.at(total, nodes[:, 0], g[:, :3])
    np.add.at(total, nodes[:, 1], g[:, 3:])
    assert total[-1, 0] == pytest.approx(p)  # the end reaction equals the applied force
    assert np.abs(total[1:-1]).max() < 1e-12  # interior nodes in equilibrium
