"""Arc-length path following by the Modified Generalized Displacement Control Method (MGDCM).

Under displacement control (:func:`~origami_spring.solver.newton.stretch`) the end displacement is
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

Only converged increments are recorded; an increment that fails at the minimum step ratio (with
``turn_back="trace"`` or without a jump solver), a jump that finds no stable state, or a path that
has not reached the target within ``max_increments``, ends the trace with that outcome
(:class:`~origami_spring.solver.result.Outcome`: min_increment, jump_failed, max_increments) and
the converged points; nothing inside raises. :class:`MGDCM` is the predictor/corrector object;
the symbolic analysis of the tangent's pattern lives in the trace's :class:`Factoriser`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.solver.assembly import Assembler
from origami_spring.solver.contact import CONTACT_REFRESHES
from origami_spring.solver.linear import LinearSolver, checked_solve, linear_solver
from origami_spring.solver.model import SpringModel
from origami_spring.solver.options import SNAP_ITERATION_FACTOR, SolverOptions
from origami_spring.solver.result import Outcome, PathConvergenceError, PathResult, Timing
from origami_spring.solver.supports import supports
from origami_spring.solver.trace import PathProblem, _Effort, _Recorder, _relax, _settle_contact, check_stretch

__all__ = [
    "MGDCM",
    "TURN_BACK_MODES",
    "ArcLengthOptions",
    "ArcLengthPoint",
    "ArcLengthResult",
    "ArcLengthTrace",
    "Factoriser",
    "Jump",
    "LimitPoint",
    "ReducedSystem",
    "arclength",
    "arclength_stretch",
    "limit_points",
    "trace_mgdcm",
]

FloatArray = NDArray[np.float64]
TURN_BACK_MODES: tuple[str, ...] = ("jump", "trace")
#: An increment whose corrector moved further than this times the predictor step is cut.
WANDER_FACTOR: float = 1.0
#: The first increment after a (re)start should move the end by ratio * nominal; outside this band
#: of moved / expected the arc length is rescaled (by at most CALIBRATION_CLIP either way).
CALIBRATION_BAND: tuple[float, float] = (0.5, 2.0)
CALIBRATION_CLIP: float = 10.0
#: Reduced internal force (n,) N and tangent (n, n) N/mm at reduced coordinates q (n,) mm.
ReducedSystem = Callable[[FloatArray], tuple[FloatArray, sp.csr_matrix]]


@dataclass(frozen=True)
class ArcLengthOptions:
    """Options of the MGDCM arc-length solver.

    Attributes
    ----------
    steps : int, nominal number of arc-length increments to the target (the first increment moves
        the end by target / steps; GSP then keeps the predictor's size).
    twist : "free" or "locked" (top facet rotation about the axis, as in :class:`SolverOptions`).
    max_iterations : int, corrector iterations per increment before it is cut.
    residual_tol_N : float, convergence: max |r| <= residual_tol_N + 1e-10 |lambda| max|p|, N.
    min_increment_ratio : float, smallest step ratio c_i before giving up.
    max_increments : int or None, increments allowed before giving up (default 20 * steps).
    linear_solver : "splu" or "dense".
    turn_back : "jump" or "trace". When the traced path turns back in end displacement (a
        snap-back) and has returned by more than one nominal step (target / steps) below the
        furthest end displacement reached, "jump" drops the returning (unstable) points, jumps at
        that furthest point to a stable state half a nominal step beyond it (the energy-minimising
        Newton of displacement control: what a testing machine's crosshead does) and resumes
        MGDCM there, recording the jump; "trace" keeps following the returning branch (which may
        never reach the target: then ``max_increments`` ends the run).
    contact : bool, add the node-triangle (and edge-edge) penalty contact (:mod:`.contact`; default off), as in
        :class:`SolverOptions`: the relaxation ramp runs with it, the free state is re-settled
        with it and the active set is rebuilt before every increment (and after a converged one,
        which is repeated when a new pair already carries energy).
    contact_distance_mm : float or None, its onset gap d0, mm (None: 0.5 t).
    contact_edges : bool, with ``contact``, also the edge-edge penalty (default True).
    check_contact : bool, count interpenetrating facet pairs at every point (default: start and end only).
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
        if self.max_increments is not None and self.max_increments < 1:
            raise invalid("max_increments", self.max_increments, "an integer >= 1 or None")

    @property
    def increment_limit(self) -> int:
        return 20 * self.steps if self.max_increments is None else self.max_increments

    def solver_options(self) -> SolverOptions:
        """The equivalent :class:`SolverOptions` (relaxation of the start, PathResult records)."""
        return SolverOptions(
            steps=self.steps,
            twist=self.twist,
            max_iterations=self.max_iterations,
            residual_tol_N=self.residual_tol_N,
            min_increment_ratio=self.min_increment_ratio,
            linear_solver=self.linear_solver,
            contact=self.contact,
            contact_distance_mm=self.contact_distance_mm,
            contact_edges=self.contact_edges,
            check_contact=self.check_contact,
        )


@dataclass(frozen=True)
class ArcLengthPoint:
    """One converged equilibrium point of :func:`trace_mgdcm`.

    Attributes
    ----------
    q : (n,) float, reduced coordinates, mm.
    load_factor : float, lambda (the load is lambda p; N for a unit force p).
    monitor_mm : float, e . q, the monitored (end) displacement, mm.
    iterations : int, corrector iterations of the increment.
    residual_N : float, final max |r|, N.
    """

    q: FloatArray = field(repr=False)
    load_factor: float
    monitor_mm: float
    iterations: int
    residual_N: float


@dataclass(frozen=True)
class Jump:
    """A jump of :func:`trace_mgdcm` across a snap-back (``turn_back="jump"``).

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


@dataclass(frozen=True)
class ArcLengthTrace:
    """Converged points of :func:`trace_mgdcm` (point 0 = the start), jumps, effort and outcome.

    Attributes
    ----------
    points : tuple of ArcLengthPoint, in path order (the converged part when not completed).
    jumps : tuple of Jump.
    iterations : int, all corrector iterations (failed attempts count ``max_iterations``).
    cuts : int, increments cut after a failed attempt.
    landed : bool, whether the last point lies exactly on the target (else just past it).
    outcome : Outcome, ``completed`` when the target was reached.
    message : str, why the trace stopped (empty when completed).
    """

    points: tuple[ArcLengthPoint, ...]
    jumps: tuple[Jump, ...]
    iterations: int
    cuts: int
    landed: bool
    outcome: Outcome = Outcome.COMPLETED
    message: str = ""


#: Stable state at a prescribed end displacement: (q at the jump start (n,), prescribed monitor
#: value, mm) -> (q (n,), load factor) or None when it fails.
JumpSolver = Callable[[FloatArray, float], tuple[FloatArray, float] | None]
#: Called before each increment from the converged q (n,) mm with the nominal end step, mm
#: (e.g. to rebuild a contact active set).
BeforeIncrement = Callable[[FloatArray, float], None]
#: Called after a converged increment with (q_new, q_old) (n,) mm; True repeats the increment from
#: q_old (e.g. the rebuilt contact set has a new pair that already carries energy).
AfterIncrement = Callable[[FloatArray, FloatArray], bool]


class Factoriser:
    """The linear solver of one trace with the symbolic analysis of the pattern it last saw.

    A value owned by the trace (no module state): the analysis is redone only when the CSR pattern
    of the tangent changes (a rebuilt contact active set)."""

    def __init__(self, solver: LinearSolver) -> None:
        self.solver = solver
        self._pattern: tuple[NDArray[np.int64], NDArray[np.int64]] | None = None
        self._analysis: object = None

    def analysis(self, k: sp.csr_matrix) -> object:
        """The symbolic analysis of k's pattern (redone when the pattern differs from the last one)."""
        old = self._pattern
        indptr, indices = np.asarray(k.indptr, dtype=np.int64), np.asarray(k.indices, dtype=np.int64)
        if old is None or not (np.array_equal(old[0], indptr) and np.array_equal(old[1], indices)):
            self._analysis = self.solver.analyse(indptr, indices, k.shape[0])
            self._pattern = (indptr, indices)
        return self._analysis

    def solve2(self, k: sp.csr_matrix, p: FloatArray, r: FloatArray) -> tuple[FloatArray, FloatArray] | None:
        """(du_p, du_r) = (K^-1 p, -K^-1 r) with one factorisation (checked, pivoted fallback:
        :func:`.linear.checked_solve`), or None when the solve fails."""
        sol = checked_solve(self.solver, self.analysis(k), k, np.column_stack([p, -r]))
        if sol is None or not np.all(np.isfinite(sol)):
            return None
        return sol[:, 0], sol[:, 1]


@dataclass(frozen=True)
class _Step:
    q: FloatArray
    load: float
    iterations: int
    residual_N: float
    up1: FloatArray
    sign: float


def trace_mgdcm(
    system: ReducedSystem,
    q0: FloatArray,
    p: FloatArray,
    monitor: FloatArray,
    target_mm: float,
    options: ArcLengthOptions,
    *,
    lambda0: float = 0.0,
    jump_solver: JumpSolver | None = None,
    on_point: Callable[[ArcLengthPoint], None] | None = None,
    before_increment: BeforeIncrement | None = None,
    after_increment: AfterIncrement | None = None,
    max_repeats: int = CONTACT_REFRESHES,
) -> ArcLengthTrace:
    """Trace r(q, lambda) = f_int(q) - lambda p = 0 by MGDCM until ``monitor . q`` reaches the target.

    Parameters
    ----------
    system : q (n,) mm -> (f_int (n,) N, K (n, n) CSR N/mm).
    q0 : (n,) float, an equilibrium at ``lambda0``, mm.
    p : (n,) float, reference load vector (N per unit lambda).
    monitor : (n,) float, e: the displacement that is stopped at the target (e . q), mm.
    target_mm : float, non-zero, relative to ``monitor . q0``.
    options : ArcLengthOptions
    lambda0 : float, load factor of q0.
    jump_solver : the stable solve used by ``turn_back="jump"`` (without it the path is traced).
    on_point : called with every converged point (progress).
    before_increment, after_increment : hooks around each increment (contact active set); an
        increment is repeated at most ``max_repeats`` times when ``after_increment`` asks for it.

    Returns
    -------
    ArcLengthTrace; its ``outcome`` says why it stopped (min_increment when the minimum step fails
    without a jump, jump_failed, max_increments) and its points are the converged part. Never raises
    for a path that stops; a non-finite or zero target raises InvalidParameterError.
    """
    return MGDCM(p, monitor, options).trace(
        system,
        q0,
        target_mm,
        lambda0=lambda0,
        jump_solver=jump_solver,
        on_point=on_point,
        before_increment=before_increment,
        after_increment=after_increment,
        max_repeats=max_repeats,
    )


@dataclass(frozen=True)
class MGDCM:
    """The MGDCM predictor/corrector (module docstring) for a reference load ``p`` (n,) N and the
    monitored displacement ``monitor`` (n,) (e . q, mm)."""

    p: FloatArray
    monitor: FloatArray
    options: ArcLengthOptions

    def tolerance(self, load: float) -> float:
        """Convergence threshold of max |r|, N."""
        return self.options.residual_tol_N + 1e-10 * abs(load) * float(np.abs(self.p).max())

    def predict(
        self, system: ReducedSystem, lin: Factoriser, q: FloatArray, load: float
    ) -> tuple[FloatArray, sp.csr_matrix, FloatArray, FloatArray] | None:
        """du_p^1 at (q, load), with f_int and K there: (f, K, du_p, r) or None."""
        f, k = system(q)
        r = f - load * self.p
        sol = lin.solve2(k, self.p, r)
        return None if sol is None else (f, k, sol[0], r)

    def correct(
        self,
        system: ReducedSystem,
        lin: Factoriser,
        q: FloatArray,
        load: float,
        dload: float,
        up1: FloatArray,
        sign: float,
        guarded: bool,
    ) -> _Step | None:
        """Predictor step ``dload`` along du_p^1 from (q, load), then the MGDCM corrector (iterative
        change orthogonal to du_p^1); None when it does not converge or wanders further than the step."""
        opts, p = self.options, self.p
        qn, ln = q + dload * up1, load + dload
        q_pred, step = qn.copy(), abs(dload) * float(np.linalg.norm(up1))
        for j in range(1, opts.max_iterations + 1):
            f, k = system(qn)
            r = f - ln * p
            res = float(np.abs(r).max()) if r.size else 0.0
            if not math.isfinite(res):
                return None
            if res <= self.tolerance(ln):
                if guarded and float(np.linalg.norm(qn - q_pred)) > WANDER_FACTOR * step:
                    return None  # wandered (e.g. onto another branch near a bifurcation): cut
                return _Step(qn, ln, max(j - 1, 1), res, up1, sign)
            if j == opts.max_iterations:
                return None
            sol = lin.solve2(k, p, r)
            if sol is None:
                return None
            up, ur = sol
            denom = float(up1 @ up)
            if denom == 0.0 or not math.isfinite(denom):
                return None
            dl = -float(up1 @ ur) / denom  # MGDCM corrector: dq orthogonal to du_p^1
            qn, ln = qn + dl * up + ur, ln + dl
        return None

    def land(
        self, system: ReducedSystem, lin: Factoriser, a: ArcLengthPoint, qb: FloatArray, lb: float, target: float
    ) -> ArcLengthPoint | None:
        """Displacement-constrained corrector onto e . q = target from the interpolated crossing."""
        monitor, p = self.monitor, self.p
        wb = float(monitor @ qb)
        t = (target - a.monitor_mm) / (wb - a.monitor_mm)
        qn, ln = a.q + t * (qb - a.q), a.load_factor + t * (lb - a.load_factor)
        for j in range(1, self.options.max_iterations + 1):
            f, k = system(qn)
            r = f - ln * p
            res = float(np.abs(r).max()) if r.size else 0.0
            if res <= self.tolerance(ln) and abs(float(monitor @ qn) - target) <= 1e-9 * max(1.0, abs(target)):
                return ArcLengthPoint(qn, ln, float(monitor @ qn), j - 1, res)
            sol = lin.solve2(k, p, r)
            if sol is None:
                return None
            up, ur = sol
            eu = float(monitor @ up)
            if eu == 0.0 or not math.isfinite(eu):
                return None
            dl = (target - float(monitor @ qn) - float(monitor @ ur)) / eu
            qn, ln = qn + dl * up + ur, ln + dl
        return None

    def trace(
        self,
        system: ReducedSystem,
        q0: FloatArray,
        target_mm: float,
        *,
        lambda0: float = 0.0,
        jump_solver: JumpSolver | None = None,
        on_point: Callable[[ArcLengthPoint], None] | None = None,
        before_increment: BeforeIncrement | None = None,
        after_increment: AfterIncrement | None = None,
        max_repeats: int = CONTACT_REFRESHES,
    ) -> ArcLengthTrace:
        """See :func:`trace_mgdcm`."""
        opts, p, monitor = self.options, self.p, self.monitor
        if not (math.isfinite(target_mm) and target_mm != 0.0):
            raise invalid("target", target_mm, "a finite non-zero end displacement, mm")
        lin = Factoriser(linear_solver(opts.linear_solver))
        w0 = float(monitor @ q0)
        target = w0 + target_mm
        sgn = 1.0 if target_mm > 0 else -1.0
        nominal = abs(target_mm) / opts.steps
        jumping = opts.turn_back == "jump" and jump_solver is not None

        points = [ArcLengthPoint(q0.copy(), lambda0, w0, 0, 0.0)]
        jumps: list[Jump] = []
        q, lam = q0.copy(), lambda0
        dlam1, gsp_num, up_prev, sign = 0.0, 0.0, np.zeros_like(q0), 1.0
        ratio, total_its, cuts = 1.0, 0, 0
        best = 0  # index of the furthest point along the target direction
        since_restart = 0  # converged increments since the (re)start

        def stopped(outcome: Outcome, message: str, landed: bool = False) -> ArcLengthTrace:
            text = f"{message}; {len(points)} converged points kept" if message else ""
            return ArcLengthTrace(tuple(points), tuple(jumps), total_its, cuts, landed, outcome, text)

        def calibrate(qs: FloatArray, ls: float) -> bool:
            """(Re)start: the first load step moves the end by one nominal step; GSP normalised here."""
            nonlocal dlam1, gsp_num, up_prev, sign
            pred = self.predict(system, lin, qs, ls)
            compliance = math.nan if pred is None else float(monitor @ pred[2])
            if not (math.isfinite(compliance) and compliance != 0.0):
                return False
            assert pred is not None
            dlam1 = sgn * nominal / compliance
            gsp_num, up_prev, sign = float(pred[2] @ pred[2]), pred[2], 1.0
            return True

        def attempt(c: float) -> _Step | None:
            """One increment with step ratio c from (q, lam)."""
            pred = self.predict(system, lin, q, lam)
            if pred is None:
                return None
            up1 = pred[2]
            nrm = float(up1 @ up1)
            if not (nrm > 0.0 and math.isfinite(nrm)):
                return None
            s = sign * (1.0 if float(up_prev @ up1) >= 0.0 else -1.0)  # GSP sign: flips past a limit point
            dl = s * dlam1 * math.sqrt(gsp_num / nrm) * c
            return self.correct(system, lin, q, lam, dl, up1, s, c > 2.0 * opts.min_increment_ratio)

        def jump_from(index: int, reason: str) -> bool:
            """Jump from points[index] to a stable state half a nominal step further; restart there."""
            nonlocal q, lam, best, ratio, since_restart
            assert jump_solver is not None
            b = points[index]
            del points[index + 1 :]
            jumped = jump_solver(b.q, b.monitor_mm + 0.5 * sgn * nominal)
            if jumped is None:
                return False
            q, lam = jumped
            f, _ = system(q)
            res = float(np.abs(f - lam * p).max()) if q.size else 0.0
            jp = ArcLengthPoint(q.copy(), lam, float(monitor @ q), 0, res)
            points.append(jp)
            jumps.append(Jump(len(points) - 1, b.monitor_mm, jp.monitor_mm, b.load_factor, lam, reason))
            if on_point is not None:
                on_point(jp)
            best = len(points) - 1
            ratio, since_restart = 1.0, 0
            return calibrate(q, lam)

        if not calibrate(q0, lambda0):
            return stopped(
                Outcome.MIN_INCREMENT, "arc-length start: the reference load does not move the monitored end"
            )
        while len(points) <= opts.increment_limit:
            if before_increment is not None:
                before_increment(q, ratio * nominal)
            step = attempt(ratio)
            for _ in range(max_repeats):
                if step is None or after_increment is None or not after_increment(step.q, q):
                    break
                total_its += step.iterations
                step = attempt(ratio)
            if step is None:
                total_its += opts.max_iterations
                cuts += 1
                ratio *= 0.5
                if ratio < opts.min_increment_ratio:
                    here = f"end displacement {points[-1].monitor_mm - w0:.4f} mm (load factor {lam:.4g})"
                    if not jumping:
                        return stopped(
                            Outcome.MIN_INCREMENT,
                            f"arc-length increment {len(points)} from {here} did not converge even at the "
                            f"minimum step ratio {2 * ratio:.3g}",
                        )
                    if not jump_from(len(points) - 1, "stall"):  # a critical point MGDCM cannot pass
                        return stopped(Outcome.JUMP_FAILED, f"jump across the stall at {here} found no stable state")
                continue
            total_its += step.iterations
            wn = float(monitor @ step.q)
            if sgn * (wn - target) >= 0.0:  # crossed the target: land on it exactly
                landed = self.land(system, lin, points[-1], step.q, step.load, target)
                final = landed or ArcLengthPoint(step.q, step.load, wn, step.iterations, step.residual_N)
                if landed is not None:
                    total_its += landed.iterations
                points.append(final)
                if on_point is not None:
                    on_point(final)
                return stopped(Outcome.COMPLETED, "", landed is not None)
            moved = abs(wn - points[-1].monitor_mm)
            pt = ArcLengthPoint(step.q, step.load, wn, step.iterations, step.residual_N)
            points.append(pt)
            if on_point is not None:
                on_point(pt)
            q, lam, up_prev, sign = step.q, step.load, step.up1, step.sign
            since_restart += 1
            if (
                since_restart == 1
                and moved > 0.0
                and not (CALIBRATION_BAND[0] <= moved / (ratio * nominal) <= CALIBRATION_BAND[1])
            ):
                # calibrate the arc length on the first increment: it should move the end by ratio * nominal
                dlam1 *= min(CALIBRATION_CLIP, max(1.0 / CALIBRATION_CLIP, ratio * nominal / moved))
            if step.iterations <= 4:
                ratio = min(1.0, 1.5 * ratio)
            if sgn * (wn - points[best].monitor_mm) > 0.0:
                best = len(points) - 1
            elif jumping and sgn * (points[best].monitor_mm - wn) > nominal:
                b = points[best]
                if not jump_from(best, "snap-back"):  # a snap-back that does not come back within a nominal step
                    return stopped(
                        Outcome.JUMP_FAILED,
                        f"jump across the snap-back at end displacement {b.monitor_mm - w0:.4f} mm "
                        f"(load factor {b.load_factor:.4g}) found no stable state",
                    )
        return stopped(
            Outcome.MAX_INCREMENTS,
            f"arc-length path did not reach the target end displacement {target_mm:.4f} mm within "
            f"{opts.increment_limit} increments (reached {points[-1].monitor_mm - w0:.4f} mm)",
        )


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
    on_point: Callable[[object], None] | None = None,
) -> ArcLengthResult:
    """Trace the path of an axial end force on the top facet centre by MGDCM up to ``stretch_mm``.

    Loading as Note S4 (:mod:`.supports`) with the top centre's axial dof free: the load factor is
    the end force (N, tension positive), the end displacement an unknown; ``twist`` free or locked.
    The relaxed free state is row 0; ``stretch_mm`` of each Increment is the traced end
    displacement and ``force_N`` the load factor. A path that stops keeps its converged points
    (``result.path.outcome`` says why); ``on_point`` gets each retained point's
    :class:`~origami_spring.solver.result.PathPoint` after the trace.
    """
    opts = ArcLengthOptions() if options is None else options
    check_stretch(model, stretch_mm)
    t_begin = time.perf_counter()
    sopts = opts.solver_options()
    problem = PathProblem(model, sopts)
    x_free, effort, failure = _relax(problem, None)
    if failure is None and problem.contact is not None:
        x_free, effort, failure = _settle_contact(problem, x_free, effort)
    sup = supports(model, x_free, opts.twist, axial_free=True)
    sup_fixed = supports(model, x_free, opts.twist)
    pd = 3 * model.top_centre + 2
    z_free = float(x_free.reshape(-1)[pd])
    e_full = np.zeros(model.n_dofs)
    e_full[pd] = 1.0
    p = sup.reduce(e_full)  # unit axial force on the top centre; also the end-displacement functional
    jump_effort = [_Effort()]
    rec = _Recorder(model, x_free, opts.twist, sopts.check_contact, None)

    def path(its: int, cuts: int, outcome: Outcome, message: str) -> PathResult:
        e = jump_effort[0]
        timing = Timing(e.assembly_s + effort.assembly_s, e.solve_s + effort.solve_s, time.perf_counter() - t_begin)
        incs = rec.finish() if rec.increments else ()
        return PathResult(
            model, sopts, incs, x_free, effort.iterations, cuts, its + e.iterations, timing, outcome, message
        )

    if failure is not None:
        return ArcLengthResult(path(0, 0, Outcome.RELAX_FAILED, failure), opts, (), False)

    def to_x(q: FloatArray) -> FloatArray:
        return np.asarray(x_free + sup.expand(q).reshape(x_free.shape))

    def system(q: FloatArray) -> tuple[FloatArray, sp.csr_matrix]:
        t0 = time.perf_counter()
        s = problem.stage(sup).assembler.system(to_x(q))
        e = jump_effort[0]
        jump_effort[0] = _Effort(e.iterations, e.assembly_s + time.perf_counter() - t0, e.solve_s)
        return s.residual, s.tangent

    long_newton = sopts.newton(SNAP_ITERATION_FACTOR * sopts.max_iterations)
    newton = sopts.newton()

    def jump_solver(q: FloatArray, w: float) -> tuple[FloatArray, float] | None:
        """Displacement control's energy-minimising Newton at end displacement w (long budget)."""
        x_start = to_x(q)
        x = x_start.copy()
        x.reshape(-1)[pd] = z_free + w
        margin = 2.0 * abs(w - float(p @ q))
        problem.refresh(x_start, x_start, margin)
        res = long_newton.solve(problem.stage(sup_fixed), x)
        jump_effort[0] = jump_effort[0].add(res)
        for _ in range(CONTACT_REFRESHES):  # a contact the jump moved into: solve again with it
            if not (res.converged and problem.refresh(res.x, x_start, margin)):
                break
            res = newton.solve(problem.stage(sup_fixed), res.x)
            jump_effort[0] = jump_effort[0].add(res)
        if not res.converged:
            return None
        q_new = sup.reduce((res.x - x_free).reshape(-1))  # the basis columns are orthonormal
        return q_new, float(problem.stage(sup).assembler.full_gradient(res.x)[pd])

    last_move = [0.0]  # largest node displacement of the last converged increment, mm

    def before_increment(q: FloatArray, step_mm: float) -> None:
        """Contact: rebuild the active set at the converged state (margin: twice the expected move)."""
        x = to_x(q)
        problem.refresh(x, x, 2.0 * max(step_mm, last_move[0]))

    def after_increment(q_new: FloatArray, q_old: FloatArray) -> bool:
        """Contact: rebuild at the new state; True (repeat) when a new pair already carries energy."""
        x_new, x_old = to_x(q_new), to_x(q_old)
        move = float(np.abs(x_new - x_old).max())
        last_move[0] = move
        return problem.refresh(x_new, x_old, 2.0 * move)

    terms_at: dict[int, tuple[object, ...]] = {}  # id(point) -> the terms (active set) it converged with

    def point(pt: ArcLengthPoint) -> None:
        terms_at[id(pt)] = problem.terms()

    rec.record(problem.stage(sup).assembler, x_free, 0.0, effort.iterations, 0.0)

    def build(points: tuple[ArcLengthPoint, ...]) -> None:
        for pt in points[1:]:
            asm = Assembler.for_evaluation(terms_at[id(pt)], sup)  # type: ignore[arg-type]
            x = to_x(pt.q)
            rec.record(asm, x, float(x.reshape(-1)[pd] - z_free), pt.iterations, pt.residual_N)

    contact = problem.contact is not None
    trace = MGDCM(p, p, opts).trace(
        system,
        np.zeros(sup.n_free),
        stretch_mm,
        jump_solver=jump_solver,
        on_point=point,
        before_increment=before_increment if contact else None,
        after_increment=after_increment if contact else None,
    )
    build(trace.points)
    message = f"{model.design.name}: {trace.message}" if trace.message else ""
    result = path(trace.iterations, trace.cuts, trace.outcome, message)
    _replay(result, on_point)
    return ArcLengthResult(result, opts, trace.jumps, trace.landed)


def _replay(result: PathResult, on_point: Callable[[object], None] | None) -> None:
    if on_point is None:
        return
    from origami_spring.solver.result import PathPoint

    for inc in result.increments:
        on_point(PathPoint(inc.step, inc.stretch_mm, inc.force_N, inc.twist_rad, inc.energy.total_mJ, inc.x))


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
