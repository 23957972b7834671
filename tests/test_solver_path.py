"""The bar-and-hinge model and the path-following solver on small whole springs."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from origami_spring import Design
from origami_spring.cli import EXIT_BAD_INPUT, main
from origami_spring.errors import InvalidParameterError
from origami_spring.solver import PathConvergenceError, SolverOptions, relax, stretch, stretch_to, supports
from origami_spring.solver.assembly import Assembler
from origami_spring.solver.model import BENDING, PRIMARY_FOLD, SECONDARY_FOLD, Stiffness, build_model
from origami_spring.solver.results import CSV_COLUMNS, path_table, snap_throughs, summary
from origami_spring.solver.terms import model_terms


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-4", "IOS-6", "RIOS-8"])
@pytest.mark.parametrize("tie", ["vertices", "creases"])
def test_model_counts_and_rest_lengths_from_flat_pattern(name: str, tie: str) -> None:
    d = Design.from_type(name, cells=2)
    m = build_model(d, tie=tie)
    k, nf = d.k, d.layers
    # every polygon edge and fan bar has the flat sheet's length: a and r0
    assert np.allclose(m.bars.rest_length_mm[m.bar_kind == 0], d.side_mm)
    assert np.allclose(m.bars.rest_length_mm[m.bar_kind == 1], d.r0_mm)
    assert np.count_nonzero(m.hinge_kind == PRIMARY_FOLD) == k * (2 * d.cells - 1)
    n_secondary = 2 * nf if d.rigidized else 0
    assert np.count_nonzero(m.hinge_kind == SECONDARY_FOLD) == n_secondary
    assert np.count_nonzero(m.hinge_kind == BENDING) == 2 * k * nf - n_secondary
    # the start is the lattice at z~0 (Table S2), within ERRATA 7's small in-plane misfit
    strain = m.lattice_length_mm / m.bars.rest_length_mm - 1
    assert np.abs(strain).max() < 0.05
    assert 0 < m.z0 < 1 and "Table S2" in m.z0_source


def test_creases_tie_separates_only_vertices_off_every_crease() -> None:
    d = Design.from_type("IOS-6", cells=2)
    mv, mc = build_model(d, tie="vertices"), build_model(d, tie="creases")
    assert mc.n_nodes > mv.n_nodes
    # the extra nodes are copies of end vertices H_0..H_{k-1} and H_{2kn+1}..H_{2kn+k}
    assert mc.n_nodes - mv.n_nodes <= 2 * d.k * (d.k - 1)


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6"])
def test_assembled_tangent_matches_finite_differences(name: str) -> None:
    m = build_model(Design.from_type(name, cells=1))
    sup = supports(m, m.x0, "free")
    asm = Assembler.build(model_terms(m), sup)
    rng = np.random.default_rng(1)
    x = m.x0 + 0.05 * rng.normal(size=m.x0.shape)
    s = asm.system(x)
    kd = s.tangent.toarray()
    assert np.allclose(kd, kd.T, atol=1e-8 * np.abs(kd).max())
    eps = 1e-6
    for c in rng.choice(sup.n_free, size=12, replace=False):
        dq = np.zeros(sup.n_free)
        dq[c] = eps
        dx = sup.expand(dq).reshape(x.shape)
        fd = (asm.system(x + dx).residual - asm.system(x - dx).residual) / (2 * eps)
        assert np.abs(fd - kd[:, c]).max() <= 1e-5 * np.abs(kd).max()
    # gradient against the energy, full and reduced
    d = rng.normal(size=x.shape)
    e = (asm.energy(x + eps * d) - asm.energy(x - eps * d)) / (2 * eps)
    assert e == pytest.approx(float(asm.full_gradient(x) @ d.ravel()), rel=1e-5)
    assert np.allclose(sup.reduce(asm.full_gradient(x)), s.residual, rtol=1e-12, atol=1e-12 * np.abs(s.residual).max())


def test_relaxed_start_is_a_stable_zero_force_equilibrium() -> None:
    m = build_model(Design.from_type("IOS-4", cells=2))
    x, _ = relax(m)
    sup = supports(m, x, "free", axial_free=True)
    s = Assembler.build(model_terms(m), sup).system(x)
    assert np.abs(s.residual).max() < 1e-6
    assert np.linalg.eigvalsh(s.tangent.toarray())[0] > 0


def test_energy_balance_end_work_equals_stored_energy_within_1_percent() -> None:
    """The work of the end force along the path equals the stored energy gained (conservative)."""
    m = build_model(Design.from_type("IOS-4", cells=2))
    r = stretch(m, 16.0, SolverOptions(steps=64))
    cols = path_table(r)
    assert len(snap_throughs(r)) == 0  # a smooth stretch, so the trapezoid rule applies
    w = np.r_[0.0, [i.stretch_mm for i in r.increments[1:]]]
    work = float(np.trapezoid(cols["force_N"], w))
    stored = [i.energy.total_mJ for i in r.increments]
    assert work == pytest.approx(stored[-1] - stored[0], rel=0.01)


def test_locked_twist_reports_torque_and_no_rotation() -> None:
    m = build_model(Design.from_type("IOS-4", cells=2))
    free = stretch(m, 6.0, SolverOptions(steps=6))
    locked = stretch(m, 6.0, SolverOptions(steps=6, twist="locked"))
    assert abs(free.increments[-1].twist_rad) > 0.05 and free.increments[-1].torque_Nmm == 0.0
    assert abs(locked.increments[-1].twist_rad) < 0.2 * abs(free.increments[-1].twist_rad)
    assert abs(locked.increments[-1].torque_Nmm) > 0.0
    assert locked.increments[-1].force_N > free.increments[-1].force_N  # a held end is stiffer


def test_ios4_n2_stretches_to_z08_every_increment_converged(tmp_path) -> None:
    out, js = tmp_path / "run.csv", tmp_path / "run.json"
    code = main(["simulate", "IOS-4", "--cells", "2", "--to", "0.8", "-o", str(out), "--summary", str(js), "-q"])
    assert code == 0
    rows = list(csv.DictReader(out.open()))
    assert tuple(rows[0]) == CSV_COLUMNS
    assert all(float(r["residual"]) <= 1e-7 for r in rows)  # each recorded row is an equilibrium
    assert float(rows[-1]["z"]) == pytest.approx(0.8, abs=1e-9)
    assert float(rows[0]["z"]) == pytest.approx(0.242)  # Table S2 z~0 of IOS-4
    forces = [float(r["force_N"]) for r in rows]
    assert forces[-1] > 10 * max(forces[: len(forces) // 4])  # it locks: the force rises steeply
    s = json.loads(js.read_text())
    assert s["all_converged"] and s["complete"] and s["dofs"] == 3 * s["nodes"]


def test_impossible_requests_fail_cleanly(tmp_path, capsys) -> None:
    out = tmp_path / "x.csv"
    # past full extension: longer than the unfolded ribbon
    assert main(["simulate", "IOS-4", "--cells", "2", "--stretch", "500", "-o", str(out), "-q"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "origami-spring: error: invalid --to/--stretch" in err and "full extension" in err
    assert main(["simulate", "IOS-4", "--to", "1.2", "-o", str(out), "-q"]) == EXIT_BAD_INPUT
    # a zero stiffness
    assert main(["simulate", "IOS-4", "--crease-stiffness", "0", "-o", str(out), "-q"]) == EXIT_BAD_INPUT
    assert "invalid --crease-stiffness" in capsys.readouterr().err
    assert not out.exists()
    with pytest.raises(InvalidParameterError):
        Stiffness.from_material(Design.from_type("IOS-4")).with_crease(0.0, "zero")


def test_nonconvergence_keeps_only_converged_increments() -> None:
    m = build_model(Design.from_type("IOS-4", cells=2))
    opts = SolverOptions(steps=2, max_iterations=2, min_increment_ratio=0.25)
    with pytest.raises(PathConvergenceError, match="did not converge") as info:
        stretch(m, 30.0, opts)
    partial = info.value.partial
    assert partial is not None and not partial.complete
    assert all(i.residual_N <= opts.residual_tol_N for i in partial.increments)
    assert summary(partial)["complete"] is False


def test_outputs_mesh_and_energy_map_are_written(tmp_path) -> None:
    import trimesh

    from origami_spring.solver.results import write_deformed_mesh, write_energy_map_png

    rs = [stretch(build_model(Design.from_type(n, cells=1)), 3.0, SolverOptions(steps=3)) for n in ("IOS-4", "RIOS-4")]
    glb = write_deformed_mesh(rs[0], tmp_path / "final.glb")
    ply = write_deformed_mesh(rs[1], tmp_path / "final.ply", field="strain")
    mesh = trimesh.load(ply, process=False)
    assert mesh.faces.shape[0] == rs[1].model.facet_nodes.shape[0] * 2  # squares in two fan triangles
    assert glb.stat().st_size > 0
    points = len(rs[0].increments)
    allowed = rf"invalid index: got {points}; allowed: an integer in \[-{points}, {points - 1}\]"
    with pytest.raises(InvalidParameterError, match=allowed):
        write_deformed_mesh(rs[0], tmp_path / "late.glb", index=points)
    assert not (tmp_path / "late.glb").exists()
    png = write_energy_map_png(rs, tmp_path / "map.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_calibration_to_table_s2_force_curve_reduces_the_misfit() -> None:
    """Crease stiffness fitted to Eq. 8 with Table S2's constants (RIOS-4, n = 2 for speed)."""
    from origami_spring.solver.calibrate import calibrate_crease_stiffness, table_s2_force

    d = Design.from_type("RIOS-4", cells=2)
    cal = calibrate_crease_stiffness(d, iterations=1, steps=15)
    ref = table_s2_force(d)(cal.z)
    start = build_model(d)
    r0 = stretch(start, (0.6 - start.z0) * 1.205 * d.l_f_mm, SolverOptions(steps=15))
    f0 = np.interp(cal.z, path_table(r0)["z"], path_table(r0)["force_N"])
    assert cal.rms_N < float(np.sqrt(np.mean((f0 - ref) ** 2)))
    assert "calibrated" in cal.stiffness.source


