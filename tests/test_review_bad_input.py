"""Review regressions: hostile CLI values give one line and exit 2 (no traceback, no file), and the
solver's geometric z~ is the kinematics' own (one source of truth)."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

from origami_spring import Design, kinematics
from origami_spring.cli import EXIT_BAD_INPUT, main


def _one_line_error(capsys: pytest.CaptureFixture[str], argv: list[str], needle: str) -> None:
    code = main(argv)
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT, (argv, code, err)
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert err.startswith("origami-spring: error:") and needle in err, err


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["shape", "IOS-4", "--r0", "abc", "--z", "0.3"], "--r0"),  # a float option given a word
        (["curve", "IOS-4", "-n", "nan"], "--cells"),  # an int option given nan
        (["eject", "IOS-4", "--mu", ""], "--mu"),  # empty string
        (["shape", "IOS-4", "--bogus", "1"], "--bogus"),  # unknown option
        (["shape"], "TYPE"),  # missing argument
    ],
)
def test_typer_usage_errors_are_one_line(capsys: pytest.CaptureFixture[str], argv: list[str], needle: str) -> None:
    # Before the review these were Typer's 6-line boxed messages.
    _one_line_error(capsys, argv, needle)


def test_help_still_exits_zero(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["shape", "--help"]) == 0
    assert "Usage" in capsys.readouterr().out


@pytest.mark.parametrize("command", [["curve", "IOS-4"], ["force", "IOS-4"], ["eject", "IOS-4"]])
def test_huge_size_is_rejected_not_overflowed(capsys: pytest.CaptureFixture[str], command: list[str]) -> None:
    # --r0 1e300 raised OverflowError in curve/force/plot/render and gave inf/nan in eject.
    argv = [*command, "--r0", "1e300"] + (["--z", "0.5"] if command[0] == "force" else [])
    _one_line_error(capsys, argv, "--r0")


def test_huge_cell_count_is_rejected(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    # -n 100000000 tried to allocate 12 GiB and died with a MemoryError traceback.
    out = tmp_path / "m.obj"
    _one_line_error(capsys, ["mesh", "IOS-4", "-n", "100000000", "--z", "0.3", "-o", str(out)], "--cells")
    assert not out.exists()


@pytest.mark.parametrize("command", [["curve", "IOS-4"], ["force", "IOS-4"], ["transform"]])
def test_huge_z_count_is_rejected_fast(capsys: pytest.CaptureFixture[str], command: list[str]) -> None:
    # START:STOP:COUNT with COUNT = 1e9 built a billion-element list (hung).
    t0 = time.perf_counter()
    _one_line_error(capsys, [*command, "--z", "0:0.5:1000000000"], "--z")
    assert time.perf_counter() - t0 < 5.0


def test_simulate_absurd_thickness_and_stretch(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "s.csv"
    base = ["simulate", "IOS-4", "-n", "1", "--steps", "1", "-q", "-o", str(out)]
    _one_line_error(capsys, [*base, "--to", "0.3", "--thickness", "1e300"], "thickness")  # was OverflowError
    _one_line_error(capsys, [*base, "--stretch", "-1e300"], "--to/--stretch")  # was a NaN solve, exit 3
    assert not out.exists()


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-8"])
def test_solver_z_geometric_inverts_the_lattice_length(name: str) -> None:
    """z_geometric of a length equals the z~ at which kinematics' lattice has that length (ERRATA 6)."""
    from origami_spring.solver import build_model
    from origami_spring.solver.results import z_from_length

    d = Design.from_type(name, cells=2)
    model = build_model(d)
    z = np.array([model.z0, 0.5, 0.7, 0.9])
    lengths = kinematics(d, z).length_geometric_mm
    _, z_geo = z_from_length(model, lengths, float(lengths[0]))
    np.testing.assert_allclose(z_geo, z, rtol=0, atol=1e-12)


