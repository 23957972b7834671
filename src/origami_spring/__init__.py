"""origami-spring: design, simulate and build interleaved origami springs (IOS/RIOS).

Public API. The pipeline is design -> kinematics -> folded geometry; everything else consumes it.

Every public name is importable from here, but its module loads on first use (PEP 562): ``import
origami_spring`` loads no numerical or plotting library, so ``origami-spring shape ...`` starts fast.
The table :data:`_MODULES` lists the names each module defines (:mod:`origami_spring._lazy`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from origami_spring._lazy import lazy_exports
from origami_spring._version import __version__

if TYPE_CHECKING:  # the names for type checkers, as explicit re-exports (PEP 484)
    from origami_spring.errors import ConvergenceError as ConvergenceError
    from origami_spring.errors import InvalidParameterError as InvalidParameterError
    from origami_spring.export.fold import fold_document as fold_document
    from origami_spring.export.mesh import write_mesh as write_mesh
    from origami_spring.export.patterns import write_pattern as write_pattern
    from origami_spring.geometry.design import PAPER as PAPER
    from origami_spring.geometry.design import PAPER_TYPES as PAPER_TYPES
    from origami_spring.geometry.design import Design as Design
    from origami_spring.geometry.design import Material as Material
    from origami_spring.geometry.design import geometric_lambda as geometric_lambda
    from origami_spring.geometry.design import paper_lambda as paper_lambda
    from origami_spring.geometry.design import parse_type as parse_type
    from origami_spring.geometry.design import type_name as type_name
    from origami_spring.geometry.folded import FoldAngles as FoldAngles
    from origami_spring.geometry.folded import FoldedSpring as FoldedSpring
    from origami_spring.geometry.folded import fold as fold
    from origami_spring.geometry.folded import folding_angle_derivatives as folding_angle_derivatives
    from origami_spring.geometry.folded import folding_angles as folding_angles
    from origami_spring.geometry.kinematics import Kinematics as Kinematics
    from origami_spring.geometry.kinematics import kinematics as kinematics
    from origami_spring.geometry.kinematics import radius_ratio as radius_ratio
    from origami_spring.geometry.pattern import FlatPattern as FlatPattern
    from origami_spring.geometry.pattern import flat_pattern as flat_pattern
    from origami_spring.geometry.records import shape_record as shape_record
    from origami_spring.geometry.topology import Topology as Topology
    from origami_spring.geometry.topology import topology as topology
    from origami_spring.mechanics import MechanicsParams as MechanicsParams
    from origami_spring.mechanics import energy_mJ as energy_mJ
    from origami_spring.mechanics import extension_mm as extension_mm
    from origami_spring.mechanics import fit_curve as fit_curve
    from origami_spring.mechanics import force_N as force_N
    from origami_spring.mechanics import force_per_crease_length as force_per_crease_length
    from origami_spring.mechanics import params_for as params_for
    from origami_spring.mechanics import preset_params as preset_params
    from origami_spring.mechanics import stiffness_N_per_mm as stiffness_N_per_mm
    from origami_spring.mechanics.columns import curve_columns as curve_columns
    from origami_spring.report import reproduce as reproduce
    from origami_spring.robots import ParallelOrigamiSpring as ParallelOrigamiSpring
    from origami_spring.robots import cliff_crossing as cliff_crossing
    from origami_spring.robots import crawl as crawl
    from origami_spring.robots import eject as eject
    from origami_spring.robots import ejection_ranking as ejection_ranking
    from origami_spring.robots import ejector_spring as ejector_spring
    from origami_spring.robots import paper_pos as paper_pos
    from origami_spring.robots import transformer_design as transformer_design
    from origami_spring.robots import transformer_motion as transformer_motion
    from origami_spring.solver import ArcLengthOptions as ArcLengthOptions
    from origami_spring.solver import SolverOptions as SolverOptions
    from origami_spring.solver import SpringModel as SpringModel
    from origami_spring.solver import Stiffness as Stiffness
    from origami_spring.solver import arclength_stretch as arclength_stretch
    from origami_spring.solver import build_model as build_model
    from origami_spring.solver import interpenetrations as interpenetrations
    from origami_spring.solver import simulate_stretch as simulate_stretch
    from origami_spring.viz.animate import write_animation as write_animation
    from origami_spring.viz.render import render_png as render_png

#: Module -> the public names it defines, loaded on first attribute access (PEP 562).
_MODULES: dict[str, str] = {
    "origami_spring.errors": "ConvergenceError InvalidParameterError",
    "origami_spring.export.fold": "fold_document",
    "origami_spring.export.mesh": "write_mesh",
    "origami_spring.export.patterns": "write_pattern",
    "origami_spring.geometry.design": (
        "PAPER PAPER_TYPES Design Material geometric_lambda paper_lambda parse_type type_name"
    ),
    "origami_spring.geometry.folded": "FoldAngles FoldedSpring fold folding_angle_derivatives folding_angles",
    "origami_spring.geometry.kinematics": "Kinematics kinematics radius_ratio",
    "origami_spring.geometry.pattern": "FlatPattern flat_pattern",
    "origami_spring.geometry.records": "shape_record",
    "origami_spring.geometry.topology": "Topology topology",
    "origami_spring.mechanics": (
        "MechanicsParams energy_mJ extension_mm fit_curve force_N force_per_crease_length params_for "
        "preset_params stiffness_N_per_mm"
    ),
    "origami_spring.mechanics.columns": "curve_columns",
    "origami_spring.report": "reproduce",
    "origami_spring.robots": (
        "ParallelOrigamiSpring cliff_crossing crawl eject ejection_ranking ejector_spring paper_pos "
        "transformer_design transformer_motion"
    ),
    "origami_spring.solver": (
        "ArcLengthOptions SolverOptions SpringModel Stiffness arclength_stretch build_model "
        "interpenetrations simulate_stretch"
    ),
    "origami_spring.viz.animate": "write_animation",
    "origami_spring.viz.render": "render_png",
}
_names, __getattr__, __dir__ = lazy_exports(__name__, globals(), _MODULES)
__all__: list[str] = ["__version__", *_names]
