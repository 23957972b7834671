"""Least-squares fit of a measured force-extension curve to Eqs. (6)-(8).

Free parameters (any may be fixed): ``z0`` and ``k_c`` (set by the compression branch, Eq. 6),
``k_F`` and, for IOS, ``k_B`` (tension branch, Eq. 8). xi_F, xi_B are not free: they follow from
z~0 (ERRATA 10). The model is linear in the k's for a given z~0, so the start is found by a scan
over z~0 with linear least squares, then :func:`scipy.optimize.least_squares` refines all free
parameters together. Standard errors come from the Jacobian at the solution,
``cov = s^2 (J^T J)^-1`` with ``s^2 = SSR / (N - p)``; xi's standard errors by the delta method.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.errors import ConvergenceError, invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import check_description, check_z
from origami_spring.geometry.numerics import Dual
from origami_spring.mechanics.geometry import check_angle_model, shape_terms
from origami_spring.mechanics.model import compression_energy_part, energy_parts
from origami_spring.mechanics.params import MechanicsParams, xi_from_z0

__all__ = ["FIT_PARAMETERS", "FitResult", "fit_curve", "read_curve_csv"]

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
        Model evaluations of the refinement.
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


#: Most points of one fit: the least squares holds ~400 bytes per point (10^6 points: ~0.6 GB
#: peak and ~15 s on a 2-core machine, benchmarks/bench_fit_memory.py).
MAX_FIT_POINTS = 1_000_000


def read_curve_csv(path: str | Path, design: Design, description: str = "paper") -> tuple[FloatArray, FloatArray]:
    """Read ``force_N`` and ``z`` (or ``length_mm``) columns; returns (z~ (N,), force (N,) N).

    ``length_mm`` is converted with the chosen description, z~ = length / (lambda l_f).
    Every problem raises :class:`InvalidParameterError` naming the file, row and column. Read
    column-wise into typed arrays by :func:`origami_spring.csvio.read_float_columns` (header and
    size checked before loading; at most ``MAX_CSV_BYTES``, 512 MiB).
    """
    from origami_spring.csvio import read_float_columns, read_header

    p = Path(path)
    desc = check_description(description)
    header = read_header(p, "data") if p.is_file() else []
    xcol = "z" if "z" in header else "length_mm"
    cols = read_float_columns(p, ("force_N", xcol), name="data", max_rows=MAX_FIT_POINTS)
    xs, ys = cols[xcol], cols["force_N"]
    if xs.size > MAX_FIT_POINTS:
        raise invalid("data", f"{p.name} ({xs.size} rows)", f"at most {MAX_FIT_POINTS} points (thin the curve)")
    x = np.asarray(xs, dtype=np.float64)
    if xcol == "length_mm":
        x = design.z_from_stretch(x, 0.0, desc)
    z = check_z(x, "data z" if xcol == "z" else "data length_mm / (lambda l_f)")
    return z, np.asarray(ys, dtype=np.float64)


@dataclass(frozen=True)
class _Problem:
    design: Design
    z: FloatArray
    force: FloatArray
    g_F: Dual  # angle parts of the tension energy and their d/dz~ at every point (0 at z~ = 0)
    g_B: Dual
    length_scale: float  # lambda l_f, mm
    crease: float  # 2 a n n_pr, mm
    angles: str

    def columns(self, z0: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Force per unit k_c, k_F, k_B at every point (N per unit constant) for this z~0.

        Each is ``2 a n n_pr / (lambda l_f)`` times the z~-derivative of the energy per unit
        constant (:func:`~origami_spring.mechanics.model.compression_energy_part`,
        :func:`~origami_spring.mechanics.model.energy_parts`): the Jacobian of the model force with
        respect to the linear constants.
        """
        xi_f, xi_b = xi_from_z0(self.design, z0, self.angles)
        ten = self.z >= z0
        zd = Dual(np.where(ten, self.z, 1.0), np.ones_like(self.z))
        factor = self.crease / self.length_scale
        e_f, e_b = energy_parts(zd, self.g_F, self.g_B, xi_f, 0.0 if xi_b is None else xi_b)
        comp = compression_energy_part(Dual(self.z, np.ones_like(self.z)), z0, self.length_scale)
        cf = np.where(ten, factor * e_f.d, 0.0)
        cb = np.zeros_like(self.z) if xi_b is None else np.where(ten, factor * e_b.d, 0.0)
        return np.where(ten, 0.0, factor * comp.d), cf, cb


