"""Matplotlib figures of the robots: Fig. 4a (ejection ranking), Fig. 5b (crawl), Fig. 6 (transformer).

Each function takes the library's result objects, draws them and saves atomically through
:func:`origami_spring.viz.plots.save_figure` (format from the suffix: .png, .pdf, .svg).
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np

from origami_spring.robots.crawler import CrawlResult
from origami_spring.robots.ejector import Ejection
from origami_spring.robots.transformer import TransformerMotion
from origami_spring.viz.backend import pyplot
from origami_spring.viz.plots import save_figure

__all__ = ["plot_crawl", "plot_ejection_ranking", "plot_transformer"]


def plot_ejection_ranking(ranking: dict[str, list[Ejection]], path: str | Path) -> Path:
    """Fig. 4a analogue: x_ej / z0 of each spring, one panel per variant (log scale), best first."""
    fig, axes = pyplot().subplots(1, 2, figsize=(10, 3.8))
    for ax, (variant, title) in zip(
        axes, (("eq9", "Eq. 9 as printed"), ("energy", "consistent energy balance (ERRATA 13)")), strict=True
    ):
        res = ranking[variant]
        ratios = [e.ratio_eq9 if variant == "eq9" else e.ratio_energy for e in res]
        names = [e.spring.name for e in res]
        colors = ["C3" if n == "POS" else ("C1" if n.startswith("R") else "C0") for n in names]
        ax.bar(names, ratios, color=colors)
        ax.axhline(3.0, color="k", ls="--", lw=1, label="paper: RIOS-4 best, x/z0 just over 3")
        ax.set_yscale("log")
        ax.set_ylabel("x_ej / z0")
        mu, m = res[0].mu, res[0].projectile_g
        ax.set_title(f"{title}\nμ = {mu:g}, m = {m:g} g, η = {res[0].efficiency:g}", fontsize=9)
        ax.tick_params(axis="x", rotation=45, labelsize=8)
        ax.grid(alpha=0.3, axis="y")
        ax.legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, path)


def plot_crawl(results: list[CrawlResult], path: str | Path) -> Path:
    """Fig. 5b analogue: u / z0 of centre (solid), head (dashed), tail (dotted) vs cycle number."""
    fig, ax = pyplot().subplots(figsize=(6, 4))
    for i, r in enumerate(results):
        t = r.phase_time
        z0 = r.z0_mm
        c = f"C{i}"
        lab = f"{r.design.name} ({r.description}, ρ = {r.recovery_ratio:g})"
        ax.plot(t, (r.phase_centre_mm - r.phase_centre_mm[0]) / z0, "-", color=c, label=f"{lab} centre")
        ax.plot(t, (r.phase_head_mm - r.phase_head_mm[0]) / z0, "--", color=c, lw=1, label="head")
        ax.plot(t, (r.phase_tail_mm - r.phase_tail_mm[0]) / z0, ":", color=c, lw=1.5, label="tail")
    ax.set(xlabel="crawling cycle", ylabel="u / z0")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, path)


def plot_transformer(motion: TransformerMotion, path: str | Path) -> Path:
    """Fig. 6 analogue: rotation of the middle vs extension (both descriptions), configurations shaded.

    The configuration bands are z~ ranges drawn at the paper's z = lambda l_f z~ (they belong to the
    solid curve; the geometric curve reaches the same z~ at a shorter length).
    """
    fig, axes = pyplot().subplots(1, 2, figsize=(10, 3.8))
    ax = axes[0]
    ax.plot(motion.extension_mm_paper, motion.theta_rad_paper, "-", label="paper (Eq. 4, z = λ l_f z~)")
    ax.plot(motion.extension_mm_geometric, motion.theta_rad_geometric, "--", label="geometric (lattice)")
    edges = [0.0, motion.box_until_z, motion.car_from_z, float(np.max(motion.z))]
    for i, (lo, hi) in enumerate(itertools.pairwise(edges)):
        if hi > lo:
            ax.axvspan(lo * motion.lambda_lf_mm, hi * motion.lambda_lf_mm, color=f"C{i + 2}", alpha=0.08)
            ax.text(
                0.5 * (lo + hi) * motion.lambda_lf_mm,
                0.02,
                ("box", "upright", "car")[i] + " (paper z)",
                transform=ax.get_xaxis_transform(),
                ha="center",
                fontsize=7,
            )
    ax.set(xlabel="extension z of one IOS-4 (mm)", ylabel="rotation of the middle θ (rad)")
    ax.set_title(f"λ l_f = {motion.lambda_lf_mm:.1f} mm, n = {motion.design.cells}", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax = axes[1]
    ax.plot(motion.z, motion.rolling_mm_paper, "-", label="paper")
    ax.plot(motion.z, motion.rolling_mm_geometric, "--", label="geometric")
    ax.set(xlabel="extension ratio z~", ylabel=f"rolling distance R θ (mm), R = {motion.wheel_radius_mm:g} mm")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, path)
