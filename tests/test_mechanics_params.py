"""Table S2 presets, xi from z~0 (ERRATA 10), and A1 ... C2 (ERRATA 9)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from origami_spring import Design, InvalidParameterError, folding_angle_derivatives, folding_angles
from origami_spring.mechanics import (
    TABLE_S2,
    TABLE_S3_MASS_G,
    coefficients,
    force_per_crease_length,
    paper_mass_g,
    params_for,
    preset_params,
    shape_terms,
    xi_from_z0,
)
from origami_spring.mechanics.params import xi_from_z0_array

PAPER = tuple(TABLE_S2)
#: (type, exponent) pairs whose printed value reproduces from the printed z~0 (ERRATA 10).
REPRODUCING = [
    ("IOS-4", "F"),
    ("IOS-4", "B"),
    ("IOS-6", "F"),
    ("IOS-6", "B"),
    ("IOS-8", "F"),
    ("IOS-8", "B"),
    ("RIOS-8", "F"),
]


@pytest.mark.parametrize(("name", "which"), REPRODUCING)
def test_table_s2_xi_reproduces_from_printed_z0_errata_10(name: str, which: str) -> None:
    p = preset_params(name)
    computed = p.xi_F if which == "F" else p.xi_B
    printed = p.xi_F_paper if which == "F" else p.xi_B_paper
    assert computed is not None and printed is not None
    # ERRATA 10: within 0.002 (three printed decimals, z~0 printed to three decimals)
    assert abs(computed - printed) <= 0.002


@pytest.mark.parametrize(("name", "computed"), [("RIOS-4", -2.1066), ("RIOS-6", -2.0686)])
def test_table_s2_rios4_rios6_xi_F_do_not_reproduce_errata_10(name: str, computed: float) -> None:
    p = preset_params(name)
    assert p.xi_F == pytest.approx(computed, abs=1e-4)
    assert p.xi_F_paper is not None
    # documented: printed -2.110 / -2.081 differ by 0.0034 / 0.0124, beyond rounding of z~0 or xi
    assert abs(p.xi_F - p.xi_F_paper) > 0.003


def test_table_s2_constants_as_printed() -> None:
    p = preset_params("IOS-4")
    assert (p.z0, p.k_c_N_per_mm, p.k_F_N_per_rad, p.k_B_N_per_rad) == (0.242, 0.013, 2.045, 1.363)
    r = preset_params("RIOS-4")
    assert (r.z0, r.k_c_N_per_mm, r.k_F_N_per_rad, r.k_B_N_per_rad, r.xi_B) == (0.385, 0.009, 0.4508, None, None)
    assert preset_params("RIOS-8").xi_B_paper is None


def test_table_s3_masses() -> None:
    assert paper_mass_g("IOS-6") == 0.795 == paper_mass_g("RIOS-6")
    assert TABLE_S3_MASS_G["POS"] == 0.198
    assert paper_mass_g("IOS-10") is None


def test_preset_rejects_types_outside_table_s2() -> None:
    with pytest.raises(InvalidParameterError, match="Table S2"):
        preset_params("IOS-10")


def test_params_for_any_type_needs_z0_and_computes_xi() -> None:
    with pytest.raises(InvalidParameterError, match="z0"):
        params_for("RIOS-12")
    p = params_for("RIOS-12", z0=0.3, k_F=1.0)
    assert p.xi_F == pytest.approx(xi_from_z0("RIOS-12", 0.3)[0])
    assert math.isnan(p.k_c_N_per_mm) and p.k_B_N_per_rad is None and p.xi_F_paper is None
    q = params_for("IOS-6", z0=0.3)
    assert q.k_F_N_per_rad == 3.091 and q.xi_F_paper == -2.030 and q.xi_F != preset_params("IOS-6").xi_F


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"z0": 1.2}, "z0"),
        ({"z0": 0.0}, "z0"),
        ({"k_F": -1.0}, "k_F"),
        ({"k_c": math.nan}, "k_c"),
        ({"k_B": 1.0}, "k_B"),
    ],
)
def test_params_for_rejects_bad_values(kwargs: dict[str, float], name: str) -> None:
    with pytest.raises(InvalidParameterError, match=name):
        params_for("RIOS-6", **kwargs)


@pytest.mark.parametrize("name", PAPER)
def test_xi_equals_minus_ratio_of_coefficients_at_z0(name: str) -> None:
    d = Design.from_type(name)
    p = preset_params(d)
    c = coefficients(d, p.z0)
    assert p.xi_F == pytest.approx(float(-(c.A1 + c.C1)[0] / (c.A2 + c.C2)[0]), rel=1e-14)
    if not d.rigidized:
        assert p.xi_B == pytest.approx(float(-c.B1[0] / c.B2[0]), rel=1e-14)


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-10"])
def test_xi_of_many_free_states_at_once_equals_xi_of_each(name: str) -> None:
    d = Design.from_type(name)
    z0 = np.linspace(0.05, 0.9, 7)
    xi_f, xi_b = xi_from_z0_array(d, z0)
    for i, z in enumerate(z0):
        one_f, one_b = xi_from_z0(d, float(z))
        assert xi_f[i] == pytest.approx(one_f, rel=1e-14)
        assert (xi_b is None) == (one_b is None) == d.rigidized
        if xi_b is not None:
            assert xi_b[i] == pytest.approx(one_b, rel=1e-14)


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-4", "IOS-6", "RIOS-6", "IOS-8", "RIOS-8", "IOS-10", "RIOS-12"])
def test_coefficients_match_finite_differences_of_the_energy_errata_9(name: str) -> None:
    """A1, B1, C1 are d/dz~ of the Eq. (7) angle terms; A2, B2, C2 those terms over z~."""
    d = Design.from_type(name, r0_mm=7.0, cells=3)
    z = np.linspace(0.05, 0.9, 9)
    c = coefficients(d, z)
    ang = folding_angles(d, z)
    ra = d.r0_mm / d.side_mm
    h = 1e-6

    def terms(zz: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        a = folding_angles(d, zz)
        return 0.5 * a.omega1**2, 2 * ra * a.omega_b**2, ra * a.omega2**2

    up, dn = terms(z + h), terms(z - h)
    fd = [(u - v) / (2 * h) for u, v in zip(up, dn, strict=True)]
    np.testing.assert_allclose(c.A1, fd[0], rtol=1e-7)
    np.testing.assert_allclose(c.A2, 0.5 * ang.omega1**2 / z, rtol=1e-13)
    if d.rigidized:
        np.testing.assert_allclose(c.C1, fd[2], rtol=1e-7)
        np.testing.assert_allclose(c.C2, ra * ang.omega2**2 / z, rtol=1e-13)
        assert not c.B1.any() and not c.B2.any()
    else:
        np.testing.assert_allclose(c.B1, fd[1], rtol=1e-7)
        np.testing.assert_allclose(c.B2, 2 * ra * ang.omega_b**2 / z, rtol=1e-13)
        assert not c.C1.any() and not c.C2.any()


def test_angle_derivatives_are_accurate_beyond_1e8() -> None:
    """Richardson-extrapolated differences agree with the complex-step derivatives to < 1e-8."""
    d = Design.from_type("RIOS-8")
    z = np.array([0.2, 0.5, 0.8])
    exact = folding_angle_derivatives(d, z)
    for field in ("omega1", "omega_b", "omega2"):

        def f(zz: np.ndarray, field: str = field) -> np.ndarray:
            return np.asarray(getattr(folding_angles(d, zz), field))

        h = 1e-3
        d1 = (f(z + h) - f(z - h)) / (2 * h)
        d2 = (f(z + h / 2) - f(z - h / 2)) / h
        rich = (4 * d2 - d1) / 3
        np.testing.assert_allclose(getattr(exact, field), rich, rtol=1e-8, atol=1e-10)


def test_table_s2_printed_prefactors_errata_9() -> None:
    """Garbled Table S2: the IOS-4 'A1' entry 2√2 ωB ωB' is B1 (4 r0/a = 2√2 for squares), and the
    octagon prefactor printed as 2^(7/4) + 2^(9/4) is not 4 r0/a = 4 sqrt(1 + 1/sqrt(2))."""
    sq, oc = Design.from_type("IOS-4"), Design.from_type("IOS-8")
    assert 4 * sq.r0_mm / sq.side_mm == pytest.approx(2 * math.sqrt(2))
    assert oc.r0_mm / oc.side_mm == pytest.approx(math.sqrt(1 + 1 / math.sqrt(2)))
    printed = 2 ** (7 / 4) + 2 ** (9 / 4)
    assert abs(printed - 4 * oc.r0_mm / oc.side_mm) > 2.5
    # ERRATA 9: omega1 = phi + phi' is the paper's angle; the A1 of the model uses it by default
    z = np.array([0.5])
    t = shape_terms(sq, z)
    a = folding_angles(sq, z)
    assert t.g_F[0] == pytest.approx(0.5 * (math.asin(0.5) + math.asin(0.5 / 3)) ** 2)
    assert a.omega1[0] == pytest.approx(math.asin(0.5) + math.asin(0.5 / 3))


def test_dihedral_angle_model_changes_xi_but_keeps_continuity() -> None:
    p = preset_params("IOS-4")
    q = preset_params("IOS-4", angles="dihedral")
    assert q.angles == "dihedral" and q.xi_F is not None and p.xi_F is not None
    assert abs(q.xi_F - p.xi_F) > 1e-3
    d = Design.from_type("IOS-4")
    f = force_per_crease_length(d, q, [q.z0 - 1e-6, q.z0, q.z0 + 1e-6, 0.6])
    assert f[0] < 0 and abs(f[1]) < 1e-15 and 0 < f[2] < 1e-7 and f[3] > 0
    with pytest.raises(InvalidParameterError, match="angles"):
        preset_params("IOS-4", angles="true")
