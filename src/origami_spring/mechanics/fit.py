"""Least-squares fit of a measured force-extension curve to Eqs. (6)-(8), in memory linear in the points.

Free parameters (any may be fixed): ``z0`` and ``k_c`` (set by the compression branch, Eq. 6),
``k_F`` and, for IOS, ``k_B`` (tension branch, Eq. 8). xi_F, xi_B are not free: they follow from
z~0 (ERRATA 10). For a given z~0 the model force is linear in the k's, ``F_i = sum_j k_j A_ij(z~0)``
with the columns (C = 2 a n n_pr, the prefactor of Eq. 8)::

    A_c = C (z~ - z~0)                                   for z~ <  z~0   (Eq. 6)
    A_F = C / (lambda l_f) d/dz~ (z~^xi_F g_F)           for z~ >= z~0   (Eq. 8, per unit k_F)
    A_B = C / (lambda l_f) d/dz~ (z~^xi_B g_B)           for z~ >= z~0   (IOS, per unit k_B)

so the fit is separable (variable projection): for each z~0 the k's solve a linear least-squares
problem, and only z~0 is iterated, by Levenberg-Marquardt-damped Gauss-Newton steps of the full
Jacobian ``J = [dF/dz~0, A]`` from the best z~0 of a scan. The data are visited in blocks of
:data:`BLOCK_POINTS`; a visit ("pass") accumulates the 7 x 7 Gram matrix of ``[A, dA/dz~0, A k - F]``
(the residual of the current k's, so the sums of squares carry no cancellation). Memory is the
data (z~, F) plus the two outputs (fitted force, residual), 32 bytes a point; the outputs hold the
columns of the last pass, from which the fitted force follows without another pass.

Large curves are first fitted on evenly strided subsets (up to :data:`BLOCK_POINTS`, then up to
:data:`CACHE_POINTS` points), each solution starting the next; the angle parts of the energy (the
costly per-point geometry, ~1.6 us a point) are kept in memory for at most :data:`CACHE_POINTS`
points and recomputed in each pass above that (2-3 passes of the whole curve).

Standard errors come from the analytic Jacobian at the solution, ``cov = s^2 (J^T J)^-1`` with
``s^2 = SSR / (N - p)`` (dxi/dz~0 by forward mode); xi's standard errors by the delta method.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.csvio import MAX_FIT_POINTS
from origami_spring.errors import ConvergenceError, invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import check_description, check_z
from origami_spring.geometry.numerics import Dual, derivatives
from origami_spring.mechanics.geometry import check_angle_model, shape_parts, shape_terms
from origami_spring.mechanics.model import compression_energy_part, energy_parts
from origami_spring.mechanics.params import MechanicsParams, xi_from_z0_array
from origami_spring.ranges import CONSTANT_RANGE, Z0_RANGE, check_number

__all__ = ["FIT_PARAMETERS", "MAX_FIT_POINTS", "FitResult", "fit_curve", "read_curve_csv"]

FloatArray = NDArray[np.float64]

#: Fit parameter names (as accepted by ``fixed``) and the JSON/report keys they map to.
FIT_PARAMETERS: dict[str, str] = {
    "z0": "z0",
    "k_c": "k_c_N_per_mm",
    "k_F": "k_F_N_per_rad",
    "k_B": "k_B_N_per_rad",
}
#: Bounds of z~0 during the fit (the free state lies strictly inside (0, 1)).
_Z0_BOUNDS = (1e-3, 0.995)
#: Number of z~0 values of the starting scan.
_Z0_SCAN = 48
#: Points per block of a pass (the per-block arrays stay a few MB).
BLOCK_POINTS = 65_536
#: Largest (subset of a) curve whose angle parts of the energy are kept between passes (32 MB).
CACHE_POINTS = 1 << 20
#: Convergence: every parameter's last step below this fraction of its value (or of its standard error).
_STEP_TOL = 1e-12
#: Convergence also when two passes in a row lower the sum of squares by less than this fraction.
_SSR_TOL = 1e-13
#: Passes of one level before the fit gives up.
_MAX_PASSES = 60
#: The linear constants, in the order of the columns of A.
_LINEAR = ("k_c", "k_F", "k_B")


@dataclass(frozen=True)
class FitResult:
    """Outcome of :func:`fit_curve`.

    Attributes
    ----------
    params : MechanicsParams
        Fitted (and fixed) constants; xi computed from the fitted z~0.
    stderr : dict
        Standard error per :data:`FIT_PARAMETERS` value key and ``xi_F``/``xi_B``; None for fixed
        or inapplicable parameters, inf where the data do not determine a parameter.
    free : tuple of str
        Names of the fitted parameters (``z0``, ``k_c``, ``k_F``, ``k_B``).
    z : (N,) float
        Extension ratios z~ of the data points.
    force_N, fitted_N, residuals_N : (N,) float
        Measured force, model force and fitted - measured, N.
    rmse_N : float
        Root-mean-square residual, N.
    covariance : (p, p) float
        Covariance of the free parameters (order of ``free``).
    description : str
        Length description used for the Eq. (8) prefactor (and for ``length_mm`` input).
    nfev : int
        Passes over the whole curve (each evaluates the model and its Jacobian at every point; the
        starting scan's included when it ran on the whole curve, not on a subset).
    """

    params: MechanicsParams
    stderr: dict[str, float | None]
    free: tuple[str, ...]
    z: FloatArray
    force_N: FloatArray
    fitted_N: FloatArray
    residuals_N: FloatArray
    rmse_N: float
    covariance: FloatArray
    description: str
    nfev: int

    @property
    def points(self) -> int:
        return int(self.z.size)


def read_curve_csv(path: str | Path, design: Design, description: str = "paper") -> tuple[FloatArray, FloatArray]:
    """Read ``force_N`` and ``z`` (or ``length_mm``) columns; returns (z~ (N,), force (N,) N).

    ``length_mm`` is converted with the chosen description, z~ = length / (lambda l_f).
    Every problem raises :class:`InvalidParameterError` naming the file, row and column. Read
    column-wise into typed arrays by :func:`origami_spring.csvio.read_float_columns` (header and
    size checked before loading; at most ``MAX_CSV_BYTES``, 512 MiB).
    """
    from origami_spring.csvio import read_float_columns, read_header  # pyarrow: loaded by the fit only

    p = Path(path)
    desc = check_description(description)
    header = read_header(p, "data") if p.is_file() else []
    if p.is_file() and not ("force_N" in header and ("z" in header or "length_mm" in header)):
        shown = ",".join(header)[:200]
        raise invalid(
            "data", f"{p.name} with columns {shown!r}", "a CSV whose header row names force_N and z (or length_mm)"
        )
    xcol = "z" if "z" in header else "length_mm"
    cols = read_float_columns(p, ("force_N", xcol), name="data", max_rows=MAX_FIT_POINTS)
    xs, ys = cols[xcol], cols["force_N"]
    if xs.size > MAX_FIT_POINTS:
        raise invalid("data", f"{p.name} ({xs.size} rows)", f"at most {MAX_FIT_POINTS} points (thin the curve)")
    x = np.asarray(xs, dtype=np.float64)
    if xcol == "length_mm":
        x = design.z_from_stretch(x, 0.0, desc)
    bad = np.flatnonzero((x < 0.0) | (x >= 1.0))
    if bad.size:  # named by file, line and column, as the reader names a cell that is not a number
        i = int(bad[0])
        allowed = "z~ in [0, 1)" if xcol == "z" else f"a length in [0, {design.length_scale_mm(desc):.6g}) mm"
        raise invalid("data", f"{p.name} line {i + 2} column {xcol}: {float(xs[i])!r}", allowed)
    return check_z(x, "data z"), np.asarray(ys, dtype=np.float64)


@dataclass(frozen=True)
class _Exponents:
    """xi_F, xi_B (0 for RIOS) at one z~0 (ERRATA 10) and their derivatives d xi / d z~0."""

    z0: float
    xi_F: float
    xi_B: float
    dxi_F: float
    dxi_B: float


def _exponents(design: Design, z0: FloatArray, angles: str) -> list[_Exponents]:
    """:class:`_Exponents` at each z~0 of ``z0`` (m,), from one evaluation of the kernel for all of them.

    xi from :func:`~origami_spring.mechanics.params.xi_from_z0_array`; d xi / d z~0 by forward
    mode of ``xi = -z~0 g'(z~0) / g(z~0)``, the root of ``d/dz~ (z~^xi g) = z~^(xi-1) (xi g + z~ g') = 0``
    at z~0 (Eq. 8 at the free state), with g, g', g'' of
    :func:`~origami_spring.mechanics.geometry.shape_parts`.
    """
    model = check_angle_model(angles)
    xi_f, xi_b = xi_from_z0_array(design, z0, model)
    g_f, g_b = derivatives(lambda x: shape_parts(design, x, model), z0, 2)
    x = Dual(z0, np.ones_like(z0))

    def slope(g: list[FloatArray]) -> FloatArray:
        return np.asarray((-(x * Dual(g[1], g[2])) / Dual(g[0], g[1])).d)

    if xi_b is None:
        rows = zip(z0, xi_f, np.zeros_like(z0), slope(g_f), np.zeros_like(z0), strict=True)
    else:
        rows = zip(z0, xi_f, xi_b, slope(g_f), slope(g_b), strict=True)
    return [_Exponents(*(float(v) for v in row)) for row in rows]


def _exponents_at(design: Design, z0: float, angles: str, known: _Exponents | None = None) -> _Exponents:
    """:class:`_Exponents` at one z~0: ``known`` when it is at that z~0, else :func:`_exponents`."""
    if known is not None and known.z0 == z0:
        return known
    return _exponents(design, np.array([z0]), angles)[0]


class _Curve:
    """The points of one level of a fit, visited in blocks, with the angle parts of the energy per block.

    ``g_F``, ``g_B`` and their d/dz~ (:func:`~origami_spring.mechanics.geometry.shape_terms`)
    depend on z~ only; they are computed once when ``cache`` (a small curve) and per pass otherwise,
    then only for the points in tension.
    """

    def __init__(
        self,
        design: Design,
        z: FloatArray,
        force: FloatArray,
        scale: float,
        angles: str,
        cache: bool,
        progress: Callable[[int, int], None] | None = None,
    ):
        self.design = design
        self.progress = progress
        self.passes = 0
        self.z = z
        self.force = force
        self.scale = scale  # lambda l_f, mm
        self.crease = design.primary_crease_length_mm  # C = 2 a n n_pr, mm
        self.angles = angles
        self.blocks = [slice(i, min(i + BLOCK_POINTS, z.size)) for i in range(0, z.size, BLOCK_POINTS)]
        self._cache = [self._terms(b, 0.0) for b in self.blocks] if cache else None

    def _terms(self, block: slice, z_min: float) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """g_F, dg_F/dz~, g_B, dg_B/dz~ of one block, (n,) each; computed where z~ >= z_min and z~ > 0, else 0."""
        zb = self.z[block]
        g_f, dg_f, g_b, dg_b = (np.zeros(zb.size) for _ in range(4))
        idx = np.flatnonzero((zb >= z_min) & (zb > 0.0))
        if idx.size:
            t = shape_terms(self.design, zb[idx], self.angles)
            g_f[idx], dg_f[idx], g_b[idx], dg_b[idx] = t.g_F, t.dg_F, t.g_B, t.dg_B
        return g_f, dg_f, g_b, dg_b

    def columns(self, i: int, z0: float, ex: _Exponents, out: FloatArray) -> None:
        """A and dA/dz~0 of block ``i`` at z~0 into ``out[0:3]`` and ``out[3:6]`` ((7, n); rows k_c, k_F, k_B).

        Each column is C / (lambda l_f) times the z~-derivative of the energy per unit constant
        (:func:`~origami_spring.mechanics.model.compression_energy_part`,
        :func:`~origami_spring.mechanics.model.energy_parts`), N per unit constant; its z~0-derivative
        is ``-C`` in compression and, in tension, ``dxi/dz~0 d/dz~ (ln z~ z~^xi g)`` (d/dxi z~^xi = ln z~ z~^xi).
        """
        block = self.blocks[i]
        zb = self.z[block]
        g_f, dg_f, g_b, dg_b = self._cache[i] if self._cache is not None else self._terms(block, z0)
        factor = self.crease / self.scale
        ten = zb >= z0
        one = np.ones_like(zb)
        comp = compression_energy_part(Dual(zb, one), z0, self.scale)
        zt = np.where(ten, zb, 1.0)
        zd = Dual(zt, one)
        log_z = Dual(np.log(zt), 1.0 / zt)
        e_f, e_b = energy_parts(zd, Dual(g_f, dg_f), Dual(g_b, dg_b), ex.xi_F, ex.xi_B)
        np.copyto(out[0], np.where(ten, 0.0, factor * comp.d))
        np.copyto(out[3], np.where(ten, 0.0, -self.crease))
        np.copyto(out[1], np.where(ten, factor * e_f.d, 0.0))
        np.copyto(out[4], np.where(ten, (factor * ex.dxi_F) * (log_z * e_f).d, 0.0))
        if self.design.rigidized:
            out[2] = 0.0
            out[5] = 0.0
        else:
            np.copyto(out[2], np.where(ten, factor * e_b.d, 0.0))
            np.copyto(out[5], np.where(ten, (factor * ex.dxi_B) * (log_z * e_b).d, 0.0))

    def gram(self, z0: float, ex: _Exponents, k: FloatArray, keep: tuple[FloatArray, FloatArray] | None) -> FloatArray:
        """One pass: the (7, 7) Gram matrix of ``[A, dA/dz~0, A k - F]`` over every point.

        With ``keep`` the columns are stored on the way: ``keep[0] = A_c + A_F`` (disjoint
        branches), ``keep[1] = A_B``, so the fitted force at this z~0 needs no further pass.
        """
        self.passes += 1
        g = np.zeros((7, 7))
        m = np.empty((7, BLOCK_POINTS))
        for i, block in enumerate(self.blocks):
            mb = m[:, : block.stop - block.start]
            self.columns(i, z0, ex, mb)
            np.subtract(k @ mb[:3], self.force[block], out=mb[6])
            g += mb @ mb.T
            if keep is not None:
                np.add(mb[0], mb[1], out=keep[0][block])
                keep[1][block] = mb[2]
            if self.progress is not None:
                self.progress(block.stop, self.z.size)
        return g


def _solve(m: FloatArray, rhs: FloatArray) -> FloatArray:
    """Least-squares solution of a small symmetric system, equilibrated by its diagonal."""
    d = np.sqrt(np.abs(np.diag(m)))
    d[d == 0.0] = 1.0
    if not (np.isfinite(m).all() and np.isfinite(rhs).all()):
        raise ConvergenceError("least squares did not converge: the model overflows at these data")
    try:
        x = np.linalg.lstsq(m / np.outer(d, d), rhs / d, rcond=None)[0]
    except np.linalg.LinAlgError:
        raise ConvergenceError("least squares did not converge: singular normal equations") from None
    return np.asarray(x / d)


@dataclass(frozen=True)
class _State:
    """The projected solution at one z~0: best k's, SSR, and the normal equations of the free parameters."""

    z0: float
    ex: _Exponents
    k: FloatArray  # (3,) all linear constants (fixed ones at their values, k_B = 0 for RIOS)
    dk: FloatArray  # (3,) the correction of this pass to the k's it started from
    ssr: float
    jtj: FloatArray  # (p, p), order of the free parameters
    jtr: FloatArray  # (p,)


