"""Fabrication and picture commands: ``mesh``, ``pattern``, ``instructions``, ``inspect``, ``render``, ``animate``,
``plot``."""

from __future__ import annotations

from pathlib import Path

import typer

from origami_spring.cli.app import (
    CELLS_HELP,
    R0,
    Cells,
    OptionalZ,
    Side,
    TypeName,
    TypeOrSegments,
    app,
    design_from_options,
    parse_z,
    parse_z_range,
    progress_bar,
)
from origami_spring.cli.segments import SEGMENTS_HELP, Force, Segments, Spec, spring_from_options, state_for_options
from origami_spring.errors import invalid
from origami_spring.export.patterns import PATTERN_FORMATS, default_glue_tab_mm, write_pattern
from origami_spring.export.pdf import MAX_PDF_PAGES
from origami_spring.io import check_output_path
from origami_spring.viz.animate import MAX_FRAMES, write_animation
from origami_spring.viz.plots import QUANTITIES, plot_quantities
from origami_spring.viz.render import VIEWS, render_png


def _size(text: str) -> tuple[int, int]:
    parts = text.lower().split("x")
    try:
        w, h = (int(p) for p in parts)
    except ValueError:
        raise invalid("--size", text, "WIDTHxHEIGHT in pixels, e.g. 1800x720") from None
    return w, h


def _views(text: str) -> list[str]:
    """``--views`` split at commas (the renderer checks the names)."""
    return [v.strip() for v in text.split(",") if v.strip()]


def _frames(text: str) -> tuple[float, ...]:
    """``--frames``: ``Z1,Z2,...`` or ``START:STOP:COUNT``."""
    if ":" in text:
        return tuple(parse_z_range(text, "--frames"))
    parts = [p.strip() for p in text.split(",")]
    if not all(parts):
        raise invalid("--frames", text, "Z1,Z2,... or START:STOP:COUNT, e.g. 0.2,0.5,0.8 or 0:0.9:10")
    return tuple(parse_z(p, "--frames") for p in parts)


@app.command()
def mesh(
    type_name: TypeOrSegments = None,
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    z: OptionalZ = None,
    output: Path = typer.Option(
        ..., "-o", "--output", help="Output file: .obj .stl .glb .gltf .ply (surface); .stl .3mf .glb with --thickness."
    ),
    segments: Segments = None,
    spec: Spec = None,
    force: Force = None,
    weld: str = typer.Option(
        "ribbon",
        "--weld",
        help="Vertex sharing: ribbon (shared within a ribbon: manifold strips), none (per facet), "
        "all (shared between ribbons: not manifold).",
    ),
    thickness: float | None = typer.Option(
        None, "--thickness", help="Printable solid: plate thickness, mm (each facet half a closed mitred plate)."
    ),
    gap: float | None = typer.Option(None, "--gap", help="With --thickness: clearance at creases, mm (default 0.2)."),
) -> None:
    """3D mesh of the folded spring (format from the suffix), or a printable solid with --thickness."""
    from origami_spring.export.mesh import MESH_FORMATS, check_weld, write_mesh
    from origami_spring.export.solid import DEFAULT_GAP_MM, SOLID_FORMATS, write_solid
    from origami_spring.geometry.folded import fold

    check_weld(weld)
    if segments is not None or spec is not None or force is not None:
        from origami_spring.geometry.segmented import fold_segments

        if thickness is not None or gap is not None:
            raise invalid("--thickness", thickness, "none with --segments/--spec/--force (uniform springs only)")
        state = state_for_options(spring_from_options(type_name, r0, side, cells, segments, spec), z, force)
        check_output_path(output, tuple(MESH_FORMATS), inputs=(spec,))
        folded = fold_segments(state.spring, state.z).folded()
    else:
        design = design_from_options(type_name, r0, side, cells)
        zz = parse_z(z if z is not None else "")
        if thickness is None and gap is not None:
            raise invalid("--gap", gap, "only together with --thickness")
        if thickness is not None and weld != "ribbon":
            raise invalid("--weld", weld, "ribbon (the default) with --thickness: plates are separate bodies")
        check_output_path(output, tuple(MESH_FORMATS if thickness is None else SOLID_FORMATS))
        folded = fold(design, zz)
    if thickness is None:
        write_mesh(folded, output, weld=weld)
    else:
        write_solid(folded, output, thickness_mm=thickness, gap_mm=DEFAULT_GAP_MM if gap is None else gap)
    typer.echo(f"wrote {output}", err=True)


