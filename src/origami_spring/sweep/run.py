"""Running a sweep: batches of designs evaluated serially or on a Dask cluster, written as they finish.

The design table (:func:`~origami_spring.sweep.samplers.sample`) is cut into batches of contiguous
designs — about ``batch_rows`` rows each for the ``model`` evaluator (so the ~2 ms overhead of a
Dask task is small against its work), one design per batch for ``simulate``. With a
``dask.distributed.Client`` each batch is a task (retried if its worker dies); without one the
batches run in this process. Results reach the client, which writes each as a Parquet part
(:mod:`.store`), so an interrupted sweep resumes with the batches it lacks.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from origami_spring.sweep.evaluate_model import evaluate_model_batch
from origami_spring.sweep.evaluate_simulate import evaluate_simulate_batch
from origami_spring.sweep.samplers import DesignTable, sample
from origami_spring.sweep.spec import SweepSpec
from origami_spring.sweep.store import Store, columns_to_arrow, open_store

__all__ = ["TASK_RETRIES", "evaluate_batch", "plan", "run_sweep"]

#: Retries of a batch whose task raised (a killed worker is rescheduled by Dask on its own).
TASK_RETRIES: int = 3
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
    fn = evaluate_model_batch if spec.evaluator == "model" else evaluate_simulate_batch
    return columns_to_arrow(fn(spec, designs))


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

    def accept(b: int, table: Any) -> None:
        nonlocal rows_done
        if store is not None:
            store.write_part(b, table)
        else:
            memory[b] = table
        rows_done += table.num_rows
        if progress is not None:
            progress(rows_done, total)

    todo = [b for b in range(len(batches)) if b not in done]
    if client is None:
        for b in todo:
            a, c = batches[b]
            accept(b, evaluate_batch(spec, designs.slice(a, c)))
    else:
        _run_on_client(client, spec, designs, batches, todo, accept)
    if store is not None:
        df = store.read()
        from origami_spring.sweep.summary import summarize

        store.finish(summarize(spec, df))
        return df
    if not memory:
        return pd.DataFrame()
    df = pa.concat_tables([memory[b] for b in sorted(memory)]).to_pandas()
    return df.sort_values(["design_id", "state_id"], kind="stable").reset_index(drop=True)


def _run_on_client(
    client: Any,
    spec: SweepSpec,
    designs: DesignTable,
    batches: list[tuple[int, int]],
    todo: list[int],
    accept: Callable[[int, Any], None],
) -> None:
    from dask.distributed import as_completed

    workers = max(1, len(client.scheduler_info().get("workers", {})))
    limit = IN_FLIGHT_PER_WORKER * workers
    digest = spec.digest()[:12]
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
            evaluate_batch,
            spec_future,
            designs.slice(a, c),
            key=f"sweep-{digest}-{b}",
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
            table = fut.result()
            accept(keys.pop(fut.key), table)
            live.pop(fut.key).release()
            nxt = submit()
            if nxt is not None:
                queue.add(nxt)
    finally:  # interrupted or failed: nothing of this sweep keeps running on the cluster
        queue.clear()
        if live:
            client.cancel(list(live.values()), force=True)
        spec_future.release()
