"""Robot commands: ``eject``, ``crawl`` and ``transform`` (paper Figs 4-6)."""

from __future__ import annotations

from dataclasses import replace
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import typer

from origami_spring.cli.app import (
    KC_HELP,
    R0,
    TYPE_HELP,
    Z0,
    Cells,
    Json,
    Side,
    TypeName,
    ZRange,
    app,
    design_from_options,
    parse_z,
    parse_z_range,
)
from origami_spring.errors import invalid
from origami_spring.geometry.design import check_description
from origami_spring.io import check_output_path, json_text
from origami_spring.ranges import MAX_CYCLES

if TYPE_CHECKING:
    from origami_spring.robots.ejector import Ejection

DESC_HELP = "Length description: 'paper' (Eq. 5, Table S1 lambda) or 'geometric' (vertex lattice)."
_PLOT_SUFFIXES = (".png", ".pdf", ".svg")


def _eject_line(e: Ejection) -> str:
    return (
        f"{e.spring.name:<7} z0 {e.spring.z0_mm:8.2f} mm  M {e.spring.mass_g:6.3f} g  "
        f"W {e.spring.stored_energy_mJ:8.3f} mJ  x/z0 eq9 {e.ratio_eq9:9.2f}  energy {e.ratio_energy:9.2f}"
    )


@app.command("eject")
def eject_cmd(
    type_name: str = typer.Argument(
        ...,
        metavar="TYPE",
        help=TYPE_HELP + " Also POS, or ALL for the ranking (the paper's springs, r0 = 10 mm, n = 8).",
    ),
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    mu: float | None = typer.Option(
        None, "--mu", help="Friction coefficient mu, dimensionless (default 0.3 assumed: the paper gives none)."
    ),
    projectile_g: float | None = typer.Option(
        None, "--projectile-g", help="Projectile mass m, g (default 0.362, the hexagram of Table S3)."
    ),
    efficiency: float = typer.Option(1.0, "--efficiency", help="Efficiency eta of the energy variant, (0, 1]."),
    spring_mass_g: float | None = typer.Option(
        None,
        "--spring-mass-g",
        help="Spring mass M, g (default Table S3 for the paper's springs, else the sheet mass).",
    ),
    z0: Z0 = None,
    kc: float | None = typer.Option(None, "--k-c", "--kc", help=KC_HELP),
    description: str = typer.Option("paper", "--description", help=DESC_HELP),
    as_json: Json = False,
) -> None:
    """Ejection distance x_ej and x_ej/z0 by Eq. 9 as printed and by a consistent energy balance."""
    from origami_spring.mechanics import params_for
    from origami_spring.robots import eject, ejection_ranking, ejector_spring, paper_pos
    from origami_spring.robots.ejector import DEFAULT_MU, DEFAULT_PROJECTILE_G

    mu = DEFAULT_MU if mu is None else mu
    projectile_g = DEFAULT_PROJECTILE_G if projectile_g is None else projectile_g
    desc = check_description(description)
    if type_name.strip().upper() == "ALL":
        options = {"--r0": r0, "--side": side, "--cells": None if cells == 8 else cells, "--z0": z0, "--k-c": kc}
        options["--spring-mass-g"] = spring_mass_g
        given = " ".join(f"{flag} {value}" for flag, value in options.items() if value is not None)
        if given:  # the ranking is of the paper's springs; these options would be silently ignored
            raise invalid("TYPE ALL", given, "no size/constant options with ALL (r0 = 10 mm, n = 8, Table S2/S3)")
        ranking = ejection_ranking(projectile_g=projectile_g, mu=mu, efficiency=efficiency, description=desc)
        if as_json:
            out = {v: [e.to_record() for e in ranking[v]] for v in ranking}
            typer.echo(json_text({"ranking": out, "mu": mu, "projectile_g": projectile_g}))
            return
        for v, title in (("eq9", "Eq. 9 as printed"), ("energy", "energy balance (ERRATA 13)")):
            typer.echo(f"ranking by {title}:")
            for e in ranking[v]:
                typer.echo("  " + _eject_line(e))
        return
    if type_name.strip().upper() == "POS":
        pos_design = design_from_options("IOS-4", r0, side, cells)  # same squares as IOS-4; validates sizes
        spring = paper_pos(side_mm=pos_design.side_mm, cells=cells)
        if z0 is not None or kc is not None:
            spring = replace(
                spring,
                z0=spring.z0 if z0 is None else z0,
                k_c_N_per_mm=spring.k_c_N_per_mm if kc is None else kc,
                params_source="given" if z0 is not None and kc is not None else spring.params_source + " (part given)",
            )
        es = ejector_spring(spring, description=desc, mass_g=spring_mass_g)
    else:
        design = design_from_options(type_name, r0, side, cells)
        es = ejector_spring(design, params=params_for(design, z0=z0, k_c=kc), description=desc, mass_g=spring_mass_g)
    e = eject(es, projectile_g=projectile_g, mu=mu, efficiency=efficiency)
    if as_json:
        typer.echo(json_text(e.to_record()))
        return
    typer.echo(_eject_line(e))
    typer.echo(f"  eq9:    x_ej = {e.x_eq9_mm:.1f} mm  (mu for x/z0 = 3: {e.mu_for_ratio_eq9:.3g})")
    typer.echo(f"  energy: x_ej = {e.x_energy_mm:.1f} mm  (mu for x/z0 = 3: {e.mu_for_ratio_energy:.3g})")


