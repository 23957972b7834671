"""Path following: the relaxed start, displacement control, and the one ``trace`` that owns the loop.

A :class:`PathProblem` is the model with its energy terms (bars, fold hinges, bending hinges, and
the contact active set when contact is on). :func:`relax` ramps the rest lengths from the lattice's
to the flat pattern's (the lattice facets are not flat, ERRATA 7) with the top end axially free.
:func:`trace` then follows a control method (:class:`Control`: :class:`DisplacementControl`
here, :class:`~.arclength.MGDCM`) from the relaxed free state and owns what the methods share (its
loop :func:`follow`: ``cancel``, the contact refresh, recording, ``on_point``); the method predicts,
corrects, adapts its step and lands on its target.

:class:`DisplacementControl` is the predictor/corrector of a prescribed end displacement: the
predictor extrapolates the last converged points of the leg (quadratic in the end displacement, from the
path tangent after a hard increment: the panels rotate, so a secant strains the stiff bars) in cylindrical
coordinates about the axis (a rigid turn of a cell is predicted exactly), the step is
halved after a failed increment and grown by 1.5 after an easy one, never above the nominal step; the
corrector is the energy-minimising Newton of :mod:`.newton` with the top centre's axial dof held.
Increments that fail are cut; the last attempt at the minimum size is a long regularised Newton from the
last state (a snap-through settles on the next stable branch, as under a testing machine's crosshead),
and where that fails too, the same at the nominal increment (the path folds back just past the last point).
The outcome of a path that stops there names the reason the last Newton solve gave (:class:`~.result.Outcome`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Protocol

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.solver import kernels
from origami_spring.solver.assembly import Assembler, Evaluation, System
from origami_spring.solver.contact import (
    CONTACT_REFRESHES,
    TANGENT_SKIN_RATIO,
    ActiveSet,
    ContactGeometry,
    ContactLaw,
    interpenetrations,
    rebuild,
)
from origami_spring.solver.contact.terms import EdgeEdgeTerm, NodeTriangleTerm
from origami_spring.solver.linear import Factor, Pattern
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
    "Advance",
    "Control",
    "DisplacementControl",
    "PathProblem",
    "Point",
    "Run",
    "StageProblem",
    "check_compression",
    "check_stretch",
    "follow",
    "refreshed",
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


#: Converged points of a leg the predictor extrapolates through (3: quadratic in the end displacement).
PREDICTOR_POINTS: int = 3
#: After an increment of at most this many Newton iterations the free Lagrange predictor is used; after a
#: harder one (or with fewer points) the path tangent (one more linear solve, counted as an iteration).
EASY_ITERATIONS: int = 3
#: The attempts after a failed one at the same point get max_iterations // this (and no second start).
CUT_BUDGET_DIVISOR: int = 3


@dataclass(frozen=True)
class _Effort:
    iterations: int = 0
    assembly_s: float = 0.0
    solve_s: float = 0.0

    def add(self, r: NewtonResult) -> _Effort:
        return self.plus(r.iterations, r.assembly_s, r.solve_s)

    def plus(self, iterations: int = 0, assembly_s: float = 0.0, solve_s: float = 0.0) -> _Effort:
        return _Effort(self.iterations + iterations, self.assembly_s + assembly_s, self.solve_s + solve_s)


class PathProblem:
    """The model, its structural terms and (with contact) the active contact set.

    The contact set is the only state that changes along a path: :meth:`refresh` replaces it by the
    value :func:`.contact.rebuild` returns and says whether a new pair already carries energy;
    :meth:`stage` gives the assembler of the current terms under given supports (rebuilt only when
    the terms' dofs change). The tangent pattern holds the pairs near contact only
    (:meth:`.ActiveSet.split`, within d0 + :data:`.TANGENT_SKIN_RATIO` d0); the others add energy and
    gradient, and :meth:`newton_solve` moves one into the pattern as soon as it has energy at an iterate.
    Contact is on with ``options.contact`` and always for the ``ends`` tie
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
        # the pairs of the active set in the tangent pattern (ActiveSet.split), the terms of the others
        # and their indices in the set; the friction term (friction_mu > 0)
        empty = np.zeros(0, dtype=bool)
        self._tangent: tuple[NDArray[np.bool_], NDArray[np.bool_]] = (empty, empty)
        self._outside: tuple[tuple[NodeTriangleTerm | EdgeEdgeTerm, NDArray[np.int64]], ...] = ()
        self._friction: tuple[EnergyTerm, ...] = ()
        self._stages: dict[int, Stage] = {}
        #: True: every active pair in the tangent pattern (:func:`trace` sets it False after the start: the
        #: hard regularised solves of the relaxation amplify the round-off of another pattern's ordering).
        self.whole_tangent = True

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

    def passed_through(self, x_ref: FloatArray, x: FloatArray, margin_mm: float) -> bool:
        """With the barrier law: whether a solve on the active set built at ``x_ref`` with ``margin_mm`` (mm)
        reached ``x`` through a pair the set did not hold: a node moved more than half the margin (no pair
        outside the set can be reached otherwise) and ribbons cross at ``x`` where they did not at ``x_ref``
        (:func:`.sliding.ribbon_interpenetrations`). False without contact or with the penalty law, whose
        pairs may be pressed in."""
        if self.contact is None or not self.contact.law.barrier:
            return False
        if 2.0 * float(np.abs(x - x_ref).max()) <= margin_mm:
            return False
        from origami_spring.solver.sliding import ribbon_interpenetrations

        return ribbon_interpenetrations(self.model, x)[0] > ribbon_interpenetrations(self.model, x_ref)[0]

    def refresh(self, x: FloatArray, x_side: FloatArray, margin_mm: float) -> bool:
        """Rebuild the contact active set at ``x`` (sides of new pairs, friction anchors from ``x_side``,
        the last converged state); True when a new pair already carries energy. False without contact.
        A set with the same pairs and sides keeps its term objects (without friction, whose anchors
        move with ``x_side``), so :meth:`stage` reuses the assembler and its analysis."""
        if self.contact is None:
            return False
        previous = self.active
        law = self.contact.law
        self.active, moved = rebuild(self.contact, previous, x, x_side, margin_mm)
        if self.whole_tangent:
            tangent = (np.ones(self.active.nodes.size, dtype=bool), np.ones(self.active.edges.size, dtype=bool))
        else:
            tangent = self.active.split(law, x, TANGENT_SKIN_RATIO * law.d0_mm)
        friction = self.options.friction_mu > 0.0
        if not friction and self.active.same_pairs(previous):
            if all(np.all(old | ~new) for old, new in zip(self._tangent, tangent, strict=True)):
                return moved  # the same pairs, sides and pattern pairs: the stage (pattern, analysis) is kept
        if friction:
            from origami_spring.solver.friction import friction_term

            self._friction = (friction_term(self.active.nodes, law, x_side, self.options.friction_mu),)
        self._split(tangent)
        return moved

    def _split(self, tangent: tuple[NDArray[np.bool_], NDArray[np.bool_]]) -> None:
        """The contact terms of the active set with the pairs ``tangent`` in the pattern (:meth:`.ActiveSet.split`)."""
        assert self.contact is not None
        terms, far = self.active.split_terms(self.contact.law, tangent)
        self._tangent = tangent
        self._outside = ((terms[2], far[0]), (terms[3], far[1]))
        # the terms in the tangent are kept when they hold the same pairs and sides (so are the assembler's
        # pattern and analysis, :meth:`.Assembler.with_terms`); those out of it follow when they hold pairs
        near: tuple[EnergyTerm, ...] = (terms[0], terms[1])
        if len(self._contact_terms) >= 2 and all(map(_same_pairs, self._contact_terms[:2], near)):
            near = self._contact_terms[:2]
        outside = (t for t in terms[2:] if t.pairs.shape[0])
        self._contact_terms = (*near, *outside, *self._friction)

    def widen(self) -> bool:
        """Move the pairs out of the tangent that had energy at their last evaluation into it (new terms,
        so a new pattern at the next :meth:`stage`); True when there were any."""
        if not self.outside_live():
            return False
        tangent = tuple(mask.copy() for mask in self._tangent)
        for mask, (term, far) in zip(tangent, self._outside, strict=True):
            assert term.watch is not None
            mask[far[term.watch.rows]] = True
        self._split((tangent[0], tangent[1]))
        return True

    def outside_live(self) -> bool:
        """True when a pair out of the tangent had energy at the last evaluation of its term."""
        return any(term.watch is not None and term.watch.rows.size > 0 for term, _ in self._outside)

    def stage_at(self, sup: Supports, x: FloatArray, bars: BarTerm | None = None) -> Stage:
        """:meth:`stage` with every pair that has energy at ``x`` (N, 3) mm in the tangent pattern (the pairs
        out of it are evaluated there first and moved in when they have energy): its tangent at ``x`` is exact."""
        for term, _ in self._outside:
            term.evaluate(x, 0)
        self.widen()
        return self.stage(sup, bars)

    def newton_solve(
        self, newton: Newton, sup: Supports, x: FloatArray, cancel: Cancel | None = None, bars: BarTerm | None = None
    ) -> NewtonResult:
        """``newton.solve`` from ``x`` on :meth:`stage_at`, stopped between two iterations when a pair out of
        the tangent pattern has energy at the new iterate and continued from it, with the rest of the
        iteration budget, on the pattern with that pair in it: the iterates are those of one solve on the
        pattern of the whole active set (up to round-off: another pattern orders the factorisation
        differently). ``cancel`` stops it as in :meth:`.Newton.solve`."""
        watching = _Watching(self, cancel)
        parts: list[NewtonResult] = []
        budget = newton.max_iterations
        while True:
            res = replace(newton, max_iterations=budget).solve(self.stage_at(sup, x, bars), x, watching)
            parts.append(res)
            if res.status != "cancelled" or (cancel is not None and cancel.is_set()):
                break
            budget -= res.iterations
            x = res.x
        if len(parts) == 1:
            return res
        return NewtonResult(
            res.x,
            sum(p.iterations for p in parts),
            res.residual_N,
            res.status,
            tuple(r for p in parts for r in p.residuals),
            sum(p.assembly_s for p in parts),
            sum(p.solve_s for p in parts),
            res.evaluation,
        )

    @property
    def contact_margin_mm(self) -> float:
        return 0.0 if self.contact is None else self.contact.law.d0_mm

    def increment_margin_mm(self, x: FloatArray, x_prev: FloatArray | None, dw_prev: float, dw: float) -> float:
        """Margin (mm) of the active set for an increment ``dw`` from ``x``: twice the largest relative
        move of the two sides of a candidate pair within that margin expected in it (the last increment's
        move ``x - x_prev`` scaled by ``|dw / dw_prev|``, along any axis;
        :meth:`.contact.ContactGeometry.increment_margin`), at least d0 and at most ``2 |dw|`` (the bound for
        any motion with the end displacement). A pair the increment brings into contact all the same is
        found by the rebuild after it, which re-solves the increment (:func:`follow`)."""
        full = 2.0 * abs(dw)
        lists = self.active.candidates
        if self.contact is None or lists is None or x_prev is None or dw_prev == 0.0:
            return full
        move = (x - x_prev) * abs(dw / dw_prev)
        return self.contact.increment_margin(lists, x, move, self.contact.law.d0_mm, full)


def _same_pairs(a: EnergyTerm, b: EnergyTerm) -> bool:
    """True when contact terms ``a`` and ``b``, both in the tangent, are of one kind and hold the same pairs with
    the same sides and law."""
    return (
        type(a) is type(b)
        and isinstance(a, NodeTriangleTerm | EdgeEdgeTerm)
        and isinstance(b, NodeTriangleTerm | EdgeEdgeTerm)
        and a.law == b.law
        and a.watch is None
        and b.watch is None
        and np.array_equal(a.pairs, b.pairs)
        and np.array_equal(a.side, b.side)
    )


@dataclass(frozen=True)
class _Watching:
    """The cancel of :meth:`PathProblem.newton_solve`: set when the caller's is, or when a pair out of the
    tangent pattern had energy at the last evaluation (the line search's accepted point, the new iterate)."""

    problem: PathProblem
    cancel: Cancel | None

    def is_set(self) -> bool:
        return (self.cancel is not None and self.cancel.is_set()) or self.problem.outside_live()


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
    budget = max(opts.max_iterations, RELAX_MAX_ITERATIONS)
    newton = opts.newton(budget)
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

        def once(x_start: FloatArray, bars: BarTerm = bars, newton: Newton = newton) -> NewtonResult:
            nonlocal effort
            res = problem.newton_solve(newton, sup, x_start, cancel, bars)
            effort = effort.add(res)
            return res

        res = refreshed(problem, once, x, x, margin)
        if res.status == "cancelled":
            return x, effort, "cancelled"
        if res.converged:
            s, x = s_new, res.x
            ds = min(2.0 * ds, 1.0)
        else:
            ds = 0.5 * (s_new - s)  # halve the step tried (ds may exceed what was left of the ramp)
            if ds < ds_min and newton.max_iterations == budget:
                # last resort, as on the path: the smallest step with SNAP_ITERATION_FACTOR times the budget
                # (a long spring's ramp step moves every cell: IOS-8 with 48 or 64 cells needs ~100 iterations)
                newton = opts.newton(SNAP_ITERATION_FACTOR * budget)
                ds = ds_min
            elif ds < ds_min:
                return (
                    x,
                    effort,
                    (
                        f"relaxing the start of {model.design.name} failed at rest-length ramp {s:.4f}: "
                        f"{res.status}, residual {res.residual_N:.3g} N after {res.iterations} iterations"
                    ),
                )
    # the ramp may end on an unstable (saddle) equilibrium: push along a negative mode and settle
    for _ in range(5):
        stage = problem.stage_at(sup, x)
        system = stage.assembler.system(x)
        f = stage.factor(system.tangent_data)
        if f is not None and f.negative_pivots == 0:
            break
        mode_q = _lowest_mode(system.tangent_data, stage.assembler.pattern, stage.factor)
        if mode_q is None:
            break
        mode = sup.expand(mode_q).reshape(x.shape)
        push = 0.5 * mode / np.abs(mode).max()
        # leave on the side where the pushed state has the lower energy (an eigenvector's sign is arbitrary)
        if stage.assembler.energy(x - push) < stage.assembler.energy(x + push):
            push = -push
        res = problem.newton_solve(newton, sup, x + push, cancel)
        effort = effort.add(res)
        if not res.converged:
            break
        x = res.x
    return x, effort, None


def _settle_contact(
    problem: PathProblem, x_free: FloatArray, effort: _Effort
) -> tuple[FloatArray, _Effort, str | None]:
    """Re-settle the relaxed free state with contact on (top axially free; refreshed as an increment is)."""
    opts = problem.options
    sup_free = supports(problem.model, x_free, "free", axial_free=True)
    newton = opts.newton(max(opts.max_iterations, RELAX_MAX_ITERATIONS))
    margin = problem.contact_margin_mm
    problem.refresh(x_free, x_free, margin)

    def once(x_start: FloatArray) -> NewtonResult:
        nonlocal effort
        res = problem.newton_solve(newton, sup_free, x_start)
        effort = effort.add(res)
        return res

    res = refreshed(problem, once, x_free, x_free, margin)
    if not res.converged:
        return (
            x_free,
            effort,
            f"settling the free state of {problem.model.design.name} with contact failed: {res.status}",
        )
    return res.x, effort, None


#: Largest reduced system whose lowest mode is found densely (LAPACK); shift-invert Lanczos above. At 777
#: dofs (IOS-8, n = 8) the dense solve took 0.16-0.29 s, Lanczos on the envelope factor a few milliseconds.
STABILITY_CHECK_MAX_DOFS: int = 300
#: First shift of :func:`_lowest_mode`: minus this times the largest |diagonal| of the tangent (N/mm).
LOWEST_MODE_SHIFT_RATIO: float = 1e-8


def _lowest_mode(
    k_data: FloatArray, pattern: Pattern, factor: Callable[[FloatArray], Factor | None]
) -> FloatArray | None:
    """The unit eigenvector (n,) of the smallest eigenvalue of the reduced tangent K (n, n) N/mm, given by its
    CSR values ``k_data`` on ``pattern`` (``factor``: the stage's factorisation of values on that pattern), or
    None when it is not found. The sign is fixed by
    the largest component (positive).

    Up to :data:`STABILITY_CHECK_MAX_DOFS` dofs: dense (LAPACK). Above: a shift s below every eigenvalue
    (from -:data:`LOWEST_MODE_SHIFT_RATIO` max |diag|, times 10 while the factorisation of K - s I has a
    negative pivot), then the eigenpair nearest s by shift-invert Lanczos (ARPACK) with that factorisation
    and a fixed start vector: with s below the spectrum that is the smallest one. (Lanczos for the smallest
    algebraic eigenvalue without a shift took 23 s at 3081 dofs: the stiff bars spread the spectrum.)
    Both run on one BLAS thread: the last bits otherwise depend on the machine's thread count, and spinning
    threads on a shared machine made the dense solve up to 8x slower."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        if pattern.n <= STABILITY_CHECK_MAX_DOFS:
            _, vecs = np.linalg.eigh(pattern.matrix(k_data).toarray())
            mode = np.asarray(vecs[:, 0])
        else:
            found = _lanczos_lowest_mode(k_data, pattern, factor)
            if found is None:
                return None
            mode = found
    return mode if mode[np.argmax(np.abs(mode))] > 0.0 else -mode


def _lanczos_lowest_mode(
    k_data: FloatArray, pattern: Pattern, factor: Callable[[FloatArray], Factor | None]
) -> FloatArray | None:
    import scipy.sparse.linalg as spla

    n = pattern.n
    scale = float(np.abs(k_data[pattern.diagonal]).max())
    if not (scale > 0.0 and math.isfinite(scale)):  # no shift scale: nothing to search
        return None
    shift = -LOWEST_MODE_SHIFT_RATIO * scale
    while True:
        f = factor(pattern.shifted(k_data, -shift))
        if f is not None and f.negative_pivots == 0:
            break
        if shift < -scale:
            return None
        shift *= 10.0
    inverse = spla.LinearOperator((n, n), matvec=f.solve, dtype=np.float64)
    try:
        _, vecs = spla.eigsh(
            pattern.matrix(k_data), k=1, sigma=shift, which="LM", v0=np.ones(n), maxiter=5000, OPinv=inverse
        )
    except (spla.ArpackNoConvergence, RuntimeError):
        return None
    return np.asarray(vecs[:, 0])


def negative_pivots(k: sp.csr_matrix) -> int:
    """Negative eigenvalues of a symmetric matrix (Sylvester's law of inertia, via :mod:`.linear`)."""
    from origami_spring.solver.linear import Pattern, SparseLU

    m = sp.csr_matrix(k)
    f = SparseLU().factor(m.data, Pattern.of(m))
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
    """Builds the Increment records and calls ``on_point`` (one per converged point). What ``on_point`` needs
    (force, twist, energy) is computed per point; the bar strains and the hinge pass-through are computed
    over all points at :meth:`finish` (array operations on the stacked states)."""

    def __init__(self, model: SpringModel, x_free: FloatArray, twist: str, check: bool, on_point: OnPoint | None):
        self.model, self.x_free, self.twist, self.check, self.on_point = model, x_free, twist, check, on_point
        self.angles = np.empty(model.hinges.nodes.shape[0])
        kernels.dihedral_kernel(np.ascontiguousarray(x_free), model.hinges.nodes, self.angles)
        self.increments: list[Increment] = []

    def record(
        self,
        asm: Assembler,
        x: FloatArray,
        stretch_mm: float,
        iterations: int,
        residual: float,
        evaluation: Evaluation | None = None,
    ) -> None:
        """The Increment of a converged point (``evaluation``: ``asm``'s at ``x`` when the solve has it); its
        ``max_strain`` and ``hinge_pass_through`` are filled in by :meth:`finish`."""
        model = self.model
        ev = evaluation if evaluation is not None else asm.evaluate(x)
        energy, g_full = ev.parts, ev.full_gradient
        g = g_full.reshape(-1, 3)
        force = float(g[model.top_centre, 2])
        torque = 0.0
        if self.twist == "locked":
            p = model.top_anchor
            arm = x[p] - x[model.top_centre]
            torque = float(arm[0] * g[p, 1] - arm[1] * g[p, 0])  # (arm x g)_z
        prev = self.increments[-1].twist_rad if self.increments else 0.0
        tw = _twist(model, x, self.x_free)
        tw = prev + float(np.angle(np.exp(1j * (tw - prev))))  # unwrap
        first = not self.increments
        inc = Increment(
            step=len(self.increments),
            stretch_mm=stretch_mm,
            length_mm=model.end_length_mm(x),
            twist_rad=tw,
            force_N=force,
            torque_Nmm=torque,
            energy=energy,
            iterations=iterations,
            residual_N=residual,
            converged=True,
            interpenetrations=interpenetrations(model, x).count if (self.check or first) else -1,
            max_strain=math.nan,
            x=x,
        )
        self.increments.append(inc)
        if self.on_point is not None:
            self.on_point(PathPoint(inc.step, stretch_mm, force, tw, energy.total_mJ, x))

    def finish(self) -> tuple[Increment, ...]:
        """The records with their strains and hinge pass-through (:func:`_strains`, :func:`_pass_through`), the
        last one checked for interpenetration (when not every row was)."""
        model = self.model
        xs = [inc.x for inc in self.increments]
        strains = _strains(model, xs)
        passed = _pass_through(model, self.angles, xs)
        incs = [
            replace(inc, max_strain=float(e), hinge_pass_through=int(h))
            for inc, e, h in zip(self.increments, strains, passed, strict=True)
        ]
        last = incs[-1]
        if last.interpenetrations < 0:
            incs[-1] = replace(last, interpenetrations=interpenetrations(model, last.x).count)
        return tuple(incs)


#: States stacked at once by :func:`_strains` (bounds its working memory: 256 x 3 x 8 bytes per bar).
RECORD_CHUNK: int = 256


def _strains(model: SpringModel, xs: list[FloatArray]) -> FloatArray:
    """Largest |bar strain| (L - L0) / L0 of each state (N, 3) mm in ``xs``: (I,)."""
    i, j = model.bars.nodes[:, 0], model.bars.nodes[:, 1]
    out = np.empty(len(xs))
    for c in range(0, len(xs), RECORD_CHUNK):
        x = np.stack(xs[c : c + RECORD_CHUNK])
        d = x[:, j] - x[:, i]
        lengths = np.sqrt(np.add.reduce(d * d, axis=2))
        out[c : c + RECORD_CHUNK] = np.abs(lengths / model.bars.rest_length_mm - 1.0).max(axis=1)
    return out


def _pass_through(model: SpringModel, angles_free: FloatArray, xs: list[FloatArray]) -> NDArray[np.int64]:
    """Hinges whose panels have passed through each other at each state of ``xs`` (I,): the dihedral angle
    (in [0, 2 pi), :func:`.kernels.dihedral_kernel`) followed continuously from ``angles_free`` (its turn
    between consecutive states taken within +-pi) has left (0, 2 pi)."""
    unwrapped = angles_free.copy()
    theta = np.empty_like(angles_free)
    out = np.empty(len(xs), dtype=np.int64)
    for k, x in enumerate(xs):
        kernels.dihedral_kernel(np.ascontiguousarray(x), model.hinges.nodes, theta)
        turn = theta - np.mod(unwrapped, 2 * np.pi)
        unwrapped += np.remainder(turn + np.pi, 2 * np.pi) - np.pi  # turn wrapped to +-pi
        out[k] = np.count_nonzero((unwrapped <= 0.0) | (unwrapped >= 2.0 * np.pi))
    return out


class StageProblem(Protocol):
    """What :func:`follow` needs of a problem: assemblers of its current terms, the Newton solve on them and
    the contact refresh (:class:`PathProblem`; a small structure in a test implements them: without terms
    left out of the tangent, ``stage_at`` is ``stage`` and ``newton_solve`` is ``newton.solve`` on it)."""

    def stage(self, sup: Supports) -> Stage: ...

    def stage_at(self, sup: Supports, x: FloatArray) -> Stage: ...

    def newton_solve(
        self, newton: Newton, sup: Supports, x: FloatArray, cancel: Cancel | None = None
    ) -> NewtonResult: ...

    def refresh(self, x: FloatArray, x_side: FloatArray, margin_mm: float) -> bool: ...

    def passed_through(self, x_ref: FloatArray, x: FloatArray, margin_mm: float) -> bool: ...

    def increment_margin_mm(self, x: FloatArray, x_prev: FloatArray | None, dw_prev: float, dw: float) -> float: ...


@dataclass(frozen=True)
class Point:
    """A converged point of a path, as :func:`follow` keeps it.

    Attributes
    ----------
    x : (N, 3) float, node coordinates, mm.
    stretch_mm : float, end displacement from the start, mm.
    iterations : int, iterations of the increment (Newton or corrector).
    residual_N : float, final max |reduced residual|, N.
    assembler : Assembler of the terms (contact active set) the point converged with (for recording).
    load_N : float, the load factor (end force) of an arc-length point, N; nan under displacement control.
    evaluation : ``assembler``'s :class:`~.assembly.Evaluation` at ``x`` when the solve made it, else None.
    """

    x: FloatArray = field(repr=False)
    stretch_mm: float
    iterations: int
    residual_N: float
    assembler: Assembler = field(repr=False)
    load_N: float = math.nan
    evaluation: Evaluation | None = field(default=None, repr=False)


@dataclass(frozen=True)
class Advance:
    """What a control method hands back to :func:`follow` after an increment (converged or cut).

    Attributes
    ----------
    points : new points, appended in order.
    keep : drop the points from index ``keep`` on first (a jump discards returning points); None keeps all.
    final : points that can no longer be dropped (they go to the recorder and ``on_point``); None: all.
    stop : (outcome, message) ends the path after this advance; None goes on.
    """

    points: tuple[Point, ...] = ()
    keep: int | None = None
    final: int | None = None
    stop: tuple[Outcome, str] | None = None


@dataclass
class Run:
    """The state :func:`follow` shares with a control method.

    Attributes
    ----------
    problem : the terms and contact refresh (:class:`StageProblem`).
    name : what the messages call the structure (the design's name).
    sup : supports with the end dof prescribed (``sup.prescribed_dof``: the monitored end displacement).
    sup_free : the same supports with the end dof free (the arc-length unknown).
    options : SolverOptions (steps, minimum increment ratio, Newton).
    points : converged points so far (point 0 = the start).
    cancel : ``is_set() -> bool`` or None.
    newton, long_newton, cut_newton : the increment's Newton, the last-resort one (SNAP_ITERATION_FACTOR x
        budget) and the one of the attempts after a failed one (budget / CUT_BUDGET_DIVISOR).
    end_dof : the monitored (prescribed) end dof, ``sup.prescribed_dof``.
    end_load : (n_free,) the unit force on it under ``sup_free`` (also the end-displacement functional).
    effort : Newton/corrector iterations and wall time of the path (relaxation excluded).
    cuts : increments cut after a failed attempt.
    """

    problem: StageProblem
    name: str
    sup: Supports
    sup_free: Supports
    options: SolverOptions
    points: list[Point]
    cancel: Cancel | None = None
    newton: Newton = field(init=False)
    long_newton: Newton = field(init=False)
    cut_newton: Newton = field(init=False)
    effort: _Effort = field(default_factory=_Effort)
    cuts: int = 0

    def __post_init__(self) -> None:
        self.newton = self.options.newton()
        self.long_newton = self.options.newton(SNAP_ITERATION_FACTOR * self.options.max_iterations)
        self.cut_newton = self.options.newton(max(1, self.options.max_iterations // CUT_BUDGET_DIVISOR))
        assert self.sup.prescribed_dof is not None
        self.end_dof: int = self.sup.prescribed_dof
        e = np.zeros(self.sup.column.size)
        e[self.end_dof] = 1.0
        self.end_load: FloatArray = self.sup_free.reduce(e)

    @property
    def x(self) -> FloatArray:
        """The last converged state (N, 3) mm."""
        return self.points[-1].x

    def stretch(self, x: FloatArray) -> float:
        """End displacement of ``x`` from the start, mm."""
        return float(x.reshape(-1)[self.end_dof] - self.points[0].x.reshape(-1)[self.end_dof])

    def at_stretch(self, x: FloatArray, w: float) -> FloatArray:
        """A copy of ``x`` with the end dof at end displacement ``w`` mm."""
        out = np.array(x, dtype=np.float64)
        out.reshape(-1)[self.end_dof] = self.points[0].x.reshape(-1)[self.end_dof] + w
        return out

    def point(
        self,
        x: FloatArray,
        w: float,
        iterations: int,
        residual_N: float,
        load_N: float = math.nan,
        evaluation: Evaluation | None = None,
    ) -> Point:
        """A converged point with the assembler of the current terms (and ``evaluation``, the solve's at
        ``x``, when that assembler made it)."""
        asm = self.problem.stage(self.sup).assembler
        if evaluation is not None and not (evaluation.assembler is asm and evaluation.x is x):
            evaluation = None
        return Point(x, w, iterations, residual_N, asm, load_N, evaluation)

    def solve(
        self, newton: Newton, guess: FloatArray, margin_mm: float, x_side: FloatArray | None = None
    ) -> NewtonResult:
        """Newton at the prescribed end displacement from ``guess`` (contact refreshed: :func:`refreshed`)."""

        def once(x: FloatArray) -> NewtonResult:
            res = self.problem.newton_solve(newton, self.sup, x, self.cancel)
            self.effort = self.effort.add(res)
            return res

        side = self.x if x_side is None else x_side
        return refreshed(self.problem, once, guess, side, margin_mm)

    def system(self, x: FloatArray) -> System:
        """The reduced system at ``x`` under the free-end supports (timed as assembly)."""
        t0 = time.perf_counter()
        s = self.problem.stage_at(self.sup_free, x).assembler.system(x)
        self.effort = self.effort.plus(assembly_s=time.perf_counter() - t0)
        return s

    def compliance(self, x: FloatArray) -> FloatArray | None:
        """u = K^-1 p (n_free,) at ``x`` under the free-end supports (p = :attr:`end_load`), or None."""
        return self.linear_solve(self.system(x).tangent_data, self.end_load)

    def tangent(self, x: FloatArray) -> FloatArray | None:
        """The path tangent dx/dw (N, 3) at the equilibrium ``x`` (per mm of end displacement): the
        :meth:`compliance` scaled so the end dof moves by 1; counted as one iteration. None when the solve
        fails or the end does not move."""
        u = self.compliance(x)
        self.effort = self.effort.plus(1)
        if u is None:
            return None
        t = self.sup_free.expand(u).reshape(x.shape)
        c = float(t.reshape(-1)[self.end_dof])
        return np.asarray(t / c) if c != 0.0 and math.isfinite(c) else None

    def linear_solve(self, k_data: FloatArray, rhs: FloatArray) -> FloatArray | None:
        """k y = rhs (k: the CSR values ``k_data`` of a free-end tangent, :attr:`.System.tangent_data`; the
        free-end supports' linear solver, checked), timed as solve; None when it fails."""
        t0 = time.perf_counter()
        y = self.problem.stage(self.sup_free).solve(k_data, rhs)
        self.effort = self.effort.plus(solve_s=time.perf_counter() - t0)
        return None if y is None or not np.all(np.isfinite(y)) else y


def refreshed(
    problem: StageProblem,
    solve: Callable[[FloatArray], NewtonResult],
    start: FloatArray,
    x_side: FloatArray,
    margin_mm: float,
) -> NewtonResult:
    """``solve(start)``, then solved again from its converged state (at most CONTACT_REFRESHES times)
    while the contact set rebuilt there has a new pair that already carries energy.

    ``x_side`` is the state the set was built at (with ``margin_mm``, mm). A solve can move nodes further than
    the margin, past pairs the set did not hold. With the barrier law such a state is no solution: a pair
    passed through is either near the new state, where it has no finite energy, or beyond it, where ribbons
    now cross (:meth:`PathProblem.passed_through`). Then the set is rebuilt at ``x_side`` with a margin that
    covers the solve's whole motion (twice the largest node move, plus ``margin_mm``) and the solve starts
    over from ``start``, where the barrier now holds those pairs."""
    res = solve(start)
    for _ in range(CONTACT_REFRESHES):
        if not res.converged:
            break
        if problem.passed_through(x_side, res.x, margin_mm):
            margin_mm = _cover(problem, x_side, res.x, margin_mm)
            res = solve(start)
            continue
        if not problem.refresh(res.x, x_side, margin_mm):
            break
        again = solve(res.x)
        if again.status == "not_finite" and again.iterations == 0:
            margin_mm = _cover(problem, x_side, res.x, margin_mm)
            again = solve(start)
        res = again
    return res


def _cover(problem: StageProblem, x_side: FloatArray, x: FloatArray, margin_mm: float) -> float:
    """Rebuild the active set at ``x_side`` with a margin that covers the motion to ``x`` (both (N, 3) mm);
    returns that margin, mm."""
    cover = margin_mm + 2.0 * float(np.abs(x - x_side).max())
    problem.refresh(x_side, x_side, cover)
    return cover


class Control(Protocol):
    """A control method driven by :func:`follow`: its predictor, corrector and constraint, step
    adaptation, landing on the target, and what it records.

    ``begin`` sets the method up at the start (``run.points[0]``) and may refuse (outcome, message);
    ``done`` says whether the path is complete (or out of increments); ``prepare`` fixes the size of
    the next attempt and returns the contact margin (mm) the active set is rebuilt with before it;
    ``increment`` predicts and corrects one increment from the last converged point; ``advance`` takes
    a converged increment (points to record, landing, step growth), ``cut`` a failed one (smaller
    step, a jump, or a stop at the minimum increment).
    """

    @property
    def lowest_mm(self) -> float: ...

    def begin(self, run: Run) -> tuple[Outcome, str] | None: ...

    def done(self, run: Run) -> tuple[Outcome, str] | None: ...

    def prepare(self, run: Run) -> float: ...

    def increment(self, run: Run, margin_mm: float) -> NewtonResult: ...

    def advance(self, run: Run, step: NewtonResult) -> Advance: ...

    def cut(self, run: Run, step: NewtonResult) -> Advance: ...


def follow(run: Run, control: Control, sink: Callable[[Point], None]) -> tuple[Outcome, str]:
    """The loop of :func:`trace` on any :class:`StageProblem`: cancel between increments, the contact
    active set rebuilt before each increment, the control method's increment accepted or cut, points
    kept (dropped when the method says so) and handed to ``sink`` in order once final (point 0 first).
    Returns the outcome and its message (empty when completed); never raises for a path that stops."""
    emitted = 0

    def apply(adv: Advance) -> None:
        nonlocal emitted
        if adv.keep is not None:
            assert adv.keep >= emitted, "a final point cannot be dropped"
            del run.points[adv.keep :]
        run.points.extend(adv.points)
        final = len(run.points) if adv.final is None else adv.final
        while emitted < final:
            sink(run.points[emitted])
            emitted += 1

    def stop(outcome: Outcome, message: str) -> tuple[Outcome, str]:
        apply(Advance())  # every kept point is final now
        return outcome, message

    apply(Advance(final=1))
    refused = control.begin(run)
    if refused is not None:
        return stop(*refused)
    while (end := control.done(run)) is None:
        if run.cancel is not None and run.cancel.is_set():
            return stop(Outcome.CANCELLED, "cancelled")
        margin = control.prepare(run)
        run.problem.refresh(run.x, run.x, margin)  # active set from the broad phase at the last state
        step = control.increment(run, margin)
        if step.status == "cancelled":
            return stop(Outcome.CANCELLED, "cancelled")
        if not step.converged:
            run.cuts += 1
        adv = control.advance(run, step) if step.converged else control.cut(run, step)
        apply(adv)
        if adv.stop is not None:
            return stop(*adv.stop)
    return stop(*end)


#: Nodes within this fraction of the largest node radius of the axis (the base polygons' centres) are
#: extrapolated in Cartesian coordinates: their angle about the axis is ill-defined.
AXIAL_RADIUS_RATIO: float = 0.1


def cylindrical_combination(
    x: FloatArray, earlier: list[FloatArray], coef: list[float], rate: FloatArray | None = None, rate_coef: float = 0.0
) -> FloatArray:
    """``c + sum_i coef_i (c_i - c) + rate_coef c'`` (N, 3) mm in cylindrical coordinates about the axis, c of
    ``x`` (N, 3) mm, c_i of the ``earlier`` states, c' of the Cartesian ``rate`` (N, 3) at ``x``; Cartesian for the
    nodes within :data:`AXIAL_RADIUS_RATIO` of the axis (:func:`.kernels.cylindrical_predict`). Without earlier
    states and rate, a copy of ``x`` (no round trip through the angles)."""
    if not earlier and rate is None:
        return np.array(x, dtype=np.float64)
    others = np.stack(earlier) if earlier else np.zeros((0, *x.shape))
    t = _NO_RATE if rate is None else np.ascontiguousarray(rate, dtype=np.float64)
    c = np.asarray(coef, dtype=np.float64)
    return kernels.cylindrical_predict(np.ascontiguousarray(x), others, c, t, rate_coef, AXIAL_RADIUS_RATIO)


def extrapolate(points: list[tuple[float, FloatArray]], w: float) -> FloatArray:
    """The state (N, 3) mm at parameter ``w`` extrapolated through ``points`` (parameter, state (N, 3) mm) in
    the coordinates of :func:`cylindrical_combination`: ``c_k + sum_i l_i (c_i - c_k)``,
    ``l_i = prod_(j != i) (w - w_j) / (w_i - w_j)`` (Lagrange; the last state alone for one point)."""
    earlier = points[:-1]
    coef = [
        math.prod((w - wj) / (wi - wj) for j, (wj, _) in enumerate(points) if j != i)
        for i, (wi, _) in enumerate(earlier)
    ]
    return cylindrical_combination(points[-1][1], [xi for _, xi in earlier], coef)


_NO_RATE = np.zeros((0, 3))


@dataclass
class DisplacementControl:
    """Prescribed end displacement (module docstring): predictor, corrector and step rule of
    :class:`Control`. The state of a trace (leg, kept points) is reset by :meth:`begin`.

    Attributes
    ----------
    targets : tuple of float, end displacements to reach in turn (out, or out and back), mm.
    """

    targets: tuple[float, ...]
    _leg: int = field(default=0, init=False, repr=False)
    _w: float = field(default=0.0, init=False, repr=False)
    _nominal: float = field(default=0.0, init=False, repr=False)
    _dw: float = field(default=0.0, init=False, repr=False)
    _points: list[tuple[float, FloatArray]] = field(default_factory=list, init=False, repr=False)
    _tangent: FloatArray | None = field(default=None, init=False, repr=False)
    _guess: FloatArray | None = field(default=None, init=False, repr=False)
    _hard: bool = field(default=True, init=False, repr=False)
    _failed: int = field(default=0, init=False, repr=False)

    @property
    def lowest_mm(self) -> float:
        """The lowest end displacement the control goes to, mm."""
        return min(self.targets)

    def predict(self, run: Run, dw: float) -> FloatArray:
        """The state (N, 3) mm at end displacement ``w + dw`` (prescribed dof set by the caller), extrapolated
        in cylindrical coordinates (r, theta, z) about the spring's axis (:func:`cylindrical_combination`), so that a
        rigid turn of a cell is predicted exactly: after an easy increment, Lagrange through the leg's last
        :data:`PREDICTOR_POINTS` points, ``c_k + sum_i l_i (c_i - c_k)``,
        ``l_i = prod_(j != i) (w - w_j) / (w_i - w_j)``; else from the path tangent (:meth:`Run.tangent`, its
        rates in r, theta, z) ``c_k + c' dw + (c_(k-1) - c_k - c' h) (dw / h)^2``, h = w_(k-1) - w_k (no last
        term with one point)."""
        pts = self._points
        x, w_new = pts[-1][1], self._w + dw
        if self._hard or len(pts) < PREDICTOR_POINTS:
            if self._tangent is None:
                self._tangent = run.tangent(x)
            t = self._tangent
            if t is not None:
                if len(pts) > 1:  # c_k + c' dw + (c_(k-1) - c_k - c' h) (dw / h)^2
                    h = pts[-2][0] - self._w
                    a = (dw / h) ** 2
                    return cylindrical_combination(x, [pts[-2][1]], [a], t, dw - a * h)
                return cylindrical_combination(x, [], [], t, dw)
        return extrapolate(pts, w_new)

    def next_step(self, dw: float, iterations: int, nominal: float) -> float:
        """The increment after a converged one of ``dw`` mm that took ``iterations`` Newton iterations:
        grown by 1.5 after an easy one (at most 4 iterations), never above |``nominal``|."""
        if iterations <= 4:
            return math.copysign(min(abs(dw) * 1.5, abs(nominal)), dw)
        return dw

    def begin(self, run: Run) -> tuple[Outcome, str] | None:
        self._leg, self._w, self._tangent = -1, 0.0, None
        self._next_leg(run)
        return None

    def _next_leg(self, run: Run) -> None:
        self._leg += 1
        self._points, self._hard, self._failed = [(self._w, run.x)], True, 0  # legs do not share an extrapolation
        if self._leg < len(self.targets):
            start = self.targets[self._leg - 1] if self._leg else 0.0
            self._nominal = self._dw = (self.targets[self._leg] - start) / run.options.steps

    def done(self, run: Run) -> tuple[Outcome, str] | None:
        scale = max(abs(t) for t in self.targets)
        while self._leg < len(self.targets) and abs(self.targets[self._leg] - self._w) <= scale * 1e-12:
            self._next_leg(run)
        return (Outcome.COMPLETED, "") if self._leg >= len(self.targets) else None

    def prepare(self, run: Run) -> float:
        left = self.targets[self._leg] - self._w
        self._dw = math.copysign(min(abs(self._dw), abs(left)), left)
        if len(self._points) < 2:
            return run.problem.increment_margin_mm(run.x, None, 0.0, self._dw)
        (w0, x0), (w1, _) = self._points[-2:]
        return run.problem.increment_margin_mm(run.x, x0, w1 - w0, self._dw)

    def increment(self, run: Run, margin_mm: float) -> NewtonResult:
        """The predicted state, then (at the last chance before the minimum increment) a long regularised
        Newton from the last state that lets a snap-through settle; where that fails too (the path folds back
        just beyond the last point), the same at the nominal increment, which lands on the next branch. An
        attempt after a failed one at the same point has the shorter budget of ``run.cut_newton``."""
        x, w_new, first = run.x, self._w + self._dw, self._failed == 0
        self._guess = guess = run.at_stretch(self.predict(run, self._dw), w_new)
        res = run.solve(run.newton if first else run.cut_newton, guess, margin_mm)
        last_chance = abs(self._dw) * 0.5 < abs(self._nominal) * run.options.min_increment_ratio
        if not res.converged and res.status != "cancelled" and last_chance:
            res = run.solve(run.long_newton, run.at_stretch(x, w_new), margin_mm)
            left = self.targets[self._leg] - self._w
            jump = math.copysign(min(abs(self._nominal), abs(left)), left)
            if not res.converged and res.status != "cancelled" and abs(jump) > abs(self._dw):
                landed = run.solve(run.long_newton, run.at_stretch(x, self._w + jump), margin_mm)
                if landed.converged:  # else the small step stays, and the cut that follows ends the path
                    self._dw, res = jump, landed
        return res

    def advance(self, run: Run, step: NewtonResult) -> Advance:
        """Take the point; farther from its prediction than the predicted motion (a jump), the kept points restart."""
        dw, guess, last = self._dw, self._guess, run.x
        self._w += dw
        point = run.point(step.x, self._w, step.iterations, step.residual_N, evaluation=step.evaluation)
        jumped = (
            len(self._points) > 1
            and guess is not None
            and float(np.abs(step.x - guess).max()) > max(float(np.abs(guess - last).max()), abs(dw))
        )
        kept = [] if jumped else self._points[1 - PREDICTOR_POINTS :]
        self._points, self._tangent = [*kept, (self._w, step.x)], None
        self._hard, self._failed = step.iterations > EASY_ITERATIONS, 0
        self._dw = self.next_step(dw, step.iterations, self._nominal)
        return Advance((point,))

    def cut(self, run: Run, step: NewtonResult) -> Advance:
        self._dw *= 0.5
        self._failed += 1
        if abs(self._dw) >= abs(self._nominal) * run.options.min_increment_ratio:
            return Advance()
        message = (
            f"{run.name}: increment at {self._w:.4f} mm of {self.targets[self._leg]:.4f} mm did not converge "
            f"({step.status}, residual {step.residual_N:.3g} N) even at the minimum increment "
            f"{abs(self._dw) * 2:.3g} mm; the free state and {len(run.points) - 1} converged increments kept"
        )
        return Advance(stop=(_STATUS_OUTCOME.get(step.status, Outcome.MIN_INCREMENT), message))


def trace(
    problem: PathProblem,
    control: Control,
    *,
    on_point: OnPoint | None = None,
    cancel: Cancel | None = None,
) -> PathResult:
    """Follow ``control`` (:class:`DisplacementControl`, :class:`~.arclength.MGDCM`) from the relaxed
    free state (module docstring): relaxation, the contact settle, the loop (:func:`follow`), recording
    and ``on_point``. Never raises for a path that stops: the result's ``outcome`` says why and its
    increments are the converged part. Raises :class:`~origami_spring.errors.InvalidParameterError` when
    the control would compress the relaxed spring by its whole length (:func:`check_compression`)."""
    model, opts = problem.model, problem.options
    t_begin = time.perf_counter()
    x_free, effort_relax, failure = _relax(problem, cancel)
    if failure is None and problem.contact is not None:  # settle the free state with the penalty
        x_free, effort_relax, failure = _settle_contact(problem, x_free, effort_relax)
    if failure is None:
        check_compression(model, x_free, control.lowest_mm)
    problem.whole_tangent = False
    rec = _Recorder(model, x_free, opts.twist, opts.check_contact, on_point)
    run = Run(
        problem,
        model.design.name,
        supports(model, x_free, opts.twist),
        supports(model, x_free, opts.twist, axial_free=True),
        opts,
        [],
        cancel,
    )
    if failure is None:
        run.points.append(Point(x_free, 0.0, effort_relax.iterations, 0.0, problem.stage(run.sup).assembler, 0.0))
        outcome, message = follow(
            run, control, lambda p: rec.record(p.assembler, p.x, p.stretch_mm, p.iterations, p.residual_N, p.evaluation)
        )
    else:
        outcome, message = (Outcome.CANCELLED if failure == "cancelled" else Outcome.RELAX_FAILED), failure
    incs = rec.finish() if rec.increments else ()
    e = run.effort.plus(effort_relax.iterations, effort_relax.assembly_s, effort_relax.solve_s)
    timing = Timing(e.assembly_s, e.solve_s, time.perf_counter() - t_begin)
    return PathResult(
        model, opts, incs, x_free, effort_relax.iterations, run.cuts, run.effort.iterations, timing, outcome, message
    )


def check_stretch(model: SpringModel, stretch_mm: float) -> None:
    """Validate an end displacement: finite, non-zero, |stretch| <= l_f (the unfolded ribbon), mm."""
    if not isinstance(stretch_mm, int | float) or not math.isfinite(stretch_mm) or stretch_mm == 0.0:
        raise invalid("stretch", stretch_mm, "a finite non-zero displacement, mm")
    limit = model.design.l_f_mm
    if abs(stretch_mm) > limit:
        raise invalid(
            "stretch", stretch_mm, f"|stretch| at most the unfolded ribbon length l_f = {limit:.1f} mm (full extension)"
        )


def check_compression(model: SpringModel, x_free: FloatArray, lowest_mm: float) -> None:
    """Validate the lowest end displacement of a path (mm) against the relaxed free state ``x_free`` (N, 3)
    mm: a compression must stay short of the free length between the end facets' centres, beyond which the
    top passes through the base (the paper's z~ <-> mm map, lambda l_f, is no bound here: for IOS-4 n = 2 it
    puts z~0 / 2 8.2 mm below a free length of 6.8 mm)."""
    length = model.end_length_mm(x_free)
    if lowest_mm <= -length:
        raise invalid(
            "stretch",
            f"{lowest_mm:.4g} mm",
            f"more than -{length:.3f} mm in compression (the relaxed free length between the end facets' "
            "centres: compressed further, the top passes through the base)",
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
