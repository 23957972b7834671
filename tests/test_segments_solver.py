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
from origami_spring.geometry.segmented import fold_segments
from origami_spring.geometry.segments import SpringDesign
from origami_spring.solver import SolverOptions, stretch
from origami_spring.solver.model import BENDING, PRIMARY_FOLD, SECONDARY_FOLD, build_model, free_state_z
from origami_spring.solver.segments_model import SeriesComparison, build_segments_model, compare_with_series

#: Every test here on one xdist worker, so that the cached runs are traced once (``--dist loadgroup``).
pytestmark = pytest.mark.xdist_group("segments_solver")

STRETCH_MM = 6.0
FLIP = "IOS-4:2:right,IOS-4:2:left"


@cache
def _run(spec: str) -> SeriesComparison:
    spring = SpringDesign.from_spec(spec)
    model = build_segments_model(spring)
    r = stretch(model, STRETCH_MM, SolverOptions(steps=6))
    assert r.complete
    return compare_with_series(spring, model, r)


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
