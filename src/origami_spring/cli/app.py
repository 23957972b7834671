"""The Typer application and the options shared by every command."""

from __future__ import annotations

import math

import typer

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import check_z

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_NOT_CONVERGED",
    "app",
    "check_size_options",
    "design_from_options",
    "parse_z",
    "parse_z_range",
]

EXIT_BAD_INPUT = 2
EXIT_NOT_CONVERGED = 3

app = typer.Typer(
    name="origami-spring",
    help="Design, simulate and build interleaved origami springs (IOS/RIOS).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

TYPE_HELP = "Spring type: IOS-4, RIOS-6, IOS-10, ... (polygon sides even, >= 4)."
R0_HELP = "Facet circumradius r0, mm (default 10 when --side is not given)."
SIDE_HELP = "Facet side a, mm (instead of --r0)."
CELLS_HELP = "Number of unit cells n (integer, 1 ... 10000)."

#: Largest --r0/--side accepted, mm (1 km): beyond it squares of lengths overflow in the geometry.
MAX_SIZE_MM = 1e6
#: Largest --cells accepted: bounds the memory of the folded lattice (2kn facets) and of the meshes.
MAX_CELLS = 10_000
#: Largest COUNT of a START:STOP:COUNT range of z~.
MAX_Z_COUNT = 100_000


def check_size_options(r0: float | None, side: float | None, cells: int) -> None:
    """Validate ``--r0``/``--side``/``--cells`` with CLI-named errors."""
    for name, value in (("--r0", r0), ("--side", side)):
        if value is not None and not (math.isfinite(value) and 0 < value <= MAX_SIZE_MM):
            raise invalid(name, value, f"a positive finite number of mm, at most {MAX_SIZE_MM:g}")
    if r0 is not None and side is not None:
        raise invalid("--r0/--side", f"--r0 {r0} --side {side}", "only one of --r0 and --side")
    if not 1 <= cells <= MAX_CELLS:
        raise invalid("--cells", cells, f"an integer in [1, {MAX_CELLS}]")


def design_from_options(type_name: str, r0: float | None, side: float | None, cells: int) -> Design:
    """Build a :class:`Design` from the common CLI options, with CLI-named errors."""
    check_size_options(r0, side, cells)
    return Design.from_type(type_name, r0_mm=r0, side_mm=side, cells=cells)


def parse_z(text: str, name: str = "--z") -> float:
    """One extension ratio from the command line."""
    try:
        value = float(text)
    except ValueError:
        raise invalid(name, text, "a number in [0, 1)") from None
    return float(check_z(value, name)[0])


def parse_z_range(text: str, name: str = "--z") -> list[float]:
    """``START:STOP:COUNT`` (inclusive, COUNT >= 1) or a single number."""
    parts = text.split(":")
    if len(parts) == 1:
        return [parse_z(text, name)]
    if len(parts) != 3:
        raise invalid(name, text, "START:STOP:COUNT, e.g. 0:0.9:46, or one number")
    start, stop = parse_z(parts[0], name), parse_z(parts[1], name)
    try:
        count = int(parts[2])
    except ValueError:
        raise invalid(name, text, "START:STOP:COUNT with an integer COUNT >= 1") from None
    if not 1 <= count <= MAX_Z_COUNT:
        raise invalid(name, text, f"START:STOP:COUNT with COUNT in [1, {MAX_Z_COUNT}]")
    if count == 1:
        return [start]
    return [start + (stop - start) * i / (count - 1) for i in range(count)]


CellsOption = typer.Option(8, "--cells", "-n", help=CELLS_HELP)
