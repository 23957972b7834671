"""Ejector (Fig. 4, Eq. 9, ERRATA 13) and the POS control group."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from origami_spring import PAPER_TYPES, Design, InvalidParameterError
from origami_spring.mechanics import force_N, preset_params
from origami_spring.robots import eject, ejection_ranking, ejector_spring, paper_pos, spring_mass_g

G = 9.80665e-3  # N per g


def test_eq9_hand_computed_RIOS4_TableS2_S3() -> None:
    d = Design.from_type("RIOS-4")
    s = ejector_spring(d)
    z0 = d.stretch_mm(0.385)  # Eq. 5 from the flat state with Table S1 lambda, Table S2 z~0
    assert s.z0_mm == pytest.approx(z0)
    assert s.mass_g == 0.398 and s.mass_source == "Table S3"
    e = eject(s, mu=0.3, projectile_g=0.362)
    x = z0 * (0.009 * z0 - 0.3 * 0.398 * G) / (2 * 0.3 * 0.362 * G)
    assert e.x_eq9_mm == pytest.approx(x, rel=1e-12)


@pytest.mark.parametrize("name", PAPER_TYPES)
def test_stiffness_and_stored_energy_ERRATA_13(name: str) -> None:
    d = Design.from_type(name)
    s = ejector_spring(d)
    lam_lf = d.length_scale_mm("paper")
    assert s.stiffness_N_per_mm == pytest.approx(s.k_c_N_per_mm * d.primary_crease_length_mm / lam_lf)
    assert s.stored_energy_mJ == pytest.approx(0.5 * s.stiffness_N_per_mm * s.z0_mm**2)
    # independent: integrate the mechanics force over the compression branch (trapezoid)
    z = np.linspace(0.0, s.z0_ratio, 2001)
    f = force_N(d, preset_params(d), z)
    work = -float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(z))) * lam_lf
    assert s.stored_energy_mJ == pytest.approx(work, rel=1e-6)


@given(st.sampled_from([*PAPER_TYPES, "POS"]), st.floats(0.05, 2.0), st.floats(0.05, 5.0), st.floats(0.1, 1.0))
def test_energy_is_conserved_in_both_variants(name: str, mu: float, m: float, eta: float) -> None:
    s = ejector_spring(paper_pos() if name == "POS" else Design.from_type(name))
    e = eject(s, mu=mu, projectile_g=m, efficiency=eta)
    friction_spring = 0.5 * mu * s.mass_g * G * s.z0_mm
    if e.ejects_energy:
        assert eta * s.stored_energy_mJ == pytest.approx(mu * m * G * e.x_energy_mm + friction_spring, rel=1e-10)
    if e.ejects_eq9:
        lhs = 0.5 * s.k_c_N_per_mm * s.z0_mm**2
        assert lhs == pytest.approx(mu * m * G * e.x_eq9_mm + friction_spring, rel=1e-10)


def test_mu_for_target_ratio_inverts() -> None:
    s = ejector_spring(Design.from_type("RIOS-4"))
    e = eject(s, target_ratio=3.0)
    assert eject(s, mu=e.mu_for_ratio_eq9).ratio_eq9 == pytest.approx(3.0)
    assert eject(s, mu=e.mu_for_ratio_energy).ratio_energy == pytest.approx(3.0)
    # ERRATA 13: Fig. 4a's x/z0 ~ 3 needs an unphysical friction coefficient under either variant
    assert e.mu_for_ratio_eq9 > 10 and e.mu_for_ratio_energy > 10


def test_no_ejection_when_friction_dominates() -> None:
    s = ejector_spring(Design.from_type("IOS-4"))
    e = eject(s, mu=1e4)
    assert not e.ejects_eq9 and not e.ejects_energy
    assert e.x_eq9_mm == 0.0 and e.x_energy_mm == 0.0


def test_mass_table_s3_only_at_paper_size() -> None:
    assert spring_mass_g(Design.from_type("IOS-6")) == (0.795, "Table S3")
    d = Design.from_type("IOS-6", r0_mm=12.0)
    m, src = spring_mass_g(d)
    assert m == pytest.approx(d.mass_g) and "Design.mass_g" in src
    assert ejector_spring(d, mass_g=2.0).mass_g == 2.0


def test_pos_same_creases_as_IOS4_and_TableS3_mass() -> None:
    pos, ios4 = paper_pos(), Design.from_type("IOS-4")
    assert pos.primary_crease_length_mm == pytest.approx(ios4.primary_crease_length_mm)
    assert pos.l_f_mm == pytest.approx(ios4.l_f_mm)
    assert pos.mass_g == 0.198
    assert "IOS-4" in pos.params_source
    s = ejector_spring(pos)
    assert s.z0_mm == pytest.approx(pos.l_f_mm * 0.242)  # lambda = 1 for a zig-zag
    assert s.stored_energy_mJ == pytest.approx(0.5 * s.stiffness_N_per_mm * s.z0_mm**2)
    assert paper_pos(cells=4).mass_g_given is None


def test_ranking_seven_springs_both_variants_ERRATA_13() -> None:
    r = ejection_ranking()
    for variant in ("eq9", "energy"):
        names = [e.spring.name for e in r[variant]]
        assert sorted(names) == sorted([*PAPER_TYPES, "POS"])
        # ERRATA 13: IOS-8 first, not the paper's RIOS-4; distances far above x/z0 ~ 3
        assert names[0] == "IOS-8"
        ratios = [getattr(e, f"ratio_{variant}") for e in r[variant]]
        assert ratios == sorted(ratios, reverse=True)
        assert min(ratios) > 30
    assert r["eq9"][0].to_record()["eq9"]["name"].startswith("Eq. 9 as printed")


@pytest.mark.parametrize(
    ("kwargs", "param"),
    [({"mu": 0.0}, "mu"), ({"projectile_g": -1.0}, "projectile"), ({"efficiency": 1.5}, "efficiency")],
)
def test_bad_input(kwargs: dict[str, float], param: str) -> None:
    s = ejector_spring(Design.from_type("IOS-4"))
    with pytest.raises(InvalidParameterError, match=param):
        eject(s, **kwargs)


def test_unknown_kc_rejected() -> None:
    from origami_spring.mechanics import params_for

    d = Design.from_type("IOS-10")
    with pytest.raises(InvalidParameterError, match="k_c"):
        ejector_spring(d, params=params_for(d, z0=0.25))
    s = ejector_spring(d, params=params_for(d, z0=0.25, k_c=0.02))
    assert math.isfinite(s.stiffness_N_per_mm) and s.z0_mm > 0
