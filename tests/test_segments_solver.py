"""``simulate --segments``: the multi-segment model (one chirality and glued chirality flips) against the
uniform model, the lattice and the series model.

Twists are compared the same way for uniform and segmented springs: every segment's twist and
extension measured at its end facets (both ends alike), against the lattice's twist of that segment
at that extension (``SeriesComparison.lattice_error``). The uniform solver's largest error along the
path (RIOS-4 and IOS-4, n = 2, 6 mm in 6 increments) is the tolerance the segmented springs must meet.
"""

from __future__ import annotations

import math
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from origami_spring import Design, folding_angles
from origami_spring.cli import main
from origami_spring.errors import InvalidParameterError
from origami_spring.geometry.segmented import fold_segments
from origami_spring.geometry.segments import SpringDesign
from origami_spring.solver import SolverOptions, stretch
from origami_spring.solver.model import BENDING, PRIMARY_FOLD, SECONDARY_FOLD, build_model, free_state_z
from origami_spring.solver.segments_model import SeriesComparison, build_segments_model, compare_with_series
from origami_spring.solver.segments_series import SolverForceCurve, compare_with_solver_series, force_curve

#: Every test here on one xdist worker, so that the cached runs are traced once (``--dist loadgroup``).
pytestmark = pytest.mark.xdist_group("segments_solver")

STRETCH_MM = 6.0
FLIP = "IOS-4:2:right,IOS-4:2:left"


@cache
def _run(spec: str, stretch_mm: float = STRETCH_MM) -> SeriesComparison:
    spring = SpringDesign.from_spec(spec)
    model = build_segments_model(spring)
    r = stretch(model, stretch_mm, SolverOptions(steps=6))
    assert r.complete
    return compare_with_series(spring, model, r)