def test_negative_pivots_count_negative_eigenvalues() -> None:
    import scipy.sparse as sp

    from origami_spring.solver import negative_pivots
    from origami_spring.solver.linear import LINEAR_SOLVERS, Pattern, linear_solver

    m = build_model(Design.from_type("IOS-4", cells=2))
    sup = supports(m, m.x0, "free")
    asm = Assembler.build(model_terms(m), sup)
    kr = asm.system(m.x0 + 0.3 * np.random.default_rng(2).normal(size=m.x0.shape)).tangent
    for shift in (0.0, 1.0, 50.0):
        a = (kr - shift * sp.identity(kr.shape[0], format="csr")).tocsr()
        expected = int(np.count_nonzero(np.linalg.eigvalsh(a.toarray()) < 0))
        assert expected > 0
        assert negative_pivots(a) == expected
        for name in LINEAR_SOLVERS:  # every linear solver answers the inertia
            solver = linear_solver(name)
            f = solver.factor(a.data, solver.analyse(Pattern.of(a)))
            assert f is not None and f.negative_pivots == expected


def test_stretch_and_back_returns_to_the_free_state_and_dissipates_only_at_snaps(tmp_path) -> None:
    """Note S4 loading "and back": unloading retraces loading until the first snap; the loop work >= 0."""
    path = tmp_path / "back.csv"
    code = main(["simulate", "IOS-4", "--cells", "2", "--to", "0.8", "--steps", "40", "--back", "-q", "-o", str(path)])
    assert code == 0
    rows = list(csv.DictReader(path.open()))
    stretch_mm = np.array([float(r["length_mm"]) for r in rows]) - float(rows[0]["length_mm"])
    force = np.array([float(r["force_N"]) for r in rows])
    peak = int(np.argmax(stretch_mm))
    assert 0 < peak < len(rows) - 1
    assert stretch_mm[-1] == pytest.approx(0.0, abs=1e-9)
    assert abs(force[-1]) < 0.01 * force.max()  # back at (a) free state
    up_s, up_f = stretch_mm[: peak + 1], force[: peak + 1]
    down_s, down_f = stretch_mm[peak:][::-1], force[peak:][::-1]
    early = down_s < 0.25 * up_s[-1]  # well before the locking region and its snaps
    np.testing.assert_allclose(np.interp(down_s[early], up_s, up_f), down_f[early], atol=0.02 * force.max())
    loop_work = float(np.trapezoid(force, stretch_mm))  # closed path: work put in = energy dissipated
    assert loop_work > -1e-3 * float(np.trapezoid(up_f, up_s))


