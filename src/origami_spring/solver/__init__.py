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

from typing import TYPE_CHECKING

from origami_spring._lazy import lazy_exports

if TYPE_CHECKING:  # the names for type checkers, as explicit re-exports (PEP 484)
    from origami_spring.solver.arclength import ArcLengthOptions as ArcLengthOptions
    from origami_spring.solver.arclength import ArcLengthResult as ArcLengthResult
    from origami_spring.solver.arclength import arclength as arclength
    from origami_spring.solver.arclength import arclength_stretch as arclength_stretch
    from origami_spring.solver.arclength import limit_points as limit_points
    from origami_spring.solver.assembly import Assembler as Assembler
    from origami_spring.solver.assembly import EnergyParts as EnergyParts
    from origami_spring.solver.contact.intersect import Interpenetration as Interpenetration
    from origami_spring.solver.contact.intersect import interpenetrations as interpenetrations
    from origami_spring.solver.contact.intersect import triangles_intersect as triangles_intersect
    from origami_spring.solver.contact.laws import ContactLaw as ContactLaw
    from origami_spring.solver.elements import BarSet as BarSet
    from origami_spring.solver.elements import ElementValues as ElementValues
    from origami_spring.solver.elements import HingeSet as HingeSet
    from origami_spring.solver.elements import bar_energy as bar_energy
    from origami_spring.solver.elements import dihedral_angles as dihedral_angles
    from origami_spring.solver.elements import hinge_energy as hinge_energy
    from origami_spring.solver.model import TIE_MODELS as TIE_MODELS
    from origami_spring.solver.model import SpringModel as SpringModel
    from origami_spring.solver.model import Stiffness as Stiffness
    from origami_spring.solver.model import build_model as build_model
    from origami_spring.solver.model import free_state_z as free_state_z
    from origami_spring.solver.newton import Backtracking as Backtracking
    from origami_spring.solver.newton import DiagonalShift as DiagonalShift
    from origami_spring.solver.newton import Newton as Newton
    from origami_spring.solver.newton import NewtonResult as NewtonResult
    from origami_spring.solver.options import SolverOptions as SolverOptions
    from origami_spring.solver.result import Increment as Increment
    from origami_spring.solver.result import Outcome as Outcome
    from origami_spring.solver.result import PathConvergenceError as PathConvergenceError
    from origami_spring.solver.result import PathPoint as PathPoint
    from origami_spring.solver.result import PathResult as PathResult
    from origami_spring.solver.results import CSV_COLUMNS as CSV_COLUMNS
    from origami_spring.solver.results import path_table as path_table
    from origami_spring.solver.results import snap_throughs as snap_throughs
    from origami_spring.solver.results import summary as summary
    from origami_spring.solver.results import write_deformed_mesh as write_deformed_mesh
    from origami_spring.solver.results import write_path_csv as write_path_csv
    from origami_spring.solver.supports import Supports as Supports
    from origami_spring.solver.supports import supports as supports
    from origami_spring.solver.terms import BarTerm as BarTerm
    from origami_spring.solver.terms import EnergyTerm as EnergyTerm
    from origami_spring.solver.terms import HingeTerm as HingeTerm
    from origami_spring.solver.trace import negative_pivots as negative_pivots
    from origami_spring.solver.trace import relax as relax
    from origami_spring.solver.trace import simulate as simulate
    from origami_spring.solver.trace import stretch as stretch
    from origami_spring.solver.trace import stretch_to as stretch_to

    simulate_stretch = stretch

#: Module -> the public names it defines, loaded on first attribute access (PEP 562, :mod:`origami_spring._lazy`):
#: importing a submodule (the model, a stored study) loads no compiled kernel. ``simulate_stretch`` is the previous
#: release's name of :func:`.trace.stretch` (raises on an incomplete path; :func:`simulate` returns it with its
#: outcome instead).
_MODULES: dict[str, str] = {
    "origami_spring.solver.arclength": "ArcLengthOptions ArcLengthResult arclength arclength_stretch limit_points",
    "origami_spring.solver.assembly": "Assembler EnergyParts",
    "origami_spring.solver.contact.intersect": "Interpenetration interpenetrations triangles_intersect",
    "origami_spring.solver.contact.laws": "ContactLaw",
    "origami_spring.solver.elements": "BarSet ElementValues HingeSet bar_energy dihedral_angles hinge_energy",
    "origami_spring.solver.model": "TIE_MODELS SpringModel Stiffness build_model free_state_z",
    "origami_spring.solver.newton": "Backtracking DiagonalShift Newton NewtonResult",
    "origami_spring.solver.options": "SolverOptions",
    "origami_spring.solver.result": "Increment Outcome PathConvergenceError PathPoint PathResult",
    "origami_spring.solver.results": "CSV_COLUMNS path_table snap_throughs summary write_deformed_mesh write_path_csv",
    "origami_spring.solver.supports": "Supports supports",
    "origami_spring.solver.terms": "BarTerm EnergyTerm HingeTerm",
    "origami_spring.solver.trace": "negative_pivots relax simulate stretch stretch_to simulate_stretch=stretch",
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), _MODULES)
