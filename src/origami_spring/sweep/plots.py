"""Trade-off plot of a sweep: one objective against the other per type, the Pareto set marked."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from origami_spring.io import atomic_path
from origami_spring.sweep.spec import SweepSpec
from origami_spring.sweep.summary import pareto_mask, tradeoff_columns

__all__ = ["MAX_PLOTTED_POINTS", "plot_tradeoff"]

#: Points drawn per type (a seeded subsample beyond it; the Pareto set is always drawn whole).
MAX_PLOTTED_POINTS: int = 20_000


def plot_tradeoff(spec: SweepSpec, df: Any, path: str | Path) -> Path | None:
    """Scatter of the evaluator's trade-off (twist vs force) to a PNG; None when not among the outputs."""
    pair = tradeoff_columns(spec)
    if pair is None:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    (c1, s1), (c2, s2) = pair
    ok = df[df["outcome"].isin(["ok", "converged"]) & df[c1].notna() & df[c2].notna()]
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=110)
    rng = np.random.default_rng(0)
    for tname, g in ok.groupby("type", observed=True):
        if len(g) > MAX_PLOTTED_POINTS:
            g = g.iloc[np.sort(rng.choice(len(g), MAX_PLOTTED_POINTS, replace=False))]
        ax.scatter(np.degrees(g[c1]), g[c2], s=4, alpha=0.4, label=str(tname))
    if len(ok):
        front = ok[pareto_mask(ok[[c1, c2]].to_numpy(dtype=np.float64), (s1, s2))].sort_values(c1)
        ax.plot(np.degrees(front[c1]), front[c2], "k.-", lw=1, ms=5, label="Pareto set")
    ax.set_xlabel(f"{c1.replace('_rad', '')} (deg, {spec.description})")
    ax.set_ylabel("force (N)")
    ax.set_title(f"{spec.evaluator} sweep: {len(ok)} rows")
    ax.legend(fontsize=7, markerscale=2)
    fig.tight_layout()
    p = Path(path)
    with atomic_path(p) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
    return p
