"""The embedded Dask cluster of ``origami-spring sweep`` (and the benchmark and tests).

``LocalCluster(processes=True, threads_per_worker=1)`` with one change to Dask's defaults: the
nanny's ``MALLOC_TRIM_THRESHOLD_=65536`` is not set in the worker processes. With it glibc returns
freed memory at once and serves every allocation above 128 KiB by a fresh ``mmap``, so the model
evaluator's 50 000-row columns were page-faulted anew in every task: the cluster ran a model sweep
2.4x slower (all outputs, 10^6 rows: 7.7 s against 3.2 s; benchmarks/bench_sweep.py). Workers of a
remote cluster (``--scheduler``) should be started with ``MALLOC_TRIM_THRESHOLD_`` unset or large
(``dask worker --no-nanny`` does not set it).

No dashboard; the scheduler's health and metrics routes take a free port (Dask puts them on 8787
otherwise, and warns when another cluster holds it, as when two sweeps run at once).
"""

from __future__ import annotations

from typing import Any

__all__ = ["local_cluster"]


def local_cluster(n_workers: int) -> Any:
    """A started ``dask.distributed.LocalCluster`` of ``n_workers`` one-thread worker processes."""
    import dask
    from dask.distributed import LocalCluster

    with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}):
        return LocalCluster(
            n_workers=n_workers,
            processes=True,
            threads_per_worker=1,
            dashboard_address=None,
            scheduler_kwargs={"dashboard_address": ":0"},  # the HTTP routes on a free port, not 8787
            silence_logs=40,
        )
