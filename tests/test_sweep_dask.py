"""Sweeps on real Dask clusters: equal to serial, a killed worker costs a retry, interrupt + resume, refusals."""

from __future__ import annotations

import os
import shlex
import signal
import socket
import subprocess
import sys
import time
import tomllib
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from origami_spring.cli import main
from origami_spring.errors import InvalidParameterError
from origami_spring.sweep import parse_spec, run_sweep

pytest.importorskip("dask.distributed")
from dask.distributed import Client

from origami_spring.sweep.cluster import local_cluster
from test_readme_commands import BLOCKS, ELSEWHERE

#: Long (a server, a browser or a cluster per module): run first so the xdist workers finish together.
#: On one xdist worker, so that the module's cluster starts once (``--dist loadgroup``).
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("sweep_dask")]

MODEL = """
[sweep]
sampler = "lhs"
samples = 60
seed = 11
batch_rows = 100
[parameters]
type = ["IOS-4", "RIOS-4", "IOS-6", "RIOS-8", "IOS-12"]
r0_mm = { min = 4.0, max = 30.0 }
cells = { min = 1, max = 12 }
[states]
z = { start = 0.05, stop = 0.9, count = 10 }
"""
SIMULATE = """
[sweep]
evaluator = "simulate"
[parameters]
type = ["IOS-4", "RIOS-4"]
r0_mm = [8.0, 12.0]
cells = [1]
[states]
z = [0.3, 0.5]
[simulate]
steps = 4
"""


@pytest.fixture(scope="module")
def client() -> Iterator[Client]:
    cluster = local_cluster(2)
    c = Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def _spec(text: str) -> Any:
    return parse_spec(tomllib.loads(text))


def test_a_second_embedded_cluster_starts_beside_the_first_without_a_port_warning(client: Client) -> None:
    """Two sweeps at once: with the module's cluster running, another embedded cluster starts without
    Dask's warning that its HTTP port (8787 by default) is in use: no port of the cluster is fixed."""
    assert client.status == "running"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        cluster = local_cluster(1)
        cluster.close()
    assert [str(w.message) for w in caught if "already in use" in str(w.message)] == []


def test_cluster_sweep_equals_serial_model(client: Client, tmp_path: Path) -> None:
    spec = _spec(MODEL)
    serial = run_sweep(spec)
    on_cluster = run_sweep(spec, tmp_path / "out", client=client)
    assert len(serial) == 600
    assert serial.equals(on_cluster)


def test_killed_worker_costs_a_retry_every_row_once(client: Client, tmp_path: Path) -> None:
    spec = _spec(SIMULATE)
    pids = client.run(os.getpid)
    killed: list[int] = []

    def progress(done: int, total: int) -> None:
        if done > 0 and not killed:  # first design written: kill one worker process mid-sweep
            pid = next(iter(pids.values()))
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    df = run_sweep(spec, tmp_path / "out", client=client, progress=progress)
    assert killed
    assert len(df) == 8 and not df.duplicated(["design_id", "state_id"]).any()
    assert set(df["design_id"]) == set(range(4))
    assert set(df["outcome"]) <= {"converged", "not_converged"} and (df["outcome"] == "converged").any()
    client.wait_for_workers(2, timeout=60)
    serial = run_sweep(spec)
    assert serial.drop(columns="message").equals(df.drop(columns="message"))


def test_interrupted_sweep_resumes_to_the_uninterrupted_table(client: Client, tmp_path: Path) -> None:
    # 20 batches: with 3 in flight per worker (6 on 2 workers) an interrupt after the third finished
    # batch leaves at most 9 written, whatever the timing (run_sweep returns once the workers have
    # finished the batches they were executing, so the folder no longer changes).
    spec = _spec(MODEL.replace("samples = 60", "samples = 200"))
    out = tmp_path / "out"
    calls: list[int] = []

    def stop_after_two(done: int, total: int) -> None:
        calls.append(done)
        if len(calls) == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out, client=client, progress=stop_after_two)
    parts = sorted(p.name for p in out.glob("part-*.parquet"))
    assert 1 <= len(parts) <= 9
    stale = out / ".osp-0badc0de.tmp"  # what a writer killed before its rename leaves
    stale.write_bytes(b"half a part")
    resumed_from: list[int] = []
    df = run_sweep(spec, out, progress=lambda d, t: resumed_from.append(d))
    assert resumed_from[0] == 100 * len(parts)  # the written batches are not evaluated again
    assert df.equals(run_sweep(spec)) and not stale.exists()


