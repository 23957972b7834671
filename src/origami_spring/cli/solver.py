"""``origami-spring simulate``: the bar-and-hinge solver from the command line (loaded when the command runs)."""

from __future__ import annotations

import math
from dataclasses import asdict, replace
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from origami_spring.cli.app import R0, Cells, Side, TypeOrSegments, app, design_from_options, parse_z, progress_display
from origami_spring.cli.segments import SEGMENTS_HELP, Spec, spring_from_options
from origami_spring.errors import ConvergenceError, invalid
from origami_spring.io import check_output_path

if TYPE_CHECKING:
    from origami_spring.solver.result import PathPoint

#: Path-following modes of ``simulate --control``.
CONTROL_MODES: tuple[str, ...] = ("displacement", "arclength")


@app.command()
def simulate(
    type_name: TypeOrSegments = None,
    output: Path = typer.Option(..., "-o", "--output", help="Per-increment CSV."),
    r0: R0 = None,
    side: Side = None,
    cells: Cells = 8,
    to: str | None = typer.Option(
        None, "--to", help="Target paper extension ratio z~ (Eq. 5, preset lambda); default 0.8."
    ),
    stretch_mm: float | None = typer.Option(None, "--stretch", help="End displacement from the free state, mm."),
    steps: int = typer.Option(
        50,
        "--steps",
        help="Nominal number of increments (cut adaptively); with --control arclength the number of "
        "arc-length increments (the first moves the end by target/steps).",
    ),
    control: str = typer.Option(
        "displacement",
        "--control",
        help="displacement: the end displacement is prescribed (a snap-back stops the run, exit 3); "
        "arclength: MGDCM arc-length with the end force as load factor, traced through limit points "
        "(snap-backs that do not return are jumped and reported); --to/--stretch is then the target "
        "end extension at which to stop.",
    ),
    twist: str = typer.Option("free", "--twist", help="Rotation of the top end: free (twist) or locked (torque)."),
    tie: str = typer.Option(
        "vertices",
        "--tie",
        help="How ribbons are joined: vertices, creases, or ends (glued only at the end polygons, "
        "the interleave held by contact, which is then on: ribbons may slide and separate).",
    ),
    z0: float | None = typer.Option(None, "--z0", help="Free extension ratio z~0 in (0, 1) (default Table S2)."),
    youngs: float | None = typer.Option(None, "--youngs-modulus", help="E, MPa (default 1738.3, Note S3)."),
    poisson: float | None = typer.Option(None, "--poisson", help="Poisson ratio (default 0.3)."),
    thickness: float | None = typer.Option(None, "--thickness", help="Sheet thickness t, mm (default 0.1)."),
    crease_scale: float | None = typer.Option(
        None, "--crease-length-scale", help="Crease length scale L*, mm (Filipov 2017; default 5 t)."
    ),
    crease_stiffness: float | None = typer.Option(
        None, "--crease-stiffness", help="Crease stiffness per unit length, N/rad (overrides L*)."
    ),
    calibrate: bool = typer.Option(
        False,
        "--calibrate",
        help="Fit the crease stiffness to Table S2's Eq. 8 force curve for z~ from z~0 to 0.6 first.",
    ),
    summary_path: Path | None = typer.Option(None, "--summary", help="JSON summary."),
    mesh_path: Path | None = typer.Option(None, "--mesh", help="Deformed mesh with per-facet energy colours."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar."),
    contact: bool = typer.Option(
        False,
        "--contact/--no-contact",
        help="Node-triangle and edge-edge penalty contact between facets (needed to compress below z~0); default off.",
    ),
    contact_distance: float | None = typer.Option(
        None, "--contact-distance", help="Onset gap d0 of the penalty contact, mm (default 0.5 t)."
    ),
    check_contact: bool = typer.Option(
        False,
        "--check-contact",
        help="Count interpenetrating facet pairs at every increment (default: at the start and the end only).",
    ),
    friction: float = typer.Option(
        0.0,
        "--friction",
        help="Coulomb friction coefficient mu between facets in contact (regularised; needs --contact or "
        "--tie ends); default 0.",
    ),
    segments: str | None = typer.Option(
        None, "--segments", help=SEGMENTS_HELP + " A chirality flip is modelled glued (the joint polygon shared)."
    ),
    spec: Spec = None,
    back: bool = typer.Option(
        False,
        "--back",
        help="After reaching the target, unload back to the free state (displacement control; the CSV "
        "runs out and back, so snap-through hysteresis shows).",
    ),
) -> None:
    """Stretch a spring with the bar-and-hinge solver (Newton; displacement or arc-length control).

    Exits 3 when an increment does not converge at the minimum step; the files then hold the
    converged increments only.
    """
    from rich.progress import BarColumn, TextColumn, TimeElapsedColumn

    from origami_spring.solver import SolverOptions
    from origami_spring.solver import simulate as simulate_path
    from origami_spring.solver.arclength import ArcLengthOptions, arclength, limit_points
    from origami_spring.solver.model import Stiffness, build_model, check_tie
    from origami_spring.solver.results import (
        MESH_SUFFIXES,
        snap_throughs,
        write_deformed_mesh,
        write_path_csv,
        write_summary,
    )
    from origami_spring.solver.trace import check_stretch

    spring = None
    if segments is not None or spec is not None:
        from origami_spring.solver.segments_model import carrier_design

        spring = spring_from_options(type_name, r0, side, cells, segments, spec)
        if calibrate:
            raise invalid("--calibrate", "with --segments", "--calibrate for a uniform TYPE only")
        design = carrier_design(spring)
    else:
        design = design_from_options(type_name, r0, side, cells)
    if control not in CONTROL_MODES:
        raise invalid("--control", control, "one of " + ", ".join(CONTROL_MODES))
    check_tie(tie)
    from origami_spring.solver.sliding import max_iterations_for

    opts = SolverOptions(  # validates --steps, --twist, --contact-distance and --friction before any work
        steps=steps,
        twist=twist,
        contact=contact or tie == "ends",
        contact_distance_mm=contact_distance,
        check_contact=check_contact,
        friction_mu=friction,
        max_iterations=max_iterations_for(tie, SolverOptions.max_iterations),  # as the sliding study
    )
    if to is not None and stretch_mm is not None:
        raise invalid("--to/--stretch", f"--to {to} --stretch {stretch_mm}", "only one of --to and --stretch")
    given = {"youngs_modulus_MPa": youngs, "poisson": poisson, "thickness_mm": thickness}
    if changes := {name: value for name, value in given.items() if value is not None}:
        design = replace(design, material=replace(design.material, name="command line", **changes))
    for name, path, suffixes in (
        ("output", output, (".csv",)),
        ("summary", summary_path, (".json",)),
        ("mesh", mesh_path, MESH_SUFFIXES),
    ):
        if path is not None:  # the suffixes differ, so no two of these outputs can be one file
            check_output_path(path, suffixes, name=name)
    stiff = Stiffness.from_material(design, crease_length_scale_mm=crease_scale)  # validates --crease-length-scale
    if crease_stiffness is not None:  # validated there
        stiff = stiff.with_crease(crease_stiffness, "--crease-stiffness (command line)")
    if calibrate:
        from origami_spring.solver.calibrate import calibrate_crease_stiffness

        cal = calibrate_crease_stiffness(design, tie=tie)
        stiff = cal.stiffness
        typer.echo(f"calibrated crease stiffness {stiff.crease_N_per_rad:.4g} N/rad (RMS {cal.rms_N:.3g} N)", err=True)
    if spring is None or spring.is_uniform:
        model = build_model(design, tie=tie, z0=z0, stiffness=stiff)
    else:
        from origami_spring.solver.segments_model import build_segments_model

        model = build_segments_model(spring, tie=tie, z0=z0, stiffness=stiff, design=design)
    if stretch_mm is None:
        target = parse_z(to, "--to") if to is not None else 0.8
        displacement = design.stretch_mm(target, model.z0, "paper")
        if displacement == 0.0:
            raise invalid("--to", to, f"a z~ different from the free state z~0 = {model.z0:g}")
    else:
        displacement = stretch_mm
        if not math.isfinite(displacement) or displacement == 0.0:
            raise invalid("--stretch", stretch_mm, "a finite non-zero displacement, mm")
    check_stretch(model, displacement)  # the library's check, before any work (--to/--stretch in its message)
    if back and control == "arclength":
        raise invalid("--back", "--control arclength", "--back with --control displacement only")
    if friction != 0.0 and control == "arclength":
        raise invalid("--friction", friction, "0 with --control arclength (friction: displacement control only)")
    if friction != 0.0 and not (contact or tie == "ends"):
        raise invalid("--friction", friction, "0 unless contact is on (--contact or --tie ends)")
    jumps_text = ""
    travel = abs(displacement) * (2.0 if back else 1.0)
    columns = (TextColumn(f"{design.name} {tie}"), BarColumn(), TextColumn("{task.percentage:>5.1f}%"))
    with progress_display(*columns, TimeElapsedColumn(), off=quiet) as bar:
        task = bar.add_task("stretch", total=1.0)
        done = [0.0, 0.0]

        def on_point(p: PathPoint) -> None:
            done[0] += abs(p.stretch_mm - done[1])
            done[1] = p.stretch_mm
            bar.update(task, completed=min(done[0] / travel, 1.0))

        if control == "arclength":
            arc_options = ArcLengthOptions(
                steps=steps,
                twist=twist,
                contact=contact,
                contact_distance_mm=contact_distance,
                check_contact=check_contact,
            )
            arc = arclength(model, displacement, arc_options, on_point=on_point)
            result = arc.path
            turns = limit_points(result) if len(result.increments) > 2 else []
            n_max = sum(1 for lp in turns if lp.kind == "force maximum")
            jumps_text = f", {n_max} force limit points, {len(arc.jumps)} jumps" + "".join(
                f" ({j.reason} at {j.monitor_before_mm:.2f} mm: {j.load_before:.4g} -> {j.load_after:.4g} N)"
                for j in arc.jumps
            )
            extra = {
                "landed": arc.landed,
                "jumps": [asdict(j) for j in arc.jumps],
                "limit_points": [asdict(lp) for lp in turns],
            }
        else:
            result = simulate_path(model, displacement, opts, back=back, on_point=on_point)
            extra = {}
    if result.increments:
        write_path_csv(result, output)
        if summary_path is not None:
            write_summary(result, summary_path, extra)
        if mesh_path is not None:
            write_deformed_mesh(result, mesh_path)
    if not result.complete:
        head = f"outcome {result.outcome.value}: {result.message}"
        kept = (
            f"; wrote the {len(result.increments)} converged rows (the free state first) to {output}"
            if result.increments
            else ""
        )
        raise ConvergenceError(head + kept)
    snaps = snap_throughs(result)
    last = result.increments[-1]
    torque = f", torque {last.torque_Nmm:.4g} N mm" if twist == "locked" else ""
    typer.echo(
        f"wrote {output}: {len(result.increments) - 1} increments, outcome {result.outcome.value}; final force "
        f"{last.force_N:.4g} N, twist {last.twist_rad:.4g} rad"
        f"{torque}, {len(snaps)} snap-throughs{jumps_text}, "
        f"{result.timing.total_s:.2f} s ({result.ms_per_iteration:.3f} ms per Newton iteration)",
        err=True,
    )
    if spring is not None and not spring.is_uniform:
        from origami_spring.solver.segments_model import segments_comparison

        typer.echo(segments_comparison(spring, model, result), err=True)
