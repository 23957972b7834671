"""Every studio endpoint over HTTP against the real server, with bad input, and a fuzz over its schema."""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from typing import Any

import httpx
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from origami_spring import Design, InvalidParameterError, fold, force_N, preset_params, shape_record
from origami_spring.cli import main
from origami_spring.studio.packing import unpack
from studio_support import studio_server

#: Long (a server or a process pool per module): run first so the xdist workers finish together; on one
#: xdist worker, so that the module's server starts once (``--dist loadgroup``).
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("studio_api")]

CLIENT = "test-client-0001"


@pytest.fixture(scope="module")
def http() -> Iterator[httpx.Client]:
    with studio_server() as url, httpx.Client(base_url=url, timeout=60) as c:
        yield c


def test_state_is_the_library_record_with_table_s2_mechanics(http: httpx.Client) -> None:
    r = http.get("/api/state", params={"type": "RIOS-6", "cells": 4, "z": 0.5, "description": "geometric"})
    assert r.status_code == 200
    got = r.json()
    d = Design.from_type("RIOS-6", cells=4)
    want = shape_record(d, 0.5)
    assert {k: got[k] for k in want} == want
    p = preset_params(d)
    assert got["mechanics"]["force_N"] == pytest.approx(float(force_N(d, p, 0.5, "geometric")[0]), rel=1e-12)


def test_state_of_a_type_outside_table_s2_has_no_mechanics(http: httpx.Client) -> None:
    got = http.get("/api/state", params={"type": "IOS-10", "cells": 2, "z": 0.4}).json()
    assert got["mechanics"] is None and "not in Table S2" in got["mechanics_note"]


def test_curves_are_json_arrays_without_nan(http: httpx.Client) -> None:
    r = http.get("/api/curves", params={"type": "IOS-4", "cells": 3})
    c = json.loads(r.text, parse_constant=lambda name: pytest.fail(f"{name} in JSON"))
    assert len(c["z"]) == len(c["twist_rad"]["paper"]) == len(c["force_N"]["paper"]) == 120


def test_mesh_and_frame_are_binary_with_topology_ids(http: httpx.Client) -> None:
    q = {"type": "IOS-6", "cells": 2, "z": 0.45, "side": 5.0}
    r = http.get("/api/mesh", params=q)
    assert r.headers["content-type"] == "application/octet-stream"
    header, arrays = unpack(r.content)
    folded = fold(Design.from_type("IOS-6", side_mm=5.0, cells=2), 0.45)
    np.testing.assert_allclose(arrays["vertices_coords"], folded.vertices_coords[0], atol=1e-5)
    np.testing.assert_array_equal(arrays["faces_vertices"], folded.topology.faces_vertices)
    assert arrays["flat_faces_vertices"].shape == arrays["faces_vertices"].shape
    assert header["length_scale_mm"]["paper"] == pytest.approx(folded.design.length_scale_mm("paper"))
    _, frame = unpack(http.get("/api/frame", params=q).content)
    np.testing.assert_array_equal(frame["vertices_coords"], arrays["vertices_coords"])


@pytest.mark.parametrize(
    ("params", "message"),
    [
        ({"r0": -1}, "invalid r0: got -1.0; allowed: a positive finite number of mm, at most 1000"),
        ({"z": 1.5}, "invalid z: got 1.5; allowed: finite numbers in [0, 1)"),
        ({"type": "IOS-5"}, "invalid type: got 'IOS-5'; allowed: polygon sides even"),
        ({"poisson": 0.7}, "invalid poisson: got 0.7; allowed: a finite number in (-1, 0.5)"),
        ({"description": "other"}, "invalid description: got 'other'; allowed: one of paper, geometric"),
        ({"cells": "many"}, "invalid cells: got 'many'; allowed: Input should be a valid integer"),
    ],
)
def test_bad_input_is_422_with_the_library_message(http: httpx.Client, params: dict[str, Any], message: str) -> None:
    r = http.get("/api/state", params=params)
    assert r.status_code == 422
    assert r.json()["detail"].startswith(message)


def test_a_type_message_is_the_one_the_cli_prints(http: httpx.Client, capsys: pytest.CaptureFixture[str]) -> None:
    # Each names what its user typed (the query field ``type``, the CLI argument ``TYPE``); the rest is one text.
    assert main(["shape", "IOS-5", "--z", "0.3"]) == 2
    detail = http.get("/api/state", params={"type": "IOS-5"}).json()["detail"]
    assert detail.startswith("invalid type: got 'IOS-5'; allowed: ")
    assert capsys.readouterr().err.strip() == "origami-spring: error: " + detail.replace(
        "invalid type:", "invalid TYPE:"
    )


@pytest.mark.parametrize("fmt", ["svg", "dxf", "pdf", "fold", "glb", "stl", "csv"])
def test_downloads_are_attachments(http: httpx.Client, fmt: str) -> None:
    r = http.get(f"/api/downloads/{fmt}", params={"type": "IOS-4", "cells": 2})
    assert r.status_code == 200 and len(r.content) > 100
    assert r.headers["content-disposition"] == f'attachment; filename="IOS-4_n2_z0.300.{fmt}"'


