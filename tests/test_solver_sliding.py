"""The sliding-ribbon model: tie "ends", contact between ribbons, regularised Coulomb friction."""

from __future__ import annotations

import numpy as np
import pytest

from fd_pairs import check_pair_derivatives
from origami_spring import Design
from origami_spring.cli import EXIT_BAD_INPUT, main
from origami_spring.errors import InvalidParameterError
from origami_spring.geometry.topology import topology
from origami_spring.solver.contact import PairSet
from origami_spring.solver.friction import FrictionTerm, dissipated_work_mJ, friction_term
from origami_spring.solver.model import build_model
from origami_spring.solver.options import SolverOptions
from origami_spring.solver.trace import PathProblem, simulate


@pytest.fixture(scope="module")
def design() -> Design:
    return Design.from_type("IOS-4", cells=2)


def test_ends_tie_joins_ribbons_only_on_the_end_polygons() -> None:
    d = Design.from_type("IOS-4", cells=3)
    top = topology(d)
    tied, ends = build_model(d, tie="vertices"), build_model(d, tie="ends")
    assert ends.n_nodes > tied.n_nodes
    last = top.faces_index.max()
    end = (top.faces_index == 0) | (top.faces_index == last)
    fn = ends.facet_nodes
    end_nodes = set(fn[end].ravel())
    for f in range(top.n_faces):
        for g in range(f + 1, top.n_faces):
            if top.faces_ribbon[f] == top.faces_ribbon[g]:
                continue
            # facets of different ribbons meet only at nodes of the glued end polygons
            assert set(fn[f]) & set(fn[g]) <= end_nodes, (f, g)
    assert len(end_nodes) < ends.n_nodes - top.n_faces  # most vertex nodes are on one ribbon only
    # the end polygons of the k ribbons are glued where the tied model shares their vertices
    first = np.flatnonzero(top.faces_index == 0)
    assert set(fn[first[0]]) & set(fn[first[1]])


def test_friction_options_are_validated(design: Design) -> None:
    with pytest.raises(InvalidParameterError, match="friction_mu"):
        SolverOptions(friction_mu=-0.1)
    with pytest.raises(InvalidParameterError, match="friction_mu"):
        SolverOptions(friction_mu=float("nan"))
    with pytest.raises(InvalidParameterError, match="friction_mu"):  # friction needs contact
        PathProblem(build_model(design), SolverOptions(friction_mu=0.3))
    assert PathProblem(build_model(design, tie="ends"), SolverOptions()).contact is not None


@pytest.mark.parametrize("slip", [0.004, 0.05])  # inside the stick regularisation and sliding
def test_friction_gradient_and_hessian_match_finite_differences(slip: float) -> None:
    rng = np.random.default_rng(11)
    m = 30
    x = rng.normal(size=(4 * m, 3))
    pairs = np.arange(4 * m).reshape(m, 4)
    lam = rng.dirichlet([1, 1, 1], size=m)
    weights = np.concatenate([np.ones((m, 1)), -lam], axis=1)
    normal = rng.normal(size=(m, 3))
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    u = rng.normal(size=(m, 3))
    u -= np.einsum("pi,pi->p", u, normal)[:, None] * normal
    u *= (slip / np.linalg.norm(u, axis=1))[:, None]
    offset = np.einsum("pv,pvi->pi", weights, x[pairs]) - u
    term = FrictionTerm(pairs, weights, offset, normal, rng.uniform(0.5, 2.0, size=m), 0.4, 0.02)
    check_pair_derivatives(lambda y: term.evaluate(y, 2), x, pairs, 100.0, 0.02)
    e, _, h = term.evaluate(x, 2)
    assert np.all(e > 0)
    assert np.all(np.linalg.eigvalsh(h) > -1e-9 * np.abs(h).max())  # convex


def test_friction_term_has_no_pairs_without_contact_force(design: Design) -> None:
    from origami_spring.solver.contact import ContactLaw

    m = build_model(design, tie="ends")
    far = PairSet(np.array([0]), np.array([[m.facet_centre[-1], *m.facet_nodes[0, :3]]]), np.array([1.0]))
    term = friction_term(far, ContactLaw.for_model(m), m.x0, 0.3)
    assert term.pairs.shape == (0, 4)
    e, g, h = term.evaluate(m.x0, 2)
    assert e.shape == (0,) and g.shape == (0, 12) and h.shape == (0, 12, 12)


def _balance(design: Design, mu: float) -> tuple[float, float, np.ndarray]:
    m = build_model(design, tie="ends")
    r = simulate(m, 10.0, SolverOptions(steps=10, friction_mu=mu, contact=True))
    assert r.complete
    inc = r.increments
    w = np.array([i.stretch_mm for i in inc])
    f = np.array([i.force_N for i in inc])
    other = np.array([i.energy.other_mJ for i in inc])
    stored = np.array([i.energy.total_mJ for i in inc]) - other
    assert inc[-1].energy.contact_mJ > 0.0  # the ribbons are in contact along the path
    return float(np.trapezoid(f, w)), float(stored[-1] - stored[0]), other


def test_energy_balance_of_the_sliding_model_with_contact_within_1_percent(design: Design) -> None:
    """Work of the end force = stored energy gained (node-triangle and edge-edge contact on, friction off)."""
    work, stored, other = _balance(design, 0.0)
    assert np.all(other == 0.0)
    assert work == pytest.approx(stored, rel=0.01)


def test_friction_dissipates_non_negative_work_that_closes_the_balance(design: Design) -> None:
    work, stored, other = _balance(design, 0.3)
    dissipated = dissipated_work_mJ(other)
    assert np.all(other[1:] >= 0.0) and dissipated[-1] > 0.0
    assert np.all(np.diff(dissipated) >= 0.0)
    assert work == pytest.approx(stored + dissipated[-1], rel=0.02)


def test_cli_tie_ends_with_friction_runs_and_bad_friction_is_refused(tmp_path, capsys) -> None:
    out = tmp_path / "path.csv"
    args = ["simulate", "IOS-4", "--cells", "2", "--stretch", "4", "--steps", "4", "--quiet"]
    assert main([*args, "--tie", "ends", "--friction", "0.3", "-o", str(out)]) == 0
    assert out.exists()
    capsys.readouterr()
    for bad in (["--tie", "ends", "--friction", "-1"], ["--friction", "0.3"]):
        assert main([*args, *bad, "-o", str(tmp_path / "bad.csv")]) == EXIT_BAD_INPUT
        err = capsys.readouterr().err
        assert "--friction" in err and "Traceback" not in err