def test_cli_says_out_of_range_where_the_series_model_ends(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """At the default target the segments pass the lattice's full extension: the comparison says so instead of
    printing nan, and gives no series total (a sum over nan read "twist 0 rad")."""
    out = tmp_path / "x.csv"
    assert main(["simulate", "--segments", "RIOS-4:2,IOS-4:4,RIOS-4:2", "-q", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "out of range" in err and "nan" not in err.lower() and "twist 0 rad" not in err
    assert "solver per segment" in err


@pytest.fixture(scope="module")
def uniform_tolerance() -> float:
    """The uniform solver's largest relative twist error against the lattice along the path."""
    return max(float(_run(spec).lattice_error().max()) for spec in ("RIOS-4:2", "IOS-4:2"))


def test_one_segment_model_is_the_uniform_model() -> None:
    a = build_segments_model(SpringDesign.from_spec("RIOS-4:2"))
    b = build_model(Design.from_type("RIOS-4", cells=2))
    np.testing.assert_allclose(a.x0, b.x0, atol=1e-12)
    np.testing.assert_allclose(a.hinges.rest_angle, b.hinges.rest_angle, atol=1e-9)
    assert np.array_equal(a.hinge_kind, b.hinge_kind) and a.z0 == b.z0


@pytest.mark.parametrize("tie", ["bogus", "", None, 3])
def test_segments_model_refuses_an_unknown_tie_naming_it(tie: object) -> None:
    with pytest.raises(InvalidParameterError, match="tie"):
        build_segments_model(SpringDesign.from_spec("IOS-4:1:right,IOS-4:1:left"), tie=tie)  # type: ignore[arg-type]


def test_secondary_fold_hinges_only_in_rios_segment_facets() -> None:
    spring = SpringDesign.from_spec("IOS-4:1,RIOS-4:1,IOS-4:1")
    m = build_segments_model(spring)
    k = spring.k
    fan = m.hinge_kind[-m.facet_nodes.shape[0] * 2 * k :].reshape(-1, 2 * k)
    rigid = np.repeat([False, True, False], 2 * k)
    assert np.all(fan[rigid][:, [0, k]] == SECONDARY_FOLD)
    assert np.all(fan[~rigid] == BENDING)
    bend = m.hinge_kind == BENDING
    assert np.all(m.hinges.stiffness_per_length[bend] == m.stiffness.bending_N_per_rad)


@pytest.mark.parametrize("spec", ["IOS-6:1:right,IOS-6:1:left", "IOS-4:2:left,IOS-4:2:right"])
def test_equal_and_opposite_segments_are_mirror_images_through_the_glued_joint(spec: str) -> None:
    spring = SpringDesign.from_spec(spec)
    sf = fold_segments(spring, [0.0, 0.3, 0.6])
    (joint,) = sf.joints
    assert joint.gap_mm[0] < 1e-12  # folded flat, the glued polygons coincide vertex for vertex
    faces = sf.topology.faces_vertices
    lower = np.unique(faces[sf.faces_run == 0])
    upper = np.unique(faces[sf.faces_run == 1])
    for x in sf.vertices_coords[1:]:
        zc = x[faces[joint.faces[0]], 2].mean()
        mirrored = x[lower] * [1.0, 1.0, -1.0] + [0.0, 0.0, 2.0 * zc]
        d = np.linalg.norm(mirrored[:, None, :] - x[upper][None, :, :], axis=-1).min(axis=1)
        assert d.max() < 1e-9
        # a glued pair is a vertex and its mirror image
        lo, up = x[joint.vertex_pairs[:, 0]], x[joint.vertex_pairs[:, 1]]
        np.testing.assert_allclose(lo * [1.0, 1.0, -1.0] + [0.0, 0.0, 2.0 * zc], up, atol=1e-9)


def test_flip_model_shares_one_set_of_nodes_at_the_glued_polygon() -> None:
    spring = SpringDesign.from_spec(FLIP)
    m = build_segments_model(spring)
    halves = [build_model(Design.from_type("IOS-4", cells=2)) for _ in range(2)]
    k, lower_top = spring.k, 2 * spring.k * 2 - 1
    assert m.n_nodes == sum(h.n_nodes for h in halves) - (2 * k + 1)
    assert set(m.facet_nodes[lower_top].tolist()) == set(m.facet_nodes[lower_top + 1].tolist())
    assert m.facet_centre[lower_top] == m.facet_centre[lower_top + 1]
    assert m.bottom_centre == m.facet_centre[0] and m.top_centre == m.facet_centre[-1]


def test_flip_rest_angles_are_each_segments_omega1_dihedral_errata_8() -> None:
    spring = SpringDesign.from_spec("RIOS-4:1:right,IOS-4:2:left")
    m = build_segments_model(spring)
    sf = fold_segments(spring, [0.5])
    centre_facet = {int(c): f for f, c in enumerate(m.facet_centre)}
    prim = np.flatnonzero(m.hinge_kind == PRIMARY_FOLD)
    theta = m.hinges.rest_angle[prim]
    assert np.all(theta < math.pi)  # the mirrored segment's hinges read the fold as the small angle too
    seg = sf.faces_segment[[centre_facet[int(c)] for c in m.hinges.nodes[prim, 0]]]
    for i, design in enumerate(spring.designs()):
        expected = folding_angles(design, free_state_z(design)[0]).omega1_dihedral[0]
        np.testing.assert_allclose(theta[seg == i], expected, rtol=1e-12)
    assert set(seg.tolist()) == {0, 1}


def test_flip_converges_with_equal_and_opposite_segment_twists(uniform_tolerance: float) -> None:
    c = _run(FLIP)
    tw, lat = c.twist_rad[1:], c.lattice_twist_rad[1:]
    assert np.all(tw[:, 0] > 0) and np.all(tw[:, 1] < 0)
    # mirror symmetric through the joint: the ends do not turn against each other (measured: 0 to
    # round-off up to 5 mm, 0.9 % of one segment's twist at 6 mm where the path leaves the symmetric state)
    assert np.all(np.abs(tw.sum(axis=1)) <= 0.02 * np.abs(tw[:, 0]))
    # the joint turns by the lower segment's twist: against the lattice as closely as a uniform spring
    joint_error = np.abs(tw[:, 0] - lat[:, 0]) / np.abs(lat[:, 0])
    assert joint_error.max() <= uniform_tolerance
    assert c.series_twist_rad[-1].sum() == 0.0 and c.series_twist_rad[-1, 0] > 0


def test_flip_mirror_image_negates_the_twists() -> None:
    a, b = _run(FLIP), _run("IOS-4:2:left,IOS-4:2:right")
    np.testing.assert_allclose(b.twist_rad, -a.twist_rad, rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(b.force_N, a.force_N, rtol=1e-7, atol=1e-12)


def test_flip_force_follows_the_series_model_as_closely_as_the_uniform_spring() -> None:
    """The series model gives a flip and the uniform spring of its cells the same tension force."""
    flip, uniform = _run(FLIP), _run("IOS-4:4")
    np.testing.assert_allclose(flip.series_force_N, uniform.series_force_N, rtol=1e-12)
    f_err = abs(flip.force_N[-1] - flip.series_force_N[-1]) / flip.series_force_N[-1]
    u_err = abs(uniform.force_N[-1] - uniform.series_force_N[-1]) / uniform.series_force_N[-1]
    assert flip.force_N[-1] > 0 and f_err <= u_err


@pytest.mark.parametrize("spec", ["RIOS-4:1,IOS-4:1", "IOS-4:1,RIOS-4:1"])
def test_mixed_spring_twist_within_the_uniform_tolerance(spec: str, uniform_tolerance: float) -> None:
    """The issue's criterion, both measured the same way (module docstring): mixed error <= uniform error."""
    c = _run(spec)
    assert np.all(c.twist_rad[1:] > 0)
    assert c.lattice_error().max() <= uniform_tolerance


def test_mixed_spring_mirror_image() -> None:
    a, b = _run("RIOS-4:1,IOS-4:1"), _run("RIOS-4:1:left,IOS-4:1:left")
    np.testing.assert_allclose(b.twist_rad, -a.twist_rad, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(b.force_N, a.force_N, rtol=1e-9, atol=1e-12)


def test_cli_simulates_a_chirality_flip(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "x.csv"
    code = main(
        ["simulate", "--segments", "IOS-4:1:right,IOS-4:1:left", "--stretch", "3", "--steps", "3", "-o", str(out)]
    )
    err = capsys.readouterr().err
    assert code == 0 and out.is_file()
    assert "series model (IOS-4:1:right,IOS-4:1:left)" in err and "solver per segment" in err
    assert len(out.read_text(encoding="utf-8").splitlines()) == 1 + 4  # header, free state, 3 increments


@pytest.fixture(scope="module")
def solver_curves() -> dict[str, SolverForceCurve]:
    """Each type's uniform n = 2 run to 12 mm (6 mm per cell: any share of 6 mm a one-cell segment can take)."""
    return {name: force_curve(_run(f"{name}:2", 2 * STRETCH_MM)) for name in ("RIOS-4", "IOS-4")}


def test_solver_force_curves_increase_but_a_one_cell_ios_run_does_not(
    solver_curves: dict[str, SolverForceCurve],
) -> None:
    for curve in solver_curves.values():
        assert curve.cells == 2 and np.all(np.diff(curve.force_N) > 0) and curve.stretch_per_cell_mm[-1] == 6.0
    with pytest.raises(InvalidParameterError, match="increases strictly"):
        force_curve(_run("IOS-4:1"))  # its two held end facets push it at 1 mm (measured -0.03 N)


def test_uniform_prediction_is_the_series_model(solver_curves: dict[str, SolverForceCurve]) -> None:
    """One segment: the split is the whole stretch, the force the run's own curve, the twist the lattice's at it."""
    c = _run("RIOS-4:2")
    x = compare_with_solver_series(c, solver_curves)
    np.testing.assert_allclose(x.prediction.extension_mm[:, 0], c.stretch_mm, atol=1e-12)
    # the curve's 2 mm breakpoints are every other increment here; between them it is linear (measured 1.9 %)
    np.testing.assert_allclose(x.prediction.force_N[::2], c.force_N[::2], rtol=1e-6, atol=1e-12)  # two runs, one path
    np.testing.assert_allclose(x.prediction.force_N, c.force_N, rtol=0.02, atol=1e-12)
    np.testing.assert_allclose(x.prediction.twist_rad[1:], c.series_twist_rad[1:], rtol=1e-6)


def test_mixed_spring_twist_against_the_series_laws_with_solver_stiffness(
    solver_curves: dict[str, SolverForceCurve],
) -> None:
    """The issue's criterion with the series laws themselves: the mixed spring's total-twist error against
    the series split by the solver's own force curves <= the uniform solver's error against its model
    (the lattice at the end stretch), both measured here, along the path and at the end. Measured: mixed
    0.432 along the path, 0.252 at 6 mm; uniform 0.510 (IOS-4 n 2 at 1 mm) and 0.254 (RIOS-4 n 2 at 6 mm)."""
    uniform = [compare_with_solver_series(_run(s), solver_curves).twist_error() for s in ("RIOS-4:2", "IOS-4:2")]
    mixed = compare_with_solver_series(_run("RIOS-4:1,IOS-4:1"), solver_curves)
    err = mixed.twist_error()
    assert np.all(np.isfinite(err))
    assert err.max() <= max(float(u.max()) for u in uniform)
    assert err[-1] <= max(float(u[-1]) for u in uniform)
    # the series split puts more of the stretch into the IOS cell, as the solver does
    solver_share, predicted_share = mixed.extension_share()
    assert np.all(solver_share[:, 1] > 0.5) and np.all(predicted_share[:, 1] > 0.5)


def test_mixed_spring_force_equals_the_series_force_with_solver_stiffness(
    solver_curves: dict[str, SolverForceCurve],
) -> None:
    """One end force through both segments: the prediction's force is each curve's at its segment's share,
    and the solver's end force matches it within 5 % (measured <= 4.4 %; the Table S2 series model: 4 %,
    by the cancellation of two misranked types)."""
    mixed = compare_with_solver_series(_run("RIOS-4:1,IOS-4:1"), solver_curves)
    p = mixed.prediction
    for i, name in enumerate(("RIOS-4", "IOS-4")):
        curve = solver_curves[name]
        np.testing.assert_allclose(
            np.interp(p.extension_mm[1:, i], curve.stretch_per_cell_mm, curve.force_N), p.force_N[1:], rtol=1e-9
        )
    np.testing.assert_allclose(p.extension_mm.sum(axis=1), mixed.solver.stretch_mm, atol=1e-9)
    assert mixed.force_error().max() <= 0.05


def test_a_left_handed_spring_that_starts_on_a_saddle_is_the_mirror_of_the_right_handed_one() -> None:
    """IOS-4 n = 2 relaxes onto a saddle; the relaxation leaves it on the side of lower energy, which the
    mirror image shares, so the left-handed spring follows the mirror path: the same force, the opposite
    twist (with the eigenvector's own sign the left-handed one had landed on another branch: 0.23 N and
    -0.172 rad at 6 mm against 0.40 N and 0.158 rad)."""
    right, left = (SpringDesign.from_spec(s) for s in ("IOS-4:2", "IOS-4:2:left"))
    runs = [stretch(build_segments_model(s), STRETCH_MM, SolverOptions(steps=6)) for s in (right, left)]
    assert all(r.complete for r in runs)
    force = [np.array([i.force_N for i in r.increments]) for r in runs]
    twist = [np.array([i.twist_rad for i in r.increments]) for r in runs]
    np.testing.assert_allclose(force[1], force[0], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(twist[1], -twist[0], rtol=1e-6, atol=1e-9)
    assert twist[0][-1] > 0.1  # right-handed: a real twist, not a symmetric zero
