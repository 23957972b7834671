"""Geometry commands: ``shape`` and ``curve``."""

from __future__ import annotations

import sys
from pathlib import Path

import typer

from origami_spring.cli.app import (
    R0,
    Cells,
    Json,
    OptionalZ,
    Side,
    TypeOrSegments,
    ZRange,
    app,
    design_from_options,
    parse_z,
    parse_z_range,
)
from origami_spring.cli.segments import FORCE_HELP, Force, Segments, Spec, spring_from_options, state_for_options
from origami_spring.errors import invalid
from origami_spring.io import atomic_write_text, check_output_path, column_records, csv_text, json_text


@app.command()
def shape(
    type_name: TypeOrSegments = None,
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    z: OptionalZ = None,
    as_json: Json = False,
    segments: Segments = None,
    spec: Spec = None,
    force: Force = None,
) -> None:
    """Shape of the folded spring at one extension ratio (radius, angles, twist, length)."""
    if segments is None and spec is None and force is None:  # uniform: the shape record
        from origami_spring.geometry.records import shape_record

        design = design_from_options(type_name, r0, side, cells)
        if z is None:
            raise invalid("--z", None, "an extension ratio z~ in [0, 1) (or --force N)")
        rec = shape_record(design, parse_z(z))
    else:  # the series record
        from origami_spring.mechanics.series_records import series_record

        rec = series_record(
            state_for_options(spring_from_options(type_name, r0, side, cells, segments, spec), z, force)
        )
    if as_json:
        typer.echo(json_text(rec))
        return
    width = max(len(k) for k in rec)
    for key, value in rec.items():
        if isinstance(value, dict):
            text = "  ".join(f"{k}={_fmt(v)}" for k, v in value.items())
        elif isinstance(value, list):  # segments: one compact JSON object each
            text = "; ".join(json_text(v, indent=None) for v in value)
        else:
            text = _fmt(value)
        typer.echo(f"{key:<{width}}  {text}")


def _fmt(v: object) -> str:
    return f"{v:.6g}" if isinstance(v, float) else str(v)


@app.command()
def curve(
    type_name: TypeOrSegments = None,
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    z: ZRange = "0:0.9:46",
    csv_path: Path | None = typer.Option(None, "--csv", help="Write CSV here (default: standard output)."),
    segments: Segments = None,
    spec: Spec = None,
    force: str | None = typer.Option(None, "--force", help=FORCE_HELP + " START:STOP:COUNT for a range."),
    as_json: bool = typer.Option(
        False, "--json", help="Print the rows as a JSON list of objects (column -> value, null where undefined)."
    ),
) -> None:
    """Every quantity over a range of z~ as CSV (twist and length in both descriptions), or as JSON."""
    if csv_path is not None:
        check_output_path(csv_path, (".csv",), name="--csv", inputs=(spec,))
    if segments is None and spec is None and force is None:
        from origami_spring.mechanics.columns import curve_columns

        cols = curve_columns(design_from_options(type_name, r0, side, cells), parse_z_range(z))
    else:  # kinematic (--z) or series (--force) ranges
        from origami_spring.mechanics.series_records import series_columns

        spring = spring_from_options(type_name, r0, side, cells, segments, spec)
        cols = series_columns(state_for_options(spring, None if force is not None else z, force, ranges=True))
    if as_json:  # the CSV's rows at full precision; long lists print compact (as force --json)
        rows = column_records(cols)
        typer.echo(json_text(rows, indent=2 if len(rows) <= 1000 else None))
    if csv_path is not None:
        atomic_write_text(csv_path, csv_text(cols))
        typer.echo(f"wrote {csv_path} ({len(cols['z'])} rows)", err=True)
    elif not as_json:
        sys.stdout.write(csv_text(cols))
