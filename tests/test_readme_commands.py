"""Every fenced ``origami-spring ...`` command in README.md runs as written (so the README never rots).

The commands are taken from the fenced code blocks in README order, the trailing ``# comment``
removed, and run in-process through :func:`origami_spring.cli.main`, one test per code block (so
pytest-xdist spreads them), each block in its own temporary folder (later commands of a block may
read files that earlier ones wrote, e.g. ``fit ios4.csv``). The one command in :data:`SLOW` is
``reproduce`` with the solver: the same command with ``--no-solver`` runs here, and the solver part
of the report is run by ``tests/test_report_reproduce.py`` (for RIOS-4). A substitute that is a command
the block has already run (the README's ``reproduce --no-solver`` line just before it) is not run a
second time: it would repeat the same ~3 s of CPU into the same folder. The commands in
:data:`ELSEWHERE` run as written in the test named there, beside the tests of their feature.
"""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest

from origami_spring.cli import main

README = Path(__file__).parents[1] / "README.md"

#: Commands not run here (measured time on the shared 2-core machine) -> the command run instead.
SLOW: dict[str, str] = {
    # 31-35 s with the structural solver for the six paper types (= make demo)
    "origami-spring reproduce --out demo-output": "origami-spring reproduce --out demo-output --no-solver",
}

#: Commands run as written by another test (file::test) instead of here.
ELSEWHERE: dict[str, str] = {
    # the sweep on an embedded Dask cluster of two worker processes (~10 s of CPU, most of it starting
    # the workers): run in the module of the sweep's other Dask clusters
    "origami-spring sweep sweep.toml -o results.parquet --workers 2": (
        "test_sweep_dask.py::test_the_readme_sweep_runs_as_written_on_its_embedded_cluster"
    ),
}

#: Files each command must leave in the folder (the rest only has to exit 0).
WRITES: dict[str, tuple[str, ...]] = {
    "curve": ("out.csv", "ios4.csv"),
    "mesh": ("spring.obj",),
    "fit": ("fit.png",),
    "pattern": ("ribbons.pdf",),
    "render": ("rios4.png",),
    "animate": ("ios4.gif",),
    "plot": ("curves.png",),
    "simulate": ("run.csv", "run.json"),
    "crawl": ("crawl.png",),
    "transform": ("transformer.png",),
    "reproduce": ("demo-output/index.html", "demo-output/report.json"),
}


def readme_blocks(text: str) -> list[list[str]]:
    """The ``origami-spring ...`` lines of each fenced code block of ``text``, comments removed, in order."""
    blocks: list[list[str]] = []
    for block in re.findall(r"^```[^\n]*\n(.*?)^```", text, flags=re.S | re.M):
        lines = [line.strip() for line in block.splitlines()]
        commands = [line.split(" #", 1)[0].strip() for line in lines if line.startswith("origami-spring")]
        if commands:
            blocks.append(commands)
    return blocks


def readme_commands(text: str) -> list[str]:
    """Every README command in order."""
    return [c for block in readme_blocks(text) for c in block]


BLOCKS = readme_blocks(README.read_text(encoding="utf-8"))
COMMANDS = readme_commands(README.read_text(encoding="utf-8"))


def test_readme_has_the_tour_commands() -> None:
    """The tour covers every area of the brief; the skip list names only commands that exist."""
    verbs = {shlex.split(c)[1] for c in COMMANDS}
    expected = {"shape", "curve", "mesh", "params", "force", "fit", "pattern", "render", "animate", "plot"}
    assert expected | {"simulate", "eject", "crawl", "transform", "reproduce"} <= verbs
    assert set(SLOW) <= set(COMMANDS) and set(SLOW.values()) <= set(COMMANDS)
    assert set(ELSEWHERE) <= set(COMMANDS)
    for where in ELSEWHERE.values():
        file, test = where.split("::")
        assert f"def {test}(" in (README.parent / "tests" / file).read_text(encoding="utf-8"), where
    assert README.read_text(encoding="utf-8").startswith("# origami-spring\n\n```\nmake demo ")


def test_readme_command_extraction_strips_comments() -> None:
    text = "x\n```\norigami-spring shape IOS-4 --z 0.5   # note\nmake test\n```\n`origami-spring not-fenced`\n"
    assert readme_commands(text) == ["origami-spring shape IOS-4 --z 0.5"]


@pytest.mark.slow
@pytest.mark.parametrize("block", BLOCKS, ids=[f"block{i}-{shlex.split(b[0])[1]}" for i, b in enumerate(BLOCKS)])
def test_every_readme_command_runs(
    block: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The commands of one README block in order in one folder: exit 0 and the files they promise exist."""
    monkeypatch.chdir(tmp_path)
    commands = [SLOW.get(c, c) for c in block if c not in ELSEWHERE]
    for command in (c for i, c in enumerate(commands) if c not in commands[:i]):
        argv = shlex.split(command)[1:]
        code = main(argv)
        out, err = capsys.readouterr()
        assert code == 0, f"{command!r} exited {code}: {err.strip()[-400:]}"
        for name in WRITES.get(argv[0], ()) if argv else ():
            if name in command or argv[0] == "reproduce":
                assert (tmp_path / name).stat().st_size > 0, (command, name)
        if "--json" in argv:
            assert out.lstrip().startswith(("{", "[")), command
        if argv[0] == "reproduce":  # prints the page's path; says the solver was not run
            assert Path(out.strip().splitlines()[-1]) == (tmp_path / "demo-output" / "index.html").resolve()
            report = json.loads((tmp_path / "demo-output" / "report.json").read_text(encoding="utf-8"))
            assert report["optional"]["structural solver"].startswith("not run")


def test_readme_python_blocks_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The ``python`` fenced blocks of README.md run as written (the quick start writes rios6.obj)."""
    blocks = re.findall(r"^```python\n(.*?)^```", README.read_text(encoding="utf-8"), flags=re.S | re.M)
    assert blocks
    monkeypatch.chdir(tmp_path)
    for block in blocks:
        exec(compile(block, str(README), "exec"), {})
    assert (tmp_path / "rios6.obj").stat().st_size > 0
