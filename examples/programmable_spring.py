"""A programmed spring whose twist reverses along the stroke, which no uniform spring can do.

``RIOS-4:3:right,IOS-4:5:left`` (r0 = 10 mm): under a rising end force the soft right-handed RIOS
segment unfolds first and the spring twists one way; the stiffer, longer left-handed IOS segment
catches up and the total twist passes through zero and reverses. A uniform spring's twist has one
sign over the whole stroke. Series model (Table S2 presets, paper description).

Run: ``python examples/programmable_spring.py [OUTPUT_FOLDER]`` (default: ``example-output``, as the other examples).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np

from origami_spring.geometry.segments import SpringDesign
from origami_spring.mechanics.series import series_equilibrium

SPEC = "RIOS-4:3:right,IOS-4:5:left"


def main(out: Path) -> dict[str, Any]:
    """Sweep the force, plot twist vs length, return the reversal point."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    spring = SpringDesign.from_spec(SPEC, r0_mm=10.0)
    force = np.linspace(0.0, 30.0, 301)
    state = series_equilibrium(spring, force)
    twist = state.twist_rad("paper")
    length = state.length_mm("paper")
    peak = int(np.argmax(twist))
    flip = peak + int(np.flatnonzero(twist[peak:] < 0)[0])
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(length, twist, "k", label="whole spring")
    for i, seg in enumerate(spring.segments):
        ax.plot(length, state.segment_twist_rad("paper")[:, i], "--", label=f"{seg.name} ({seg.chirality})")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("length z (mm, Eq. 5)")
    ax.set_ylabel("twist (rad, Eq. 4)")
    ax.set_title(f"{SPEC}: twist reverses at F = {force[flip]:.2f} N")
    ax.legend(fontsize=8)
    out.mkdir(parents=True, exist_ok=True)
    png = out / "programmable_spring.png"
    fig.savefig(png, dpi=120)
    plt.close(fig)
    print(f"peak twist {twist[peak]:.3f} rad at {force[peak]:.2f} N; reverses by {force[flip]:.2f} N; plot {png}")
    return {
        "peak_twist_rad": float(twist[peak]),
        "reversal_force_N": float(force[flip]),
        "final_twist_rad": float(twist[-1]),
    }


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("example-output"))
