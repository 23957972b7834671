"""The vectorised model evaluator equals per-design calls of the public API (Eqs. 1, 5-8)."""

from __future__ import annotations

import json
import tomllib

import numpy as np
import pytest

import origami_spring as osp
from origami_spring.mechanics import reduced_energy
from origami_spring.sweep import parse_spec, run_sweep

SPEC = """
[sweep]
description = "{desc}"
[parameters]
type = ["IOS-4", "RIOS-4", "IOS-8", "RIOS-6", "IOS-10"]
r0_mm = [4.0, 13.0]
cells = [1, 7]
[states]
{states}
"""


@pytest.mark.parametrize("desc", ["paper", "geometric"])
def test_model_rows_equal_public_api_per_design(desc: str) -> None:
    spec = parse_spec(tomllib.loads(SPEC.format(desc=desc, states="z = [0.0, 0.1, 0.3, 0.6, 0.9]")))
    df = run_sweep(spec)
    assert len(df) == 5 * 2 * 2 * 5 and df["design_id"].is_monotonic_increasing
    for (tname, r0, cells), g in df.groupby(["type", "r0_mm", "cells"]):
        d = osp.Design.from_type(str(tname), r0_mm=float(r0), cells=int(cells))
        z = g["z"].to_numpy()
        kin = osp.kinematics(d, z)
        np.testing.assert_allclose(g["twist_rad"], kin.twist_rad(desc), rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(g["length_mm"], kin.length_mm(desc), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(g["diameter_mm"], 2 * kin.radius_mm, rtol=1e-12)
        np.testing.assert_allclose(g["mass_g"], d.mass_g, rtol=1e-12)
        if str(tname) == "IOS-10":
            assert g["force_N"].isna().all() and set(g["outcome"]) == {"no_mechanics"}
            assert "Table S2" in g["message"].iloc[0]
            continue
        p = osp.preset_params(d)
        np.testing.assert_allclose(g["force_N"], osp.force_N(d, p, z, desc), rtol=1e-10, atol=1e-13)
        np.testing.assert_allclose(g["stiffness_N_per_mm"], osp.stiffness_N_per_mm(d, p, z, desc), rtol=1e-9)
        e = reduced_energy(d, p, z, desc) * d.primary_crease_length_mm
        np.testing.assert_allclose(g["energy_mJ"], e, rtol=1e-10, atol=1e-13)
        np.testing.assert_allclose(g["stretch_mm"], d.stretch_mm(z, p.z0, desc), rtol=1e-12, atol=1e-12)


def test_stretch_states_use_the_eq5_map_and_flag_unreachable_rows() -> None:
    spec = parse_spec(tomllib.loads(SPEC.format(desc="paper", states="stretch_mm = [-5.0, 0.0, 30.0, 400.0]")))
    df = run_sweep(spec)
    row = df[(df["type"] == "IOS-4") & (df["r0_mm"] == 13.0) & (df["cells"] == 7)]
    d = osp.Design.from_type("IOS-4", r0_mm=13.0, cells=7)
    z0 = osp.preset_params(d).z0
    np.testing.assert_allclose(row["z"].iloc[:3], d.z_from_stretch(np.array([-5.0, 0.0, 30.0]), z0), rtol=1e-12)
    assert row["outcome"].iloc[3] == "out_of_range" and np.isnan(row["force_N"].iloc[3])
    assert set(df[df["type"] == "IOS-10"]["outcome"]) == {"no_mechanics"}  # stretch needs z~0


def test_summary_is_valid_json_with_a_pareto_set() -> None:
    from origami_spring.sweep import summarize

    spec = parse_spec(tomllib.loads(SPEC.format(desc="paper", states="z = [0.3, 0.6]")))
    s = summarize(spec, run_sweep(spec))
    text = json.dumps(s, allow_nan=False)
    assert s["outcomes"] == {"ok": 32, "no_mechanics": 8} and s["pareto"]["size"] >= 1
    assert "NaN" not in text


def test_pareto_mask_against_brute_force() -> None:
    from origami_spring.sweep import pareto_mask

    rng = np.random.default_rng(3)
    for j in (2, 3):
        v = rng.random((300, j))
        senses = ("min", "max", "min")[:j]
        s = v * np.array([1 if x == "min" else -1 for x in senses])
        brute = np.array([not np.any(np.all(s <= s[i], axis=1) & np.any(s < s[i], axis=1)) for i in range(len(s))])
        assert np.array_equal(pareto_mask(v, senses), brute)


def test_chunked_kernels_give_the_same_bits(monkeypatch: pytest.MonkeyPatch) -> None:
    from origami_spring.sweep.evaluate_model import CHUNK_ROWS, mechanics_for, model_rows

    rng = np.random.default_rng(3)
    m = 2 * CHUNK_ROWS + 17
    side, cells, z = rng.uniform(3, 30, m), rng.integers(1, 10, m), rng.uniform(0.02, 0.95, m)
    mech = mechanics_for("RIOS-6", None)
    monkeypatch.delenv("MALLOC_TRIM_THRESHOLD_", raising=False)
    whole = model_rows("RIOS-6", mech, side, cells, z, "paper")
    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "65536")  # as on a Dask nanny's worker: chunked
    chunked = model_rows("RIOS-6", mech, side, cells, z, "paper")
    assert whole.keys() == chunked.keys()
    assert all(np.array_equal(whole[k], chunked[k], equal_nan=True) for k in whole)