def test_huge_counts_are_rejected_before_any_work(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    # --cycles / --crawl-cycles 1e9 died with a MemoryError traceback; --steps 1e9 hung.
    _one_line_error(capsys, ["crawl", "IOS-4", "--cycles", "1000000000"], "cycles")
    out = tmp_path / "rp"
    _one_line_error(
        capsys, ["reproduce", "--out", str(out), "--crawl-cycles", "1000000000", "--no-solver", "--quiet"], "cycles"
    )
    assert not out.exists()  # validated before the folders are made
    csv = tmp_path / "s.csv"
    for control in ("displacement", "arclength"):
        argv = ["simulate", "IOS-4", "-n", "1", "--to", "0.3", "--steps", "1000000000", "-q", "-o", str(csv)]
        _one_line_error(capsys, [*argv, "--control", control], "steps")
    assert not csv.exists()


def test_library_caps_name_the_parameter() -> None:
    from origami_spring import InvalidParameterError
    from origami_spring.robots.crawler import MAX_CYCLES, free_extensions
    from origami_spring.solver import ArcLengthOptions, SolverOptions

    assert free_extensions(0.2, 0.8, MAX_CYCLES, 1.0).shape == (MAX_CYCLES + 1,)
    with pytest.raises(InvalidParameterError, match="cycles"):
        free_extensions(0.2, 0.8, MAX_CYCLES + 1, 1.0)
    for cls in (SolverOptions, ArcLengthOptions):
        with pytest.raises(InvalidParameterError, match="steps"):
            cls(steps=10**9)


def test_eject_all_rejects_options_it_would_ignore(capsys: pytest.CaptureFixture[str]) -> None:
    # The ranking is of the paper's springs; --r0 20 used to be dropped silently.
    _one_line_error(capsys, ["eject", "ALL", "--r0", "20"], "--r0 20")
    _one_line_error(capsys, ["eject", "ALL", "-n", "4", "--k-c", "0.1"], "--cells 4 --k-c 0.1")
    assert main(["eject", "ALL", "--mu", "0.5"]) == 0


def test_shape_record_rejects_several_z_with_the_package_error() -> None:
    from origami_spring import InvalidParameterError
    from origami_spring.geometry.records import shape_record

    with pytest.raises(InvalidParameterError, match="single extension ratio"):  # was a bare ValueError
        shape_record(Design.from_type("IOS-4"), [0.1, 0.2])  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("options", "flag"),
    [
        (["--weld", "bad", "-o", "m.obj"], "--weld"),
        (["--thickness", "-1", "-o", "m.stl"], "--thickness"),
        (["--thickness", "0.5", "--gap", "-1", "-o", "m.stl"], "--gap"),
    ],
)
def test_mesh_errors_name_the_flag(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, options: list[str], flag: str
) -> None:
    # the library names these parameters weld, thickness and gap; the CLI prints the flag
    argv = ["mesh", "IOS-4", "--cells", "2", "--z", "0.5", *options]
    argv[-1] = str(tmp_path / argv[-1])
    _one_line_error(capsys, argv, f"invalid {flag}: ")
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("outputs", "needle"),
    [
        (["-o", "r.csv", "--summary", "r.txt"], "invalid --summary: got"),  # the flag typed, not -o/--output
        (["-o", "r.csv", "--summary", "r.csv"], "invalid --summary: got"),  # one file for both: refused, by suffix
        (["-o", "r.csv", "--mesh", "r.txt"], "invalid --mesh: got"),
        (["-o", "r.json"], "invalid -o/--output: got"),
    ],
)
def test_simulate_names_the_output_flag_that_is_wrong(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch, outputs: list[str], needle: str
) -> None:
    monkeypatch.chdir(tmp_path)
    _one_line_error(capsys, ["simulate", "IOS-4", "-n", "1", "--to", "0.3", "--steps", "1", *outputs], needle)
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_simulate_into_a_file_leaves_stdout_empty(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """Its one-line report goes to stderr and its progress bar is off on a pipe: stdout stays empty (the bar,
    on stdout, left an empty line there)."""
    out = tmp_path / "r.csv"
    assert main(["simulate", "IOS-4", "-n", "1", "--to", "0.3", "--steps", "2", "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith(f"wrote {out}: 2 increments, outcome completed")


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["force", "IOS-10", "--z", "0.5"], "missing --z0; allowed:"),  # not in Table S2: z~0 must be given
        (["shape", "IOS-4"], "missing --z; allowed:"),
    ],
)
def test_an_option_not_given_is_called_missing(
    capsys: pytest.CaptureFixture[str], argv: list[str], needle: str
) -> None:
    _one_line_error(capsys, argv, needle)  # it said "invalid --z0: got None"
