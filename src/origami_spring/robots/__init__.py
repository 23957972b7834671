"""Robots built from origami springs (paper, "Performance in flexible robotics", Figs 4-6).

Modules: :mod:`.ejector` (Fig. 4, Eq. 9 and a consistent energy balance, ERRATA 13),
:mod:`.pos` (the parallel origami spring control group), :mod:`.crawler` (Fig. 5) and
:mod:`.transformer` (Fig. 6, ERRATA 12).
"""

from origami_spring.robots.crawler import CliffCrossing as CliffCrossing
from origami_spring.robots.crawler import CrawlResult as CrawlResult
from origami_spring.robots.crawler import body_length_mm as body_length_mm
from origami_spring.robots.crawler import cliff_crossing as cliff_crossing
from origami_spring.robots.crawler import crawl as crawl
from origami_spring.robots.crawler import fit_recovery_ratio as fit_recovery_ratio
from origami_spring.robots.ejector import DEFAULT_MU as DEFAULT_MU
from origami_spring.robots.ejector import DEFAULT_PROJECTILE_G as DEFAULT_PROJECTILE_G
from origami_spring.robots.ejector import Ejection as Ejection
from origami_spring.robots.ejector import EjectorSpring as EjectorSpring
from origami_spring.robots.ejector import eject as eject
from origami_spring.robots.ejector import ejection_ranking as ejection_ranking
from origami_spring.robots.ejector import ejector_spring as ejector_spring
from origami_spring.robots.ejector import spring_mass_g as spring_mass_g
from origami_spring.robots.pos import ParallelOrigamiSpring as ParallelOrigamiSpring
from origami_spring.robots.pos import paper_pos as paper_pos
from origami_spring.robots.transformer import CONFIGURATIONS as CONFIGURATIONS
from origami_spring.robots.transformer import TransformerMotion as TransformerMotion
from origami_spring.robots.transformer import transformer_design as transformer_design
from origami_spring.robots.transformer import transformer_motion as transformer_motion
