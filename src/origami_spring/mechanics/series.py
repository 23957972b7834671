"""Segments in series: one end force through every segment of a :class:`SpringDesign`.

Series laws (quasi-static, massless segments glued end to end):

* the same axial force F (N) acts in every segment; segment i sits at the z~_i with
  ``force_N(design_i, params_i, z~_i) = F`` (Eqs. 6-8). The model is increasing in z~ on both
  branches (Eq. 6 below z~0, Eq. 8 above), so the root is unique and found by bisection on
  ``[0, Z_HI]``, vectorised over the forces, to the last bit of z~;
* extensions add: ``z = sum_i lambda_i l_f,i z~_i`` (Eq. 5 per segment, either description);
* twists add with the chirality's sign: ``theta = sum_i s_i n_i theta~(z~_i)``, s = +1 right, -1 left;
* stiffness in series: ``1/K = sum_i 1/K_i`` with ``K_i = dF/dz_i`` (N/mm).

Because F = 2 a n n_pr F~ does not depend on n (ERRATA 11), the force curve of a segment depends on
its type only; each distinct segment design is solved once.

A *kinematic* state (every segment at the same z~, no mechanics) is :func:`kinematic_state`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design, check_description
from origami_spring.geometry.kinematics import check_z, kinematics
from origami_spring.geometry.segments import SpringDesign
from origami_spring.mechanics.model import force_N, stiffness_N_per_mm
from origami_spring.mechanics.params import MechanicsParams, preset_params

__all__ = [
    "BISECTION_STEPS",
    "MAX_FORCES",
    "Z_HI",
    "SeriesState",
    "kinematic_state",
    "segment_z_at_force",
    "series_equilibrium",
    "series_params",
]

FloatArray = NDArray[np.float64]

#: Upper end of the z~ bracket (z~ = 1 is the unreachable fully unfolded state; F -> inf there).
Z_HI: float = 1.0 - 1e-9
#: Bisection steps: 2^-64 of the bracket is below the spacing of doubles near 1, so the bracket
#: collapses to adjacent floats.
BISECTION_STEPS: int = 64
#: Largest number of forces in one call (each bisection step evaluates Eq. 8 at every force; one
#: million forces take about a minute, so this keeps a call under a few seconds).
MAX_FORCES: int = 100_000


@dataclass(frozen=True)
class SeriesState:
    """State of a segmented spring at m load states, S segments. Arrays (m,) or (m, S).

    Attributes
    ----------
    spring : SpringDesign
    force_N : (m,) float, the end force, N; NaN for a kinematic state (no mechanics).
    z : (m, S) float, extension ratio z~ of every segment.
    twist_rad_paper, twist_rad_geometric : (m, S) float, each segment's twist with its chirality's
        sign, rad (Eq. 1 with Eq. 4 / the lattice, ERRATA 5).
    length_mm_paper, length_mm_geometric : (m, S) float, each segment's length z, mm (Eq. 5, ERRATA 6).
    stiffness_N_per_mm : (m,) float, series stiffness dF/dz of the whole spring, N/mm; NaN for a
        kinematic state.
    segment_stiffness_N_per_mm : (m, S) float, each segment's dF/dz_i, N/mm (NaN when kinematic).
    description : the description the forces were solved in ("paper" or "geometric"; Eq. 8's
        prefactor and Eq. 6's length scale), or "kinematic".
    """

    spring: SpringDesign
    force_N: FloatArray
    z: FloatArray
    twist_rad_paper: FloatArray
    twist_rad_geometric: FloatArray
    length_mm_paper: FloatArray
    length_mm_geometric: FloatArray
    stiffness_N_per_mm: FloatArray
    segment_stiffness_N_per_mm: FloatArray
    description: str

    def twist_rad(self, description: str = "paper") -> FloatArray:
        """Total signed twist of the spring, (m,) rad: sum of the segments' signed twists."""
        return np.asarray(self.segment_twist_rad(description).sum(axis=1))

    def length_mm(self, description: str = "paper") -> FloatArray:
        """Total length, (m,) mm: sum of the segments' lengths."""
        return np.asarray(self.segment_length_mm(description).sum(axis=1))

    def segment_twist_rad(self, description: str = "paper") -> FloatArray:
        """(m, S) signed twist of each segment, rad."""
        return self.twist_rad_paper if check_description(description) == "paper" else self.twist_rad_geometric

    def segment_length_mm(self, description: str = "paper") -> FloatArray:
        """(m, S) length of each segment, mm."""
        return self.length_mm_paper if check_description(description) == "paper" else self.length_mm_geometric


def _state(
    spring: SpringDesign,
    z: FloatArray,
    force: FloatArray,
    seg_k: FloatArray,
    description: str,
) -> SeriesState:
    m, n_seg = z.shape
    tw_p, tw_g, ln_p, ln_g = (np.empty((m, n_seg)) for _ in range(4))
    for i, d in enumerate(spring.designs()):
        kin = kinematics(d, z[:, i])
        s = spring.segments[i].sign
        tw_p[:, i], tw_g[:, i] = s * kin.twist_paper, s * kin.twist_geometric
        ln_p[:, i], ln_g[:, i] = kin.length_paper_mm, kin.length_geometric_mm
    with np.errstate(divide="ignore"):
        total_k = 1.0 / np.sum(1.0 / seg_k, axis=1)
    return SeriesState(
        spring=spring,
        force_N=force,
        z=z,
        twist_rad_paper=tw_p,
        twist_rad_geometric=tw_g,
        length_mm_paper=ln_p,
        length_mm_geometric=ln_g,
        stiffness_N_per_mm=np.asarray(total_k, dtype=np.float64),
        segment_stiffness_N_per_mm=seg_k,
        description=description,
    )


def kinematic_state(spring: SpringDesign, z: ArrayLike) -> SeriesState:
    """Every segment at the same z~ (float or (m,) in [0, 1)): a kinematic state, no forces."""
    zz = check_z(z)
    n_seg = len(spring.segments)
    zs = np.repeat(zz[:, None], n_seg, axis=1)
    nan = np.full(zz.size, math.nan)
    return _state(spring, zs, nan, np.full((zz.size, n_seg), math.nan), "kinematic")


def series_params(spring: SpringDesign, params: Sequence[MechanicsParams] | None = None) -> tuple[MechanicsParams, ...]:
    """One :class:`MechanicsParams` per segment: Table S2 presets when ``params`` is None."""
    if params is None:
        return tuple(preset_params(d) for d in spring.designs())
    out = tuple(params)
    if len(out) != len(spring.segments):
        raise invalid("params", f"{len(out)} parameter sets", f"one per segment ({len(spring.segments)})")
    return out


def segment_z_at_force(
    design: Design, params: MechanicsParams, force: ArrayLike, description: str = "paper"
) -> FloatArray:
    """z~ at which ``design`` carries the axial force ``force`` (N, float or (m,)); (m,) float.

    Bisection on [0, Z_HI] of the increasing force of Eqs. 6-8, vectorised over the forces; the
    result is within one float of the root. A force outside [F(0), F(Z_HI)] is an error naming the
    range (full compression to z~ = 0 is the most a spring can be compressed).
    """
    desc = check_description(description)
    f = np.atleast_1d(np.asarray(force, dtype=np.float64))
    if f.ndim != 1 or f.size > MAX_FORCES or not np.isfinite(f).all():
        raise invalid("force", force, f"finite forces in N, at most {MAX_FORCES} of them")
    ends = force_N(design, params, np.array([0.0, Z_HI]), desc)
    if not np.isfinite(ends).all():
        raise invalid("params", design.name, "known k_c, k_F (and k_B for IOS) for every segment")
    out = (f < ends[0]) | (f > ends[1])
    if out.any():
        bad = float(f[np.flatnonzero(out)[0]])
        raise invalid(
            "force",
            bad,
            f"a force in [{ends[0]:.6g}, {ends[1]:.6g}] N for {design.name} "
            f"(full compression at z~ = 0 to z~ = {Z_HI})",
        )
    lo, hi = np.zeros_like(f), np.full_like(f, Z_HI)
    for _ in range(BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        below = force_N(design, params, mid, desc) < f
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    # the closer end of the final bracket
    f_lo, f_hi = force_N(design, params, lo, desc), force_N(design, params, hi, desc)
    return np.asarray(np.where(np.abs(f_lo - f) <= np.abs(f_hi - f), lo, hi), dtype=np.float64)


def series_equilibrium(
    spring: SpringDesign,
    force: ArrayLike,
    params: Sequence[MechanicsParams] | None = None,
    description: str = "paper",
) -> SeriesState:
    """The series equilibrium of ``spring`` under end forces ``force`` (N, float or (m,)).

    ``params``: one set per segment (default: Table S2 presets, paper types only). Each distinct
    segment design is solved once (:func:`segment_z_at_force`).
    """
    desc = check_description(description)
    ps = series_params(spring, params)
    f = np.atleast_1d(np.asarray(force, dtype=np.float64))
    designs = spring.designs()
    z = np.empty((f.size, len(designs)))
    seg_k = np.empty_like(z)
    solved: dict[tuple[Design, MechanicsParams], int] = {}
    for i, (d, p) in enumerate(zip(designs, ps, strict=True)):
        j = solved.get((d, p))
        if j is not None:
            z[:, i], seg_k[:, i] = z[:, j], seg_k[:, j]
            continue
        z[:, i] = segment_z_at_force(d, p, f, desc)
        seg_k[:, i] = stiffness_N_per_mm(d, p, z[:, i], desc)
        solved[(d, p)] = i
    return _state(spring, z, f, seg_k, desc)