def test_back_is_for_displacement_control_only(tmp_path, capsys) -> None:
    code = main(
        ["simulate", "IOS-4", "--cells", "1", "--control", "arclength", "--back", "-o", str(tmp_path / "a.csv")]
    )
    assert code == EXIT_BAD_INPUT and "--back" in capsys.readouterr().err


def test_stretch_to_returns_the_converged_part_instead_of_raising() -> None:
    model = build_model(Design.from_type("IOS-4", cells=1))
    full = stretch_to(model, 0.5, SolverOptions(steps=10))
    lam, _ = model.design.lambda_for_paper_description
    assert full.complete
    assert full.increments[-1].stretch_mm == pytest.approx((0.5 - model.z0) * lam * model.design.l_f_mm)
    m2 = build_model(Design.from_type("IOS-4", cells=2))  # the failing case of the test above, via stretch_to
    lam2, _ = m2.design.lambda_for_paper_description
    cut = stretch_to(
        m2, m2.z0 + 30.0 / (lam2 * m2.design.l_f_mm), SolverOptions(steps=2, max_iterations=2, min_increment_ratio=0.25)
    )
    assert not cut.complete and cut.outcome.value == "min_increment"


def _lowest_mode_of(k: object) -> np.ndarray | None:
    """The saddle check's lowest mode of a scipy matrix ``k``, on its pattern with every diagonal entry (explicit
    zeros kept) and the envelope factorisation, as a stage passes them."""
    import scipy.sparse as sp

    from origami_spring.solver.linear import BandedLDL, Pattern
    from origami_spring.solver.trace import _lowest_mode

    coo = sp.coo_matrix(k)
    n, every = coo.shape[0], np.arange(coo.shape[0])
    rows, cols = np.concatenate([coo.row, every]), np.concatenate([coo.col, every])
    m = sp.csr_matrix((np.concatenate([coo.data, np.zeros(n)]), (rows, cols)), shape=(n, n))
    m.sum_duplicates()
    pattern = Pattern.of(m)
    solver = BandedLDL()
    analysis = solver.analyse(pattern)
    return _lowest_mode(m.data, pattern, lambda data: solver.factor(data, analysis))


