"""The ``model`` evaluator: continuum kinematics + the force model, vectorised over designs x states.

Designs are grouped by (k, rigidized, mechanics constants); each group is evaluated once on the
flattened (designs x states) array of z~ with a unit design (side a = 1 mm, n = 1 cell) through the
public functions :func:`~origami_spring.kinematics`, :func:`~origami_spring.force_N`,
:func:`~origami_spring.stiffness_N_per_mm` and ``reduced_energy``, and every row is then scaled
to its own size. The scalings follow from the equations, with ``s = n a`` (mm) of the row:

* radius r = a (r / a) (S3-S5); twist theta = n theta~ (Eq. 1); length and stretch scale with
  lambda l_f = s (lambda l_f)_unit (Eq. 5, through ``Design.stretch_mm``);
* force F = 2 a n n_pr F~: Eq. (6) gives F~ independent of s below z~0 (F = s F_unit), Eq. (8)
  gives F~ ~ 1/(lambda l_f) above (F = F_unit; the model's tension force does not depend on size
  or cells when Table S2's constants are used unchanged);
* stiffness dF/dz: s^0 below z~0 (ERRATA 13), 1/s above; energy from z~0: s^2 below, s above;
* mass: n a^2 times the unit design's (layers ~ n, facet area ~ a^2).

``tests/test_sweep_model.py`` checks every column against per-design calls of the public API.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import InvalidParameterError
from origami_spring.geometry.design import Design, Material, parse_type
from origami_spring.geometry.kinematics import kinematics
from origami_spring.mechanics import force_N, params_for, preset_params, reduced_energy, stiffness_N_per_mm
from origami_spring.mechanics.params import TABLE_S2, MechanicsParams
from origami_spring.sweep.columns import Columns, Labels
from origami_spring.sweep.samplers import DesignTable
from origami_spring.sweep.spec import MODEL_OUTPUTS, MechanicsSpec, SweepSpec

__all__ = ["CHUNK_ROWS", "OUTCOMES", "Mechanics", "evaluate_model_batch", "mechanics_for", "model_rows", "side_mm_of"]

FloatArray = NDArray[np.float64]
#: Columns of numbers, (m,) each.
Arrays = dict[str, np.ndarray]

#: Outcomes of a model row (codes 0, 1, 2).
OUTCOMES: tuple[str, ...] = ("ok", "out_of_range", "no_mechanics")
OK, OUT_OF_RANGE, NO_MECHANICS = 0, 1, 2

#: Rows evaluated per call of the kernels in a process started with ``MALLOC_TRIM_THRESHOLD_`` set (as
#: Dask's nanny sets it for its workers): glibc then serves every allocation above 128 KiB by a fresh
#: mmap, so each of the kernels' temporaries of a 50 000-row batch is page-faulted anew; in 8192-row
#: chunks each is 64 KiB. Measured on one batch of all outputs (benchmarks/bench_sweep.py batches):
#: on such a worker 0.19-0.28 s chunked against 0.27-0.64 s whole; in a process without the variable
#: whole batches are faster (0.10-0.13 s against 0.16-0.20 s chunked), so they are not chunked.
CHUNK_ROWS: int = 8192
#: Outputs that need the force model (the rest are geometry).
_FORCE_OUTPUTS = frozenset({"twist_from_free_rad", "stretch_mm", "force_N", "stiffness_N_per_mm", "energy_mJ"})


@dataclass(frozen=True)
class Mechanics:
    """The constants used for one type, or why there are none (``params`` None, ``reason``)."""

    params: MechanicsParams | None
    reason: str


def mechanics_for(type_name: str, given: MechanicsSpec | None) -> Mechanics:
    """Table S2 for the paper's six types, completed or overridden by ``given`` (params_for).

    Types outside Table S2 have no force unless z0, k_c, k_F (and k_B for IOS) are given: the
    result then has ``params`` None (or unknown constants) and a reason, and their force is null.
    """
    unit = Design.from_type(type_name, side_mm=1.0, cells=1)
    if given is None and type_name not in TABLE_S2:
        return Mechanics(
            None,
            f"no mechanics constants for {type_name} (Table S2 has IOS/RIOS-4/6/8); "
            f'give them in [mechanics."{type_name}"] z0, k_c, k_F' + ("" if unit.rigidized else ", k_B"),
        )
    try:
        if given is None:
            return Mechanics(preset_params(unit), "")
        p = params_for(unit, z0=given.z0, k_c=given.k_c, k_F=given.k_F, k_B=given.k_B)
    except InvalidParameterError as exc:
        return Mechanics(None, f"{type_name}: {exc}")
    missing = [n for n, v in (("k_c", p.k_c_N_per_mm), ("k_F", p.k_F_N_per_rad)) if v is None or math.isnan(v)]
    if not unit.rigidized and p.k_B_N_per_rad is None:
        missing.append("k_B")
    reason = f"{type_name}: {', '.join(missing)} not given, so the force is unknown" if missing else ""
    return Mechanics(p, reason)


def side_mm_of(type_name: str, size_mm: FloatArray, size_name: str) -> FloatArray:
    """Polygon side a (mm) of designs given by r0 or side (a = 2 r0 sin(pi/2k), Table S1)."""
    if size_name == "side_mm":
        return np.asarray(size_mm, dtype=np.float64)
    per_r0 = Design.from_type(type_name, r0_mm=1.0, cells=1).side_mm
    return np.asarray(size_mm, dtype=np.float64) * per_r0


def model_rows(
    type_name: str,
    mech: Mechanics,
    side_mm: FloatArray,
    cells: NDArray[np.int64],
    z: FloatArray,
    description: str,
    material: Material | None = None,
    outputs: frozenset[str] | None = None,
) -> Arrays:
    """Model outputs of rows (side, cells, z~), all (m,) arrays; see the module docstring.

    Parameters
    ----------
    type_name : e.g. "IOS-6"; mech : its constants (:func:`mechanics_for`).
    side_mm : (m,) polygon side a, mm; cells : (m,) cells n; z : (m,) extension ratio z~ in [0, 1).
    description : "paper" | "geometric" (twist and length, ERRATA 5-6).
    material : for the mass (default the paper's sheet).
    outputs : names of the columns wanted (None: all); stiffness and energy cost most and are
        computed only when asked for.

    Returns
    -------
    Columns radius_mm, diameter_mm, twist_rad, length_mm (mm; twist rad), mass_g (g), and
    twist_from_free_rad, stretch_mm, force_N (N), stiffness_N_per_mm, energy_mJ (mJ from the free
    state z~0) — NaN where the mechanics constants are unknown; only ``outputs`` when given.
    Evaluated in chunks of :data:`CHUNK_ROWS` rows where that is faster (the values do not depend on it).
    """
    m = int(np.shape(z)[0])
    wanted = frozenset(MODEL_OUTPUTS) if outputs is None else outputs
    if m <= CHUNK_ROWS or not os.environ.get("MALLOC_TRIM_THRESHOLD_"):
        return _model_chunk(type_name, mech, side_mm, cells, z, description, material, wanted)
    parts = [
        _model_chunk(
            type_name,
            mech,
            side_mm[i : i + CHUNK_ROWS],
            cells[i : i + CHUNK_ROWS],
            z[i : i + CHUNK_ROWS],
            description,
            material,
            wanted,
        )
        for i in range(0, m, CHUNK_ROWS)
    ]
    return {name: np.concatenate([p[name] for p in parts]) for name in parts[0]}


def _model_chunk(
    type_name: str,
    mech: Mechanics,
    side_mm: FloatArray,
    cells: NDArray[np.int64],
    z: FloatArray,
    description: str,
    material: Material | None,
    wanted: frozenset[str],
) -> Arrays:
    k, rigidized = parse_type(type_name)
    unit = Design(k=k, side_mm=1.0, cells=1, rigidized=rigidized, material=material or Material())
    a = np.asarray(side_mm, dtype=np.float64)
    n = np.asarray(cells, dtype=np.float64)
    s = n * a
    kin = kinematics(unit, z)
    out: Arrays = {
        "radius_mm": kin.radius_mm * a,
        "diameter_mm": 2.0 * kin.radius_mm * a,
        "twist_rad": kin.twist_rad(description) * n,
        "length_mm": unit.stretch_mm(z, 0.0, description) * s,
        "mass_g": np.full_like(z, unit.mass_g) * n * a * a,
    }
    p = mech.params
    if p is None or not wanted & _FORCE_OUTPUTS:
        nan = np.full_like(z, np.nan)
        out.update({name: nan for name in _FORCE_OUTPUTS & wanted})
        return {name: v for name, v in out.items() if name in wanted}
    twist0 = float(kinematics(unit, [p.z0]).twist_rad(description)[0])
    below = z < p.z0
    out["twist_from_free_rad"] = (kin.twist_rad(description) - twist0) * n
    out["stretch_mm"] = unit.stretch_mm(z, p.z0, description) * s
    with np.errstate(invalid="ignore"):
        if "force_N" in wanted:
            f = force_N(unit, p, z, description)
            out["force_N"] = np.where(below, f * s, f)
        if "stiffness_N_per_mm" in wanted:
            kz = stiffness_N_per_mm(unit, p, z, description)
            out["stiffness_N_per_mm"] = np.where(below, kz, kz / s)
        if "energy_mJ" in wanted:
            e = reduced_energy(unit, p, z, description) * unit.primary_crease_length_mm
            out["energy_mJ"] = np.where(below, e * s * s, e * s)
    return {name: v for name, v in out.items() if name in wanted}


def state_z(
    spec: SweepSpec, type_name: str, mech: Mechanics, side_mm: FloatArray, cells: NDArray[np.int64]
) -> tuple[FloatArray, str]:
    """z~ of every (design, state), (D, S), from the spec's states (z~, stretch or length in mm, Eq. 5).

    Returns the array (NaN where the state needs an unknown z~0) and the reason for NaN.
    """
    st = np.asarray(spec.states, dtype=np.float64)[None, :]
    if spec.state_kind == "z":
        return np.broadcast_to(st, (side_mm.shape[0], st.shape[1])).copy(), ""
    k, rigidized = parse_type(type_name)
    unit = Design(k=k, side_mm=1.0, cells=1, rigidized=rigidized)
    s = (side_mm * cells)[:, None]
    if spec.state_kind == "length_mm":
        return np.asarray(unit.z_from_stretch(st / s, 0.0, spec.description)), ""
    if mech.params is None:
        return np.full(
            (side_mm.shape[0], st.shape[1]), np.nan
        ), "stretch states need the free state z~0: " + mech.reason
    return np.asarray(unit.z_from_stretch(st / s, mech.params.z0, spec.description)), ""


def evaluate_model_batch(spec: SweepSpec, designs: DesignTable) -> Columns:
    """Rows of the designs x states of one batch: the identity columns and the spec's outputs.

    Returns (D S,) columns, design-major. ``outcome`` is ``ok``, ``out_of_range`` (the state's
    z~ is outside [0, 1) for this design) or ``no_mechanics`` (an output needs constants the type
    lacks); ``message`` says why (empty when ok). Unavailable values are NaN (null in Parquet/JSON).
    """
    d, ns = len(designs), len(spec.states)
    m = d * ns
    cols: dict[str, FloatArray] = {name: np.full(m, np.nan) for name in spec.outputs}
    z_all = np.full(m, np.nan)
    outcome = np.zeros(m, dtype=np.int32)  # codes into OUTCOMES
    messages = _Messages()
    message = np.zeros(m, dtype=np.int32)  # codes into messages.labels ("" first)
    side_all = np.empty(d)
    for tname in np.unique(designs.types):
        mech = mechanics_for(str(tname), spec.mechanics.get(str(tname)))
        for mat in np.unique(designs.materials[designs.types == tname]):
            sel = np.flatnonzero((designs.types == tname) & (designs.materials == mat))
            side = side_mm_of(str(tname), designs.size_mm[sel], designs.size_name)
            side_all[sel] = side
            cells = designs.cells[sel]
            zz, why = state_z(spec, str(tname), mech, side, cells)
            rows = (sel[:, None] * ns + np.arange(ns)[None, :]).ravel()
            zf = zz.ravel()
            z_all[rows] = zf
            ok = np.isfinite(zf) & (zf >= 0.0) & (zf < 1.0)
            if why:
                outcome[rows[~ok]] = NO_MECHANICS
                message[rows[~ok]] = messages.code(why)
            bad = ~ok & np.isfinite(zf)
            if bad.any():
                outcome[rows[bad]] = OUT_OF_RANGE
                vals, inv = np.unique(zf[bad], return_inverse=True)
                codes = [messages.code(f"z~ = {v:.6g} is outside [0, 1) for this design") for v in vals]
                message[rows[bad]] = np.asarray(codes, dtype=np.int32)[inv]
            if not ok.any():
                continue
            res = model_rows(
                str(tname),
                mech,
                np.repeat(side, ns)[ok],
                np.repeat(cells, ns)[ok],
                zf[ok],
                spec.description,
                spec.material(str(mat)),
                frozenset(spec.outputs),
            )
            good_rows = rows[ok]
            lacking = np.zeros(good_rows.shape[0], dtype=bool)
            for name in spec.outputs:
                cols[name][good_rows] = res[name]
                lacking |= ~np.isfinite(res[name])
            if lacking.any():
                outcome[good_rows[lacking]] = NO_MECHANICS
                message[good_rows[lacking]] = messages.code(mech.reason or "the force model is undefined here")
    base: Columns = {
        "design_id": np.repeat(designs.ids, ns),
        "state_id": np.tile(np.arange(ns, dtype=np.int64), d),
        "type": Labels.of(designs.types).repeat(ns),
        "r0_mm": np.repeat(_r0(designs, side_all), ns),
        "side_mm": np.repeat(side_all, ns),
        "cells": np.repeat(designs.cells, ns),
        "material": Labels.of(designs.materials).repeat(ns),
        "state": np.tile(np.asarray(spec.states, dtype=np.float64), d),
        "z": z_all,
    }
    base.update(cols)
    base["outcome"] = Labels(outcome, OUTCOMES)
    base["message"] = Labels(message, tuple(messages.labels))
    return base


class _Messages:
    """Distinct messages of a batch, coded in order of first use ("" is code 0)."""

    def __init__(self) -> None:
        self.labels: list[str] = [""]
        self._index: dict[str, int] = {"": 0}

    def code(self, text: str) -> int:
        if text not in self._index:
            self._index[text] = len(self.labels)
            self.labels.append(text)
        return self._index[text]


def _r0(designs: DesignTable, side: FloatArray) -> FloatArray:
    if designs.size_name == "r0_mm":
        return designs.size_mm.astype(np.float64)
    out = np.empty(len(designs))
    for tname in np.unique(designs.types):
        sel = designs.types == tname
        out[sel] = side[sel] / side_mm_of(str(tname), np.ones(1), "r0_mm")[0]
    return out
