"""The sliding-ribbon model (tie ``ends``) against the tied one (tie ``vertices``), Eq. (8) and both twist
descriptions, for IOS-4, RIOS-4, IOS-6, IOS-8 at n = 8, r0 = 10 mm, z~0 -> 0.8 (paper z~).

Run: ``.venv/bin/python benchmarks/study_sliding.py [--steps 50] [--cells 8] [--friction MU] [--law barrier|penalty]
[--ties vertices,ends] [--z 0.8] [TYPE ...]``.
Prints one row per design and tie (:func:`origami_spring.solver.sliding.sliding_row`); ``--out FILE`` also
writes them as JSON (the report's sliding table reads ``src/origami_spring/data/sliding_study.json``).
"""

from __future__ import annotations

import argparse
import sys

from origami_spring.geometry.design import Design
from origami_spring.io import atomic_write_text
from origami_spring.solver.result import PathConvergenceError
from origami_spring.solver.sliding import SLIDING_TIES, sliding_row, sliding_study_json


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("types", nargs="*", default=["IOS-4", "RIOS-4", "IOS-6", "IOS-8"])
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--cells", type=int, default=8)
    ap.add_argument("--friction", type=float, default=0.0)
    ap.add_argument("--ties", default=",".join(SLIDING_TIES))
    ap.add_argument("--law", choices=("barrier", "penalty"), default="barrier", help="contact law of the ends tie")
    ap.add_argument("--z", type=float, default=0.8, help="target paper z~")
    ap.add_argument("--out", default=None, help="also write the rows as JSON here (rewritten after every row)")
    args = ap.parse_args()
    print(
        f"{'type':7} {'tie':8} {'law':7} {'mu':>4} {'outcome':15} {'z_end':>6} {'w_end':>7} {'F_end':>8} {'F_eq8':>8} "
        f"{'F_rms':>6} {'w@10N':>6} {'tw_pap':>7} {'tw_geo':>7} {'pen':>4} {'glued':>5} {'wall_s':>7}"
    )
    rows = []
    command = "python benchmarks/study_sliding.py " + " ".join(sys.argv[1:])
    for name in args.types:
        d = Design.from_type(name, cells=args.cells)
        for tie in args.ties.split(","):
            try:
                r = sliding_row(d, tie, args.z, args.steps, args.friction if tie == "ends" else 0.0, args.law)
            except PathConvergenceError as err:
                print(f"{name:7} {tie:8} no path: {err}", flush=True)
                continue
            rows.append(r)
            if args.out:
                atomic_write_text(args.out, sliding_study_json(rows, command))
            print(
                f"{r.design:7} {r.tie:8} {r.contact_law:7} {r.friction_mu:4.2f} {r.outcome:15} {r.z_end:6.3f} "
                f"{r.stretch_end_mm:7.2f} "
                f"{r.force_end_N:8.3f} {r.force_eq8_N:8.3f} {r.force_rms_rel:6.3f} {r.stretch_at_limit_mm:6.1f} "
                f"{r.twist_rms_paper:7.3f} "
                f"{r.twist_rms_geometric:7.3f} {r.max_interpenetrations:4d} {r.max_glued_overlaps:5d} {r.wall_s:7.1f}",
                flush=True,
            )


if __name__ == "__main__":
    main()
