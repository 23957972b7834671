"""Geometry commands: ``shape``, ``curve`` and ``mesh``."""

from __future__ import annotations

import csv
import io
import json
import sys
from pathlib import Path

import numpy as np
import typer

from origami_spring.cli.app import R0, Cells, Json, Side, TypeName, Z, app, design_from_options, parse_z, parse_z_range
from origami_spring.export.mesh import MESH_FORMATS
from origami_spring.io import atomic_write_text, check_output_path

__all__ = ["columns_to_csv", "curve", "mesh", "shape"]


def columns_to_csv(cols: dict[str, np.ndarray]) -> str:
    """CSV text of named columns (floats with 12 significant digits, NaN as an empty cell)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    names = list(cols)
    writer.writerow(names)
    for row in zip(*(cols[n] for n in names), strict=True):
        writer.writerow(["" if (isinstance(v, float) and np.isnan(v)) else f"{float(v):.12g}" for v in row])
    return buf.getvalue()


def _fmt(v: object) -> str:
    return f"{v:.6g}" if isinstance(v, float) else str(v)


@app.command()
def shape(type_name: TypeName, z: Z, r0: R0 = None, side: Side = None, cells: Cells = 8, as_json: Json = False) -> None:
    """Shape of the folded spring at one extension ratio (radius, angles, twist, length)."""
    from origami_spring.geometry.records import shape_record

    rec = shape_record(design_from_options(type_name, r0, side, cells), parse_z(z))
    if as_json:
        typer.echo(json.dumps(rec, indent=2, allow_nan=False))
        return
    width = max(len(k) for k in rec)
    for key, value in rec.items():
        text = "  ".join(f"{k}={_fmt(v)}" for k, v in value.items()) if isinstance(value, dict) else _fmt(value)
        typer.echo(f"{key:<{width}}  {text}")


@app.command()
def curve(
    type_name: TypeName,
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    z: str = typer.Option(
        "0:0.9:46", "--z", help="Extension ratios z~ in [0, 1): START:STOP:COUNT (inclusive) or one value."
    ),
    csv_path: Path | None = typer.Option(None, "--csv", help="Write CSV here (default: standard output)."),
) -> None:
    """Every quantity over a range of z~ as CSV (twist and length in both descriptions, forces)."""
    from origami_spring.geometry.records import curve_columns
    from origami_spring.mechanics import columns  # noqa: F401  the force columns of the curve CSV

    design = design_from_options(type_name, r0, side, cells)
    zs = parse_z_range(z)
    if csv_path is not None:
        check_output_path(csv_path, (".csv",), name="--csv")
    text = columns_to_csv(curve_columns(design, zs))
    if csv_path is None:
        sys.stdout.write(text)
    else:
        atomic_write_text(csv_path, text)
        typer.echo(f"wrote {csv_path} ({len(zs)} rows)", err=True)


@app.command()
def mesh(
    type_name: TypeName,
    z: Z,
    output: Path = typer.Option(..., "-o", "--output", help="Output file: " + ", ".join(MESH_FORMATS)),
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
) -> None:
    """3D mesh of the folded spring (format from the suffix)."""
    from origami_spring.export.mesh import write_mesh
    from origami_spring.geometry.folded import fold

    design = design_from_options(type_name, r0, side, cells)
    zz = parse_z(z)
    check_output_path(output, tuple(MESH_FORMATS))
    write_mesh(fold(design, zz), output)
    typer.echo(f"wrote {output}", err=True)
