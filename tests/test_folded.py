"""The whole folded spring: isometry, the flat stack at z~ = 0, identities, folding angles."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from origami_spring import Design, fold, folding_angle_derivatives, folding_angles, topology
from origami_spring.geometry.topology import FREE, PRIMARY, SECONDARY

TYPES = [f"{p}IOS-{2 * k}" for k in range(2, 7) for p in ("", "R")]


@given(name=st.sampled_from(TYPES), z=st.floats(0.0, 0.99), cells=st.integers(1, 4))
def test_every_polygon_edge_has_length_a(name: str, z: float, cells: int) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=cells)
    f = fold(d, z)
    lengths = f.edge_lengths()[0]
    polygon = f.topology.edges_kind != SECONDARY
    np.testing.assert_allclose(lengths[polygon], d.side_mm, rtol=1e-9)


@pytest.mark.parametrize("name", TYPES)
def test_zero_extension_is_flat_stack_of_regular_polygons(name: str) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=2)
    f = fold(d, 0.0)
    facets = f.faces_coords(0)
    assert np.all(facets[..., 2] == 0.0)
    np.testing.assert_allclose(np.linalg.norm(facets[..., :2], axis=-1), d.r0_mm, rtol=1e-12)
    # consecutive vertices of every facet are a/r0 apart and turn the same way (convex regular polygon)
    ang = np.unwrap(np.arctan2(facets[..., 1], facets[..., 0]), axis=1)
    np.testing.assert_allclose(np.diff(ang, axis=1), math.pi / d.k, atol=1e-12)


@pytest.mark.parametrize("name", TYPES)
def test_identities(name: str) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=3)
    t = topology(d)
    assert t.n_faces == 2 * d.k * d.cells
    for ribbon in range(d.k):
        faces = np.flatnonzero(t.faces_ribbon == ribbon)
        assert faces.size == 2 * d.cells
        np.testing.assert_array_equal(t.faces_index[faces], np.arange(2 * d.cells))
        e = t.edges_ribbon == ribbon
        assert np.count_nonzero(e & (t.edges_kind == PRIMARY)) == 2 * d.cells - 1
        assert np.count_nonzero(e & (t.edges_kind == SECONDARY)) == (2 * d.cells if d.rigidized else 0)
    # a primary crease joins facets t and t+k of the same ribbon and lies on the k-1 facets between
    for e in t.edges_of(PRIMARY):
        f0, f1 = t.edges_faces[e]
        assert f1 == f0 + d.k and t.faces_ribbon[f0] == t.faces_ribbon[f1]
        u, v = t.edges_vertices[e]
        for between in range(f0 + 1, f1):
            ring = np.r_[t.faces_vertices[between], t.faces_vertices[between][:1]]
            pairs = set(itertools.pairwise(ring))
            assert (u, v) in pairs
    assert set(np.unique(t.edges_assignment[t.edges_kind == FREE])) == {"B"}
    assert set(np.unique(t.edges_assignment[t.edges_kind != FREE])) <= {"M", "V"}


def _front_normal(points: np.ndarray, face_index: int) -> np.ndarray:
    n = np.sum(np.cross(points, np.roll(points, -1, axis=0)), axis=0)
    n = n / np.linalg.norm(n)
    return n if face_index % 2 == 0 else -n  # odd polygons are flipped in the sheet


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-4", "RIOS-6", "RIOS-8", "RIOS-10"])
def test_mountain_valley_follow_from_the_3d_geometry(name: str) -> None:
    """Valley = the crease folds the printed (front) sides towards each other."""
    d = Design.from_type(name, r0_mm=10.0, cells=2)
    f = fold(d, 0.5)
    t = f.topology
    x = f.vertices_coords[0]
    for e in t.edges_of(PRIMARY):
        fa, fb = t.edges_faces[e]
        na = _front_normal(x[t.faces_vertices[fa]], int(t.faces_index[fa]))
        cb = x[t.faces_vertices[fb]].mean(axis=0) - x[t.edges_vertices[e]].mean(axis=0)
        valley = float(na @ cb) > 0  # the next facet lies on the front side of this one
        assert t.edges_assignment[e] == ("V" if valley else "M")
    for e in t.edges_of(SECONDARY):
        face = int(t.edges_faces[e, 0])
        pts = x[t.faces_vertices[face]]
        k = d.k
        mid = 0.5 * (pts[0] + pts[k])
        sides = 0.5 * (pts[1:k].mean(axis=0) + pts[k + 1 :].mean(axis=0))
        valley = float(_front_normal(pts, int(t.faces_index[face])) @ (sides - mid)) > 0
        assert t.edges_assignment[e] == ("V" if valley else "M")


def test_errata8_omega1_dihedral_ios4() -> None:
    a = folding_angles(Design.from_type("IOS-4"), 0.5)
    assert a.omega1[0] == pytest.approx(0.691, abs=5e-4)
    assert a.omega1_dihedral[0] == pytest.approx(0.701, abs=5e-4)


@pytest.mark.parametrize("name", ["IOS-4", "IOS-6", "IOS-8", "IOS-10", "IOS-12"])
def test_folding_angles_increase_fig_S10_S11(name: str) -> None:
    z = np.linspace(0.0, 0.95, 200)
    a = folding_angles(Design.from_type(name), z)
    for field in ("omega1", "omega1_dihedral", "omega_b", "omega2"):
        assert np.all(np.diff(getattr(a, field)) > 0), field
        assert getattr(a, field)[0] == pytest.approx(0.0, abs=1e-7)


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-8", "RIOS-12"])
def test_angle_derivatives_match_finite_differences(name: str) -> None:
    d = Design.from_type(name)
    z = np.linspace(0.05, 0.9, 12)
    h = 1e-6
    exact = folding_angle_derivatives(d, z)
    plus, minus = folding_angles(d, z + h), folding_angles(d, z - h)
    for field in ("omega1", "omega1_dihedral", "omega_b", "omega2", "omega2_dihedral"):
        fd = (getattr(plus, field) - getattr(minus, field)) / (2 * h)
        np.testing.assert_allclose(getattr(exact, field), fd, rtol=1e-6, atol=1e-8)


def test_omega_paper_definitions_match_unit_cell_of_S15() -> None:
    """S15-S17 written out for IOS-4 from the printed coordinates (with ERRATA 4's reading)."""
    d = Design.from_type("IOS-4", r0_mm=10.0)
    z = 0.6
    from origami_spring.geometry.kinematics import paper_PQ

    p4, q4 = paper_PQ(2, z)
    r = fold(d, z).kinematics.radius_mm[0]
    a = d.side_mm
    bb, bc, bd = 2 * math.pi - math.acos(p4[0]), 2 * math.acos(q4[0]), math.acos(q4[0])
    A = np.array([r, 0, 0])
    B = np.array([r * math.cos(bb), r * math.sin(bb), a * z])
    C = np.array([r * math.cos(bc), r * math.sin(bc), 2 / 3 * a * z])
    D = np.array([r * math.cos(bd), r * math.sin(bd), 1 / 3 * a * z])
    O = (A + B + C + D) / 4

    def ang(u: np.ndarray, v: np.ndarray) -> float:
        return math.acos(float(u @ v / np.linalg.norm(u) / np.linalg.norm(v)))

    omega_b = math.pi - ang(A - O, C - O)
    omega2 = math.pi - ang(B - (A + C) / 2, D - (A + C) / 2)
    got = folding_angles(d, z)
    assert got.omega_b[0] == pytest.approx(omega_b, abs=1e-12)
    assert got.omega2[0] == pytest.approx(omega2, abs=1e-12)


KERNEL_TYPES = ["IOS-4", "RIOS-4", "IOS-6", "RIOS-6", "IOS-8", "RIOS-8", "IOS-12"]


@pytest.mark.parametrize("name", KERNEL_TYPES)
def test_forward_mode_and_complex_step_of_the_one_kernel_agree(name: str) -> None:
    """The same kernel code evaluated with duals and with z~ + i h gives the same d/dz~ (and values)."""
    from origami_spring.constants import COMPLEX_STEP
    from origami_spring.geometry.kernel import ANGLE_NAMES, cell_angles
    from origami_spring.geometry.numerics import Dual

    d = Design.from_type(name)
    z = np.r_[1e-9, 1e-6, np.linspace(1e-4, 0.999, 301)]
    dual = cell_angles(d.k, d.side_mm, Dual(z, np.ones_like(z)))
    cs = cell_angles(d.k, d.side_mm, z + 1j * COMPLEX_STEP)
    val = folding_angles(d, z)
    for f in ANGLE_NAMES:
        np.testing.assert_allclose(dual[f].d, np.imag(cs[f]) / COMPLEX_STEP, rtol=1e-11, atol=1e-14, err_msg=f)
        np.testing.assert_allclose(dual[f].v, getattr(val, f), rtol=1e-13, atol=1e-15, err_msg=f)
        np.testing.assert_allclose(np.real(cs[f]), getattr(val, f), rtol=1e-13, atol=1e-15, err_msg=f)


@pytest.mark.parametrize("name", [*KERNEL_TYPES, "RIOS-10", "IOS-14"])
def test_angles_formed_alone_in_their_turned_frames_are_those_of_the_lattice_frame(name: str) -> None:
    """omega_b or omega2 asked for without a dihedral angle (the energy's case) is formed in a frame
    turned about the axis, with mirror vertices sharing cosines; values and d/dz~ are the lattice frame's."""
    from origami_spring.constants import COMPLEX_STEP
    from origami_spring.geometry.kernel import cell_angles
    from origami_spring.geometry.numerics import Dual

    d = Design.from_type(name)
    z = np.r_[0.0, 1e-9, np.linspace(1e-4, 0.999, 201)]
    val, der = folding_angles(d, z), folding_angle_derivatives(d, z)
    for f in ("omega_b", "omega2"):
        dual = cell_angles(d.k, d.side_mm, Dual(z, np.ones_like(z)), ("omega1", f))[f]
        cs = cell_angles(d.k, d.side_mm, z + 1j * COMPLEX_STEP, (f,))[f]
        np.testing.assert_allclose(dual.v, getattr(val, f), rtol=1e-13, atol=1e-14, err_msg=f)
        np.testing.assert_allclose(np.real(cs), getattr(val, f), rtol=1e-13, atol=1e-14, err_msg=f)
        np.testing.assert_allclose(dual.d[1:], getattr(der, f)[1:], rtol=1e-11, atol=1e-13, err_msg=f)
        np.testing.assert_allclose(np.imag(cs[2:]) / COMPLEX_STEP, getattr(der, f)[2:], rtol=1e-11, err_msg=f)


@given(
    a=st.lists(st.floats(-3.0, 3.0), min_size=4, max_size=4),
    b=st.lists(st.floats(0.5, 3.0), min_size=4, max_size=4),
)
def test_dual_operations_leave_their_operands_unchanged(a: list[float], b: list[float]) -> None:
    """The Dual methods write temporaries in place: operands (arrays, a scalar part, a complex part)
    keep their values and each result is the product, quotient ... rule written out."""
    from origami_spring.geometry.numerics import Dual

    x = Dual(np.array(a[:2]), np.array(a[2:]))
    y = Dual(np.array(b[:2]), np.array(b[2:]))
    scalar_d = Dual(np.array(b[:2]), 1.0)
    complex_d = Dual(np.array(b[:2]), np.array(b[2:]) * (1 + 1j))
    before = [(u.v.copy(), np.copy(u.d)) for u in (x, y, scalar_d, complex_d)]
    np.testing.assert_array_equal((x * y).d, x.d * y.v + x.v * y.d)
    np.testing.assert_array_equal((x / y).d, (x.d - x.v / y.v * y.d) / y.v)
    np.testing.assert_array_equal((2.0 / y).d, -(2.0 / y.v) * y.d / y.v)
    np.testing.assert_array_equal((y**-2.5).d, -2.5 * y.v**-2.5 / y.v * y.d)
    np.testing.assert_array_equal(np.sqrt(y).d, 0.5 * y.d / np.sqrt(y.v))
    np.testing.assert_array_equal(np.arctan(x).d, x.d / (1.0 + x.v * x.v))
    np.testing.assert_array_equal(x.cos_sin()[0].d, -np.sin(x.v) * x.d)
    np.testing.assert_array_equal((x * scalar_d).d, x.d * scalar_d.v + x.v)
    np.testing.assert_array_equal((x * complex_d).d, x.d * complex_d.v + x.v * complex_d.d)
    np.testing.assert_array_equal((x / complex_d).d, (x.d - x.v / complex_d.v * complex_d.d) / complex_d.v)
    for u, (v, dv) in zip((x, y, scalar_d, complex_d), before, strict=True):
        np.testing.assert_array_equal(u.v, v)
        np.testing.assert_array_equal(u.d, dv)


@pytest.mark.parametrize("name", KERNEL_TYPES)
def test_second_order_jet_and_a_dual_of_duals_of_the_one_kernel_agree(name: str) -> None:
    """Jet2 (z~, 1, 0) and Dual((z~, 1), (1, 0)) give the same value, d/dz~ and d2/dz~2 of every angle."""
    from origami_spring.geometry.kernel import ANGLE_NAMES, cell_angles
    from origami_spring.geometry.numerics import Dual, Jet2

    d = Design.from_type(name)
    z = np.linspace(1e-3, 0.99, 101)
    one, zero = np.ones_like(z), np.zeros_like(z)
    jet = cell_angles(d.k, d.side_mm, Jet2(z, one, zero))
    nested = cell_angles(d.k, d.side_mm, Dual(Dual(z, one), Dual(one, zero)))
    for f in ANGLE_NAMES:
        np.testing.assert_allclose(jet[f].v, nested[f].v.v, rtol=1e-14, atol=1e-15, err_msg=f)
        np.testing.assert_allclose(jet[f].d, nested[f].v.d, rtol=1e-12, atol=1e-14, err_msg=f)
        np.testing.assert_allclose(jet[f].dd, nested[f].d.d, rtol=1e-10, atol=1e-12, err_msg=f)


@pytest.mark.parametrize("name", ["IOS-4", "IOS-8", "IOS-12"])
def test_angle_derivative_at_zero_is_the_one_sided_limit(name: str) -> None:
    d = Design.from_type(name)
    a, der = folding_angles(d, [0.0, 1e-7]), folding_angle_derivatives(d, [0.0])
    for f in ("omega1", "omega1_dihedral", "omega_b", "omega2", "omega2_dihedral"):
        slope = (getattr(a, f)[1] - getattr(a, f)[0]) / 1e-7
        assert getattr(der, f)[0] == pytest.approx(slope, rel=1e-5), f
        assert getattr(der, f)[0] > 0.1, f  # every angle opens linearly from the flat stack


@pytest.mark.parametrize("name", ["IOS-6", "RIOS-8"])
def test_second_derivative_of_the_jet_is_the_slope_of_the_first(name: str) -> None:
    from origami_spring.mechanics import shape_terms

    d = Design.from_type(name)
    z, h = np.linspace(0.05, 0.9, 12), 1e-5
    t = shape_terms(d, z, second=True)
    lo, hi = shape_terms(d, z - h), shape_terms(d, z + h)
    assert t.d2g_F is not None and t.d2g_B is not None
    np.testing.assert_allclose(t.d2g_F, (hi.dg_F - lo.dg_F) / (2 * h), rtol=1e-7)
    np.testing.assert_allclose(t.d2g_B, (hi.dg_B - lo.dg_B) / (2 * h), rtol=1e-7, atol=1e-12)


def test_radius_solve_checks_its_residual_for_every_number_type(monkeypatch: pytest.MonkeyPatch) -> None:
    """With a tolerance no residual can meet, the float, complex-step and dual paths all raise."""
    from origami_spring.errors import ConvergenceError
    from origami_spring.geometry import kernel
    from origami_spring.geometry.numerics import Dual, Jet2

    z = np.array([0.5])
    jet = Jet2(z, np.ones(1), np.zeros(1))
    for x in (z, z + 1e-30j, Dual(z, np.ones(1)), jet):
        kernel.arc_angles(3, x)  # converges with the default count
    monkeypatch.setattr(kernel, "RADIUS_RESIDUAL_TOL", -1.0)
    for x in (z, z + 1e-30j, Dual(z, np.ones(1)), Dual(z + 1e-30j, np.ones(1, complex)), jet):
        with pytest.raises(ConvergenceError, match="circumference"):
            kernel.arc_angles(3, x)
