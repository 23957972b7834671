"""The studio's FastAPI application and the uvicorn server that runs it on 127.0.0.1.

Endpoints (schema at ``/openapi.json``): ``/`` the page, ``/static/*`` its files and three.js;
``/api/info`` limits and formats; ``/api/state`` readouts (JSON); ``/api/curves`` model curves
(JSON arrays); ``/api/mesh`` and ``/api/frame`` geometry (binary, :mod:`.packing`);
``/api/downloads/{format}`` files; ``/api/runs`` (POST) starts a simulation,
``/api/runs/{id}/events`` streams it (server-sent events, resumable with ``Last-Event-ID``),
``/api/runs/{id}/frames/{i}`` one simulated frame (binary), ``DELETE /api/runs/{id}`` cancels.

Bad input answers 422 with ``{"detail": "<the one-line message of InvalidParameterError>"}``
(the text the CLI prints after ``origami-spring: error:``); another client's or an unknown run
404; a full pool 429.
"""

from __future__ import annotations

import asyncio
import json
import socket
import sys
import webbrowser
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from importlib.resources import files
from pathlib import Path
from typing import Annotated, Any

from fastapi import Depends, FastAPI, Header, Query, Request
from fastapi import Path as PathParam
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, Response, StreamingResponse
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel, Field

from origami_spring import __version__
from origami_spring.errors import InvalidParameterError
from origami_spring.mechanics.params import TABLE_S2
from origami_spring.studio import params as limits
from origami_spring.studio.downloads import DOWNLOADS, download
from origami_spring.studio.geometry import frame_bytes, mesh_bytes
from origami_spring.studio.packing import pack
from origami_spring.studio.params import DesignQuery
from origami_spring.studio.readouts import curves, state
from origami_spring.studio.runs import (
    MAX_ACTIVE_RUNS,
    TERMINAL_EVENTS,
    TWIST_MODES,
    RunManager,
    RunNotFoundError,
    RunSpec,
    ServerBusyError,
    check_client,
    read_frame,
)

__all__ = ["RunRequest", "create_app", "serve"]

STATIC = Path(str(files("origami_spring.studio") / "static"))
BINARY = "application/octet-stream"
#: Seconds between two looks at a run's events while streaming.
_STREAM_POLL_S = 0.05


class RunRequest(BaseModel):
    """Body of ``POST /api/runs``: the design (as on the page) and the stretch to simulate."""

    type: str = "IOS-8"
    r0: float | None = None
    side: float | None = None
    cells: int = 1
    youngs_modulus: float = 1738.3
    poisson: float = 0.3
    thickness: float = 0.1
    z_target: float = Field(0.5, description="final paper extension ratio z~ (Eq. 5)")
    steps: int = Field(20, description=f"nominal increments, 1 ... {limits.MAX_RUN_STEPS}")
    twist: str = Field("free", description="rotation of the top end: " + " or ".join(TWIST_MODES))
    z0: float | None = Field(None, description="free state z~0 (default Table S2's)")

    def spec(self) -> RunSpec:
        q = DesignQuery(
            type=self.type,
            r0=self.r0,
            side=self.side,
            cells=self.cells,
            youngs_modulus=self.youngs_modulus,
            poisson=self.poisson,
            thickness=self.thickness,
        )
        return RunSpec(design=q.design(), z_target=self.z_target, steps=self.steps, twist=self.twist, z0=self.z0)


def design_query(
    type: Annotated[str, Query(description="IOS-2k or RIOS-2k")] = "IOS-8",
    r0: Annotated[float | None, Query(description="facet circumradius, mm")] = None,
    side: Annotated[float | None, Query(description="facet side a, mm (instead of r0)")] = None,
    cells: Annotated[int, Query(description="unit cells n")] = 8,
    youngs_modulus: Annotated[float, Query(description="E, MPa")] = 1738.3,
    poisson: Annotated[float, Query(description="Poisson's ratio")] = 0.3,
    thickness: Annotated[float, Query(description="sheet thickness t, mm")] = 0.1,
    description: Annotated[str, Query(description="paper or geometric (ERRATA 5-6)")] = "paper",
    z: Annotated[float, Query(description="extension ratio z~")] = 0.3,
) -> DesignQuery:
    return DesignQuery(type, r0, side, cells, youngs_modulus, poisson, thickness, description, z)


