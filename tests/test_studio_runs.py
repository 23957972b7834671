"""The studio's run manager with real worker processes: bounded, isolated, cancel frees at once."""

from __future__ import annotations

import time
from collections.abc import Iterator

import pytest

from origami_spring import Design, InvalidParameterError
from origami_spring.studio.runs import RunManager, RunNotFoundError, RunSpec, ServerBusyError, read_frame

#: Long (a server or a process pool per module): run first so the xdist workers finish together.
#: On one xdist worker, so that the module's process pool starts once (``--dist loadgroup``).
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("studio_runs")]

LONG = RunSpec(Design.from_type("IOS-8", cells=2), z_target=0.9, steps=200)


@pytest.fixture(scope="module")
def manager() -> Iterator[RunManager]:
    m = RunManager(max_active=2)
    m.warm_up()
    yield m
    m.close()


def _wait_for(run: object, kind: str, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not any(e[0] == kind for e in run.events):  # type: ignore[attr-defined]
        assert time.monotonic() < deadline, f"no {kind} event"
        time.sleep(0.02)


def test_cancel_terminates_the_process_and_frees_the_slot(manager: RunManager) -> None:
    run = manager.start("client-cancel-1", LONG)
    _wait_for(run, "progress")
    manager.cancel("client-cancel-1", run.run_id)
    assert not run.process.is_alive()
    assert run.events[-1] == ("cancelled", {})
    assert manager.active() == 0


def test_one_run_per_client_and_a_bounded_pool() -> None:
    manager = RunManager(max_active=2)
    first = manager.start("client-a-000001", LONG)
    second = manager.start("client-a-000001", LONG)  # replaces the client's active run
    assert first.events[-1][0] == "cancelled" and not first.process.is_alive()
    manager.start("client-b-000001", LONG)
    with pytest.raises(ServerBusyError, match="at most 2 runs at once"):
        manager.start("client-c-000001", LONG)
    with pytest.raises(RunNotFoundError):
        manager.get("client-b-000001", second.run_id)  # another client's run is not visible
    manager.close()
    assert manager.active() == 0


def test_finished_run_keeps_its_points_and_frames() -> None:
    m = RunManager()
    try:
        spec = RunSpec(Design.from_type("RIOS-4", cells=1), z_target=0.45, steps=4)
        run = m.start("client-done-001", spec)
        _wait_for(run, "done")
        points = [d for k, d in run.events if k == "point"]
        assert run.events[-1][1]["complete"] is True and len(points) == run.events[-1][1]["points"]
        frame = read_frame(run.folder, len(points) - 1)
        assert frame["energy"].shape == (4,) and float(frame["energy"].max()) > 0
        folder = run.folder
    finally:
        m.close()
    assert not folder.exists()  # no file left outside the run folders, and those are removed


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"steps": 201}, "invalid steps"),
        ({"twist": "spin"}, "invalid twist"),
        ({"z_target": 1.0}, "invalid z_target"),
        ({"z0": 2.0}, "invalid z0"),
    ],
)
def test_run_spec_is_validated_before_any_process_starts(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(InvalidParameterError, match=message):
        RunSpec(Design.from_type("IOS-4", cells=1), **{"z_target": 0.5, **kwargs})  # type: ignore[arg-type]