def _project(
    z0: float, ex: _Exponents, k_in: FloatArray, g: FloatArray, lin: NDArray[np.bool_], z0_free: bool
) -> _State:
    """Best free k's at this z~0 from a pass's Gram matrix, and the Gauss-Newton model around them.

    The pass's columns are ``M = [A, dA/dz~0, r]`` with ``r = A k_in - F``; the residual of
    ``k = k_in + dk`` is ``M v`` with ``v = (dk, 0, 1)`` and the Jacobian ``J = M T`` with ``T``
    selecting ``dA/dz~0 k`` (z~0) and the free columns of A.
    """
    dk = np.zeros(3)
    if lin.any():
        dk[lin] = _solve(g[:3, :3][np.ix_(lin, lin)], -g[:3, 6][lin])
    k = k_in + dk
    v = np.concatenate([dk, np.zeros(3), [1.0]])
    cols = ([np.concatenate([np.zeros(3), k, [0.0]])] if z0_free else []) + [np.eye(7)[j] for j in np.flatnonzero(lin)]
    t = np.stack(cols, axis=1)
    gt = g @ t
    ssr = float(v @ g @ v)
    return _State(z0, ex, k, dk, max(ssr, 0.0), t.T @ gt, gt.T @ v)


def _converged(st: _State, step: FloatArray, lin: NDArray[np.bool_], z0_free: bool) -> bool:
    """Every free parameter's last change (the pass's dk, the proposed z~0 step) is negligible."""
    dof_scale = np.sqrt(np.abs(np.diag(_pinv(st.jtj))) * st.ssr)
    values = ([st.z0] if z0_free else []) + list(st.k[lin])
    changes = ([step[0]] if z0_free else []) + list(st.dk[lin])
    return all(abs(c) <= _STEP_TOL * max(abs(v), float(s)) for c, v, s in zip(changes, values, dof_scale, strict=True))


