"""Path following: the relaxed start, displacement control, and the one ``trace`` that owns the loop.

A :class:`PathProblem` is the model with its energy terms (bars, fold hinges, bending hinges, and
the contact active set when contact is on). :func:`relax` ramps the rest lengths from the lattice's
to the flat pattern's (the lattice facets are not flat, ERRATA 7) with the top end axially free.
:func:`trace` then follows a control method from the relaxed free state and owns everything the
methods share: step adaptation (cut in half after a failed increment, grown by 1.5 after an easy
one, never above the nominal step), contact refresh (the active set is rebuilt before each
increment and after a converged one, which is repeated when a new pair already carries energy),
recording (:class:`~origami_spring.solver.result.Increment`), the ``on_point`` callback and the
``cancel`` hook (checked between Newton iterations: outcome ``cancelled``, converged part kept).

:class:`DisplacementControl` is the predictor/corrector of a prescribed end displacement: the
predictor extrapolates the last converged increment (secant in the end displacement, which
follows the branch as the increments are adapted), the corrector is the energy-minimising Newton
of :mod:`.newton` with the top centre's axial dof held. Increments that fail are cut; the last
attempt at the minimum size is a long regularised Newton from the last state (a snap-through
settles on the next stable branch, as under a testing machine's crosshead). The outcome of a path
that stops there names the reason the last Newton solve gave (:class:`~.result.Outcome`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.solver import kernels
from origami_spring.solver.assembly import Assembler
from origami_spring.solver.contact import (
    CONTACT_REFRESHES,
    ActiveSet,
    ContactGeometry,
    ContactLaw,
    interpenetrations,
    rebuild,
)
from origami_spring.solver.elements import BarSet
from origami_spring.solver.model import SpringModel, check_model
from origami_spring.solver.newton import Cancel, Newton, NewtonResult, Stage
from origami_spring.solver.options import RELAX_MAX_ITERATIONS, SNAP_ITERATION_FACTOR, SolverOptions
from origami_spring.solver.result import (
    Increment,
    Outcome,
    PathConvergenceError,
    PathPoint,
    PathResult,
    Timing,
)
from origami_spring.solver.supports import Supports, supports
from origami_spring.solver.terms import BarTerm, EnergyTerm, model_terms

__all__ = [
    "DisplacementControl",
    "PathProblem",
    "check_stretch",
    "relax",
    "simulate",
    "stretch",
    "stretch_to",
    "trace",
]

FloatArray = NDArray[np.float64]
OnPoint = Callable[[PathPoint], None]
#: Newton statuses that map to a path outcome of their own when an increment fails at the minimum size.
_STATUS_OUTCOME = {
    "line_search_failed": Outcome.LINE_SEARCH_FAILED,
    "linear_solve_failed": Outcome.LINEAR_SOLVE_FAILED,
    "cancelled": Outcome.CANCELLED,
}


@dataclass(frozen=True)
class _Effort:
    iterations: int = 0
    assembly_s: float = 0.0
    solve_s: float = 0.0

    def add(self, r: NewtonResult) -> _Effort:
        return _Effort(self.iterations + r.iterations, self.assembly_s + r.assembly_s, self.solve_s + r.solve_s)


class PathProblem:
    """The model, its structural terms and (with contact) the active contact set.

    The contact set is the only state that changes along a path: :meth:`refresh` replaces it by the
    value :func:`.contact.rebuild` returns and says whether a new pair already carries energy;
    :meth:`stage` gives the assembler of the current terms under given supports (rebuilt only when
    the terms' dofs change). Contact is on with ``options.contact`` and always for the ``ends`` tie
    (the interleave of its ribbons is held by contact alone; by default with the log barrier,
    ``options.contact_law``); with ``options.friction_mu`` > 0 a
    friction term anchored at the last converged state follows the node-triangle pairs
    (:mod:`.friction`).
    """

    def __init__(self, model: SpringModel, options: SolverOptions) -> None:
        self.model = model
        self.options = options
        self.structural: tuple[EnergyTerm, ...] = model_terms(model)
        self.contact: ContactGeometry | None = None
        if options.contact or model.tie == "ends":
            law = ContactLaw.for_model(model)
            if options.contact_distance_mm is not None:
                law = replace(law, d0_mm=options.contact_distance_mm)
            if options.contact_law == "barrier" or (options.contact_law == "auto" and model.tie == "ends"):
                law = replace(law, barrier=True)
            self.contact = ContactGeometry.of(model, law, edges=options.contact_edges)
        elif options.friction_mu > 0.0:
            raise invalid("friction_mu", options.friction_mu, "0 unless contact is on (contact=True or tie 'ends')")
        self.active = ActiveSet()
        self._contact_terms: tuple[EnergyTerm, ...] = (
            () if self.contact is None else self.active.terms(self.contact.law)
        )
        self._stages: dict[int, Stage] = {}

    def terms(self, bars: BarTerm | None = None) -> tuple[EnergyTerm, ...]:
        base = self.structural if bars is None else (bars, *self.structural[1:])
        return (*base, *self._contact_terms)

    def stage(self, sup: Supports, bars: BarTerm | None = None) -> Stage:
        """Assembler + linear-solver analysis of the current terms under ``sup``."""
        terms = self.terms(bars)
        key = id(sup)
        old = self._stages.get(key)
        if (
            old is not None
            and old.assembler.supports is sup
            and len(old.assembler.terms) == len(terms)
            and all(a is b for a, b in zip(old.assembler.terms, terms, strict=True))
        ):
            return old  # the same term objects: nothing to rebuild
        if old is not None and old.assembler.supports is sup:
            stage = old.with_assembler(old.assembler.with_terms(terms))
        else:
            stage = Stage.of(Assembler.build(terms, sup), self.options.newton().linear_solver)
        self._stages[key] = stage
        return stage

    def refresh(self, x: FloatArray, x_side: FloatArray, margin_mm: float) -> bool:
        """Rebuild the contact active set at ``x`` (sides of new pairs, friction anchors from ``x_side``,
        the last converged state); True when a new pair already carries energy. False without contact."""
        if self.contact is None:
            return False
        self.active, moved = rebuild(self.contact, self.active, x, x_side, margin_mm)
        terms: tuple[EnergyTerm, ...] = self.active.terms(self.contact.law)
        if self.options.friction_mu > 0.0:
            from origami_spring.solver.friction import friction_term

            terms = (*terms, friction_term(self.active.nodes, self.contact.law, x_side, self.options.friction_mu))
        self._contact_terms = terms
        return moved

    @property
    def contact_margin_mm(self) -> float:
        return 0.0 if self.contact is None else self.contact.law.d0_mm


def _solve_with_refresh(
    problem: PathProblem,
    sup: Supports,
    newton: Newton,
    x_start: FloatArray,
    x_side: FloatArray,
    margin_mm: float,
    effort: _Effort,
    cancel: Cancel | None,
    bars: BarTerm | None = None,
) -> tuple[NewtonResult, _Effort]:
    """Newton at the current active set, repeated (at most CONTACT_REFRESHES times) when the rebuilt set
    has a new pair with energy."""
    res = newton.solve(problem.stage(sup, bars), x_start, cancel)
    effort = effort.add(res)
    for _ in range(CONTACT_REFRESHES):
        if not (res.converged and problem.refresh(res.x, x_side, margin_mm)):
            break
        res = newton.solve(problem.stage(sup, bars), res.x, cancel)
        effort = effort.add(res)
    return res, effort


def relax(
    model: SpringModel,
    options: SolverOptions | None = None,
    *,
    problem: PathProblem | None = None,
    cancel: Cancel | None = None,
) -> tuple[FloatArray, int]:
    """Relax the lattice start to equilibrium with the flat rest lengths (module docstring).

    Returns the relaxed coordinates (N, 3) mm and the Newton iterations used; raises
    :class:`PathConvergenceError` (``partial`` None, outcome relax_failed in :func:`simulate`).
    """
    opts = SolverOptions() if options is None else options
    x, effort, status = _relax(problem or PathProblem(model, opts), cancel)
    if status is not None:
        raise PathConvergenceError(status, None)
    return x, effort.iterations


def _relax(problem: PathProblem, cancel: Cancel | None) -> tuple[FloatArray, _Effort, str | None]:
    model, opts = problem.model, problem.options
    newton = opts.newton(max(opts.max_iterations, RELAX_MAX_ITERATIONS))
    sup = supports(model, model.x0, "free", axial_free=True)  # the free state carries no torque
    bars0 = problem.structural[0]
    assert isinstance(bars0, BarTerm)
    lat, flat = model.lattice_length_mm, model.bars.rest_length_mm
    s, ds, x, effort = 0.0, 1.0 / opts.relax_steps, model.x0.copy(), _Effort()
    ds_min = opts.min_increment_ratio / opts.relax_steps
    while s < 1.0:
        s_new = min(1.0, s + ds)
        bars = bars0.with_rest_lengths(lat + s_new * (flat - lat))
        margin = float(np.abs(flat - lat).max()) * ds + problem.contact_margin_mm
        problem.refresh(x, x, margin)
        res, effort = _solve_with_refresh(problem, sup, newton, x, x, margin, effort, cancel, bars)
        if res.status == "cancelled":
            return x, effort, "cancelled"
        if res.converged:
            s, x = s_new, res.x
            ds = min(2.0 * ds, 1.0)
        else:
            ds *= 0.5
            if ds < ds_min:
                return (
                    x,
                    effort,
                    (
                        f"relaxing the start of {model.design.name} failed at rest-length ramp {s:.4f}: "
                        f"{res.status}, residual {res.residual_N:.3g} N after {res.iterations} iterations"
                    ),
                )
    # the ramp may end on an unstable (saddle) equilibrium: push along a negative mode and settle
    stage = problem.stage(sup)
    for _ in range(5):
        k = stage.assembler.system(x).tangent
        f = stage.factor(k)
        if f is not None and f.negative_pivots == 0:
            break
        mode_q = _lowest_mode(k)
        if mode_q is None:
            break
        mode = sup.expand(mode_q).reshape(x.shape)
        res = newton.solve(stage, x + 0.5 * mode / np.abs(mode).max(), cancel)
        effort = effort.add(res)
        if not res.converged:
            break
        x = res.x
    return x, effort, None


def _settle_contact(
    problem: PathProblem, x_free: FloatArray, effort: _Effort
) -> tuple[FloatArray, _Effort, str | None]:
    """Re-settle the relaxed free state with the penalty contact on (top axially free)."""
    opts = problem.options
    sup_free = supports(problem.model, x_free, "free", axial_free=True)
    problem.refresh(x_free, x_free, problem.contact_margin_mm)
    res = opts.newton(max(opts.max_iterations, RELAX_MAX_ITERATIONS)).solve(problem.stage(sup_free), x_free)
    effort = effort.add(res)
    if not res.converged:
        return (
            x_free,
            effort,
            f"settling the free state of {problem.model.design.name} with contact failed: {res.status}",
        )
    return res.x, effort, None


#: Largest reduced system whose lowest mode is found densely after relaxing (Lanczos above).
STABILITY_CHECK_MAX_DOFS: int = 2500


def _lowest_mode(k: sp.csr_matrix) -> FloatArray | None:
    """The eigenvector (n,) of the smallest eigenvalue of the reduced tangent (dense below
    :data:`STABILITY_CHECK_MAX_DOFS`, Lanczos above), or None when Lanczos does not converge."""
    import scipy.sparse.linalg as spla

    n = k.shape[0]
    if n <= STABILITY_CHECK_MAX_DOFS:
        _, vecs = np.linalg.eigh(k.toarray())
        return np.asarray(vecs[:, 0])
    try:
        _, vecs = spla.eigsh(k, k=1, which="SA", tol=1e-6, maxiter=5000)
    except spla.ArpackNoConvergence:
        return None
    return np.asarray(vecs[:, 0])


def negative_pivots(k: sp.csr_matrix) -> int:
    """Negative eigenvalues of a symmetric matrix (Sylvester's law of inertia, via :mod:`.linear`)."""
    from origami_spring.solver.linear import SparseLU

    m = sp.csr_matrix(k)
    f = SparseLU().factor(m, None)
    if f is not None:
        return f.negative_pivots
    vals = np.linalg.eigvalsh(m.toarray())
    return int(np.count_nonzero(vals < -1e-9 * np.abs(vals).max()))


def _twist(model: SpringModel, x: FloatArray, x_ref: FloatArray) -> float:
    """Mean rotation about the axis of the top facet's vertices about its centre, rad."""
    top = model.facet_nodes[-1]
    c, c0 = x[model.top_centre], x_ref[model.top_centre]
    a = x[top] - c
    b = x_ref[top] - c0
    za = a[:, 0] + 1j * a[:, 1]
    zb = b[:, 0] + 1j * b[:, 1]
    return float(np.angle(np.sum(za * np.conj(zb) / np.abs(zb) ** 2)))


class _Recorder:
    """Builds the Increment records and calls ``on_point`` (one per converged point)."""

    def __init__(self, model: SpringModel, x_free: FloatArray, twist: str, check: bool, on_point: OnPoint | None):
        self.model, self.x_free, self.twist, self.check, self.on_point = model, x_free, twist, check, on_point
        self.angles = np.empty(model.hinges.nodes.shape[0])
        kernels.dihedral_kernel(np.ascontiguousarray(x_free), model.hinges.nodes, self.angles)
        self.unwrapped = self.angles.copy()
        self.increments: list[Increment] = []

    def record(self, asm: Assembler, x: FloatArray, stretch_mm: float, iterations: int, residual: float) -> None:
        model = self.model
        theta = np.empty_like(self.angles)
        kernels.dihedral_kernel(np.ascontiguousarray(x), model.hinges.nodes, theta)
        self.unwrapped = self.unwrapped + np.angle(np.exp(1j * (theta - np.mod(self.unwrapped, 2 * np.pi))))
        energy, g_full = asm.energy_parts_and_gradient(x)
        g = g_full.reshape(-1, 3)
        force = float(g[model.top_centre, 2])
        torque = 0.0
        if self.twist == "locked":
            p = model.top_anchor
            torque = float(np.cross(x[p] - x[model.top_centre], g[p])[2])
        lengths = np.linalg.norm(x[model.bars.nodes[:, 1]] - x[model.bars.nodes[:, 0]], axis=1)
        strain = float(np.abs(lengths / model.bars.rest_length_mm - 1.0).max())
        prev = self.increments[-1].twist_rad if self.increments else 0.0
        tw = _twist(model, x, self.x_free)
        tw = prev + float(np.angle(np.exp(1j * (tw - prev))))  # unwrap
        first = not self.increments
        inc = Increment(
            step=len(self.increments),
            stretch_mm=stretch_mm,
            length_mm=float(x[model.top_centre, 2] - x[model.bottom_centre, 2]),
            twist_rad=tw,
            force_N=force,
            torque_Nmm=torque,
            energy=energy,
            iterations=iterations,
            residual_N=residual,
            converged=True,
            interpenetrations=interpenetrations(model, x).count if (self.check or first) else -1,
            max_strain=strain,
            x=x,
            hinge_pass_through=int(np.count_nonzero((self.unwrapped <= 0.0) | (self.unwrapped >= 2.0 * np.pi))),
        )
        self.increments.append(inc)
        if self.on_point is not None:
            self.on_point(PathPoint(inc.step, stretch_mm, force, tw, energy.total_mJ, x))

    def finish(self) -> tuple[Increment, ...]:
        """The records, the last one checked for interpenetration (when not every row was)."""
        incs = list(self.increments)
        last = incs[-1]
        if last.interpenetrations < 0:
            incs[-1] = replace(last, interpenetrations=interpenetrations(self.model, last.x).count)
        return tuple(incs)


@dataclass(frozen=True)
class DisplacementControl:
    """Prescribed end displacement (module docstring): predictor and corrector of one increment.

    Attributes
    ----------
    targets : tuple of float, end displacements to reach in turn (out, or out and back), mm.
    """

    targets: tuple[float, ...]

    def predict(self, x: FloatArray, x_prev: FloatArray | None, dw_prev: float, dw: float) -> FloatArray:
        """Secant extrapolation of the last increment to the step ``dw`` (the prescribed dof set by the caller)."""
        if x_prev is None or dw_prev == 0.0:
            return x.copy()
        return np.asarray(x + (x - x_prev) * (dw / dw_prev))


def trace(
    problem: PathProblem,
    control: DisplacementControl,
    *,
    on_point: OnPoint | None = None,
    cancel: Cancel | None = None,
) -> PathResult:
    """Follow ``control`` from the relaxed free state (module docstring); never raises for a path that
    stops: the result's ``outcome`` says why and its increments are the converged part."""
    model, opts = problem.model, problem.options
    t_begin = time.perf_counter()
    x_free, effort_relax, failure = _relax(problem, cancel)
    newton = opts.newton()
    long_newton = opts.newton(SNAP_ITERATION_FACTOR * opts.max_iterations)
    sup = supports(model, x_free, opts.twist)
    rec = _Recorder(model, x_free, opts.twist, opts.check_contact, on_point)
    effort = _Effort()
    cuts = 0

    def result(outcome: Outcome, message: str) -> PathResult:
        timing = Timing(
            effort.assembly_s + effort_relax.assembly_s,
            effort.solve_s + effort_relax.solve_s,
            time.perf_counter() - t_begin,
        )
        incs = rec.finish() if rec.increments else ()
        return PathResult(
            model, opts, incs, x_free, effort_relax.iterations, cuts, effort.iterations, timing, outcome, message
        )

    if failure is not None:
        outcome = Outcome.CANCELLED if failure == "cancelled" else Outcome.RELAX_FAILED
        return result(outcome, failure)
    if problem.contact is not None:  # settle the free state with the penalty (top axially free)
        x_free, effort_relax, failure = _settle_contact(problem, x_free, effort_relax)
        if failure is not None:
            return result(Outcome.RELAX_FAILED, failure)
        sup = supports(model, x_free, opts.twist)
        rec = _Recorder(model, x_free, opts.twist, opts.check_contact, on_point)
    pd = sup.prescribed_dof
    assert pd is not None
    z_free = float(x_free.reshape(-1)[pd])
    rec.record(problem.stage(sup).assembler, x_free, 0.0, effort_relax.iterations, 0.0)
    w, x, x_prev, dw_prev = 0.0, x_free.copy(), None, 0.0
    scale = max(abs(t) for t in control.targets)
    w_start = 0.0
    for target in control.targets:
        nominal = (target - w_start) / opts.steps
        w_start = target
        dw = nominal
        while abs(target - w) > scale * 1e-12:
            if cancel is not None and cancel.is_set():
                return result(Outcome.CANCELLED, "cancelled")
            dw = math.copysign(min(abs(dw), abs(target - w)), target - w)
            margin = 2.0 * abs(dw)
            problem.refresh(x, x, margin)  # active set from the broad phase at the last state
            guess = control.predict(x, x_prev, dw_prev, dw)
            guess.reshape(-1)[pd] = z_free + w + dw
            res, effort = _solve_with_refresh(problem, sup, newton, guess, x, margin, effort, cancel)
            if not res.converged and res.status != "cancelled" and x_prev is not None:
                guess = x.copy()  # retry without the extrapolated predictor
                guess.reshape(-1)[pd] = z_free + w + dw
                res, effort = _solve_with_refresh(problem, sup, newton, guess, x, margin, effort, cancel)
            last_chance = abs(dw) * 0.5 < abs(nominal) * opts.min_increment_ratio
            if not res.converged and res.status != "cancelled" and last_chance:
                guess = x.copy()  # a long regularised iteration lets a snap-through settle
                guess.reshape(-1)[pd] = z_free + w + dw
                res, effort = _solve_with_refresh(problem, sup, long_newton, guess, x, margin, effort, cancel)
            if res.status == "cancelled":
                return result(Outcome.CANCELLED, "cancelled")
            if not res.converged:
                cuts += 1
                dw *= 0.5
                if abs(dw) < abs(nominal) * opts.min_increment_ratio:
                    outcome = _STATUS_OUTCOME.get(res.status, Outcome.MIN_INCREMENT)
                    return result(
                        outcome,
                        f"{model.design.name}: increment at {w:.4f} mm of {target:.4f} mm did not converge "
                        f"({res.status}, residual {res.residual_N:.3g} N) even at the minimum increment "
                        f"{abs(dw) * 2:.3g} mm; {len(rec.increments)} converged increments kept",
                    )
                continue
            x_prev, dw_prev = x, dw
            x, w = res.x, w + dw
            rec.record(problem.stage(sup).assembler, x, w, res.iterations, res.residual_N)
            if res.iterations <= 4:
                dw = math.copysign(min(abs(dw) * 1.5, abs(nominal)), target - w)
    return result(Outcome.COMPLETED, "")


def check_stretch(model: SpringModel, stretch_mm: float) -> None:
    """Validate an end displacement: finite, non-zero, |stretch| <= l_f (the unfolded ribbon), mm."""
    if not isinstance(stretch_mm, int | float) or not math.isfinite(stretch_mm) or stretch_mm == 0.0:
        raise invalid("stretch", stretch_mm, "a finite non-zero displacement, mm")
    limit = model.design.l_f_mm
    if abs(stretch_mm) > limit:
        raise invalid(
            "stretch", stretch_mm, f"|stretch| at most the unfolded ribbon length l_f = {limit:.1f} mm (full extension)"
        )


def simulate(
    model: SpringModel,
    stretch_mm: float,
    options: SolverOptions | None = None,
    *,
    back: bool = False,
    on_point: OnPoint | None = None,
    cancel: Cancel | None = None,
) -> PathResult:
    """Trace the path under displacement control from the relaxed free state to ``stretch_mm``.

    Parameters
    ----------
    model : SpringModel
    stretch_mm : float, axial displacement of the top centre (negative compresses), mm.
    options : SolverOptions
    back : after reaching ``stretch_mm``, unload back to the free state (``steps`` nominal
        increments each way; the increments run out and back, so hysteresis shows in the force).
    on_point : called with a :class:`PathPoint` after each converged point (row 0 included).
    cancel : ``is_set() -> bool`` checked between Newton iterations (outcome ``cancelled``).

    Returns
    -------
    PathResult; ``outcome`` is ``completed`` for the full path, else the converged part is kept.
    Bad input raises :class:`~origami_spring.errors.InvalidParameterError`.
    """
    check_model(model)
    opts = SolverOptions() if options is None else options
    if not isinstance(opts, SolverOptions):
        raise invalid("options", type(opts).__name__, "a SolverOptions")
    check_stretch(model, stretch_mm)
    targets = (float(stretch_mm), 0.0) if back else (float(stretch_mm),)
    return trace(PathProblem(model, opts), DisplacementControl(targets), on_point=on_point, cancel=cancel)


def stretch(
    model: SpringModel,
    stretch_mm: float,
    options: SolverOptions | None = None,
    *,
    progress: Callable[[float], None] | None = None,
    back: bool = False,
    on_point: OnPoint | None = None,
    cancel: Cancel | None = None,
) -> PathResult:
    """:func:`simulate` for callers of the previous release: ``progress`` gets the fraction done and a
    path that does not complete raises :class:`PathConvergenceError` with ``partial`` set."""
    check_model(model)
    travel = abs(stretch_mm) * (2.0 if back else 1.0)
    done = [0.0, 0.0]  # travelled, last stretch

    def point(p: PathPoint) -> None:
        if p.index > 0:
            done[0] += abs(p.stretch_mm - done[1])
        done[1] = p.stretch_mm
        if progress is not None and p.index > 0 and travel > 0:
            progress(min(done[0] / travel, 1.0))
        if on_point is not None:
            on_point(p)

    r = simulate(model, stretch_mm, options, back=back, on_point=point, cancel=cancel)
    if not r.complete:
        raise PathConvergenceError(r.message or r.outcome.value, r if r.increments else None)
    return r


def stretch_to(model: SpringModel, z_target: float, options: SolverOptions | None = None) -> PathResult:
    """Stretch from the free state to the paper extension ratio ``z_target`` (Eq. 5, paper lambda;
    :meth:`Design.stretch_mm`). The converged part is returned when the path stops (see ``outcome``)."""
    return simulate(model, model.design.stretch_mm(z_target, model.z0, "paper"), options)


def with_bars(bars: BarSet) -> BarTerm:
    """The bar term of a BarSet (for callers that ramp rest lengths)."""
    return BarTerm.of(bars)
