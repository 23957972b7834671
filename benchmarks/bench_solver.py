"""Benchmark of the bar-and-hinge solver (issue 5). Prints figures; not a timed test.

Run: ``.venv/bin/python benchmarks/bench_solver.py [--quick] [--contact]`` (``--contact``: section 5 only)

1. Fine path: IOS-4, r0 = 10 mm, n = 8, pulled 130 mm in 0.25 mm increments (520).
2. Full stretch z~0 -> 0.8 in 50 nominal increments for IOS-4, RIOS-4, IOS-8, RIOS-8 (n = 8):
   dofs, Newton iterations, wall time, time per iteration; sparse LU against the dense LU baseline
   in the same run.
3. Scaling of the time per Newton iteration with n = 4, 8, 16, 32, 64 (IOS-4, 10 % stretch).
4. Arc-length (MGDCM): IOS-4 n = 8 to z~ = 0.8 in 50 nominal arc-length increments: increments,
   iterations, cuts, snap-backs jumped, wall time.
5. Contact: the same full stretches with the penalty contact off and on (cost), the largest number
   of interpenetrating fan-triangle pairs on each path, and the cost of the check per increment.
"""

from __future__ import annotations

import sys
import time

from origami_spring import Design
from origami_spring.solver.arclength import ArcLengthOptions, arclength_stretch, limit_points
from origami_spring.solver.contact import interpenetrations
from origami_spring.solver.model import build_model
from origami_spring.solver import PathConvergenceError, PathResult, SolverOptions, stretch
from origami_spring.solver.results import snap_throughs


def _run(
    design: Design, stretch_mm: float, steps: int, solver: str = "splu", *, contact: bool = False, edges: bool = True
) -> tuple[PathResult, float, bool]:
    model = build_model(design)
    t0 = time.perf_counter()
    try:
        opts = SolverOptions(steps=steps, linear_solver=solver, contact=contact, contact_edges=edges)
        r = stretch(model, stretch_mm, opts)
        ok = True
    except PathConvergenceError as exc:
        assert exc.partial is not None
        r, ok = exc.partial, False
    return r, time.perf_counter() - t0, ok


def _full_stretch_mm(design: Design) -> float:
    model = build_model(design)
    lam, _ = design.lambda_for_paper_description
    return (0.8 - model.z0) * lam * design.l_f_mm


