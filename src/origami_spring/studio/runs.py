"""Simulate runs of the studio: the one module that calls the bar-and-hinge solver.

Each run is a worker *process* (forked from a preloaded forkserver, so it starts in milliseconds and
can be terminated at once) with its own temporary folder, identified by a random run id and owned by
one client id. The pool is bounded: one active run per client (a new one cancels the client's
previous run) and :data:`MAX_ACTIVE_RUNS` on the whole server (more answer "busy"); the design is
bounded in facets and increments (:mod:`.params`).

The worker streams events through a queue: ``progress`` (fraction of the stretch done, after each
converged increment), ``point`` (one converged increment: z~, stretch mm, force N, twist rad,
energy mJ; its deformed coordinates and per-facet energy density are written to the run folder as
``frame_XXXX.npz``), then exactly one terminal event ``done`` (with ``complete`` and, for a path
that stopped at the minimum increment, the solver's message), ``error`` or ``cancelled``. The
current solver reports only the fraction while it runs, so the points follow the last ``progress``;
with a per-point callback :func:`_solve` emits each point as it converges (a few lines).
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing as mp
import queue as queue_mod
import secrets
import shutil
import tempfile
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from multiprocessing.context import BaseContext
from pathlib import Path
from typing import Any

import numpy as np

from origami_spring.errors import InvalidParameterError, invalid
from origami_spring.geometry.design import Design
from origami_spring.io import atomic_path
from origami_spring.studio.params import MAX_RUN_LAYERS, MAX_RUN_STEPS, MAX_Z

__all__ = [
    "MAX_ACTIVE_RUNS",
    "MAX_KEPT_RUNS",
    "TERMINAL_EVENTS",
    "TWIST_MODES",
    "Run",
    "RunManager",
    "RunNotFoundError",
    "RunSpec",
    "ServerBusyError",
    "check_client",
    "read_frame",
]

#: Runs solving at the same time on the whole server (the machine has 2 cores).
MAX_ACTIVE_RUNS = 2
#: Finished runs kept per client (older ones and their folders are deleted).
MAX_KEPT_RUNS = 2
#: Events after which a run's stream ends.
TERMINAL_EVENTS: tuple[str, ...] = ("done", "error", "cancelled")
#: Rotation of the top end (the solver's ``SolverOptions.twist``).
TWIST_MODES: tuple[str, ...] = ("free", "locked")
#: Seconds between checks of a worker that sent nothing.
_POLL_S = 0.2
#: Seconds a terminated worker is given before it is killed.
_TERMINATE_S = 2.0
_CLIENT_CHARS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_")


class RunNotFoundError(InvalidParameterError):
    """No run with that id belongs to the client (the server answers 404)."""


class ServerBusyError(InvalidParameterError):
    """Every run slot of the server is taken (the server answers 429)."""


def check_client(client: str) -> str:
    """A client id: 8 to 64 characters of letters, digits, ``-`` and ``_``."""
    if not (8 <= len(client) <= 64 and set(client) <= _CLIENT_CHARS):
        raise invalid("client", client, "8 to 64 letters, digits, - or _")
    return client


@dataclass(frozen=True)
class RunSpec:
    """What to simulate: stretch ``design`` from its free state z~0 to ``z_target`` (paper z~, Eq. 5).

    Attributes
    ----------
    design : Design, at most ``MAX_RUN_LAYERS`` facets.
    z_target : float, final paper extension ratio z~, in (z~0, MAX_Z] or [0, z~0) (compression).
    steps : int, nominal increments, 1 ... MAX_RUN_STEPS.
    twist : "free" or "locked".
    z0 : float or None, free state z~0 (None: Table S2's).
    """

    design: Design
    z_target: float
    steps: int = 20
    twist: str = "free"
    z0: float | None = None

    def __post_init__(self) -> None:
        d = self.design
        if d.layers > MAX_RUN_LAYERS:
            raise invalid(
                "cells", d.cells, f"at most {MAX_RUN_LAYERS // (2 * d.k)} to simulate ({MAX_RUN_LAYERS} facets)"
            )
        if isinstance(self.steps, bool) or not 1 <= self.steps <= MAX_RUN_STEPS:
            raise invalid("steps", self.steps, f"an integer in [1, {MAX_RUN_STEPS}]")
        if self.twist not in TWIST_MODES:
            raise invalid("twist", self.twist, "one of " + ", ".join(TWIST_MODES))
        if not (math.isfinite(self.z_target) and 0.0 <= self.z_target <= MAX_Z):
            raise invalid("z_target", self.z_target, f"a number in [0, {MAX_Z}]")
        z0 = self.free_z()
        if abs(self.z_target - z0) < 1e-3:
            raise invalid("z_target", self.z_target, f"an extension ratio away from the free state z~0 = {z0:g}")

    def free_z(self) -> float:
        """The free state z~0 the solver starts from (Table S2's unless given)."""
        from origami_spring.solver.model import free_state_z

        return free_state_z(self.design, self.z0)[0]


def _frame_path(folder: Path, index: int) -> Path:
    return folder / f"frame_{index:04d}.npz"


def _solve(spec: RunSpec, folder: Path, emit: Callable[[str, dict[str, Any]], None]) -> None:
    """Run the solver for ``spec``; ``emit(kind, data)`` sends each event as it happens. Runs in the worker.

    Every converged point is streamed the moment the solver reports it (``on_point``): its frame
    (node coordinates and facet energy density) is written to the run folder and a ``point`` event
    sent, so the page overlays the curve while the run goes on.
    """
    from origami_spring.solver import SolverOptions, build_model, simulate
    from origami_spring.solver.result import PathPoint
    from origami_spring.solver.results import facet_fields

    design = spec.design
    model = build_model(design, z0=spec.z0)
    stretch = design.stretch_mm(spec.z_target, model.z0, "paper")
    options = SolverOptions(steps=spec.steps, twist=spec.twist)
    emit("started", {"z0": model.z0, "stretch_mm": stretch, "nodes": model.n_nodes, "steps": spec.steps})
    facet_nodes = model.facet_nodes.astype(np.int32)

    def point(p: PathPoint) -> None:
        _, density = facet_fields(model, p.x)
        with atomic_path(_frame_path(folder, p.index)) as tmp, tmp.open("wb") as fh:
            np.savez(fh, x=p.x.astype(np.float32), energy=density.astype(np.float32), facet_nodes=facet_nodes)
        emit("progress", {"fraction": min(1.0, max(0.0, p.stretch_mm / stretch)) if stretch else 1.0})
        emit(
            "point",
            {
                "index": p.index,
                "z": float(design.z_from_stretch(p.stretch_mm, model.z0, "paper")),
                "stretch_mm": p.stretch_mm,
                "force_N": p.force_N,
                "twist_rad": p.twist_rad,
                "energy_mJ": p.energy_mJ,
                "max_energy_density_mJ_per_mm2": float(density.max()),
            },
        )

    result = simulate(model, stretch, options, on_point=point)
    message = None if result.complete else (result.message or result.outcome.value)
    emit(
        "done",
        {
            "complete": result.complete,
            "outcome": result.outcome.value,
            "points": len(result.increments),
            "message": message,
        },
    )


def _worker(spec: RunSpec, folder: str, out: Any) -> None:  # pragma: no cover - runs in the child process
    def emit(kind: str, data: dict[str, Any]) -> None:
        out.put((kind, data))

    try:
        _solve(spec, Path(folder), emit)
    except InvalidParameterError as exc:
        emit("error", {"message": str(exc)})
    except Exception as exc:
        emit("error", {"message": f"{type(exc).__name__}: {exc}"})


def read_frame(folder: Path, index: int) -> dict[str, np.ndarray]:
    """The stored frame ``index`` of a run: ``x`` (N, 3) float32 mm, ``energy`` (F,) float32 mJ/mm^2,
    ``facet_nodes`` (F, 2k) int32. Raises :class:`InvalidParameterError` if there is none."""
    path = _frame_path(folder, index) if index >= 0 else None
    if path is None or not path.is_file():
        raise RunNotFoundError("frame", index, "the index of a streamed point")
    with np.load(path) as data:
        return {name: data[name] for name in ("x", "energy", "facet_nodes")}


@dataclass
class Run:
    """One run: its id, owner, folder, process and the events received so far (in order)."""

    run_id: str
    client: str
    spec: RunSpec
    folder: Path
    process: Any = None
    events: list[tuple[str, dict[str, Any]]] = field(default_factory=list)
    lock: threading.Lock = field(default_factory=threading.Lock)

    def add(self, kind: str, data: dict[str, Any]) -> bool:
        """Append an event unless the run already ended; returns whether it was added."""
        with self.lock:
            if self.finished:
                return False
            self.events.append((kind, data))
            return True

    def since(self, index: int) -> list[tuple[str, dict[str, Any]]]:
        """Events from position ``index`` on."""
        with self.lock:
            return self.events[index:]

    @property
    def finished(self) -> bool:
        return bool(self.events) and self.events[-1][0] in TERMINAL_EVENTS


class RunManager:
    """Starts, tracks, cancels and cleans up runs; one per server.

    Parameters
    ----------
    max_active : int, runs solving at once (default :data:`MAX_ACTIVE_RUNS`).
    """

    def __init__(self, max_active: int = MAX_ACTIVE_RUNS) -> None:
        self.max_active = max_active
        self._ctx: Any = self._context()
        self._root = Path(tempfile.mkdtemp(prefix="origami-studio-runs-"))
        self._runs: dict[str, Run] = {}
        self._lock = threading.Lock()

    @staticmethod
    def _context() -> BaseContext:
        if "forkserver" in mp.get_all_start_methods():
            ctx = mp.get_context("forkserver")
            preload = ["__main__", __name__, "origami_spring.solver.trace", "origami_spring.solver.results"]
            ctx.set_forkserver_preload(preload)
            return ctx
        return mp.get_context("spawn")

    def warm_up(self) -> None:
        """Start the forkserver (and its preloaded solver) now rather than at the first run."""
        if self._ctx.get_start_method() == "forkserver":
            from multiprocessing import forkserver

            forkserver.ensure_running()

    # --- runs ----------------------------------------------------------------------------------
    def start(self, client: str, spec: RunSpec) -> Run:
        """Start a run for ``client``, cancelling its active one; ``busy`` error when the pool is full."""
        check_client(client)
        with self._lock:
            for old in [r for r in self._runs.values() if r.client == client and not r.finished]:
                self._stop(old)
            active = sum(1 for r in self._runs.values() if not r.finished)
            if active >= self.max_active:
                busy = f"at most {self.max_active} runs at once on this server: try again soon"
                raise ServerBusyError("run", "start", busy)
            self._prune(client)
            run_id = secrets.token_hex(16)
            folder = self._root / run_id
            folder.mkdir()
            run = Run(run_id=run_id, client=client, spec=spec, folder=folder)
            out = self._ctx.Queue()
            run.process = self._ctx.Process(target=_worker, args=(spec, str(folder), out), daemon=True)
            run.process.start()
            self._runs[run_id] = run
        threading.Thread(target=self._drain, args=(run, out), daemon=True).start()
        return run

    def get(self, client: str, run_id: str) -> Run:
        """The run ``run_id`` of ``client`` (another client's run is not found)."""
        run = self._runs.get(run_id)
        if run is None or run.client != client:
            raise RunNotFoundError("run", run_id, "the id of one of your runs")
        return run

    def cancel(self, client: str, run_id: str) -> Run:
        """Terminate the run's process now; its stream ends with ``cancelled``."""
        run = self.get(client, run_id)
        with self._lock:
            self._stop(run)
        return run

    def active(self) -> int:
        """Runs still solving."""
        with self._lock:
            return sum(1 for r in self._runs.values() if not r.finished)

    def close(self) -> None:
        """Terminate every run and delete every run folder."""
        with self._lock:
            for run in self._runs.values():
                self._stop(run)
            self._runs.clear()
        shutil.rmtree(self._root, ignore_errors=True)

    # --- internals -----------------------------------------------------------------------------
    def _stop(self, run: Run) -> None:
        if run.finished:
            return
        run.add("cancelled", {})
        proc = run.process
        if proc is not None and proc.is_alive():
            proc.terminate()
            proc.join(_TERMINATE_S)
            if proc.is_alive():  # pragma: no cover - SIGTERM is enough for the solver
                proc.kill()
                proc.join()

    def _prune(self, client: str) -> None:
        done = [r for r in self._runs.values() if r.client == client and r.finished]
        for run in done[: max(0, len(done) - MAX_KEPT_RUNS + 1)]:
            del self._runs[run.run_id]
            shutil.rmtree(run.folder, ignore_errors=True)

    def _drain(self, run: Run, out: Any) -> None:
        """Move the worker's events into ``run.events`` until a terminal event or the process ends."""
        while not run.finished:
            try:
                kind, data = out.get(timeout=_POLL_S)
            except queue_mod.Empty:
                if run.process is not None and not run.process.is_alive() and out.empty():
                    code = run.process.exitcode
                    run.add("error", {"message": f"the solver process ended unexpectedly (exit code {code})"})
                continue
            except (EOFError, OSError):
                break
            run.add(kind, data)
        with contextlib.suppress(Exception):
            out.close()
        if run.process is not None:
            run.process.join(_TERMINATE_S)
