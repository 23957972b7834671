"""Design sweeps and inverse design (``origami-spring sweep`` / ``design``), scaling out on Dask.

:func:`load_spec` / :func:`parse_spec` read a TOML spec, :func:`run_sweep` evaluates it (serially,
or on a ``dask.distributed.Client``) into a pandas DataFrame and optionally a resumable Parquet
folder, :func:`inverse_design` searches the designs that meet a twist at a length. Dask, pandas
and pyarrow load only when a sweep runs. See docs/sweep.md.
"""

from __future__ import annotations

from origami_spring.sweep.inverse import DesignRequest, InverseResult, inverse_design, verify
from origami_spring.sweep.run import run_sweep
from origami_spring.sweep.spec import SweepSpec, load_spec, parse_spec
from origami_spring.sweep.summary import pareto_mask, summarize

__all__ = [
    "DesignRequest",
    "InverseResult",
    "SweepSpec",
    "inverse_design",
    "load_spec",
    "pareto_mask",
    "parse_spec",
    "run_sweep",
    "summarize",
    "verify",
]
