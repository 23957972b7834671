"""MGDCM arc-length mode of the structural solver."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_spring import Design
from origami_spring.cli import EXIT_BAD_INPUT, main
from origami_spring.errors import InvalidParameterError
from origami_spring.solver import PathConvergenceError, SolverOptions, simulate, stretch
from origami_spring.solver.arclength import MGDCM, ArcLengthOptions, arclength, arclength_stretch, limit_points
from origami_spring.solver.assembly import Assembler
from origami_spring.solver.elements import dihedral_angles
from origami_spring.solver.linear import linear_solver
from origami_spring.solver.model import build_model
from origami_spring.solver.newton import Newton, NewtonResult, Stage
from origami_spring.solver.result import Outcome
from origami_spring.solver.results import CSV_COLUMNS
from origami_spring.solver.supports import Supports
from origami_spring.solver.terms import BarTerm, HingeTerm
from origami_spring.solver.trace import Point, Run, follow

B_MM, H_MM, EA_N = 10.0, 1.0, 1000.0


def _von_mises(spring_N_per_mm: float | None = None, kappa: float = 0.0, h_mm: float = H_MM):  # type: ignore[no-untyped-def]
    """Shallow two-bar (von Mises) truss from the solver's bar and hinge terms, planar, hanging.

    Supports at (-b, 0, 0), (b, 0, 0), apex (0, 0, -h), upward load lambda at the apex or, with a
    series spring (a vertical bar apex -> load point), at the load point (0, 0, -h - 5): the mirror
    image of the usual standing truss under a downward load, so the solver's +z end dof is the load.
    A hinge (axis apex -> apex + y, wings the two supports) resists the change of the apex angle.
    Free dofs: the apex's z (the hinge axis node moves with it) and the load point's z. Returns the
    problem (stage, refresh), the supports with the end dof held and free, and the start (N, 3) mm.
    """
    x = [[-B_MM, 0, 0], [B_MM, 0, 0], [0, 0, -h_mm], [0, 1, -h_mm]]
    bars = [[0, 2], [1, 2]]
    ea = [EA_N, EA_N]
    if spring_N_per_mm is not None:
        x.append([0, 0, -h_mm - 5.0])
        bars.append([2, 4])
        ea.append(spring_N_per_mm * 5.0)
    xa = np.array(x, dtype=float)
    bn = np.array(bars, dtype=np.int64)
    hn = np.array([[0, 2, 3, 1]], dtype=np.int64)
    terms = (
        BarTerm(bn, np.linalg.norm(xa[bn[:, 1]] - xa[bn[:, 0]], axis=1), np.array(ea)),
        HingeTerm(hn, dihedral_angles(xa, hn), np.array([kappa])),
    )
    end = 14 if spring_N_per_mm is not None else 8

    def sup(end_free: bool) -> Supports:
        column = np.full(xa.size, -1, dtype=np.int64)
        column[[8, 11]] = 0
        if spring_N_per_mm is not None:
            column[14] = 1
        if not end_free:
            column[column == column[end]] = -1
            column[column > 0] -= 1
        n = int(column.max()) + 1
        return Supports(column, (column >= 0).astype(float), n, None if end_free else end, "free")

    class Truss:
        def __init__(self) -> None:
            self.stages: dict[int, Stage] = {}

        def stage(self, s: Supports) -> Stage:
            if id(s) not in self.stages:
                solver = linear_solver("banded" if s.n_free else "dense")  # held end without a spring: no dof
                self.stages[id(s)] = Stage.of(Assembler.build(terms, s), solver)
            return self.stages[id(s)]

        def stage_at(self, s: Supports, x: np.ndarray) -> Stage:
            return self.stage(s)  # no terms out of the tangent

        def newton_solve(self, newton: Newton, s: Supports, x: np.ndarray, cancel: object = None) -> NewtonResult:
            return newton.solve(self.stage(s), x, cancel)  # type: ignore[arg-type]

        def refresh(self, x: np.ndarray, x_side: np.ndarray, margin_mm: float) -> bool:
            return False  # no contact

        def passed_through(self, x_ref: np.ndarray, x: np.ndarray, margin_mm: float) -> bool:
            return False

        def increment_margin_mm(self, x: np.ndarray, x_prev: np.ndarray | None, dw_prev: float, dw: float) -> float:
            return 2.0 * abs(dw)

    return Truss(), sup(False), sup(True), xa


def _trace(  # type: ignore[no-untyped-def]
    target: float,
    options: ArcLengthOptions,
    spring_N_per_mm: float | None = None,
    kappa: float = 0.0,
    h_mm: float = H_MM,
    jump_newton: Newton | None = None,
):
    """MGDCM on the truss through the path loop: (kept points, the control, outcome, message)."""
    problem, sup, sup_free, x0 = _von_mises(spring_N_per_mm, kappa, h_mm)
    start = Point(x0, 0.0, 0, 0.0, problem.stage(sup).assembler, 0.0)
    run = Run(problem, "truss", sup, sup_free, options.solver_options(), [start])
    if jump_newton is not None:
        run.long_newton = jump_newton
    control = MGDCM(target, options)
    kept: list[Point] = []
    outcome, message = follow(run, control, kept.append)
    assert [id(p) for p in kept] == [id(p) for p in run.points]  # every kept point was handed on, once
    return kept, control, outcome, message


def _curve(points: list[Point], h_mm: float = H_MM) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(apex rise d, load-point rise u, load factor lambda) of the points."""
    d = np.array([p.x[2, 2] + h_mm for p in points])
    u = np.array([p.stretch_mm for p in points])
    lam = np.array([p.load_N for p in points])
    return d, u, lam


