"""``--segments SPEC`` / ``--spec FILE.toml`` / ``--force N`` for the geometry and picture commands.

The commands ``shape``, ``curve``, ``mesh``, ``render``, ``animate``, ``pattern`` and ``simulate`` declare
these options and call these helpers; a uniform spring (TYPE, no segment options) keeps its own path
unchanged. Heavy modules load lazily.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from origami_spring.cli.app import design_from_options, parse_z, parse_z_range
from origami_spring.errors import invalid

if TYPE_CHECKING:
    from origami_spring.geometry.segments import SpringDesign

SEGMENTS_HELP = (
    "A spring of segments, bottom first: TYPE:CELLS[:right|left] items separated by commas, e.g. "
    "IOS-4:4:right,IOS-4:4:left (one polygon; --r0/--side set the size; replaces TYPE and --cells)."
)
FORCE_HELP = (
    "End force, N: every segment at the z~ that carries it (series equilibrium, Table S2 presets); instead of --z."
)
#: The options shared by the commands (``--segments`` help extended where a command adds to it).
Segments = Annotated[str | None, typer.Option("--segments", help=SEGMENTS_HELP)]
Spec = Annotated[
    Path | None,
    typer.Option(
        "--spec", help="A TOML spec file with \\[\\[segment]] tables (type, cells, chirality) and r0_mm or side_mm."
    ),
]
Force = Annotated[str | None, typer.Option("--force", help=FORCE_HELP)]


def spring_from_options(
    type_name: str | None, r0: float | None, side: float | None, cells: int, segments: str | None, spec: Path | None
) -> SpringDesign:
    """The spring the options describe: TYPE (uniform), ``--segments`` or ``--spec``, exactly one."""
    from origami_spring.geometry.segments import SpringDesign, load_spec

    given = [n for n, v in (("TYPE", type_name), ("--segments", segments), ("--spec", spec)) if v is not None]
    if len(given) != 1:
        raise invalid("TYPE/--segments/--spec", " ".join(given) or "none", "exactly one of TYPE, --segments, --spec")
    if type_name is not None:
        return SpringDesign.uniform(design_from_options(type_name, r0, side, cells))
    if segments is not None:
        return SpringDesign.from_spec(segments, r0_mm=r0, side_mm=side)
    assert spec is not None
    if r0 is not None or side is not None:
        raise invalid("--r0/--side", r0 if r0 is not None else side, "the size from the spec file (r0_mm or side_mm)")
    return load_spec(spec)


def state_for_options(spring: SpringDesign, z: str | None, force: str | None, *, ranges: bool = False) -> Any:
    """A :class:`~origami_spring.mechanics.series.SeriesState` from ``--z`` (kinematic) or ``--force``."""
    from origami_spring.mechanics.series import kinematic_state, series_equilibrium

    if (z is None) == (force is None):
        raise invalid("--z/--force", f"--z {z} --force {force}", "exactly one of --z and --force")
    if z is not None:
        return kinematic_state(spring, parse_z_range(z) if ranges else parse_z(z))
    assert force is not None
    parts = force.split(":") if ranges else [force]
    try:
        if len(parts) == 3 and 1 <= int(parts[2]) <= 100_000:
            lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
            values = [lo + (hi - lo) * i / max(n - 1, 1) for i in range(n)]
        elif len(parts) == 1:
            values = [float(force)]
        else:
            raise ValueError
    except ValueError:
        allowed = "a force in N, or START:STOP:COUNT (COUNT 1 ... 100000)" if ranges else "a force in N"
        raise invalid("--force", force, allowed) from None
    return series_equilibrium(spring, values)
