"""Calibrate the crease stiffness kappa_F to a force curve (measured, or Table S2's Eq. 8 preset).

Least squares on the end force over a range of paper extension ratios. A first run scales
kappa_F by ``sum(F_sim F_ref) / sum(F_sim^2)`` (force proportional to kappa_F); after that the
force is taken as affine in kappa_F between the last two runs (the bending hinges and bars add a
part that does not scale), and the least-squares kappa_F of that secant model is re-run, a few
times (secant iteration).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import ConvergenceError, invalid
from origami_spring.geometry.design import Design
from origami_spring.solver import SolverOptions, stretch
from origami_spring.solver.model import Stiffness, build_model
from origami_spring.solver.results import path_table

__all__ = ["Calibration", "calibrate_crease_stiffness", "table_s2_force"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Calibration:
    """Result of :func:`calibrate_crease_stiffness`.

    Attributes
    ----------
    stiffness : Stiffness, with the calibrated kappa_F (N/rad).
    factors : tuple of float, kappa_F / its starting value at each run after the first.
    rms_N : float, RMS force misfit over the fitted z~ points at the last run, N.
    z : (m,) float, the fitted z~ points; force_sim_N, force_ref_N : (m,) float, N.
    """

    stiffness: Stiffness
    factors: tuple[float, ...]
    rms_N: float
    z: FloatArray
    force_sim_N: FloatArray
    force_ref_N: FloatArray


def table_s2_force(design: Design) -> Callable[[FloatArray], FloatArray]:
    """The preset force curve F(z~) in N (Eq. 8 with Table S2's constants, mechanics module)."""
    from origami_spring.mechanics import force_N, preset_params

    params = preset_params(design)
    return lambda z: force_N(design, params, z)


def calibrate_crease_stiffness(
    design: Design,
    reference: Callable[[FloatArray], FloatArray] | None = None,
    *,
    z_max: float = 0.6,
    tie: str = "vertices",
    iterations: int = 3,
    steps: int = 30,
) -> Calibration:
    """Fit kappa_F so the simulated end force matches ``reference(z~)`` (N) on [z~0, z_max].

    ``reference`` defaults to :func:`table_s2_force`. z_max defaults to 0.6, below where the
    tie locks (docs/solver.md), since Eq. 8 has no locking.
    """
    ref = table_s2_force(design) if reference is None else reference
    model = build_model(design, tie=tie)
    if not (model.z0 < z_max < 1.0):
        raise invalid("z_max", z_max, f"a number in ({model.z0:g}, 1)")
    z_fit = np.linspace(model.z0, z_max, 12)[1:]
    f_ref = np.asarray(ref(z_fit), dtype=float)

    def simulate(kappa: float) -> FloatArray:
        st = model.stiffness.with_crease(kappa, "calibration run")
        m = build_model(design, tie=tie, stiffness=st)
        c = path_table(stretch(m, design.stretch_mm(z_max, m.z0, "paper"), SolverOptions(steps=steps)))
        return np.asarray(np.interp(z_fit, c["z"], c["force_N"]), dtype=float)

    kappas = [model.stiffness.crease_N_per_rad]
    forces = [simulate(kappas[0])]
    s0 = float(forces[0] @ f_ref / (forces[0] @ forces[0]))  # first guess: force proportional to kappa
    if not (math.isfinite(s0) and s0 > 0):
        raise invalid("reference", "force curve", "a positive force curve in tension")
    kappas.append(kappas[0] * s0)
    forces.append(simulate(kappas[1]))
    for _ in range(iterations):
        # force affine in kappa between the last two runs: F = F_b + (kappa - k_b) A; least squares
        ka, kb = kappas[-2], kappas[-1]
        slope = (forces[-1] - forces[-2]) / (kb - ka)
        step = float(slope @ (f_ref - forces[-1]) / (slope @ slope))
        k_new = kb + step
        if not (math.isfinite(k_new) and k_new > 0):
            raise ConvergenceError(
                f"calibrating the crease stiffness of {design.name} (n = {design.cells}, tie {tie!r}) to its force "
                f"curve: the fit left the positive stiffnesses (next kappa_F {k_new:.3g} N/rad after "
                f"{', '.join(f'{k:.3g}' for k in kappas)}); this spring's curve is not reached by the crease "
                "stiffness alone"
            )
        kappas.append(k_new)
        forces.append(simulate(k_new))
        if abs(step) < 1e-3 * kb:
            break
    misfit = [float(np.sqrt(np.mean((f - f_ref) ** 2))) for f in forces]
    best = int(np.argmin(misfit))  # the path is only piecewise smooth in kappa (snaps): keep the best run
    stiff = model.stiffness.with_crease(
        kappas[best], f"calibrated to a force curve on z~ in [{model.z0:g}, {z_max:g}] (least squares)"
    )
    return Calibration(stiff, tuple(k / kappas[0] for k in kappas[1:]), misfit[best], z_fit, forces[best], f_ref)