def test_worker_writes_its_part_only_where_the_output_is_visible(tmp_path: Path) -> None:
    from origami_spring.sweep.run import evaluate_and_write, plan
    from origami_spring.sweep.samplers import sample
    from origami_spring.sweep.store import open_store

    spec = _spec(MODEL)
    designs = sample(spec)
    batches = plan(spec, designs)
    store = open_store(tmp_path / "out", spec, len(batches), len(designs) * len(spec.states))
    a, c = batches[1]
    assert evaluate_and_write(spec, designs.slice(a, c), str(store.path), spec.digest(), 1) == 100
    store.written(1)
    assert store.done == {1} and store.part_path(1).is_file()
    table = evaluate_and_write(spec, designs.slice(a, c), str(tmp_path / "elsewhere"), spec.digest(), 1)
    assert table.num_rows == 100 and not (tmp_path / "elsewhere").exists()
    with pytest.raises(OSError, match="batch 2"):
        store.written(2)


def test_foreign_or_corrupt_output_is_refused_not_overwritten(tmp_path: Path) -> None:
    spec = _spec(MODEL)
    foreign = tmp_path / "notes.parquet"
    foreign.write_text("mine", encoding="utf-8")
    with pytest.raises(InvalidParameterError, match="file"):
        run_sweep(spec, foreign)
    assert foreign.read_text(encoding="utf-8") == "mine"
    out = tmp_path / "out"
    run_sweep(spec, out)
    (out / "_manifest.json").write_text("{not json", encoding="utf-8")
    with pytest.raises(InvalidParameterError, match="manifest"):
        run_sweep(spec, out)
    assert (out / "_manifest.json").read_text(encoding="utf-8") == "{not json"
    other = tmp_path / "other"
    run_sweep(_spec(MODEL.replace("seed = 11", "seed = 12")), other)
    with pytest.raises(InvalidParameterError, match="another spec"):
        run_sweep(spec, other)
    (other / "part-000000.parquet").write_bytes(b"garbage")
    with pytest.raises(InvalidParameterError):
        run_sweep(_spec(MODEL.replace("seed = 11", "seed = 12")), other)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_sweep_against_dask_scheduler_and_worker_processes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    dask = str(Path(sys.executable).parent / "dask")
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    procs = []
    try:
        procs.append(
            subprocess.Popen(
                [dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        )
        for _ in range(2):  # two small worker processes, one thread each, no nanny (fast start)
            procs.append(
                subprocess.Popen(
                    [dask, "worker", addr, "--nthreads", "1", "--no-dashboard", "--no-nanny"],
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                )
            )
        with Client(addr, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
        spec_path = tmp_path / "s.toml"
        spec_path.write_text(MODEL, encoding="utf-8")
        out = tmp_path / "out"
        assert main(["sweep", str(spec_path), "-o", str(out), "--scheduler", addr, "--no-plot"]) == 0
        assert "600 rows (60 designs)" in capsys.readouterr().out
        import pandas as pd

        assert (
            pd.read_parquet(out)
            .sort_values(["design_id", "state_id"])
            .reset_index(drop=True)
            .equals(run_sweep(_spec(MODEL)))
        )
    finally:
        for p in reversed(procs):
            p.terminate()
        deadline = time.monotonic() + 20
        for p in procs:
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


def test_the_readme_sweep_runs_as_written_on_its_embedded_cluster(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The README's ``sweep ... --workers 2`` (an embedded LocalCluster of two worker processes), as
    written, on the spec the command before it in its block writes; tests/test_readme_commands.py runs the
    rest of the block and leaves this command to this module (its ``ELSEWHERE``)."""
    command = "origami-spring sweep sweep.toml -o results.parquet --workers 2"
    assert ELSEWHERE[command].endswith("::test_the_readme_sweep_runs_as_written_on_its_embedded_cluster")
    block = next(b for b in BLOCKS if command in b)
    write_spec = "origami-spring sweep --write-example sweep.toml"
    assert block.index(write_spec) < block.index(command)
    monkeypatch.chdir(tmp_path)
    for line in (write_spec, command):
        assert main(shlex.split(line)[1:]) == 0, line
    assert "1824 rows (96 designs)" in capsys.readouterr().out
    assert (tmp_path / "results.parquet" / "_summary.json").stat().st_size > 0