def main(quick: bool = False) -> None:
    print("# 1. fine path: IOS-4 r0=10 n=8, 130 mm in 0.25 mm increments")
    d = Design.from_type("IOS-4", r0_mm=10.0, cells=8)
    r, wall, ok = _run(d, 130.0, 130 if quick else 520)
    snaps = snap_throughs(r)
    print(
        f"increments {len(r.increments) - 1} complete={ok} newton_its {r.newton_iterations} cuts {r.cuts} "
        f"wall {wall:.2f} s  snaps {len(snaps)}"
    )
    for s in snaps[:10]:
        print(
            f"  snap at {s.stretch_mm:7.2f} mm (z~ {s.z:.3f}): force {s.force_before_N:.3f} -> {s.force_after_N:.3f} N"
        )

    print("\n# 2. full stretch z~0 -> 0.8, 50 increments, n = 8 (sparse splu vs dense LU)")
    print(f"{'type':8} {'dofs':>5} {'incr':>5} {'its':>5} {'wall_s':>7} {'ms/it':>6} {'dense_s':>8} {'ratio':>6} done")
    for name in ("IOS-4", "RIOS-4", "IOS-8", "RIOS-8"):
        d = Design.from_type(name, r0_mm=10.0, cells=8)
        s_mm = _full_stretch_mm(d)
        r, wall, ok = _run(d, s_mm, 50)
        its = r.newton_iterations + r.relax_iterations
        if quick:
            dense_wall = float("nan")
        else:
            _, dense_wall, _ = _run(d, s_mm, 50, "dense")
        print(
            f"{name:8} {r.model.n_dofs:5d} {len(r.increments) - 1:5d} {its:5d} {wall:7.2f} {1e3 * wall / its:6.2f} "
            f"{dense_wall:8.2f} {dense_wall / wall:6.2f} {ok}"
        )

    print("\n# 3. scaling: IOS-4, 10 % of full stretch in 5 increments")
    print(f"{'n':>3} {'dofs':>6} {'its':>5} {'wall_s':>7} {'ms/it':>7} {'assembly%':>9} {'solve%':>7}")
    for n in (4, 8, 16, 32) if quick else (4, 8, 16, 32, 64):
        d = Design.from_type("IOS-4", r0_mm=10.0, cells=n)
        r, wall, _ = _run(d, 0.1 * _full_stretch_mm(d), 5)
        its = r.newton_iterations + r.relax_iterations
        t = r.timing
        print(
            f"{n:3d} {r.model.n_dofs:6d} {its:5d} {wall:7.2f} {1e3 * wall / its:7.2f} "
            f"{100 * t.assembly_s / t.total_s:9.1f} {100 * t.solve_s / t.total_s:7.1f}"
        )

    print("\n# 4. arc-length (MGDCM): IOS-4 r0=10 n=8 to z~ 0.8, 50 nominal increments")
    d = Design.from_type("IOS-4", r0_mm=10.0, cells=8)
    model = build_model(d)
    t0 = time.perf_counter()
    arc = arclength_stretch(model, _full_stretch_mm(d), ArcLengthOptions(steps=50))
    wall = time.perf_counter() - t0
    p = arc.path
    n_max = sum(1 for lp in limit_points(p) if lp.kind == "force maximum")
    print(
        f"increments {len(p.increments) - 1} newton_its {p.newton_iterations} relax_its {p.relax_iterations} "
        f"cuts {p.cuts} wall {wall:.2f} s  force limit points {n_max}  jumps {len(arc.jumps)}  "
        f"final {p.increments[-1].stretch_mm:.2f} mm {p.increments[-1].force_N:.2f} N"
    )
    for j in arc.jumps:
        print(f"  jump ({j.reason}) at {j.monitor_before_mm:7.2f} mm: {j.load_before:.3f} -> {j.load_after:.3f} N")

    contact_section(quick)


def contact_section(quick: bool = False) -> None:
    """Section 5 alone (``--contact``)."""
    print("\n# 5. contact: full stretch z~0 -> 0.8, 50 increments, n = 8, penalty contact off vs on")
    print("#    (nt_*: node-triangle term alone, contact_edges=False; on_*: with the edge-edge term)")
    print(
        f"{'type':8} {'off_s':>6} {'nt_s':>6} {'on_s':>6} {'cost%':>6} {'its_off':>7} {'its_nt':>6} {'its_on':>6} "
        f"{'ip_off':>6} {'ip_nt':>5} {'ip_on':>5} {'check_ms':>8} done"
    )
    for name in ("IOS-4", "RIOS-4") if quick else ("IOS-4", "RIOS-4", "IOS-8", "RIOS-8"):
        d = Design.from_type(name, r0_mm=10.0, cells=8)
        s_mm = _full_stretch_mm(d)
        off, wall_off, _ = _run(d, s_mm, 50)
        nt, wall_nt, _ = _run(d, s_mm, 50, contact=True, edges=False)
        on, wall_on, ok_on = _run(d, s_mm, 50, contact=True)
        t0 = time.perf_counter()
        for inc in off.increments:
            interpenetrations(off.model, inc.x)
        check_ms = 1e3 * (time.perf_counter() - t0) / len(off.increments)
        ip_off = max(i.interpenetrations for i in off.increments)
        ip_nt = max(i.interpenetrations for i in nt.increments)
        ip_on = max(i.interpenetrations for i in on.increments)
        print(
            f"{name:8} {wall_off:6.2f} {wall_nt:6.2f} {wall_on:6.2f} {100 * (wall_on / wall_off - 1):6.0f} "
            f"{off.newton_iterations:7d} {nt.newton_iterations:6d} {on.newton_iterations:6d} "
            f"{ip_off:6d} {ip_nt:5d} {ip_on:5d} {check_ms:8.2f} {ok_on}"
        )


if __name__ == "__main__":
    if "--contact" in sys.argv:
        contact_section(quick="--quick" in sys.argv)
    else:
        main(quick="--quick" in sys.argv)
