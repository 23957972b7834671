"""The rebuilt solver core: compiled kernels against their numpy references, Newton's convergence rate,
every path outcome provoked, and displacement control against arc-length."""

from __future__ import annotations

import csv
import json
import threading

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from element_reference import bar_energy, hinge_energy
from origami_spring import Design
from origami_spring.cli import main
from origami_spring.cli.app import EXIT_NOT_CONVERGED
from origami_spring.errors import InvalidParameterError
from origami_spring.solver import Backtracking, DiagonalShift, PathPoint, SolverOptions, elements, simulate, supports
from origami_spring.solver.arclength import ArcLengthOptions, arclength
from origami_spring.solver.elements import BarSet, HingeSet, dihedral_angles
from origami_spring.solver.model import build_model
from origami_spring.solver.result import Outcome
from origami_spring.solver.results import write_deformed_mesh
from origami_spring.solver.terms import BarTerm, HingeTerm
from origami_spring.solver.trace import DisplacementControl, PathProblem, trace

REL = 1e-12


@pytest.fixture(scope="module")
def ios4_n2():  # type: ignore[no-untyped-def]
    return build_model(Design.from_type("IOS-4", r0_mm=10.0, cells=2))


def _close(a: np.ndarray, b: np.ndarray, floor: float = 1e-300) -> None:
    """Equal to round-off: 1e-12 relative to the largest entry of the reference (or to ``floor``, the
    law's own scale, where the reference itself is a cancellation, e.g. a bar at its rest length)."""
    assert a.shape == b.shape
    assert np.abs(a - b).max() <= REL * max(np.abs(b).max(), floor)


def _compare_hinges(x: np.ndarray, nodes: np.ndarray, rest: np.ndarray, k: np.ndarray) -> None:
    ref = hinge_energy(x, HingeSet(nodes, rest, np.ones(len(rest)), k))
    term = HingeTerm(nodes, rest, k)
    for order in (0, 1, 2):
        e, g, h = term.evaluate(x, order)
        _close(e, ref.energy_mJ)
        if order >= 1:
            _close(g, ref.gradient)
        if order == 2:
            assert ref.hessian is not None
            _close(h, ref.hessian)


coords = st.lists(st.floats(-2.0, 2.0), min_size=12, max_size=12)


@settings(max_examples=40, deadline=None)
@given(coords, st.floats(0.1, 6.2), st.floats(0.01, 10.0))
def test_hinge_kernel_equals_numpy_reference_on_random_hinges(values: list[float], theta0: float, k: float) -> None:
    x = np.asarray(values).reshape(4, 3)
    rij, rkj, rkl = x[0] - x[1], x[2] - x[1], x[2] - x[3]
    assume(np.linalg.norm(np.cross(rij, rkj)) > 0.1 and np.linalg.norm(np.cross(rkj, rkl)) > 0.1)
    # Folded flat (theta = 0 = 2 pi) is the law's branch cut: there the side is decided by the sign of
    # a value below round-off (a 1e-42 coordinate the compiled kernel flushes to zero), so the two
    # formulations may legitimately land on opposite sides. Compare away from it.
    theta = dihedral_angles(x, np.array([[0, 1, 2, 3]]))[0]
    assume(1e-9 < theta < 2 * np.pi - 1e-9)
    _compare_hinges(x, np.array([[0, 1, 2, 3]]), np.array([theta0]), np.array([k]))


