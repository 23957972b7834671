"""origami-spring: design, simulate and build interleaved origami springs (IOS/RIOS).

Public API. The pipeline is design -> kinematics -> folded geometry; everything else consumes it.
"""

from __future__ import annotations

from origami_spring.errors import ConvergenceError, InvalidParameterError
from origami_spring.export.fold import fold_document
from origami_spring.export.mesh import write_mesh
from origami_spring.export.patterns import write_pattern
from origami_spring.geometry.design import (
    PAPER,
    PAPER_TYPES,
    Design,
    Material,
    geometric_lambda,
    paper_lambda,
    parse_type,
    type_name,
)
from origami_spring.geometry.folded import FoldAngles, FoldedSpring, fold, folding_angle_derivatives, folding_angles
from origami_spring.geometry.kinematics import Kinematics, kinematics, radius_ratio
from origami_spring.geometry.pattern import FlatPattern, flat_pattern
from origami_spring.geometry.records import shape_record
from origami_spring.geometry.topology import Topology, topology
from origami_spring.mechanics import (
    MechanicsParams,
    curve_columns,
    energy_mJ,
    extension_mm,
    fit_curve,
    force_N,
    force_per_crease_length,
    params_for,
    preset_params,
    stiffness_N_per_mm,
)
from origami_spring.report import reproduce
from origami_spring.robots import (
    ParallelOrigamiSpring,
    cliff_crossing,
    crawl,
    eject,
    ejection_ranking,
    ejector_spring,
    paper_pos,
    transformer_design,
    transformer_motion,
)
from origami_spring.solver import (
    ArcLengthOptions,
    SolverOptions,
    SpringModel,
    Stiffness,
    arclength_stretch,
    build_model,
    interpenetrations,
    simulate_stretch,
)
from origami_spring.viz.animate import write_animation
from origami_spring.viz.render import render_png

__version__ = "0.1.0"

__all__ = [
    "PAPER",
    "PAPER_TYPES",
    "ArcLengthOptions",
    "ConvergenceError",
    "Design",
    "FlatPattern",
    "FoldAngles",
    "FoldedSpring",
    "InvalidParameterError",
    "Kinematics",
    "Material",
    "MechanicsParams",
    "ParallelOrigamiSpring",
    "SolverOptions",
    "SpringModel",
    "Stiffness",
    "Topology",
    "__version__",
    "arclength_stretch",
    "build_model",
    "cliff_crossing",
    "crawl",
    "curve_columns",
    "eject",
    "ejection_ranking",
    "ejector_spring",
    "energy_mJ",
    "extension_mm",
    "fit_curve",
    "flat_pattern",
    "fold",
    "fold_document",
    "folding_angle_derivatives",
    "folding_angles",
    "force_N",
    "force_per_crease_length",
    "geometric_lambda",
    "interpenetrations",
    "kinematics",
    "paper_lambda",
    "paper_pos",
    "params_for",
    "parse_type",
    "preset_params",
    "radius_ratio",
    "render_png",
    "reproduce",
    "shape_record",
    "simulate_stretch",
    "stiffness_N_per_mm",
    "topology",
    "transformer_design",
    "transformer_motion",
    "type_name",
    "write_animation",
    "write_mesh",
    "write_pattern",
]