@app.command()
def pattern(
    type_name: TypeOrSegments = None,
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    output: Path = typer.Option(
        ...,
        "-o",
        "--output",
        help="Output file: " + ", ".join(PATTERN_FORMATS) + f" (a PDF has at most {MAX_PDF_PAGES} pages, ~1.5 s each).",
    ),
    paper: str = typer.Option("a4", "--paper", help="PDF paper: a4 or letter (tiled when the pattern is larger)."),
    glue_tab: bool = typer.Option(False, "--glue-tab", help="Add glue tabs on the base polygons (ribbons 1..k-1)."),
    tab_depth: float | None = typer.Option(None, "--tab-depth", help="Glue-tab depth, mm (default 0.4 a; < a/2)."),
    z: str | None = typer.Option(
        None, "--z", help="FOLD: z~ of the top-level fold angles (default: the free state z~0, Table S2; 0 = flat)."
    ),
    ribbon: int | None = typer.Option(None, "--ribbon", help="Export only this ribbon (0-based: 0 ... k-1)."),
    frames: str | None = typer.Option(
        None, "--frames", help="FOLD: one folded frame per z~: Z1,Z2,... or START:STOP:COUNT (the stretch)."
    ),
    segments: str | None = typer.Option(
        None, "--segments", help=SEGMENTS_HELP + " A chirality flip writes one file per part (NAME-partN)."
    ),
    spec: Spec = None,
) -> None:
    """True-scale crease pattern of every ribbon (SVG, DXF, PDF on A4/Letter, FOLD 1.2)."""
    spring = spring_from_options(type_name, r0, side, cells, segments, spec)
    design = spring.design(0)
    zz = None if z is None else parse_z(z)
    frame_z = None if frames is None else _frames(frames)
    if frame_z is not None and output.suffix.lower() != ".fold":
        raise invalid("--frames", frames, "only with a .fold output")
    if tab_depth is not None and not glue_tab:
        raise invalid("--tab-depth", tab_depth, "only together with --glue-tab")
    depth = None
    if glue_tab:
        depth = default_glue_tab_mm(design) if tab_depth is None else tab_depth
    if type_name is not None:
        with progress_bar("pattern pages") as update:
            write_pattern(
                design, output, paper=paper, glue_tab_mm=depth, z=zz, ribbon=ribbon, frames=frame_z,
                progress=update,
            )  # fmt: skip
        typer.echo(f"wrote {output}", err=True)
        return
    from origami_spring.export.segment_patterns import write_segments_pattern

    for path in write_segments_pattern(
        spring, output, paper=paper, glue_tab_mm=depth, z=zz, ribbon=ribbon, frames=frame_z, inputs=(spec,)
    ):
        typer.echo(f"wrote {path}", err=True)


@app.command()
def render(
    type_name: TypeOrSegments = None,
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    z: OptionalZ = None,
    output: Path = typer.Option(..., "-o", "--output", help="Output PNG file."),
    views: str = typer.Option("iso,side,top", "--views", help="Comma-separated views: " + ", ".join(VIEWS)),
    size: str = typer.Option("1800x720", "--size", help="Image size WIDTHxHEIGHT, pixels."),
    segments: Segments = None,
    spec: Spec = None,
    force: Force = None,
) -> None:
    """PNG of the folded spring at z~ (several views, a colour per ribbon, creases drawn)."""
    if segments is not None or spec is not None or force is not None:
        from origami_spring.viz.segmented import render_segments_png

        state = state_for_options(spring_from_options(type_name, r0, side, cells, segments, spec), z, force)
        check_output_path(output, (".png",), inputs=(spec,))
        render_segments_png(state, output, views=_views(views), size_px=_size(size))
    else:
        design = design_from_options(type_name, r0, side, cells)
        zz = parse_z(z if z is not None else "")
        render_png(design, zz, output, views=_views(views), size_px=_size(size))
    typer.echo(f"wrote {output}", err=True)


