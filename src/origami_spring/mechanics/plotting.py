"""Plot of a fit: data, model curve and residuals (force in N against z~)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from origami_spring.geometry.design import Design
from origami_spring.mechanics.fit import FitResult
from origami_spring.mechanics.model import force_N
from origami_spring.viz.backend import pyplot
from origami_spring.viz.plots import save_figure

__all__ = ["plot_fit"]


def plot_fit(result: FitResult, design: Design, path: str | Path) -> Path:
    """Two panels, data with the fitted Eqs. (6)-(8) curve and the residuals, saved atomically."""
    z = np.linspace(float(result.z.min()), float(result.z.max()), 400)
    model = force_N(design, result.params, z, result.description)
    fig, (ax0, ax1) = pyplot().subplots(2, 1, figsize=(6.0, 6.0), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    ax0.plot(result.z, result.force_N, ".", ms=3, color="0.4", label=f"data ({result.points} points)")
    ax0.plot(z, model, "-", color="C0", label="fit, Eqs. (6)-(8)")
    ax0.axvline(result.params.z0, color="C3", lw=0.8, ls=":", label=f"z~0 = {result.params.z0:.4f}")
    ax0.set_ylabel("force F (N)")
    ax0.set_title(f"{design.name}: RMSE {result.rmse_N:.3g} N")
    ax0.grid(alpha=0.3)
    ax0.legend(fontsize=8)
    ax1.plot(result.z, result.residuals_N, ".", ms=3, color="C1")
    ax1.axhline(0.0, color="0.3", lw=0.8)
    ax1.set(xlabel="extension ratio z~", ylabel="residual (N)")
    ax1.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path)
