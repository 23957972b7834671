"""Crawler (Fig. 5): cycle kinematics, elastic recovery, energy per cycle, cliff crossing."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from origami_spring import Design, InvalidParameterError
from origami_spring.mechanics import energy_mJ, preset_params
from origami_spring.robots import cliff_crossing, crawl, fit_recovery_ratio
from origami_spring.robots.crawler import free_extensions

IOS8 = Design.from_type("IOS-8")


def test_perfect_recovery_step_is_extension_gained_Fig5b() -> None:
    r = crawl(IOS8, z_free=0.239, cycles=4, target_z=0.8)
    lam_lf = 1.007 * 2 * (np.sqrt(2) + 1) * IOS8.side_mm * 8  # Table S1 lambda, l_f
    gained = lam_lf * (0.8 - 0.239)
    assert gained == pytest.approx(167.0, abs=0.1)
    np.testing.assert_allclose(r.step_mm, gained, rtol=1e-12)
    for u in r.u_over_z0.values():
        np.testing.assert_allclose(np.diff(u), gained / r.z0_mm, rtol=1e-12)
    assert r.z0_mm == pytest.approx(lam_lf * 0.239)


def test_half_cycles_fix_tail_then_head() -> None:
    r = crawl(IOS8, z_free=0.239, cycles=2, recovery_ratio=0.9, description="geometric")
    assert r.phase_tail_mm[1] == r.phase_tail_mm[0]  # stretch: tail fixed
    assert r.phase_head_mm[2] == r.phase_head_mm[1]  # recovery: head fixed
    assert r.phase_head_mm[1] - r.phase_tail_mm[1] == pytest.approx(r.stretched_length_mm)
    kin_len = r.phase_head_mm[2] - r.phase_tail_mm[2]
    assert kin_len == pytest.approx(2 * 4 * 8 * IOS8.side_mm * (3 / 5) * r.free_z[1])  # 2kn a sin(phi')


def test_recovery_drift_formula() -> None:
    f = free_extensions(0.3, 0.8, 3, 0.9)
    np.testing.assert_allclose(f, [0.3, 0.8 - 0.9 * 0.5, 0.8 - 0.81 * 0.5, 0.8 - 0.729 * 0.5])
    r = crawl(IOS8, z_free=0.3, cycles=3, recovery_ratio=0.9)
    assert np.all(np.diff(r.step_mm) < 0)  # drifting free length shortens each step


@given(st.floats(0.5, 1.0), st.floats(0.05, 0.5))
def test_fit_recovers_ratio(rho: float, f0: float) -> None:
    f = free_extensions(f0, 0.8, 6, rho)
    assert fit_recovery_ratio(f, 0.8) == pytest.approx(rho, abs=1e-9)


def test_energy_per_cycle_from_mechanics() -> None:
    p = preset_params("IOS-8")
    r = crawl(IOS8, z_free=p.z0, cycles=3, params=p)
    assert r.energy_per_cycle_mJ is not None
    e = energy_mJ(IOS8, p, p.z0, 0.8)
    np.testing.assert_allclose(r.energy_per_cycle_mJ, e)
    assert e > 0
    r2 = crawl(IOS8, z_free=p.z0, cycles=3, params=p, recovery_ratio=0.8)
    assert r2.energy_per_cycle_mJ is not None
    assert np.all(np.diff(r2.energy_per_cycle_mJ) < 0)
    assert crawl(IOS8, z_free=p.z0, cycles=1).energy_per_cycle_mJ is None


def test_cliff_bounds() -> None:
    c = cliff_crossing(IOS8, z_free=0.239, target_z=0.8)
    assert c.gap_reach_ratio == pytest.approx(0.8 / 0.239)
    assert c.gap_balance_ratio == pytest.approx(1.0)  # stretched body exceeds 2 L0
    c2 = cliff_crossing(IOS8, z_free=0.239, target_z=0.4, support_mm=5.0)
    assert c2.gap_balance_mm == pytest.approx(c2.stretched_length_mm - c2.body_length_mm - 5.0)
    assert c2.gap_reach_mm == pytest.approx(c2.stretched_length_mm - 10.0)


@pytest.mark.parametrize(
    ("kwargs", "param"),
    [
        ({"cycles": 0}, "cycles"),
        ({"recovery_ratio": 1.5}, "recovery_ratio"),
        ({"target_z": 0.1}, "target_z"),
        ({"description": "fea"}, "description"),
    ],
)
def test_bad_input(kwargs: dict[str, object], param: str) -> None:
    with pytest.raises(InvalidParameterError, match=param):
        crawl(IOS8, z_free=0.239, **kwargs)  # type: ignore[arg-type]
