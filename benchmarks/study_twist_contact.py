"""Is the twist finding robust to contact? Solver twist vs both descriptions, contact off and on.

For the six paper types (r0 = 10 mm, n = 8, z~0 -> 0.8 in 50 nominal increments, tie vertices,
twist free) prints the RMS difference, rad per cell, between the solver's twist gained from the free
state and each description's, compared at the same physical stretch (the report's method,
``report.solver_part``), with penalty contact off and on, and the largest number of intersecting
triangle pairs along the path. A run that stops early (exit-3 case) is used up to where it got.

Run: ``python benchmarks/study_twist_contact.py`` (about 2 minutes on 2 cores).
"""

from __future__ import annotations

import time

import numpy as np

from origami_spring import PAPER_TYPES, Design
from origami_spring.report.solver_part import _delta_twist, _rms
from origami_spring.solver import SolverOptions, stretch_to
from origami_spring.solver.model import build_model
from origami_spring.solver.results import path_table


def main() -> None:
    print("type    contact complete z_end  RMS paper  RMS geometric (rad/cell)  max pairs  wall s")
    for name in PAPER_TYPES:
        d = Design.from_type(name)
        model = build_model(d)
        for contact in (False, True):
            t0 = time.perf_counter()
            result = stretch_to(model, 0.8, SolverOptions(steps=50, contact=contact))
            complete = result.complete
            cols = path_table(result)
            z, zg = np.asarray(cols["z"], float), np.asarray(cols["z_geometric"], float)
            solver = np.asarray(cols["twist_rad"], float) / d.cells
            rms_p = _rms(solver, _delta_twist(d, np.minimum(z, 0.999), model.z0, "paper"))
            rms_g = _rms(solver, _delta_twist(d, zg, model.z0, "geometric"))
            print(
                f"{name:7s} {contact!s:7s} {complete!s:8s} {z[-1]:.3f}  {rms_p:9.3f}  {rms_g:9.3f}"
                f"                 {int(np.max(cols['interpenetrations'])):9d}  {time.perf_counter() - t0:6.1f}",
                flush=True,
            )


if __name__ == "__main__":
    main()
