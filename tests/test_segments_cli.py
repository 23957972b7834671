"""CLI contract of --segments / --spec / --force, the transformer as a two-segment spring, bad specs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from origami_spring import Design, kinematics, shape_record, transformer_design, transformer_motion
from origami_spring.cli import main
from origami_spring.robots.transformer import transformer_spring


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_shape_segments_json_contract(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        ["shape", "--segments", "IOS-4:4:right,IOS-4:4:left", "--side", "10", "--force", "0.5", "--json"], capsys
    )
    assert code == 0
    rec = json.loads(out)
    uniform = shape_record(Design.from_type("IOS-4", side_mm=10, cells=8), 0.3)
    assert set(uniform) <= set(rec) and rec["force_N"] == 0.5
    assert rec["twist_rad"] == {"paper": 0.0, "geometric": 0.0}
    for seg in rec["segments"]:
        assert set(seg) >= {"type", "cells", "chirality", "z", "twist_rad", "length_mm"}
        assert set(seg["twist_rad"]) == set(seg["length_mm"]) == {"paper", "geometric"}
    assert [s["chirality"] for s in rec["segments"]] == ["right", "left"]
    assert rec["length_mm"]["paper"] == pytest.approx(sum(s["length_mm"]["paper"] for s in rec["segments"]))


def test_shape_one_segment_equals_type(capsys: pytest.CaptureFixture[str]) -> None:
    _, a, _ = run(["shape", "RIOS-6", "--cells", "3", "--z", "0.4", "--json"], capsys)
    _, b, _ = run(["shape", "--segments", "RIOS-6:3", "--z", "0.4", "--json"], capsys)
    ra, rb = json.loads(a), json.loads(b)
    assert {k: rb[k] for k in ra} == ra


def test_spec_file_matches_spec_string(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "spring.toml"
    spec.write_text(
        'r0_mm = 10.0\n[[segment]]\ntype = "RIOS-4"\ncells = 2\n'
        '[[segment]]\ntype = "IOS-4"\ncells = 3\nchirality = "left"\n'
    )
    _, a, _ = run(["shape", "--spec", str(spec), "--force", "1", "--json"], capsys)
    _, b, _ = run(["shape", "--segments", "RIOS-4:2,IOS-4:3:left", "--force", "1", "--json"], capsys)
    assert json.loads(a) == json.loads(b)
    out = tmp_path / "s.obj"
    assert run(["mesh", "--spec", str(spec), "--z", "0.3", "-o", str(out)], capsys)[0] == 0 and out.stat().st_size > 0
    assert run(["curve", "--spec", str(spec), "--force", "0:2:3", "--csv", str(tmp_path / "c.csv")], capsys)[0] == 0
    assert (tmp_path / "c.csv").read_text().splitlines()[0].split(",")[:2] == ["z", "twist_per_cell_rad_paper"]


@pytest.mark.parametrize(
    "spec",
    ["", "IOS-5:3", "IOS-4:3,IOS-6:2", "IOS-4:0", "FOO:2", "IOS-4:2:up", "IOS-4:2,,IOS-4:1", "IOS-4", "IOS-4:x"],
)
def test_bad_segment_specs_exit_2_with_one_line(spec: str, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(["shape", "--segments", spec, "--z", "0.3", "--json"], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and err.startswith("origami-spring: error: invalid --segments")


def test_bad_spec_file_and_force_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[[segment]]\ntype = 'IOS-4'\ncells = 0\n")
    code, _, err = run(["shape", "--spec", str(bad), "--z", "0.3"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    code, _, err = run(["shape", "--segments", "IOS-4:2", "--force", "1e9"], capsys)
    assert code == 2 and "invalid force" in err and len(err.strip().splitlines()) == 1


def test_transformer_is_a_two_segment_spring_numbers_unchanged_errata_12() -> None:
    half = transformer_design()
    assert transformer_spring(half).spec == "IOS-4:4:right,IOS-4:4:left"
    z = np.linspace(0.0, 0.9, 7)
    m = transformer_motion(half, z)
    kin = kinematics(half, z)
    assert m.lambda_lf_mm == pytest.approx(96.4, rel=1e-12)
    assert np.array_equal(m.theta_rad_paper, kin.twist_paper)
    assert np.array_equal(m.extension_mm_paper, kin.length_paper_mm)
    assert np.array_equal(m.muscle_length_mm_paper, 2.0 * kin.length_paper_mm)