def _closed_form_load(d: np.ndarray, kappa: float = 0.0, h_mm: float = H_MM) -> np.ndarray:
    """lambda(d) = dU/dd, U = 2 * EA/(2 L0) (L - L0)^2 + 1/2 kappa L_h (2 (alpha - alpha0))^2.

    L = sqrt(b^2 + (h - d)^2), alpha = atan((h - d) / b): the hinge's dihedral angle is pi -/+ 2 alpha.
    """
    l0 = math.hypot(B_MM, h_mm)
    a0 = math.atan2(h_mm, B_MM)
    length = np.hypot(B_MM, h_mm - d)
    alpha = np.arctan2(h_mm - d, B_MM)
    bars = 2.0 * EA_N / l0 * (length - l0) * (-(h_mm - d) / length)
    hinge = 4.0 * kappa * 1.0 * (alpha - a0) * (-B_MM / length**2)
    return np.asarray(bars + hinge)


@pytest.mark.parametrize("kappa", [0.0, 5.0])
def test_von_mises_truss_traced_through_both_limit_points_matches_closed_form(kappa: float) -> None:
    points, control, outcome, _ = _trace(2.5 * H_MM, ArcLengthOptions(steps=40), kappa=kappa)
    d, u, lam = _curve(points)
    exact = _closed_form_load(d, kappa)
    assert outcome == Outcome.COMPLETED and not control.jumps
    assert np.abs(lam - exact).max() <= 1e-8 * np.abs(exact).max()
    assert np.array_equal(d, u)  # the load is at the apex
    assert control.landed and d[-1] == pytest.approx(2.5 * H_MM, abs=1e-9)
    # through the force maximum, the negative branch and the force minimum: a snap-through traced
    turns = np.flatnonzero(np.diff(np.sign(np.diff(lam))))
    assert turns.size == 2
    assert lam[turns[0] + 1] > 0.3 and lam[turns[1] + 1] < 0.0  # force maximum, then a negative minimum
    assert np.all(np.diff(d) > 0)  # a snap-through only: the apex moves down throughout


@settings(max_examples=10, deadline=None)
@given(h=st.floats(0.4, 2.5), kappa=st.floats(0.0, 3.0), steps=st.integers(12, 60))
def test_von_mises_closed_form_for_any_rise_hinge_and_step_count(h: float, kappa: float, steps: int) -> None:
    points, _, outcome, _ = _trace(2.2 * h, ArcLengthOptions(steps=steps), kappa=kappa, h_mm=h)
    d, _, lam = _curve(points, h)
    assert outcome == Outcome.COMPLETED
    exact = _closed_form_load(d, kappa, h)
    assert np.abs(lam - exact).max() <= 1e-7 * max(1.0, np.abs(exact).max())
    assert d[-1] == pytest.approx(2.2 * h, abs=1e-9)
    assert np.all(np.diff(d) > 0)


