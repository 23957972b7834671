"""Compile the solver's numba kernels into their on-disk cache before the xdist workers start.

On a fresh clone the cache (``njit(cache=True)``, ``__pycache__/*.nbi`` beside each kernel module) is
empty, and each worker that reaches a contact test compiled the same kernels as the other, side by side
(~45 s of CPU each for the penalty law alone). ``conftest.pytest_xdist_setupnodes`` runs the two
:data:`PARTS` in two processes at once when :func:`cache_is_cold`; a warm cache costs only the check.
Run by hand: ``python tests/numba_warmup.py penalty`` (or ``barrier``).
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

#: Modules with ``njit(cache=True)`` kernels (relative to the package) -> kernels whose index must exist.
KERNEL_MODULES: dict[str, tuple[str, ...]] = {
    "solver/kernels.py": (),
    "solver/linear.py": (),
    "solver/contact/narrow.py": (),
    "solver/contact/sweep.py": (),
    "solver/contact/kernels.py": (
        "node_triangle_kernel",
        "edge_edge_kernel",
        "node_triangle_barrier_kernel",
        "edge_edge_barrier_kernel",
    ),
}

#: One short path per contact law; between them they call every kernel of the modules above.
PARTS = ("penalty", "barrier")


def cache_is_cold() -> bool:
    """Whether some kernel module has no cache index newer than its source (or a named kernel none)."""
    spec = importlib.util.find_spec("origami_spring")
    if spec is None or not spec.submodule_search_locations:
        return False
    package = Path(next(iter(spec.submodule_search_locations)))
    for module, kernels in KERNEL_MODULES.items():
        source = package / module
        cache = source.parent / "__pycache__"
        for pattern in [f"{source.stem}.{k}-*.nbi" for k in kernels] or [f"{source.stem}.*.nbi"]:
            if not any(p.stat().st_mtime >= source.stat().st_mtime for p in cache.glob(pattern)):
                return True
    return False


def main(part: str) -> None:
    """Trace the part's path: IOS-4 n = 2 compressed with penalty contact (displacement and arc-length
    control), or tied at the ends and stretched with barrier contact and friction."""
    from origami_spring import Design
    from origami_spring.solver.arclength import ArcLengthOptions, arclength
    from origami_spring.solver.model import build_model
    from origami_spring.solver.options import SolverOptions
    from origami_spring.solver.trace import simulate

    if part == "penalty":
        m = build_model(Design.from_type("IOS-4", cells=2))
        simulate(m, -3.0, SolverOptions(steps=3, contact=True, check_contact=True))
        arclength(m, -3.0, ArcLengthOptions(steps=3, contact=True, check_contact=True))
    elif part == "barrier":
        m = build_model(Design.from_type("IOS-4", cells=2), tie="ends")
        simulate(m, 1.0, SolverOptions(steps=2, contact=True, contact_law="barrier", friction_mu=0.3))
    else:
        raise SystemExit(f"numba_warmup: part must be one of {', '.join(PARTS)}, got {part!r}")


if __name__ == "__main__":
    main(sys.argv[1])
