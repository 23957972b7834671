"""The studio page in a real headless Chromium (Debian's, via Playwright) against the real server."""

from __future__ import annotations

import io
import json
import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from urllib.parse import urlparse

import ezdxf
import numpy as np
import pytest
import trimesh

from origami_spring import Design, kinematics
from studio_support import ARTIFACTS, chromium, studio_server

#: Long (a server, a browser or a cluster per module): run first so the xdist workers finish together.
#: On one xdist worker, so that the module's server and browser start once (``--dist loadgroup``).
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("studio_browser")]


@pytest.fixture(scope="module")
def url() -> Iterator[str]:
    with studio_server() as u:
        yield u


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    with chromium() as b:
        yield b


@pytest.fixture(scope="module")
def page(browser: Any, url: str) -> Iterator[Any]:
    """One page for the module, with every console message and request recorded."""
    context = browser.new_context(viewport={"width": 1400, "height": 900}, accept_downloads=True)
    p = context.new_page()
    p.messages = []
    p.requests = []
    p.on("console", lambda m: p.messages.append((m.type, m.text)))
    p.on("pageerror", lambda e: p.messages.append(("pageerror", str(e))))
    p.on("request", lambda r: p.requests.append(r.url))
    p.goto(url)
    p.wait_for_function("window.studio && window.studio.ready === true", timeout=30_000)
    yield p
    context.close()


def _set_slider(page: Any, z: float) -> None:
    """Move the z~ slider as a user does (value + input event) and wait for that frame to be drawn."""
    n = page.evaluate("window.studio.frameTimes.length")
    page.eval_on_selector(
        "#z", "(el, z) => { el.value = String(z); el.dispatchEvent(new Event('input', {bubbles: true})); }", z
    )
    page.wait_for_function(f"window.studio.frameTimes.length > {n}", timeout=10_000)


def _canvas(page: Any) -> np.ndarray:
    png = page.locator("#view3d canvas").screenshot()
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def test_page_loads_without_console_errors_and_stays_on_localhost(page: Any) -> None:
    errors = [m for m in page.messages if m[0] in ("error", "pageerror")]
    assert errors == []
    hosts = {urlparse(u).hostname for u in page.requests if not u.startswith("data:")}
    assert hosts == {"127.0.0.1"}
    assert any(u.endswith("/static/vendor/three.core.js") for u in page.requests)
    assert page.evaluate("!!document.querySelector('#view3d canvas').getContext('webgl2')")


def test_slider_sets_twist_readout_to_library_value_and_redraws(page: Any) -> None:
    _set_slider(page, 0.2)
    before = _canvas(page)
    _set_slider(page, 0.6)
    after = _canvas(page)
    expected = math.degrees(float(kinematics(Design.from_type("IOS-8", cells=8), 0.6).twist_paper[0]))
    assert float(page.text_content("#twist-total-paper")) == pytest.approx(expected, abs=0.006)
    geo = math.degrees(float(kinematics(Design.from_type("IOS-8", cells=8), 0.6).twist_geometric[0]))
    assert float(page.text_content("#twist-total-geometric")) == pytest.approx(geo, abs=0.006)
    changed = np.any(np.abs(after - before) > 30, axis=-1).mean()
    assert changed > 0.01  # the spring is taller and turned: a few % of the pixels change
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "studio.png"))


def test_hover_on_flat_pattern_highlights_the_same_facet_id(page: Any) -> None:
    box = page.locator("#flat").bounding_box()
    page.mouse.move(box["x"] + 12, box["y"] + box["height"] - 12)  # bottom-left: ribbon 0, polygon 0
    page.wait_for_function("window.studio.hovered >= 0", timeout=5_000)
    assert page.evaluate("window.studio.hovered") == 0
    assert page.text_content("#hover").startswith("facet 0: ribbon 0, polygon 0")
    page.mouse.move(1, 1)


def _download(page: Any, fmt: str, tmp_path: Path) -> Path:
    # 120 s, not Playwright's 30 s: the PDF download took 29 s in the studio API test on the
    # shared 2-core machine under load, and 30 s timed out once in a fresh-clone make test
    with page.expect_download(timeout=120_000) as info:
        page.click(f"#download-{fmt}")
    path = tmp_path / info.value.suggested_filename
    info.value.save_as(path)
    return path


def test_every_download_parses_with_the_fabrication_readers(page: Any, tmp_path: Path) -> None:
    _set_slider(page, 0.3)
    svg = _download(page, "svg", tmp_path)
    assert ET.parse(svg).getroot().tag.endswith("svg")
    dxf = ezdxf.readfile(_download(page, "dxf", tmp_path))
    assert len(dxf.modelspace()) > 0
    pdf = _download(page, "pdf", tmp_path).read_bytes()
    assert pdf.startswith(b"%PDF") and re.search(rb"/Type\s*/Page\b", pdf)
    fold = json.loads(_download(page, "fold", tmp_path).read_text())
    assert len(fold["faces_vertices"]) == 64
    glb = trimesh.load(_download(page, "glb", tmp_path), process=False, force="scene")
    assert len(glb.geometry) == 4  # one mesh per ribbon
    stl = trimesh.load(_download(page, "stl", tmp_path), process=False, force="mesh")
    assert stl.faces.shape[0] == 64 * 6
    rows = _download(page, "csv", tmp_path).read_text().splitlines()
    assert rows[0].startswith("z,") and len(rows) == 47


def test_bad_value_shows_the_library_message(page: Any) -> None:
    page.fill("#cells", "0")
    page.dispatch_event("#cells", "change")
    page.wait_for_selector("#error:not([hidden])", timeout=10_000)
    assert page.text_content("#error") == "invalid cells: got 0; allowed: an integer in [1, 64] (512 facets at most)"
    page.fill("#cells", "8")
    page.dispatch_event("#cells", "change")
    page.wait_for_selector("#error[hidden]", state="attached", timeout=10_000)


def test_simulate_streams_progress_overlays_and_cancels(page: Any) -> None:
    page.fill("#cells", "1")
    page.dispatch_event("#cells", "change")
    page.wait_for_function("window.studio.mesh && window.studio.mesh.header.cells === 1", timeout=10_000)
    page.fill("#sim-steps", "10")
    plot_before = page.locator("#plot-force").screenshot()
    page.click("#simulate")
    page.wait_for_function("window.studio.sim.firstProgress !== null", timeout=30_000)
    page.wait_for_function("document.querySelector('#sim-status').textContent.startsWith('done')", timeout=60_000)
    points = page.evaluate("window.studio.sim.points")
    assert len(points) >= 10 and points[-1]["z"] == pytest.approx(0.5, abs=1e-6)
    page.wait_for_function("window.studio.mode === 'simulated'", timeout=10_000)  # last point, energy colours
    assert page.locator("#plot-force").screenshot() != plot_before  # the simulated force overlaid
    # a long run, cancelled: the page says so and the server has no active run left
    page.fill("#sim-steps", "200")
    page.click("#simulate")
    page.wait_for_function("window.studio.sim.firstProgress !== null", timeout=30_000)
    page.click("#cancel")
    page.wait_for_function("document.querySelector('#sim-status').textContent === 'cancelled'", timeout=10_000)
    assert page.is_enabled("#simulate")
