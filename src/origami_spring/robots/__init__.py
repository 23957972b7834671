"""Robots built from origami springs (paper, "Performance in flexible robotics", Figs 4-6).

Modules: :mod:`.ejector` (Fig. 4, Eq. 9 and a consistent energy balance, ERRATA 13),
:mod:`.pos` (the parallel origami spring control group), :mod:`.crawler` (Fig. 5) and
:mod:`.transformer` (Fig. 6, ERRATA 12).
"""

from __future__ import annotations

from origami_spring.robots.crawler import (
    CliffCrossing,
    CrawlResult,
    body_length_mm,
    cliff_crossing,
    crawl,
    fit_recovery_ratio,
)
from origami_spring.robots.ejector import (
    DEFAULT_MU,
    DEFAULT_PROJECTILE_G,
    Ejection,
    EjectorSpring,
    eject,
    ejection_ranking,
    ejector_spring,
    spring_mass_g,
)
from origami_spring.robots.pos import ParallelOrigamiSpring, paper_pos
from origami_spring.robots.transformer import CONFIGURATIONS, TransformerMotion, transformer_design, transformer_motion

__all__ = [
    "CONFIGURATIONS",
    "DEFAULT_MU",
    "DEFAULT_PROJECTILE_G",
    "CliffCrossing",
    "CrawlResult",
    "Ejection",
    "EjectorSpring",
    "ParallelOrigamiSpring",
    "TransformerMotion",
    "body_length_mm",
    "cliff_crossing",
    "crawl",
    "eject",
    "ejection_ranking",
    "ejector_spring",
    "fit_recovery_ratio",
    "paper_pos",
    "spring_mass_g",
    "transformer_design",
    "transformer_motion",
]
