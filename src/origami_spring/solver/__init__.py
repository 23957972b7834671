"""Open structural solver: bar-and-hinge simulation of whole springs (issue 5).

``elements`` holds the element laws, ``model`` builds nodes/bars/hinges from a design, ``newton``
traces the equilibrium path under displacement control, ``arclength`` by MGDCM arc-length control
(through limit points and snap-backs), ``contact`` checks facet interpenetration and adds penalty
contact, ``results`` turns it into tables.
"""

from __future__ import annotations

from origami_spring.solver.arclength import ArcLengthOptions, ArcLengthResult, arclength_stretch, limit_points
from origami_spring.solver.contact import ContactLaw, Interpenetration, interpenetrations, triangles_intersect
from origami_spring.solver.elements import BarSet, ElementValues, HingeSet, bar_energy, dihedral_angles, hinge_energy
from origami_spring.solver.model import TIE_MODELS, SpringModel, Stiffness, build_model, free_state_z
from origami_spring.solver.newton import Increment, PathConvergenceError, PathResult, SolverOptions, relax, stretch
from origami_spring.solver.results import (
    CSV_COLUMNS,
    path_table,
    snap_throughs,
    summary,
    write_deformed_mesh,
    write_path_csv,
)

simulate_stretch = stretch  # public alias: ``origami_spring.simulate_stretch(model, stretch_mm, options)``

__all__ = [
    "CSV_COLUMNS",
    "TIE_MODELS",
    "ArcLengthOptions",
    "ArcLengthResult",
    "BarSet",
    "ContactLaw",
    "ElementValues",
    "HingeSet",
    "Increment",
    "Interpenetration",
    "PathConvergenceError",
    "PathResult",
    "SolverOptions",
    "SpringModel",
    "Stiffness",
    "arclength_stretch",
    "bar_energy",
    "build_model",
    "dihedral_angles",
    "free_state_z",
    "hinge_energy",
    "interpenetrations",
    "limit_points",
    "path_table",
    "relax",
    "simulate_stretch",
    "snap_throughs",
    "stretch",
    "summary",
    "triangles_intersect",
    "write_deformed_mesh",
    "write_path_csv",
]