@pytest.mark.parametrize("theta", [np.pi, np.pi - 1e-7, np.pi + 1e-7, 1e-3, 2 * np.pi - 1e-3])
def test_hinge_kernel_equals_numpy_reference_near_flat_and_folded_flat(theta: float) -> None:
    # axis j-k along x; panel i in the x-y plane, panel l opposite it (flat) rotated by theta - pi
    phi = theta - np.pi
    x = np.array([[0.4, 1.0, 0.0], [0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.3, -np.cos(phi), np.sin(phi)]])
    angle = dihedral_angles(x, np.array([[0, 1, 2, 3]]))[0]
    assert min(abs(angle - theta), abs(angle - (2 * np.pi - theta))) < 1e-6  # the configuration is what it says
    _compare_hinges(x, np.array([[0, 1, 2, 3]]), np.array([np.pi]), np.array([2.5]))


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6), st.floats(0.2, 5.0), st.floats(1.0, 1e4))
def test_bar_kernel_equals_numpy_reference(values: list[float], rest: float, ea: float) -> None:
    x = np.asarray(values).reshape(2, 3)
    assume(np.linalg.norm(x[1] - x[0]) > 1e-3)
    nodes = np.array([[0, 1]])
    ref = bar_energy(x, BarSet(nodes, np.array([rest]), np.array([ea])))
    e, g, h = BarTerm(nodes, np.array([rest]), np.array([ea])).evaluate(x, 2)
    assert ref.hessian is not None
    # scales at unit strain: the strain itself is only known to round-off relative to 1
    length = float(np.linalg.norm(x[1] - x[0]))
    _close(e, ref.energy_mJ, ea * max(rest, length) * 1e-4)
    _close(g, ref.gradient, ea * 1e-4)
    _close(h, ref.hessian)


def test_model_kernels_equal_references_on_a_perturbed_spring(ios4_n2) -> None:  # type: ignore[no-untyped-def]
    m = ios4_n2
    x = m.x0 + 0.2 * np.random.default_rng(5).normal(size=m.x0.shape)
    _compare_hinges(x, m.hinges.nodes, m.hinges.rest_angle, m.hinges.stiffness_per_length * m.hinges.length_mm)
    ref = bar_energy(x, m.bars)
    e, g, h = BarTerm.of(m.bars).evaluate(x, 2)
    assert ref.hessian is not None
    _close(e, ref.energy_mJ)
    _close(g, ref.gradient)
    _close(h, ref.hessian)
    # the library's public laws (the previous release's names) are the same kernels
    pairs = ((elements.bar_energy(x, m.bars), ref), (elements.hinge_energy(x, m.hinges), hinge_energy(x, m.hinges)))
    for public, reference in pairs:
        assert public.hessian is not None and reference.hessian is not None
        _close(public.energy_mJ, reference.energy_mJ)
        _close(public.gradient, reference.gradient)
        _close(public.hessian, reference.hessian)
    assert elements.hinge_energy(x, m.hinges, hessian=False).hessian is None


def test_newton_converges_quadratically_near_a_solution(ios4_n2) -> None:  # type: ignore[no-untyped-def]
    m = ios4_n2
    opts = SolverOptions(residual_tol_N=1e-11)
    free = simulate(m, 4.0, SolverOptions(steps=4))
    x_eq = free.increments[-1].x
    problem = PathProblem(m, opts)
    sup = supports(m, free.relaxed_x, "free")
    stage = problem.stage(sup)
    start = x_eq + 1e-3 * np.random.default_rng(3).normal(size=x_eq.shape) * (sup.column >= 0).reshape(-1, 3)
    res = opts.newton().solve(stage, start)
    assert res.converged
    r = np.array(res.residuals)
    assert r[0] > 1e-4 and len(r) >= 3
    # quadratic: r_{k+1} <= C r_k^2 while above round-off; linear convergence would give r_{k+1} ~ c r_k
    big = np.flatnonzero((r[:-1] > 1e-9) & (r[1:] > 1e-12))
    assert big.size >= 1
    ratios = r[big + 1] / r[big] ** 2
    assert ratios.max() < 1e3
    assert (r[big + 1] / r[big]).max() < 0.05


