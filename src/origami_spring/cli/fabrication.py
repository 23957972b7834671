"""Fabrication and picture commands: ``pattern``, ``render``, ``animate`` and ``plot``."""

from __future__ import annotations

from pathlib import Path

import typer

from origami_spring.cli.app import R0, Cells, Side, TypeName, Z, app, design_from_options, parse_z
from origami_spring.errors import invalid
from origami_spring.export.patterns import PATTERN_FORMATS
from origami_spring.io import check_output_path
from origami_spring.viz.animate import ANIMATION_FORMATS
from origami_spring.viz.plots import QUANTITIES
from origami_spring.viz.render import VIEWS

__all__ = ["animate", "pattern", "plot", "render"]

_VIEWS_HELP = "Comma-separated views: " + ", ".join(VIEWS)


def _size(text: str) -> tuple[int, int]:
    """``WIDTHxHEIGHT`` typed on the command line (the library checks the range)."""
    try:
        w, h = (int(p) for p in text.lower().split("x"))
    except ValueError:
        raise invalid("size", text, "WIDTHxHEIGHT in pixels, e.g. 1800x720") from None
    return w, h


def _views(text: str) -> list[str]:
    """Comma-separated view names (the library checks each name)."""
    return [v.strip() for v in text.split(",") if v.strip()]


@app.command()
def pattern(
    type_name: TypeName,
    output: Path = typer.Option(..., "-o", "--output", help="Output file: " + ", ".join(PATTERN_FORMATS)),
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    paper: str = typer.Option("a4", "--paper", help="PDF paper: a4 or letter (tiled when the pattern is larger)."),
    glue_tab: bool = typer.Option(False, "--glue-tab", help="Add glue tabs on the base polygons (ribbons 1..k-1)."),
    tab_depth: float | None = typer.Option(None, "--tab-depth", help="Glue-tab depth, mm (default 0.4 a; < a/2)."),
    z: str = typer.Option("0", "--z", help="z~ of the FOLD folded frame and fold angles (0 = folded flat)."),
    ribbon: int | None = typer.Option(None, "--ribbon", help="Export only this ribbon (0-based: 0 ... k-1)."),
) -> None:
    """True-scale crease pattern of every ribbon (SVG, DXF, PDF on A4/Letter, FOLD 1.2)."""
    from origami_spring.export.patterns import default_glue_tab_mm, write_pattern

    design = design_from_options(type_name, r0, side, cells)
    if tab_depth is not None and not glue_tab:
        raise invalid("--tab-depth", tab_depth, "only together with --glue-tab")
    depth = (default_glue_tab_mm(design) if tab_depth is None else tab_depth) if glue_tab else None
    write_pattern(design, output, paper=paper, glue_tab_mm=depth, z=parse_z(z), ribbon=ribbon)
    typer.echo(f"wrote {output}", err=True)


@app.command()
def render(
    type_name: TypeName,
    z: Z,
    output: Path = typer.Option(..., "-o", "--output", help="Output PNG file."),
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    views: str = typer.Option("iso,side,top", "--views", help=_VIEWS_HELP),
    size: str = typer.Option("1800x720", "--size", help="Image size WIDTHxHEIGHT, pixels (64 ... 8000 each)."),
) -> None:
    """PNG of the folded spring at z~ (several views, a colour per ribbon, creases drawn)."""
    from origami_spring.viz.render import render_png

    design = design_from_options(type_name, r0, side, cells)
    render_png(design, parse_z(z), output, views=_views(views), size_px=_size(size))
    typer.echo(f"wrote {output}", err=True)


@app.command()
def animate(
    type_name: TypeName,
    to: str = typer.Option(..., "--to", help="Final extension ratio z~ in [0, 1) (the stretch starts at 0)."),
    output: Path = typer.Option(..., "-o", "--output", help="Output file: .gif, or .mp4 when ffmpeg is installed."),
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    frames: int = typer.Option(30, "--frames", help="Frames from z~ = 0 to --to (2 ... 1000)."),
    fps: float = typer.Option(15.0, "--fps", help="Frames per second, 0.5 ... 60."),
    no_return: bool = typer.Option(False, "--no-return", help="Stop at --to instead of returning to 0."),
    views: str = typer.Option("iso,top", "--views", help=_VIEWS_HELP),
    size: str = typer.Option("960x540", "--size", help="Frame size WIDTHxHEIGHT, pixels (64 ... 8000 each)."),
) -> None:
    """Animation of the stretch from z~ = 0 to --to, showing the twist (GIF; MP4 with ffmpeg)."""
    from origami_spring.viz.animate import write_animation

    design = design_from_options(type_name, r0, side, cells)
    zz = parse_z(to, "to")
    check_output_path(output, ANIMATION_FORMATS)
    write_animation(
        design, zz, output, frames=frames, fps=fps, bounce=not no_return, views=_views(views), size_px=_size(size)
    )
    typer.echo(f"wrote {output}", err=True)


@app.command()
def plot(
    type_names: list[str] = typer.Argument(..., metavar="TYPE...", help="One or more spring types."),
    output: Path = typer.Option(..., "-o", "--output", help="Output file: .png, .pdf or .svg."),
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    quantity: list[str] = typer.Option(
        ["radius", "twist", "omega1"], "--quantity", "-q", help="Repeatable: " + ", ".join(QUANTITIES)
    ),
    z_max: str = typer.Option("0.95", "--z-max", help="Largest z~ on the x axis, in (0, 1)."),
) -> None:
    """Curves vs z~ (r/r0, twist in both descriptions, folding angles), one panel per quantity."""
    from origami_spring.viz.plots import plot_quantities

    designs = [design_from_options(t, r0, side, cells) for t in type_names]
    zmax = parse_z(z_max, "z_max")
    check_output_path(output, (".png", ".pdf", ".svg"))
    plot_quantities(designs, quantity, output, z_max=zmax)
    typer.echo(f"wrote {output}", err=True)
