"""Summary and Pareto sets of sweep results (JSON-ready, never NaN)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_spring.sweep.spec import SweepSpec

__all__ = ["TRADEOFF", "pareto_mask", "summarize", "tradeoff_columns"]

#: Trade-off plotted and summarised: (column, "max"|"min") pairs, per evaluator.
TRADEOFF: dict[str, tuple[tuple[str, str], tuple[str, str]]] = {
    "model": (("twist_rad", "max"), ("force_N", "min")),
    "simulate": (("twist_from_free_rad", "max"), ("force_N", "min")),
}


def pareto_mask(values: NDArray[np.float64], senses: tuple[str, ...]) -> NDArray[np.bool_]:
    """Non-dominated rows of ``values`` (m, j) under ``senses`` ("min"/"max" per column).

    A row is dominated when another is at least as good in every column and better in one
    (of exact duplicates of a front point one is kept).
    Two columns: sort and sweep, O(m log m); more: a pass against the running front.
    """
    v = np.asarray(values, dtype=np.float64) * np.array([1.0 if s == "min" else -1.0 for s in senses])
    m = v.shape[0]
    keep = np.zeros(m, dtype=bool)
    if m == 0:
        return keep
    order = np.lexsort(tuple(v[:, j] for j in range(v.shape[1] - 1, -1, -1)))
    if v.shape[1] == 2:  # sorted by (col 0, col 1): kept when col 1 beats every earlier row's
        b = v[order, 1]
        earlier = np.minimum.accumulate(np.concatenate([[math.inf], b[:-1]]))
        keep[order] = b < earlier
        return keep
    front: list[int] = []
    for i in order:
        if not any(np.all(v[f] <= v[i]) and np.any(v[f] < v[i]) for f in front):
            front.append(int(i))
            keep[i] = True
    return keep


def tradeoff_columns(spec: SweepSpec) -> tuple[tuple[str, str], tuple[str, str]] | None:
    """The evaluator's trade-off if both its columns are among the outputs."""
    pair = TRADEOFF[spec.evaluator]
    return pair if all(c in spec.outputs for c, _ in pair) else None


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def summarize(spec: SweepSpec, df: Any) -> dict[str, Any]:
    """Counts of rows and outcomes, ranges of every output per type, and the trade-off's Pareto set."""
    out: dict[str, Any] = {
        "evaluator": spec.evaluator,
        "description": spec.description,
        "rows": len(df),
        "designs": int(df["design_id"].nunique()) if len(df) else 0,
        "outcomes": {str(k): int(v) for k, v in df["outcome"].value_counts().items() if v > 0} if len(df) else {},
    }
    ranges: dict[str, Any] = {}
    for tname, g in df.groupby("type", observed=True) if len(df) else []:
        ranges[str(tname)] = {
            c: {"min": _finite_or_none(float(g[c].min())), "max": _finite_or_none(float(g[c].max()))}
            for c in spec.outputs
            if g[c].notna().any()
        }
    out["ranges"] = ranges
    pair = tradeoff_columns(spec)
    if pair is not None and len(df):
        (c1, s1), (c2, s2) = pair
        ok = df[(df["outcome"].isin(["ok", "converged"])) & df[c1].notna() & df[c2].notna()]
        mask = pareto_mask(ok[[c1, c2]].to_numpy(dtype=np.float64), (s1, s2))
        front = ok[mask].sort_values(c1)
        cols = ["design_id", "state_id", "type", "r0_mm", "cells", "z", c1, c2]
        out["pareto"] = {
            "objectives": {c1: s1, c2: s2},
            "rows": [
                {k: (v.item() if hasattr(v, "item") else v) for k, v in r.items()}
                for r in front[cols].to_dict("records")
            ][:200],
            "size": int(mask.sum()),
        }
    return out
