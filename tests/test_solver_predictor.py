"""The displacement-control predictor (path tangent, quadratic extrapolation): fewer Newton iterations per
increment on the same path, and every recorded point a stable equilibrium."""

from __future__ import annotations

import numpy as np
import pytest

from origami_spring import Design
from origami_spring.solver import SolverOptions, negative_pivots, simulate, supports
from origami_spring.solver.model import build_model
from origami_spring.solver.trace import PathProblem

#: Force (N) and twist (rad) at end displacements (mm) of the 12-increment paths of the previous (secant)
#: predictor: the same equilibria to the residual tolerance.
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
        assert abs(at[s].force_N - f) <= 1e-6 and abs(at[s].twist_rad - tw) <= 1e-6


@pytest.mark.slow
def test_every_point_past_the_snap_throughs_is_a_stable_equilibrium() -> None:
    # IOS-4 n=2 to 38 mm: the secant predictor converged to saddles (one negative pivot) after the first
    # snap-through and stopped at 33.3 mm; a displacement-controlled spring rests on stable states only
    model = build_model(Design.from_type("IOS-4", r0_mm=10.0, cells=2))
    r = simulate(model, 38.0, SolverOptions(steps=50))
    assert r.complete
    asm = PathProblem(model, SolverOptions()).stage(supports(model, r.increments[0].x, "free")).assembler
    assert [negative_pivots(asm.system(i.x).tangent) for i in r.increments] == [0] * len(r.increments)
