"""Facet interpenetration along the paper's stretch, without and with penalty contact (issue 5, item 5).

Run: ``.venv/bin/python benchmarks/study_contact.py [TYPE ...]`` (default: the six paper types,
r0 = 10 mm, n = 8, z~0 -> 0.8 in 50 nominal increments, tie vertices, twist free). Prints, per
type and contact setting: the interpenetrating fan-triangle pairs (max over the path, at the free
state and at z~ = 0.8), the z~ range where they occur, how many are between facets sharing a lattice
vertex (neighbouring ribbons in one layer) or not, the ribbons/layers involved, the hinges through
flat, the free length and the end force at z~ = 0.5 and 0.8, and the wall time.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from origami_spring import Design
from origami_spring.geometry.topology import topology
from origami_spring.solver import SolverOptions, stretch_to
from origami_spring.solver.contact import interpenetrations
from origami_spring.solver.model import build_model
from origami_spring.solver.results import path_table


def main(types: list[str]) -> None:
    print(
        f"{'type':7} {'contact':7} {'max':>4} {'free':>4} {'@0.8':>4} {'z range':>13} {'shared':>6} {'apart':>5} "
        f"{'hinge':>5} {'L_free':>6} {'F@0.5':>7} {'F@0.8':>8} {'wall_s':>6} done  where (worst increment)"
    )
    for name in types:
        d = Design.from_type(name, r0_mm=10.0, cells=8)
        m = build_model(d)
        top = topology(d)
        for contact in (False, True):
            t0 = time.perf_counter()
            r = stretch_to(m, 0.8, SolverOptions(steps=50, contact=contact))
            ok = r.complete
            wall = time.perf_counter() - t0
            c = path_table(r)
            n = c["interpenetrations"]
            hit = np.flatnonzero(n > 0)
            worst = int(np.argmax(n))
            ip = interpenetrations(m, r.increments[worst].x)
            fn = m.facet_nodes
            shared = np.array([bool(set(fn[f]) & set(fn[g])) for f, g in ip.facets], dtype=bool)
            layers = sorted({int(f) for pair in ip.facets for f in pair})
            rib = sorted({(int(top.faces_ribbon[f]), int(top.faces_ribbon[g])) for f, g in ip.facets})
            dz = [abs(int(f) - int(g)) for f, g in ip.facets]
            zr = f"{c['z'][hit].min():.3f}-{c['z'][hit].max():.3f}" if hit.size else "-"
            f05 = float(np.interp(0.5, c["z"], c["force_N"]))
            where = (
                f"layers {layers[0]}..{layers[-1]} ({len(layers)} facets), layer gaps {sorted(set(dz))[:6]}, "
                f"ribbon pairs {rib[:4]}"
                if ip.count
                else ""
            )
            print(
                f"{name:7} {contact!s:7} {int(n.max()):4d} {int(n[0]):4d} {int(n[-1]):4d} {zr:>13} "
                f"{int(shared.sum()):6d} {int((~shared).sum()):5d} {int(c['hinge_pass_through'].max()):5d} "
                f"{r.increments[0].length_mm:6.2f} {f05:7.3f} {c['force_N'][-1]:8.2f} {wall:6.1f} {ok}  {where}"
            )


if __name__ == "__main__":
    main(sys.argv[1:] or ["IOS-4", "IOS-6", "IOS-8", "RIOS-4", "RIOS-6", "RIOS-8"])
