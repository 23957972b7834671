"""Newton-Raphson path following under displacement control, with line search and adaptive steps.

Loading (Note S4): the bottom end facet is held at its centre node (3 dofs) and its rotation about
the axis is locked (its vertex w_0 may move only in the half-plane through the axis); the top end
facet's centre node is moved along the axis (x, y held, z prescribed). ``twist="free"`` lets the
top facet rotate about the axis (twist emerges); ``twist="locked"`` holds its vertex w_0 in its
half-plane too, and the reaction there gives the torque. Both ends are otherwise free to deform.

Constraints are imposed by elimination: ``x = x_ref + T q + e_top w``, T a sparse (3N, n_q) basis
of the free motions (identity columns, or the two in-plane directions of an anchor), ``w`` the
prescribed axial displacement. Each Newton iteration solves ``(T^T K T) dq = -T^T g`` with
``scipy.sparse.linalg.splu(..., permc_spec="MMD_AT_PLUS_A")`` (or dense LU as a baseline), then a
backtracking line search on the energy (Armijo) accepts a step. Where the reduced tangent is not
positive definite (an unstable state, e.g. at a snap) the step is regularised with a diagonal shift
until it descends, so the iteration settles on a stable equilibrium, as a displacement-controlled
test machine would.

An increment that does not converge in ``max_iterations`` is cut in half and retried; when an
increment of ``min_increment_ratio`` times the nominal one fails, the run stops with
:class:`~origami_spring.errors.ConvergenceError` carrying the converged increments only.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from origami_spring.errors import ConvergenceError, invalid
from origami_spring.solver.assembly import Assembler, EnergyParts
from origami_spring.solver.contact import CONTACT_REFRESHES, ContactAssembler, ContactLaw, interpenetrations
from origami_spring.solver.elements import BarSet, dihedral_angles
from origami_spring.solver.model import SpringModel

__all__ = [
    "LINEAR_SOLVERS",
    "TWIST_MODES",
    "Increment",
    "PathConvergenceError",
    "PathResult",
    "SolverOptions",
    "Supports",
    "negative_pivots",
    "relax",
    "stretch",
    "supports",
    "with_contact",
]

FloatArray = NDArray[np.float64]

#: Most nominal increments of a stretch (``SolverOptions.steps``).
MAX_STEPS = 100_000
IntArray = NDArray[np.int64]
TWIST_MODES: tuple[str, ...] = ("free", "locked")
LINEAR_SOLVERS: tuple[str, ...] = ("splu", "dense")
#: Largest reduced system whose lowest mode is found densely after relaxing (Lanczos above).
STABILITY_CHECK_MAX_DOFS: int = 2500
#: Iteration budget multiplier of the last-resort attempt at the minimum increment.
SNAP_ITERATION_FACTOR: int = 10
#: Newton iterations per step of the rest-length ramp that relaxes the start (at least).
RELAX_MAX_ITERATIONS: int = 30
#: Relative residual accepted from the unpivoted (symmetric-mode) sparse LU before falling back.
LINEAR_RESIDUAL_RTOL: float = 1e-8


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
    linear_solver : "splu" (sparse, MMD_AT_PLUS_A ordering) or "dense" (LAPACK LU; baseline).
    relax_steps : int, nominal increments of the rest-length ramp that relaxes the start.
    contact : bool, add the node-triangle (and edge-edge) penalty contact of :mod:`.contact` (default off).
    contact_distance_mm : float or None, its onset gap d0, mm (None: 0.5 t).
    contact_edges : bool, with ``contact``, also the edge-edge penalty (default True; False: the
        node-triangle term alone).
    """

    steps: int = 50
    twist: str = "free"
    max_iterations: int = 30
    residual_tol_N: float = 1e-7
    min_increment_ratio: float = 1.0 / 256.0
    linear_solver: str = "splu"
    relax_steps: int = 4
    contact: bool = False
    contact_distance_mm: float | None = None
    contact_edges: bool = True

    def __post_init__(self) -> None:
        if isinstance(self.steps, bool) or not isinstance(self.steps, int) or not 1 <= self.steps <= MAX_STEPS:
            raise invalid("steps", self.steps, f"an integer in [1, {MAX_STEPS}]")
        if self.twist not in TWIST_MODES:
            raise invalid("twist", self.twist, "one of " + ", ".join(TWIST_MODES))
        if self.linear_solver not in LINEAR_SOLVERS:
            raise invalid("linear_solver", self.linear_solver, "one of " + ", ".join(LINEAR_SOLVERS))
        if not (math.isfinite(self.residual_tol_N) and self.residual_tol_N > 0):
            raise invalid("residual_tol_N", self.residual_tol_N, "a positive number of N")
        if not (0 < self.min_increment_ratio <= 1):
            raise invalid("min_increment_ratio", self.min_increment_ratio, "a number in (0, 1]")
        if self.contact_distance_mm is not None and not (
            math.isfinite(self.contact_distance_mm) and self.contact_distance_mm > 0
        ):
            raise invalid("contact_distance_mm", self.contact_distance_mm, "a positive length, mm, or None (0.5 t)")
        if self.max_iterations < 1 or self.relax_steps < 1:
            raise invalid("max_iterations/relax_steps", (self.max_iterations, self.relax_steps), "integers >= 1")


