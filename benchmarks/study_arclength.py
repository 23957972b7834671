"""Arc-length (MGDCM) against displacement control for the six paper types (issue 5, item 4).

Run: ``.venv/bin/python benchmarks/study_arclength.py [--cells 8] [--steps 50]``

For each type (r0 = 10 mm, paper material, tie ``vertices``, twist free) the spring is stretched
from the free state to z~ = 0.8 under displacement control and under arc-length control. Printed:
the force drops of displacement control (``snap_throughs``), the force limit points traced by
arc-length (``limit_points``), the snap-backs jumped (end displacement and force before/after),
the negative eigenvalues of the load-controlled tangent at the point where each jump starts (0: a
state stable under load control; >= 1: the traced path had already passed a force limit point or a
bifurcation), the largest force difference between the two controls on the stretch before the
first limit point, and over the whole path away from jumps and drops.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from origami_spring import Design
from origami_spring.solver import SolverOptions, negative_pivots, simulate, supports
from origami_spring.solver.arclength import ArcLengthOptions, arclength, limit_points
from origami_spring.solver.assembly import Assembler
from origami_spring.solver.model import build_model
from origami_spring.solver.results import snap_throughs
from origami_spring.solver.terms import model_terms

TYPES = ("IOS-4", "IOS-6", "IOS-8", "RIOS-4", "RIOS-6", "RIOS-8")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cells", type=int, default=8)
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--types", default=",".join(TYPES))
    args = ap.parse_args()
    for name in args.types.split(","):
        d = Design.from_type(name, r0_mm=10.0, cells=args.cells)
        model = build_model(d)
        target = d.stretch_mm(0.8, model.z0, "paper")
        t0 = time.perf_counter()
        disp = simulate(model, target, SolverOptions(steps=args.steps))
        disp_ok = disp.outcome.value
        t_disp = time.perf_counter() - t0
        t0 = time.perf_counter()
        res = arclength(model, target, ArcLengthOptions(steps=args.steps))
        arc, jumps, arc_ok = res.path, res.jumps, res.path.outcome.value
        t_arc = time.perf_counter() - t0
        print(
            f"## {name} n={args.cells}: target {target:.1f} mm; displacement control {len(disp.increments) - 1} "
            f"incr {disp.newton_iterations} its {t_disp:.1f} s outcome {disp_ok}; arc-length "
            f"{len(arc.increments) - 1} incr {arc.newton_iterations} its {arc.cuts} cuts {t_arc:.1f} s outcome {arc_ok}"
        )
        for s in snap_throughs(disp):
            print(f"  disp-control drop at {s.stretch_mm:7.2f} mm: {s.force_before_N:8.3f} -> {s.force_after_N:8.3f} N")
        lps = limit_points(arc)
        for lp in lps:
            print(f"  arc-length {lp.kind:13} at {lp.stretch_mm:7.2f} mm: {lp.force_N:8.3f} N (step {lp.step})")
        sup = supports(model, arc.increments[0].x, "free", axial_free=True)
        asm = Assembler.build(model_terms(model), sup)
        for j in jumps:
            neg = negative_pivots(asm.system(arc.increments[j.index - 1].x).tangent)
            print(
                f"  jump ({j.reason}) at {j.monitor_before_mm:7.2f} mm: {j.load_before:8.3f} -> {j.load_after:8.3f} N "
                f"(to {j.monitor_after_mm:.2f} mm; negative eigenvalues before: {neg})"
            )
        w_a = np.array([i.stretch_mm for i in arc.increments])
        f_a = np.array([i.force_N for i in arc.increments])
        w_d = np.array([i.stretch_mm for i in disp.increments])
        f_d = np.array([i.force_N for i in disp.increments])
        maxima = [lp.stretch_mm for lp in lps if lp.kind == "force maximum"] + [j.monitor_before_mm for j in jumps]
        first = min(maxima) if maxima else min(w_a[-1], w_d[-1])
        sel = (w_d > 0.02 * target) & (w_d < first - 0.5) & (w_d <= w_a[-1])
        if sel.any():
            rel = np.abs(np.interp(w_d[sel], w_a, f_a) / f_d[sel] - 1.0)
            print(f"  before the first limit ({first:.2f} mm): max |F_arc/F_disp - 1| = {rel.max():.2e} ({sel.sum()})")
        events = [j.monitor_before_mm for j in jumps] + [j.monitor_after_mm for j in jumps]
        events += [x.stretch_mm for x in snap_throughs(disp)]
        away = (w_d > 0.02 * target) & (w_d <= w_a[-1])
        for e in events:
            away &= np.abs(w_d - e) > 2.0
        if away.any():
            rel = np.abs(np.interp(w_d[away], w_a, f_a) / f_d[away] - 1.0)
            print(
                f"  whole path, >2 mm from jumps/drops: |F_arc/F_disp - 1| median {np.median(rel):.2e} "
                f"max {rel.max():.2e} at {w_d[away][rel.argmax()]:.1f} mm ({away.sum()})"
            )
        print(f"  final force: disp {f_d[-1]:.3f} N at {w_d[-1]:.2f} mm, arc {f_a[-1]:.3f} N at {w_a[-1]:.2f} mm")


if __name__ == "__main__":
    main()