@app.command("crawl")
def crawl_cmd(
    type_name: TypeName,
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    cycles: int = typer.Option(
        5, "--cycles", help=f"Number of crawl cycles N, 1 ... {MAX_CYCLES} (~2 s at the limit)."
    ),
    target_z: str = typer.Option("0.8", "--target-z", help="Extension ratio z~ reached by each stretch, in (z~0, 1)."),
    z0: Z0 = None,
    recovery_ratio: float = typer.Option(1.0, "--recovery-ratio", help="Recovery ratio rho in [0, 1]."),
    fit_free: str | None = typer.Option(
        None, "--fit-free", help="Measured free extensions 'f0,f1,...' (Fig. 5a) to fit rho instead."
    ),
    support: float = typer.Option(0.0, "--support-mm", help="Support length needed on each ledge, mm."),
    description: str = typer.Option("paper", "--description", help=DESC_HELP),
    as_json: Json = False,
    plot: Path | None = typer.Option(None, "--plot", help="Write the u/z0 plot (Fig. 5b) here (.png/.pdf/.svg)."),
) -> None:
    """Crawl cycles (Fig. 5b): head, tail and centre displacement, energy per cycle, cliff crossing."""
    from origami_spring.mechanics import params_for
    from origami_spring.robots import cliff_crossing, crawl, fit_recovery_ratio

    desc = check_description(description)
    design = design_from_options(type_name, r0, side, cells)
    zt = parse_z(target_z, "--target-z")
    params = params_for(design, z0=z0)
    rho = recovery_ratio
    if fit_free is not None:
        try:
            values = [float(v) for v in fit_free.split(",")]
        except ValueError:
            raise invalid(
                "--fit-free", fit_free, "comma-separated free extension ratios, e.g. 0.24,0.25,0.26"
            ) from None
        rho = fit_recovery_ratio(values, zt)
    if plot is not None:
        check_output_path(plot, _PLOT_SUFFIXES, name="--plot")
    known = params if params.k_F_N_per_rad is not None and np.isfinite(params.k_c_N_per_mm) else None
    res = crawl(
        design, z_free=params.z0, cycles=cycles, target_z=zt, recovery_ratio=rho, description=desc, params=known
    )
    cliff = cliff_crossing(design, z_free=params.z0, target_z=zt, support_mm=support, description=desc)
    rec = res.to_record()
    rec["recovery_ratio_source"] = "fitted to --fit-free" if fit_free is not None else "given"
    rec["cliff"] = cliff.to_record()
    if plot is not None:
        from origami_spring.robots.figures import plot_crawl

        plot_crawl([res], plot)
        rec["plot"] = str(plot)
    if as_json:
        typer.echo(json_text(rec))
        return
    typer.echo(f"{design.name}: z0 = {res.z0_mm:.2f} mm, stretched {res.stretched_length_mm:.2f} mm, rho = {rho:.4g}")
    u = res.u_over_z0  # a property computing three arrays: once, not per printed line
    for i in range(cycles + 1):
        e = "" if res.energy_per_cycle_mJ is None or i == 0 else f"  energy {res.energy_per_cycle_mJ[i - 1]:.3f} mJ"
        typer.echo(
            f"  cycle {i}: head {u['head'][i]:7.3f}  tail {u['tail'][i]:7.3f}  centre {u['centre'][i]:7.3f} (u/z0){e}"
        )
    typer.echo(
        f"  cliff: reach {cliff.gap_reach_ratio:.2f} L0, balance {cliff.gap_balance_ratio:.2f} L0 "
        f"(paper Fig. 5c: 1.3 L0 step by step)"
    )
    if plot is not None:
        typer.echo(f"wrote {plot}", err=True)


