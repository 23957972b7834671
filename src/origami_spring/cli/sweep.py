"""Sweep and inverse-design commands: ``sweep SPEC.toml -o OUT`` and ``design --twist DEG --at-length MM``.

Dask, pandas, pyarrow and matplotlib load inside the commands only.
"""

from __future__ import annotations

import json
import math
import os
from importlib.resources import files
from pathlib import Path

import typer

from origami_spring.cli.app import app, progress_display
from origami_spring.errors import invalid
from origami_spring.io import atomic_write_text, json_text

#: Largest --workers of the embedded LocalCluster.
MAX_WORKERS = 256


@app.command()
def sweep(
    spec_path: Path | None = typer.Argument(None, metavar="SPEC", help="Sweep spec (TOML); see docs/sweep.md."),
    output: Path | None = typer.Option(None, "-o", "--output", help="Output folder of Parquet parts (resumable)."),
    scheduler: str | None = typer.Option(None, "--scheduler", help="Address of a Dask scheduler, tcp://HOST:PORT."),
    workers: int | None = typer.Option(
        None, "--workers", help="Worker processes of the embedded LocalCluster (default: CPU count); 0 runs serially."
    ),
    plot: bool = typer.Option(True, "--plot/--no-plot", help="Write the trade-off plot OUT/_tradeoff.png."),
    write_example: Path | None = typer.Option(None, "--write-example", help="Write a commented example spec here."),
) -> None:
    """Evaluate a design sweep (model or solver) into a folder of Parquet parts, with a summary and plot."""
    if write_example is not None:
        if write_example.exists():
            raise invalid("--write-example", str(write_example), "a new file (an existing file is not overwritten)")
        example = files("origami_spring").joinpath("data/sweep_example.toml").read_text(encoding="utf-8")
        atomic_write_text(write_example, example)
        typer.echo(f"wrote {write_example}", err=True)
        return
    if spec_path is None or output is None:
        raise invalid("SPEC/-o", None, "a spec file and -o OUTPUT (or --write-example FILE)")
    if workers is not None and not 0 <= workers <= MAX_WORKERS:
        raise invalid("--workers", workers, f"an integer in [0, {MAX_WORKERS}]")
    if scheduler is not None and workers is not None:
        raise invalid("--workers", workers, "nothing with --scheduler (the cluster has its own workers)")
    if scheduler is not None and not scheduler.startswith(("tcp://", "tls://", "inproc://", "ws://", "wss://")):
        raise invalid("--scheduler", scheduler, "an address like tcp://HOST:PORT")
    if output.resolve() == spec_path.resolve():
        raise invalid("-o", str(output), "a path other than the spec (an output never replaces an input)")
    from origami_spring.sweep.run import run_sweep
    from origami_spring.sweep.spec import load_spec

    spec = load_spec(spec_path)
    if not output.parent.is_dir():  # Path("x").parent is Path(".")
        raise invalid("-o", str(output), "a path inside an existing folder")
    client, cluster = None, None
    try:
        if scheduler is not None:
            from dask.distributed import Client

            try:
                client = Client(scheduler, timeout="10s")
            except OSError as exc:
                raise invalid("--scheduler", scheduler, f"a reachable Dask scheduler ({exc})") from None
        elif workers != 0:
            from dask.distributed import Client

            from origami_spring.sweep.cluster import local_cluster

            cluster = local_cluster(workers or os.cpu_count() or 1)
            client = Client(cluster)
        df = _run_with_progress(run_sweep, spec, output, client)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    summary = json.loads((output / "_summary.json").read_text(encoding="utf-8"))
    if plot:
        from origami_spring.sweep.plots import plot_tradeoff

        png = plot_tradeoff(spec, df, output / "_tradeoff.png")
        if png is not None:
            typer.echo(f"wrote {png}", err=True)
    outcomes = ", ".join(f"{k} {v}" for k, v in summary["outcomes"].items())
    typer.echo(f"{summary['rows']} rows ({summary['designs']} designs): {outcomes} -> {output}")
    if "pareto" in summary:
        typer.echo(
            f"Pareto set ({', '.join(f'{k} {v}' for k, v in summary['pareto']['objectives'].items())}): "
            f"{summary['pareto']['size']} rows; see {output / '_summary.json'}"
        )


