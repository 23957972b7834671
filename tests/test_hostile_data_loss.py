"""Class 1, data loss: an empty output path is bad input, an output never replaces an input of the same
run, and ``reproduce``/``demo`` write only into a new or empty folder or one they wrote before (else --force)."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_spring.cli import EXIT_BAD_INPUT, main
from origami_spring.io import REPORT_MARKER

SPEC = 'r0_mm = 10.0\n[[segment]]\ntype = "IOS-4"\ncells = 2\n'
CSV = "z,force_N\n0.3,0.01\n0.4,0.02\n0.5,0.04\n0.6,0.08\n0.7,0.15\n"


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _refused(capsys: pytest.CaptureFixture[str], argv: list[str], flag: str) -> str:
    code = main(argv)
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT, (argv, err)
    assert len(err.strip().splitlines()) == 1 and f"invalid {flag}" in err, err
    return err


def test_reproduce_empty_out_is_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch) -> None:
    # `reproduce --out ''` (an unset shell variable) wrote the report into the current folder.
    monkeypatch.chdir(tmp_path)
    (tmp_path / "index.html").write_text("mine")
    _refused(capsys, ["reproduce", "--out", "", "--quiet", "--no-solver"], "--out")
    assert (tmp_path / "index.html").read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["index.html"]


def test_reproduce_into_a_foreign_folder_needs_force(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "index.html").write_text("mine")
    err = _refused(capsys, ["reproduce", "--out", str(tmp_path), "--quiet", "--no-solver"], "--out")
    assert "--force" in err
    assert (tmp_path / "index.html").read_text() == "mine" and not (tmp_path / REPORT_MARKER).exists()


def test_demo_into_a_foreign_folder_needs_force(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "notes.txt").write_text("mine")
    _refused(capsys, ["demo", "--out", str(tmp_path)], "--out")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_demo_reuses_its_own_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "d"
    assert main(["demo", "--out", str(out)]) == 0
    assert (out / REPORT_MARKER).is_file()
    assert main(["demo", "--out", str(out)]) == 0  # its own marker: allowed again
    capsys.readouterr()


def test_fit_plot_onto_its_data_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # `fit data.svg IOS-4 --plot data.svg` overwrote the measured data.
    data = tmp_path / "data.svg"
    data.write_text(CSV)
    before = _digest(data)
    _refused(capsys, ["fit", str(data), "IOS-4", "--plot", str(data)], "--plot")
    assert _digest(data) == before


_SPEC_WRITERS = [
    ["curve", "--force", "0:1:3", "--csv"],
    ["mesh", "--z", "0.3", "-o"],
    ["render", "--z", "0.3", "-o"],
    ["animate", "--to", "0.5", "--frames", "2", "-o"],
]


@pytest.mark.parametrize("argv", _SPEC_WRITERS, ids=lambda a: a[0])
def test_output_onto_the_spec_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    suffix = {"curve": ".csv", "mesh": ".obj", "render": ".png", "animate": ".gif"}[argv[0]]
    spec = tmp_path / f"spring{suffix}"
    spec.write_text(SPEC)
    flag = "--csv" if argv[0] == "curve" else "-o/--output"
    _refused(capsys, [*argv, str(spec), "--spec", str(spec)], flag)
    assert spec.read_text() == SPEC


@settings(max_examples=15)
@given(st.sampled_from(["", " ", "\t", "  \n"]), st.sampled_from(["shape", "mesh", "pattern", "render", "plot"]))
def test_blank_output_paths_are_bad_input(blank: str, command: str) -> None:
    argv = {
        "shape": ["curve", "IOS-4", "--csv", blank],
        "mesh": ["mesh", "IOS-4", "--z", "0.3", "-o", blank],
        "pattern": ["pattern", "IOS-4", "-o", blank],
        "render": ["render", "IOS-4", "--z", "0.3", "-o", blank],
        "plot": ["plot", "IOS-4", "-o", blank],
    }[command]
    assert main(argv) == EXIT_BAD_INPUT


def test_a_legal_250_byte_file_name_is_written(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # the hidden temporary name used to be longer than the user's and was refused by the file system
    out = tmp_path / ("a" * 246 + ".obj")
    assert len(out.name.encode()) == 250
    assert main(["mesh", "IOS-4", "--z", "0.5", "-o", str(out)]) == 0
    assert out.stat().st_size > 0 and sorted(p.name for p in tmp_path.iterdir()) == [out.name]


def test_a_file_system_error_names_the_users_path(capsys: pytest.CaptureFixture[str]) -> None:
    # /proc refuses new files: the message names /proc/x.obj, not the hidden temporary file beside it
    assert main(["mesh", "IOS-4", "--z", "0.5", "-o", "/proc/x.obj"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "(/proc/x.obj)" in err and "/proc/." not in err
