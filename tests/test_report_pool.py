"""The report's solver runs in a real process pool: the same runs, to the last bit, as one after the other."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from origami_spring.cli import main
from origami_spring.errors import InvalidParameterError
from origami_spring.report.pool import MAX_JOBS, SolverBatch, check_jobs
from origami_spring.report.solver_part import SolverRun, run_solver, solver_table

_TYPES = ("RIOS-4", "IOS-4")
_ARRAYS = ("z", "z_geometric", "stretch_mm", "twist_rad", "force_N")


def _table_without_times(runs: list[SolverRun]) -> list[tuple[object, ...]]:
    t = solver_table(runs)
    keep = [i for i, c in enumerate(t.columns) if "time" not in c]
    return [tuple(row[i] for i in keep) for row in t.rows]


def test_pool_runs_equal_the_serial_runs() -> None:
    pooled, status = run_solver(_TYPES, target_z=0.5, steps=6, jobs=2)  # two worker processes
    serial, _ = run_solver(_TYPES, target_z=0.5, steps=6, jobs=1)
    assert "in 2 worker processes" in status and "failed" not in status
    assert [r.design.name for r in pooled] == list(_TYPES)  # the order asked for, not the finishing order
    for a, b in zip(pooled, serial, strict=True):
        for name in _ARRAYS:
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=f"{a.design.name} {name}")
        assert a.energy_mJ == b.energy_mJ and a.complete == b.complete
        assert len(a.path.increments) == len(b.path.increments) > 1
        for ia, ib in zip(a.path.increments, b.path.increments, strict=True):
            np.testing.assert_array_equal(ia.x, ib.x)
        skip = {"ms_per_iteration", "wall_time_s", "assembly_s", "solve_s", "assembly_share", "solve_share"}
        assert {k: v for k, v in a.summary.items() if k not in skip} == {
            k: v for k, v in b.summary.items() if k not in skip
        }
    assert _table_without_times(pooled) == _table_without_times(serial)


def test_a_batch_left_early_shuts_its_workers_down() -> None:
    with SolverBatch(("RIOS-4",), jobs=2, target_z=0.3, steps=3) as batch:
        assert batch.workers == 1  # never more workers than runs
        executor = batch._executor
        assert executor is not None
    assert batch._executor is None
    with pytest.raises(RuntimeError):  # a shut-down pool takes no work
        executor.submit(print)


@pytest.mark.parametrize("jobs", [0, -1, MAX_JOBS + 1, True, 2.0, "2"])
def test_bad_jobs_named(jobs: object) -> None:
    with pytest.raises(InvalidParameterError, match="jobs"):
        check_jobs(jobs)  # type: ignore[arg-type]


def test_jobs_default_is_the_available_cores() -> None:
    import os

    assert check_jobs(None) == min(len(os.sched_getaffinity(0)), MAX_JOBS)


@pytest.mark.parametrize("quiet", [["--quiet"], []])
def test_cli_bad_jobs_is_one_line_before_any_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], quiet: list[str]
) -> None:
    """With or without the progress display (which starts with the first step, after the options' checks)."""
    out = tmp_path / "report"
    assert main(["reproduce", "--out", str(out), "--jobs", "17", "--no-solver", *quiet]) == 2
    err = capsys.readouterr().err
    assert err.startswith("origami-spring: error: invalid --jobs: got 17") and err.count("\n") == 1
    assert not out.exists()
