"""Continuum kinematics: Table S1, closed forms, corrected P/Q, both twist descriptions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from origami_spring import Design, InvalidParameterError, kinematics
from origami_spring.geometry.kinematics import (
    arc_angles,
    check_z,
    paper_PQ,
    paper_PQ_printed,
    radius_ratio,
    radius_ratio_closed_form,
    twist_per_cell_paper_closed_form,
)

Z = np.linspace(0.0, 0.999, 2001)


@pytest.mark.parametrize(("k", "a_over_r0"), [(2, math.sqrt(2)), (3, 1.0), (4, math.sqrt(2 - math.sqrt(2)))])
def test_table_S1_side_over_r0(k: int, a_over_r0: float) -> None:
    d = Design.from_type(f"IOS-{2 * k}", r0_mm=10.0)
    assert d.side_mm / d.r0_mm == pytest.approx(a_over_r0, rel=1e-14)


@pytest.mark.parametrize(("k", "lf_per_an"), [(2, 2.0), (3, 2 * math.sqrt(3)), (4, 2 * (math.sqrt(2) + 1))])
def test_table_S1_l_f(k: int, lf_per_an: float) -> None:
    d = Design.from_type(f"IOS-{2 * k}", r0_mm=10.0, cells=5)
    assert d.l_f_mm / (d.side_mm * d.cells) == pytest.approx(lf_per_an, rel=1e-14)


@pytest.mark.parametrize(("k", "lam"), [(2, 1.205), (3, 1.110), (4, 1.007)])
def test_table_S1_lambda_presets(k: int, lam: float) -> None:
    d = Design.from_type(f"RIOS-{2 * k}")
    assert d.lambda_for_paper_description == (lam, "paper")


@pytest.mark.parametrize(("k", "ratio"), [(2, 1 / 3), (3, 1 / 2), (4, 3 / 5)])
def test_table_S1_phi_prime(k: int, ratio: float) -> None:
    kin = kinematics(Design.from_type(f"IOS-{2 * k}"), Z)
    np.testing.assert_allclose(np.sin(kin.phi_prime), ratio * Z, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(np.sin(kin.phi), Z, rtol=1e-14)


def test_lambda_unknown_for_other_k_falls_back_to_geometric_and_says_so() -> None:
    d = Design.from_type("IOS-10")
    lam, source = d.lambda_for_paper_description
    assert source == "geometric"
    assert lam == pytest.approx(d.lambda_geometric)


@pytest.mark.parametrize(("k", "expected"), [(2, 2 / 3), (3, math.sqrt(3) / 2), (4, 0.994)])
def test_errata6_geometric_lambda(k: int, expected: float) -> None:
    assert Design.from_type(f"IOS-{2 * k}").lambda_geometric == pytest.approx(expected, abs=5e-4)


@pytest.mark.parametrize("k", [2, 3, 4])
def test_eq3_S6_S10_S14_closed_forms_match_numeric_root(k: int) -> None:
    np.testing.assert_allclose(radius_ratio(k, Z), radius_ratio_closed_form(k, Z), rtol=0, atol=1e-12)


@pytest.mark.parametrize("k", [2, 3, 4, 5, 6, 8])
def test_radius_at_zero_is_r0(k: int) -> None:
    assert radius_ratio(k, 0.0)[0] == pytest.approx(1.0, abs=1e-15)


@pytest.mark.parametrize("k", [2, 3, 4])
def test_errata2to4_corrected_PQ_are_the_arc_cosines(k: int) -> None:
    alpha, beta, _ = arc_angles(k, Z)
    p, q = paper_PQ(k, Z)
    np.testing.assert_allclose(p, np.cos(alpha), atol=1e-13)
    np.testing.assert_allclose(q, np.cos(beta), atol=1e-13)


def test_errata2_printed_Q4_is_not_a_cosine_at_zero() -> None:
    _, q = paper_PQ_printed(2, 0.0)
    assert q[0] == pytest.approx(2 / 3)  # the printed Table S1 Q4; cos(pi/2) = 0 is right
    _, q_ok = paper_PQ(2, 0.0)
    assert q_ok[0] == pytest.approx(0.0, abs=1e-15)


def test_errata3_printed_P6_is_not_a_cosine() -> None:
    p, _ = paper_PQ_printed(3, 0.0)
    assert p[0] == pytest.approx(-5.0)
    # printed P, Q do not give zero twist at z~ = 0 (or give no real value at all)
    assert not np.isclose(twist_per_cell_paper_closed_form(2, [0.0], printed=True)[0], 0.0)


@pytest.mark.parametrize("k", [2, 3, 4])
def test_eq4_closed_form_equals_2k_beta_minus_alpha(k: int) -> None:
    z = np.linspace(0.05, 0.99, 300)  # arccos near 1 loses half the digits below
    kin = kinematics(Design.from_type(f"IOS-{2 * k}"), z)
    np.testing.assert_allclose(twist_per_cell_paper_closed_form(k, z), kin.twist_per_cell_paper, atol=2e-7)


@pytest.mark.parametrize("k", [2, 3, 4, 5, 6])
def test_errata5_paper_twist_is_2k_over_k_minus_1_times_geometric(k: int) -> None:
    z = np.linspace(0.01, 0.99, 200)
    kin = kinematics(Design.from_type(f"IOS-{2 * k}"), z)
    np.testing.assert_allclose(kin.twist_per_cell_paper / kin.twist_per_cell_geometric, 2 * k / (k - 1), rtol=1e-9)


@given(k=st.integers(2, 6), z=st.floats(0.0, 0.999), cells=st.integers(1, 20))
def test_circumference_condition_and_total_twist(k: int, z: float, cells: int) -> None:
    d = Design.from_type(f"IOS-{2 * k}", r0_mm=7.0, cells=cells)
    kin = kinematics(d, z)
    assert (k - 1) * kin.alpha[0] + (k + 1) * kin.beta[0] == pytest.approx(2 * math.pi, abs=1e-12)
    assert kin.twist_geometric[0] == pytest.approx(cells * kin.twist_per_cell_geometric[0], rel=1e-12, abs=1e-12)
    assert kin.length_geometric_mm[0] == pytest.approx(d.stretch_mm(z, 0.0, "geometric"), rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("k", [2, 3, 4, 5, 6])
def test_radius_decreases_and_twist_increases_fig_S6(k: int) -> None:
    kin = kinematics(Design.from_type(f"IOS-{2 * k}"), Z)
    assert np.all(np.diff(kin.radius_mm) < 0)
    assert np.all(np.diff(kin.twist_per_cell_geometric) > 0)


def test_vectorised_equals_scalar() -> None:
    d = Design.from_type("RIOS-8")
    z = np.array([0.1, 0.45, 0.8])
    many = kinematics(d, z)
    for i, zi in enumerate(z):
        one = kinematics(d, zi)
        assert one.radius_mm[0] == pytest.approx(many.radius_mm[i], rel=1e-15)


@pytest.mark.parametrize("bad", [-0.1, 1.0, 1.5, float("nan"), float("inf"), "abc", [[0.1]]])
def test_bad_z_names_parameter(bad: object) -> None:
    with pytest.raises(InvalidParameterError, match="z"):
        check_z(bad)  # type: ignore[arg-type]