def test_outcome_completed_and_displacement_control_equals_arclength_without_limit_points(ios4_n2) -> None:  # type: ignore[no-untyped-def]
    disp = simulate(ios4_n2, 10.0, SolverOptions(steps=10))
    seen: list[PathPoint] = []
    arc = arclength(ios4_n2, 10.0, ArcLengthOptions(steps=10), on_point=seen.append)
    assert disp.outcome == Outcome.COMPLETED and arc.path.outcome == Outcome.COMPLETED and not arc.jumps
    assert [p.index for p in seen] == [i.step for i in arc.path.increments]  # streamed by the shared loop
    w_d = np.array([i.stretch_mm for i in disp.increments])
    f_d = np.array([i.force_N for i in disp.increments])
    w_a = np.array([i.stretch_mm for i in arc.path.increments])
    f_a = np.array([i.force_N for i in arc.path.increments])
    assert np.all(np.diff(f_d) > 0) and np.all(np.diff(w_a) > 0)  # no limit point on this stretch
    assert not np.allclose(w_a[1:5], w_d[1:5])  # arc-length chose its own points
    # displacement control stepped through exactly the arc-length points' end displacements (one
    # increment per leg) reaches the same equilibria: force, twist and every node, point by point (to what
    # the residual tolerance fixes: the free spring's twist, and with it every node, to ~1e-6 rad)
    legs = trace(PathProblem(ios4_n2, SolverOptions(steps=1)), DisplacementControl(tuple(w_a[1:])))
    assert legs.outcome == Outcome.COMPLETED and len(legs.increments) == w_a.size
    for a, d in zip(arc.path.increments, legs.increments, strict=True):
        assert d.stretch_mm == pytest.approx(a.stretch_mm, abs=1e-9)
        assert d.force_N == pytest.approx(a.force_N, rel=1e-6, abs=1e-9)
        assert d.twist_rad == pytest.approx(a.twist_rad, abs=2e-6)
        assert np.abs(d.x - a.x).max() < 2e-5  # mm
    # and the uniform displacement-control path lies on the same curve
    from scipy.interpolate import CubicSpline

    sel = w_d >= 2.0  # away from the start, where the curve bends most between arc-length points
    assert np.abs(CubicSpline(w_a, f_a)(w_d[sel]) / f_d[sel] - 1.0).max() < 2e-4
    assert arc.path.increments[-1].force_N == pytest.approx(disp.increments[-1].force_N, rel=1e-6)


def test_outcome_min_increment_keeps_the_converged_part() -> None:
    m = build_model(Design.from_type("IOS-4", cells=2))
    r = simulate(m, 30.0, SolverOptions(steps=2, max_iterations=2, min_increment_ratio=0.25))
    assert r.outcome == Outcome.MIN_INCREMENT and not r.complete
    assert 1 <= len(r.increments) - 1 and r.increments[-1].stretch_mm < 30.0
    assert "did not converge" in r.message
    assert f"the free state and {len(r.increments) - 1} converged increments kept" in r.message


def test_outcome_linear_solve_failed_without_regularisation(ios4_n2) -> None:  # type: ignore[no-untyped-def]
    # no diagonal shift: at the indefinite tangent of a snap no descent direction is found
    r = simulate(ios4_n2, 38.0, SolverOptions(steps=50, regularisation=DiagonalShift(max_shifts=0)))
    assert r.outcome == Outcome.LINEAR_SOLVE_FAILED
    assert 10.0 < r.increments[-1].stretch_mm < 38.0


def test_outcome_relax_failed_and_newton_reports_a_failed_line_search(ios4_n2, tmp_path) -> None:  # type: ignore[no-untyped-def]
    # an Armijo constant above 1/2 refuses every full Newton step on a near-quadratic energy; no halving, no shift
    strict = SolverOptions(
        relax_steps=1,
        min_increment_ratio=1.0,
        line_search=Backtracking(c1=0.999, max_halvings=0),
        regularisation=DiagonalShift(max_shifts=0),
    )
    r = simulate(ios4_n2, 5.0, strict)
    assert r.outcome == Outcome.RELAX_FAILED and r.increments == ()
    assert "line_search_failed" in r.message
    with pytest.raises(InvalidParameterError, match=r"invalid result: got 'a path with no recorded point \(relax"):
        write_deformed_mesh(r, tmp_path / "none.glb")  # the project's error, not an IndexError
    problem = PathProblem(ios4_n2, strict)
    stage = problem.stage(supports(ios4_n2, ios4_n2.x0, "free", axial_free=True))
    res = strict.newton().solve(stage, ios4_n2.x0)
    assert res.status == "line_search_failed" and not res.converged
    assert np.array_equal(res.x, ios4_n2.x0)  # the refused step was not taken


