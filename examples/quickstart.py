"""Quick start: a design, its kinematics, the folded spring in 3D and its crease pattern.

Run: ``python examples/quickstart.py [OUTPUT_DIR]`` (default ``./example-output``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import origami_spring as osp


def main(out: Path) -> dict[str, float]:
    out.mkdir(parents=True, exist_ok=True)
    design = osp.Design.from_type("RIOS-6", r0_mm=10.0, cells=8)
    z = np.linspace(0.0, 0.9, 10)
    kin = osp.kinematics(design, z)  # arrays over z~
    print(f"{design.name}: a = {design.side_mm:.3f} mm, l_f = {design.l_f_mm:.1f} mm")
    for zi, r, tp, tg in zip(z, kin.radius_mm, kin.twist_paper, kin.twist_geometric, strict=True):
        print(f"  z~={zi:4.2f}  r={r:6.3f} mm  twist paper={tp:6.3f} rad  geometric={tg:6.3f} rad")
    spring = osp.fold(design, 0.5)  # every vertex and facet of every ribbon
    mesh = osp.write_mesh(spring, out / "rios6.obj")
    pattern = osp.flat_pattern(design)  # ids shared with `spring.topology`
    print(
        f"wrote {mesh}; sheet: {pattern.vertices_coords.shape[0]} vertices, {pattern.faces_vertices.shape[0]} polygons"
    )
    angles = osp.folding_angles(design, 0.5)
    return {"radius_mm": float(kin.radius_mm[5]), "omega2_rad": float(angles.omega2[0])}


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("example-output"))