def test_von_mises_with_soft_series_spring_snap_back_traced_matches_closed_form() -> None:
    ks = 0.5  # softer than the truss's steepest negative slope (~1 N/mm): the load point snaps back
    points, control, outcome, _ = _trace(3.0, ArcLengthOptions(steps=60, turn_back="trace"), spring_N_per_mm=ks)
    d, u, lam = _curve(points)  # apex, load point, load factor
    assert outcome == Outcome.COMPLETED and not control.jumps
    exact = _closed_form_load(d)
    assert np.abs(lam - exact).max() <= 1e-6  # N; the residual tolerance is 1e-7 N per dof
    assert np.abs(u - (d + lam / ks)).max() <= 1e-6  # mm; the series spring carries lambda
    du = np.diff(u)
    assert (np.maximum.accumulate(u) - u).max() > 0.2  # the load point moved back 0.2+ mm: followed, not jumped
    assert np.count_nonzero(np.diff(np.sign(du))) == 2  # turned back and forward again
    assert u[-1] == pytest.approx(3.0, abs=1e-9)


def test_von_mises_with_soft_series_spring_snap_back_jumped_to_the_stable_branch() -> None:
    ks = 0.5
    points, control, outcome, _ = _trace(3.0, ArcLengthOptions(steps=60), spring_N_per_mm=ks)
    d, u, lam = _curve(points)
    assert outcome == Outcome.COMPLETED and control.landed and u[-1] == pytest.approx(3.0, abs=1e-9)
    assert len(control.jumps) == 1
    jump = control.jumps[0]
    assert jump.reason == "snap-back" and jump.load_after < jump.load_before
    assert np.all(np.diff(u) > 0)  # the returning points were dropped
    # the jump lands half a nominal step beyond the furthest point reached, on a stable state there
    assert u[jump.index] - u[jump.index - 1] == pytest.approx(0.5 * 3.0 / 60, abs=1e-12)
    assert d[jump.index] - d[jump.index - 1] > 1.0  # the apex snapped through
    # every kept point, the one jumped to included, is an equilibrium of the truss and its spring
    assert np.abs(lam - _closed_form_load(d)).max() <= 1e-6
    assert np.abs(u - (d + lam / ks)).max() <= 1e-6


@pytest.mark.slow
def test_ios4_n2_arclength_agrees_with_displacement_control_and_reports_snaps() -> None:
    d = Design.from_type("IOS-4", r0_mm=10.0, cells=2)
    model = build_model(d)
    target = 38.0
    # displacement control stops near 33 mm, where a crease closes flat (theta -> 0: its panels would
    # pass through each other, an energy barrier of the hinge law that the line search does not cross);
    # its converged part covers the first snap, which is all that is compared here
    disp = simulate(model, target, SolverOptions(steps=50))
    arc = arclength_stretch(model, target, ArcLengthOptions(steps=50))
    path = arc.path
    assert path.complete and arc.landed
    w_a = np.array([i.stretch_mm for i in path.increments])
    f_a = np.array([i.force_N for i in path.increments])
    w_d = np.array([i.stretch_mm for i in disp.increments])
    f_d = np.array([i.force_N for i in disp.increments])
    assert np.all(np.diff(w_a) > 0)  # returning stretches are dropped at each jump
    assert w_a[-1] == pytest.approx(target, abs=1e-6)
    # where both trace the same branch: up to the first snap (arc-length limit point); after a snap
    # each may settle on a different stable branch (path-dependent), so the tails are not compared
    first = min(lp.stretch_mm for lp in limit_points(path) if lp.kind == "force maximum")
    assert w_d[-1] > first + 1.0
    sel = (w_d > 1.0) & (w_d < first - 0.5)
    assert sel.sum() > 20
    assert np.abs(np.interp(w_d[sel], w_a, f_a) / f_d[sel] - 1.0).max() <= 0.01
    # the snap-back at the first limit point is jumped (displacement control drops there too)
    assert arc.jumps and arc.jumps[0].load_after < arc.jumps[0].load_before
    assert abs(arc.jumps[0].monitor_before_mm - first) < 1.0