def _problem(design: Design, z: FloatArray, force: FloatArray, description: str, angles: str) -> _Problem:
    pos = z > 0
    g_f, dg_f, g_b, dg_b = (np.zeros_like(z) for _ in range(4))
    if pos.any():
        t = shape_terms(design, z[pos], angles)
        g_f[pos], dg_f[pos], g_b[pos], dg_b[pos] = t.g_F, t.dg_F, t.g_B, t.dg_B
    return _Problem(
        design,
        z,
        force,
        Dual(g_f, dg_f),
        Dual(g_b, dg_b),
        design.length_scale_mm(description),
        design.primary_crease_length_mm,
        angles,
    )


def fit_curve(
    design: Design,
    z: ArrayLike,
    force_N: ArrayLike,
    *,
    fixed: Mapping[str, float] | None = None,
    description: str = "paper",
    angles: str = "paper",
) -> FitResult:
    """Fit Eqs. (6)-(8) to a measured curve.

    Parameters
    ----------
    design : Design
        The tested spring (its size sets F = 2 a n n_pr F~ and lambda l_f).
    z : (N,) float
        Extension ratios z~ in [0, 1).
    force_N : (N,) float
        Measured axial force, N (negative in compression, positive in tension).
    fixed : mapping, optional
        Parameters held at given values: any of ``z0``, ``k_c``, ``k_F``, ``k_B`` (IOS only).
    description : "paper" | "geometric"
        lambda of the Eq. (8) prefactor.
    angles : "paper" | "dihedral"
        Folding angles of the model (default the paper's omega1 = phi + phi').
    """
    desc = check_description(description)
    model = check_angle_model(angles)
    zz = check_z(z, "data z")
    ff = np.asarray(force_N, dtype=np.float64).ravel()
    if ff.shape != zz.shape:
        raise invalid("force_N", f"{ff.size} values", f"one force per z ({zz.size})")
    if not np.all(np.isfinite(ff)):
        raise invalid("force_N", "non-finite values", "finite numbers")
    names = ["z0", "k_c", "k_F"] + ([] if design.rigidized else ["k_B"])
    fix = dict(fixed or {})
    for key, value in fix.items():
        if key not in names:
            raise invalid("fixed", key, "one of " + ", ".join(names))
        if not (isinstance(value, (int, float)) and math.isfinite(value)):
            raise invalid(f"fixed {key}", value, "a finite number")
    if "z0" in fix and not (0.0 < fix["z0"] < 1.0):
        raise invalid("fixed z0", fix["z0"], "a free extension ratio in (0, 1)")
    free = tuple(n for n in names if n not in fix)
    if not free:
        raise invalid("fixed", ",".join(fix), "at least one free parameter")
    if zz.size <= len(free):
        raise invalid("data", f"{zz.size} points", f"more points than free parameters ({len(free)}: {', '.join(free)})")
    n_neg, n_pos = int(np.sum(ff < 0)), int(np.sum(ff > 0))
    need_comp = "k_c" in free or "z0" in free
    need_ten = any(n in free for n in ("k_F", "k_B")) or "z0" in free
    if (need_comp and n_neg == 0) or (need_ten and n_pos == 0):
        side = "tension (every force_N >= 0)" if n_neg == 0 else "compression (every force_N <= 0)"
        raise invalid(
            "data",
            f"all {zz.size} points on one side of z~0: {side}",
            "points on both sides of the free state (F < 0 and F > 0), or fix the other branch's parameters",
        )
    prob = _problem(design, zz, ff, desc, model)

    def linear_ks(z0: float) -> tuple[dict[str, float], float]:
        cols = dict(zip(("k_c", "k_F", "k_B"), prob.columns(z0), strict=True))
        rhs = ff - sum((fix[n] * cols[n] for n in ("k_c", "k_F", "k_B") if n in fix), np.zeros_like(ff))
        kn = [n for n in ("k_c", "k_F", "k_B") if n in free]
        if not kn:
            return {}, float(rhs @ rhs)
        a = np.stack([cols[n] for n in kn], axis=1)
        sol, *_ = np.linalg.lstsq(a, rhs, rcond=None)
        r = a @ sol - rhs
        return dict(zip(kn, (float(s) for s in sol), strict=True)), float(r @ r)

    if "z0" in fix:
        start_z0 = float(fix["z0"])
    else:
        lo, hi = _Z0_BOUNDS
        grid = np.linspace(max(lo, float(zz.min())), min(hi, float(zz.max())), _Z0_SCAN)
        start_z0 = float(grid[int(np.argmin([linear_ks(float(g))[1] for g in grid]))])
    start_k, _ = linear_ks(start_z0)
    x0 = np.array([start_z0 if n == "z0" else start_k[n] for n in free])

    def full(x: FloatArray) -> dict[str, float]:
        vals = dict(fix)
        vals.update(zip(free, (float(v) for v in x), strict=True))
        return vals

    def residual(x: FloatArray) -> FloatArray:
        v = full(x)
        comp, cf, cb = prob.columns(v["z0"])
        out = v["k_c"] * comp + v["k_F"] * cf - ff
        if not design.rigidized:
            out = out + v["k_B"] * cb
        return np.asarray(out)

    lower = np.array([_Z0_BOUNDS[0] if n == "z0" else -np.inf for n in free])
    upper = np.array([_Z0_BOUNDS[1] if n == "z0" else np.inf for n in free])
    x0 = np.clip(x0, lower + 1e-12, upper - 1e-12)
    from scipy.optimize import least_squares  # ~0.5 s: loaded by the fit only

    sol = least_squares(residual, x0, jac="3-point", bounds=(lower, upper), x_scale="jac", method="trf")
    if sol.status <= 0:
        raise ConvergenceError(f"least squares did not converge: {sol.message}")
    vals = full(sol.x)
    res = np.asarray(residual(sol.x))
    dof = zz.size - len(free)
    s2 = float(res @ res) / dof
    jac = np.asarray(sol.jac)
    jtj = jac.T @ jac
    if np.linalg.matrix_rank(jtj) < len(free):
        cov = np.full((len(free), len(free)), np.inf)
    else:
        cov = np.linalg.inv(jtj) * s2
    se = dict(zip(free, np.sqrt(np.abs(np.diag(cov))), strict=True))
    xi_f, xi_b = xi_from_z0(design, vals["z0"], model)
    stderr: dict[str, float | None] = {FIT_PARAMETERS[n]: (float(se[n]) if n in se else None) for n in FIT_PARAMETERS}
    if design.rigidized:
        stderr["k_B_N_per_rad"] = None
    stderr["xi_F"], stderr["xi_B"] = None, None
    if "z0" in se:
        h = 1e-6
        zp, zm = min(vals["z0"] + h, _Z0_BOUNDS[1]), max(vals["z0"] - h, _Z0_BOUNDS[0])
        xp, xm = xi_from_z0(design, zp, model), xi_from_z0(design, zm, model)
        stderr["xi_F"] = abs((xp[0] - xm[0]) / (zp - zm)) * float(se["z0"])
        if xp[1] is not None and xm[1] is not None:
            stderr["xi_B"] = abs((xp[1] - xm[1]) / (zp - zm)) * float(se["z0"])
    params = MechanicsParams(
        z0=vals["z0"],
        k_c_N_per_mm=vals["k_c"],
        k_F_N_per_rad=vals["k_F"],
        k_B_N_per_rad=None if design.rigidized else vals["k_B"],
        xi_F=xi_f,
        xi_B=xi_b,
        xi_F_paper=None,
        xi_B_paper=None,
        source=f"least-squares fit of {zz.size} points ({desc} description)"
        + (f"; fixed {', '.join(sorted(fix))}" if fix else ""),
        angles=model,
    )
    fitted = res + ff
    return FitResult(
        params=params,
        stderr=stderr,
        free=free,
        z=zz,
        force_N=ff,
        fitted_N=fitted,
        residuals_N=res,
        rmse_N=float(np.sqrt(np.mean(res**2))),
        covariance=cov,
        description=desc,
        nfev=int(sol.nfev),
    )