def test_guide_download_is_the_folding_instructions(http: httpx.Client) -> None:
    r = http.get("/api/downloads/guide", params={"type": "IOS-4", "cells": 1})
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    page = r.text
    # 2kn - k + 5 steps for IOS-4, n = 1 (the topology's order); pictures inlined, nothing fetched
    assert page.count("Step 7 of 7") >= 1 and "Step 8 of" not in page
    assert "data:image/png;base64," in page and "http://" not in page and "https://" not in page


def test_unknown_download_format_is_422(http: httpx.Client) -> None:
    r = http.get("/api/downloads/exe")
    assert r.status_code == 422 and r.json()["detail"].startswith("invalid format: got 'exe'")


def test_a_run_streams_resumes_and_is_private(http: httpx.Client) -> None:
    body = {"type": "IOS-4", "cells": 1, "z_target": 0.4, "steps": 5}
    r = http.post("/api/runs", params={"client": CLIENT}, json=body)
    assert r.status_code == 201
    run_id = r.json()["run_id"]
    events: list[tuple[int, str, Any]] = []
    with http.stream("GET", f"/api/runs/{run_id}/events", params={"client": CLIENT}) as s:
        block: dict[str, str] = {}
        for line in s.iter_lines():
            if line:
                key, _, value = line.partition(": ")
                block[key] = value
            elif block:
                events.append((int(block["id"]), block["event"], json.loads(block["data"])))
                block = {}
    kinds = [e[1] for e in events]
    assert kinds[0] == "started" and "progress" in kinds and kinds[-1] == "done"
    assert [e[0] for e in events] == list(range(len(events)))
    points = [e[2] for e in events if e[1] == "point"]
    assert points[0]["z"] == pytest.approx(r.json()["z0"]) and points[-1]["z"] == pytest.approx(0.4)
    # resuming after event 2 gives the rest, without loss or duplication
    with http.stream(
        "GET", f"/api/runs/{run_id}/events", params={"client": CLIENT}, headers={"Last-Event-ID": "2"}
    ) as s:
        ids = [int(line[4:]) for line in s.iter_lines() if line.startswith("id: ")]
    assert ids == list(range(3, len(events)))
    _, frame = unpack(http.get(f"/api/runs/{run_id}/frames/{len(points) - 1}", params={"client": CLIENT}).content)
    assert frame["x"].shape[1] == 3 and frame["energy"].shape == (4,) and frame["facet_nodes"].shape == (4, 4)
    other = {"client": "someone-else-01"}
    assert http.get(f"/api/runs/{run_id}/events", params=other).status_code == 404
    assert http.get(f"/api/runs/{run_id}/frames/0", params=other).status_code == 404
    assert http.delete(f"/api/runs/{run_id}", params=other).status_code == 404
    assert http.get(f"/api/runs/{run_id}/frames/{len(points)}", params={"client": CLIENT}).status_code == 404


def test_cancel_ends_the_stream(http: httpx.Client) -> None:
    body = {"type": "IOS-8", "cells": 2, "z_target": 0.8, "steps": 200}
    run_id = http.post("/api/runs", params={"client": CLIENT}, json=body).json()["run_id"]
    r = http.delete(f"/api/runs/{run_id}", params={"client": CLIENT})
    assert r.json() == {"run_id": run_id, "state": "cancelled"}
    with http.stream("GET", f"/api/runs/{run_id}/events", params={"client": CLIENT}) as s:
        last = [line for line in s.iter_lines() if line.startswith("event: ")][-1]
    assert last == "event: cancelled"


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ({"cells": 5}, "invalid cells: got 5; allowed: at most 4 to simulate (32 facets)"),
        ({"cells": 1, "steps": 0}, "invalid steps: got 0; allowed: an integer in [1, 200]"),
        ({"cells": 1, "twist": "both"}, "invalid twist: got 'both'; allowed: one of free, locked"),
        ({"cells": 1, "z_target": 0.239}, "invalid z_target: got 0.239; allowed: an extension ratio away from"),
        ({"type": "IOS-10", "cells": 1}, "invalid z0: got None; allowed: a free state z~0 in (0, 1)"),
    ],
)
def test_bad_run_is_422(http: httpx.Client, body: dict[str, Any], message: str) -> None:
    r = http.post("/api/runs", params={"client": CLIENT}, json=body)
    assert r.status_code == 422 and r.json()["detail"].startswith(message)


def test_bad_client_id_is_422(http: httpx.Client) -> None:
    r = http.post("/api/runs", params={"client": "x"}, json={"cells": 1})
    assert r.status_code == 422 and r.json()["detail"].startswith("invalid client: got 'x'")