@app.command()
def animate(
    type_name: TypeOrSegments = None,
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    to: str = typer.Option(..., "--to", help="Final extension ratio z~ in [0, 1) (the stretch starts at 0)."),
    output: Path = typer.Option(..., "-o", "--output", help="Output file: .gif, or .mp4 when ffmpeg is installed."),
    frames: int = typer.Option(
        30,
        "--frames",
        help=f"Frames from z~ = 0 to --to (2 ... {MAX_FRAMES}; ~0.45 s each at 960x540, streamed to the file).",
    ),
    fps: float = typer.Option(15.0, "--fps", help="Frames per second, 0.5 ... 60."),
    no_return: bool = typer.Option(False, "--no-return", help="Stop at --to instead of returning to 0."),
    views: str = typer.Option("iso,top", "--views", help="Comma-separated views: " + ", ".join(VIEWS)),
    size: str = typer.Option("960x540", "--size", help="Frame size WIDTHxHEIGHT, pixels."),
    segments: str | None = typer.Option(None, "--segments", help=SEGMENTS_HELP + " Every segment at one z~."),
    spec: Spec = None,
) -> None:
    """Animation of the stretch from z~ = 0 to --to, showing the twist (GIF; MP4 with ffmpeg)."""
    if segments is not None or spec is not None:
        from origami_spring.viz.segmented import write_segments_animation

        spring = spring_from_options(type_name, r0, side, cells, segments, spec)
        check_output_path(output, (".gif",), inputs=(spec,))
        with progress_bar("animate frames") as update:
            write_segments_animation(
                spring, parse_z(to, "--to"), output, frames=frames, fps=fps, bounce=not no_return,
                views=_views(views), size_px=_size(size), progress=update,
            )  # fmt: skip
    else:
        design = design_from_options(type_name, r0, side, cells)
        zz = parse_z(to, "--to")
        with progress_bar("animate frames") as update:
            write_animation(
                design, zz, output, frames=frames, fps=fps, bounce=not no_return, views=_views(views),
                size_px=_size(size), progress=update,
            )  # fmt: skip
    typer.echo(f"wrote {output}", err=True)


@app.command()
def plot(
    type_names: list[str] = typer.Argument(..., metavar="TYPE...", help="One or more spring types."),
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    quantity: list[str] = typer.Option(
        ["radius", "twist", "omega1"], "--quantity", "-q", help="Repeatable: " + ", ".join(QUANTITIES)
    ),
    z_max: str = typer.Option("0.95", "--z-max", help="Largest z~ on the x axis, in (0, 1)."),
    output: Path = typer.Option(..., "-o", "--output", help="Output file: .png, .pdf or .svg."),
) -> None:
    """Curves vs z~ (r/r0, twist in both descriptions, folding angles), one panel per quantity."""
    designs = [design_from_options(t, r0, side, cells) for t in type_names]
    check_output_path(output, (".png", ".pdf", ".svg"))
    plot_quantities(designs, quantity, output, z_max=parse_z(z_max, "--z-max"))  # the plot refuses z~ = 0
    typer.echo(f"wrote {output}", err=True)


@app.command()
def instructions(
    type_name: TypeName,
    r0: R0 = None,
    side: Side = None,
    cells: int = typer.Option(8, "--cells", "-n", help=CELLS_HELP + " At most 40 here."),
    output: Path = typer.Option(..., "-o", "--output", help="Output file: guide.pdf or guide.html (self-contained)."),
    paper: str = typer.Option("a4", "--paper", help="PDF pages and the pattern they refer to: a4 or letter."),
) -> None:
    """Step-by-step folding guide (print, score, pre-fold, stack, interleave, glue), a picture per step."""
    from origami_spring.export.guide import GUIDE_FORMATS, guide_pages, write_guide
    from origami_spring.export.instructions import folding_guide

    design = design_from_options(type_name, r0, side, cells)
    check_output_path(output, GUIDE_FORMATS)
    guide = folding_guide(design, paper)
    write_guide(design, output, paper=paper)
    pages = f", {guide_pages(guide)} pages" if output.suffix.lower() == ".pdf" else ""
    typer.echo(f"wrote {output} ({len(guide.steps)} steps{pages}, about {guide.minutes:.0f} min)", err=True)


@app.command()
def inspect(
    path: Path = typer.Argument(..., metavar="FILE.fold", help="A FOLD file (written by this toolkit or another)."),
) -> None:
    """Read a FOLD file: counts, assignments, frames, the design it came from, what a simulator needs."""
    from origami_spring.export.fold_reader import read_fold

    summary = read_fold(path)
    typer.echo("\n".join(summary.lines()))
