"""Printable solids at the free state: plate pairs that interpenetrate, per type and thickness.

Run: ``python benchmarks/study_solids.py`` (r0 = 10 mm, n = 8, gap 0.2 mm; the table in
docs/fabrication.md). Each cell is "pairs (of them within one ribbon)", or "refused" when the
thickness is refused by :func:`origami_spring.export.solid.thicken`.
"""

from __future__ import annotations

import numpy as np

from origami_spring import Design, InvalidParameterError, fold
from origami_spring.export.solid import plate_intersections, thicken
from origami_spring.mechanics.params import TABLE_S2

THICKNESSES_MM = (0.2, 0.5, 1.0)


def main() -> None:
    print("| type | z~0 | plates | " + " | ".join(f"t = {t} mm" for t in THICKNESSES_MM) + " |")
    for name, row in TABLE_S2.items():
        d = Design.from_type(name, r0_mm=10.0, cells=8)
        f = fold(d, row.z0)
        cells, plates = [], 0
        for t in THICKNESSES_MM:
            try:
                solid = thicken(f, thickness_mm=t, gap_mm=0.2)
            except InvalidParameterError:
                cells.append("refused")
                continue
            plates = solid.n_plates
            pairs = plate_intersections(solid)
            same = int(np.sum(solid.plates_ribbon[pairs[:, 0]] == solid.plates_ribbon[pairs[:, 1]]))
            cells.append(f"{len(pairs)} ({same})")
        print(f"| {name} | {row.z0} | {plates} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
