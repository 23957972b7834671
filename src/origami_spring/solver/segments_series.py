"""The series laws applied with the solver's own segment stiffness.

The series model (:mod:`origami_spring.mechanics.series`) splits the end stretch between segments
with the Table S2 force model, which ranks IOS and RIOS in tension the other way round from the
solver's sheet stiffness (at 6 mm, n = 2: model RIOS-4 0.34 N, IOS-4 0.77 N; solver 0.61 N and
0.40 N). Here the same series laws (one end force through every segment, extensions add, twists
add with the chirality's sign) take each segment type's force from a uniform solver run of that
type instead:

1. :func:`solver_force_curves`: one uniform, right-handed solver run per distinct segment type
   (same side a and material; ``cells`` cells, 2 by default), its end force against the end
   stretch *per cell* (:class:`SolverForceCurve`), checked strictly increasing. Per cell, because
   a tension force of cells in series does not depend on their number, and because a one-cell run
   is its two held end facets more than a cell: the uniform IOS-4 n = 1 run is pushed (-0.03 N)
   at 1 mm, so its curve is not monotonic; n = 2 is. The run goes to ``cells * stretch / n_min``
   (n_min the fewest cells of a segment of that type), so its curve covers every share of the end
   stretch that a segment can take.
2. :func:`solver_series_prediction`: for each end stretch S, the force F with
   ``sum_i n_i s_i(F) = S`` (s_i the per-cell stretch of segment i's type at F, piecewise-linear
   interpolation of the curve, solved exactly on the union of the curves' force breakpoints);
   segment i's extension is ``n_i s_i(F)``, its z~ is ``Design.z_from_stretch`` of it from its Table
   S2 z~0 (geometric description, the lattice), and its twist the lattice's geometric twist at that
   z~ (ERRATA 5-6) with its chirality's sign.
3. :func:`compare_with_solver_series`: a segmented solver run (:class:`SeriesComparison`) against
   that prediction: total twist, end force and per-segment extensions.

For a uniform spring the prediction is the lattice at the end stretch, i.e. the series model
itself, so the uniform solver's error against it is its error against the model.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import ConvergenceError, invalid
from origami_spring.geometry.segments import SpringDesign
from origami_spring.solver.segments_model import SeriesComparison

__all__ = [
    "SolverForceCurve",
    "SolverSeriesComparison",
    "SolverSeriesPrediction",
    "compare_with_solver_series",
    "force_curve",
    "solver_force_curves",
    "solver_series_prediction",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SolverForceCurve:
    """A uniform solver run's tension curve per cell.

    Attributes
    ----------
    name : str, segment type, e.g. ``"RIOS-4"``.
    cells : int, cells of the uniform run.
    stretch_per_cell_mm : (m,) float, end stretch from the free state / cells, mm (row 0: 0).
    force_N : (m,) float, the solver's end force, N, strictly increasing.
    """

    name: str
    cells: int
    stretch_per_cell_mm: FloatArray
    force_N: FloatArray

    def stretch_per_cell_at(self, force_N: FloatArray) -> FloatArray:
        """Per-cell stretch at ``force_N`` (any shape), mm; NaN outside the curve's forces."""
        f = np.asarray(force_N, dtype=np.float64)
        out = np.interp(f, self.force_N, self.stretch_per_cell_mm)
        return np.where((f >= self.force_N[0]) & (f <= self.force_N[-1]), out, np.nan)


def force_curve(comparison: SeriesComparison) -> SolverForceCurve:
    """The :class:`SolverForceCurve` of a completed uniform (one-segment, right-handed) solver run.

    Raises :class:`~origami_spring.errors.InvalidParameterError` when the run is not of one
    right-handed segment, or its end force does not increase strictly with the stretch.
    """
    spring = comparison.spring
    if len(spring.segments) != 1 or spring.segments[0].chirality != "right":
        raise invalid("comparison", spring.spec, "a run of one right-handed segment (a uniform spring)")
    seg = spring.segments[0]
    force = np.asarray(comparison.force_N, dtype=np.float64)
    stretch = np.asarray(comparison.stretch_mm, dtype=np.float64)
    if force.size < 2 or np.any(np.diff(force) <= 0.0) or np.any(np.diff(stretch) <= 0.0):
        raise invalid(
            "comparison",
            f"{spring.spec} (force {np.round(force, 4).tolist()} N)",
            "a run whose end force increases strictly with the stretch (more cells, or a smaller stretch)",
        )
    return SolverForceCurve(seg.name, seg.cells, stretch / seg.cells, force)


def solver_force_curves(
    spring: SpringDesign, stretch_mm: float, *, cells: int = 2, steps: int = 6
) -> dict[str, SolverForceCurve]:
    """One uniform solver run per distinct segment type of ``spring`` (module docstring, step 1).

    Each run: ``TYPE:cells`` right-handed, the spring's side a, default material and tie, stretched
    by ``cells * stretch_mm / n_min`` mm in ``steps`` increments. Raises
    :class:`~origami_spring.errors.ConvergenceError` when a run does not complete.
    """
    from origami_spring.solver import SolverOptions, stretch
    from origami_spring.solver.segments_model import build_segments_model, compare_with_series

    if isinstance(cells, bool) or not isinstance(cells, int) or not 1 <= cells <= 64:
        raise invalid("cells", cells, "an integer in [1, 64]")
    curves = {}
    for name in dict.fromkeys(s.name for s in spring.segments):
        n_min = min(s.cells for s in spring.segments if s.name == name)
        uniform = SpringDesign.from_spec(f"{name}:{cells}", side_mm=spring.side_mm)
        model = build_segments_model(uniform)
        r = stretch(model, cells * stretch_mm / n_min, SolverOptions(steps=steps))
        if not r.complete:
            raise ConvergenceError(f"the uniform {name} n = {cells} run stopped: {r.message}")
        curves[name] = force_curve(compare_with_series(uniform, model, r))
    return curves