def test_outcome_cancelled_keeps_the_points_streamed(ios4_n2) -> None:  # type: ignore[no-untyped-def]
    stop = threading.Event()
    seen: list[PathPoint] = []

    def on_point(p: PathPoint) -> None:
        seen.append(p)
        if len(seen) == 3:
            stop.set()

    r = simulate(ios4_n2, 10.0, SolverOptions(steps=10), on_point=on_point, cancel=stop)
    assert r.outcome == Outcome.CANCELLED
    assert len(r.increments) == 3 and [p.index for p in seen] == [0, 1, 2]
    assert seen[-1].stretch_mm == pytest.approx(r.increments[-1].stretch_mm)


def test_arclength_cancelled_keeps_the_points_streamed(ios4_n2) -> None:  # type: ignore[no-untyped-def]
    stop = threading.Event()
    seen: list[PathPoint] = []

    def on_point(p: PathPoint) -> None:
        seen.append(p)
        if len(seen) == 3:
            stop.set()

    arc = arclength(ios4_n2, 10.0, ArcLengthOptions(steps=10), on_point=on_point, cancel=stop)
    assert arc.path.outcome == Outcome.CANCELLED and not arc.landed
    assert [p.index for p in seen] == [i.step for i in arc.path.increments] == [0, 1, 2]


def test_outcomes_max_increments_and_jump_failed_of_arclength(ios4_n2) -> None:  # type: ignore[no-untyped-def]
    arc = arclength(ios4_n2, 30.0, ArcLengthOptions(steps=50, max_increments=3))
    assert arc.path.outcome == Outcome.MAX_INCREMENTS and len(arc.path.increments) == 4
    # a snap-back (two-bar truss with a soft series spring) whose jump finds no stable state
    # (the jump's Newton is given one iteration: it cannot settle across the snap)
    from test_solver_arclength import _curve, _trace

    one = SolverOptions(max_iterations=1).newton()
    points, control, outcome, message = _trace(3.0, ArcLengthOptions(steps=60), spring_N_per_mm=0.5, jump_newton=one)
    assert outcome == Outcome.JUMP_FAILED and "no stable state" in message and not control.jumps
    _, u, _ = _curve(points)
    assert u[-1] < 3.0 and np.all(np.isfinite(u))
    assert u[-1] == u.max()  # the returning points were dropped: the path ends at its furthest point


