"""Inverse design over programmable (multi-segment) springs, through the series model.

A candidate is a :class:`~origami_spring.geometry.segments.SpringDesign` of one polygon (2k sides)
whose segments are IOS or RIOS, right- or left-handed. Its state at the target is the series
equilibrium (:func:`~origami_spring.mechanics.series.series_equilibrium`, forces in the paper
description as ``shape --segments --force``): one end force F in every segment.

The search is exact and cheap because of what the series model gives in **tension** (F > 0, every
segment beyond its free state z~0): Eq. (8) with Table S2's constants makes a segment's force
depend on its type only, not on its size a or cells n (ERRATA 11), so each type T sits at a z~_T(F)
that does not depend on the spring. Then, with n_T+ right- and n_T- left-handed cells of type T,

* twist ``theta(F) = sum_T (n_T+ - n_T-) theta~_T(z~_T(F))`` (Eq. 1 per segment, signed by chirality)
  does not depend on a, and only on the net counts d_T = n_T+ - n_T-;
* length ``z = a sum_T (n_T+ + n_T-) L_T(z~_T(F))`` (Eq. 5, L the length of one cell of side 1 mm)
  is linear in a.

So for every net count (d_IOS, d_RIOS) the twist fixes F (the roots of theta(F) = theta, bracketed
on a grid of forces and bisected), and for every total count the length fixes a, as in the uniform
search. The order of the segments and splitting a segment into two of the same type and chirality
change none of these numbers in tension, so each candidate is listed with the fewest segments
(at most four: IOS right, IOS left, RIOS right, RIOS left, in that order). A target shorter than
the free length (compression, where Eq. 6 makes the force depend on a and n) is left to the
uniform springs.

The diameter is 2a max r_T over the working range from the free state (F = 0) to the target (r is
monotone in z~); the stroke is the change of length from F = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_spring.geometry.design import Design, type_name
from origami_spring.geometry.kinematics import kinematics
from origami_spring.geometry.segments import CHIRALITIES, SegmentSpec, SpringDesign
from origami_spring.mechanics.model import force_N
from origami_spring.mechanics.params import MechanicsParams
from origami_spring.mechanics.series import segment_z_at_force, series_equilibrium
from origami_spring.mechanics.series_records import series_record
from origami_spring.sweep.evaluate_model import mechanics_for
from origami_spring.sweep.summary import pareto_mask

__all__ = ["FORCE_GRID", "MAX_SEARCH_CELLS", "MAX_SEARCH_SEGMENTS", "segmented_candidates", "segmented_curves"]

#: Segments beyond which nothing new is found in tension (the four kinds of segment).
MAX_SEARCH_SEGMENTS: int = 4
#: Largest cells_max of a multi-segment search: the springs number ~ cells^4 / 24 per polygon
#: (1.3e5 at 40 cells, searched in about a second; 6.4e5 at 60).
MAX_SEARCH_CELLS: int = 60
#: Forces of the bracketing grid (twist against force is smooth; its roots are then bisected).
FORCE_GRID: int = 400
#: Most regula-falsi (Illinois) steps on F inside a grid interval, and the twist tolerance, rad.
ROOT_STEPS: int = 40
ROOT_TOL: float = 1e-12
#: Largest z~ of any segment at the target (as the uniform search, Z_MAX of inverse.py).
Z_TOP: float = 0.95
#: Multi-segment designs kept per polygon for the final ranking: their Pareto set and best sums.
KEEP_PER_POLYGON: int = 50

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class _Kind:
    """One segment type of a polygon: unit design (a = 1 mm, n = 1) and its constants."""

    name: str
    rigidized: bool
    unit: Design
    params: MechanicsParams


def _kinds(sides: int, rigidized: tuple[bool, ...]) -> list[_Kind]:
    out = []
    for rig in (False, True):
        if rig not in rigidized:
            continue
        name = type_name(sides // 2, rig)
        mech = mechanics_for(name, None)
        if mech.params is None or mech.reason:
            continue  # no constants: no series state
        out.append(_Kind(name, rig, Design.from_type(name, side_mm=1.0, cells=1), mech.params))
    return out


def _unit_curves(kind: _Kind, forces: FloatArray, description: str) -> tuple[FloatArray, ...]:
    """(z~, twist per cell rad, length per cell mm at a = 1, radius mm at a = 1) at the forces (tension)."""
    z = segment_z_at_force(kind.unit, kind.params, forces, "paper")
    kin = kinematics(kind.unit, z)
    return z, kin.twist_rad(description), np.asarray(kind.unit.stretch_mm(z, 0.0, description)), kin.radius_mm


def _f_max(kinds: list[_Kind]) -> float:
    """Largest tension force keeping every kind at z~ <= Z_TOP."""
    return min(float(force_N(k.unit, k.params, np.array([Z_TOP]), "paper")[0]) for k in kinds)


def _counts(cells_max: int, n_kinds: int) -> NDArray[np.int64]:
    """All (n_0+, n_0-, n_1+, n_1-, ...) with sum in [1, cells_max], (m, 2 n_kinds)."""
    c = np.arange(cells_max + 1, dtype=np.int64)[:, None]
    for _ in range(2 * n_kinds - 1):
        room = cells_max - c.sum(axis=1) + 1
        c = np.column_stack([np.repeat(c, room, axis=0), np.concatenate([np.arange(r) for r in room])])
    return c[c.sum(axis=1) >= 1]


def segmented_candidates(req: Any, counter: Any) -> tuple[list[dict[str, Any]], int]:
    """Feasible multi-segment designs of ``req`` (a DesignRequest), as records; and the springs searched.

    Only springs of at least two segments and at most ``req.segments_max`` are returned (one
    right-handed segment is the uniform search's); ``counter.n`` counts the model evaluations.
    """
    recs: list[dict[str, Any]] = []
    searched = 0
    for sides in req.sides:
        kinds = _kinds(sides, req.rigidized)
        if not kinds:
            continue
        fmax = _f_max(kinds)
        forces = fmax * np.linspace(0.0, 1.0, FORCE_GRID + 1)[1:] ** 2
        curves = [_unit_curves(k, forces, req.description) for k in kinds]
        free = [_unit_curves(k, np.array([0.0]), req.description) for k in kinds]
        counter.n += (FORCE_GRID + 1) * len(kinds)
        counts = _counts(req.cells_max, len(kinds))
        nseg = (counts > 0).sum(axis=1)
        counts = counts[(nseg >= 2) & (nseg <= req.segments_max)]
        searched += counts.shape[0]
        if counts.shape[0] == 0:
            continue
        net = np.stack([counts[:, 2 * i] - counts[:, 2 * i + 1] for i in range(len(kinds))], axis=1)
        tot = np.stack([counts[:, 2 * i] + counts[:, 2 * i + 1] for i in range(len(kinds))], axis=1)
        uniq, inv = np.unique(net, axis=0, return_inverse=True)
        inv = inv.ravel()
        tw = sum(uniq[:, [i]] * curves[i][1][None, :] for i in range(len(kinds))) - req.twist_rad  # (u, G)
        cross = np.sign(tw[:, :-1]) * np.sign(tw[:, 1:]) <= 0
        ui, gj = np.nonzero(cross)  # a root of twist = target in [forces[gj], forces[gj + 1]]
        if ui.size == 0:
            continue
        # screening: linear interpolation of the root inside its interval
        t = tw[ui, gj] / (tw[ui, gj] - tw[ui, gj + 1])
        t = np.where(np.isfinite(t), np.clip(t, 0.0, 1.0), 0.0)
        f_root = forces[gj] + t * (forces[gj + 1] - forces[gj])
        per_root = [[np.interp(f_root, forces, c[q]) for q in range(4)] for c in curves]
        # every spring whose net counts have that root: rows (spring, root)
        order = np.argsort(inv, kind="stable")
        starts = np.searchsorted(inv[order], np.arange(uniq.shape[0]))
        ends = np.searchsorted(inv[order], np.arange(uniq.shape[0]), side="right")
        spring_idx = np.concatenate([order[starts[u] : ends[u]] for u in ui])
        root_idx = np.repeat(np.arange(ui.size), ends[ui] - starts[ui])
        tt = tot[spring_idx]
        length_per_a = sum(tt[:, i] * per_root[i][2][root_idx] for i in range(len(kinds)))
        free_per_a = sum(tt[:, i] * free[i][2][0] for i in range(len(kinds)))
        a = req.length_mm / length_per_a
        r_max = np.max(
            np.stack(
                [
                    np.where(tt[:, i] > 0, np.maximum(per_root[i][3][root_idx], free[i][3][0]), 0.0)
                    for i in range(len(kinds))
                ],
                axis=1,
            ),
            axis=1,
        )
        per_r0 = Design.from_type(kinds[0].name, r0_mm=1.0, cells=1).side_mm
        r0 = a / per_r0
        diameter = 2.0 * a * r_max
        stroke = req.length_mm - a * free_per_a
        force = f_root[root_idx]
        ok = (length_per_a > free_per_a) & (r0 >= req.r0_min_mm) & (r0 <= req.r0_max_mm)
        if req.max_force_N is not None:
            ok &= force <= req.max_force_N
        if req.max_diameter_mm is not None:
            ok &= diameter <= req.max_diameter_mm
        if req.min_stroke_mm is not None:
            ok &= stroke >= req.min_stroke_mm
        counter.n += int(spring_idx.size)
        if not ok.any():
            continue
        sel = np.flatnonzero(ok)
        cols = {"force_N": force, "diameter_mm": diameter, "stroke_mm": stroke}
        obj = list(req.objectives())
        v = np.stack([cols[c][sel] for c, _ in obj], axis=1)
        keep = pareto_mask(v, tuple(s for _, s in obj)) if len(obj) > 1 else np.zeros(sel.size, dtype=bool)
        span = np.ptp(v, axis=0)
        norm = (v - v.min(axis=0)) / np.where(span > 0, span, 1.0)
        norm = np.where(np.array([s == "max" for _, s in obj]), 1.0 - norm, norm)
        rank = np.argsort(norm.sum(axis=1), kind="stable")
        keep[rank[: req.top]] = True
        chosen = sel[np.flatnonzero(keep)]
        chosen = chosen[np.argsort(norm.sum(axis=1)[np.searchsorted(sel, chosen)], kind="stable")][:KEEP_PER_POLYGON]
        lo, hi = forces[gj[root_idx[chosen]]], forces[gj[root_idx[chosen]] + 1]
        f_exact = _root_twist(kinds, uniq[ui[root_idx[chosen]]], lo, hi, req, counter)
        for i, row in enumerate(chosen):
            rec = _record(kinds, counts[spring_idx[row]], float(f_exact[i]), req)
            if rec is not None:
                recs.append(rec)
    return recs, searched


def _root_twist(
    kinds: list[_Kind], net: NDArray[np.int64], lo: FloatArray, hi: FloatArray, req: Any, counter: Any
) -> FloatArray:
    """F in [lo, hi] (m,) with sum_T net_T theta~_T(z~_T(F)) = target: regula falsi (Illinois) on the
    bracket, stopped when the twist is within ROOT_TOL rad or the bracket within one float."""

    def twist(f: FloatArray, rows: NDArray[np.intp]) -> FloatArray:
        out = np.full(f.shape, -req.twist_rad)
        for i, k in enumerate(kinds):
            use = net[rows, i] != 0
            if use.any():
                counter.n += int(use.sum())
                out[use] += net[rows[use], i] * _unit_curves(k, f[use], req.description)[1]
        return out

    rows = np.arange(lo.size)
    a, b = lo.copy(), hi.copy()
    fa, fb = twist(a, rows), twist(b, rows)
    for _ in range(ROOT_STEPS):
        live = np.flatnonzero((np.abs(b - a) > 4 * np.spacing(b)) & (np.minimum(np.abs(fa), np.abs(fb)) > ROOT_TOL))
        if live.size == 0:
            break
        denom = fb[live] - fa[live]
        xs = np.where(denom != 0, b[live] - fb[live] * (b[live] - a[live]) / np.where(denom != 0, denom, 1.0), 0.0)
        mid = 0.5 * (a[live] + b[live])
        xs = np.where((xs > np.minimum(a[live], b[live])) & (xs < np.maximum(a[live], b[live])), xs, mid)
        fx = twist(xs, live)
        same = np.sign(fx) == np.sign(fb[live])
        # Illinois: halve the retained end's value when the same end is kept twice
        fa_new = np.where(same, fa[live] * 0.5, fb[live])
        a[live] = np.where(same, a[live], b[live])
        fa[live] = fa_new
        b[live], fb[live] = xs, fx
    return np.where(np.abs(fa) < np.abs(fb), a, b)


def _spring(kinds: list[_Kind], counts: NDArray[np.int64], side_mm: float) -> SpringDesign:
    segs = []
    for i, k in enumerate(kinds):
        for j, chir in enumerate(CHIRALITIES):
            n = int(counts[2 * i + j])
            if n:
                segs.append(SegmentSpec(k.unit.k, n, k.rigidized, chir))
    return SpringDesign(tuple(segs), side_mm)


def _record(kinds: list[_Kind], counts: NDArray[np.int64], force: float, req: Any) -> dict[str, Any] | None:
    """The design record of a spring at the series state of ``force`` (N), its size from the length."""
    unit = _spring(kinds, counts, 1.0)
    st1 = series_equilibrium(unit, [force])
    side = req.length_mm / float(st1.length_mm(req.description)[0])
    spring = _spring(kinds, counts, side)
    st = series_equilibrium(spring, [force])
    rec = series_record(st)
    free = series_equilibrium(spring, [0.0])
    radius = max(
        float(np.max(kinematics(d, np.array([st.z[0, i], free.z[0, i]])).radius_mm))
        for i, d in enumerate(spring.designs())
    )
    if not req.r0_min_mm <= spring.r0_mm <= req.r0_max_mm:
        return None
    rig = {s.rigidized for s in spring.segments}
    length = float(st.length_mm(req.description)[0])
    return {
        "type": spring.spec,
        "sides": 2 * spring.k,
        "rigidized": rig.pop() if len(rig) == 1 else None,
        "r0_mm": spring.r0_mm,
        "side_mm": spring.side_mm,
        "cells": spring.cells,
        "z": rec["z"],
        "description": req.description,
        "twist_rad": float(st.twist_rad(req.description)[0]),
        "twist_deg": math.degrees(float(st.twist_rad(req.description)[0])),
        "length_mm": length,
        "force_N": force,
        "stiffness_N_per_mm": rec["stiffness_N_per_mm"],
        "diameter_mm": 2.0 * radius,
        "stroke_mm": abs(length - float(free.length_mm(req.description)[0])),
        "z0": None,
        "mass_g": float(sum(d.mass_g for d in spring.designs())),
        "mechanics": "Table S2 presets, series equilibrium (forces in the paper description)",
        "spec": spring.spec,
        "state": "series equilibrium",
        "segments": rec["segments"],
    }


def segmented_curves(rec: dict[str, Any]) -> dict[str, list[float | None]]:
    """Predicted curves of a multi-segment design from its free state to the largest tension force.

    Keys z (the whole spring's extension ratio), length_mm, twist_rad (its description), force_N.
    """
    from origami_spring.mechanics.series_records import series_columns

    spring = SpringDesign.from_spec(rec["spec"], side_mm=rec["side_mm"])
    kinds = _kinds(rec["sides"], (False, True))
    names = {s.name for s in spring.segments}
    fmax = _f_max([k for k in kinds if k.name in names])
    forces = np.linspace(0.0, fmax, 21)
    cols = series_columns(series_equilibrium(spring, forces))
    desc = rec["description"]
    out = {"z": cols["z"], "length_mm": cols[f"length_mm_{desc}"], "twist_rad": cols[f"twist_rad_{desc}"]}
    out["force_N"] = forces
    return {k: [float(x) if math.isfinite(x) else None for x in v] for k, v in out.items()}