def _run_with_progress(run_sweep, spec, output, client):  # type: ignore[no-untyped-def]
    from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeRemainingColumn

    columns = (
        TextColumn("sweep"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("rows {task.fields[rate]}"),
        TextColumn("ETA"),
        TimeRemainingColumn(),
    )
    import time

    with progress_display(*columns) as bar:
        task = bar.add_task("sweep", total=None, rate="")
        t0, first = time.perf_counter(), [-1]

        def progress(done: int, total: int) -> None:
            if first[0] < 0:
                first[0] = done
            dt = time.perf_counter() - t0
            rate = (done - first[0]) / dt if dt > 0 else 0.0
            bar.update(task, completed=done, total=total, rate=f"{rate:,.0f}/s")

        return run_sweep(spec, output, client=client, progress=progress)


def _parse_sides(text: str) -> tuple[int, ...]:
    try:
        vals = tuple(int(s) for s in text.split(",") if s.strip())
    except ValueError:
        raise invalid("--sides", text, "comma-separated even side counts, e.g. 4,6,8") from None
    return vals


def _parse_rigidized(text: str) -> tuple[bool, ...]:
    table = {"both": (False, True), "no": (False,), "yes": (True,), "ios": (False,), "rios": (True,)}
    if text.lower() not in table:
        raise invalid("--rigidized", text, "both, no (IOS only) or yes (RIOS only)")
    return table[text.lower()]


@app.command()
def design(
    twist: float = typer.Option(..., "--twist", help="Total twist at the target length, degrees (> 0)."),
    at_length: float = typer.Option(..., "--at-length", help="Spring length z at that state (Eq. 5), mm."),
    max_force: float | None = typer.Option(None, "--max-force", help="Largest |force| at the target, N."),
    max_diameter: float | None = typer.Option(None, "--max-diameter", help="Largest outer diameter 2r, mm."),
    min_stroke: float | None = typer.Option(None, "--min-stroke", help="Smallest stroke from the free state, mm."),
    sides: str = typer.Option("4,6,8,10,12", "--sides", help="Polygon side counts searched, e.g. 4,6,8."),
    rigidized: str = typer.Option("both", "--rigidized", help="both, no (IOS) or yes (RIOS)."),
    cells_max: int = typer.Option(40, "--cells-max", help="Most unit cells searched."),
    r0_min: float = typer.Option(2.0, "--r0-min", help="Smallest circumradius r0, mm."),
    r0_max: float = typer.Option(100.0, "--r0-max", help="Largest circumradius r0, mm."),
    segments_max: int = typer.Option(
        1, "--segments-max", help="Most segments of a programmable spring searched (1 ... 4; series model, tension)."
    ),
    description: str = typer.Option("paper", "--description", help="Twist/length description: paper or geometric."),
    top: int = typer.Option(5, "--top", help="Designs listed as candidates."),
    verify: bool = typer.Option(False, "--verify", help="Re-run the best designs through the solver."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
) -> None:
    """Inverse design: springs giving a twist at a length, within force/diameter/stroke limits."""
    from origami_spring.sweep.inverse import DesignRequest, inverse_design
    from origami_spring.sweep.inverse import verify as run_verify

    if not (math.isfinite(twist) and twist > 0):  # checked here: the library sees radians
        raise invalid("--twist", twist, "a positive finite number of degrees")
    req = DesignRequest(
        twist_rad=math.radians(twist),
        length_mm=at_length,
        max_force_N=max_force,
        max_diameter_mm=max_diameter,
        min_stroke_mm=min_stroke,
        sides=_parse_sides(sides),
        rigidized=_parse_rigidized(rigidized),
        cells_max=cells_max,
        r0_min_mm=r0_min,
        r0_max_mm=r0_max,
        description=description,
        segments_max=segments_max,
        top=top,
    )
    res = inverse_design(req)
    out = res.to_json()
    if verify and res.best is not None:
        out["verify"] = run_verify([res.best, *[p for p in res.pareto if p is not res.best]])
    if as_json:
        typer.echo(json_text(out))
        return
    if not res.feasible:
        typer.echo(f"infeasible: {res.reason}")
        return
    typer.echo(
        f"{len(res.pareto)} Pareto designs over {', '.join(f'{k} ({v})' for k, v in res.objectives.items())}; "
        f"{res.evaluations} model evaluations in {res.wall_time_s:.2f} s"
    )
    for rec in res.candidates:
        force = "unknown" if rec["force_N"] is None else f"{rec['force_N']:.4g} N"
        typer.echo(
            f"  {rec['type']:<7} r0 {rec['r0_mm']:7.3f} mm  cells {rec['cells']:3d}  z~ {rec['z']:.4f}  "
            f"twist {rec['twist_deg']:.4g} deg  length {rec['length_mm']:.4g} mm  force {force}  "
            f"diameter {rec['diameter_mm']:.4g} mm  ({rec['description']})"
        )
    for v in out.get("verify", []):
        typer.echo(
            f"  verify {v['type']} r0 {v['r0_mm']:.3f} cells {v['cells']}: {v['outcome']} "
            f"force model {v.get('model_force_N')} solver {v.get('solver_force_N')}"
        )
