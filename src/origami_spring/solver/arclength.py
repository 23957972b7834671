"""Arc-length path following by the Modified Generalized Displacement Control Method (MGDCM).

Under displacement control (:class:`~origami_spring.solver.trace.DisplacementControl`) the end displacement is
prescribed, so a snap-back (the end displacement turning back along the path) cannot be followed.
Here the end displacement is an unknown and the load is a factor ``lambda`` times a reference load
vector ``p``: an axial force on the top facet centre (tension positive, N). Equilibrium of the
reduced system (constraints eliminated as in :mod:`.newton`, ``x = x_ref + T q``)::

    r(q, lambda) = f_int(q) - lambda p = 0,      f_int = T^T dU/dx,  K = T^T (d2U/dx2) T

MGDCM (Yang & Shieh 1990 GDCM, as modified by Leon, Paulino, Pereira, Menezes & Lages 2011,
"A unified library of nonlinear solution schemes", Appl. Mech. Rev. 64, 040803; used in MERLIN2,
Liu & Paulino 2017/2018). In increment i, iteration j, solve with the current tangent::

    K du_p^j = p,      K du_r^j = -r^j                                      (two right-hand sides)

predictor (j = 1, du_r = 0)::

    GSP_i  = (du_p^1_1 . du_p^1_1) / (du_p^1_i . du_p^1_i)               (generalized stiffness)
    s_i    = s_{i-1} sign(du_p^1_{i-1} . du_p^1_i),   s_1 = +1              (load direction)
    dlambda^1_i = s_i |dlambda_1| sqrt(GSP_i) c_i

with ``dlambda_1`` the first increment's load step and ``c_i`` the adaptive step ratio (halved after
a failed increment or one whose corrector moved further than the predictor step (it has wandered,
e.g. onto another branch near a bifurcation), grown back after easy ones, in
[min_increment_ratio, 1]); the sign flips where
the predictor direction reverses, i.e. past a limit point, and GSP shrinks the load step where the
structure softens. Corrector (j >= 2; the iterative change stays orthogonal to the first
predictor of the increment, the "modified" constraint of Leon et al. 2011)::

    dlambda^j = -(du_p^1_i . du_r^j) / (du_p^1_i . du_p^j)
    dq^j = dlambda^j du_p^j + du_r^j

The first load step is chosen so that the first increment moves the end by ``target / steps``:
``dlambda_1 = (target / steps) / (e . K^{-1} p)`` at the free state, ``e`` the end-displacement
functional; if the first converged increment moves the end by less than half or more than twice
that (a near-singular start: K^{-1} p is dominated by a soft mode the corrector removes),
``dlambda_1`` is rescaled once by the ratio (at most 10x). With ``turn_back="jump"`` (default), a
path that turns back in end displacement by more than one nominal step (a snap-back or a branch
returning towards the start), or an increment that fails at the minimum step ratio (a critical
point MGDCM cannot pass), is left by a jump: displacement control's energy-minimising Newton finds
a stable state half a nominal step beyond the furthest point, the returning points are dropped,
the jump is recorded (:class:`Jump`) and MGDCM restarts there (calibrated afresh).

The run stops at the first converged increment past the target end displacement; the crossing is
then landed exactly on the target by a displacement-constrained corrector
(``dlambda = (target - e.q - e.du_r) / (e.du_p)``), so the last row sits at the target.

An increment failing at the minimum step ratio (``turn_back="trace"``), a jump finding no stable
state, or ``max_increments`` reached ends the trace with that outcome (min_increment, jump_failed,
max_increments) and the converged points; nothing inside raises. :class:`MGDCM` is a
:class:`~origami_spring.solver.trace.Control` driven by :func:`~origami_spring.solver.trace.trace`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.solver.model import SpringModel
from origami_spring.solver.newton import Cancel, NewtonResult
from origami_spring.solver.options import SolverOptions
from origami_spring.solver.result import Outcome, PathConvergenceError, PathPoint, PathResult
from origami_spring.solver.trace import Advance, PathProblem, Point, Run, check_stretch, refreshed, trace

__all__ = [
    "MGDCM",
    "TURN_BACK_MODES",
    "ArcLengthOptions",
    "ArcLengthResult",
    "Jump",
    "LimitPoint",
    "arclength",
    "arclength_stretch",
    "limit_points",
]

FloatArray = NDArray[np.float64]
TURN_BACK_MODES: tuple[str, ...] = ("jump", "trace")
#: An increment whose corrector moved further than this times the predictor step is cut.
WANDER_FACTOR: float = 1.0
#: The first increment after a (re)start should move the end by ratio * nominal; outside this band
#: of moved / expected the arc length is rescaled (by at most CALIBRATION_CLIP either way).
CALIBRATION_BAND: tuple[float, float] = (0.5, 2.0)
CALIBRATION_CLIP: float = 10.0
#: A point within this fraction of the target end displacement (at least 1 mm's fraction) is on it.
LANDING_TOL: float = 1e-9


@dataclass(frozen=True)
class ArcLengthOptions:
    """Options of the MGDCM arc-length solver.

    Attributes
    ----------
    steps : int, nominal number of arc-length increments to the target (the first increment moves
        the end by target / steps; GSP then keeps the predictor's size).
    max_iterations : int, corrector iterations per increment before it is cut.
    residual_tol_N : float, convergence: max |r| <= residual_tol_N + 1e-10 |lambda|, N.
    min_increment_ratio : float, smallest step ratio c_i before giving up.
    max_increments : int or None, increments allowed before giving up (default 20 * steps).
    twist, linear_solver, contact, contact_distance_mm, contact_edges, check_contact : as in
        :class:`SolverOptions` (contact: the loop rebuilds the active set before every increment).
    turn_back : "jump" (a snap-back or a stall is left by a jump to a stable state, module docstring) or
        "trace" (the returning branch is followed; it may never reach the target: then
        ``max_increments`` ends the run).
    """

    steps: int = 50
    twist: str = "free"
    max_iterations: int = 25
    residual_tol_N: float = 1e-7
    min_increment_ratio: float = 1.0 / 256.0
    max_increments: int | None = None
    linear_solver: str = "banded"
    turn_back: str = "jump"
    contact: bool = False
    contact_distance_mm: float | None = None
    contact_edges: bool = True
    check_contact: bool = False

    def __post_init__(self) -> None:
        if self.turn_back not in TURN_BACK_MODES:
            raise invalid("turn_back", self.turn_back, "one of " + ", ".join(TURN_BACK_MODES))
        self.solver_options()  # the fields shared with SolverOptions are validated there, once
        if self.max_iterations < 2:
            raise invalid("max_iterations", self.max_iterations, "an integer >= 2")
        m = self.max_increments
        if m is not None and (isinstance(m, bool) or not isinstance(m, int) or m < 1):
            raise invalid("max_increments", m, "an integer >= 1 or None")

    @property
    def increment_limit(self) -> int:
        return 20 * self.steps if self.max_increments is None else self.max_increments

    def solver_options(self) -> SolverOptions:
        """The equivalent :class:`SolverOptions`, from the fields of the same name (relaxation of the start,
        PathResult records)."""
        shared = {f.name for f in fields(SolverOptions)}
        return SolverOptions(**{f.name: getattr(self, f.name) for f in fields(self) if f.name in shared})


@dataclass(frozen=True)
class Jump:
    """A jump of :class:`MGDCM` across a snap-back (``turn_back="jump"``).

    Attributes
    ----------
    index : int, the point after the jump (the point before it is ``index - 1``).
    monitor_before_mm, monitor_after_mm : float, end displacement before / after, mm.
    load_before, load_after : float, load factor before / after (N for the spring's end force).
    reason : "snap-back" (the path turned back by more than a nominal step) or "stall" (MGDCM
        failed at the minimum step ratio: a critical point it cannot pass).
    """

    index: int
    monitor_before_mm: float
    monitor_after_mm: float
    load_before: float
    load_after: float
    reason: str


class MGDCM:
    """The MGDCM arc-length control method (module docstring).

    The reference load p is a unit force along +z on the run's end dof (``Run.end_dof``: the top
    centre's axial dof of a spring), so the load factor is the end force, N, and the monitored
    displacement is that dof's (the end displacement, mm). After a trace, :attr:`jumps` holds the
    jumps across snap-backs and stalls and :attr:`landed` whether the last point lies exactly on the
    target; :meth:`begin` resets them. The corrector reports the statuses of
    :class:`~.newton.NewtonResult` plus ``"wandered"`` (moved further than its predictor step).

    Parameters
    ----------
    target_mm : float, the end displacement to reach (finite, non-zero), mm.
    options : ArcLengthOptions
    """

    def __init__(self, target_mm: float, options: ArcLengthOptions | None = None) -> None:
        if not (isinstance(target_mm, int | float) and math.isfinite(target_mm) and target_mm != 0.0):
            raise invalid("target", target_mm, "a finite non-zero end displacement, mm")
        self.target_mm = float(target_mm)
        self.options = ArcLengthOptions() if options is None else options
        self.jumps: list[Jump] = []
        self.landed = False
        self._sgn = 1.0 if target_mm > 0 else -1.0
        self._nominal = abs(self.target_mm) / self.options.steps

    def tolerance(self, load: float) -> float:
        """Convergence threshold of max |r|, N (the residual tolerance plus round-off of the load)."""
        return self.options.residual_tol_N + 1e-10 * abs(load)

    def next_step(self, ratio: float, iterations: int) -> float:
        """Step ratio after a converged increment: grown by 1.5 after an easy one (at most 4 iterations),
        at most 1."""
        return min(1.0, 1.5 * ratio) if iterations <= 4 else ratio

    # -- the Control protocol ------------------------------------------------------------------

    @property
    def lowest_mm(self) -> float:
        """The lowest end displacement the control goes to (0 or the target), mm."""
        return min(0.0, self.target_mm)

    def begin(self, run: Run) -> tuple[Outcome, str] | None:
        self._p: FloatArray = run.end_load  # unit axial force; also the end-displacement functional
        self.jumps, self.landed = [], False
        self._load: float = run.points[-1].load_N
        self._ratio, self._best, self._since_restart, self._last_move = 1.0, len(run.points) - 1, 0, 0.0
        self._dlam1 = self._gsp = self._sign = 0.0  # set with _up_prev by _calibrate
        self._up_prev: FloatArray = np.zeros_like(self._p)
        self._pending: tuple[float, FloatArray, float] = (0.0, self._up_prev, 1.0)  # the increment's load, du_p^1, sign
        if not self._calibrate(run, run.x, self._load):
            return self._stop(
                run, Outcome.MIN_INCREMENT, "arc-length start: the reference load does not move the monitored end"
            )
        return None

    def done(self, run: Run) -> tuple[Outcome, str] | None:
        limit = self.options.increment_limit
        if len(run.points) <= limit:
            return None
        return self._stop(
            run,
            Outcome.MAX_INCREMENTS,
            f"arc-length path did not reach the target end displacement {self.target_mm:.4f} mm within "
            f"{limit} increments (reached {run.points[-1].stretch_mm:.4f} mm)",
        )

    def prepare(self, run: Run) -> float:
        """Contact margin: twice the larger of the expected end step and the last increment's largest move, mm."""
        return 2.0 * max(self._ratio * self._nominal, self._last_move)

    def increment(self, run: Run, margin_mm: float) -> NewtonResult:
        """GSP predictor along du_p^1 (sign flipped past a limit point), then the corrector orthogonal to
        it; continued from its converged state while a contact refresh adds an energetic pair."""
        up1 = run.compliance(run.x)
        nrm = math.nan if up1 is None else float(up1 @ up1)
        if up1 is None or not (nrm > 0.0 and math.isfinite(nrm)):
            return NewtonResult(run.x, 0, math.inf, "linear_solve_failed", ())
        sign = self._sign * (1.0 if float(self._up_prev @ up1) >= 0.0 else -1.0)
        dl = sign * self._dlam1 * math.sqrt(self._gsp / nrm) * self._ratio
        guarded = self._ratio > 2.0 * self.options.min_increment_ratio
        start = run.x + run.sup_free.expand(dl * up1).reshape(run.x.shape)
        load = [self._load + dl]
        wander = [WANDER_FACTOR * abs(dl) * math.sqrt(nrm) if guarded else math.inf]

        def solve(x: FloatArray) -> NewtonResult:
            res, load[0] = self._correct(run, x, load[0], up1, wander[0])
            wander[0] = math.inf  # a repeat after a contact refresh continues the corrector
            return res

        res = refreshed(run.problem, solve, start, run.x, margin_mm)
        self._pending = (load[0], up1, sign)
        return res

    def advance(self, run: Run, step: NewtonResult) -> Advance:
        load, up1, sign = self._pending
        w, last = run.stretch(step.x), run.points[-1]
        self._last_move = float(np.abs(step.x - last.x).max())
        reach = LANDING_TOL * max(1.0, abs(self.target_mm))
        if self._sgn * (w - self.target_mm) >= -reach:  # crossed (or reached) the target: land on it exactly
            landed = self._land(run, last, step.x, load)
            self.landed = landed is not None
            final = landed or run.point(step.x, w, step.iterations, step.residual_N, load)
            return Advance((final,), stop=(Outcome.COMPLETED, ""))
        point = run.point(step.x, w, step.iterations, step.residual_N, load)
        moved = abs(w - last.stretch_mm)
        self._load, self._up_prev, self._sign = load, up1, sign
        self._since_restart += 1
        expected = self._ratio * self._nominal
        if (
            self._since_restart == 1
            and moved > 0.0
            and not (CALIBRATION_BAND[0] <= moved / expected <= CALIBRATION_BAND[1])
        ):
            # calibrate the arc length on the first increment: it should move the end by ratio * nominal
            self._dlam1 *= min(CALIBRATION_CLIP, max(1.0 / CALIBRATION_CLIP, expected / moved))
        self._ratio = self.next_step(self._ratio, step.iterations)
        jumping = self.options.turn_back == "jump"
        best = run.points[self._best]
        if self._sgn * (w - best.stretch_mm) > 0.0:
            self._best = len(run.points)
        elif jumping and self._sgn * (best.stretch_mm - w) > self._nominal:
            # a snap-back that does not come back within a nominal step: jump from the furthest point
            return self._jump(
                run,
                self._best,
                "snap-back",
                f"jump across the snap-back at end displacement {best.stretch_mm:.4f} mm "
                f"(load factor {best.load_N:.4g}) found no stable state",
            )
        return Advance((point,), final=self._best + 1 if jumping else None)

    def cut(self, run: Run, step: NewtonResult) -> Advance:
        self._ratio *= 0.5
        if self._ratio >= self.options.min_increment_ratio:
            # the points past the furthest one stay droppable: a later snap-back jump discards them
            return Advance(final=self._best + 1 if self.options.turn_back == "jump" else None)
        here = f"end displacement {run.points[-1].stretch_mm:.4f} mm (load factor {self._load:.4g})"
        if self.options.turn_back != "jump":
            return Advance(
                stop=self._stop(
                    run,
                    Outcome.MIN_INCREMENT,
                    f"arc-length increment {len(run.points)} from {here} did not converge even at the "
                    f"minimum step ratio {2 * self._ratio:.3g}",
                )
            )
        # a critical point MGDCM cannot pass
        return self._jump(run, len(run.points) - 1, "stall", f"jump across the stall at {here} found no stable state")

    # -- numerics ------------------------------------------------------------------------------

    def _stop(self, run: Run, outcome: Outcome, message: str, kept: int | None = None) -> tuple[Outcome, str]:
        n = len(run.points) if kept is None else kept
        return outcome, f"{run.name}: {message}; {n} converged points kept"

    def _solve2(self, run: Run, k_data: FloatArray, r: FloatArray) -> tuple[FloatArray, FloatArray] | None:
        """(du_p, du_r) = (K^-1 p, -K^-1 r) with one factorisation (K: CSR values ``k_data``), or None when the
        solve fails."""
        sol = run.linear_solve(k_data, np.column_stack([self._p, -r]))
        return None if sol is None else (sol[:, 0], sol[:, 1])

    def _calibrate(self, run: Run, x: FloatArray, load: float) -> bool:
        """(Re)start: the first load step moves the end by one nominal step; GSP normalised here."""
        up = run.compliance(x)
        compliance = math.nan if up is None else float(self._p @ up)
        if up is None or not (math.isfinite(compliance) and compliance != 0.0):
            return False
        self._dlam1 = self._sgn * self._nominal / compliance
        self._gsp, self._up_prev, self._sign = float(up @ up), up, 1.0
        return True

    def _correct(
        self, run: Run, x: FloatArray, load: float, up1: FloatArray, wander_mm: float
    ) -> tuple[NewtonResult, float]:
        """The MGDCM corrector from (x, load): iterative changes orthogonal to du_p^1 until max |r| is
        within :meth:`tolerance`; fails when it does not converge or the total correction exceeds
        ``wander_mm`` (it has wandered, e.g. onto another branch near a bifurcation)."""
        p, max_its = self._p, self.options.max_iterations
        moved = np.zeros_like(up1)
        res = math.inf

        def failed(its: int, status: str) -> tuple[NewtonResult, float]:
            run.effort = run.effort.plus(its)
            return NewtonResult(x, its, res, status, ()), load

        for j in range(1, max_its + 1):
            if run.cancel is not None and run.cancel.is_set():
                return failed(j - 1, "cancelled")
            s = run.system(x)
            r = s.residual - load * p
            res = float(np.abs(r).max()) if r.size else 0.0
            if not math.isfinite(res):
                return failed(j - 1, "not_finite")
            if res <= self.tolerance(load):
                if float(np.linalg.norm(moved)) > wander_mm:
                    return failed(j - 1, "wandered")
                its = max(j - 1, 1)
                run.effort = run.effort.plus(its)
                return NewtonResult(x, its, res, "converged", ()), load
            if j == max_its:
                break
            sol = self._solve2(run, s.tangent_data, r)
            denom = math.nan if sol is None else float(up1 @ sol[0])
            if sol is None or denom == 0.0 or not math.isfinite(denom):
                return failed(j, "linear_solve_failed")
            up, ur = sol
            dl = -float(up1 @ ur) / denom  # MGDCM corrector: the change stays orthogonal to du_p^1
            dq = dl * up + ur
            moved += dq
            x = x + run.sup_free.expand(dq).reshape(x.shape)
            load += dl
        return failed(max_its, "max_iterations")

    def _land(self, run: Run, a: Point, xb: FloatArray, lb: float) -> Point | None:
        """Displacement-constrained corrector onto the target end displacement from the interpolated
        crossing between ``a`` and (xb, lb): ``dlambda = (target - e.x - e.du_r) / (e.du_p)``."""
        target, p = self.target_mm, self._p
        t = (target - a.stretch_mm) / (run.stretch(xb) - a.stretch_mm)
        x, load = a.x + t * (xb - a.x), a.load_N + t * (lb - a.load_N)
        for j in range(1, self.options.max_iterations + 1):
            s = run.system(x)
            r = s.residual - load * p
            res = float(np.abs(r).max()) if r.size else 0.0
            w = run.stretch(x)
            if res <= self.tolerance(load) and abs(w - target) <= LANDING_TOL * max(1.0, abs(target)):
                run.effort = run.effort.plus(j - 1)
                return run.point(x, w, j - 1, res, load)
            sol = self._solve2(run, s.tangent_data, r)
            eu = math.nan if sol is None else float(p @ sol[0])
            if sol is None or eu == 0.0 or not math.isfinite(eu):
                run.effort = run.effort.plus(j)
                return None
            up, ur = sol
            dl = (target - w - float(p @ ur)) / eu
            x = x + run.sup_free.expand(dl * up + ur).reshape(x.shape)
            load += dl
        run.effort = run.effort.plus(self.options.max_iterations)
        return None

    def _jump(self, run: Run, index: int, reason: str, failure: str) -> Advance:
        """Drop the points after ``index`` and jump from it to a stable state half a nominal step further
        (displacement control's energy-minimising Newton, long budget); MGDCM restarts there."""
        b = run.points[index]
        w = b.stretch_mm + 0.5 * self._sgn * self._nominal
        margin = 2.0 * abs(w - b.stretch_mm)
        run.problem.refresh(b.x, b.x, margin)
        res = run.solve(run.long_newton, run.at_stretch(b.x, w), margin, x_side=b.x)
        if not res.converged:
            return Advance(keep=index + 1, stop=self._stop(run, Outcome.JUMP_FAILED, failure, index + 1))
        load = float(run.problem.stage(run.sup_free).assembler.full_gradient(res.x)[run.end_dof])
        jumped = run.point(res.x, run.stretch(res.x), 0, res.residual_N, load)
        self.jumps.append(Jump(index + 1, b.stretch_mm, jumped.stretch_mm, b.load_N, load, reason))
        self._best, self._ratio, self._since_restart, self._load = index + 1, 1.0, 0, load
        if not self._calibrate(run, res.x, load):
            return Advance((jumped,), keep=index + 1, stop=self._stop(run, Outcome.JUMP_FAILED, failure, index + 2))
        return Advance((jumped,), keep=index + 1, final=index + 2)


@dataclass(frozen=True)
class ArcLengthResult:
    """A path traced by :func:`arclength_stretch`.

    Attributes
    ----------
    path : PathResult, one :class:`Increment` per retained converged point (row 0 the relaxed
        free state); ``path_table``/``write_path_csv``/``summary`` apply unchanged.
    options : ArcLengthOptions
    jumps : tuple of Jump, snap-backs and stalls jumped across (``index`` = increment step after
        the jump, whose record shows 0 iterations: the jump's Newton iterations are counted in
        ``path.newton_iterations``; monitor = end displacement, mm; load = end force, N).
    landed : bool, whether the last increment lies exactly on the target end displacement.
    """

    path: PathResult
    options: ArcLengthOptions
    jumps: tuple[Jump, ...]
    landed: bool


def arclength(
    model: SpringModel,
    stretch_mm: float,
    options: ArcLengthOptions | None = None,
    *,
    on_point: Callable[[PathPoint], None] | None = None,
    cancel: Cancel | None = None,
) -> ArcLengthResult:
    """Trace the path of an axial end force on the top facet centre by MGDCM up to ``stretch_mm``.

    Loading as Note S4 (:mod:`.supports`) with the top centre's axial dof free: the load factor is
    the end force (N, tension positive), the end displacement an unknown; ``twist`` free or locked.
    The relaxed free state is row 0; ``stretch_mm`` of each Increment is the traced end
    displacement and ``force_N`` the load factor. A path that stops keeps its converged points
    (``result.path.outcome`` says why); ``on_point`` gets each retained point's
    :class:`~origami_spring.solver.result.PathPoint` (streamed by :func:`.trace.trace`); ``cancel``
    (``is_set() -> bool``) is checked between corrector iterations (outcome ``cancelled``).
    """
    opts = ArcLengthOptions() if options is None else options
    check_stretch(model, stretch_mm)
    control = MGDCM(stretch_mm, opts)
    path = trace(PathProblem(model, opts.solver_options()), control, on_point=on_point, cancel=cancel)
    return ArcLengthResult(path, opts, tuple(control.jumps), control.landed)


def arclength_stretch(
    model: SpringModel,
    stretch_mm: float,
    options: ArcLengthOptions | None = None,
    *,
    progress: Callable[[float], None] | None = None,
) -> ArcLengthResult:
    """:func:`arclength` for callers of the previous release: a path that does not complete raises
    :class:`PathConvergenceError` with ``partial`` holding the converged increments."""
    res = arclength(model, stretch_mm, options)
    if progress is not None:
        for inc in res.path.increments[1:]:
            progress(min(1.0, max(0.0, inc.stretch_mm / stretch_mm)))
    if not res.path.complete:
        raise PathConvergenceError(res.path.message, res.path)
    return res


@dataclass(frozen=True)
class LimitPoint:
    """A turning point of a traced path.

    Attributes
    ----------
    kind : "force maximum" / "force minimum" (a snap-through under force control), or
        "snap-back" / "snap-back end" (the end displacement turns back / forward again: displacement
        control must jump here).
    step : int, the increment at the turning point.
    stretch_mm : float, end displacement there, mm.
    force_N : float, end force there, N.
    """

    kind: str
    step: int
    stretch_mm: float
    force_N: float


def limit_points(result: PathResult, *, rel_tol: float = 1e-6) -> list[LimitPoint]:
    """Turning points of force and of end displacement along a traced path (interior increments).

    A force maximum followed by a minimum is a snap-through under force control; an end-displacement
    maximum (the path turning back in extension) is a snap-back, which displacement control cannot
    follow. Changes smaller than ``rel_tol`` times the range are ignored (numerical noise).
    """
    inc = result.increments
    f = np.array([i.force_N for i in inc])
    w = np.array([i.stretch_mm for i in inc])
    out: list[LimitPoint] = []
    sign_w = 1.0 if w[-1] >= 0 else -1.0
    for values, names in ((f, ("force maximum", "force minimum")), (sign_w * w, ("snap-back", "snap-back end"))):
        tol = rel_tol * max(float(np.ptp(values)), 1e-300)
        d = np.diff(values)
        direction = 0
        for i, di in enumerate(d):
            if abs(di) <= tol:
                continue
            now = 1 if di > 0 else -1
            if direction != 0 and now != direction:
                kind = names[0] if direction > 0 else names[1]
                out.append(LimitPoint(kind, inc[i].step, inc[i].stretch_mm, inc[i].force_N))
            direction = now
    return sorted(out, key=lambda lp: lp.step)
