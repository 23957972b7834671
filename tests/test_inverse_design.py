"""Inverse design: planted designs recovered, infeasible requests explained, JSON reproduced by `shape`."""

from __future__ import annotations

import json
import math

import pytest

import origami_spring as osp
from origami_spring.cli import main
from origami_spring.sweep import DesignRequest, inverse_design


@pytest.mark.parametrize(
    ("tname", "r0", "cells", "z", "desc"),
    [("IOS-4", 7.5, 6, 0.45, "paper"), ("RIOS-6", 12.0, 9, 0.6, "geometric"), ("IOS-10", 5.0, 3, 0.3, "paper")],
)
def test_planted_design_is_recovered(tname: str, r0: float, cells: int, z: float, desc: str) -> None:
    d = osp.Design.from_type(tname, r0_mm=r0, cells=cells)
    kin = osp.kinematics(d, [z])
    k, rig = osp.parse_type(tname)
    req = DesignRequest(
        twist_rad=float(kin.twist_rad(desc)[0]),
        length_mm=float(kin.length_mm(desc)[0]),
        sides=(2 * k,),
        rigidized=(rig,),
        cells_max=20,
        r0_min_mm=r0 * 0.99,
        r0_max_mm=r0 * 1.01,
        description=desc,
    )
    res = inverse_design(req)
    assert res.feasible and res.best is not None
    best = res.best
    assert (best["type"], best["cells"]) == (tname, cells)
    assert best["r0_mm"] == pytest.approx(r0, rel=1e-9) and best["z"] == pytest.approx(z, rel=1e-9)
    assert (best["force_N"] is None) == (tname == "IOS-10")


def test_example_request_meets_its_limits_and_shape_reproduces_it(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["design", "--twist", "90", "--at-length", "60", "--max-force", "1", "--max-diameter", "25", "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["feasible"] and out["pareto"]
    for rec in [out["best"], *out["pareto"]]:
        assert abs(rec["force_N"]) <= 1.0 and rec["diameter_mm"] <= 25.0
        assert rec["twist_rad"] == pytest.approx(math.pi / 2, rel=1e-9)
        assert rec["length_mm"] == pytest.approx(60.0, rel=1e-9)
    b = out["best"]
    assert (
        main(["shape", b["type"], "--r0", repr(b["r0_mm"]), "--cells", str(b["cells"]), "--z", repr(b["z"]), "--json"])
        == 0
    )
    shape = json.loads(capsys.readouterr().out)
    assert shape["twist_rad"][b["description"]] == pytest.approx(b["twist_rad"], rel=1e-12)
    assert shape["length_mm"][b["description"]] == pytest.approx(b["length_mm"], rel=1e-12)
    d = osp.Design.from_type(b["type"], r0_mm=b["r0_mm"], cells=b["cells"])
    force = osp.force_N(d, osp.preset_params(d), [b["z"]], b["description"])[0]
    assert b["force_N"] == pytest.approx(float(force), rel=1e-9)
    cmd = ["shape", "--segments", f"{b['type']}:{b['cells']}", "--side", repr(b["side_mm"]), "--z", repr(b["z"])]
    assert main([*cmd, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["segments"] == b["segments"]


def test_infeasible_twist_names_the_closest_reachable(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["design", "--twist", "9000", "--at-length", "60", "--max-diameter", "25", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert not out["feasible"] and out["best"] is None and out["pareto"] == []
    assert "closest reachable" in out["reason"] and "9000 deg" in out["reason"]


def test_infeasible_limit_names_the_best_value() -> None:
    res = inverse_design(DesignRequest(twist_rad=math.pi / 2, length_mm=60.0, max_force_N=1e-4))
    assert not res.feasible and "smallest force" in res.reason and "beyond the limit 0.0001 N" in res.reason


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--segments-max", "5"], "invalid --segments-max: got 5"),
        (["--segments-max", "2", "--cells-max", "100"], "invalid --cells-max: got 100"),
        (["--twist", "-5"], "invalid --twist: got -5"),
        (["--sides", "5"], "sides"),
        (["--rigidized", "maybe"], "--rigidized"),
        (["--max-force", "nan"], "invalid --max-force"),
    ],
)
def test_bad_design_options_exit_2_one_line(argv: list[str], needle: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["design", "--twist", "90", "--at-length", "60", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err


def test_verify_reports_model_and_solver_side_by_side() -> None:
    from origami_spring.sweep import verify

    res = inverse_design(
        DesignRequest(twist_rad=math.radians(40), length_mm=20.0, sides=(4,), rigidized=(False,), cells_max=2)
    )
    assert res.best is not None and res.best["cells"] <= 2
    (v,) = verify([res.best], steps=4)
    assert v["outcome"] in {"converged", "not_converged"}
    if v["outcome"] == "converged":
        assert v["solver_force_N"] is not None and v["model_force_N"] is not None and v["error_force_N"] is not None


@pytest.mark.slow
def test_segmented_designs_are_reproduced_by_shape_segments(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["design", "--twist", "90", "--at-length", "60", "--max-force", "1", "--max-diameter", "25"]
    argv += ["--sides", "4", "--cells-max", "12", "--segments-max", "2", "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["feasible"]
    designs = [out["best"], *out["pareto"], *out["candidates"]]
    multi = [r for r in designs if "spec" in r]
    assert multi and all(2 <= len(r["segments"]) <= 2 for r in multi)
    for rec in designs:
        assert abs(rec["force_N"]) <= 1.0 and rec["diameter_mm"] <= 25.0
        assert rec["twist_rad"] == pytest.approx(math.pi / 2, rel=1e-9)
        assert rec["length_mm"] == pytest.approx(60.0, rel=1e-9)
    for rec in multi[:3]:
        cmd = ["shape", "--segments", rec["spec"], "--side", repr(rec["side_mm"]), "--force", repr(rec["force_N"])]
        assert main([*cmd, "--json"]) == 0
        shape = json.loads(capsys.readouterr().out)
        assert shape["twist_rad"][rec["description"]] == pytest.approx(rec["twist_rad"], rel=1e-12)
        assert shape["length_mm"][rec["description"]] == pytest.approx(rec["length_mm"], rel=1e-12)
        assert shape["segments"] == rec["segments"]


def test_planted_two_segment_spring_is_recovered() -> None:
    from origami_spring.geometry.segments import SpringDesign
    from origami_spring.mechanics.series import series_equilibrium

    spring = SpringDesign.from_spec("IOS-4:6:right,IOS-4:2:left", side_mm=6.0)
    st = series_equilibrium(spring, [0.4])
    req = DesignRequest(
        twist_rad=float(st.twist_rad("paper")[0]),
        length_mm=float(st.length_mm("paper")[0]),
        max_force_N=0.4 * (1 + 1e-9),
        sides=(4,),
        rigidized=(False,),
        cells_max=8,
        r0_min_mm=spring.r0_mm * 0.999,
        r0_max_mm=spring.r0_mm * 1.001,
        segments_max=2,
    )
    res = inverse_design(req)
    found = [r for r in [*res.pareto, *res.candidates] if r.get("spec") == spring.spec]
    assert found and found[0]["side_mm"] == pytest.approx(6.0, rel=1e-9)
    assert found[0]["force_N"] == pytest.approx(0.4, rel=1e-9)
