"""Transformer (Fig. 6, ERRATA 12): theta = n theta~, z = lambda l_f z~, rolling, configurations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from origami_spring import Design, InvalidParameterError
from origami_spring.geometry.kinematics import twist_per_cell_paper_closed_form
from origami_spring.robots import CONFIGURATIONS, transformer_design, transformer_motion


def test_lambda_lf_is_96_4_mm_for_side_10_ERRATA_12() -> None:
    m = transformer_motion(transformer_design(), [0.0, 0.5])
    assert m.lambda_lf_mm == pytest.approx(1.205 * 2 * 10 * 4)
    assert m.lambda_lf_mm == pytest.approx(96.4)
    assert m.extension_mm_paper[1] == pytest.approx(96.4 * 0.5)


def test_r0_10_reading_gives_136_3_mm_ERRATA_12() -> None:
    m = transformer_motion(transformer_design(r0_mm=10.0), [0.5])
    assert m.lambda_lf_mm == pytest.approx(136.3, abs=0.05)


@given(st.floats(0.0, 0.95))
def test_theta_is_n_times_eq4_twist_per_cell(z: float) -> None:
    m = transformer_motion(transformer_design(), z)
    theta_tilde = twist_per_cell_paper_closed_form(2, z)
    # arccos of the closed form loses half the digits near z~ = 0: abs 1e-6 rad
    assert m.theta_rad_paper[0] == pytest.approx(4 * theta_tilde[0], rel=1e-7, abs=1e-6)
    # geometric description: (k-1)(beta-alpha) per cell, 1/4 of Eq. 4 for k = 2 (ERRATA 5)
    assert m.theta_rad_geometric[0] == pytest.approx(m.theta_rad_paper[0] / 4, abs=1e-9)


def test_cells_scale_rotation_and_extension() -> None:
    z = np.linspace(0.05, 0.9, 7)
    m4 = transformer_motion(transformer_design(cells=4), z)
    m8 = transformer_motion(transformer_design(cells=8), z)
    np.testing.assert_allclose(m8.theta_rad_paper, 2 * m4.theta_rad_paper, rtol=1e-12)
    np.testing.assert_allclose(m8.extension_mm_geometric, 2 * m4.extension_mm_geometric, rtol=1e-12)
    np.testing.assert_allclose(m4.muscle_length_mm_paper, 2 * m4.extension_mm_paper)


def test_rolling_is_wheel_radius_times_rotation() -> None:
    z = np.linspace(0, 0.9, 10)
    m = transformer_motion(transformer_design(), z, wheel_radius_mm=25.0)
    np.testing.assert_allclose(m.rolling_mm_paper, 25.0 * m.theta_rad_paper)
    np.testing.assert_allclose(m.rolling_mm_geometric, 25.0 * m.theta_rad_geometric)
    assert np.all(np.diff(m.rolling_mm_paper) > 0)


def test_configurations_follow_thresholds_in_order() -> None:
    z = np.linspace(0, 0.95, 96)
    m = transformer_motion(transformer_design(), z, box_until_z=0.2, car_from_z=0.6)
    assert set(m.configuration[z <= 0.2]) == {"closed box"}
    assert set(m.configuration[(z > 0.2) & (z < 0.6)]) == {"upright body"}
    assert set(m.configuration[z >= 0.6]) == {"car"}
    ranges = m.configuration_ranges()
    assert [r["configuration"] for r in ranges] == list(CONFIGURATIONS)
    assert ranges[1]["extension_mm_from"] == pytest.approx(0.2 * 96.4)
    assert ranges[2]["theta_rad_to"] is None
    rec = m.to_record()
    assert rec["lambda_lf_mm"] == pytest.approx(96.4)
    assert len(rec["theta_rad"]["paper"]) == 96


@pytest.mark.parametrize(
    ("kwargs", "param"),
    [({"wheel_radius_mm": 0.0}, "wheel_radius"), ({"box_until_z": 0.7, "car_from_z": 0.5}, "box_until_z")],
)
def test_bad_input(kwargs: dict[str, float], param: str) -> None:
    with pytest.raises(InvalidParameterError, match=param):
        transformer_motion(transformer_design(), [0.1], **kwargs)


def test_any_design_accepted() -> None:
    d = Design.from_type("IOS-6", side_mm=10.0, cells=3)
    m = transformer_motion(d, [0.3])
    assert m.lambda_lf_mm == pytest.approx(1.110 * 2 * math.sqrt(3) * 10 * 3)