def _pinv(m: FloatArray) -> FloatArray:
    d = np.sqrt(np.abs(np.diag(m)))
    d[d == 0.0] = 1.0
    return np.asarray(np.linalg.pinv(m / np.outer(d, d)) / np.outer(d, d))


def _scan(curve: _Curve, k_fixed: FloatArray, lin: NDArray[np.bool_]) -> _State:
    """Start of the refinement: of :data:`_Z0_SCAN` evenly spaced z~0, the projected state with the least SSR.

    The exponents of the whole grid come from one vectorised evaluation of the kernel.
    """
    lo, hi = _Z0_BOUNDS
    grid = np.linspace(max(lo, float(curve.z.min())), min(hi, float(curve.z.max())), _Z0_SCAN)
    best: _State | None = None
    for ex in _exponents(curve.design, grid, curve.angles):
        st = _project(ex.z0, ex, k_fixed, curve.gram(ex.z0, ex, k_fixed, None), lin, False)
        if best is None or st.ssr < best.ssr:
            best = st
    assert best is not None
    return best


def _refine(
    curve: _Curve,
    z0: float,
    k: FloatArray,
    lin: NDArray[np.bool_],
    z0_free: bool,
    keep: tuple[FloatArray, FloatArray] | None,
    known: _Exponents | None = None,
) -> _State:
    """Levenberg-Marquardt on z~0 with the k's projected in every pass; returns the final state.

    With ``keep`` the last pass is at the returned z~0 (its columns are in ``keep``). ``known``:
    exponents already computed (used when they are at the starting z~0).
    """
    lo, hi = _Z0_BOUNDS
    z0 = min(max(z0, lo), hi)
    ex = _exponents_at(curve.design, z0, curve.angles, known)
    st = _project(z0, ex, k, curve.gram(z0, ex, k, keep), lin, z0_free)
    passes, kept_z0, mu, stalled = 1, z0, 0.0, 0
    while True:
        if passes >= _MAX_PASSES:
            raise ConvergenceError(f"least squares did not converge in {_MAX_PASSES} passes over the data")
        a = st.jtj + mu * np.diag(np.diag(st.jtj))
        step = _solve(a, -st.jtr)
        new_z0 = min(max(st.z0 + float(step[0]), lo), hi) if z0_free else st.z0
        step_z0 = np.array([new_z0 - st.z0])
        if _converged(st, step_z0, lin, z0_free) or stalled >= 2 or mu > 1e10:
            break  # steps below tolerance, or two passes gaining nothing (an ill-conditioned problem's rounding)
        new_k = st.k.copy()
        new_k[lin] += step[1:] if z0_free else step
        new_ex = _exponents_at(curve.design, new_z0, curve.angles, st.ex)
        trial = _project(new_z0, new_ex, new_k, curve.gram(new_z0, new_ex, new_k, keep), lin, z0_free)
        passes += 1
        kept_z0 = new_z0
        if trial.ssr <= st.ssr * (1.0 + 1e-13) or new_z0 == st.z0:
            stalled = stalled + 1 if st.ssr - trial.ssr <= _SSR_TOL * st.ssr else 0
            st, mu = trial, (0.0 if mu < 1e-6 else mu / 10.0)
        else:
            stalled += 1
            mu = 1e-3 if mu == 0.0 else mu * 10.0
    if keep is not None and kept_z0 != st.z0:  # the last pass was a rejected trial: keep the columns at st.z0
        st = _project(st.z0, st.ex, st.k, curve.gram(st.z0, st.ex, st.k, keep), lin, z0_free)
    return st


