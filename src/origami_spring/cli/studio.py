"""``origami-spring studio``: the interactive design page on a local server."""

from __future__ import annotations

import typer

from origami_spring.cli.app import app
from origami_spring.errors import invalid


@app.command()
def studio(
    host: str = typer.Option("127.0.0.1", "--host", help="Address to listen on (default only this machine)."),
    port: int = typer.Option(0, "--port", help="TCP port, 0 ... 65535 (0: a free port)."),
    open_browser: bool = typer.Option(False, "--open", help="Open the page in a browser, if there is one."),
) -> None:
    """Serve the studio page (design, 3D view, crease pattern, curves, downloads, simulate); prints its URL."""
    if not 0 <= port <= 65535:
        raise invalid("--port", port, "an integer in [0, 65535] (0: a free port)")
    from origami_spring.studio.server import serve  # fastapi and uvicorn load only here

    try:  # an address that cannot be bound is an OSError: one line and exit 2 (``cli.main``)
        serve(host, port, open_browser=open_browser)
    except KeyboardInterrupt:
        pass