Q = Annotated[DesignQuery, Depends(design_query)]
Client = Annotated[str, Query(description="the page's random client id (8-64 letters, digits, - _)")]
RunId = Annotated[str, PathParam(max_length=64)]


def _one_line(exc: RequestValidationError) -> str:
    """The first validation error as ``invalid NAME: got VALUE; allowed: ...``."""
    errors = exc.errors()
    if not errors:
        return "invalid request"
    e = errors[0]
    loc = [str(p) for p in e.get("loc", ()) if p not in ("query", "body", "path")]
    name = ".".join(loc) or "request"
    return " ".join(f"invalid {name}: got {e.get('input')!r}; allowed: {e.get('msg', 'a valid value')}".split())


def _sse(index: int, kind: str, data: dict[str, Any]) -> bytes:
    body = json.dumps(data, allow_nan=False, separators=(",", ":"))
    return f"id: {index}\nevent: {kind}\ndata: {body}\n\n".encode()


def create_app(manager: RunManager | None = None) -> FastAPI:
    """The studio application; ``manager`` runs the simulations (a new one by default), closed on shutdown."""
    runs = RunManager() if manager is None else manager

    @asynccontextmanager
    async def lifespan(_: FastAPI) -> AsyncIterator[None]:
        runs.warm_up()
        try:
            yield
        finally:
            runs.close()

    app = FastAPI(title="origami-spring studio", version=__version__, lifespan=lifespan)
    app.state.runs = runs

    @app.exception_handler(RunNotFoundError)
    async def _not_found(_: Request, exc: RunNotFoundError) -> JSONResponse:
        return JSONResponse({"detail": str(exc)}, status_code=404)

    @app.exception_handler(ServerBusyError)
    async def _busy(_: Request, exc: ServerBusyError) -> JSONResponse:
        return JSONResponse({"detail": str(exc)}, status_code=429)

    @app.exception_handler(InvalidParameterError)
    async def _invalid(_: Request, exc: InvalidParameterError) -> JSONResponse:
        return JSONResponse({"detail": str(exc)}, status_code=422)

    @app.exception_handler(RequestValidationError)
    async def _validation(_: Request, exc: RequestValidationError) -> JSONResponse:
        return JSONResponse({"detail": _one_line(exc)}, status_code=422)

    app.mount("/static", StaticFiles(directory=STATIC), name="static")

    @app.get("/", include_in_schema=False)
    def page() -> FileResponse:
        return FileResponse(STATIC / "index.html", media_type="text/html")

    @app.get("/api/info")
    def info() -> JSONResponse:
        """Limits, formats and the types with a force model (Table S2)."""
        return JSONResponse(
            {
                "version": __version__,
                "downloads": list(DOWNLOADS),
                "table_s2_types": list(TABLE_S2),
                "max_sides": limits.MAX_SIDES,
                "max_layers": limits.MAX_LAYERS,
                "max_size_mm": limits.MAX_SIZE_MM,
                "max_z": limits.MAX_Z,
                "max_run_layers": limits.MAX_RUN_LAYERS,
                "max_run_steps": limits.MAX_RUN_STEPS,
                "max_active_runs": MAX_ACTIVE_RUNS,
                "twist_modes": list(TWIST_MODES),
            }
        )

    _routes(app, runs)
    return app


