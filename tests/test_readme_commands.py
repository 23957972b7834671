"""Every fenced ``origami-spring ...`` command in README.md runs as written (so the README never rots).

The commands are taken from the fenced code blocks in README order, the trailing ``# comment``
removed, and run through :func:`origami_spring.cli.main` in one temporary folder (later commands
may read files that earlier ones wrote, e.g. ``fit ios4.csv``). Commands slower than 10 s are
listed in :data:`SLOW` with their measured time and skipped here; they were run by hand.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from origami_spring.cli import main

README = Path(__file__).parents[1] / "README.md"

#: Commands skipped here because they take longer than 10 s (measured time on the shared 2-core machine).
SLOW: dict[str, str] = {
    # run by hand on 2026-12-13: exit 0, "13 tables, 11 figures in 33.4 s"
    "origami-spring reproduce --out demo-output": "31-35 s with the structural solver (= make demo)",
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


def readme_commands(text: str) -> list[str]:
    """The ``origami-spring ...`` lines of the fenced code blocks of ``text``, comments removed, in order."""
    commands: list[str] = []
    for block in re.findall(r"^```[^\n]*\n(.*?)^```", text, flags=re.S | re.M):
        for line in block.splitlines():
            line = line.strip()
            if line.startswith("origami-spring"):
                commands.append(line.split(" #", 1)[0].strip())
    return commands


COMMANDS = readme_commands(README.read_text(encoding="utf-8"))


def test_readme_has_the_tour_commands() -> None:
    """The tour covers every area of the brief; the skip list names only commands that exist."""
    verbs = {shlex.split(c)[1] for c in COMMANDS}
    expected = {"shape", "curve", "mesh", "params", "force", "fit", "pattern", "render", "animate", "plot"}
    assert expected | {"simulate", "eject", "crawl", "transform", "reproduce"} <= verbs
    assert set(SLOW) <= set(COMMANDS)
    assert README.read_text(encoding="utf-8").startswith("# origami-spring\n\n```\nmake demo ")


def test_readme_command_extraction_strips_comments() -> None:
    text = "x\n```\norigami-spring shape IOS-4 --z 0.5   # note\nmake test\n```\n`origami-spring not-fenced`\n"
    assert readme_commands(text) == ["origami-spring shape IOS-4 --z 0.5"]


def test_every_readme_command_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """All README commands in order in one folder: exit 0 and the files they promise exist."""
    monkeypatch.chdir(tmp_path)
    ran: list[str] = []
    for command in COMMANDS:
        if command in SLOW:
            continue
        argv = shlex.split(command)[1:]
        code = main(argv)
        out, err = capsys.readouterr()
        assert code == 0, f"{command!r} exited {code}: {err.strip()[-400:]}"
        for name in WRITES.get(argv[0], ()) if argv else ():
            if name in command or argv[0] == "reproduce":
                assert (tmp_path / name).stat().st_size > 0, (command, name)
        if "--json" in argv:
            assert out.lstrip().startswith(("{", "[")), command
        ran.append(command)
    assert len(ran) == len(COMMANDS) - len(SLOW)


def test_readme_python_blocks_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The ``python`` fenced blocks of README.md run as written (the quick start writes rios6.obj)."""
    blocks = re.findall(r"^```python\n(.*?)^```", README.read_text(encoding="utf-8"), flags=re.S | re.M)
    assert blocks
    monkeypatch.chdir(tmp_path)
    for block in blocks:
        exec(compile(block, str(README), "exec"), {})
    assert (tmp_path / "rios6.obj").stat().st_size > 0


@pytest.mark.parametrize("command", sorted(SLOW))
def test_slow_readme_command_is_skipped(command: str) -> None:
    """Reported as skipped (with its measured time) so that it shows in every test run."""
    pytest.skip(f"{command!r} takes {SLOW[command]}: run by hand, not in the suite")
