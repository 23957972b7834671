"""origami-spring: design, simulate and build interleaved origami springs (IOS/RIOS).

Public API. The pipeline is design -> kinematics -> folded geometry; everything else consumes it.

Every public name is importable from here, but its module loads on first use (PEP 562): ``import
origami_spring`` loads no numerical or plotting library, so ``origami-spring shape ...`` starts fast.
The table :data:`_LAZY` maps each name to the module that defines it.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from origami_spring._version import __version__

if TYPE_CHECKING:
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
        energy_mJ,
        extension_mm,
        fit_curve,
        force_N,
        force_per_crease_length,
        params_for,
        preset_params,
        stiffness_N_per_mm,
    )
    from origami_spring.mechanics.columns import curve_columns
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

#: Public name -> module that defines it (loaded on first attribute access).
_LAZY: dict[str, str] = {
    "ArcLengthOptions": "origami_spring.solver",
    "ConvergenceError": "origami_spring.errors",
    "Design": "origami_spring.geometry.design",
    "FlatPattern": "origami_spring.geometry.pattern",
    "FoldAngles": "origami_spring.geometry.folded",
    "FoldedSpring": "origami_spring.geometry.folded",
    "InvalidParameterError": "origami_spring.errors",
    "Kinematics": "origami_spring.geometry.kinematics",
    "Material": "origami_spring.geometry.design",
    "MechanicsParams": "origami_spring.mechanics",
    "PAPER": "origami_spring.geometry.design",
    "PAPER_TYPES": "origami_spring.geometry.design",
    "ParallelOrigamiSpring": "origami_spring.robots",
    "SolverOptions": "origami_spring.solver",
    "SpringModel": "origami_spring.solver",
    "Stiffness": "origami_spring.solver",
    "Topology": "origami_spring.geometry.topology",
    "arclength_stretch": "origami_spring.solver",
    "build_model": "origami_spring.solver",
    "cliff_crossing": "origami_spring.robots",
    "crawl": "origami_spring.robots",
    "curve_columns": "origami_spring.mechanics.columns",
    "eject": "origami_spring.robots",
    "ejection_ranking": "origami_spring.robots",
    "ejector_spring": "origami_spring.robots",
    "energy_mJ": "origami_spring.mechanics",
    "extension_mm": "origami_spring.mechanics",
    "fit_curve": "origami_spring.mechanics",
    "flat_pattern": "origami_spring.geometry.pattern",
    "fold": "origami_spring.geometry.folded",
    "fold_document": "origami_spring.export.fold",
    "folding_angle_derivatives": "origami_spring.geometry.folded",
    "folding_angles": "origami_spring.geometry.folded",
    "force_N": "origami_spring.mechanics",
    "force_per_crease_length": "origami_spring.mechanics",
    "geometric_lambda": "origami_spring.geometry.design",
    "interpenetrations": "origami_spring.solver",
    "kinematics": "origami_spring.geometry.kinematics",
    "paper_lambda": "origami_spring.geometry.design",
    "paper_pos": "origami_spring.robots",
    "params_for": "origami_spring.mechanics",
    "parse_type": "origami_spring.geometry.design",
    "preset_params": "origami_spring.mechanics",
    "radius_ratio": "origami_spring.geometry.kinematics",
    "render_png": "origami_spring.viz.render",
    "reproduce": "origami_spring.report",
    "shape_record": "origami_spring.geometry.records",
    "simulate_stretch": "origami_spring.solver",
    "stiffness_N_per_mm": "origami_spring.mechanics",
    "topology": "origami_spring.geometry.topology",
    "transformer_design": "origami_spring.robots",
    "transformer_motion": "origami_spring.robots",
    "type_name": "origami_spring.geometry.design",
    "write_animation": "origami_spring.viz.animate",
    "write_mesh": "origami_spring.export.mesh",
    "write_pattern": "origami_spring.export.patterns",
}

__all__: list[str] = [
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


def __getattr__(name: str) -> Any:
    """Load the module of a public name on first use and cache the name here (PEP 562)."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'origami_spring' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
