"""Options of the path followers: typed, built from plain values, validated at construction, picklable."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from origami_spring.errors import invalid
from origami_spring.solver.linear import LINEAR_SOLVERS, linear_solver
from origami_spring.solver.newton import Backtracking, DiagonalShift, Newton
from origami_spring.solver.supports import TWIST_MODES

__all__ = ["CONTACT_LAWS", "MAX_STEPS", "RELAX_MAX_ITERATIONS", "SNAP_ITERATION_FACTOR", "SolverOptions"]

#: Most nominal increments of a stretch (``SolverOptions.steps``): 100 000 increments of a 201-dof
#: spring take about a minute.
MAX_STEPS = 100_000
#: Most Newton iterations per increment.
MAX_ITERATIONS = 10_000
#: Newton iterations per step of the rest-length ramp that relaxes the start (at least).
RELAX_MAX_ITERATIONS: int = 30
#: Iteration budget multiplier of the last-resort attempt at the minimum increment (of the path and of the
#: relaxation ramp).
SNAP_ITERATION_FACTOR: int = 10
#: Contact pair laws (``SolverOptions.contact_law``).
CONTACT_LAWS: tuple[str, str, str] = ("auto", "penalty", "barrier")
#: Largest Coulomb friction coefficient accepted (paper on paper is about 0.2-0.6).
MAX_FRICTION_MU: float = 2.0


def _is_real(value: object) -> bool:
    """A finite int or float that is not a bool."""
    return not isinstance(value, bool) and isinstance(value, int | float) and math.isfinite(value)


def _check_int(name: str, value: object, lo: int, hi: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise invalid(name, value, f"an integer in [{lo}, {hi}]")


@dataclass(frozen=True)
class SolverOptions:
    """Options of the path-following solver.

    Attributes
    ----------
    steps : int, nominal number of increments of the stretch (>= 1).
    twist : "free" or "locked".
    max_iterations : int, Newton iterations per increment before it is cut.
    residual_tol_N : float, convergence: max |reduced residual| <= this, N.
    min_increment_ratio : float, smallest increment / nominal increment before giving up.
    linear_solver : "banded" (envelope L D L^T, RCM order once; default), "splu" (SuperLU,
        MMD_AT_PLUS_A) or "dense" (LAPACK LU; baseline).
    relax_steps : int, nominal increments of the rest-length ramp that relaxes the start.
    contact : bool, node-triangle (and edge-edge) penalty contact (default off).
    contact_distance_mm : float or None, its onset gap d0, mm (None: 0.5 t).
    contact_edges : bool, with ``contact``, also the edge-edge penalty (default True).
    contact_law : "auto" (default: the log barrier for the ``ends`` tie, whose thickness-offset start has
        every gap open, the cubic penalty otherwise), "penalty" or "barrier" (log barrier: the gaps
        never close, :mod:`.contact.laws`).
    check_contact : bool, count interpenetrating fan-triangle pairs at every increment (default:
        only at the relaxed start and the last point; the other rows are left empty).
    friction_mu : float, regularised Coulomb friction coefficient on the node-triangle contact pairs
        (:mod:`.friction`; 0 = frictionless, the default; needs contact on).
    line_search : Backtracking, the Newton line search.
    regularisation : DiagonalShift, the Newton regularisation at indefinite tangents.
    """

    steps: int = 50
    twist: str = "free"
    max_iterations: int = 30
    residual_tol_N: float = 1e-7
    min_increment_ratio: float = 1.0 / 256.0
    linear_solver: str = "banded"
    relax_steps: int = 4
    contact: bool = False
    contact_distance_mm: float | None = None
    contact_edges: bool = True
    contact_law: str = "auto"
    check_contact: bool = False
    friction_mu: float = 0.0
    line_search: Backtracking = field(default_factory=Backtracking)
    regularisation: DiagonalShift = field(default_factory=DiagonalShift)

    def __post_init__(self) -> None:
        _check_int("steps", self.steps, 1, MAX_STEPS)
        if self.twist not in TWIST_MODES:
            raise invalid("twist", self.twist, "one of " + ", ".join(TWIST_MODES))
        if self.linear_solver not in LINEAR_SOLVERS:
            raise invalid("linear_solver", self.linear_solver, "one of " + ", ".join(LINEAR_SOLVERS))
        if not (_is_real(self.residual_tol_N) and self.residual_tol_N > 0):
            raise invalid("residual_tol_N", self.residual_tol_N, "a positive number of N")
        if not (_is_real(self.min_increment_ratio) and 0 < self.min_increment_ratio <= 1):
            raise invalid("min_increment_ratio", self.min_increment_ratio, "a number in (0, 1]")
        if self.contact_distance_mm is not None and not (
            _is_real(self.contact_distance_mm) and self.contact_distance_mm > 0
        ):
            raise invalid(
                "contact_distance_mm",
                self.contact_distance_mm,
                "a positive length, mm (not given: 0.5 t, half the sheet thickness)",
            )
        if self.contact_law not in CONTACT_LAWS:
            raise invalid("contact_law", self.contact_law, "one of " + ", ".join(CONTACT_LAWS))
        mu = self.friction_mu
        if not (_is_real(mu) and 0 <= mu <= MAX_FRICTION_MU):
            raise invalid("friction_mu", mu, f"a friction coefficient in [0, {MAX_FRICTION_MU:g}]")
        _check_int("max_iterations", self.max_iterations, 1, MAX_ITERATIONS)
        _check_int("relax_steps", self.relax_steps, 1, MAX_STEPS)
        for name in ("contact", "contact_edges", "check_contact"):
            if not isinstance(getattr(self, name), bool):
                raise invalid(name, getattr(self, name), "True or False")
        if not isinstance(self.line_search, Backtracking):
            raise invalid("line_search", self.line_search, "a Backtracking line search")
        if not isinstance(self.regularisation, DiagonalShift):
            raise invalid("regularisation", self.regularisation, "a DiagonalShift")

    def newton(self, max_iterations: int | None = None) -> Newton:
        """The Newton solver these options describe (optionally another iteration budget)."""
        return Newton(
            linear_solver(self.linear_solver),
            self.max_iterations if max_iterations is None else max_iterations,
            self.residual_tol_N,
            self.line_search,
            self.regularisation,
        )