def _routes(app: FastAPI, runs: RunManager) -> None:
    """The design and run endpoints."""

    @app.get("/api/state")
    def get_state(q: Q) -> JSONResponse:
        """Readouts at z~: radius (mm), twist per cell and total (rad, both descriptions), length (mm),
        force (N), stiffness (N/mm) and stored energy (mJ) in the chosen description."""
        design = q.design()
        return JSONResponse(state(design, q.checked_z(), q.checked_description()))

    @app.get("/api/curves")
    def get_curves(q: Q) -> JSONResponse:
        """Model curves vs z~ (twist rad, radius mm, length mm, force N) for the design."""
        return JSONResponse(curves(q.design()))

    @app.get("/api/mesh", response_class=Response, responses={200: {"content": {BINARY: {}}}})
    def get_mesh(q: Q) -> Response:
        """Topology, flat pattern and folded vertices at z~ (binary, see ``studio.packing``)."""
        design = q.design()
        return Response(mesh_bytes(design, q.checked_z()), media_type=BINARY)

    @app.get("/api/frame", response_class=Response, responses={200: {"content": {BINARY: {}}}})
    def get_frame(q: Q) -> Response:
        """Folded vertices at z~ only, (V, 3) float32 mm (binary)."""
        design = q.design()
        return Response(frame_bytes(design, q.checked_z()), media_type=BINARY)

    @app.get("/api/downloads/{fmt}", response_class=Response)
    def get_download(fmt: Annotated[str, PathParam(description=", ".join(DOWNLOADS))], q: Q) -> Response:
        """The current design as a file, written by the CLI's writers."""
        design = q.design()
        content, media, name = download(design, q.checked_z(), fmt)
        return Response(content, media_type=media, headers={"Content-Disposition": f'attachment; filename="{name}"'})

    @app.post("/api/runs")
    def post_run(body: RunRequest, client: Client) -> JSONResponse:
        """Start simulating (cancels this client's active run). 429 when the server is busy."""
        check_client(client)
        spec = body.spec()
        run = runs.start(client, spec)
        return JSONResponse({"run_id": run.run_id, "z0": spec.free_z()}, status_code=201)

    @app.get("/api/runs/{run_id}/events")
    async def run_events(
        run_id: RunId,
        client: Client,
        request: Request,
        last_event_id: Annotated[str | None, Header()] = None,
    ) -> StreamingResponse:
        """Server-sent events of the run: started, progress, point, then done | error | cancelled."""
        run = runs.get(check_client(client), run_id)
        start = 0
        if last_event_id is not None and last_event_id.isdigit():
            start = int(last_event_id) + 1

        async def stream() -> AsyncIterator[bytes]:
            index = start
            while True:
                batch = run.since(index)
                for kind, data in batch:
                    yield _sse(index, kind, data)
                    index += 1
                    if kind in TERMINAL_EVENTS:
                        return
                if await request.is_disconnected():
                    return
                await asyncio.sleep(_STREAM_POLL_S)

        return StreamingResponse(stream(), media_type="text/event-stream", headers={"Cache-Control": "no-store"})

    @app.get("/api/runs/{run_id}/frames/{index}", response_class=Response)
    def run_frame(run_id: RunId, index: Annotated[int, PathParam(ge=0, le=100_000)], client: Client) -> Response:
        """Simulated frame ``index``: node coordinates ``x`` (N, 3) float32 mm, per-facet energy density
        ``energy`` (F,) float32 mJ/mm^2 and ``facet_nodes`` (F, 2k) int32 (binary)."""
        run = runs.get(check_client(client), run_id)
        return Response(pack({"index": index}, read_frame(run.folder, index)), media_type=BINARY)

    @app.delete("/api/runs/{run_id}")
    def cancel_run(run_id: RunId, client: Client) -> JSONResponse:
        """Cancel the run: its process is terminated at once."""
        run = runs.cancel(check_client(client), run_id)
        return JSONResponse({"run_id": run.run_id, "state": run.events[-1][0]})


def free_socket(host: str, port: int) -> socket.socket:
    """A listening TCP socket on ``host:port`` (port 0: a free port chosen by the system)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    # proto IPPROTO_TCP (not 0) so that asyncio sets TCP_NODELAY on accepted connections; without it
    # Nagle's algorithm and delayed ACKs add ~40 ms to every response
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind((host, port))
    sock.listen(64)
    return sock


def serve(host: str = "127.0.0.1", port: int = 0, *, open_browser: bool = False) -> None:
    """Run the studio until interrupted; prints its URL (a free port when ``port`` is 0)."""
    import uvicorn

    sock = free_socket(host, port)
    actual = sock.getsockname()[1]
    shown = f"[{host}]" if ":" in host else host
    url = f"http://{shown}:{actual}/"
    print(f"origami-spring studio: {url} (Ctrl+C to stop)", file=sys.stderr, flush=True)
    config = uvicorn.Config(create_app(), log_level="warning", access_log=False)
    server = uvicorn.Server(config)
    if open_browser:
        webbrowser.open(url)
    try:
        server.run(sockets=[sock])
    finally:
        sock.close()
