"""CLI contract of `shape`, `curve`, `mesh`, and its handling of bad input."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from origami_spring import Design, kinematics
from origami_spring.cli import main

SHAPE_KEYS = (
    "type sides ribbons rigidized r0_mm side_mm cells z phi_rad phi_prime_rad radius_mm alpha_rad beta_rad "
    "omega1_rad omega1_dihedral_rad omega_b_rad omega2_rad twist_per_cell_rad twist_rad length_mm lambda"
).split()


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_shape_json_contract(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["shape", "IOS-4", "--r0", "10", "--cells", "8", "--z", "0.5", "--json"], capsys)
    assert code == 0
    rec = json.loads(out)
    for key in SHAPE_KEYS:
        assert key in rec, key
    for key in ("twist_per_cell_rad", "twist_rad", "length_mm", "lambda"):
        assert set(rec[key]) == {"paper", "geometric"}
    kin = kinematics(Design.from_type("IOS-4", r0_mm=10, cells=8), 0.5)
    assert rec["twist_rad"]["geometric"] == pytest.approx(kin.twist_geometric[0])
    assert rec["length_mm"]["paper"] == pytest.approx(1.205 * 2 * rec["side_mm"] * 8 * 0.5)
    assert rec["lambda"]["paper"] == 1.205 and rec["type"] == "IOS-4" and rec["ribbons"] == 2


def test_shape_table(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["shape", "RIOS-10", "--side", "5", "--z", "0.3"], capsys)
    assert code == 0 and "lambda_source" in out and "geometric (not given by the paper" in out


def test_curve_csv(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "out.csv"
    code, _, _ = run(["curve", "RIOS-6", "--r0", "10", "--cells", "8", "--z", "0:0.9:46", "--csv", str(path)], capsys)
    assert code == 0
    rows = list(csv.DictReader(path.open()))
    assert len(rows) == 46
    assert {"twist_rad_paper", "twist_rad_geometric", "length_mm_paper", "length_mm_geometric"} <= set(rows[0])
    z = np.array([float(r["z"]) for r in rows])
    np.testing.assert_allclose(z, np.linspace(0, 0.9, 46), atol=1e-12)
    kin = kinematics(Design.from_type("RIOS-6", r0_mm=10, cells=8), z)
    np.testing.assert_allclose([float(r["radius_mm"]) for r in rows], kin.radius_mm, rtol=1e-10)


def test_mesh_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "spring.obj"
    code, _, _ = run(["mesh", "IOS-8", "--r0", "10", "--cells", "8", "--z", "0.5", "-o", str(path)], capsys)
    assert code == 0 and path.read_text().count("\nf ") == 2 * 4 * 8


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["shape", "IOS-4", "--z", "1.0"], "--z"),
        (["shape", "IOS-4", "--z", "-0.1"], "--z"),
        (["shape", "IOS-4", "--z", "nan"], "--z"),
        (["shape", "IOS-4", "--z", "inf"], "--z"),
        (["shape", "IOS-5", "--z", "0.5"], "TYPE"),
        (["shape", "IOS-2", "--z", "0.5"], "TYPE"),
        (["shape", "FOO", "--z", "0.5"], "TYPE"),
        (["shape", "IOS-4", "--z", "0.5", "--r0", "0"], "--r0"),
        (["shape", "IOS-4", "--z", "0.5", "--side", "-2"], "--side"),
        (["shape", "IOS-4", "--z", "0.5", "--r0", "5", "--side", "5"], "--r0"),
        (["shape", "IOS-4", "--z", "0.5", "--cells", "0"], "--cells"),
        (["curve", "IOS-4", "--z", "0:2:5"], "--z"),
        (["curve", "IOS-4", "--z", "0:0.5"], "--z"),
        (["curve", "IOS-4", "--z", "0:0.5:x"], "--z"),
    ],
)
def test_bad_input_exit_2_one_line(argv: list[str], needle: str, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(argv, capsys)
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and needle in err and "Traceback" not in err


def test_bad_output_paths_leave_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["mesh", "IOS-4", "--z", "0.5", "-o", str(tmp_path / "x.xyz")], capsys)
    assert code == 2 and "output" in err
    code, _, err = run(["mesh", "IOS-4", "--z", "0.5", "-o", str(tmp_path / "missing" / "x.obj")], capsys)
    assert code == 2 and "output" in err
    code, _, err = run(["curve", "IOS-4", "--csv", str(tmp_path / "x.txt")], capsys)
    assert code == 2
    assert not list(tmp_path.iterdir())


def test_non_integer_cells_is_a_usage_error_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["shape", "IOS-4", "--z", "0.5", "--cells", "2.5"], capsys)
    assert code == 2 and "--cells" in err and "Traceback" not in err


def test_console_script_exits_2_without_traceback() -> None:
    exe = Path(sys.executable).with_name("origami-spring")
    proc = subprocess.run([str(exe), "shape", "IOS-4", "--z", "1.5"], capture_output=True, text=True, check=False)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "origami-spring: error: invalid --z: got 1.5; allowed: finite numbers in [0, 1)"
    ]


#: What ``shape`` must not import: the plotting/mesh/numerics libraries, the other commands' modules and
#: the library parts only they use, rich (progress bars, help) and the segment-spec reader (tomllib).
SHAPE_MUST_NOT_LOAD = (
    "matplotlib",
    "trimesh",
    "ezdxf",
    "scipy",
    "PIL",
    "rich",
    "tomllib",
    "origami_spring.solver",
    "origami_spring.report",
    "origami_spring.export",
    "origami_spring.viz",
    "origami_spring.mechanics",
    "origami_spring.robots",
    "origami_spring.sweep",
    "origami_spring.studio",
    "origami_spring.geometry.segments",
    "origami_spring.geometry.pattern",
    *(f"origami_spring.cli.{m}" for m in ("fabrication", "mechanics", "solver", "robots", "report", "sweep", "studio")),
)


def test_shape_loads_no_heavy_module_and_python_m_runs_the_cli() -> None:
    """``shape --json`` imports none of :data:`SHAPE_MUST_NOT_LOAD` (each command's module loads on use)."""
    import subprocess
    import sys

    code = (
        "import sys; from origami_spring.cli import main; rc = main(['shape', 'IOS-4', '--z', '0.5', '--json']); "
        f"heavy = {SHAPE_MUST_NOT_LOAD!r}; "
        "print('LOADED', [m for m in heavy if m in sys.modules], rc)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "LOADED [] 0"
    m = subprocess.run(
        [sys.executable, "-m", "origami_spring", "shape", "IOS-4", "--z", "0.5", "--json"],
        capture_output=True,
        text=True,
    )
    assert m.returncode == 0 and json.loads(m.stdout)["type"] == "IOS-4"


def test_the_command_table_lists_every_command_in_help_order() -> None:
    """``COMMANDS`` (name -> module, loaded on use) names exactly the commands the modules define, and
    ``--help`` lists them in its order."""
    import importlib

    from typer.main import get_command_name

    from origami_spring.cli.app import COMMANDS, app

    for module in set(COMMANDS.values()):
        importlib.import_module(f"origami_spring.cli.{module}")
    defined = {
        info.name or get_command_name(info.callback.__name__): info.callback.__module__.rsplit(".", 1)[1]
        for info in app.registered_commands
        if info.callback is not None
    }
    assert defined == COMMANDS
    proc = subprocess.run(
        [sys.executable, "-m", "origami_spring", "--help"],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "200"},
    )
    listed = [
        line.split()[1] for line in proc.stdout.splitlines() if line.startswith("│ ") and line.split()[1] in COMMANDS
    ]
    assert proc.returncode == 0 and listed == list(COMMANDS)


def test_every_flag_an_error_can_name_is_an_option_of_some_command() -> None:
    """``FLAGS`` (library parameter -> flag, partly derived from the parameter's name) names only options
    that a command really has, so an error never points the user at a flag that does not exist."""
    import typer

    from origami_spring.cli.app import COMMANDS, FLAGS, app

    group = typer.main.get_command(app)
    ctx = group.make_context("origami-spring", ["shape"], resilient_parsing=True)
    options = {
        opt
        for name in COMMANDS
        for param in group.get_command(ctx, name).params
        for opt in (*param.opts, *param.secondary_opts)
    }
    named = {flag for value in FLAGS.values() for flag in value.split(" ")[0].split("/") if flag.startswith("-")}
    assert named and named <= options, sorted(named - options)


def test_a_mistyped_command_exits_2_naming_the_close_one(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["shap", "IOS-4"], capsys)
    assert code == 2 and "No such command 'shap'" in err and "'shape'" in err


def test_the_solver_package_loads_its_compiled_kernels_only_on_use() -> None:
    """A solver submodule that needs no kernel (the model, the stored sliding study that ``reproduce --no-solver``
    tabulates) loads no numba and no kernel module; a public name of the package loads its module on first use
    (the previous release's ``simulate_stretch`` is ``stretch``)."""
    code = (
        "import sys; import origami_spring.solver as s; "
        "from origami_spring.report.sliding_part import sliding_table; "
        "from origami_spring.solver.sliding import load_sliding_study; "
        "k = 'origami_spring.solver.kernels'; "
        "rows = len(sliding_table(*load_sliding_study()).rows); before = 'numba' in sys.modules or k in sys.modules; "
        "f = s.simulate; print('LOADED', before, k in sys.modules, rows > 0, s.simulate_stretch is s.stretch)"
    )
    assert _last_line_printed_by(code) == "LOADED False True True True"


def test_dir_of_the_public_packages_lists_their_public_names_only() -> None:
    """``dir(origami_spring)`` and ``dir(origami_spring.solver)`` hold ``__all__`` and the module dunders, not the
    helpers the ``__init__`` imports (``TYPE_CHECKING``, ``annotations``, the lazy table)."""
    import origami_spring
    import origami_spring.solver

    for package in (origami_spring, origami_spring.solver):
        names = dir(package)
        assert [n for n in names if not (n.startswith("__") and n.endswith("__"))] == sorted(
            n for n in package.__all__ if n != "__version__"
        )
        assert "__doc__" in names and "TYPE_CHECKING" not in names
        try:
            package.no_such_name  # noqa: B018
        except AttributeError as exc:
            assert "no_such_name" in str(exc)
        else:
            raise AssertionError("no AttributeError")


def test_version_prints_the_package_version_and_exits_0(capsys: pytest.CaptureFixture[str]) -> None:
    from origami_spring import __version__
    from origami_spring.cli import main

    assert main(["--version"]) == 0
    assert capsys.readouterr().out == f"origami-spring {__version__}\n"


def test_a_public_name_that_is_also_a_submodule_name_stays_the_public_object() -> None:
    """``origami_spring.solver.supports`` is a module and the function it defines: with every submodule imported
    first (as the path follower imports ``supports``), each public name of the lazy packages is still the object
    it names, never a module."""
    code = (
        "import importlib, pkgutil, types, origami_spring, origami_spring.solver as s; "
        "[importlib.import_module(m.name) for m in pkgutil.walk_packages(s.__path__, 'origami_spring.solver.')]; "
        "bad = [n for p in (origami_spring, s) for n in p.__all__ if isinstance(getattr(p, n), types.ModuleType)]; "
        "print('MODULES', bad, callable(s.supports), callable(s.arclength))"
    )
    assert _last_line_printed_by(code) == "MODULES [] True True"


def _last_line_printed_by(code: str) -> str:
    """The last line a fresh interpreter running ``code`` prints (a clean ``sys.modules``)."""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return out.strip().splitlines()[-1]


def test_curve_json_holds_the_csv_rows_with_null_where_the_csv_is_empty(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    """``curve --json`` prints the rows of the CSV (same columns, full precision; ``--csv`` still writes the file),
    a value the CSV leaves empty (IOS-10 has no Table S2 force) as null; strict JSON."""
    from origami_spring.cli import main

    out = tmp_path / "c.csv"
    assert main(["curve", "IOS-10", "--cells", "2", "--z", "0.1:0.7:4", "--json", "--csv", str(out)]) == 0
    rows = json.loads(capsys.readouterr().out)
    with out.open(newline="") as f:
        table = list(csv.DictReader(f))
    assert len(rows) == len(table) == 4 and list(rows[0]) == list(table[0])
    for got, want in zip(rows, table, strict=True):
        for name, cell in want.items():
            assert (got[name] is None) if cell == "" else got[name] == pytest.approx(float(cell), rel=1e-11, abs=1e-12)
    assert rows[0]["force_N"] is None and rows[0]["radius_mm"] > 0.0


def test_csv_text_formats_columns_with_12_digits_and_an_empty_cell_for_nan() -> None:
    from origami_spring.io import csv_text

    text = csv_text({"z": np.array([0.1, 1.0 / 3.0]), "force_N": np.array([np.nan, 2.0]), "k": [1, 2]})
    assert text == "z,force_N,k\n0.1,,1\n0.333333333333,2,2\n"
