"""Mechanics commands: ``params``, ``force`` and ``fit`` (Eqs. 6-8, Table S2)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import typer

from origami_spring.cli.app import CELLS_HELP, R0_HELP, SIDE_HELP, TYPE_HELP, app, design_from_options, parse_z_range
from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.mechanics import (
    FIT_PARAMETERS,
    MechanicsParams,
    compression_work_mJ,
    energy_mJ,
    extension_mm,
    fit_curve,
    force_per_crease_length,
    paper_mass_g,
    params_for,
    read_curve_csv,
    region,
    stiffness_N_per_mm,
)

Z0_HELP = "Free extension ratio z~0 in (0, 1) (default Table S2; required for other types)."
KC_HELP = "Compression constant k_c of Eq. (6), N/mm (default Table S2)."
KF_HELP = "Crease-folding constant k_F of Eq. (7), N/rad (default Table S2)."
KB_HELP = "Facet-buckling constant k_B of Eq. (7), N/rad, IOS only (default Table S2)."
DESC_HELP = (
    "Length description for z and the Eq. (8) prefactor: paper (Table S1 lambda, the one Table S2 was fitted "
    "with) or geometric (lattice lambda; z~ and z~0 keep their values, so the free length is shorter)."
)
ANGLES_HELP = "Folding angles: paper (omega1 = phi + phi', the paper's model) or dihedral (true angles)."


def _num(x: float | None) -> float | None:
    """JSON number or null (NaN/inf and unknown become null)."""
    if x is None or not math.isfinite(x):
        return None
    return float(x)


def params_record(design: Design, p: MechanicsParams) -> dict[str, Any]:
    """The ``params --json`` object (nulls where not applicable or unknown)."""
    return {
        "type": design.name,
        "z0": p.z0,
        "k_c_N_per_mm": _num(p.k_c_N_per_mm),
        "k_F_N_per_rad": _num(p.k_F_N_per_rad),
        "k_B_N_per_rad": _num(p.k_B_N_per_rad),
        "xi_F": {"computed": _num(p.xi_F), "paper": _num(p.xi_F_paper)},
        "xi_B": {"computed": _num(p.xi_B), "paper": _num(p.xi_B_paper)},
        "angles": p.angles,
        "mass_g_paper": paper_mass_g(design),
        "source": p.source,
    }


@app.command()
def params(
    type_name: str = typer.Argument(..., metavar="TYPE", help=TYPE_HELP),
    z0: float | None = typer.Option(None, "--z0", help=Z0_HELP),
    k_c: float | None = typer.Option(None, "--k-c", help=KC_HELP),
    k_f: float | None = typer.Option(None, "--k-f", help=KF_HELP),
    k_b: float | None = typer.Option(None, "--k-b", help=KB_HELP),
    angles: str = typer.Option("paper", "--angles", help=ANGLES_HELP),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
) -> None:
    """Model constants: Table S2 values and the exponents xi computed from z~0 (ERRATA 10)."""
    design = Design.from_type(type_name)
    p = params_for(design, z0=z0, k_c=k_c, k_F=k_f, k_B=k_b, angles=angles)
    rec = params_record(design, p)
    if as_json:
        typer.echo(json.dumps(rec, indent=2))
        return
    for key, value in rec.items():
        if isinstance(value, dict):
            value = "  ".join(f"{k}={_fmt(v)}" for k, v in value.items())
        typer.echo(f"{key:<14} {_fmt(value)}")


def _fmt(v: object) -> str:
    if v is None:
        return "-"
    return f"{v:.6g}" if isinstance(v, float) else str(v)


@app.command()
def force(
    type_name: str = typer.Argument(..., metavar="TYPE", help=TYPE_HELP),
    r0: float | None = typer.Option(None, "--r0", help=R0_HELP),
    side: float | None = typer.Option(None, "--side", help=SIDE_HELP),
    cells: int = typer.Option(8, "--cells", "-n", help=CELLS_HELP),
    z: str = typer.Option(..., "--z", help="Extension ratio z~ in [0, 1), or START:STOP:COUNT."),
    z0: float | None = typer.Option(None, "--z0", help=Z0_HELP),
    k_c: float | None = typer.Option(None, "--k-c", help=KC_HELP),
    k_f: float | None = typer.Option(None, "--k-f", help=KF_HELP),
    k_b: float | None = typer.Option(None, "--k-b", help=KB_HELP),
    description: str = typer.Option("paper", "--description", help=DESC_HELP),
    angles: str = typer.Option("paper", "--angles", help=ANGLES_HELP),
    as_json: bool = typer.Option(False, "--json", help="Print JSON (an object for one z, a list for a range)."),
) -> None:
    """Force, force per crease length, stiffness, stored energy (from z~0) and full-compression work (Eqs. 6-8)."""
    design = design_from_options(type_name, r0, side, cells)
    p = params_for(design, z0=z0, k_c=k_c, k_F=k_f, k_B=k_b, angles=angles)
    zs = np.asarray(parse_z_range(z), dtype=np.float64)
    ft = force_per_crease_length(design, p, zs, description)
    fn = ft * design.primary_crease_length_mm
    kk = stiffness_N_per_mm(design, p, zs, description)
    ln = extension_mm(design, zs, description)
    reg = region(p, zs)
    work = compression_work_mJ(design, p, description)
    rows = [
        {
            "type": design.name,
            "z": float(zs[i]),
            "region": str(reg[i]),
            "force_N": _num(float(fn[i])),
            "force_per_crease_length_N_per_mm": _num(float(ft[i])),
            "stiffness_N_per_mm": _num(float(kk[i])),
            "extension_mm": float(ln[i]),
            "energy_mJ": _num(energy_mJ(design, p, p.z0, float(zs[i]), description)),
            "compression_work_mJ": _num(work),
            "z0": p.z0,
            "description": description,
        }
        for i in range(zs.size)
    ]
    if as_json:
        typer.echo(json.dumps(rows[0] if len(rows) == 1 else rows, indent=2))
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
    out: dict[str, float] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or name not in FIT_PARAMETERS:
            raise invalid("--fix", item, "NAME=VALUE with NAME one of " + ", ".join(FIT_PARAMETERS))
        try:
            out[name] = float(value)
        except ValueError:
            raise invalid("--fix", item, "NAME=VALUE with a numeric VALUE") from None
    return out


@app.command()
def fit(
    data: Path = typer.Argument(..., metavar="DATA.csv", help="CSV with force_N and z (or length_mm) columns."),
    type_name: str = typer.Argument(..., metavar="TYPE", help=TYPE_HELP),
    r0: float | None = typer.Option(None, "--r0", help=R0_HELP),
    side: float | None = typer.Option(None, "--side", help=SIDE_HELP),
    cells: int = typer.Option(8, "--cells", "-n", help=CELLS_HELP),
    fix: list[str] = typer.Option([], "--fix", help="Hold a parameter fixed, e.g. --fix z0=0.242 (repeatable)."),
    description: str = typer.Option("paper", "--description", help=DESC_HELP),
    angles: str = typer.Option("paper", "--angles", help=ANGLES_HELP),
    plot: Path | None = typer.Option(None, "--plot", help="Save data, fit and residuals here (.png/.pdf/.svg)."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object (with residuals_N)."),
) -> None:
    """Fit z~0, k_c, k_F (and k_B for IOS) to a measured force-extension curve by least squares."""
    from origami_spring.io import check_output_path

    design = design_from_options(type_name, r0, side, cells)
    if plot is not None:
        check_output_path(plot, (".png", ".pdf", ".svg"))
    z, f = read_curve_csv(data, design, description)
    res = fit_curve(design, z, f, fixed=_parse_fix(fix), description=description, angles=angles)
    p = res.params
    rec: dict[str, Any] = {
        "type": design.name,
        "z0": p.z0,
        "k_c_N_per_mm": p.k_c_N_per_mm,
        "k_F_N_per_rad": p.k_F_N_per_rad,
        "k_B_N_per_rad": p.k_B_N_per_rad,
        "xi_F": p.xi_F,
        "xi_B": p.xi_B,
        "stderr": {k: _num(v) for k, v in res.stderr.items()},  # null: fixed, not applicable or undetermined
        "rmse_N": res.rmse_N,
        "points": res.points,
        "free": list(res.free),
        "fixed": sorted(set(FIT_PARAMETERS) - set(res.free) - ({"k_B"} if design.rigidized else set())),
        "description": res.description,
        "angles": p.angles,
    }
    if plot is not None:
        from origami_spring.mechanics.plotting import plot_fit

        plot_fit(res, design, plot)
        typer.echo(f"wrote {plot}", err=True)
    if as_json:
        rec["residuals_N"] = [float(r) for r in res.residuals_N]
        typer.echo(json.dumps(rec, indent=2))
        return
    for key in ("z0", "k_c_N_per_mm", "k_F_N_per_rad", "k_B_N_per_rad", "xi_F", "xi_B"):
        val = rec[key]
        se = rec["stderr"].get(key)
        typer.echo(f"{key:<14} {_fmt(val)}" + (f" ± {_fmt(se)}" if se is not None else ""))
    typer.echo(f"{'rmse_N':<14} {res.rmse_N:.6g}   ({res.points} points, free: {', '.join(res.free)})")
