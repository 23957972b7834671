"""Mechanics commands: ``params``, ``force`` and ``fit`` (Eqs. 6-8, Table S2)."""

from __future__ import annotations

from pathlib import Path

import typer

from origami_spring.cli.app import (
    KC_HELP,
    MAX_Z_COUNT,
    R0,
    TYPE_HELP,
    Z0,
    Cells,
    Json,
    Side,
    TypeName,
    app,
    design_from_options,
    parse_z_range,
    progress_bar,
)
from origami_spring.csvio import MAX_CSV_BYTES, MAX_FIT_POINTS
from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.io import check_output_path, json_text

KF_HELP = "Crease-folding constant k_F of Eq. (7), N/rad (default Table S2)."
KB_HELP = "Facet-buckling constant k_B of Eq. (7), N/rad, IOS only (default Table S2)."
DESC_HELP = (
    "Length description for z and the Eq. (8) prefactor: paper (Table S1 lambda, the one Table S2 was fitted "
    "with) or geometric (lattice lambda; z~ and z~0 keep their values, so the free length is shorter)."
)
ANGLES_HELP = "Folding angles: paper (omega1 = phi + phi', the paper's model) or dihedral (true angles)."


def _fmt(v: object) -> str:
    if v is None:
        return "-"
    return f"{v:.6g}" if isinstance(v, float) else str(v)


@app.command()
def params(
    type_name: TypeName,
    z0: Z0 = None,
    k_c: float | None = typer.Option(None, "--k-c", help=KC_HELP),
    k_f: float | None = typer.Option(None, "--k-f", help=KF_HELP),
    k_b: float | None = typer.Option(None, "--k-b", help=KB_HELP),
    angles: str = typer.Option("paper", "--angles", help=ANGLES_HELP),
    as_json: Json = False,
) -> None:
    """Model constants: Table S2 values and the exponents xi computed from z~0 (ERRATA 10)."""
    from origami_spring.mechanics import params_for
    from origami_spring.mechanics.records import params_record

    design = Design.from_type(type_name)
    rec = params_record(design, params_for(design, z0=z0, k_c=k_c, k_F=k_f, k_B=k_b, angles=angles))
    if as_json:
        typer.echo(json_text(rec))
        return
    for key, value in rec.items():
        text = "  ".join(f"{k}={_fmt(v)}" for k, v in value.items()) if isinstance(value, dict) else _fmt(value)
        typer.echo(f"{key:<14} {text}")


@app.command()
def force(
    type_name: TypeName,
    z: str = typer.Option(
        ...,
        "--z",
        help=f"Extension ratio z~ in [0, 1), or START:STOP:COUNT (COUNT 1 ... {MAX_Z_COUNT}, ~2 s at the limit).",
    ),
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    z0: Z0 = None,
    k_c: float | None = typer.Option(None, "--k-c", help=KC_HELP),
    k_f: float | None = typer.Option(None, "--k-f", help=KF_HELP),
    k_b: float | None = typer.Option(None, "--k-b", help=KB_HELP),
    description: str = typer.Option("paper", "--description", help=DESC_HELP),
    angles: str = typer.Option("paper", "--angles", help=ANGLES_HELP),
    as_json: bool = typer.Option(False, "--json", help="Print JSON (an object for one z, a list for a range)."),
) -> None:
    """Force, force per crease length, stiffness, stored energy (from z~0) and full-compression work (Eqs. 6-8)."""
    from origami_spring.mechanics import params_for
    from origami_spring.mechanics.records import force_records

    design = design_from_options(type_name, r0, side, cells)
    p = params_for(design, z0=z0, k_c=k_c, k_F=k_f, k_B=k_b, angles=angles)
    rows = force_records(design, p, parse_z_range(z), description)
    if as_json:
        # long lists print compact (the indenting encoder is ~10x slower than the C one)
        typer.echo(json_text(rows[0] if len(rows) == 1 else rows, indent=2 if len(rows) <= 1000 else None))
        return
    typer.echo(f"{design.name}  z0={p.z0:.4g}  ({p.source}; {description} description)")
    typer.echo(f"{'z':>8} {'region':>11} {'force_N':>12} {'F~ N/mm':>12} {'dF/dz N/mm':>12} {'energy_mJ':>11}")
    for r in rows:
        typer.echo(
            f"{r['z']:>8.4f} {r['region']:>11} {_fmt(r['force_N']):>12} "
            f"{_fmt(r['force_per_crease_length_N_per_mm']):>12} {_fmt(r['stiffness_N_per_mm']):>12} "
            f"{_fmt(r['energy_mJ']):>11}"
        )


def _parse_fix(items: list[str]) -> dict[str, float]:
    """``NAME=VALUE`` items typed on the command line (the fit checks the names and the values)."""
    out: dict[str, float] = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep:
            raise invalid("fixed", item, "NAME=VALUE, e.g. z0=0.242")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise invalid("fixed", item, "NAME=VALUE with a numeric VALUE") from None
    return out


@app.command()
def fit(
    data: Path = typer.Argument(
        ...,
        metavar="DATA.csv",
        help=f"CSV with force_N and z (or length_mm) columns: at most {MAX_FIT_POINTS} rows (~40 s at the limit) "
        f"and {MAX_CSV_BYTES // 2**20} MiB.",
    ),
    type_name: str = typer.Argument(..., metavar="TYPE", help=TYPE_HELP),
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    fix: list[str] = typer.Option([], "--fix", help="Hold a parameter fixed, e.g. --fix z0=0.242 (repeatable)."),
    description: str = typer.Option("paper", "--description", help=DESC_HELP),
    angles: str = typer.Option("paper", "--angles", help=ANGLES_HELP),
    plot: Path | None = typer.Option(None, "--plot", help="Save data, fit and residuals here (.png/.pdf/.svg)."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object (with residuals_N)."),
) -> None:
    """Fit z~0, k_c, k_F (and k_B for IOS) to a measured force-extension curve by least squares."""
    from origami_spring.mechanics import fit_curve, read_curve_csv
    from origami_spring.mechanics.records import fit_record

    design = design_from_options(type_name, r0, side, cells)
    if plot is not None:
        check_output_path(plot, (".png", ".pdf", ".svg"), name="--plot", inputs=(data,))
    z, f = read_curve_csv(data, design, description)
    with progress_bar("fit: pass over the points") as update:
        res = fit_curve(design, z, f, fixed=_parse_fix(fix), description=description, angles=angles, progress=update)
    rec = fit_record(design, res, residuals=as_json)
    if plot is not None:
        from origami_spring.mechanics.plotting import plot_fit

        plot_fit(res, design, plot)
        typer.echo(f"wrote {plot}", err=True)
    if as_json:
        typer.echo(json_text(rec))
        return
    for key in ("z0", "k_c_N_per_mm", "k_F_N_per_rad", "k_B_N_per_rad", "xi_F", "xi_B"):
        se = rec["stderr"].get(key)
        typer.echo(f"{key:<14} {_fmt(rec[key])}" + (f" ± {_fmt(se)}" if se is not None else ""))
    typer.echo(f"{'rmse_N':<14} {res.rmse_N:.6g}   ({res.points} points, free: {', '.join(res.free)})")
