"""``origami-spring reproduce --out DIR`` (the paper reproduced, with a progress display) and ``demo``."""

from __future__ import annotations

from pathlib import Path

import typer

from origami_spring.cli.app import app, progress_display


@app.command("reproduce")
def reproduce_cmd(
    out: Path = typer.Option(
        Path("demo-output"),
        "--out",
        help="Output folder: new, empty, or one written by origami-spring before (else --force).",
    ),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty folder origami-spring did not write."),
    cycles: int = typer.Option(5, "--crawl-cycles", help="Crawler cycles shown in Fig. 5b (1 ... 100000)."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress display; print only the path of index.html."),
    solver: bool = typer.Option(
        True, "--solver/--no-solver", help="Include the structural solver's results (six runs, the longest part)."
    ),
    jobs: int = typer.Option(
        0,
        "--jobs",
        help="Worker processes for the solver runs (1 ... 16; 1 runs them in this process; 0, the default, "
        "the available cores, at most one per solver run). The results are the same to the last bit.",
    ),
) -> None:
    """Every table and figure of the paper that the models produce, paper vs computed, into DIR/index.html."""
    from rich.console import Console
    from rich.progress import BarColumn, TextColumn, TimeElapsedColumn

    from origami_spring.report import STEPS, reproduce

    console = Console(stderr=True)
    n_jobs = None if jobs == 0 else jobs  # the library validates (one message for 17, -1, ...)
    if quiet:
        result = reproduce(out, crawl_cycles=cycles, solver=solver, force=force, jobs=n_jobs)
    else:
        columns = (TextColumn("[bold]reproduce[/bold]"), BarColumn(), TextColumn("{task.completed}/{task.total}"))
        bar = progress_display(*columns, TextColumn("{task.description}"), TimeElapsedColumn(), transient=False)
        task = bar.add_task("start", total=len(STEPS))
        seen: list[str] = []

        def progress(name: str) -> None:
            if not bar.live.is_started:  # the display starts with the first step: bad options print one line
                bar.start()
            if name not in STEPS:  # detail inside a long step
                bar.update(task, description=f"{seen[-1] if seen else ''}: {name}")
                return
            if seen:
                bar.advance(task)
            seen.append(name)
            bar.update(task, description=name)

        try:
            result = reproduce(out, progress=progress, crawl_cycles=cycles, solver=solver, force=force, jobs=n_jobs)
            bar.update(task, completed=len(STEPS), description="done")
        finally:
            if bar.live.is_started:  # stopping a display that never started would print an empty line
                bar.stop()
        for name, status in result.optional.items():
            console.print(f"{name}: {status}")
        console.print(
            f"{len(result.tables)} tables, {len(result.figures)} figures in {result.seconds:.1f} s -> {result.out}"
        )
    typer.echo(str(result.index_html.resolve()))


@app.command()
def demo(
    out: Path = typer.Option(
        Path("demo-output"), "--out", help="Output folder: new, empty, or one written by origami-spring before."
    ),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty folder origami-spring did not write."),
) -> None:
    """Shape curves of IOS-4/6/8 (CSV + plot) into a folder (`make demo` runs `reproduce`)."""
    import numpy as np

    from origami_spring.geometry.design import Design
    from origami_spring.io import atomic_write_text, csv_text, prepare_output_folder
    from origami_spring.mechanics.columns import curve_columns
    from origami_spring.viz.plots import plot_quantities

    out = prepare_output_folder(out, force=force)
    designs = [Design.from_type(n, r0_mm=10.0, cells=8) for n in ("IOS-4", "IOS-6", "IOS-8")]
    zs = np.linspace(0.0, 0.95, 96)
    for d in designs:
        atomic_write_text(out / f"{d.name}_curve.csv", csv_text(curve_columns(d, zs)))
    png = plot_quantities(designs, ["radius", "twist", "omega_b"], out / "shape_curves.png")
    typer.echo(f"demo output: {out.resolve()} (plot: {png.resolve()})")