def test_page_and_schema(http: httpx.Client) -> None:
    assert "<canvas" in http.get("/").text
    assert http.get("/static/vendor/three.module.js").status_code == 200
    schema = http.get("/openapi.json").json()
    assert {"/api/state", "/api/mesh", "/api/frame", "/api/runs", "/api/runs/{run_id}/events"} <= set(schema["paths"])


# --- fuzz over the OpenAPI schema: no input gives a 5xx ----------------------------------------
_TEXT = st.text(alphabet=st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=12)
_NUMBER = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**12), 10**12),
    st.sampled_from(["nan", "-inf", "1e400"]),
)
_VALUES = {
    "type": st.one_of(st.sampled_from(["IOS-4", "RIOS-6", "IOS-8", "ios-24", "RIOS-26", "IOS-3"]), _TEXT),
    "cells": st.one_of(st.integers(-3, 80), _TEXT),
    "z": st.one_of(st.floats(-0.5, 1.5), _NUMBER, _TEXT),
    "description": st.one_of(st.sampled_from(["paper", "geometric"]), _TEXT),
}


def _query(schema_params: list[dict[str, Any]]) -> st.SearchStrategy[dict[str, Any]]:
    fields = {}
    for p in schema_params:
        if p["in"] == "query":
            fields[p["name"]] = _VALUES.get(p["name"], st.one_of(_NUMBER, _TEXT))
    return st.fixed_dictionaries({}, optional=fields)


@pytest.fixture(scope="module")
def schema(http: httpx.Client) -> dict[str, Any]:
    return dict(http.get("/openapi.json").json())


@pytest.mark.parametrize("path", ["/api/state", "/api/curves", "/api/mesh", "/api/frame", "/api/downloads/{fmt}"])
def test_fuzz_get_endpoints_never_5xx(http: httpx.Client, schema: dict[str, Any], path: str) -> None:
    params = schema["paths"][path]["get"]["parameters"]

    @settings(max_examples=15 if "downloads" in path else 40, deadline=None, suppress_health_check=list(HealthCheck))
    @given(query=_query(params), fmt=st.sampled_from(["svg", "csv", "stl", "x"]))
    def check(query: dict[str, Any], fmt: str) -> None:
        if "downloads" in path:  # the costly writers: a small design so the fuzz stays fast
            query = {**query, "cells": query.get("cells", 1) if query.get("cells") in (1, 2, -1, "x") else 1}
        r = http.get(path.replace("{fmt}", fmt), params=query)
        assert r.status_code < 500, (query, r.text)
        if r.status_code >= 400:
            detail = r.json()["detail"]
            assert isinstance(detail, str) and "\n" not in detail
        elif r.headers["content-type"].startswith("application/json"):
            json.loads(r.text, parse_constant=lambda name: pytest.fail(f"{name} in {query}"))

    check()


@settings(max_examples=30, deadline=None, suppress_health_check=list(HealthCheck))
@given(
    body=st.fixed_dictionaries(
        {},
        optional={
            "type": _VALUES["type"],
            "cells": st.one_of(st.integers(-2, 8), _TEXT),
            "z_target": st.one_of(st.floats(-1, 2), _NUMBER),
            "steps": st.one_of(st.integers(-5, 10**6), _TEXT),
            "twist": st.one_of(st.sampled_from(["free", "locked"]), _TEXT),
            "z0": st.one_of(st.none(), _NUMBER),
            "r0": st.one_of(st.none(), _NUMBER),
        },
    )
)
def test_fuzz_run_requests_never_5xx(http: httpx.Client, body: dict[str, Any]) -> None:
    payload = json.dumps(body, allow_nan=True)  # NaN/Infinity tokens too: the server must refuse them cleanly
    r = http.post("/api/runs", params={"client": "fuzz-client-01"}, content=payload)
    assert r.status_code < 500, (body, r.text)
    if r.status_code == 201:  # a valid run: cancel it at once so the fuzz never fills the pool
        assert http.delete(f"/api/runs/{r.json()['run_id']}", params={"client": "fuzz-client-01"}).status_code == 200
    else:
        assert r.status_code in (422, 429)


def test_cli_rejects_a_bad_port(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["studio", "--port", "70000"]) == 2
    assert capsys.readouterr().err.strip() == (
        "origami-spring: error: invalid --port: got 70000; allowed: an integer in [0, 65535] (0: a free port)"
    )


def test_listening_socket_is_tcp_so_responses_are_not_delayed() -> None:
    import socket

    from origami_spring.studio.server import free_socket

    sock = free_socket("127.0.0.1", 0)  # proto IPPROTO_TCP: asyncio sets TCP_NODELAY on its connections
    try:
        assert sock.proto == socket.IPPROTO_TCP and sock.getsockname()[1] > 0
    finally:
        sock.close()


def test_library_raises_the_same_error_in_process() -> None:
    from origami_spring.studio.params import DesignQuery

    with pytest.raises(InvalidParameterError, match=r"^invalid cells: got 0"):
        DesignQuery(cells=0).design()
    assert math.isfinite(DesignQuery().checked_z())
