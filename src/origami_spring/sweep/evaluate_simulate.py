"""The ``simulate`` evaluator: one design through the bar-and-hinge solver, its outcome per row.

This is the ONE place the sweep (and ``design --verify``) calls the structural solver. A design's
states are reached by displacement control from the relaxed free state z~0 (one run to the largest
stretch, one to the most negative when states lie on both sides), and each state is read off the
converged increments by linear interpolation in the end displacement (Eq. 5 map of the spec's
description, ``Design.stretch_mm``). The outcome of every row is one of :data:`OUTCOMES`:

``converged``      the state lies within the converged path;
``not_converged``  the solver stopped before reaching it (ConvergenceError; its message kept);
``invalid``        the design or state is outside what the solver accepts (message says why).

Unreached states have null values; a non-converged state is never returned as a result.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import ConvergenceError, InvalidParameterError
from origami_spring.geometry.design import Design
from origami_spring.sweep.samplers import DesignTable
from origami_spring.sweep.spec import SimulateSpec, SweepSpec

__all__ = ["OUTCOMES", "SolverRows", "evaluate_simulate_batch", "simulate_design"]

OUTCOMES: tuple[str, ...] = ("converged", "not_converged", "invalid")
Columns = dict[str, np.ndarray]


class SolverRows:
    """Per-state solver values of one design (S,) and the outcome/message of each state."""

    def __init__(self, n: int) -> None:
        self.values: Columns = {
            name: np.full(n, np.nan)
            for name in ("force_N", "twist_from_free_rad", "length_mm", "stretch_mm", "max_strain", "interpenetrations")
        }
        self.outcome = np.full(n, "converged", dtype=object)
        self.message = np.full(n, "", dtype=object)

    def fail(self, sel: NDArray[np.bool_], outcome: str, message: str) -> None:
        self.outcome[sel] = outcome
        self.message[sel] = message


def simulate_design(
    design: Design, z0: float | None, z: NDArray[np.float64], options: SimulateSpec, description: str
) -> SolverRows:
    """Run the solver on ``design`` and read its states z~ (S,) off the converged path.

    Parameters
    ----------
    design : Design; z0 : free state z~0 (None: Table S2's); z : (S,) extension ratios z~ in [0, 1).
    options : steps (nominal increments of each run) and twist ("free" | "locked").
    description : the z~ <-> mm map of the stretch (Eq. 5).

    Returns
    -------
    SolverRows: force_N (N), twist_from_free_rad (rad, top facet rotation from the free state),
    length_mm (mm, end-facet distance), stretch_mm (mm), max_strain (largest |bar strain|) and
    interpenetrations (intersecting facet-triangle pairs) per state, with outcomes.
    """
    from origami_spring.solver import PathConvergenceError, SolverOptions, build_model, simulate_stretch

    rows = SolverRows(z.shape[0])
    bad = ~(np.isfinite(z) & (z >= 0.0) & (z < 1.0))
    rows.fail(bad, "invalid", "z~ outside [0, 1)")
    try:
        model = build_model(design, z0=z0)
    except (InvalidParameterError, ConvergenceError) as exc:
        rows.fail(np.ones(z.shape[0], dtype=bool), "invalid", str(exc))
        return rows
    target = np.where(bad, np.nan, design.stretch_mm(np.where(bad, model.z0, z), model.z0, description))
    opts = SolverOptions(steps=options.steps, twist=options.twist)
    for sign in (1.0, -1.0):
        side = ~bad & (np.sign(target) == sign)
        if not side.any():
            continue
        goal = float(np.max(np.abs(target[side]))) * sign
        reached, increments, message = goal, None, ""
        try:
            result = simulate_stretch(model, goal, opts)
            increments = result.increments
        except PathConvergenceError as exc:
            message = str(exc)
            if exc.partial is not None:
                increments = exc.partial.increments
                reached = increments[-1].stretch_mm
        except InvalidParameterError as exc:
            rows.fail(side, "invalid", str(exc))
            continue
        except (ConvergenceError, RuntimeError, np.linalg.LinAlgError) as exc:
            message = f"{type(exc).__name__}: {exc}"
        if increments is None:
            rows.fail(side, "not_converged", message or "no converged increment")
            continue
        if message:
            beyond = side & (np.abs(target) > abs(reached) + 1e-12)
            rows.fail(beyond, "not_converged", message)
            side = side & ~beyond
        w = np.array([inc.stretch_mm for inc in increments]) * sign
        at = np.abs(target[side])
        for name, vals in (
            ("force_N", [inc.force_N for inc in increments]),
            ("twist_from_free_rad", [inc.twist_rad for inc in increments]),
            ("length_mm", [inc.length_mm for inc in increments]),
            ("stretch_mm", [inc.stretch_mm for inc in increments]),
            ("max_strain", [inc.max_strain for inc in increments]),
        ):
            rows.values[name][side] = np.interp(at, w, np.asarray(vals, dtype=np.float64))
        pen = np.asarray([inc.interpenetrations for inc in increments], dtype=np.float64)
        rows.values["interpenetrations"][side] = pen[np.clip(np.searchsorted(w, at - 1e-12), 0, len(pen) - 1)]
    at_free = ~bad & (target == 0.0)
    for name in ("force_N", "twist_from_free_rad", "stretch_mm"):
        rows.values[name][at_free] = 0.0
    return rows


def evaluate_simulate_batch(spec: SweepSpec, designs: DesignTable) -> Columns:
    """Rows of designs x states through the solver (one design per task in practice), design-major."""
    from origami_spring.sweep.evaluate_model import mechanics_for, side_mm_of, state_z

    d, ns = len(designs), len(spec.states)
    parts: list[Columns] = []
    for i in range(d):
        tname = str(designs.types[i])
        mech = mechanics_for(tname, spec.mechanics.get(tname))
        side = side_mm_of(tname, designs.size_mm[i : i + 1], designs.size_name)
        cells = designs.cells[i : i + 1]
        zz, why = state_z(spec, tname, mech, side, cells)
        z = zz[0]
        design = Design.from_type(
            tname, side_mm=float(side[0]), cells=int(cells[0]), material=spec.material(str(designs.materials[i]))
        )
        z0 = None if mech.params is None else mech.params.z0
        if why:
            rows = SolverRows(ns)
            rows.fail(np.ones(ns, dtype=bool), "invalid", why)
        else:
            rows = simulate_design(design, z0, z, spec.simulate, spec.description)
        part: Columns = {
            "design_id": np.full(ns, designs.first_id + i, dtype=np.int64),
            "state_id": np.arange(ns, dtype=np.int64),
            "type": np.full(ns, tname, dtype=object),
            "r0_mm": np.full(ns, design.r0_mm),
            "side_mm": np.full(ns, design.side_mm),
            "cells": np.full(ns, design.cells, dtype=np.int64),
            "material": np.full(ns, str(designs.materials[i]), dtype=object),
            "state": np.asarray(spec.states, dtype=np.float64),
            "z": z,
        }
        part.update({name: rows.values[name] for name in spec.outputs})
        part["outcome"] = rows.outcome
        part["message"] = rows.message
        parts.append(part)
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