@dataclass(frozen=True)
class Supports:
    """Eliminated constraints: ``x = x_ref + T q + e_top w``.

    Attributes
    ----------
    basis : (3N, n_q) CSR, free motions.
    prescribed_dof : int, the top centre's z dof (None while relaxing: then it is free).
    twist : "free" or "locked" (the top anchor held in its half-plane through the axis).
    """

    basis: sp.csr_matrix
    prescribed_dof: int | None
    twist: str


def _anchor_frame(x: FloatArray, anchor: int, centre: int) -> tuple[FloatArray, FloatArray]:
    rho = x[anchor] - x[centre]
    rho[2] = 0.0
    rho /= np.linalg.norm(rho)
    tangent = np.cross([0.0, 0.0, 1.0], rho)
    return rho, tangent


def supports(model: SpringModel, x: FloatArray, twist: str, *, axial_free: bool = False) -> Supports:
    """Build the constraint basis of Note S4's loading at configuration ``x`` (N, 3) mm."""
    n = model.n_nodes
    rows_i: list[int] = []
    cols_i: list[int] = []
    vals: list[float] = []
    col = 0
    rho_b, _ = _anchor_frame(x, model.bottom_anchor, model.bottom_centre)
    rho_t, _ = _anchor_frame(x, model.top_anchor, model.top_centre)
    ez = np.array([0.0, 0.0, 1.0])
    for node in range(n):
        if node == model.bottom_centre:
            continue
        dirs: list[FloatArray]
        if node == model.top_centre:
            dirs = [ez] if axial_free else []
        elif node == model.bottom_anchor:
            dirs = [rho_b, ez]
        elif node == model.top_anchor and twist == "locked":
            dirs = [rho_t, ez]
        else:
            dirs = [np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]), ez]
        for d in dirs:
            for c in range(3):
                if d[c] != 0.0:
                    rows_i.append(3 * node + c)
                    cols_i.append(col)
                    vals.append(float(d[c]))
            col += 1
    basis = sp.csr_matrix((vals, (rows_i, cols_i)), shape=(3 * n, col))
    return Supports(basis, None if axial_free else 3 * model.top_centre + 2, twist)


