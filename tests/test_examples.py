"""Every script in examples/ runs and gives its documented numbers (so the docs never rot)."""

from __future__ import annotations

import importlib.util
import runpy
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).parents[1] / "examples").glob("*.py"))


def _load(path: Path):  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(path.stem, path)
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs_as_a_script(path: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(sys, "argv", [str(path), str(tmp_path)])
    runpy.run_path(str(path), run_name="__main__")
    assert any(tmp_path.iterdir())


def test_quickstart_numbers(tmp_path: Path) -> None:
    res = _load(EXAMPLES[[p.stem for p in EXAMPLES].index("quickstart")]).main(tmp_path)
    assert 9.0 < res["radius_mm"] < 10.0 and res["omega2_rad"] > 0


def test_twist_descriptions_ratio_errata5(tmp_path: Path) -> None:
    res = _load(EXAMPLES[[p.stem for p in EXAMPLES].index("twist_descriptions")]).main(tmp_path)
    assert res == pytest.approx({"IOS-4": 4.0, "IOS-6": 3.0, "IOS-8": 8 / 3}, rel=1e-9)


def test_programmable_spring_twist_reverses(tmp_path: Path) -> None:
    res = _load(EXAMPLES[[p.stem for p in EXAMPLES].index("programmable_spring")]).main(tmp_path)
    assert res["peak_twist_rad"] > 3.0 and res["final_twist_rad"] < -5.0 and 5.0 < res["reversal_force_N"] < 8.0