def fit_curve(
    design: Design,
    z: ArrayLike,
    force_N: ArrayLike,
    *,
    fixed: Mapping[str, float] | None = None,
    description: str = "paper",
    angles: str = "paper",
    progress: Callable[[int, int], None] | None = None,
) -> FitResult:
    """Fit Eqs. (6)-(8) to a measured curve (at most :data:`MAX_FIT_POINTS` points).

    ``design`` is the tested spring (its size sets F = 2 a n n_pr F~ and lambda l_f); ``z`` (N,)
    the extension ratios z~ in [0, 1); ``force_N`` (N,) the measured axial force, N (negative in
    compression, positive in tension). ``fixed`` holds any of ``z0``, ``k_c``, ``k_F``, ``k_B``
    (IOS only) at given values; ``description`` ("paper" | "geometric") chooses the lambda of the
    Eq. (8) prefactor, ``angles`` ("paper" | "dihedral") the folding angles (default the paper's
    omega1 = phi + phi'). ``progress(done, total)`` gets the points of the whole curve visited so
    far in the current pass (a fit of 10^7 points makes 2-4 passes of ~12 s).

    Memory is ~32 bytes a point besides the inputs' own; see the module docstring for the method.
    """
    desc = check_description(description)
    model = check_angle_model(angles)
    zz = check_z(z, "data z")
    ff = np.asarray(force_N, dtype=np.float64).ravel()
    if ff.shape != zz.shape:
        raise invalid("force_N", f"{ff.size} values", f"one force per z ({zz.size})")
    if zz.size > MAX_FIT_POINTS:
        raise invalid("data", f"{zz.size} points", f"at most {MAX_FIT_POINTS} points (thin the curve)")
    if not np.all(np.isfinite(ff)):
        raise invalid("force_N", "non-finite values", "finite numbers")
    names = ["z0", "k_c", "k_F"] + ([] if design.rigidized else ["k_B"])
    fix = dict(fixed or {})
    for key, value in fix.items():
        if key not in names:
            raise invalid("fixed", key, "one of " + ", ".join(names))
        if key == "z0":
            check_number("fixed z0", value, Z0_RANGE, "a free extension ratio z~0")
        else:
            check_number(f"fixed {key}", value, CONSTANT_RANGE, "a model constant (N/mm or N/rad)")
    free = tuple(n for n in names if n not in fix)
    if not free:
        raise invalid("fixed", ",".join(fix), "at least one free parameter")
    if zz.size <= len(free):
        raise invalid("data", f"{zz.size} points", f"more points than free parameters ({len(free)}: {', '.join(free)})")
    n_neg, n_pos = int(np.count_nonzero(ff < 0)), int(np.count_nonzero(ff > 0))
    need_comp = "k_c" in free or "z0" in free
    need_ten = any(n in free for n in ("k_F", "k_B")) or "z0" in free
    if (need_comp and n_neg == 0) or (need_ten and n_pos == 0):
        side = "tension (every force_N >= 0)" if n_neg == 0 else "compression (every force_N <= 0)"
        raise invalid(
            "data",
            f"all {zz.size} points on one side of z~0: {side}",
            "points on both sides of the free state (F < 0 and F > 0), or fix the other branch's parameters",
        )
    scale = design.length_scale_mm(desc)
    lin = np.array([n in free for n in _LINEAR])
    z0_free = "z0" in free
    k = np.array([float(fix.get(n, 0.0)) for n in _LINEAR])
    z0 = float(fix.get("z0", 0.0))
    ex: _Exponents | None = None
    fitted = np.empty_like(zz)
    residuals = np.empty_like(zz)
    strides = [math.ceil(zz.size / size) for size in (BLOCK_POINTS, CACHE_POINTS) if zz.size > size] + [1]
    for level, stride in enumerate(strides):
        sub_z, sub_f = zz[::stride], ff[::stride]
        last = stride == 1
        curve = _Curve(design, sub_z, sub_f, scale, model, sub_z.size <= CACHE_POINTS, progress if last else None)
        if level == 0 and z0_free:
            start = _scan(curve, k, lin)
            z0, k, ex = start.z0, start.k, start.ex
        st = _refine(curve, z0, k, lin, z0_free, (fitted, residuals) if last else None, ex)
        z0, k, ex = st.z0, st.k, st.ex
    # the fitted force from the last pass's columns (fitted = A_c + A_F, residuals = A_B there)
    for block in curve.blocks:
        ten = zz[block] >= z0
        f = fitted[block]
        f *= np.where(ten, k[1], k[0])
        f += k[2] * residuals[block]
        np.subtract(f, ff[block], out=residuals[block])
    ssr = float(residuals @ residuals)
    p = len(free)
    s2 = ssr / (zz.size - p)
    if np.linalg.matrix_rank(st.jtj) < p:
        cov = np.full((p, p), np.inf)
    else:
        cov = np.linalg.inv(st.jtj) * s2
    se = dict(zip(free, np.sqrt(np.abs(np.diag(cov))), strict=True))
    ex = st.ex
    xi_f, xi_b = ex.xi_F, (None if design.rigidized else ex.xi_B)  # xi_from_z0 at the fitted z~0
    stderr: dict[str, float | None] = {FIT_PARAMETERS[n]: (float(se[n]) if n in se else None) for n in FIT_PARAMETERS}
    se_z0 = float(se["z0"]) if "z0" in se else None  # delta method with the analytic d xi / d z~0
    stderr["xi_F"] = None if se_z0 is None else abs(ex.dxi_F) * se_z0
    stderr["xi_B"] = None if se_z0 is None or xi_b is None else abs(ex.dxi_B) * se_z0
    params = MechanicsParams(
        z0=z0,
        k_c_N_per_mm=float(k[0]),
        k_F_N_per_rad=float(k[1]),
        k_B_N_per_rad=None if design.rigidized else float(k[2]),
        xi_F=xi_f,
        xi_B=xi_b,
        xi_F_paper=None,
        xi_B_paper=None,
        source=f"least-squares fit of {zz.size} points ({desc} description)"
        + (f"; fixed {', '.join(sorted(fix))}" if fix else ""),
        angles=model,
    )
    return FitResult(
        params=params,
        stderr=stderr,
        free=free,
        z=zz,
        force_N=ff,
        fitted_N=fitted,
        residuals_N=residuals,
        rmse_N=math.sqrt(ssr / zz.size),
        covariance=cov,
        description=desc,
        nfev=curve.passes,
    )