@dataclass(frozen=True)
class Increment:
    """One converged increment (a result record; unconverged states are never recorded).

    Attributes
    ----------
    step : int, 0 for the relaxed free state.
    stretch_mm : float, prescribed displacement of the top centre from the free state, mm.
    length_mm : float, axial distance between the end facets' centres, mm.
    twist_rad : float, rotation of the top facet about the axis from the free state, rad.
    force_N : float, axial force at the top centre (positive in tension), N.
    torque_Nmm : float, torque about the axis at the top facet (0 when twist is free), N mm.
    energy : EnergyParts, mJ.
    iterations : int, Newton iterations of this increment.
    residual_N : float, final max |reduced residual|, N.
    converged : bool, always True for a recorded increment.
    interpenetrations : int, pairs of fan triangles (sharing no node) that intersect
        (:func:`.contact.interpenetrations`).
    max_strain : float, largest |bar strain| (L - L0) / L0.
    x : (N, 3) float, node coordinates, mm.
    hinge_pass_through : int, hinges whose panels have passed through each other (angle left
        (0, 2 pi) along the path).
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
    """A traced equilibrium path.

    Attributes
    ----------
    model : SpringModel
    options : SolverOptions
    increments : tuple of Increment (step 0 = relaxed free state)
    relaxed_x : (N, 3) float, the relaxed free state, mm.
    relax_iterations : int, Newton iterations spent relaxing the start.
    cuts : int, increments cut after a failed attempt.
    newton_iterations : int, all Newton iterations of the stretch (including failed attempts).
    timing : Timing
    complete : bool, whether the requested stretch was reached.
    """

    model: SpringModel
    options: SolverOptions
    increments: tuple[Increment, ...]
    relaxed_x: FloatArray
    relax_iterations: int
    cuts: int
    newton_iterations: int
    timing: Timing
    complete: bool


class PathConvergenceError(ConvergenceError):
    """The path could not be continued; ``partial`` holds the converged increments."""

    def __init__(self, message: str, partial: PathResult | None) -> None:
        super().__init__(message)
        self.partial = partial


@dataclass
class _Clock:
    assembly: float = 0.0
    solve: float = 0.0


def _linear_solve(k: sp.csr_matrix, rhs: FloatArray, method: str) -> FloatArray:
    """Solve k x = rhs; sparse LU in symmetric mode (no pivoting, 3x faster), checked, else pivoted."""
    if method == "dense":
        return np.asarray(sla.lu_solve(sla.lu_factor(k.toarray()), rhs))
    kc = k.tocsc()
    x = np.asarray(
        spla.splu(kc, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True}).solve(rhs)
    )
    scale = float(np.abs(rhs).max())
    if np.all(np.isfinite(x)) and float(np.abs(kc @ x - rhs).max()) <= LINEAR_RESIDUAL_RTOL * max(scale, 1e-300):
        return x
    return np.asarray(spla.splu(kc, permc_spec="MMD_AT_PLUS_A").solve(rhs))


def _newton(
    asm: Assembler,
    sup: Supports,
    x_start: FloatArray,
    bars: BarSet,
    opts: SolverOptions,
    clock: _Clock,
) -> tuple[FloatArray, int, float, bool]:
    """Solve T^T g(x) = 0 from ``x_start`` (which already carries the prescribed value)."""
    t = sup.basis
    tt = t.T.tocsr()
    x = x_start.copy()
    res = math.inf
    for it in range(1, opts.max_iterations + 1):
        t0 = time.perf_counter()
        energy, g, k = asm.gradient_and_tangent(x, bars)
        r = tt @ g
        kr = (tt @ k @ t).tocsc()
        clock.assembly += time.perf_counter() - t0
        res = float(np.abs(r).max()) if r.size else 0.0
        if not math.isfinite(res):
            return x, it, res, False
        if res <= opts.residual_tol_N:
            return x, it - 1, res, True
        t0 = time.perf_counter()
        try:
            dq = _linear_solve(kr, -r, opts.linear_solver)
        except RuntimeError:  # singular factor
            dq = np.full_like(r, np.nan)
        shift = 1e-6 * float(np.abs(kr.diagonal()).max())
        while not (np.all(np.isfinite(dq)) and float(r @ dq) < 0.0):
            if shift > 1e12:
                clock.solve += time.perf_counter() - t0
                return x, it, res, False
            dq = _linear_solve((kr + shift * sp.identity(kr.shape[0], format="csc")).tocsc(), -r, opts.linear_solver)
            shift *= 10.0
        clock.solve += time.perf_counter() - t0
        dx = (t @ dq).reshape(x.shape)
        slope = float(r @ dq)
        alpha = 1.0
        t0 = time.perf_counter()
        for _ in range(12):
            trial = x + alpha * dx
            e_trial = asm.total_energy(trial, bars)
            if math.isfinite(e_trial) and e_trial <= energy + 1e-4 * alpha * slope + 1e-12 * abs(energy):
                break
            alpha *= 0.5
        clock.assembly += time.perf_counter() - t0
        x = trial
    t0 = time.perf_counter()
    g = asm.gradient(x, bars)
    clock.assembly += time.perf_counter() - t0
    res = float(np.abs(tt @ g).max())
    return x, opts.max_iterations, res, res <= opts.residual_tol_N


def relax(
    model: SpringModel, options: SolverOptions | None = None, *, clock: _Clock | None = None
) -> tuple[FloatArray, int]:
    """Relax the lattice start (non-flat facets, ERRATA 7) to equilibrium with the flat rest lengths.

    The rest lengths are ramped from the lattice's own lengths to the flat pattern's in adaptive
    increments, with the top end free axially (zero end force); with ``options.contact`` the penalty
    contact acts during the ramp too (active set rebuilt each ramp step). Returns the relaxed coordinates
    (N, 3) mm and the Newton iterations used. Raises :class:`ConvergenceError` if it fails.
    """
    opts = SolverOptions() if options is None else options
    opts = replace(opts, max_iterations=max(opts.max_iterations, RELAX_MAX_ITERATIONS))
    asm: Assembler = Assembler.of(model)
    if opts.contact:  # facets may not pass through each other while they flatten either
        asm = ContactAssembler.wrap(asm, _contact_law(model, opts), edges=opts.contact_edges)
    sup = supports(model, model.x0, "free", axial_free=True)  # the free state carries no torque
    clock = _Clock() if clock is None else clock
    lat, flat = model.lattice_length_mm, model.bars.rest_length_mm
    s, ds, x, total = 0.0, 1.0 / opts.relax_steps, model.x0.copy(), 0
    ds_min = opts.min_increment_ratio / opts.relax_steps
    while s < 1.0:
        s_new = min(1.0, s + ds)
        bars = BarSet(model.bars.nodes, lat + s_new * (flat - lat), model.bars.ea_N)
        margin = float(np.abs(flat - lat).max()) * ds
        if isinstance(asm, ContactAssembler):
            margin += asm.contact.law.d0_mm
            asm.contact.rebuild(x, x, margin_mm=margin)
        x_new, its, res, ok = _newton(asm, sup, x, bars, opts, clock)
        total += its
        for _ in range(CONTACT_REFRESHES):
            if not (ok and isinstance(asm, ContactAssembler) and asm.contact.rebuild(x_new, x, margin)):
                break
            x_new, its_c, res, ok = _newton(asm, sup, x_new, bars, opts, clock)
            total += its_c
        if ok:
            s, x = s_new, x_new
            ds = min(2.0 * ds, 1.0)
        else:
            ds *= 0.5
            if ds < ds_min:
                raise ConvergenceError(
                    f"relaxing the start of {model.design.name} failed at rest-length ramp {s:.4f}: "
                    f"residual {res:.3g} N after {its} iterations"
                )
    # the ramp may end on an unstable (saddle) equilibrium: push along a negative mode and settle
    for _ in range(5):
        _, _, kfull = asm.gradient_and_tangent(x)
        kr = (sup.basis.T @ kfull @ sup.basis).tocsc()
        if negative_pivots(kr) == 0:
            break
        mode_q = _lowest_mode(kr)
        if mode_q is None:
            break
        mode = (sup.basis @ mode_q).reshape(x.shape)
        x_new, its, res, ok = _newton(asm, sup, x + 0.5 * mode / np.abs(mode).max(), model.bars, opts, clock)
        total += its
        if not ok:
            break
        x = x_new
    return x, total


def _contact_law(model: SpringModel, opts: SolverOptions) -> ContactLaw:
    law = ContactLaw.for_model(model)
    return law if opts.contact_distance_mm is None else replace(law, d0_mm=opts.contact_distance_mm)


def with_contact(
    asm: Assembler, x_free: FloatArray, opts: SolverOptions, clock: _Clock | None = None
) -> tuple[ContactAssembler, FloatArray, int]:
    """Add penalty contact to ``asm`` and re-settle the relaxed free state with it (top axially free).

    Returns the contact assembler, the free state (N, 3) mm and the Newton iterations used.
    """
    casm = ContactAssembler.wrap(asm, _contact_law(asm.model, opts), edges=opts.contact_edges)
    casm.contact.rebuild(x_free, x_free, margin_mm=casm.contact.law.d0_mm)
    sup = supports(asm.model, x_free, "free", axial_free=True)
    relax_opts = replace(opts, max_iterations=max(opts.max_iterations, RELAX_MAX_ITERATIONS))
    x_new, its, res, ok = _newton(casm, sup, x_free, asm.model.bars, relax_opts, _Clock() if clock is None else clock)
    if not ok:
        raise ConvergenceError(
            f"settling the free state of {asm.model.design.name} with contact failed: residual {res:.3g} N"
        )
    return casm, x_new, its


def negative_pivots(k: sp.csc_matrix) -> int:
    """Number of negative eigenvalues of a symmetric sparse matrix (Sylvester's law of inertia).

    SuperLU in symmetric mode without pivoting factors P K P^T = L U with U's diagonal the D of
    L D L^T, so its negative entries count the negative eigenvalues. Falls back to a dense
    eigenvalue count if the unpivoted factorisation breaks down.
    """
    try:
        lu = spla.splu(k, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
        d = lu.U.diagonal()
        if np.all(np.isfinite(d)) and np.array_equal(lu.perm_r, lu.perm_c):
            return int(np.count_nonzero(d < 0.0))
    except RuntimeError:
        pass
    vals = np.linalg.eigvalsh(k.toarray())
    return int(np.count_nonzero(vals < -1e-9 * np.abs(vals).max()))


def _lowest_mode(k: sp.csc_matrix) -> FloatArray | None:
    """Eigenvector of the lowest eigenvalue (dense below STABILITY_CHECK_MAX_DOFS, else Lanczos)."""
    if k.shape[0] <= STABILITY_CHECK_MAX_DOFS:
        _, vecs = np.linalg.eigh(k.toarray())
        return np.asarray(vecs[:, 0])
    try:
        _, vecs = spla.eigsh(k, k=1, which="SA", tol=1e-6, maxiter=5000)
    except spla.ArpackNoConvergence:
        return None
    return np.asarray(vecs[:, 0])


def _twist(model: SpringModel, x: FloatArray, x_ref: FloatArray) -> float:
    """Mean rotation about the axis of the top facet's vertices about its centre, rad."""
    top = model.facet_nodes[-1]
    c, c0 = x[model.top_centre], x_ref[model.top_centre]
    a = x[top] - c
    b = x_ref[top] - c0
    za = a[:, 0] + 1j * a[:, 1]
    zb = b[:, 0] + 1j * b[:, 1]
    return float(np.angle(np.sum(za * np.conj(zb) / np.abs(zb) ** 2)))


def _record(
    asm: Assembler,
    sup: Supports,
    x: FloatArray,
    x_ref: FloatArray,
    step: int,
    stretch_mm: float,
    iterations: int,
    residual: float,
    unwrapped: FloatArray,
    twist_prev: float,
) -> Increment:
    model = asm.model
    g = asm.gradient(x).reshape(-1, 3)
    force = float(g[model.top_centre, 2])
    torque = 0.0
    if sup.twist == "locked":
        p = model.top_anchor
        torque = float(np.cross(x[p] - x[model.top_centre], g[p])[2])
    lengths = np.linalg.norm(x[model.bars.nodes[:, 1]] - x[model.bars.nodes[:, 0]], axis=1)
    strain = float(np.abs(lengths / model.bars.rest_length_mm - 1.0).max())
    tw = _twist(model, x, x_ref)
    tw = twist_prev + float(np.angle(np.exp(1j * (tw - twist_prev))))  # unwrap
    return Increment(
        step=step,
        stretch_mm=stretch_mm,
        length_mm=float(x[model.top_centre, 2] - x[model.bottom_centre, 2]),
        twist_rad=tw,
        force_N=force,
        torque_Nmm=torque,
        energy=asm.energy(x),
        iterations=iterations,
        residual_N=residual,
        converged=True,
        interpenetrations=interpenetrations(model, x).count,
        max_strain=strain,
        x=x,
        hinge_pass_through=int(np.count_nonzero((unwrapped <= 0.0) | (unwrapped >= 2.0 * np.pi))),
    )


def check_stretch(model: SpringModel, stretch_mm: float) -> None:
    """Validate an end displacement: finite, non-zero, |stretch| <= l_f (the unfolded ribbon), mm."""
    if not math.isfinite(stretch_mm) or stretch_mm == 0.0:
        raise invalid("stretch", stretch_mm, "a finite non-zero displacement, mm")
    limit = model.design.l_f_mm
    if abs(stretch_mm) > limit:
        raise invalid(
            "stretch", stretch_mm, f"|stretch| at most the unfolded ribbon length l_f = {limit:.1f} mm (full extension)"
        )


def stretch(
    model: SpringModel,
    stretch_mm: float,
    options: SolverOptions | None = None,
    *,
    progress: Callable[[float], None] | None = None,
    back: bool = False,
) -> PathResult:
    """Trace the equilibrium path from the relaxed free state to ``stretch_mm`` of end displacement.

    Parameters
    ----------
    model : SpringModel
    stretch_mm : float, axial displacement of the top centre (negative compresses), mm.
    options : SolverOptions
    progress : called with the fraction done after each converged increment.
    back : after reaching ``stretch_mm``, unload along the same displacement control back to the
        free state (zero end displacement), ``options.steps`` nominal increments each way; the
        increments then run out and back (``Increment.stretch_mm`` rises, then falls), so a
        loading/unloading hysteresis left by snap-throughs shows in the force.

    Returns
    -------
    PathResult with every converged increment. Raises :class:`PathConvergenceError` (a
    :class:`ConvergenceError`, its ``partial`` holding the converged increments) when the minimum
    increment fails.
    """
    opts = SolverOptions() if options is None else options
    check_stretch(model, stretch_mm)
    t_begin = time.perf_counter()
    clock = _Clock()
    x_free, relax_its = relax(model, opts, clock=clock)
    asm = Assembler.of(model)
    if opts.contact:
        asm, x_free, its_c = with_contact(asm, x_free, opts, clock)
        relax_its += its_c
    sup = supports(model, x_free, opts.twist)
    assert sup.prescribed_dof is not None
    pd = sup.prescribed_dof
    unwrapped = dihedral_angles(x_free, model.hinges.nodes)
    increments = [_record(asm, sup, x_free, x_free, 0, 0.0, relax_its, 0.0, unwrapped, 0.0)]
    w, x, x_prev, dw_prev = 0.0, x_free.copy(), None, 0.0
    cuts, total_its = 0, 0
    travel = abs(stretch_mm) * (2.0 if back else 1.0)
    done = 0.0

    def result(complete: bool) -> PathResult:
        timing = Timing(clock.assembly, clock.solve, time.perf_counter() - t_begin)
        return PathResult(model, opts, tuple(increments), x_free, relax_its, cuts, total_its, timing, complete)

    for target in (stretch_mm, 0.0) if back else (stretch_mm,):
        nominal = (target - w) / opts.steps
        dw = nominal
        while abs(target - w) > abs(stretch_mm) * 1e-12:
            dw = math.copysign(min(abs(dw), abs(target - w)), target - w)
            if isinstance(asm, ContactAssembler):  # active set from the broad phase at the last state
                asm.contact.rebuild(x, x, margin_mm=2.0 * abs(dw))
            guess = x.copy()
            if x_prev is not None and dw_prev != 0.0:
                guess = x + (x - x_prev) * (dw / dw_prev)
            guess.reshape(-1)[pd] = x_free.reshape(-1)[pd] + w + dw
            x_new, its, res, ok = _newton(asm, sup, guess, model.bars, opts, clock)
            total_its += its
            if not ok and x_prev is not None:  # retry without the extrapolated predictor
                guess = x.copy()
                guess.reshape(-1)[pd] = x_free.reshape(-1)[pd] + w + dw
                x_new, its2, res, ok = _newton(asm, sup, guess, model.bars, opts, clock)
                its += its2
                total_its += its2
            if not ok and abs(dw) * 0.5 < abs(nominal) * opts.min_increment_ratio:
                # last resort before giving up: a long regularised iteration from the last state lets a
                # snap-through settle on the next stable branch (as under a testing machine's crosshead)
                guess = x.copy()
                guess.reshape(-1)[pd] = x_free.reshape(-1)[pd] + w + dw
                long_opts = replace(opts, max_iterations=SNAP_ITERATION_FACTOR * opts.max_iterations)
                x_new, its3, res, ok = _newton(asm, sup, guess, model.bars, long_opts, clock)
                its += its3
                total_its += its3
            for _ in range(CONTACT_REFRESHES):  # a contact the increment moved into: solve again with it
                if not (ok and isinstance(asm, ContactAssembler) and asm.contact.rebuild(x_new, x, 2.0 * abs(dw))):
                    break
                x_new, its4, res, ok = _newton(asm, sup, x_new, model.bars, opts, clock)
                its += its4
                total_its += its4
            if not ok:
                cuts += 1
                dw *= 0.5
                if abs(dw) < abs(nominal) * opts.min_increment_ratio:
                    raise PathConvergenceError(
                        f"{model.design.name}: increment at {w:.4f} mm of {stretch_mm:.4f} mm did not converge "
                        f"(residual {res:.3g} N) even at the minimum increment {abs(dw) * 2:.3g} mm; "
                        f"{len(increments)} converged increments kept",
                        result(False),
                    )
                continue
            theta = dihedral_angles(x_new, model.hinges.nodes)
            unwrapped = unwrapped + np.angle(np.exp(1j * (theta - np.mod(unwrapped, 2 * np.pi))))
            x_prev, dw_prev = x, dw
            x, w = x_new, w + dw
            done += abs(dw)
            increments.append(
                _record(asm, sup, x, x_free, len(increments), w, its, res, unwrapped, increments[-1].twist_rad)
            )
            if progress is not None:
                progress(min(done / travel, 1.0))
            if its <= 4:
                dw = math.copysign(min(abs(dw) * 1.5, abs(nominal)), target - w)
    return result(True)


def stretch_to(model: SpringModel, z_target: float, options: SolverOptions | None = None) -> PathResult:
    """Stretch from the free state to the paper extension ratio ``z_target`` (Eq. 5, preset lambda).

    The end displacement is ``(z_target - z~0) lambda l_f``. A run that stops at the minimum increment
    returns its converged increments with ``complete=False`` instead of raising (for studies that
    report how far each spring got); bad input still raises.
    """
    lam, _ = model.design.lambda_for_paper_description
    try:
        return stretch(model, (z_target - model.z0) * lam * model.design.l_f_mm, options)
    except PathConvergenceError as exc:
        if exc.partial is None:
            raise
        return exc.partial
