"""Force model, Eqs. (6)-(8): energy consistency, continuity, sign, monotonicity, paper orderings."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from origami_spring import Design, curve_columns, kinematics
from origami_spring.mechanics import (
    TABLE_S2,
    compression_work_mJ,
    energy_mJ,
    extension_mm,
    force_N,
    force_per_crease_length,
    length_scale_mm,
    params_for,
    preset_params,
    reduced_energy,
    region,
    stiffness_N_per_mm,
)

PAPER = tuple(TABLE_S2)
#: "published range" of Fig. 3c: from the fully compressed state to z~ = 0.8 (Note S3, Fig. 5a).
Z_PUBLISHED = np.linspace(0.0, 0.8, 161)


@pytest.mark.parametrize("name", PAPER)
def test_continuity_and_sign_at_z0_eq_6_8(name: str) -> None:
    d = Design.from_type(name)
    p = preset_params(d)
    eps = 1e-7
    f = force_per_crease_length(d, p, [p.z0 - eps, p.z0, p.z0 + eps])
    assert abs(f[1]) < 1e-15
    assert f[0] < 0 < f[2]
    assert abs(f[0]) < 1e-8 and abs(f[2]) < 1e-8
    z = np.linspace(0.0, 0.95, 96)
    ft = force_per_crease_length(d, p, z)
    assert np.all(ft[z < p.z0] < 0) and np.all(ft[z > p.z0] > 0)
    assert list(region(p, [0.0, p.z0, 0.9])) == ["compression", "tension", "tension"]


@pytest.mark.parametrize("name", PAPER)
def test_monotone_on_published_range(name: str) -> None:
    d = Design.from_type(name)
    p = preset_params(d)
    assert np.all(np.diff(force_per_crease_length(d, p, Z_PUBLISHED)) > 0)
    assert np.all(stiffness_N_per_mm(d, p, Z_PUBLISHED) > 0)


def test_compression_is_eq_6_and_force_is_2anpr_times_f_tilde() -> None:
    d = Design.from_type("IOS-6", r0_mm=12.0, cells=5)
    p = preset_params(d)
    z = np.array([0.0, 0.1, 0.2])
    np.testing.assert_allclose(force_per_crease_length(d, p, z), 0.016 * (z - 0.241), rtol=1e-15)
    np.testing.assert_allclose(force_N(d, p, z), 2 * d.side_mm * 5 * 3 * 0.016 * (z - 0.241), rtol=1e-14)


def test_whole_spring_prefactor_errata_11_tension_force_independent_of_cells() -> None:
    """With 1/(lambda l_f) of the whole spring, the tension F at a given z~ does not depend on n
    (springs in series). Eq. (6) as printed does not share this: F = 2 a n n_pr k_c (z~ - z~0)
    grows with n at fixed z~ (finding reported in docs/mechanics.md; Table S2's k_c is for n = 8)."""
    z = np.linspace(0.0, 0.9, 19)
    p = preset_params("IOS-8")
    f4 = force_N(Design.from_type("IOS-8", cells=4), p, z)
    f8 = force_N(Design.from_type("IOS-8", cells=8), p, z)
    ten = z >= p.z0
    np.testing.assert_allclose(f4[ten], f8[ten], rtol=1e-12)
    np.testing.assert_allclose(f8[~ten], 2 * f4[~ten], rtol=1e-12)
    d = Design.from_type("IOS-8", cells=8)
    assert length_scale_mm(d) == pytest.approx(1.007 * d.l_f_mm)


designs = st.builds(
    lambda k, rig, r0, n: Design.from_type(f"{'R' if rig else ''}IOS-{2 * k}", r0_mm=r0, cells=n),
    st.integers(2, 6),
    st.booleans(),
    st.floats(3.0, 30.0),
    st.integers(1, 10),
)


@given(
    d=designs,
    z0=st.floats(0.1, 0.5),
    kc=st.floats(0.001, 0.05),
    kf=st.floats(0.1, 5.0),
    kb=st.floats(0.1, 5.0),
    z=st.floats(0.02, 0.9),
    desc=st.sampled_from(["paper", "geometric"]),
)
def test_force_is_derivative_of_energy_property(
    d: Design, z0: float, kc: float, kf: float, kb: float, z: float, desc: str
) -> None:
    """F~ = dE~/dz (z the length in mm) on both branches, any type, any constants (Eq. 8)."""
    if abs(z - z0) < 0.01:  # near z~0 F~ -> 0 and a difference quotient of E~ is round-off limited
        z = z0 + 0.01
    p = params_for(d, z0=z0, k_c=kc, k_F=kf, k_B=None if d.rigidized else kb)
    # h = 1e-5: the energy carries ~1e-16 relative noise from the radius solve, which a 1e-6 central
    # difference amplifies past 1e-6 near z~0 (IOS-6, n = 1, z~0 + 0.01); truncation stays ~1e-10.
    h = 1e-5
    e = reduced_energy(d, p, [z - h, z + h], desc)
    dedz = (e[1] - e[0]) / (2 * h) / d.length_scale_mm(desc)
    f = force_per_crease_length(d, p, z, desc)[0]
    assert f == pytest.approx(dedz, rel=1e-6, abs=1e-10)
    k = stiffness_N_per_mm(d, p, z, desc)[0]
    fz = force_N(d, p, [z - h, z + h], desc)
    assert k == pytest.approx((fz[1] - fz[0]) / (2 * h) / d.length_scale_mm(desc), rel=1e-5, abs=1e-10)


@pytest.mark.parametrize("desc", ["paper", "geometric"])
def test_energy_is_integral_of_force_over_extension(desc: str) -> None:
    d = Design.from_type("RIOS-4", r0_mm=10, cells=8)
    p = preset_params(d)
    z = np.linspace(0.0, 0.8, 20001)
    x = extension_mm(d, z, desc)
    f = force_N(d, p, z, desc)
    quad = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x)))
    assert energy_mJ(d, p, 0.0, 0.8, desc) == pytest.approx(quad, rel=1e-6)
    assert energy_mJ(d, p, p.z0, 0.0, desc) > 0 and energy_mJ(d, p, p.z0, 0.8, desc) > 0
    kin = kinematics(d, z)
    np.testing.assert_allclose(x, kin.length_paper_mm if desc == "paper" else kin.length_geometric_mm)


