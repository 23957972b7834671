"""Inverse design: which springs give a twist at a length, within force, diameter and stroke limits.

Variables: discrete sides 2k, rigidized (IOS/RIOS), cells n; continuous r0 (through the side a).
For one (k, rigidized, n) the request fixes the state and the size exactly: the twist is
``theta = n theta~(z~)`` (Eq. 1; theta~ increases with z~ in both descriptions), so z~ solves
``theta~(z~) = theta / n`` (bisection on the public kinematics, to 1e-13), and the length
``z = lambda l_f z~`` (Eq. 5) is linear in the size, giving ``a = z / (n (lambda l_f z~)_unit)``.
Every candidate that lands inside the size limits is then evaluated with the model evaluator's
``model_rows`` (force at the state, Eq. 6-8; diameter 2 r over the working range between the free
state z~0 and the target; stroke = |stretch from z~0| at the target) and filtered by the limits.

``best`` is the feasible design with the smallest sum of its objectives, each normalised to
[0, 1] over the feasible set; ``pareto`` the non-dominated feasible designs. Objectives are the
quantities limited in the request (force and diameter minimised, stroke maximised), or force and
diameter when none is. An infeasible request is explained: the closest reachable twist when no size
reaches it, otherwise the best value of each violated limit among the designs that reach it.
With ``segments_max`` > 1 programmable springs of 2 ... segments_max segments (IOS/RIOS, either
chirality) are searched too, through the series model (:mod:`.inverse_segments`); every design
carries its ``segments`` (as ``shape --segments ... --json``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import DESCRIPTIONS, Design, type_name
from origami_spring.geometry.kinematics import kinematics
from origami_spring.sweep.evaluate_model import Mechanics, mechanics_for, model_rows
from origami_spring.sweep.inverse_segments import (
    MAX_SEARCH_CELLS,
    MAX_SEARCH_SEGMENTS,
    segmented_candidates,
    segmented_curves,
)
from origami_spring.sweep.summary import pareto_mask

__all__ = ["MAX_CELLS", "Z_MAX", "DesignRequest", "InverseResult", "inverse_design"]

#: Largest z~ searched: the model's force diverges as z~ -> 1 (the facets lie flat).
Z_MAX: float = 0.95
#: Largest --cells-max (each cell count is one candidate per type: cheap, but the output grows).
MAX_CELLS: int = 1000
#: Largest sides searched (2k); beyond it the spring is nearly a cylinder of tiny facets.
MAX_SIDES: int = 40
#: Points of the predicted curves of each returned design.
CURVE_POINTS: int = 21
#: Bisection steps of theta~(z~) = theta / n: the bracket shrinks to 2^-60 of Z_MAX.
BISECTION_STEPS: int = 60
#: Points of the working range where the diameter is evaluated (r is monotone in z~; ends included).
DIAMETER_POINTS: int = 5
#: Designs re-run through the solver by --verify (its cost is ~0.3 s per cell).
VERIFY_MAX: int = 3


@dataclass(frozen=True)
class DesignRequest:
    """What the designer asks for (lengths mm, twist rad, force N).

    Attributes
    ----------
    twist_rad : total twist at the target state (> 0), rad, in ``description``.
    length_mm : spring length z at that state (Eq. 5, from the fully compressed z~ = 0), mm.
    max_force_N, max_diameter_mm, min_stroke_mm : limits (None: not limited).
    sides : polygon side counts searched (even, 4 ... MAX_SIDES); rigidized : kinds (False IOS, True RIOS).
    cells_max : cells searched 1 ... cells_max; r0_min_mm, r0_max_mm : circumradius limits, mm.
    description : "paper" | "geometric" (ERRATA 5-6).
    segments_max : most segments of a programmable spring (1: uniform springs only; at most
        MAX_SEARCH_SEGMENTS; above 1, cells_max at most MAX_SEARCH_CELLS).
    top : designs listed in ``candidates``.
    """

    twist_rad: float
    length_mm: float
    max_force_N: float | None = None
    max_diameter_mm: float | None = None
    min_stroke_mm: float | None = None
    sides: tuple[int, ...] = (4, 6, 8, 10, 12)
    rigidized: tuple[bool, ...] = (False, True)
    cells_max: int = 40
    r0_min_mm: float = 2.0
    r0_max_mm: float = 100.0
    description: str = "paper"
    segments_max: int = 1
    top: int = 5

    def __post_init__(self) -> None:
        def pos(name: str, v: float | None) -> None:
            if v is not None and (isinstance(v, bool) or not math.isfinite(v) or v <= 0):
                raise invalid(name, v, "a positive finite number")

        pos("twist_rad", self.twist_rad)
        pos("length_mm", self.length_mm)
        pos("max_force_N", self.max_force_N)
        pos("max_diameter_mm", self.max_diameter_mm)
        pos("min_stroke_mm", self.min_stroke_mm)
        pos("r0_min_mm", self.r0_min_mm)
        pos("r0_max_mm", self.r0_max_mm)
        if self.r0_min_mm > self.r0_max_mm:
            raise invalid("r0_min_mm/r0_max_mm", (self.r0_min_mm, self.r0_max_mm), "r0_min_mm <= r0_max_mm")
        if not self.sides or any(s % 2 or not 4 <= s <= MAX_SIDES for s in self.sides):
            raise invalid("sides", list(self.sides), f"even side counts in [4, {MAX_SIDES}], e.g. 4,6,8")
        if not self.rigidized:
            raise invalid("rigidized", list(self.rigidized), "at least one of no (IOS), yes (RIOS)")
        if not 1 <= self.cells_max <= MAX_CELLS:
            raise invalid("cells_max", self.cells_max, f"an integer in [1, {MAX_CELLS}]")
        if self.description not in DESCRIPTIONS:
            raise invalid("description", self.description, "one of " + ", ".join(DESCRIPTIONS))
        if isinstance(self.segments_max, bool) or not 1 <= self.segments_max <= MAX_SEARCH_SEGMENTS:
            raise invalid(
                "segments_max",
                self.segments_max,
                f"an integer in [1, {MAX_SEARCH_SEGMENTS}] (more segments give no new series state: "
                "order and splitting do not change it, and there are four kinds of segment)",
            )
        if self.segments_max > 1 and self.cells_max > MAX_SEARCH_CELLS:
            raise invalid(
                "cells_max",
                self.cells_max,
                f"at most {MAX_SEARCH_CELLS} with segments_max > 1 (the springs searched grow as cells^4)",
            )
        if not 1 <= self.top <= 100:
            raise invalid("top", self.top, "an integer in [1, 100]")

    def objectives(self) -> tuple[tuple[str, str], ...]:
        """(column, "min"|"max") of the stated limits; force and diameter when none is stated."""
        out = []
        if self.max_force_N is not None:
            out.append(("force_N", "min"))
        if self.max_diameter_mm is not None:
            out.append(("diameter_mm", "min"))
        if self.min_stroke_mm is not None:
            out.append(("stroke_mm", "max"))
        return tuple(out) or (("force_N", "min"), ("diameter_mm", "min"))


@dataclass(frozen=True)
class InverseResult:
    """Result of :func:`inverse_design`: JSON-ready design dicts (no NaN) and the search counts."""

    feasible: bool
    best: dict[str, Any] | None
    candidates: list[dict[str, Any]]
    pareto: list[dict[str, Any]]
    objectives: dict[str, str]
    reason: str
    evaluations: int
    searched: int
    wall_time_s: float
    notes: list[str] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        """The ``design --json`` object."""
        return {
            "feasible": self.feasible,
            "best": self.best,
            "pareto": self.pareto,
            "candidates": self.candidates,
            "objectives": self.objectives,
            "reason": self.reason,
            "notes": self.notes,
            "evaluations": self.evaluations,
            "candidates_searched": self.searched,
            "wall_time_s": self.wall_time_s,
        }


class _Counter:
    def __init__(self) -> None:
        self.n = 0

    def kin(self, unit: Design, z: NDArray[np.float64], description: str) -> NDArray[np.float64]:
        self.n += int(np.size(z))
        return kinematics(unit, z).twist_rad(description)


def _solve_z(unit: Design, per_cell: NDArray[np.float64], description: str, c: _Counter) -> NDArray[np.float64]:
    """z~ with theta~(z~) = per_cell (monotone), NaN where per_cell is beyond theta~(Z_MAX)."""
    top = c.kin(unit, np.array([Z_MAX]), description)[0]
    lo, hi = np.zeros_like(per_cell), np.full_like(per_cell, Z_MAX)
    ok = (per_cell > 0) & (per_cell <= top)
    for _ in range(BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        f = c.kin(unit, mid[ok], description)
        up = np.zeros_like(per_cell, dtype=bool)
        up[ok] = f < per_cell[ok]
        lo = np.where(up, mid, lo)
        hi = np.where(up | ~ok, hi, mid)
    return np.where(ok, 0.5 * (lo + hi), np.nan)


def _num(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _candidates(
    tname: str,
    mech: Mechanics,
    a: NDArray[np.float64],
    n: NDArray[np.int64],
    z: NDArray[np.float64],
    req: DesignRequest,
    c: _Counter,
) -> list[dict[str, Any]]:
    """Records of the candidates (m,) of one type, evaluated together (model_rows on flat arrays)."""
    m = a.shape[0]
    row = model_rows(tname, mech, a, n, z, req.description)
    p = mech.params
    z_lo, z_hi = (np.minimum(z, p.z0), np.maximum(z, p.z0)) if p is not None else (z, z)
    t = np.linspace(0.0, 1.0, DIAMETER_POINTS)[None, :]
    zr = (z_lo[:, None] + (z_hi - z_lo)[:, None] * t).ravel()
    diam = model_rows(tname, mech, np.repeat(a, DIAMETER_POINTS), np.repeat(n, DIAMETER_POINTS), zr, req.description)
    dmax = diam["diameter_mm"].reshape(m, DIAMETER_POINTS).max(axis=1)
    c.n += m * (1 + DIAMETER_POINTS)
    out = []
    for i in range(m):
        d = Design.from_type(tname, side_mm=float(a[i]), cells=int(n[i]))
        out.append(
            {
                "type": tname,
                "sides": d.sides,
                "rigidized": d.rigidized,
                "r0_mm": d.r0_mm,
                "side_mm": d.side_mm,
                "cells": int(n[i]),
                "z": float(z[i]),
                "description": req.description,
                "twist_rad": float(row["twist_rad"][i]),
                "twist_deg": math.degrees(float(row["twist_rad"][i])),
                "length_mm": float(row["length_mm"][i]),
                "force_N": _num(float(row["force_N"][i])),
                "stiffness_N_per_mm": _num(float(row["stiffness_N_per_mm"][i])),
                "diameter_mm": float(dmax[i]),
                "stroke_mm": _num(abs(float(row["stretch_mm"][i]))),
                "z0": None if p is None else p.z0,
                "mass_g": d.mass_g,
                "mechanics": "no constants: " + mech.reason
                if p is None
                else (p.source + (f"; {mech.reason}" if mech.reason else "")),
            }
        )
    return out


def with_curves(rec: dict[str, Any], c: _Counter | None = None) -> dict[str, Any]:
    """The record with its predicted curves over z~ in [0, Z_MAX] (length mm, twist rad, force N).

    A uniform design also gets its ``segments`` (one right-handed segment, as ``shape --segments``);
    a multi-segment design's curves run over the tension forces (:func:`segmented_curves`).
    """
    if "spec" in rec:
        if c is not None:
            c.n += CURVE_POINTS
        return {**rec, "curves": segmented_curves(rec)}
    from origami_spring.geometry.segments import SpringDesign
    from origami_spring.mechanics.series import kinematic_state
    from origami_spring.mechanics.series_records import series_record

    d = Design.from_type(rec["type"], side_mm=rec["side_mm"], cells=rec["cells"])
    rec = {**rec, "segments": series_record(kinematic_state(SpringDesign.uniform(d), [rec["z"]]))["segments"]}
    mech = mechanics_for(rec["type"], None)
    zc = np.linspace(0.0, Z_MAX, CURVE_POINTS)
    cur = model_rows(
        rec["type"], mech, np.full_like(zc, rec["side_mm"]), np.full(zc.shape, rec["cells"]), zc, rec["description"]
    )
    if c is not None:
        c.n += CURVE_POINTS
    curves = {"z": zc, "length_mm": cur["length_mm"], "twist_rad": cur["twist_rad"], "force_N": cur["force_N"]}
    return {**rec, "curves": {k: [_num(float(v)) for v in vals] for k, vals in curves.items()}}


def _violations(rec: dict[str, Any], req: DesignRequest) -> list[str]:
    out = []
    if req.max_force_N is not None and (rec["force_N"] is None or abs(rec["force_N"]) > req.max_force_N):
        out.append("force")
    if req.max_diameter_mm is not None and rec["diameter_mm"] > req.max_diameter_mm:
        out.append("diameter")
    if req.min_stroke_mm is not None and (rec["stroke_mm"] is None or rec["stroke_mm"] < req.min_stroke_mm):
        out.append("stroke")
    return out


def _closest_twist(req: DesignRequest, c: _Counter) -> tuple[float, str]:
    """The twist at the requested length closest to the request, over every type, n and r0 in the limits."""
    best, where = math.nan, ""
    r0s = np.geomspace(req.r0_min_mm, req.r0_max_mm, 64)
    for sides in req.sides:
        for rig in req.rigidized:
            tname = type_name(sides // 2, rig)
            unit = Design.from_type(tname, side_mm=1.0, cells=1)
            per_r0 = Design.from_type(tname, r0_mm=1.0, cells=1).side_mm
            n = np.arange(1, req.cells_max + 1, dtype=np.float64)[:, None]
            s = n * r0s[None, :] * per_r0
            z = np.asarray(unit.z_from_stretch(req.length_mm / s, 0.0, req.description))
            ok = (z > 0) & (z <= Z_MAX)
            if not ok.any():
                continue
            tw = np.full(z.shape, np.nan)
            tw[ok] = c.kin(unit, z[ok], req.description) * np.broadcast_to(n, z.shape)[ok]
            i = np.nanargmin(np.abs(tw - req.twist_rad))
            if math.isnan(best) or abs(tw.flat[i] - req.twist_rad) < abs(best - req.twist_rad):
                ni, ri = np.unravel_index(i, z.shape)
                best, where = float(tw.flat[i]), f"{tname}, {ni + 1} cells, r0 = {r0s[ri]:.3g} mm"
    return best, where


def inverse_design(req: DesignRequest) -> InverseResult:
    """Search the designs of ``req`` (see the module docstring)."""
    t0 = time.perf_counter()
    c = _Counter()
    recs: list[dict[str, Any]] = []
    searched = 0
    for sides in req.sides:
        for rig in req.rigidized:
            tname = type_name(sides // 2, rig)
            unit = Design.from_type(tname, side_mm=1.0, cells=1)
            per_r0 = Design.from_type(tname, r0_mm=1.0, cells=1).side_mm
            mech = mechanics_for(tname, None)
            n = np.arange(1, req.cells_max + 1)
            searched += n.size
            z = _solve_z(unit, req.twist_rad / n, req.description, c)
            good = np.isfinite(z)
            a = np.full(n.shape, np.nan)
            a[good] = req.length_mm / (np.asarray(unit.stretch_mm(z[good], 0.0, req.description)) * n[good])
            r0 = a / per_r0
            inside = good & (r0 >= req.r0_min_mm) & (r0 <= req.r0_max_mm)
            if inside.any():
                recs.extend(_candidates(tname, mech, a[inside], n[inside], z[inside], req, c))
    if req.segments_max > 1:
        seg_recs, seg_searched = segmented_candidates(req, c)
        recs.extend(seg_recs)
        searched += seg_searched
    objectives = req.objectives()
    obj = {k: s for k, s in objectives}
    notes = []
    if any(r["force_N"] is None for r in recs):
        kinds = sorted({r["type"] for r in recs if r["force_N"] is None})
        notes.append(f"{', '.join(kinds)} have no mechanics constants (Table S2 covers IOS/RIOS-4/6/8): force unknown")
    if not recs:
        tw, where = _closest_twist(req, c)
        reach = f"the closest reachable is {math.degrees(tw):.4g} deg ({where})" if math.isfinite(tw) else "none fits"
        reason = (
            f"no design with sides {','.join(map(str, req.sides))}, at most {req.cells_max} cells and r0 in "
            f"[{req.r0_min_mm:g}, {req.r0_max_mm:g}] mm twists {math.degrees(req.twist_rad):.4g} deg at "
            f"{req.length_mm:g} mm ({req.description} description, z~ <= {Z_MAX}); {reach}"
        )
        return InverseResult(False, None, [], [], obj, reason, c.n, searched, time.perf_counter() - t0, notes)
    stated = req.max_force_N is not None or req.max_diameter_mm is not None or req.min_stroke_mm is not None
    if not stated and any(r["force_N"] is None for r in recs):
        obj = {"diameter_mm": "min"}  # default objectives: force only when every candidate has one
        notes.append("ranked by diameter only: some candidates have no force")
    feasible = [r for r in recs if not _violations(r, req) and all(r[k] is not None for k in obj)]
    if not feasible:
        parts = []
        for name, col, limit, sense in (
            ("force", "force_N", req.max_force_N, "min"),
            ("diameter", "diameter_mm", req.max_diameter_mm, "min"),
            ("stroke", "stroke_mm", req.min_stroke_mm, "max"),
        ):
            if limit is None:
                continue
            vals = [abs(r[col]) for r in recs if r[col] is not None]
            if not vals:
                parts.append(f"no design reaching the twist has a known {name}")
                continue
            b = min(vals) if sense == "min" else max(vals)
            ok = (b <= limit) if sense == "min" else (b >= limit)
            u = "N" if name == "force" else "mm"
            word = "smallest" if sense == "min" else "largest"
            parts.append(f"{word} {name} {b:.4g} {u} ({'within' if ok else 'beyond'} the limit {limit:g} {u})")
        reason = (
            f"{len(recs)} designs reach {math.degrees(req.twist_rad):.4g} deg at {req.length_mm:g} mm but none meets "
            "every limit together: " + "; ".join(parts)
        )
        return InverseResult(False, None, [], [], obj, reason, c.n, searched, time.perf_counter() - t0, notes)
    cols = list(obj)
    v = np.array([[abs(r[k]) for k in cols] for r in feasible], dtype=np.float64)
    span = np.ptp(v, axis=0)
    norm = (v - v.min(axis=0)) / np.where(span > 0, span, 1.0)
    norm = np.where(np.array([obj[k] == "max" for k in cols]), 1.0 - norm, norm)
    order = np.argsort(norm.sum(axis=1), kind="stable")
    if len(cols) > 1:
        mask = pareto_mask(v, tuple(obj[k] for k in cols))
    else:
        mask = np.zeros(len(feasible), dtype=bool)
        mask[order[0]] = True
    pareto = sorted((with_curves(feasible[i], c) for i in np.flatnonzero(mask)), key=lambda r: abs(r[cols[0]]))
    ranked = [with_curves(feasible[i], c) for i in order[: req.top]]
    return InverseResult(True, ranked[0], ranked, pareto, obj, "", c.n, searched, time.perf_counter() - t0, notes)


def verify(designs: list[dict[str, Any]], steps: int = 10) -> list[dict[str, Any]]:
    """Re-run up to :data:`VERIFY_MAX` designs through the solver; model-vs-solver errors at the target.

    Returns one dict per design: the solver's force and twist from the free state, the model's, and
    the relative errors (model - solver) / |solver|, or the solver's outcome and message.
    """
    from origami_spring.sweep.evaluate_simulate import simulate_design
    from origami_spring.sweep.spec import MAX_SIMULATE_CELLS, SimulateSpec

    out = []
    for rec in designs[:VERIFY_MAX]:
        entry: dict[str, Any] = {"type": rec["type"], "r0_mm": rec["r0_mm"], "cells": rec["cells"], "z": rec["z"]}
        if "spec" in rec:
            entry.update(outcome="skipped", message="the solver has no multi-segment spring model yet")
            out.append(entry)
            continue
        if rec["cells"] > MAX_SIMULATE_CELLS:
            entry.update(outcome="skipped", message=f"more than {MAX_SIMULATE_CELLS} cells: too costly for the solver")
            out.append(entry)
            continue
        mech = mechanics_for(rec["type"], None)
        d = Design.from_type(rec["type"], r0_mm=rec["r0_mm"], cells=rec["cells"])
        rows = simulate_design(
            d,
            None if mech.params is None else mech.params.z0,
            np.array([rec["z"]]),
            SimulateSpec(steps=steps),
            rec["description"],
        )
        entry["outcome"], entry["message"] = str(rows.outcome[0]), str(rows.message[0])
        model = model_rows(
            rec["type"], mech, np.array([d.side_mm]), np.array([d.cells]), np.array([rec["z"]]), rec["description"]
        )
        for name in ("force_N", "twist_from_free_rad"):
            s, m = float(rows.values[name][0]), float(model[name][0])
            entry[f"solver_{name}"] = s if math.isfinite(s) else None
            entry[f"model_{name}"] = m if math.isfinite(m) else None
            entry[f"error_{name}"] = (m - s) / abs(s) if math.isfinite(s) and math.isfinite(m) and s != 0 else None
        out.append(entry)
    return out