def test_points_past_the_furthest_stay_droppable_through_cut_increments() -> None:
    """IOS-4 n = 4 to z~ = 0.8: the path turns back from its furthest point, increments are cut there, then a
    snap-back jump from that point drops the points past it. Those points must not have been handed out as
    final in between (a cut used to make every point final, and the jump then failed an internal check):
    the streamed points are exactly the retained ones, in order."""
    d = Design.from_type("IOS-4", r0_mm=10.0, cells=4)
    model = build_model(d)
    streamed: list = []
    arc = arclength(model, d.stretch_mm(0.8, model.z0, "paper"), on_point=streamed.append)
    path = arc.path
    assert path.complete and len(arc.jumps) >= 2
    assert [p.index for p in streamed] == list(range(len(path.increments)))
    assert [p.stretch_mm for p in streamed] == [i.stretch_mm for i in path.increments]
    assert np.all(np.diff([i.stretch_mm for i in path.increments]) > 0)


def test_arclength_twist_locked_reports_torque_and_agrees_at_small_stretch() -> None:
    model = build_model(Design.from_type("IOS-4", r0_mm=10.0, cells=2))
    arc = arclength_stretch(model, 8.0, ArcLengthOptions(steps=8, twist="locked")).path
    disp = stretch(model, 8.0, SolverOptions(steps=8, twist="locked"))
    assert abs(arc.increments[-1].torque_Nmm) > 0
    # the two converge from different predictions: torque and force agree to what the residual tolerance fixes
    assert arc.increments[-1].torque_Nmm == pytest.approx(disp.increments[-1].torque_Nmm, rel=5e-5)
    assert arc.increments[-1].force_N == pytest.approx(disp.increments[-1].force_N, rel=1e-5)


def test_arclength_failures_are_clean() -> None:
    model = build_model(Design.from_type("IOS-4", r0_mm=10.0, cells=2))
    with pytest.raises(PathConvergenceError) as exc:
        arclength_stretch(model, 30.0, ArcLengthOptions(steps=50, max_increments=3))
    partial = exc.value.partial
    assert partial is not None and not partial.complete
    assert len(partial.increments) == 4 and partial.outcome.value == "max_increments"
    assert "within 3 increments" in str(exc.value)
    for bad in ({"turn_back": "fly"}, {"steps": 0}, {"max_iterations": 1}, {"twist": "spun"}):
        with pytest.raises(InvalidParameterError):
            ArcLengthOptions(**bad)  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError):
        arclength_stretch(model, 1e4)
    # a flat truss without a hinge has no stiffness along the load at the start: MGDCM cannot begin
    points, _, outcome, message = _trace(1.0, ArcLengthOptions(), h_mm=0.0)
    assert outcome == Outcome.MIN_INCREMENT and "does not move" in message
    assert len(points) == 1


def test_cli_simulate_control_arclength(tmp_path) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "arc.csv"
    args = ["simulate", "IOS-4", "--cells", "2", "--control", "arclength", "--stretch", "20", "-o", str(out), "-q"]
    code = main(args)
    assert code == 0
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == CSV_COLUMNS
    assert all(float(r["residual"]) <= 1e-6 for r in rows)  # each recorded row is an equilibrium
    length = np.array([float(r["length_mm"]) for r in rows])
    assert length[-1] - length[0] == pytest.approx(20.0, abs=1e-6)
    bad = tmp_path / "bad.csv"
    assert main(["simulate", "IOS-4", "--control", "arc", "-o", str(bad), "-q"]) == EXIT_BAD_INPUT
    assert not bad.exists()


def test_cli_arclength_summary_lists_its_jumps_and_limit_points(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    """The --summary of an arc-length run holds what its closing line counts: the jumps (with their end
    displacements and loads before and after), the limit points and whether the end landed on the target."""
    import json

    out, js = tmp_path / "arc.csv", tmp_path / "arc.json"
    args = ["simulate", "IOS-4", "--cells", "4", "--control", "arclength", "-o", str(out), "--summary", str(js)]
    assert main(args) == 0
    line = capsys.readouterr().err
    s = json.loads(js.read_text())
    assert s["landed"] is True and len(s["jumps"]) >= 2
    assert f"{len(s['jumps'])} jumps" in line
    maxima = sum(1 for lp in s["limit_points"] if lp["kind"] == "force maximum")
    assert f"{maxima} force limit points" in line
    first = s["jumps"][0]
    assert {"index", "monitor_before_mm", "monitor_after_mm", "load_before", "load_after", "reason"} <= set(first)
    assert first["monitor_after_mm"] > first["monitor_before_mm"]
