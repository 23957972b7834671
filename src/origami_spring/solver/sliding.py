"""The sliding-ribbon model against the tied one, Eq. (8) / Table S2 and both twist descriptions.

:func:`sliding_row` stretches a design from its free state z~0 towards a target z~ under
displacement control with one of two tie models: ``vertices`` (every shared lattice vertex joined, the
continuum model's assumption) and ``ends`` (ribbons joined only at the glued end polygons, the
interleave held by contact alone, optional Coulomb friction; from the start opened by the sheet
thickness where ribbons cross, :func:`origami_spring.solver.model.layer_offset`, with the log-barrier
contact law by default, so no two ribbons can pass through each other), and reduces the path to one
:class:`SlidingRow`: how far it got (the lock of the tied model is where its path stops), the
end force there and Eq. (8)'s (Table S2 constants, :func:`origami_spring.mechanics.force_N`), the
RMS relative force deviation from Eq. (8) over the tension part of the path, and the RMS twist
difference per cell, rad, from the paper description (Eq. 4) and the geometric one, compared at
the same physical stretch (paper z~ and the lattice's own z~, :meth:`Design.z_from_stretch`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import kinematics
from origami_spring.solver.model import SpringModel

__all__ = [
    "FORCE_LIMIT_N",
    "SLIDING_MAX_ITERATIONS",
    "SLIDING_TIES",
    "SlidingRow",
    "load_sliding_study",
    "max_iterations_for",
    "ribbon_interpenetrations",
    "sliding_row",
    "sliding_study_json",
]

FloatArray = NDArray[np.float64]
#: End force taken as the lock: twice Eq. (8) at z~ = 0.8 for IOS-4 n = 8 (4.9 N), N.
FORCE_LIMIT_N: float = 10.0
#: Newton iterations per increment (and per step of the relaxed start) of the ``ends`` rows: the barrier's
#: start from the thickness-offset lattice needs more than the default 30 (IOS-6 n = 8: 163 in all).
SLIDING_MAX_ITERATIONS: int = 100


def max_iterations_for(tie: str, default: int) -> int:
    """Newton iterations per increment for a path of ``tie``: :data:`SLIDING_MAX_ITERATIONS` for the sliding
    ribbons (``"ends"``), else ``default`` (the options' own)."""
    return SLIDING_MAX_ITERATIONS if tie == "ends" else default


#: The tie models compared.
SLIDING_TIES: tuple[str, str] = ("vertices", "ends")


@dataclass(frozen=True)
class SlidingRow:
    """One path of :func:`sliding_row`.

    Attributes
    ----------
    design : str, type name; cells : int; tie : str; friction_mu : float.
    contact_law : str, "barrier" or "penalty" for the ``ends`` rows, "none" for the tied ones.
    outcome : str, the path's outcome ("completed" when it reached the target).
    z_end : float, paper z~ of the last converged point; stretch_end_mm : float, its stretch, mm.
    force_end_N : float, solver end force there, N; force_eq8_N : float, Eq. (8) at that z~, N.
    force_rms_rel : float, RMS of (F_solver - F_eq8) / max|F_eq8| over the points with z~ > z~0.
    twist_rms_paper, twist_rms_geometric : float, RMS twist difference per cell, rad (NaN if none).
    stretch_at_limit_mm : float, first stretch where the end force exceeds :data:`FORCE_LIMIT_N` (the
        lock), mm; NaN if it never does.
    max_interpenetrations : int, most intersecting fan-triangle pairs between ribbons at any point of the
        path (every point checked, :func:`ribbon_interpenetrations`).
    max_glued_overlaps : int, most intersecting pairs inside one glued end stack (the k end polygons of
        one end, glued into one piece: their mid-surfaces overlap where the stack is folded).
    wall_s : float, wall time of the path, s.
    """

    design: str
    cells: int
    tie: str
    friction_mu: float
    contact_law: str
    outcome: str
    z_end: float
    stretch_end_mm: float
    force_end_N: float
    force_eq8_N: float
    force_rms_rel: float
    stretch_at_limit_mm: float
    twist_rms_paper: float
    twist_rms_geometric: float
    max_interpenetrations: int
    max_glued_overlaps: int
    wall_s: float


def _rms(a: FloatArray) -> float:
    ok = np.isfinite(a)
    return float(np.sqrt(np.mean(a[ok] ** 2))) if ok.any() else math.nan


def ribbon_interpenetrations(model: SpringModel, x: FloatArray) -> tuple[int, int]:
    """Intersecting fan-triangle pairs at ``x`` (N, 3) mm (:func:`origami_spring.solver.contact.interpenetrations`)
    split into (between ribbons, inside one glued end stack): a pair of two facets of the same end
    (index 0, or the last index, of their ribbons) lies in one glued piece."""
    from origami_spring.geometry.topology import topology
    from origami_spring.solver.contact import interpenetrations

    index = topology(model.design).faces_index
    f = interpenetrations(model, x).facets
    a, b = index[f[:, 0]], index[f[:, 1]]
    glued = (a == b) & ((a == 0) | (a == index.max()))
    return int(np.count_nonzero(~glued)), int(np.count_nonzero(glued))


def sliding_row(
    design: Design,
    tie: str,
    z_target: float,
    steps: int,
    friction_mu: float = 0.0,
    contact_law: str = "barrier",
) -> SlidingRow:
    """Stretch ``design`` from z~0 to ``z_target`` (paper z~) with ``tie`` and reduce the path (module docstring);
    ``contact_law`` ("barrier" or "penalty") is that of the ``ends`` tie (the tied model has no contact)."""
    import time

    from origami_spring.mechanics import force_N, preset_params
    from origami_spring.solver.model import build_model
    from origami_spring.solver.options import SolverOptions
    from origami_spring.solver.result import PathConvergenceError
    from origami_spring.solver.trace import simulate

    model = build_model(design, tie=tie)
    t0 = time.perf_counter()
    sliding = tie == "ends"
    law = contact_law if sliding else "penalty"
    opts = SolverOptions(
        steps=steps,
        contact=sliding,
        contact_law=law,
        friction_mu=friction_mu,
        max_iterations=max_iterations_for(tie, SolverOptions.max_iterations),
    )
    r = simulate(model, design.stretch_mm(z_target, model.z0, "paper"), opts)
    wall = time.perf_counter() - t0
    if not r.increments:
        raise PathConvergenceError(f"{design.name} ({tie}): {r.message}", None)
    crossings = np.array([ribbon_interpenetrations(model, i.x) for i in r.increments])
    w, f, tw = (np.array([getattr(i, a) for i in r.increments]) for a in ("stretch_mm", "force_N", "twist_rad"))
    tw /= design.cells
    z, zg = (design.z_from_stretch(w, model.z0, description) for description in ("paper", "geometric"))
    zp = np.minimum(z, 0.999)
    f_eq8 = force_N(design, preset_params(design), zp)
    tension = z > model.z0
    scale = float(np.abs(f_eq8[tension]).max()) if tension.any() else math.nan
    dev = (f[tension] - f_eq8[tension]) / scale
    free = kinematics(design, model.z0)
    paper = kinematics(design, zp).twist_per_cell_paper - free.twist_per_cell_paper[0]
    geo = np.full(zg.shape, np.nan)
    ok = np.isfinite(zg) & (zg < 1.0)
    if ok.any():
        geo[ok] = kinematics(design, zg[ok]).twist_per_cell_geometric - free.twist_per_cell_geometric[0]
    return SlidingRow(
        design=design.name,
        cells=design.cells,
        tie=tie,
        friction_mu=float(friction_mu),
        contact_law=contact_law if sliding else "none",
        outcome=r.outcome.value,
        z_end=float(z[-1]),
        stretch_end_mm=float(w[-1]),
        force_end_N=float(f[-1]),
        force_eq8_N=float(f_eq8[-1]),
        force_rms_rel=_rms(dev),
        stretch_at_limit_mm=float(w[np.argmax(f > FORCE_LIMIT_N)]) if np.any(f > FORCE_LIMIT_N) else math.nan,
        twist_rms_paper=_rms(tw - paper),
        twist_rms_geometric=_rms(tw - geo),
        max_interpenetrations=int(crossings[:, 0].max()),
        max_glued_overlaps=int(crossings[:, 1].max()),
        wall_s=wall,
    )


#: The stored study (package data): rows of ``benchmarks/study_sliding.py --out``, n = 8.
SLIDING_STUDY_FILE: str = "data/sliding_study.json"


def sliding_study_json(rows: tuple[SlidingRow, ...] | list[SlidingRow], command: str) -> str:
    """The rows and the command that produced them as JSON text (NaN written as null, valid JSON)."""
    import json
    from dataclasses import asdict

    def clean(v: object) -> object:
        return None if isinstance(v, float) and not math.isfinite(v) else v

    data = {"command": command, "rows": [{k: clean(v) for k, v in asdict(r).items()} for r in rows]}
    return json.dumps(data, indent=1, allow_nan=False) + "\n"


def load_sliding_study(text: str | None = None) -> tuple[str, tuple[SlidingRow, ...]]:
    """The command and the rows of a stored study (``text``, default the package's
    :data:`SLIDING_STUDY_FILE`); null numbers read back as NaN."""
    import json
    from dataclasses import fields

    if text is None:
        from importlib.resources import files

        text = files("origami_spring").joinpath(SLIDING_STUDY_FILE).read_text(encoding="utf-8")
    data = json.loads(text)
    names = [f.name for f in fields(SlidingRow)]
    rows = tuple(
        SlidingRow(**{k: (math.nan if r[k] is None else r[k]) for k in names})  # type: ignore[arg-type]
        for r in data["rows"]
    )
    return str(data["command"]), rows
