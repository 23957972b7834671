"""Sweep specs: validation once in the library, one-line CLI errors (exit 2), samplers deterministic."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from origami_spring.cli import main
from origami_spring.errors import InvalidParameterError
from origami_spring.sweep.samplers import sample
from origami_spring.sweep.spec import parse_spec

ROOT = Path(__file__).parents[1]
BASE = """
[sweep]
evaluator = "model"
{sweep}
[parameters]
type = ["IOS-4", "RIOS-6"]
r0_mm = {r0}
cells = [2, 4]
[states]
z = {states}
"""


def _spec(sweep: str = "", r0: str = "[5.0, 10.0]", states: str = "[0.3, 0.5]") -> str:
    return BASE.format(sweep=sweep, r0=r0, states=states)


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        (_spec(sweep="colour = 1"), "sweep.colour"),
        (_spec(r0="{ min = 10.0, max = 5.0, count = 3 }"), "parameters.r0_mm"),
        (_spec(r0="[]"), "parameters.r0_mm"),
        (_spec(states="[0.3, nan]"), "states.z[1]"),
        (_spec(states="[0.3, 1.2]"), "states.z"),
        (_spec(r0="{ min = 5.0, max = inf, count = 3 }"), "parameters.r0_mm.max"),
        (_spec(sweep='sampler = "lhs"'), "sweep.samples"),
        (_spec() + "\n[bogus]\nx = 1\n", "bogus"),
        ("[sweep\n", "valid TOML"),
    ],
)
def test_bad_spec_exits_2_with_one_line(
    text: str, needle: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "s.toml"
    spec.write_text(text, encoding="utf-8")
    code = main(["sweep", str(spec), "-o", str(tmp_path / "out"), "--workers", "0"])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and needle in err, err
    assert not (tmp_path / "out").exists()


def test_lhs_is_stratified_and_seeded() -> None:
    import tomllib

    data = tomllib.loads(_spec(sweep='sampler = "lhs"\nsamples = 40\nseed = 7', r0="{ min = 5.0, max = 25.0 }"))
    spec = parse_spec(data)
    a, b = sample(spec), sample(spec)
    assert np.array_equal(a.size_mm, b.size_mm) and np.array_equal(a.types, b.types)
    strata = np.floor((a.size_mm - 5.0) / 20.0 * 40).astype(int)
    assert sorted(strata) == list(range(40))  # one draw per stratum
    assert set(a.types) == {"IOS-4", "RIOS-6"} and np.count_nonzero(a.types == "IOS-4") == 20


def test_grid_counts_designs_and_validates_in_the_library() -> None:
    import tomllib

    spec = parse_spec(tomllib.loads(_spec(r0="{ min = 5.0, max = 10.0, count = 3 }")))
    assert len(sample(spec)) == 2 * 3 * 2
    with pytest.raises(InvalidParameterError, match="cells"):
        parse_spec(tomllib.loads(_spec().replace("cells = [2, 4]", "cells = [0]")))


def test_example_spec_is_the_packaged_one_and_written_by_write_example(tmp_path: Path) -> None:
    out = tmp_path / "s.toml"
    assert main(["sweep", "--write-example", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == (ROOT / "examples" / "sweep_small.toml").read_text(encoding="utf-8")
    assert main(["sweep", "--write-example", str(out)]) == 2  # never overwritten


def test_a_sweep_into_a_pipe_prints_its_result_lines_and_nothing_on_stderr(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Not on a terminal (a log, a pipe, this test) the progress bar is off: stderr stays empty (a transient bar
    left an empty line there), and an error would be its one line alone."""
    spec = tmp_path / "s.toml"
    spec.write_text(_spec(), encoding="utf-8")
    assert main(["sweep", str(spec), "-o", str(tmp_path / "out"), "--workers", "0", "--no-plot"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    assert captured.out.splitlines()[0].startswith("16 rows (8 designs)")  # 2 types x 2 r0 x 2 cells, 2 states
