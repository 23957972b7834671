"""Newton's method on the reduced system, with swappable parts and a result that says why it stopped.

``Newton(linear_solver, line_search, regularisation, max_iterations, residual_tol_N)`` solves
``T^T dU/dx (x) = 0`` from a start ``x`` (which already carries any prescribed value): each
iteration assembles (:class:`~origami_spring.solver.assembly.Assembler`), factors the reduced
tangent (:mod:`.linear`, symbolic analysis once per pattern: :class:`Stage`), and

* :class:`DiagonalShift` regularisation: where the Newton step is not a descent direction of the
  energy (an indefinite tangent at an unstable state, e.g. at a snap), the factorisation breaks
  down, or the line search finds no decrease along it, the tangent is shifted by ``shift I``
  (from ``initial_ratio`` times its largest diagonal, times ``growth`` each try, at most
  ``max_shifts`` tries), so the iteration settles on a stable equilibrium, as a
  displacement-controlled test machine would;
* :class:`Backtracking` line search (Armijo on the energy): a step is halved at most
  ``max_halvings`` times; when no step along the Newton direction nor along any direction of the
  regularisation ladder is accepted, the solve stops with ``line_search_failed`` (never accepted
  silently). A term with a ``step_cap`` (the contact barrier) shortens the first trial step so no
  gap closes in one step (:meth:`.Assembler.step_cap`).

The result (:class:`NewtonResult`) carries ``status``, one of :data:`NEWTON_STATUSES`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.solver.assembly import Assembler, Evaluation, System
from origami_spring.solver.linear import Factor, LinearSolver, checked_solve

__all__ = [
    "CONVERGED",
    "NEWTON_STATUSES",
    "Backtracking",
    "DiagonalShift",
    "Newton",
    "NewtonResult",
    "Stage",
]

FloatArray = NDArray[np.float64]

CONVERGED = "converged"
#: When the last residual is below this times the tolerance, an iteration first evaluates the residual
#: alone (order 1, no tangent) and stops there when it is converged. Chosen from counts: on the fine path
#: (IOS-4, 520 increments) 1e4 left 208 of 525 converged checks to a whole assembly (a tangent thrown away)
#: against 24 at 1e5, which evaluates the residual alone in vain 57 times instead of 39 (a residual costs
#: about a fifth of an assembly); the full stretches of IOS-4 and IOS-8 lose about 1 % of their assemblies.
QUICK_CHECK_RATIO: float = 1e5
#: Why a Newton solve stopped.
NEWTON_STATUSES: tuple[str, ...] = (
    CONVERGED,
    "max_iterations",
    "line_search_failed",
    "linear_solve_failed",
    "not_finite",
    "cancelled",
)


class Cancel(Protocol):
    """Anything with ``is_set() -> bool`` (e.g. :class:`threading.Event`): checked between iterations."""

    def is_set(self) -> bool: ...


@dataclass(frozen=True)
class Backtracking:
    """Armijo backtracking on the energy: accept ``U(x + a dx) <= U(x) + c1 a (r.dq) + roundoff |U(x)|``.

    Attributes
    ----------
    c1 : float in (0, 1), sufficient-decrease constant.
    max_halvings : int >= 0, step halvings before the search fails.
    roundoff : float >= 0, relative energy tolerance (round-off of the energy near convergence).
    """

    c1: float = 1e-4
    max_halvings: int = 12
    roundoff: float = 1e-12

    def __post_init__(self) -> None:
        if not (0.0 < self.c1 < 1.0):
            raise invalid("line_search.c1", self.c1, "a number in (0, 1)")
        if isinstance(self.max_halvings, bool) or not isinstance(self.max_halvings, int) or self.max_halvings < 0:
            raise invalid("line_search.max_halvings", self.max_halvings, "an integer >= 0")
        if not (math.isfinite(self.roundoff) and self.roundoff >= 0.0):
            raise invalid("line_search.roundoff", self.roundoff, "a finite number >= 0")

    def search(
        self,
        energy: Callable[[FloatArray], float],
        x: FloatArray,
        dx: FloatArray,
        e0: float,
        slope: float,
        alpha_max: float = 1.0,
    ) -> FloatArray | None:
        """The accepted point, or None when no step length satisfies Armijo; the first trial step length is
        ``alpha_max`` (a barrier's cap from its gaps, :meth:`.Assembler.step_cap`)."""
        alpha = alpha_max
        for _ in range(self.max_halvings + 1):
            trial = x + alpha * dx
            e = energy(trial)
            if math.isfinite(e) and e <= e0 + self.c1 * alpha * slope + self.roundoff * abs(e0):
                return trial
            alpha *= 0.5
        return None


@dataclass(frozen=True)
class DiagonalShift:
    """Regularisation of a non-descent Newton step: solve with ``K + shift I`` (module docstring).

    Attributes
    ----------
    initial_ratio : float > 0, first shift / max |diag K|.
    growth : float > 1, factor between tries.
    max_shifts : int >= 0, tries before the linear solve is reported failed.
    """

    initial_ratio: float = 1e-6
    growth: float = 10.0
    max_shifts: int = 18

    def __post_init__(self) -> None:
        if not (math.isfinite(self.initial_ratio) and self.initial_ratio > 0.0):
            raise invalid("regularisation.initial_ratio", self.initial_ratio, "a positive number")
        if not (math.isfinite(self.growth) and self.growth > 1.0):
            raise invalid("regularisation.growth", self.growth, "a number > 1")
        if isinstance(self.max_shifts, bool) or not isinstance(self.max_shifts, int) or self.max_shifts < 0:
            raise invalid("regularisation.max_shifts", self.max_shifts, "an integer >= 0")


class _Probe:
    """The line search's energy ``U(y)`` (mJ): its first call assembles the whole point (the system at
    ``order`` 2, the :class:`Evaluation` at 1), which the next iteration takes instead of assembling
    ``y`` again when ``y`` is the point accepted; later trials (halved steps) evaluate the energy alone.
    The energies are the same sums in the same order (:attr:`.Evaluation.energy_mJ`)."""

    def __init__(self, assembler: Assembler, order: int) -> None:
        self.assembler = assembler
        self.order = order
        self.point: System | Evaluation | None = None

    def energy(self, y: FloatArray) -> float:
        if self.point is not None:
            return self.assembler.energy(y)
        if self.order >= 2:
            self.point = self.assembler.system(y)
            return self.point.energy_mJ
        self.point = self.assembler.evaluate(y)
        return self.point.energy_mJ

    def system_at(self, x: FloatArray) -> System:
        p = self.point
        if isinstance(p, System) and p.evaluation.x is x:
            return p
        return self.assembler.system(x)

    def evaluation_at(self, x: FloatArray) -> Evaluation:
        p = self.point
        if isinstance(p, System) and p.evaluation.x is x:
            return p.evaluation
        if isinstance(p, Evaluation) and p.x is x:
            return p
        return self.assembler.evaluate(x)


@dataclass(frozen=True)
class Stage:
    """An assembler with its linear solver's symbolic analysis (built once per CSR pattern)."""

    assembler: Assembler
    linear_solver: LinearSolver
    analysis: object

    @classmethod
    def of(cls, assembler: Assembler, linear_solver: LinearSolver) -> Stage:
        return cls(assembler, linear_solver, linear_solver.analyse(assembler.pattern))

    def with_assembler(self, assembler: Assembler) -> Stage:
        """Same solver; the analysis is kept when the pattern is the same object."""
        if assembler.pattern is self.assembler.pattern:
            return Stage(assembler, self.linear_solver, self.analysis)
        return Stage.of(assembler, self.linear_solver)

    def factor(self, data: FloatArray) -> Factor | None:
        """The factorisation of the matrix with CSR values ``data`` (nnz,) on the assembler's pattern."""
        return self.linear_solver.factor(self._on_pattern(data), self.analysis)

    def solve(self, data: FloatArray, rhs: FloatArray) -> FloatArray | None:
        """k x = rhs for k with CSR values ``data`` (nnz,) on the assembler's pattern, checked
        (:func:`.linear.checked_solve`)."""
        return checked_solve(self.linear_solver, self.analysis, self.assembler.pattern, self._on_pattern(data), rhs)

    def _on_pattern(self, data: FloatArray) -> FloatArray:
        entries = self.assembler.pattern.indices.size
        if data.shape != (entries,):
            raise ValueError(f"{data.shape[0]} tangent values for a pattern of {entries} entries")
        return data


@dataclass(frozen=True)
class NewtonResult:
    """Outcome of one Newton solve.

    Attributes
    ----------
    x : (N, 3) float, the last iterate (the solution when ``status == "converged"``), mm.
    iterations : int, Newton iterations (assemblies with a step).
    residual_N : float, final max |reduced residual|, N.
    status : one of :data:`NEWTON_STATUSES`.
    residuals : tuple of float, max |r| at each iteration (for convergence-rate checks), N.
    assembly_s, solve_s : float, wall time in assembly (with line-search energies) and linear solves, s.
    evaluation : the :class:`~.assembly.Evaluation` at ``x`` of the convergence check (None unless converged).
    """

    x: FloatArray
    iterations: int
    residual_N: float
    status: str
    residuals: tuple[float, ...]
    assembly_s: float = 0.0
    solve_s: float = 0.0
    evaluation: Evaluation | None = None

    @property
    def converged(self) -> bool:
        return self.status == CONVERGED


@dataclass(frozen=True)
class Newton:
    """Newton's method with swappable parts (module docstring)."""

    linear_solver: LinearSolver
    max_iterations: int = 30
    residual_tol_N: float = 1e-7
    line_search: Backtracking = Backtracking()
    regularisation: DiagonalShift = DiagonalShift()

    def directions(self, stage: Stage, k_data: FloatArray, r: FloatArray) -> Iterator[FloatArray]:
        """Descent directions dq (n,) of the energy for the tangent K (CSR values ``k_data`` on the stage's
        pattern), in the order they are tried: the Newton step -K^-1 r, then the steps of the regularisation
        ladder ``(K + shift I) dq = -r`` (growing shifts turn the step towards steepest descent, shorter and
        shorter); directions that are not descent are skipped."""
        dq = stage.solve(k_data, -r)
        if dq is not None and float(r @ dq) < 0.0:
            yield dq
        reg = self.regularisation
        pattern = stage.assembler.pattern
        diag = k_data[pattern.diagonal]
        shift = reg.initial_ratio * float(np.abs(diag).max()) if diag.size else 0.0
        if not (shift > 0.0 and math.isfinite(shift)):
            return
        for _ in range(reg.max_shifts):
            dq = stage.solve(pattern.shifted(k_data, shift), -r)
            if dq is not None and float(r @ dq) < 0.0:
                yield dq
            shift *= reg.growth

    def solve(self, stage: Stage, x_start: FloatArray, cancel: Cancel | None = None) -> NewtonResult:
        """Solve from ``x_start`` (N, 3) mm (module docstring)."""
        asm = stage.assembler
        x = np.array(x_start, dtype=np.float64)
        residuals: list[float] = []
        res = math.inf
        t_asm = t_solve = 0.0

        def done(its: int, status: str, evaluation: Evaluation | None = None) -> NewtonResult:
            return NewtonResult(x, its, res, status, tuple(residuals), t_asm, t_solve, evaluation)

        probe = _Probe(asm, 2)  # what the line search assembled at its accepted point, reused there
        for it in range(self.max_iterations + 1):
            if cancel is not None and cancel.is_set():
                return done(it, "cancelled")
            t0 = time.perf_counter()
            if residuals and residuals[-1] <= QUICK_CHECK_RATIO * self.residual_tol_N:
                # likely converged (quadratic convergence from a small residual): the residual alone first
                ev = probe.evaluation_at(x)
                quick = float(np.abs(asm.supports.reduce(ev.full_gradient)).max()) if asm.n_free else 0.0
                if quick <= self.residual_tol_N:
                    t_asm += time.perf_counter() - t0
                    res = quick
                    residuals.append(res)
                    return done(it, CONVERGED, ev)
            s = probe.system_at(x)
            t_asm += time.perf_counter() - t0
            r = s.residual
            res = float(np.abs(r).max()) if r.size else 0.0
            residuals.append(res)
            if not math.isfinite(res) or not math.isfinite(s.energy_mJ):
                return done(it, "not_finite")
            if res <= self.residual_tol_N:
                return done(it, CONVERGED, s.evaluation)
            if it == self.max_iterations:
                break
            # the Newton step first; when its line search fails, the steps of the regularisation ladder
            t0 = time.perf_counter()
            trial, tried = None, 0
            for dq in self.directions(stage, s.tangent_data, r):
                tried += 1
                dx = asm.supports.expand(dq).reshape(x.shape)
                t1 = time.perf_counter()
                t_solve += t1 - t0
                # the first trial point is assembled as the next iteration needs it (its residual alone
                # when this residual is small enough for the quick check)
                probe = _Probe(asm, 1 if res <= QUICK_CHECK_RATIO * self.residual_tol_N else 2)
                trial = self.line_search.search(probe.energy, x, dx, s.energy_mJ, float(r @ dq), asm.step_cap(x, dx))
                t0 = time.perf_counter()
                t_asm += t0 - t1
                if trial is not None:
                    break
            else:
                t_solve += time.perf_counter() - t0
            if tried == 0:
                return done(it + 1, "linear_solve_failed")
            if trial is None:
                return done(it + 1, "line_search_failed")
            x = trial
        return done(self.max_iterations, "max_iterations")
