"""Series laws of segmented springs (same force, extensions and signed twists add, 1/K = sum 1/K_i)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from origami_spring import Design, force_N, kinematics, preset_params, shape_record, stiffness_N_per_mm
from origami_spring.geometry.segments import SegmentSpec, SpringDesign
from origami_spring.mechanics.columns import curve_columns
from origami_spring.mechanics.series import kinematic_state, segment_z_at_force, series_equilibrium
from origami_spring.mechanics.series_records import series_columns, series_record

segment = st.builds(
    SegmentSpec,
    k=st.just(2),
    cells=st.integers(1, 6),
    rigidized=st.booleans(),
    chirality=st.sampled_from(["right", "left"]),
)
springs = st.lists(segment, min_size=1, max_size=4).map(lambda s: SpringDesign(tuple(s), 14.142135623730951))

#: Examples of the two series-equilibrium properties (the profile's 40 took 12-16 s of CPU each: every
#: example solves the series equilibrium of up to four segments through the mechanics' energy jets).
_EXAMPLES = 15


def _force_range(spring: SpringDesign) -> tuple[float, float]:
    lo = max(float(force_N(d, preset_params(d), 0.0)[0]) for d in spring.designs())
    return lo, 50.0


@pytest.mark.slow
@settings(max_examples=_EXAMPLES)
@given(springs, st.floats(0.0, 1.0))
def test_series_laws_same_force_extensions_and_signed_twists_add(spring: SpringDesign, u: float) -> None:
    lo, hi = _force_range(spring)
    f = lo + u * (hi - lo)
    state = series_equilibrium(spring, f)
    for i, d in enumerate(spring.designs()):
        fi = float(force_N(d, preset_params(d), state.z[0, i])[0])
        assert fi == pytest.approx(f, rel=1e-9, abs=1e-12)
        kin = kinematics(d, state.z[0, i])
        sign = spring.segments[i].sign
        assert state.twist_rad_paper[0, i] == sign * kin.twist_paper[0]
        assert state.twist_rad_geometric[0, i] == sign * kin.twist_geometric[0]
    for desc in ("paper", "geometric"):
        assert state.length_mm(desc)[0] == pytest.approx(state.segment_length_mm(desc)[0].sum(), rel=1e-14)
        assert state.twist_rad(desc)[0] == pytest.approx(state.segment_twist_rad(desc)[0].sum(), rel=1e-12, abs=1e-14)
    inv = sum(
        1.0 / float(stiffness_N_per_mm(d, preset_params(d), state.z[0, i])[0]) for i, d in enumerate(spring.designs())
    )
    assert state.stiffness_N_per_mm[0] == pytest.approx(1.0 / inv, rel=1e-12)


@pytest.mark.slow
@settings(max_examples=_EXAMPLES)
@given(st.integers(1, 5), st.booleans(), st.floats(-0.3, 40.0))
def test_twist_free_spring_has_zero_total_twist_at_every_force(cells: int, rigid: bool, f: float) -> None:
    right, left = SegmentSpec(2, cells, rigid, "right"), SegmentSpec(2, cells, rigid, "left")
    spring = SpringDesign((right, left), 10.0)
    d = spring.design(0)
    assume(f >= float(force_N(d, preset_params(d), 0.0)[0]))
    state = series_equilibrium(spring, f)
    assert state.twist_rad("paper")[0] == 0.0 and state.twist_rad("geometric")[0] == 0.0
    # a soft middle of opposite RIOS halves between opposite IOS ends: zero to round-off
    segs = (SegmentSpec(2, cells), SegmentSpec(2, 2, True), SegmentSpec(2, 2, True, "left"))
    mid = SpringDesign((*segs, SegmentSpec(2, cells, False, "left")), 10.0)
    assume(all(f >= float(force_N(mid.design(i), preset_params(mid.design(i)), 0.0)[0]) for i in range(len(segs) + 1)))
    state = series_equilibrium(mid, f)
    scale = float(np.abs(state.twist_rad_paper).max())
    assert abs(state.twist_rad("paper")[0]) <= 1e-14 * scale and abs(state.twist_rad("geometric")[0]) <= 1e-14 * scale


def test_monotonic_force_model_every_paper_type_table_s2() -> None:
    z = np.linspace(0.0, 1.0 - 1e-9, 4001)
    for t in ("IOS-4", "RIOS-4", "IOS-6", "RIOS-6", "IOS-8", "RIOS-8"):
        d = Design.from_type(t, cells=2)
        assert np.all(np.diff(force_N(d, preset_params(d), z)) > 0), t


def test_segment_z_at_force_inverts_the_model_and_rejects_out_of_range() -> None:
    d = Design.from_type("RIOS-6", cells=3)
    p = preset_params(d)
    z = np.array([0.0, 0.1, p.z0, 0.5, 0.9])
    back = segment_z_at_force(d, p, force_N(d, p, z))
    assert back == pytest.approx(z, abs=1e-12)
    with pytest.raises(ValueError, match="force"):
        segment_z_at_force(d, p, 1e9)


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-8"])
def test_one_segment_equals_the_uniform_design(name: str) -> None:
    d = Design.from_type(name, cells=3)
    spring = SpringDesign.uniform(d)
    rec = series_record(kinematic_state(spring, 0.45))
    uni = shape_record(d, 0.45)
    assert {k: rec[k] for k in uni} == uni
    assert [s["z"] for s in rec["segments"]] == [0.45]
    cols, ucols = series_columns(kinematic_state(spring, [0.1, 0.5])), curve_columns(d, [0.1, 0.5])
    for key, col in ucols.items():
        assert np.array_equal(cols[key], col, equal_nan=True), key
    # the force state of one segment is the uniform model's own z at that force
    p = preset_params(d)
    z = series_equilibrium(spring, 1.0).z[0, 0]
    assert float(force_N(d, p, z)[0]) == pytest.approx(1.0, rel=1e-12)


def test_splitting_a_uniform_spring_in_tension_changes_nothing() -> None:
    whole = Design.from_type("IOS-6", cells=6)
    split = SpringDesign((SegmentSpec(3, 2), SegmentSpec(3, 4)), whole.side_mm)
    state = series_equilibrium(split, [0.5, 5.0])
    z = series_equilibrium(SpringDesign.uniform(whole), [0.5, 5.0]).z[:, 0]
    assert state.z == pytest.approx(np.stack([z, z], axis=1), abs=1e-12)
    assert state.length_mm("paper") == pytest.approx(kinematics(whole, z).length_paper_mm, rel=1e-12)
