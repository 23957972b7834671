"""Fitting measured curves (least squares, standard errors) and the mechanics CLI contract."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from origami_spring import Design, InvalidParameterError
from origami_spring.cli import main
from origami_spring.mechanics import extension_mm, fit_curve, force_N, params_for, preset_params

NOISE_N = 0.02


def synthetic(name: str, seed: int, points: int = 160, noise: float = NOISE_N) -> tuple[Design, np.ndarray, np.ndarray]:
    d = Design.from_type(name)
    rng = np.random.default_rng(seed)
    z = np.sort(rng.uniform(0.0, 0.8, points))
    return d, z, force_N(d, preset_params(d), z) + rng.normal(0.0, noise, points)


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-4", "RIOS-6", "IOS-8"])
def test_fit_recovers_parameters_within_reported_uncertainty(name: str) -> None:
    true = preset_params(name)
    truth = {"z0": true.z0, "k_c_N_per_mm": true.k_c_N_per_mm, "k_F_N_per_rad": true.k_F_N_per_rad}
    if true.k_B_N_per_rad is not None:
        truth["k_B_N_per_rad"] = true.k_B_N_per_rad
    pulls = []
    for seed in range(5):
        d, z, f = synthetic(name, seed)
        r = fit_curve(d, z, f)
        for key, value in truth.items():
            est = getattr(r.params, key)
            se = r.stderr[key]
            assert se is not None and 0 < se < np.inf
            pulls.append((est - value) / se)
            assert abs(est - value) < 4 * se, (seed, key, est, value, se)
        assert r.rmse_N == pytest.approx(NOISE_N, rel=0.3)
        assert r.points == z.size and r.residuals_N.shape == z.shape
    # the standard errors are neither wildly over- nor under-stated
    assert 0.3 < float(np.std(pulls)) < 2.0


def test_fit_exact_data_is_exact_and_fixed_parameters_stay() -> None:
    d = Design.from_type("IOS-6")
    true = preset_params(d)
    z = np.linspace(0.0, 0.8, 60)
    r = fit_curve(d, z, force_N(d, true, z))
    assert r.params.z0 == pytest.approx(true.z0, abs=1e-6)
    assert r.params.k_F_N_per_rad == pytest.approx(true.k_F_N_per_rad, rel=1e-5)
    assert r.rmse_N < 1e-6
    g = fit_curve(d, z, force_N(d, true, z) * 1.0, fixed={"z0": 0.241, "k_B": 1.476})
    assert g.free == ("k_c", "k_F") and g.params.z0 == 0.241 and g.params.k_B_N_per_rad == 1.476
    assert g.stderr["z0"] is None and g.stderr["k_B_N_per_rad"] is None and g.stderr["xi_F"] is None
    assert g.params.xi_F == pytest.approx(true.xi_F)


def test_fit_with_other_type_and_geometric_description() -> None:
    d = Design.from_type("RIOS-10", r0_mm=15, cells=4)
    true = params_for(d, z0=0.3, k_c=0.01, k_F=0.8)
    z = np.linspace(0.0, 0.85, 80)
    f = force_N(d, true, z, "geometric")
    r = fit_curve(d, z, f, description="geometric")
    assert r.params.z0 == pytest.approx(0.3, abs=1e-6) and r.params.k_F_N_per_rad == pytest.approx(0.8, rel=1e-5)
    assert r.params.k_B_N_per_rad is None and r.stderr["k_B_N_per_rad"] is None


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"fixed": {"k_B": 1.0}}, "fixed"),
        ({"fixed": {"bogus": 1.0}}, "fixed"),
        ({"fixed": {"z0": 0.3, "k_c": 0.01, "k_F": 1.0}}, "free parameter"),
    ],
)
def test_fit_rejects_bad_fixed(kwargs: dict[str, dict[str, float]], match: str) -> None:
    d, z, f = synthetic("RIOS-6", 0)
    with pytest.raises(InvalidParameterError, match=match):
        fit_curve(d, z, f, **kwargs)  # type: ignore[arg-type]


# --- CLI ------------------------------------------------------------------------------------------
def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def write_csv(path: Path, header: list[str], rows: list[list[object]]) -> Path:
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return path


def test_params_json_contract(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["params", "IOS-4", "--json"], capsys)
    assert code == 0
    rec = json.loads(out)
    for key in ("type", "z0", "k_c_N_per_mm", "k_F_N_per_rad", "k_B_N_per_rad", "xi_F", "xi_B"):
        assert key in rec
    assert rec["xi_F"]["paper"] == -2.031 and rec["xi_F"]["computed"] == pytest.approx(-2.0318, abs=1e-4)
    code, out, _ = run(["params", "RIOS-10", "--z0", "0.3", "--json"], capsys)
    rec = json.loads(out)
    assert code == 0 and rec["xi_F"]["paper"] is None and rec["k_F_N_per_rad"] is None and rec["k_B_N_per_rad"] is None
    assert rec["xi_B"] == {"computed": None, "paper": None}


def test_force_json_contract(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["force", "RIOS-4", "--r0", "10", "--cells", "8", "--z", "0.6", "--json"], capsys)
    assert code == 0
    rec = json.loads(out)
    d = Design.from_type("RIOS-4", r0_mm=10, cells=8)
    assert rec["region"] == "tension" and rec["z"] == 0.6
    assert rec["force_N"] == pytest.approx(force_N(d, preset_params(d), 0.6)[0])
    for key in ("force_per_crease_length_N_per_mm", "stiffness_N_per_mm"):
        assert isinstance(rec[key], float)
    code, out, _ = run(["force", "IOS-6", "--z", "0:0.2:3", "--json"], capsys)
    rows = json.loads(out)
    assert code == 0 and [r["region"] for r in rows] == ["compression"] * 3


def test_curve_csv_has_force_columns(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["curve", "IOS-8", "--z", "0:0.8:5"], capsys)
    assert code == 0
    rows = list(csv.DictReader(out.splitlines()))
    assert float(rows[0]["force_N"]) < 0 < float(rows[-1]["force_N"])
    code, out, _ = run(["curve", "IOS-10", "--z", "0:0.8:2"], capsys)
    rows = list(csv.DictReader(out.splitlines()))
    assert code == 0 and rows[0]["force_N"] == "" and rows[0]["stiffness_N_per_mm"] == ""


@pytest.mark.slow
def test_fit_cli_json_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    d, z, f = synthetic("IOS-4", 3)
    lengths = extension_mm(d, z)
    data = write_csv(tmp_path / "m.csv", ["length_mm", "force_N"], [[a, b] for a, b in zip(lengths, f, strict=True)])
    png = tmp_path / "fit.png"
    code, out, err = run(["fit", str(data), "IOS-4", "--json", "--plot", str(png)], capsys)
    assert code == 0, err
    rec = json.loads(out)
    for key in ("z0", "k_c_N_per_mm", "k_F_N_per_rad", "k_B_N_per_rad", "xi_F", "xi_B", "stderr", "rmse_N", "points"):
        assert key in rec
    assert rec["points"] == z.size and set(rec["stderr"]) >= {"z0", "k_c_N_per_mm", "k_F_N_per_rad", "k_B_N_per_rad"}
    assert abs(rec["z0"] - 0.242) < 4 * rec["stderr"]["z0"]
    assert png.stat().st_size > 1000
    code, out, _ = run(["fit", str(data), "IOS-4", "--fix", "z0=0.242"], capsys)
    assert code == 0 and "rmse_N" in out


BAD = {
    "missing_column": (["z", "F"], [[0.1, -1.0], [0.5, 1.0]], "force_N"),
    "non_numeric": (["z", "force_N"], [[0.1, -1.0], [0.3, "abc"], [0.5, 1.0], [0.6, 2.0], [0.7, 3.0]], "abc"),
    "too_few": (["z", "force_N"], [[0.1, -1.0], [0.5, 1.0], [0.6, 2.0]], "more points than free parameters"),
    "one_side": (["z", "force_N"], [[0.4 + 0.05 * i, 0.5 + i] for i in range(8)], "one side of z~0"),
    "non_finite": (["z", "force_N"], [[0.1, -1.0], [0.3, "nan"], [0.5, 1.0], [0.6, 2.0], [0.7, 3.0]], "finite"),
    "inf": (["z", "force_N"], [[0.1, "inf"], [0.3, -1.0], [0.5, 1.0], [0.6, 2.0], [0.7, 3.0]], "finite"),
    "z_range": (["z", "force_N"], [[1.5, -1.0], [0.3, -1.0], [0.5, 1.0], [0.6, 2.0], [0.7, 3.0]], "[0, 1)"),
    "empty": ([], [], "header"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_fit_cli_bad_csv_exit_2_one_line(case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    header, rows, match = BAD[case]
    path = tmp_path / f"{case}.csv"
    if header:
        write_csv(path, header, rows)
    else:
        path.write_text("")
    code, out, err = run(["fit", str(path), "IOS-6"], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and match in err, err


def test_fit_cli_missing_file_and_bad_fix(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["fit", str(tmp_path / "nope.csv"), "IOS-6"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    _, z, f = synthetic("IOS-6", 1, points=20)
    data = write_csv(tmp_path / "ok.csv", ["z", "force_N"], [[a, b] for a, b in zip(z, f, strict=True)])
    code, _, err = run(["fit", str(data), "IOS-6", "--fix", "k_q=1"], capsys)
    assert code == 2 and "--fix" in err


def test_force_cli_bad_input_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    for argv in (
        ["force", "IOS-10", "--z", "0.5"],
        ["force", "IOS-4", "--z", "0.5", "--description", "lattice"],
        ["force", "RIOS-4", "--z", "0.5", "--k-b", "1"],
        ["params", "IOS-4", "--z0", "1.5"],
    ):
        code, _, err = run(argv, capsys)
        assert code == 2 and len(err.strip().splitlines()) == 1, argv


# --- the blocked, separable least squares ----------------------------------------------------------
def _columns(d: Design, z0: float, z: np.ndarray) -> np.ndarray:
    """Model force per unit k_c, k_F (and k_B) at this z~0, from force_N itself: (N, 2 or 3)."""
    names = ["k_c", "k_F"] + ([] if d.rigidized else ["k_B"])
    cols = []
    for name in names:
        ks = {n: (1.0 if n == name else 0.0) for n in names}
        cols.append(force_N(d, params_for(d, z0=z0, **ks), z))
    return np.stack(cols, axis=1)


def _profile_ssr(d: Design, z0: float, z: np.ndarray, f: np.ndarray) -> float:
    a = _columns(d, z0, z)
    k, *_ = np.linalg.lstsq(a, f, rcond=None)
    r = a @ k - f
    return float(r @ r)


@pytest.mark.parametrize(("name", "seed"), [("IOS-4", 1), ("RIOS-6", 4), ("IOS-8", 3)])
def test_fit_is_the_least_squares_minimum(name: str, seed: int) -> None:
    """Checked against force_N's own columns: residual orthogonal to every column, and z~0 a minimum of the
    sum of squares with the k's re-solved by dense least squares on either side."""
    d, z, f = synthetic(name, seed)
    r = fit_curve(d, z, f)
    a = _columns(d, r.params.z0, z)
    k = [r.params.k_c_N_per_mm, r.params.k_F_N_per_rad] + ([] if d.rigidized else [r.params.k_B_N_per_rad])
    np.testing.assert_allclose(a @ np.array(k), r.fitted_N, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(r.residuals_N, r.fitted_N - f, rtol=0, atol=1e-15)
    res = r.residuals_N
    assert np.all(np.abs(a.T @ res) <= 1e-9 * np.linalg.norm(a, axis=0) * np.linalg.norm(res))
    best = float(res @ res)
    assert r.rmse_N == pytest.approx(np.sqrt(best / z.size), rel=1e-12)
    for dz in (1e-7, 1e-5, 1e-3):
        for side in (-1.0, 1.0):
            assert best <= _profile_ssr(d, r.params.z0 + side * dz, z, f) * (1 + 1e-13), (dz, side)


def test_fit_in_blocks_and_subsets_equals_the_one_block_fit(monkeypatch: pytest.MonkeyPatch) -> None:
    """Small blocks, three levels of subsets and angle terms recomputed per pass give the one-block answer."""
    import origami_spring.mechanics.fit as fit_module

    d, z, f = synthetic("IOS-6", 2, points=3000, noise=0.01)
    one = fit_curve(d, z, f)
    monkeypatch.setattr(fit_module, "BLOCK_POINTS", 256)
    monkeypatch.setattr(fit_module, "CACHE_POINTS", 1024)
    blocked = fit_curve(d, z, f)
    for key in ("z0", "k_c_N_per_mm", "k_F_N_per_rad", "k_B_N_per_rad", "xi_F", "xi_B"):
        assert getattr(blocked.params, key) == pytest.approx(getattr(one.params, key), rel=1e-9), key
    np.testing.assert_allclose(blocked.fitted_N, one.fitted_N, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(blocked.covariance, one.covariance, rtol=1e-6)
    assert blocked.rmse_N == pytest.approx(one.rmse_N, rel=1e-12)


def test_fit_progress_reports_every_point_of_each_pass() -> None:
    d, z, f = synthetic("RIOS-4", 0)
    seen: list[tuple[int, int]] = []
    r = fit_curve(d, z, f, progress=lambda done, total: seen.append((done, total)))
    assert seen and all(total == z.size for _, total in seen)
    assert [done for done, _ in seen].count(z.size) == r.nfev
