"""Running a sweep: batches of designs evaluated serially or on a Dask cluster, written as they finish.

The design table (:func:`~origami_spring.sweep.samplers.sample`) is cut into batches of contiguous
designs — about ``batch_rows`` rows each for the ``model`` evaluator (so the ~2 ms overhead of a
Dask task is small against its work), one design per batch for ``simulate``. With a
``dask.distributed.Client`` each batch is a task (retried if its worker dies); without one the
batches run in this process. A worker that sees the output folder writes its batch's Parquet part
there itself (atomic rename) and returns only the row count; otherwise (no output folder, or a
worker on another machine) the rows travel back and the client writes them (:mod:`.store`). The
client records which batches are done, so an interrupted sweep resumes with the batches it lacks.
Workers are warmed (the evaluators and pyarrow imported) before the first task.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from origami_spring.sweep.columns import columns_to_arrow
from origami_spring.sweep.evaluate_model import evaluate_model_batch
from origami_spring.sweep.evaluate_simulate import evaluate_simulate_batch
from origami_spring.sweep.samplers import DesignTable, sample
from origami_spring.sweep.spec import SweepSpec
from origami_spring.sweep.store import Store, open_store, ordered, write_part_if_visible

__all__ = ["TASK_RETRIES", "evaluate_and_write", "evaluate_batch", "plan", "run_sweep", "warm_up"]

#: Retries of a batch whose task raised (a killed worker is rescheduled by Dask on its own).
TASK_RETRIES: int = 3
#: After an interrupt, how long to wait (s) for the batches already executing on the workers, which
#: dask cannot stop, to finish writing their parts, so that the folder no longer changes on return.
CANCEL_WAIT_S: float = 60.0
#: Batches in flight per worker: keeps workers busy while bounding the client's memory.
IN_FLIGHT_PER_WORKER: int = 3

Progress = Callable[[int, int], None]


def plan(spec: SweepSpec, designs: DesignTable) -> list[tuple[int, int]]:
    """Design ranges [start, stop) of the batches, deterministic from the spec."""
    n = len(designs)
    per = 1 if spec.evaluator == "simulate" else max(1, spec.batch_rows // len(spec.states))
    return [(a, min(a + per, n)) for a in range(0, n, per)]


def evaluate_batch(spec: SweepSpec, designs: DesignTable) -> Any:
    """Rows of one batch as a pyarrow Table (runs on a worker or in-process)."""
    if spec.evaluator == "model":
        return columns_to_arrow(evaluate_model_batch(spec, designs))
    return columns_to_arrow(evaluate_simulate_batch(spec, designs))


def evaluate_and_write(spec: SweepSpec, designs: DesignTable, folder: str | None, digest: str, batch: int) -> Any:
    """A task: evaluate one batch; write its part when ``folder`` is visible here and return its row
    count (int), else return the rows (a pyarrow Table) for the client to keep or write."""
    table = evaluate_batch(spec, designs)
    if folder is not None and write_part_if_visible(folder, digest, batch, table):
        return int(table.num_rows)
    return table


def warm_up() -> None:
    """Import what a task needs (run once on every worker before the first task)."""
    import pyarrow.parquet  # noqa: F401

    import origami_spring.sweep.evaluate_model  # noqa: F401


def run_sweep(
    spec: SweepSpec,
    output: str | Path | None = None,
    *,
    client: Any = None,
    progress: Progress | None = None,
) -> Any:
    """Evaluate a sweep and return its rows as a pandas DataFrame ordered by (design_id, state_id).

    Parameters
    ----------
    spec : a validated :class:`~origami_spring.sweep.spec.SweepSpec`.
    output : folder for the Parquet parts and manifest (None: keep the rows in memory only). An
        interrupted run of the same spec resumes; anything else there is refused.
    client : a ``dask.distributed.Client`` (LocalCluster or a remote scheduler); None runs serially.
    progress : called with (rows done, rows total) after each batch (and once at the start).
    """
    import pandas as pd
    import pyarrow as pa

    designs = sample(spec)
    batches = plan(spec, designs)
    ns = len(spec.states)
    total = len(designs) * ns
    store: Store | None = None if output is None else open_store(output, spec, len(batches), total)
    done = set() if store is None else set(store.done)
    memory: dict[int, Any] = {}
    rows_done = sum((batches[b][1] - batches[b][0]) * ns for b in done)
    if progress is not None:
        progress(rows_done, total)

    def accept(b: int, result: Any) -> None:
        """Record a finished batch: a row count (a worker wrote the part) or its rows."""
        nonlocal rows_done
        if isinstance(result, int) and store is not None:
            store.written(b)
            rows_done += result
        elif store is not None:
            store.write_part(b, result)
            rows_done += result.num_rows
        else:
            memory[b] = result
            rows_done += result.num_rows
        if progress is not None:
            progress(rows_done, total)

    todo = [b for b in range(len(batches)) if b not in done]
    if client is None:
        for b in todo:
            a, c = batches[b]
            accept(b, evaluate_batch(spec, designs.slice(a, c)))
    else:
        _run_on_client(client, spec, designs, batches, todo, accept, None if store is None else str(store.path))
    if store is not None:
        df = store.read()
        from origami_spring.sweep.summary import summarize

        store.finish(summarize(spec, df))
        return df
    if not memory:
        return pd.DataFrame()
    return ordered(pa.concat_tables([memory[b] for b in sorted(memory)]).to_pandas())


def _executing(dask_worker: Any, prefix: str) -> int:
    """Tasks with keys starting with ``prefix`` still running on this worker (cancelled ones included)."""
    running = ("executing", "cancelled", "long-running")
    return sum(1 for ts in dask_worker.state.tasks.values() if str(ts.key).startswith(prefix) and ts.state in running)


def _wait_until_idle(client: Any, prefix: str) -> None:
    """Wait (at most :data:`CANCEL_WAIT_S`) until no worker runs a task of this sweep: a cancelled task
    that was already executing still finishes and writes its part."""
    import time

    deadline = time.monotonic() + CANCEL_WAIT_S
    while time.monotonic() < deadline:
        counts = client.run(_executing, prefix=prefix, on_error="ignore")
        if not any(isinstance(n, int) and n > 0 for n in counts.values()):
            return
        time.sleep(0.02)


def _run_on_client(
    client: Any,
    spec: SweepSpec,
    designs: DesignTable,
    batches: list[tuple[int, int]],
    todo: list[int],
    accept: Callable[[int, Any], None],
    folder: str | None,
) -> None:
    from dask.distributed import as_completed

    workers = max(1, len(client.scheduler_info().get("workers", {})))
    limit = IN_FLIGHT_PER_WORKER * workers
    digest = spec.digest()
    client.run(warm_up, on_error="ignore")  # a worker lost meanwhile just imports on its first task
    spec_future = client.scatter(spec, broadcast=True)
    pending = iter(todo)
    keys: dict[str, int] = {}
    live: dict[str, Any] = {}

    def submit() -> Any:
        b = next(pending, None)
        if b is None:
            return None
        a, c = batches[b]
        fut = client.submit(
            evaluate_and_write,
            spec_future,
            designs.slice(a, c),
            folder,
            digest,
            b,
            key=f"sweep-{digest[:12]}-{b}",
            retries=TASK_RETRIES,
            pure=False,
        )
        keys[fut.key] = b
        live[fut.key] = fut
        return fut

    first = [f for f in (submit() for _ in range(limit)) if f is not None]
    queue = as_completed(first)
    try:
        for fut in queue:
            accept(keys.pop(fut.key), fut.result())
            live.pop(fut.key).release()
            nxt = submit()
            if nxt is not None:
                queue.add(nxt)
    finally:  # interrupted or failed: nothing of this sweep keeps running on the cluster
        queue.clear()
        if live:
            client.cancel(list(live.values()), force=True)
            _wait_until_idle(client, f"sweep-{digest[:12]}-")
        spec_future.release()
