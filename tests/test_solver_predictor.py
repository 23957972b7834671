"""The displacement-control predictor (path tangent, quadratic extrapolation): fewer Newton iterations per
increment on the same path, and every recorded point a stable equilibrium."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_spring import Design
from origami_spring.solver import SolverOptions, negative_pivots, simulate, supports
from origami_spring.solver.model import build_model
from origami_spring.solver.trace import AXIAL_RADIUS_RATIO, PathProblem, cylindrical_combination, extrapolate

#: Force (N) and twist (rad) at end displacements (mm) of the 12-increment paths of the previous (secant)
#: predictor: the same equilibria to the residual tolerance. The free spring's twist is fixed only to
#: ~1e-5 rad by it: the Cartesian and cylindrical predictors converge to twists 1.5e-6 rad apart at 6 mm
#: even with a residual tolerance of 1e-10 N, their forces 3e-10 N apart.
SECANT_PATH = {
    ("IOS-4", 24.0): (
        (6.0, 12.0, 18.0, 24.0),
        (0.401239197, 1.020673771, 2.350570238, 11.610301825),
        (0.15792962, 0.487191964, 1.066036294, 2.099887727),
    ),
    ("RIOS-4", 20.0): (
        (5.0, 10.0, 15.0, 20.0),
        (0.490787152, 1.248278768, 2.80089851, 9.451705806),
        (0.187656497, 0.499140892, 0.994553367, 1.797094847),
    ),
}


@pytest.fixture(scope="module", params=sorted(SECANT_PATH))
def smooth_path(request):  # type: ignore[no-untyped-def]
    name, stretch = request.param
    model = build_model(Design.from_type(name, r0_mm=10.0, cells=2))
    return request.param, simulate(model, stretch, SolverOptions(steps=12))


def test_newton_iterations_per_increment_bounded_on_a_small_spring(smooth_path) -> None:  # type: ignore[no-untyped-def]
    _, r = smooth_path
    its = np.array([i.iterations for i in r.increments[1:]])
    assert r.complete and r.cuts == 0
    # the secant predictor took 7.1-7.3 per increment on these paths, up to 17
    assert its.mean() <= 5.5 and its.max() <= 12


def test_the_path_is_the_secant_predictors_path(smooth_path) -> None:  # type: ignore[no-untyped-def]
    key, r = smooth_path
    stretches, forces, twists = SECANT_PATH[key]
    at = {round(i.stretch_mm, 9): i for i in r.increments}
    for s, f, tw in zip(stretches, forces, twists, strict=True):
        assert abs(at[s].force_N - f) <= 1e-6 and abs(at[s].twist_rad - tw) <= 5e-5


@pytest.mark.slow
def test_every_point_past_the_snap_throughs_is_a_stable_equilibrium() -> None:
    # IOS-4 n=2 to 38 mm: the secant predictor converged to saddles (one negative pivot) after the first
    # snap-through and stopped at 33.3 mm; a displacement-controlled spring rests on stable states only
    model = build_model(Design.from_type("IOS-4", r0_mm=10.0, cells=2))
    r = simulate(model, 38.0, SolverOptions(steps=50))
    assert r.complete
    asm = PathProblem(model, SolverOptions()).stage(supports(model, r.increments[0].x, "free")).assembler
    assert [negative_pivots(asm.system(i.x).tangent) for i in r.increments] == [0] * len(r.increments)


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    turn=st.tuples(st.floats(-3.0, 3.0), st.floats(-1.0, 1.0)),
    radius=st.tuples(st.floats(-0.1, 0.1), st.floats(-0.02, 0.02)),
    height=st.tuples(st.floats(-5.0, 5.0), st.floats(-1.0, 1.0)),
)
def test_the_extrapolation_is_exact_for_turns_quadratic_in_the_end_displacement(seed, turn, radius, height) -> None:  # type: ignore[no-untyped-def]
    """Nodes whose angle about the axis, radius and height are quadratic in the end displacement w are
    extrapolated exactly from three states (turns of up to 3 rad a step, across the +-pi cut)."""
    rng = np.random.default_rng(seed)
    r0, th0, z0 = rng.uniform(3.0, 10.0, 12), rng.uniform(-np.pi, np.pi, 12), rng.uniform(0.0, 50.0, 12)

    def state(w: float) -> np.ndarray:
        th = th0 + turn[0] * w + turn[1] * w**2
        r = r0 * (1.0 + radius[0] * w + radius[1] * w**2)  # > 0.5 r0 for w <= 3
        return np.stack([r * np.cos(th), r * np.sin(th), z0 + height[0] * w + height[1] * w**2], axis=1)

    points = [(w, state(w)) for w in (0.0, 1.0, 2.0)]
    assert not _axial_nodes(points[-1][1]).any()  # every node is at least a tenth of the largest radius from the axis
    assert np.abs(extrapolate(points, 3.0) - state(3.0)).max() < 1e-9
    assert np.array_equal(extrapolate(points[-1:], 3.0), points[-1][1])  # one point: that state, unchanged


# The numpy formulation of the compiled predictor (:func:`.kernels.cylindrical_predict`), its reference.


def _axial_nodes(x: np.ndarray) -> np.ndarray:
    r = np.hypot(x[:, 0], x[:, 1])
    return np.asarray(r < AXIAL_RADIUS_RATIO * r.max())


def _cylindrical(x: np.ndarray, axial: np.ndarray, near: np.ndarray | None = None) -> np.ndarray:
    theta = np.arctan2(x[:, 1], x[:, 0])
    if near is not None:
        theta = near[:, 1] + np.remainder(theta - near[:, 1] + np.pi, 2.0 * np.pi) - np.pi
    c = np.stack([np.hypot(x[:, 0], x[:, 1]), theta, x[:, 2]], axis=1)
    return np.where(axial[:, None], x, c)


def _cylindrical_rate(x: np.ndarray, t: np.ndarray, axial: np.ndarray) -> np.ndarray:
    px, py, tx, ty = x[:, 0], x[:, 1], t[:, 0], t[:, 1]
    r2 = np.where(axial, 1.0, px * px + py * py)
    rate = np.stack([(px * tx + py * ty) / np.sqrt(r2), (px * ty - py * tx) / r2, t[:, 2]], axis=1)
    return np.where(axial[:, None], t, rate)


def _cartesian(c: np.ndarray, axial: np.ndarray) -> np.ndarray:
    x = np.stack([c[:, 0] * np.cos(c[:, 1]), c[:, 0] * np.sin(c[:, 1]), c[:, 2]], axis=1)
    return np.where(axial[:, None], c, x)


def _reference(x, earlier, coef, rate, rate_coef):  # type: ignore[no-untyped-def]
    axial = _axial_nodes(x)
    c = _cylindrical(x, axial)
    out = c.copy()
    for a, xi in zip(coef, earlier, strict=True):
        out += a * (_cylindrical(xi, axial, c) - c)
    if rate is not None:
        out += rate_coef * _cylindrical_rate(x, rate, axial)
    return _cartesian(out, axial)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), earlier=st.integers(0, 2), with_rate=st.booleans(), axis_nodes=st.integers(0, 3))
def test_the_compiled_predictor_equals_its_numpy_formulation(seed, earlier, with_rate, axis_nodes) -> None:  # type: ignore[no-untyped-def]
    """:func:`.kernels.cylindrical_predict` (through :func:`cylindrical_combination`) equals the numpy
    formulation above to 1e-12 relative: random states with nodes on and near the axis (Cartesian there),
    turns across the +-pi cut, with and without the rate term."""
    rng = np.random.default_rng(seed)
    n = 20
    x = rng.normal(size=(n, 3)) * [10.0, 10.0, 30.0]
    x[:axis_nodes, :2] *= 1e-3  # within a tenth of the largest radius: combined in Cartesian coordinates
    states = [x + rng.normal(size=(n, 3)) * [4.0, 4.0, 2.0] for _ in range(earlier)]
    states = [s * [-1.0, -1.0, 1.0] if i % 2 else s for i, s in enumerate(states)]  # a half turn: across the cut
    coef = list(rng.uniform(-2.0, 2.0, earlier))
    rate = rng.normal(size=(n, 3)) if with_rate else None
    rate_coef = float(rng.uniform(-3.0, 3.0))
    got = cylindrical_combination(x, states, coef, rate, rate_coef)
    want = _reference(x, states, coef, rate, rate_coef)
    assert _axial_nodes(x)[:axis_nodes].all()
    assert np.abs(got - want).max() <= 1e-12 * max(1.0, np.abs(want).max())