@app.command("transform")
def transform_cmd(
    r0: float | None = typer.Option(None, "--r0", help="Circumradius r0 of each IOS-4, mm (instead of --side)."),
    side: float | None = typer.Option(None, "--side", help="Square side a, mm (default 10: z = 96.4 z~)."),
    cells: int = typer.Option(4, "--cells", "-n", help="Unit cells n of each half (4 in the paper)."),
    wheel_radius: float = typer.Option(20.0, "--wheel-radius", help="Wheel radius R, mm."),
    z: ZRange = "0:0.9:10",
    box_until_z: float | None = typer.Option(
        None, "--box-until-z", help="Closed box up to this z~ (default 0.242, an assumption: Fig. 6c gives no number)."
    ),
    car_from_z: float | None = typer.Option(
        None, "--car-from-z", help="Car from this z~ on (default 0.5, an assumption: Fig. 6c gives no number)."
    ),
    as_json: Json = False,
    plot: Path | None = typer.Option(None, "--plot", help="Write the rotation plot (Fig. 6) here (.png/.pdf/.svg)."),
) -> None:
    """Transformer (Fig. 6): rotation of the middle vs extension, rolling distance, configurations."""
    from origami_spring.robots import transformer_design, transformer_motion
    from origami_spring.robots.transformer import DEFAULT_BOX_UNTIL_Z, DEFAULT_CAR_FROM_Z

    box_until_z = DEFAULT_BOX_UNTIL_Z if box_until_z is None else box_until_z
    car_from_z = DEFAULT_CAR_FROM_Z if car_from_z is None else car_from_z
    if plot is not None:
        check_output_path(plot, _PLOT_SUFFIXES, name="--plot")
    design = transformer_design(side_mm=side, r0_mm=r0, cells=cells)
    motion = partial(
        transformer_motion, design, wheel_radius_mm=wheel_radius, box_until_z=box_until_z, car_from_z=car_from_z
    )
    m = motion(parse_z_range(z))
    rec = m.to_record()
    if plot is not None:
        from origami_spring.robots.figures import plot_transformer

        plot_transformer(motion(np.linspace(0, 0.95, 96)), plot)
        rec["plot"] = str(plot)
    if as_json:
        typer.echo(json_text(rec))
        return
    typer.echo(f"transformer: 2 x IOS-4, a = {design.side_mm:.4g} mm, n = {cells}; z = {m.lambda_lf_mm:.2f} z~ mm")
    for i in range(m.z.size):
        typer.echo(
            f"  z~ {m.z[i]:.3f}  z {m.extension_mm_paper[i]:7.2f} mm  theta {m.theta_rad_paper[i]:7.3f} rad (paper)"
            f"  {m.theta_rad_geometric[i]:7.3f} rad (geometric)  rolling {m.rolling_mm_paper[i]:7.1f} mm"
            f"  {m.configuration[i]}"
        )
    if plot is not None:
        typer.echo(f"wrote {plot}", err=True)