def test_compression_work_closed_form_eq6_table_s2() -> None:
    d = Design.from_type("IOS-4")
    p = preset_params(d)
    expected = 0.5 * 0.013 * d.length_scale_mm() * 0.242**2 * d.primary_crease_length_mm
    assert compression_work_mJ(d, p) == pytest.approx(expected, rel=1e-12)
    assert stiffness_N_per_mm(d, p, 0.1)[0] == pytest.approx(
        0.013 * d.primary_crease_length_mm / d.length_scale_mm(), rel=1e-12
    )


def test_unknown_constants_give_nan_not_numbers() -> None:
    d = Design.from_type("IOS-10")
    p = params_for(d, z0=0.25, k_c=0.02)
    f = force_N(d, p, [0.1, 0.5])
    assert f[0] < 0 and math.isnan(f[1])
    cols = curve_columns(d, [0.1, 0.5])
    assert np.all(np.isnan(cols["force_N"])) and np.all(np.isnan(cols["stiffness_N_per_mm"]))


def test_curve_columns_carry_preset_forces() -> None:
    d = Design.from_type("RIOS-6")
    z = np.array([0.1, 0.5])
    cols = curve_columns(d, z)
    p = preset_params(d)
    np.testing.assert_allclose(cols["force_N"], force_N(d, p, z))
    np.testing.assert_allclose(cols["force_per_crease_length_N_per_mm"], force_per_crease_length(d, p, z))
    np.testing.assert_allclose(cols["stiffness_N_per_mm"], stiffness_N_per_mm(d, p, z))


# --- orderings reported in the paper ("Overall, the forces required to stretch the springs follow ...") ---
def _ft(name: str, z: np.ndarray) -> np.ndarray:
    return force_per_crease_length(Design.from_type(name), preset_params(name), z)


@pytest.mark.parametrize(
    ("lower", "higher"),
    [
        ("IOS-4", "IOS-6"),
        ("IOS-6", "IOS-8"),
        ("RIOS-4", "RIOS-6"),
        ("RIOS-6", "RIOS-8"),
        ("RIOS-4", "IOS-4"),
        ("RIOS-6", "IOS-6"),
        ("RIOS-8", "IOS-8"),
    ],
)
def test_paper_orderings_hold_in_tension_on_presets(lower: str, higher: str) -> None:
    """Where both springs are stretched (z~ above both z~0, up to 0.95) the paper's orderings hold."""
    z = np.linspace(max(TABLE_S2[lower].z0, TABLE_S2[higher].z0), 0.95, 300)
    assert np.all(_ft(lower, z) < _ft(higher, z))


def test_paper_orderings_do_not_hold_in_compression() -> None:
    """Reported honestly: below z~0 the compressive F~ = k_c (z~ - z~0) is larger in magnitude for
    octagons and for RIOS, so the 'force' orderings flip there (e.g. at z~ = 0)."""
    z = np.array([0.0])
    assert _ft("IOS-8", z)[0] < _ft("IOS-6", z)[0] < _ft("IOS-4", z)[0] < 0
    assert _ft("RIOS-4", z)[0] < _ft("IOS-4", z)[0]


def test_square_facets_have_the_largest_rios_ios_difference() -> None:
    z = np.linspace(0.4, 0.8, 41)
    ratio = {k: _ft(f"RIOS-{k}", z) / _ft(f"IOS-{k}", z) for k in (4, 6, 8)}
    assert np.all(ratio[4] < ratio[6]) and np.all(ratio[4] < ratio[8])


def test_octagon_springs_have_the_biggest_slope() -> None:
    z = np.linspace(0.4, 0.8, 41)
    for fam in ("IOS", "RIOS"):
        k = {s: stiffness_N_per_mm(Design.from_type(f"{fam}-{s}"), preset_params(f"{fam}-{s}"), z) for s in (4, 6, 8)}
        assert np.all(k[8] > k[6]) and np.all(k[8] > k[4])


def test_curve_force_columns_in_both_descriptions_eq8_eq6() -> None:
    """Eq. 8 scales with 1/(lambda l_f); Eq. 6 (F~ = k_c (z~ - z~0)) does not depend on the description."""
    d = Design.from_type("IOS-4")
    z = np.linspace(0.05, 0.9, 40)
    cols = curve_columns(d, z)
    z0 = preset_params(d).z0
    ten, comp = z > z0, z < z0
    ratio = d.lambda_for_paper_description[0] / d.lambda_geometric
    np.testing.assert_allclose(cols["force_N_geometric"][ten], ratio * cols["force_N"][ten], rtol=1e-12)
    np.testing.assert_allclose(cols["force_N_geometric"][comp], cols["force_N"][comp], rtol=1e-12)
    assert np.all(np.isfinite(cols["stiffness_N_per_mm_geometric"]))