def test_a_saddle_is_left_on_the_same_side_whatever_the_eigenvector_sign(monkeypatch: pytest.MonkeyPatch) -> None:
    """IOS-4 n = 2 ends its rest-length ramp on a saddle (one negative pivot); the relaxation pushes along the
    lowest mode to the side of lower energy, so the relaxed state is the same when the eigensolver returns
    the mode with the other sign."""
    from origami_spring.solver import trace

    model = build_model(Design.from_type("IOS-4", r0_mm=10.0, cells=2))
    modes: list[np.ndarray] = []
    lowest = trace._lowest_mode

    def recorded(flip: bool, *args: object) -> np.ndarray | None:
        mode = lowest(*args)  # type: ignore[arg-type]
        assert mode is not None
        modes.append(mode)
        return -mode if flip else mode

    states = []
    for flip in (False, True):
        monkeypatch.setattr(trace, "_lowest_mode", lambda *args, flip=flip: recorded(flip, *args))
        states.append(trace.relax(model, SolverOptions())[0])
    assert len(modes) == 2  # the saddle was met in both runs
    np.testing.assert_array_equal(states[0], states[1])


def test_lowest_mode_by_lanczos_equals_the_dense_eigenvector() -> None:
    """Above STABILITY_CHECK_MAX_DOFS the saddle check's shift-invert Lanczos (on the envelope L D L^T) finds
    the eigenvector LAPACK finds, to round-off: a banded random symmetric matrix with a spread spectrum
    (diagonal 1 ... 1e4), shifted to one negative eigenvalue."""
    import scipy.sparse as sp

    from origami_spring.solver.trace import STABILITY_CHECK_MAX_DOFS

    rng = np.random.default_rng(3)
    n = STABILITY_CHECK_MAX_DOFS + 100
    bands = [rng.uniform(-1.0, 1.0, n - d) for d in (1, 2, 5)]
    k = sp.diags([10.0 ** rng.uniform(0, 4, n), *bands, *bands], [0, 1, 2, 5, -1, -2, -5], format="csr")
    dense = k.toarray()
    first, second = np.linalg.eigvalsh(dense)[:2]
    k = sp.csr_matrix(k - 0.5 * (first + second) * sp.identity(n))  # the lowest eigenvalue alone below 0
    vals, vecs = np.linalg.eigh(k.toarray())
    assert vals[0] < 0.0 < vals[1]
    expected = vecs[:, 0] if vecs[np.argmax(np.abs(vecs[:, 0])), 0] > 0.0 else -vecs[:, 0]
    mode = _lowest_mode_of(k)
    assert mode is not None
    assert np.abs(mode - expected).max() < 1e-9


