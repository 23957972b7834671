"""The forward-mode angle kernel of the mechanics (issue 3 speed-up) equals the complex-step path."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_spring import Design, folding_angle_derivatives, folding_angles
from origami_spring.geometry.folded import _fold_angles_raw
from origami_spring.mechanics.angle_kernel import angles_and_derivatives
from origami_spring.mechanics.geometry import _angles

FIELDS = ("omega1", "omega1_dihedral", "omega_b", "omega2", "omega2_dihedral")
TYPES = ["IOS-4", "RIOS-4", "IOS-6", "RIOS-6", "IOS-8", "RIOS-8", "IOS-12"]


def _check(name: str, z: np.ndarray) -> None:
    d = Design.from_type(name)
    out = angles_and_derivatives(d.k, d.side_mm, z, FIELDS)
    ref_v, ref_d = folding_angles(d, z), folding_angle_derivatives(d, z)
    for f in FIELDS:
        # values: relative 1e-12; absolute 1e-15 where the angle vanishes (z~ = 0: ~1e-16 round-off)
        np.testing.assert_allclose(out[f][0], getattr(ref_v, f), rtol=1e-12, atol=1e-15, err_msg=f)
        np.testing.assert_allclose(out[f][1], getattr(ref_d, f), rtol=1e-12, atol=1e-15, err_msg=f)


@pytest.mark.parametrize("name", TYPES)
def test_kernel_matches_public_angles_and_derivatives_to_round_off(name: str) -> None:
    z = np.r_[0.0, 1e-9, 1e-6, 1e-5, np.linspace(1e-4, 0.999, 2001)]
    _check(name, z)


@settings(max_examples=40, deadline=None)
@given(
    st.sampled_from(TYPES),
    st.lists(st.floats(0.0, 0.999, allow_nan=False), min_size=1, max_size=20),
)
def test_kernel_matches_complex_step_property(name: str, zs: list[float]) -> None:
    _check(name, np.asarray(zs))


def test_kernel_derivative_is_the_slope_of_its_values() -> None:
    """Independent of the complex step: d/dz~ against a central difference of the kernel's values."""
    d = Design.from_type("RIOS-6")
    z, h = np.linspace(0.05, 0.9, 30), 1e-6
    mid = angles_and_derivatives(d.k, d.side_mm, z, FIELDS)
    lo = angles_and_derivatives(d.k, d.side_mm, z - h, FIELDS)
    hi = angles_and_derivatives(d.k, d.side_mm, z + h, FIELDS)
    for f in FIELDS:
        np.testing.assert_allclose(mid[f][1], (hi[f][0] - lo[f][0]) / (2 * h), rtol=1e-7, atol=1e-9, err_msg=f)


def test_kernel_small_z_is_the_complex_step_limit() -> None:
    """z~ = 0 (square-root points of omega_B, omega_2) gives what the complex-step kernel gives."""
    d = Design.from_type("IOS-8")
    z = np.array([0.0, 1e-8])
    out = angles_and_derivatives(d.k, d.side_mm, z, FIELDS)
    raw = _fold_angles_raw(d.k, d.side_mm, z + 1e-30j)
    for i, f in enumerate(FIELDS):
        np.testing.assert_array_equal(out[f][1], np.imag(raw[i]) / 1e-30)


@pytest.mark.parametrize("name", ["IOS-6", "RIOS-8"])
@pytest.mark.parametrize("model", ["paper", "dihedral"])
def test_mechanics_angles_chunked_equal_unchunked(name: str, model: str) -> None:
    """geometry._angles over several chunks equals one kernel call (the angles Eq. 7 uses)."""
    from origami_spring.mechanics import geometry

    d = Design.from_type(name)
    z = np.linspace(0.0, 0.95, 2 * geometry._CHUNK + 7)
    got = _angles(d, z, model)  # type: ignore[arg-type]
    names = ("omega1", "omega_b", "omega2") if model == "paper" else ("omega1_dihedral", "omega_b", "omega2_dihedral")
    ref = angles_and_derivatives(d.k, d.side_mm, z, names)
    used = (0, 2) if d.rigidized else (0, 1)
    for i in used:
        np.testing.assert_array_equal(got[2 * i], ref[names[i]][0])
        np.testing.assert_array_equal(got[2 * i + 1], ref[names[i]][1])
