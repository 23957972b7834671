"""MGDCM arc-length mode of the structural solver (issue 5, item 4)."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_spring import Design
from origami_spring.cli import EXIT_BAD_INPUT, main
from origami_spring.errors import InvalidParameterError
from origami_spring.solver import PathConvergenceError, SolverOptions, simulate, stretch
from origami_spring.solver.arclength import (
    ArcLengthOptions,
    arclength_stretch,
    limit_points,
    trace_mgdcm,
)
from origami_spring.solver.elements import BarSet, HingeSet, bar_energy, dihedral_angles, hinge_energy
from origami_spring.solver.model import build_model
from origami_spring.solver.result import Outcome
from origami_spring.solver.results import CSV_COLUMNS

B_MM, H_MM, EA_N = 10.0, 1.0, 1000.0


def _von_mises(spring_N_per_mm: float | None = None, kappa: float = 0.0, h_mm: float = H_MM):  # type: ignore[no-untyped-def]
    """Shallow two-bar (von Mises) truss from the solver's bar (and hinge) elements, planar.

    Supports at (-b, 0, 0), (b, 0, 0), apex (0, 0, h), downward load lambda at the apex or, with a
    series spring (a vertical bar apex -> load point), at the load point. A hinge (axis apex ->
    apex + y, wings the two supports) resists the change of the apex angle. Reduced dofs: the apex's
    z (the hinge axis node moves with it) and the load point's z; the monitor is the downward
    displacement of the loaded node.
    """
    x = [[-B_MM, 0, 0], [B_MM, 0, 0], [0, 0, h_mm], [0, 1, h_mm]]
    bars = [[0, 2], [1, 2]]
    ea = [EA_N, EA_N]
    if spring_N_per_mm is not None:
        x.append([0, 0, h_mm + 5.0])
        bars.append([2, 4])
        ea.append(spring_N_per_mm * 5.0)
    xa = np.array(x, dtype=float)
    bn = np.array(bars, dtype=np.int64)
    bs = BarSet(bn, np.linalg.norm(xa[bn[:, 1]] - xa[bn[:, 0]], axis=1), np.array(ea))
    hn = np.array([[0, 2, 3, 1]], dtype=np.int64)
    hs = HingeSet(hn, dihedral_angles(xa, hn), np.array([1.0]), np.array([kappa]))
    cols = [[8, 11]] + ([[14]] if spring_N_per_mm is not None else [])
    rows = [d for ds in cols for d in ds]
    cidx = [j for j, ds in enumerate(cols) for _ in ds]
    t = sp.csr_matrix((np.ones(len(rows)), (rows, cidx)), shape=(xa.size, len(cols)))

    def system(q: np.ndarray) -> tuple[np.ndarray, sp.csr_matrix]:
        xx = xa + (t @ q).reshape(xa.shape)
        g = np.zeros(xa.size)
        k = np.zeros((xa.size, xa.size))
        for nodes, ev in ((bn, bar_energy(xx, bs)), (hn, hinge_energy(xx, hs))):
            assert ev.hessian is not None
            for e in range(nodes.shape[0]):
                d = (3 * nodes[e][:, None] + np.arange(3)).ravel()
                g[d] += ev.gradient[e]
                k[np.ix_(d, d)] += ev.hessian[e]
        return np.asarray(t.T @ g), sp.csr_matrix(t.T @ k @ t)

    p = np.zeros(len(cols))
    p[-1] = -1.0  # downward unit force; monitor = -q_last = downward displacement
    return system, p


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
    system, p = _von_mises(kappa=kappa)
    tr = trace_mgdcm(system, np.zeros(1), p, p, 2.5 * H_MM, ArcLengthOptions(steps=40))
    d = np.array([pt.monitor_mm for pt in tr.points])
    lam = np.array([pt.load_factor for pt in tr.points])
    exact = _closed_form_load(d, kappa)
    assert np.abs(lam - exact).max() <= 1e-8 * np.abs(exact).max()
    assert tr.landed and d[-1] == pytest.approx(2.5 * H_MM, abs=1e-9)
    # through the force maximum, the negative branch and the force minimum: a snap-through traced
    turns = np.flatnonzero(np.diff(np.sign(np.diff(lam))))
    assert turns.size == 2
    assert lam[turns[0] + 1] > 0.3 and lam[turns[1] + 1] < 0.0  # force maximum, then a negative minimum
    assert np.all(np.diff(d) > 0)  # a snap-through only: the apex moves down throughout


@settings(max_examples=10, deadline=None)
@given(h=st.floats(0.4, 2.5), kappa=st.floats(0.0, 3.0), steps=st.integers(12, 60))
def test_von_mises_closed_form_for_any_rise_hinge_and_step_count(h: float, kappa: float, steps: int) -> None:
    system, p = _von_mises(kappa=kappa, h_mm=h)
    tr = trace_mgdcm(system, np.zeros(1), p, p, 2.2 * h, ArcLengthOptions(steps=steps))
    d = np.array([pt.monitor_mm for pt in tr.points])
    lam = np.array([pt.load_factor for pt in tr.points])
    exact = _closed_form_load(d, kappa, h)
    assert np.abs(lam - exact).max() <= 1e-7 * max(1.0, np.abs(exact).max())
    assert d[-1] == pytest.approx(2.2 * h, abs=1e-9)
    assert np.all(np.diff(d) > 0)


def test_von_mises_with_soft_series_spring_snap_back_traced_matches_closed_form() -> None:
    ks = 0.5  # softer than the truss's steepest negative slope (~1 N/mm): the load point snaps back
    system, p = _von_mises(spring_N_per_mm=ks)
    tr = trace_mgdcm(system, np.zeros(2), p, p, 3.0, ArcLengthOptions(steps=60, turn_back="trace"))
    q = np.array([pt.q for pt in tr.points])
    d = -q[:, 0]  # apex
    u = np.array([pt.monitor_mm for pt in tr.points])  # load point
    lam = np.array([pt.load_factor for pt in tr.points])
    exact = _closed_form_load(d)
    assert np.abs(lam - exact).max() <= 1e-6  # N; the residual tolerance is 1e-7 N per dof
    assert np.abs(u - (d + lam / ks)).max() <= 1e-6  # mm; the series spring carries lambda
    du = np.diff(u)
    assert (np.maximum.accumulate(u) - u).max() > 0.2  # the load point moved back 0.2+ mm: followed, not jumped
    assert np.count_nonzero(np.diff(np.sign(du))) == 2  # turned back and forward again
    assert u[-1] == pytest.approx(3.0, abs=1e-9)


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


def test_arclength_twist_locked_reports_torque_and_agrees_at_small_stretch() -> None:
    model = build_model(Design.from_type("IOS-4", r0_mm=10.0, cells=2))
    arc = arclength_stretch(model, 8.0, ArcLengthOptions(steps=8, twist="locked")).path
    disp = stretch(model, 8.0, SolverOptions(steps=8, twist="locked"))
    assert abs(arc.increments[-1].torque_Nmm) > 0
    assert arc.increments[-1].torque_Nmm == pytest.approx(disp.increments[-1].torque_Nmm, rel=1e-5)
    assert arc.increments[-1].force_N == pytest.approx(disp.increments[-1].force_N, rel=1e-6)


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
    system, p = _von_mises()
    tr = trace_mgdcm(system, np.zeros(1), p, np.zeros(1), 1.0, ArcLengthOptions())
    assert tr.outcome == Outcome.MIN_INCREMENT and "does not move" in tr.message  # the load misses the monitor
    assert len(tr.points) == 1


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
