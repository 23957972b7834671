"""Segmented springs in the solver against the lattice and the series model (r0 = 10 mm, 6 mm from
the free state, twist free).

Run: ``.venv/bin/python benchmarks/study_segments.py [--steps 6] [--stretch 6] [SPEC ...]``.
One row per spring: the largest relative twist error along the path against the lattice at every
segment's own extension (``SeriesComparison.lattice_error``; the uniform springs' value is the
tolerance the segmented ones are held to), the same at the end against the series model, the
largest |total twist| / |first segment's twist| (0 for an equal-and-opposite flip), and the end forces.
"""

from __future__ import annotations

import argparse

import numpy as np

from origami_spring.geometry.segments import SpringDesign
from origami_spring.solver import SolverOptions, simulate
from origami_spring.solver.segments_model import build_segments_model, compare_with_series

SPECS = (
    "RIOS-4:2",
    "IOS-4:2",
    "IOS-4:4",
    "RIOS-4:1,IOS-4:1",
    "IOS-4:1,RIOS-4:1",
    "RIOS-4:2,IOS-4:2",
    "IOS-4:2,RIOS-4:2",
    "IOS-4:2:right,IOS-4:2:left",
    "RIOS-4:2:right,RIOS-4:2:left",
    "IOS-4:1:right,IOS-4:1:left",
)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("specs", nargs="*", default=list(SPECS))
    ap.add_argument("--steps", type=int, default=6)
    ap.add_argument("--stretch", type=float, default=6.0)
    args = ap.parse_args()
    print(
        f"{'spring':30} {'outcome':10} {'err_lat':>7} {'err_ser':>7} {'net/seg':>7} "
        f"{'tw_solver':>9} {'tw_lat':>8} {'tw_ser':>8} {'F':>7} {'F_ser':>7}"
    )
    for spec in args.specs:
        spring = SpringDesign.from_spec(spec)
        model = build_segments_model(spring)
        r = simulate(model, args.stretch, SolverOptions(steps=args.steps))
        if not r.complete:
            print(f"{spec:30} {r.outcome.value:10}", flush=True)
            continue
        c = compare_with_series(spring, model, r)
        tw, lat, ser = c.twist_rad[-1], c.lattice_twist_rad[-1], c.series_twist_rad[-1]
        err_ser = abs(tw.sum() - ser.sum()) / np.abs(ser).sum()
        net = float(np.max(np.abs(c.twist_rad[1:].sum(axis=1)) / np.abs(c.twist_rad[1:, 0])))
        print(
            f"{spec:30} {r.outcome.value:10} {c.lattice_error().max():7.3f} {err_ser:7.3f} {net:7.3f} "
            f"{tw.sum():9.4f} {lat.sum():8.4f} {ser.sum():8.4f} {c.force_N[-1]:7.3f} {c.series_force_N[-1]:7.3f}",
            flush=True,
        )


if __name__ == "__main__":
    main()