@dataclass(frozen=True)
class SolverSeriesPrediction:
    """The series laws with the solver's segment force curves, at end stretches (m,) mm.

    Attributes
    ----------
    stretch_mm : (m,) float, end stretch from the free state, mm.
    force_N : (m,) float, the common end force, N (NaN beyond a curve's range).
    extension_mm : (m, S) float, each segment's extension n_i s_i(F), mm (sums to ``stretch_mm``).
    z : (m, S) float, each segment's z~ (``Design.z_from_stretch``, geometric, from its z~0).
    twist_rad : (m, S) float, each segment's signed lattice twist from its z~0, rad.
    """

    spring: SpringDesign
    stretch_mm: FloatArray
    force_N: FloatArray
    extension_mm: FloatArray
    z: FloatArray
    twist_rad: FloatArray

    @property
    def total_twist_rad(self) -> FloatArray:
        """(m,) total signed twist, rad."""
        return np.asarray(self.twist_rad.sum(axis=1))


def solver_series_prediction(
    spring: SpringDesign, curves: Mapping[str, SolverForceCurve], stretch_mm: FloatArray
) -> SolverSeriesPrediction:
    """The series split of end stretches ``stretch_mm`` (m,) mm by ``curves`` (module docstring, step 2)."""
    from origami_spring.geometry.kinematics import kinematics
    from origami_spring.solver.model import free_state_z

    missing = sorted({s.name for s in spring.segments} - set(curves))
    if missing:
        raise invalid("curves", sorted(curves), f"a force curve for every segment type ({', '.join(missing)})")
    segs = spring.segments
    cells = np.array([s.cells for s in segs], dtype=np.float64)
    used = [curves[s.name] for s in segs]
    lo = max(float(c.force_N[0]) for c in used)
    hi = min(float(c.force_N[-1]) for c in used)
    grid = np.unique(np.concatenate([c.force_N for c in used]))
    grid = np.unique(np.r_[lo, grid[(grid > lo) & (grid < hi)], hi])
    per_cell = np.stack([c.stretch_per_cell_at(grid) for c in used], axis=1)  # (G, S)
    total = per_cell @ cells  # piecewise linear in F between the breakpoints, increasing
    s = np.asarray(stretch_mm, dtype=np.float64)
    inside = (s >= total[0] - 1e-9) & (s <= total[-1])
    force = np.where(inside, np.interp(s, total, grid), np.nan)
    ext = np.stack([c.stretch_per_cell_at(force) for c in used], axis=1) * cells
    z = np.full(ext.shape, np.nan)
    twist = np.full(ext.shape, np.nan)
    for i, (seg, design) in enumerate(zip(segs, spring.designs(), strict=True)):
        z0, _ = free_state_z(design)
        zi = design.z_from_stretch(ext[:, i], z0, "geometric")
        ok = np.isfinite(zi) & (zi < 1.0)
        z[ok, i] = zi[ok]
        if np.any(ok):
            kin = kinematics(design, np.r_[z0, zi[ok]])
            twist[ok, i] = seg.sign * (kin.twist_geometric[1:] - kin.twist_geometric[0])
    return SolverSeriesPrediction(spring, s, force, ext, z, twist)


@dataclass(frozen=True)
class SolverSeriesComparison:
    """A segmented solver run (``solver``) against :class:`SolverSeriesPrediction` at its end stretches.

    The solver's twist and extensions are measured at the segments' end facets
    (:func:`~origami_spring.solver.segments_model.segment_twists`); its extensions sum to less than
    the end stretch by the end facets' lag, the prediction's to the end stretch.
    """

    solver: SeriesComparison
    prediction: SolverSeriesPrediction

    def twist_error(self) -> FloatArray:
        """(m - 1,) |solver total twist - predicted total| / sum_i |predicted twist_i| over increments 1 ... m-1."""
        pred = self.prediction.twist_rad[1:]
        tw = self.solver.twist_rad[1:].sum(axis=1)
        return np.asarray(np.abs(tw - pred.sum(axis=1)) / np.abs(pred).sum(axis=1))

    def force_error(self) -> FloatArray:
        """(m - 1,) |solver end force - predicted force| / predicted force over increments 1 ... m-1."""
        f = self.prediction.force_N[1:]
        return np.asarray(np.abs(self.solver.force_N[1:] - f) / f)

    def extension_share(self) -> tuple[FloatArray, FloatArray]:
        """(m - 1, S) each segment's share of the spring's extension: (solver, prediction), increments 1 ... m-1."""
        a, b = self.solver.extension_mm[1:], self.prediction.extension_mm[1:]
        return a / a.sum(axis=1, keepdims=True), b / b.sum(axis=1, keepdims=True)


def compare_with_solver_series(
    comparison: SeriesComparison, curves: Mapping[str, SolverForceCurve]
) -> SolverSeriesComparison:
    """``comparison`` (a segmented run) against the series laws with ``curves`` (module docstring, step 3)."""
    pred = solver_series_prediction(comparison.spring, curves, comparison.stretch_mm)
    return SolverSeriesComparison(comparison, pred)
