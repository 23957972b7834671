"""Tabular views of a segmented spring: the ``shape --segments --json`` record and ``curve`` columns.

Built from :class:`~origami_spring.mechanics.series.SeriesState` and the uniform
:func:`~origami_spring.geometry.records.shape_record` of every segment; nothing is re-derived.

Whole-spring keys are those of ``shape_record``: ``twist_rad`` and ``length_mm`` are the sums over
the segments (twists signed by chirality), ``twist_per_cell_rad`` is the total twist over the total
cells, ``l_f_mm`` the sum, ``z`` the whole spring's extension ratio ``sum(lambda l_f z~_i) /
sum(lambda l_f)`` (paper description; the common z~ when all segments share it). A per-segment
quantity (radius, angles) is given for the whole spring only where every segment has the same
value, otherwise it is ``null``; each segment's own value is in ``segments``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.records import SHAPE_SCALARS, shape_record
from origami_spring.mechanics.columns import curve_columns
from origami_spring.mechanics.records import json_number
from origami_spring.mechanics.series import SeriesState

__all__ = ["SHARED_KEYS", "series_columns", "series_record"]

#: shape_record keys given for the whole spring when all segments agree (else null).
SHARED_KEYS: tuple[str, ...] = SHAPE_SCALARS


def _agree(values: list[Any]) -> Any:
    first = values[0]
    if isinstance(first, float):
        if all(isinstance(v, float) and math.isclose(v, first, rel_tol=1e-12, abs_tol=1e-15) for v in values):
            return first
        return None
    return first if all(v == first for v in values) else None


def series_record(state: SeriesState, index: int = 0) -> dict[str, Any]:
    """The JSON object of one load state ``index`` (module docstring); angles rad, lengths mm, N."""
    if not 0 <= index < state.z.shape[0]:
        raise invalid("index", index, f"an integer in [0, {state.z.shape[0] - 1}]")
    spring = state.spring
    designs = spring.designs()
    recs = [shape_record(d, float(state.z[index, i])) for i, d in enumerate(designs)]
    out = dict(recs[0])
    if not spring.is_uniform:
        scale = np.array([d.length_scale_mm("paper") for d in designs])
        z_whole = float(np.dot(scale, state.z[index]) / scale.sum())
        out.update(type=spring.name, rigidized=_agree([r["rigidized"] for r in recs]), cells=spring.cells, z=z_whole)
        for key in SHARED_KEYS:
            out[key] = _agree([r[key] for r in recs])
        out["l_f_mm"] = float(sum(d.l_f_mm for d in designs))
        out["lambda_source"] = _agree([r["lambda_source"] for r in recs])
        out["lambda"] = {
            desc: float(sum(d.length_scale_mm(desc) for d in designs) / sum(d.l_f_mm for d in designs))
            for desc in ("paper", "geometric")
        }
    tw = {desc: float(state.twist_rad(desc)[index]) for desc in ("paper", "geometric")}
    out["twist_per_cell_rad"] = {desc: tw[desc] / spring.cells for desc in tw}
    out["twist_rad"] = tw
    out["length_mm"] = {desc: float(state.length_mm(desc)[index]) for desc in ("paper", "geometric")}
    out["state"] = "kinematic" if state.description == "kinematic" else "series equilibrium"
    if state.description != "kinematic":
        out["force_N"] = json_number(float(state.force_N[index]))
        out["stiffness_N_per_mm"] = json_number(float(state.stiffness_N_per_mm[index]))
        out["description"] = state.description
    segs = []
    for i, (seg, rec) in enumerate(zip(spring.segments, recs, strict=True)):
        item: dict[str, Any] = {
            "type": seg.name,
            "cells": seg.cells,
            "chirality": seg.chirality,
            "z": float(state.z[index, i]),
            "twist_rad": {desc: float(state.segment_twist_rad(desc)[index, i]) for desc in ("paper", "geometric")},
            "length_mm": {desc: float(state.segment_length_mm(desc)[index, i]) for desc in ("paper", "geometric")},
            "radius_mm": rec["radius_mm"],
        }
        if state.description != "kinematic":
            item["stiffness_N_per_mm"] = json_number(float(state.segment_stiffness_N_per_mm[index, i]))
        segs.append(item)
    out["segments"] = segs
    return out


def series_columns(state: SeriesState) -> dict[str, NDArray[np.float64]]:
    """Columns of ``curve --segments``: the whole spring, then ``seg<i>_...`` per segment (i from 0).

    A uniform spring in a kinematic state gives exactly :func:`curve_columns`'s columns first.
    """
    spring = state.spring
    cols: dict[str, NDArray[np.float64]] = {}
    if spring.is_uniform and state.description == "kinematic":
        cols.update(curve_columns(spring.design(0), state.z[:, 0]))
    else:
        scale = np.array([d.length_scale_mm("paper") for d in spring.designs()])
        cols["z"] = np.asarray(state.z @ scale / scale.sum())
        for desc in ("paper", "geometric"):
            cols[f"twist_per_cell_rad_{desc}"] = state.twist_rad(desc) / spring.cells
            cols[f"twist_rad_{desc}"] = state.twist_rad(desc)
            cols[f"length_mm_{desc}"] = state.length_mm(desc)
    if state.description != "kinematic":
        cols["force_N"] = state.force_N
        cols["stiffness_N_per_mm"] = state.stiffness_N_per_mm
    for i in range(len(spring.segments)):
        cols[f"seg{i}_z"] = state.z[:, i]
        for desc in ("paper", "geometric"):
            cols[f"seg{i}_twist_rad_{desc}"] = state.segment_twist_rad(desc)[:, i]
            cols[f"seg{i}_length_mm_{desc}"] = state.segment_length_mm(desc)[:, i]
    return cols
