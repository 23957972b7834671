"""Result records of a traced path: converged points, an enumerated outcome, arrays computed once."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import ConvergenceError
from origami_spring.solver.assembly import EnergyParts
from origami_spring.solver.model import SpringModel

__all__ = ["Increment", "Outcome", "PathConvergenceError", "PathPoint", "PathResult", "Timing"]

FloatArray = NDArray[np.float64]


class Outcome(StrEnum):
    """Why a path stopped; every value but ``completed`` keeps the converged part only."""

    COMPLETED = "completed"
    MIN_INCREMENT = "min_increment"  # an increment did not converge even at the minimum size
    MAX_INCREMENTS = "max_increments"  # arc-length: the target was not reached within the increment budget
    LINE_SEARCH_FAILED = "line_search_failed"  # at the minimum increment the line search found no decrease
    LINEAR_SOLVE_FAILED = "linear_solve_failed"  # at the minimum increment no descent direction was found
    RELAX_FAILED = "relax_failed"  # the start could not be relaxed to equilibrium
    JUMP_FAILED = "jump_failed"  # arc-length: a jump across a snap-back found no stable state
    CANCELLED = "cancelled"  # the cancel hook was set


@dataclass(frozen=True)
class PathPoint:
    """What ``on_point`` receives after each converged point (small, picklable).

    Attributes
    ----------
    index : int, row of the point (0 = relaxed free state).
    stretch_mm : float, end displacement from the free state, mm.
    force_N : float, axial end force (tension positive), N.
    twist_rad : float, rotation of the top facet from the free state, rad.
    energy_mJ : float, total stored energy, mJ.
    x : (N, 3) float, node coordinates, mm.
    """

    index: int
    stretch_mm: float
    force_N: float
    twist_rad: float
    energy_mJ: float
    x: FloatArray = field(repr=False)


@dataclass(frozen=True)
class Increment:
    """One converged point of the path (unconverged states are never recorded).

    Attributes
    ----------
    step : int, 0 for the relaxed free state.
    stretch_mm : float, end displacement of the top centre from the free state, mm.
    length_mm : float, axial distance between the end facets' centres, mm.
    twist_rad : float, rotation of the top facet about the axis from the free state, rad.
    force_N : float, axial force at the top centre (positive in tension), N.
    torque_Nmm : float, torque about the axis at the top facet (0 when twist is free), N mm.
    energy : EnergyParts, mJ.
    iterations : int, Newton iterations of this increment.
    residual_N : float, final max |reduced residual|, N.
    converged : bool, True (kept for the CSV column; only converged points are recorded).
    interpenetrations : int, intersecting fan-triangle pairs sharing no node, -1 where not checked
        (``SolverOptions.check_contact`` off: only the first and last rows are checked).
    max_strain : float, largest |bar strain| (L - L0) / L0.
    x : (N, 3) float, node coordinates, mm.
    hinge_pass_through : int, hinges whose panels have passed through each other.
    """

    step: int
    stretch_mm: float
    length_mm: float
    twist_rad: float
    force_N: float
    torque_Nmm: float
    energy: EnergyParts
    iterations: int
    residual_N: float
    converged: bool
    interpenetrations: int
    max_strain: float
    x: FloatArray = field(repr=False)
    hinge_pass_through: int = 0


@dataclass(frozen=True)
class Timing:
    """Wall time split, s."""

    assembly_s: float = 0.0
    solve_s: float = 0.0
    total_s: float = 0.0


@dataclass(frozen=True)
class PathResult:
    """A traced equilibrium path (the converged part when ``outcome`` is not completed).

    Attributes
    ----------
    options : the options of the run (SolverOptions or ArcLengthOptions' equivalent).
    increments : tuple of Increment (step 0 = relaxed free state).
    relaxed_x : (N, 3) float, the relaxed free state, mm.
    relax_iterations : int, Newton iterations spent relaxing the start.
    cuts : int, increments cut after a failed attempt.
    newton_iterations : int, all Newton iterations of the path (including failed attempts).
    message : str, what stopped the path (empty when completed).
    """

    model: SpringModel
    options: object
    increments: tuple[Increment, ...]
    relaxed_x: FloatArray
    relax_iterations: int
    cuts: int
    newton_iterations: int
    timing: Timing
    outcome: Outcome = Outcome.COMPLETED
    message: str = ""

    @property
    def complete(self) -> bool:
        """Whether the requested path was traced to its end."""
        return self.outcome == Outcome.COMPLETED

    @property
    def ms_per_iteration(self) -> float:
        """Wall time per Newton iteration (relaxation included), ms."""
        its = self.newton_iterations + self.relax_iterations
        return 1e3 * self.timing.total_s / its if its else 0.0

    @cached_property
    def columns(self) -> dict[str, FloatArray]:
        """The per-point arrays (:data:`.results.CSV_COLUMNS`), computed once."""
        from origami_spring.solver.results import compute_columns

        return compute_columns(self)


class PathConvergenceError(ConvergenceError):
    """The path could not be continued; ``partial`` holds the converged increments (for callers of the
    raising wrappers :func:`~origami_spring.solver.trace.stretch` and ``arclength_stretch``)."""

    def __init__(self, message: str, partial: PathResult | None) -> None:
        super().__init__(message)
        self.partial = partial