@pytest.mark.parametrize("shifted", [True, False])
def test_lowest_mode_above_the_dense_limit_is_the_most_negative_eigenvector(shifted: bool) -> None:
    """The shift-invert Lanczos of the saddle check (more dofs than STABILITY_CHECK_MAX_DOFS) on a stiff
    chain, 1e3 tridiag(-1, 2, -1) minus a small shift: eigenvalues 1e3 (2 - 2 cos(j pi / (n + 1))) - c with
    the sine modes; c = 2e-3 makes the first one negative (-1e-3) beside a largest one of ~4e3, as for a
    spring's soft saddle beside its stiff bars. Without c the lowest one is positive and still found."""
    import scipy.sparse as sp

    from origami_spring.solver.trace import STABILITY_CHECK_MAX_DOFS

    n = max(3000, STABILITY_CHECK_MAX_DOFS + 500)  # c below makes the first mode negative from n ~ 2300 on
    c = 2e-3 if shifted else 0.0
    k = sp.diags([-1e3 * np.ones(n - 1), 2e3 * np.ones(n) - c, -1e3 * np.ones(n - 1)], [-1, 0, 1], format="csr")
    mode = _lowest_mode_of(k)
    assert mode is not None
    exact = np.sin(np.pi * np.arange(1, n + 1) / (n + 1))
    exact /= np.linalg.norm(exact)
    assert abs(abs(float(mode @ exact)) - 1.0) < 1e-8
    assert mode[np.argmax(np.abs(mode))] > 0.0  # the sign fixed by the largest component
    value = float(mode @ (k @ mode))
    assert (value < 0.0) == shifted


def test_lowest_mode_of_a_tangent_without_a_diagonal_scale_is_not_searched() -> None:
    """Above the dense limit, an all-zero (or non-finite) diagonal gives no shift to start from: None, at once."""
    import scipy.sparse as sp

    from origami_spring.solver.trace import STABILITY_CHECK_MAX_DOFS

    n = STABILITY_CHECK_MAX_DOFS + 10
    assert _lowest_mode_of(sp.csr_matrix((n, n))) is None
    assert _lowest_mode_of(sp.diags([np.full(n, np.nan)], [0], format="csr")) is None


def test_cli_calibration_that_cannot_reach_the_curve_is_not_converged(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    """IOS-4 n = 2: the crease-stiffness fit to Table S2's curve leaves the positive stiffnesses. That is a
    fit that did not converge (exit 3, nothing written), not a bad input naming a parameter the user never
    gave (it said "invalid reference")."""
    from origami_spring.cli import EXIT_NOT_CONVERGED

    out = tmp_path / "cal.csv"
    assert main(["simulate", "IOS-4", "--cells", "2", "--calibrate", "-q", "-o", str(out)]) == EXIT_NOT_CONVERGED
    err = capsys.readouterr().err
    assert "not converged: calibrating the crease stiffness of IOS-4 (n = 2" in err and "reference" not in err
    assert not out.exists()


def test_cli_locked_twist_reports_its_torque(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    """With --twist locked the end torque is the result: on the closing line and in the summary's final block
    (with the CSV's last row), as the free run gives its twist."""
    out, js = tmp_path / "lk.csv", tmp_path / "lk.json"
    args = ["simulate", "IOS-4", "--cells", "2", "--twist", "locked", "--to", "0.5", "-o", str(out)]
    assert main([*args, "--summary", str(js)]) == 0
    line = capsys.readouterr().err
    final = json.loads(js.read_text())["final"]
    last = list(csv.DictReader(out.open()))[-1]
    assert final["torque_Nmm"] == pytest.approx(float(last["torque_Nmm"]), rel=1e-9) and final["torque_Nmm"] != 0.0
    assert f"torque {final['torque_Nmm']:.4g} N mm" in line
    assert main(["simulate", "IOS-4", "--cells", "2", "--to", "0.5", "-o", str(out)]) == 0
    assert "torque" not in capsys.readouterr().err
