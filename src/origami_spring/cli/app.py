"""The Typer application, the options shared by every command, and the parameter -> flag table.

The library validates every value once and names the parameter as the library calls it
(``invalid("cells", ...)``); :data:`FLAGS` maps those names to the flags a user types, so the CLI
prints ``invalid --cells: ...``. This module and the command modules import only the light core
(geometry, errors, io); each command imports what else it needs inside its function.
"""

from __future__ import annotations

import contextlib
import importlib
import re
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Annotated, Any

import typer
import typer.core
import typer.main

from origami_spring.errors import InvalidParameterError, invalid
from origami_spring.geometry.design import MAX_CELLS, MAX_SIDES, Design
from origami_spring.geometry.kinematics import check_z

if TYPE_CHECKING:
    from rich.progress import Progress, ProgressColumn

EXIT_BAD_INPUT = 2
EXIT_NOT_CONVERGED = 3

#: Command name -> the module of ``origami_spring.cli`` that defines it (with ``@app.command``), in the
#: order of ``--help``: the user's path. A command's module is imported only when that command runs or
#: the help lists it, so ``origami-spring shape ...`` loads none of the other commands' imports.
COMMANDS: dict[str, str] = {
    name: module
    for module, names in (
        ("geometry", "shape curve"),
        ("fabrication", "mesh pattern render animate plot instructions inspect"),
        ("mechanics", "params force fit"),
        ("solver", "simulate"),
        ("robots", "eject crawl transform"),
        ("report", "reproduce demo"),
        ("sweep", "sweep design"),
        ("studio", "studio"),
    )
    for name in names.split()
}


class LazyCommands(typer.core.TyperGroup):
    """The top-level group: lists :data:`COMMANDS` and builds a command from its module on first use
    (``ctx`` is Typer's click context, typed ``Any`` as Typer keeps that class private)."""

    def list_commands(self, ctx: Any) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx: Any, cmd_name: str) -> Any:
        if cmd_name not in self.commands and cmd_name in COMMANDS:
            importlib.import_module(f"origami_spring.cli.{COMMANDS[cmd_name]}")
            for info in app.registered_commands:
                assert info.callback is not None
                if (info.name or typer.main.get_command_name(info.callback.__name__)) == cmd_name:
                    self.commands[cmd_name] = typer.main.get_command_from_info(
                        info,
                        pretty_exceptions_short=app.pretty_exceptions_short,
                        rich_markup_mode=self.rich_markup_mode,
                    )
        return self.commands.get(cmd_name)

    def resolve_command(self, ctx: Any, args: list[str]) -> Any:
        if args and args[0] not in COMMANDS:  # not a command: build them all so the error names the close ones
            for name in COMMANDS:
                self.get_command(ctx, name)
        return super().resolve_command(ctx, args)


