"""``origami-spring reproduce --out DIR``: the paper reproduced in one command, with a progress display."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from origami_spring.cli.app import app
from origami_spring.report import STEPS, reproduce


@app.command("reproduce")
def reproduce_cmd(
    out: Path = typer.Option(Path("demo-output"), "--out", help="Output folder (created if missing)."),
    cycles: int = typer.Option(5, "--crawl-cycles", help="Crawler cycles shown in Fig. 5b (>= 1)."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress display; print only the path of index.html."),
    solver: bool = typer.Option(
        True, "--solver/--no-solver", help="Include the structural solver's results if it is installed (~30 s)."
    ),
) -> None:
    """Every table and figure of the paper that the models produce, paper vs computed, into DIR/index.html."""
    from origami_spring.errors import invalid

    if cycles < 1:
        raise invalid("--crawl-cycles", cycles, "an integer >= 1")
    console = Console(stderr=True)
    if quiet:
        result = reproduce(out, crawl_cycles=cycles, solver=solver)
    else:
        with Progress(
            TextColumn("[bold]reproduce[/bold]"),
            BarColumn(),
            TextColumn("{task.completed}/{task.total}"),
            TextColumn("{task.description}"),
            TimeElapsedColumn(),
            console=console,
            transient=False,
        ) as bar:
            task = bar.add_task("start", total=len(STEPS))
            seen: list[str] = []

            def progress(name: str) -> None:
                if name not in STEPS:  # detail inside a long step
                    bar.update(task, description=f"{seen[-1] if seen else ''}: {name}")
                    return
                if seen:
                    bar.advance(task)
                seen.append(name)
                bar.update(task, description=name)

            result = reproduce(out, progress=progress, crawl_cycles=cycles, solver=solver)
            bar.update(task, completed=len(STEPS), description="done")
        for name, status in result.optional.items():
            console.print(f"{name}: {status}")
        console.print(
            f"{len(result.tables)} tables, {len(result.figures)} figures in {result.seconds:.1f} s -> {result.out}"
        )
    typer.echo(str(result.index_html.resolve()))
