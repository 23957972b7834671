"""Open structural solver: bar-and-hinge simulation of whole springs.

Architecture (docs/solver.md): energy terms behind one protocol (:mod:`.terms`, contact pairs in
:mod:`.contact`), compiled kernels (:mod:`.kernels`), one assembler into the reduced CSR pattern
(:mod:`.assembly`, supports in :mod:`.supports`), linear solvers that also give the inertia
(:mod:`.linear`), a Newton object with swappable parts (:mod:`.newton`), path following by
displacement control under one ``trace`` (:mod:`.trace`) and by MGDCM arc-length
(:mod:`.arclength`), results with an enumerated outcome (:mod:`.result`) and their tables
(:mod:`.results`).
"""

from __future__ import annotations

from origami_spring.solver.arclength import (
    ArcLengthOptions,
    ArcLengthResult,
    arclength,
    arclength_stretch,
    limit_points,
)
from origami_spring.solver.assembly import Assembler, EnergyParts
from origami_spring.solver.contact import ContactLaw, Interpenetration, interpenetrations, triangles_intersect
from origami_spring.solver.elements import BarSet, ElementValues, HingeSet, bar_energy, dihedral_angles, hinge_energy
from origami_spring.solver.model import TIE_MODELS, SpringModel, Stiffness, build_model, free_state_z
from origami_spring.solver.newton import Backtracking, DiagonalShift, Newton, NewtonResult
from origami_spring.solver.options import SolverOptions
from origami_spring.solver.result import Increment, Outcome, PathConvergenceError, PathPoint, PathResult
from origami_spring.solver.results import (
    CSV_COLUMNS,
    path_table,
    snap_throughs,
    summary,
    write_deformed_mesh,
    write_path_csv,
)
from origami_spring.solver.supports import Supports, supports
from origami_spring.solver.terms import BarTerm, EnergyTerm, HingeTerm
from origami_spring.solver.trace import negative_pivots, relax, simulate, stretch, stretch_to

#: Previous release's name: ``simulate_stretch(model, stretch_mm, options, progress=...)`` (raises on an
#: incomplete path; :func:`simulate` returns it with its outcome instead).
simulate_stretch = stretch

__all__ = [
    "CSV_COLUMNS",
    "TIE_MODELS",
    "ArcLengthOptions",
    "ArcLengthResult",
    "Assembler",
    "Backtracking",
    "BarSet",
    "BarTerm",
    "ContactLaw",
    "DiagonalShift",
    "ElementValues",
    "EnergyParts",
    "EnergyTerm",
    "HingeSet",
    "HingeTerm",
    "Increment",
    "Interpenetration",
    "Newton",
    "NewtonResult",
    "Outcome",
    "PathConvergenceError",
    "PathPoint",
    "PathResult",
    "SolverOptions",
    "SpringModel",
    "Stiffness",
    "Supports",
    "arclength",
    "arclength_stretch",
    "bar_energy",
    "build_model",
    "dihedral_angles",
    "free_state_z",
    "hinge_energy",
    "interpenetrations",
    "limit_points",
    "negative_pivots",
    "path_table",
    "relax",
    "simulate",
    "simulate_stretch",
    "snap_throughs",
    "stretch",
    "stretch_to",
    "summary",
    "supports",
    "triangles_intersect",
    "write_deformed_mesh",
    "write_path_csv",
]