app = typer.Typer(
    name="origami-spring",
    help="Design, simulate and build interleaved origami springs (IOS/RIOS).",
    cls=LazyCommands,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _print_version(value: bool) -> None:
    if value:
        from origami_spring._version import __version__

        print(f"origami-spring {__version__}")
        raise typer.Exit()


@app.callback()
def _group(
    version: Annotated[
        bool,
        typer.Option("--version", callback=_print_version, is_eager=True, help="Print the version and exit."),
    ] = False,
) -> None:  # the callback also makes Typer build the group before any command is registered
    pass


TYPE_HELP = f"Spring type: IOS-4, RIOS-6, IOS-10, ... (polygon sides even, 4 ... {MAX_SIDES})."
R0_HELP = "Facet circumradius r0, mm (default 10 when --side is not given)."
SIDE_HELP = "Facet side a, mm (instead of --r0)."
CELLS_HELP = f"Number of unit cells n (integer, 1 ... {MAX_CELLS})."
KC_HELP = "Compression constant k_c of Eq. (6), N/mm (default Table S2)."

#: Options declared once and shared by the commands (Typer reads them from the annotations).
TypeName = Annotated[str, typer.Argument(metavar="TYPE", help=TYPE_HELP)]
#: TYPE where ``--segments``/``--spec`` may stand instead (default None).
TypeOrSegments = Annotated[str | None, typer.Argument(metavar="TYPE", help=TYPE_HELP)]
R0 = Annotated[float | None, typer.Option("--r0", help=R0_HELP)]
Side = Annotated[float | None, typer.Option("--side", help=SIDE_HELP)]
Cells = Annotated[int, typer.Option("--cells", "-n", help=CELLS_HELP)]
OptionalZ = Annotated[str | None, typer.Option("--z", help="Extension ratio z~ in [0, 1).")]
Json = Annotated[bool, typer.Option("--json", help="Print one JSON object.")]
ZRange = Annotated[
    str, typer.Option("--z", help="Extension ratios z~ in [0, 1): START:STOP:COUNT (inclusive) or one value.")
]
Z0 = Annotated[
    float | None,
    typer.Option("--z0", help="Free extension ratio z~0 in (0, 1) (default Table S2; required for other types)."),
]


def _flag(name: str) -> str:
    """The flag of a library parameter named like its option: unit suffix dropped, kebab case (``max_force_N``)."""
    return "--" + re.sub(r"_(mm|MPa|N|rad)$", "", name).lower().replace("_", "-")


#: Library parameter name -> the command-line flag that sets it (used when an error is printed): the
#: parameters named like their flag (:func:`_flag`), then the others.
FLAGS: dict[str, str] = {
    **{
        name: _flag(name)
        for name in (
            "r0 side cells z to views size frames fps z_max paper ribbon z0 k_c k_F k_B angles description mu "
            "efficiency cycles target_z recovery_ratio wheel_radius crawl_cycles jobs out steps twist tie poisson weld "
            "crease_stiffness sides rigidized cells_max segments_max top thickness gap youngs_modulus_MPa thickness_mm "
            "crease_length_scale_mm contact_distance_mm twist_rad max_force_N max_diameter_mm min_stroke_mm "
            "summary mesh"
        ).split()
    },
    "type": "TYPE",
    "r0/side": "--r0/--side",
    "output": "-o/--output",
    "quantities": "--quantity",
    "glue_tab_mm": "--tab-depth",
    "fixed": "--fix",
    **{f"fixed {name}": f"--fix {name}" for name in ("z0", "k_c", "k_F", "k_B")},
    "data": "DATA.csv",
    "projectile": "--projectile-g",
    "spring_mass": "--spring-mass-g",
    "measured_free_z": "--fit-free",
    "support": "--support-mm",
    "box_until_z/car_from_z": "--box-until-z/--car-from-z",
    "stretch": "--to/--stretch",
    "length_mm": "--at-length",
    "r0_min_mm": "--r0-min",
    "r0_max_mm": "--r0-max",
    "r0_min_mm/r0_max_mm": "--r0-min/--r0-max",
    "friction_mu": "--friction",
}


def cli_message(exc: InvalidParameterError) -> str:
    """The error line with the library's parameter name replaced by its flag (:data:`FLAGS`); "missing" for a
    value of None (an option not given that this input needs, e.g. ``--z0`` for a type not in Table S2)."""
    flag = FLAGS.get(exc.parameter, exc.parameter)
    if exc.value is None:  # an option the command needs here and the user did not give
        return f"missing {flag}; allowed: {exc.allowed}"
    return f"invalid {flag}: got {exc.value!r}; allowed: {exc.allowed}"


def progress_display(*columns: str | ProgressColumn, off: bool = False, transient: bool = True) -> Progress:
    """The commands' one kind of rich progress display: on stderr, and off (``disable``: it prints nothing) when
    stderr is not a terminal or ``off`` is set (``--quiet``), so a log or a pipe gets only the result lines or the
    one-line error; a transient display (the default) disappears when the work ends."""
    from rich.console import Console
    from rich.progress import Progress

    console = Console(stderr=True)
    return Progress(*columns, console=console, transient=transient, disable=off or not console.is_terminal)


@contextlib.contextmanager
def progress_bar(label: str) -> Iterator[Callable[[int, int], None]]:
    """A :func:`progress_display` bar for work that takes more than a few seconds; yields ``update(done, total)``."""
    from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeRemainingColumn

    columns = (TextColumn(label), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
    with progress_display(*columns) as bar:
        task = bar.add_task(label, total=None)

        def update(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        yield update


def design_from_options(type_name: str | None, r0: float | None, side: float | None, cells: int) -> Design:
    """The :class:`Design` of the shared options (validated by :meth:`Design.from_type`); TYPE is missing
    only where ``--segments``/``--spec`` may stand instead, and the error says so."""
    if type_name is None:
        raise invalid("TYPE", None, "a spring type like IOS-4 or RIOS-6, or --segments SPEC, or --spec FILE.toml")
    return Design.from_type(type_name, r0_mm=r0, side_mm=side, cells=cells)


#: Largest COUNT of a START:STOP:COUNT range of z~: ``force`` evaluates 10^5 points in one array
#: operation (~0.3 s) and prints them in ~2 s (benchmarks/bench_limits.py).
MAX_Z_COUNT = 100_000


def parse_z(text: str, name: str = "z") -> float:
    """One extension ratio typed on the command line (``name`` is the library name of the option)."""
    try:
        value = float(text)
    except ValueError:
        raise invalid(name, text, "a number in [0, 1)") from None
    return float(check_z(value, name)[0])


def parse_z_range(text: str, name: str = "z") -> list[float]:
    """``START:STOP:COUNT`` (inclusive, COUNT >= 1) or a single number."""
    import numpy as np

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
    return [float(v) for v in np.linspace(start, stop, count)]  # inclusive, exact ends
