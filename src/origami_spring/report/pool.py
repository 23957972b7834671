"""The report's solver runs, in worker processes when the machine has more than one core.

Each run is the same function of the same plain arguments (:func:`.solver_part.solve_type`) in a worker
as in the serial loop, so the results are identical (tested). Workers are forked from a forkserver that
has imported the solver once (``spawn`` where there is none); the longest runs are submitted first.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import time
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from typing import TYPE_CHECKING

from origami_spring.ranges import check_count

if TYPE_CHECKING:
    from multiprocessing.context import BaseContext

    from origami_spring.report.solver_part import SolverRun

__all__ = ["MAX_JOBS", "SolverBatch", "available_cores", "check_jobs", "where_run"]

#: Most worker processes: each holds its own interpreter, solver and one run (the whole serial
#: ``reproduce --solver`` peaks at ~290 MB RSS, /usr/bin/time), and runs one type at a time, so more
#: workers than the machine's cores (or than the runs: the batch never starts more) only add memory.
MAX_JOBS = 16

#: Modules the forkserver imports once, so that each forked worker starts with the solver loaded.
_PRELOAD = ["origami_spring.report.solver_part", "origami_spring.solver.trace", "origami_spring.solver.results"]


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity where the OS tells it), >= 1."""
    if hasattr(os, "sched_getaffinity"):  # not on every OS
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def check_jobs(jobs: int | None) -> int:
    """``jobs`` validated: an integer in [1, MAX_JOBS]; None means the available cores (capped)."""
    if jobs is None:
        return min(available_cores(), MAX_JOBS)
    return check_count("jobs", jobs, 1, MAX_JOBS, ", or 0 on the command line (None in Python) for the available cores")


def where_run(workers: int) -> str:
    """Where the runs went, in words: ``"in 2 worker processes"``, or ``"one after the other"`` (0 workers)."""
    return f"in {workers} worker process{'es' if workers > 1 else ''}" if workers else "one after the other"


def _context() -> BaseContext:
    if "forkserver" in mp.get_all_start_methods():
        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload(_PRELOAD)
        return ctx
    return mp.get_context("spawn")


def _cost(name: str) -> int:
    """Rough relative cost of a paper type's run for the submission order: the 2k of IOS-2k / RIOS-2k."""
    try:
        return int(name.rsplit("-", 1)[1])
    except (IndexError, ValueError):
        return 0


class SolverBatch:
    """The solver runs of ``types`` (paper types, r0 = 10 mm, n = 8) to ``target_z`` in ``steps`` nominal
    increments.

    With ``jobs`` = 1 nothing starts before :meth:`collect`, which runs them one after the other in this
    process. With ``jobs`` > 1 they start at once in min(jobs, len(types)) worker processes and go on while
    the report draws; :meth:`collect` returns them in the order of ``types``. Use it as a context manager:
    leaving it shuts the workers down (runs not started are cancelled).
    """

    def __init__(self, types: tuple[str, ...], *, jobs: int, target_z: float = 0.8, steps: int = 20) -> None:
        from origami_spring.report.solver_part import solve_type

        self.types = tuple(types)
        self.jobs = check_jobs(jobs)
        self.target_z, self.steps = target_z, steps
        self.workers = min(self.jobs, len(self.types)) if self.jobs > 1 else 0
        self._t0 = time.perf_counter()
        self._executor: ProcessPoolExecutor | None = None
        self._futures: list[Future[SolverRun | str]] = []
        if self.workers:
            self._executor = ProcessPoolExecutor(self.workers, mp_context=_context())
            order = sorted(range(len(self.types)), key=lambda i: -_cost(self.types[i]))  # stable: ties keep order
            futures = {i: self._executor.submit(solve_type, self.types[i], target_z, steps) for i in order}
            self._futures = [futures[i] for i in range(len(self.types))]

    def __enter__(self) -> SolverBatch:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Shut the workers down (waits for the runs in progress; cancels the others)."""
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None

    def collect(self, progress: Callable[[str], None] | None = None) -> tuple[list[SolverRun], str]:
        """The runs in the order of ``types`` and a status text; ``progress`` gets ``"solver NAME"`` before
        each serial run, or as each worker's run is collected."""
        from origami_spring.report.solver_part import solve_type

        outcomes: list[SolverRun | str] = []
        retried: list[str] = []
        for i, name in enumerate(self.types):
            if not self.workers:
                if progress is not None:
                    progress(f"solver {name}")
                outcomes.append(solve_type(name, self.target_z, self.steps))
                continue
            try:
                outcome = self._futures[i].result()
            except Exception:  # a worker that died (e.g. a script without the __main__ guard): run it here
                outcome = solve_type(name, self.target_z, self.steps)
                retried.append(name)
            outcomes.append(outcome)
            if progress is not None:
                progress(f"solver {name}")
        self.close()
        runs = [o for o in outcomes if not isinstance(o, str)]
        failed = [o for o in outcomes if isinstance(o, str)]
        wall = time.perf_counter() - self._t0
        status = (
            f"bar-and-hinge solver run for {len(runs)} types {where_run(self.workers)}: {wall:.1f} s wall, "
            f"{sum(r.seconds for r in runs):.1f} s of solver time"
        )
        if retried:
            status += f"; {', '.join(retried)} run in this process (a worker process failed)"
        if failed:
            status += "; failed: " + "; ".join(failed)
        return runs, status