@pytest.mark.slow
def test_cli_exits_3_with_the_converged_part_written(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    """Compressed without contact the facets run into each other and a crease folds flat: the path stops
    at the minimum increment, exit 3, with the converged rows written.

    Towards -6.5 mm (short of the 6.8 mm free length) in 8 increments of 0.81 mm: the path stops at the flat
    fold, 6.28 mm shorter, as it did on the way to -20 mm (now refused: past the free length)."""
    out, js = tmp_path / "cut.csv", tmp_path / "cut.json"
    args = ["simulate", "IOS-4", "--r0", "10", "--cells", "2", "--stretch", "-6.5", "--steps", "8"]
    code = main([*args, "-o", str(out), "--summary", str(js), "-q"])
    assert code == EXIT_NOT_CONVERGED
    err = capsys.readouterr().err
    assert "outcome min_increment" in err and "converged rows" in err
    rows = list(csv.DictReader(out.open()))
    s = json.loads(js.read_text())
    assert s["outcome"] == "min_increment" and s["complete"] is False and s["all_converged"] is False
    assert s["increments"] == len(rows) - 1 and float(rows[-1]["length_mm"]) < float(rows[0]["length_mm"]) - 5.0
    assert s["ms_per_iteration"] > 0
    # interpenetrations: checked at the relaxed start and the last row, left empty between
    assert rows[0]["interpenetrations"].isdigit() and rows[-1]["interpenetrations"].isdigit()
    assert all(r["interpenetrations"] == "" for r in rows[1:-1])


@settings(max_examples=25, deadline=None)
@given(n=st.integers(1, 40), density=st.floats(0.02, 0.4), shift=st.floats(-3.0, 3.0), seed=st.integers(0, 2**31 - 1))
def test_banded_ldl_solves_and_counts_the_inertia_of_random_sparse_symmetric_matrices(
    n: int, density: float, shift: float, seed: int
) -> None:
    """The envelope L D L^T (right-looking) against dense LAPACK on random patterns: the RCM envelopes of
    such patterns have rows whose envelope starts after a later row's (non-monotone ``first``)."""
    import scipy.sparse as sp

    from origami_spring.solver.linear import BandedLDL, Pattern

    rng = np.random.default_rng(seed)
    upper = sp.random(n, n, density=density, random_state=rng, format="csr")
    a = (upper + upper.T + sp.diags(rng.normal(size=n) + shift)).tocsr()
    a.sort_indices()
    dense = a.toarray()
    eig = np.linalg.eigvalsh(dense)
    assume(np.abs(eig).min() > 1e-6 * max(1.0, np.abs(eig).max()))
    solver = BandedLDL()
    f = solver.factor(a.data, solver.analyse(Pattern(a.indptr.astype(np.int64), a.indices.astype(np.int64), n)))
    assume(f is not None)  # an unpivoted L D L^T may meet a zero pivot on an indefinite matrix
    assert f.negative_pivots == int(np.count_nonzero(eig < 0.0))
    rhs = rng.normal(size=n)
    x = f.solve(rhs)
    assert np.abs(dense @ x - rhs).max() <= 1e-8 * np.abs(dense).max() * max(1.0, np.abs(x).max())


def test_pattern_shifts_its_diagonal_and_refuses_a_row_without_one() -> None:
    """Pattern.shifted(data, s) holds the values of K + s I (a copy), found through Pattern.diagonal; a row
    without its diagonal entry is an error naming the row, not a silent shift of another entry."""
    import scipy.sparse as sp

    from origami_spring.solver.linear import Pattern

    k = sp.csr_matrix(np.array([[2.0, 1.0, 0.0], [1.0, 3.0, 4.0], [0.0, 4.0, 5.0]]))
    pattern = Pattern.of(k)
    before = k.data.copy()
    np.testing.assert_array_equal(pattern.matrix(pattern.shifted(k.data, 0.5)).toarray(), k.toarray() + 0.5 * np.eye(3))
    np.testing.assert_array_equal(k.data, before)
    holed = sp.csr_matrix(np.array([[2.0, 1.0, 0.0], [1.0, 0.0, 4.0], [0.0, 4.0, 5.0]]))  # (1, 1) not stored
    with pytest.raises(ValueError, match="row 1 of a 3 x 3 pattern holds no diagonal entry"):
        _ = Pattern.of(holed).diagonal


def test_relaxation_ramp_takes_a_last_resort_attempt_with_a_larger_budget() -> None:
    """One ramp step and no halving (ds_min = the step): IOS-6 n = 4 needs more than the 30 iterations of a
    ramp step; the last-resort attempt with SNAP_ITERATION_FACTOR times the budget relaxes it (before, the
    relaxation failed with max_iterations)."""
    from origami_spring.solver.options import RELAX_MAX_ITERATIONS

    m = build_model(Design.from_type("IOS-6", cells=4))
    r = simulate(m, 0.1, SolverOptions(steps=1, relax_steps=1, min_increment_ratio=1.0))
    assert r.outcome == Outcome.COMPLETED, r.message
    assert r.relax_iterations > RELAX_MAX_ITERATIONS
    free = r.increments[0]
    assert free.residual_N <= SolverOptions().residual_tol_N
