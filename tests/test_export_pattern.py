"""Crease-pattern files read back: SVG (xml), DXF (ezdxf), PDF (raw content streams).

Counts per type (issue 6): facets per ribbon = 2n, primary creases per ribbon = 2n - 1,
secondary creases (2n per ribbon) only for RIOS; primary creases have length a, secondary creases
(the long diagonal w_0 w_k) 2 r0, true scale everywhere.
"""

from __future__ import annotations

import itertools
import math
import re
import xml.etree.ElementTree as ET
import zlib
from collections import Counter
from pathlib import Path

import ezdxf
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_spring import Design, InvalidParameterError, flat_pattern
from origami_spring.export.patterns import PATTERN_FORMATS, PatternOptions, build_sheet, write_pattern
from origami_spring.export.pdf import PAPER_SIZES_MM, TILE_OVERLAP_MM, _alignment_marks, tile_layout
from origami_spring.export.sheet import RIBBON_GAP_MM, pattern_sheet

SVG_NS = "{http://www.w3.org/2000/svg}"
TYPES = ["IOS-4", "RIOS-4", "IOS-6", "RIOS-6", "IOS-8", "RIOS-8", "IOS-10"]
PT_PER_MM = 72.0 / 25.4


def _design(name: str, cells: int = 3) -> Design:
    return Design.from_type(name, r0_mm=10.0, cells=cells)


# --- SVG -----------------------------------------------------------------------------------
def _svg_lines(path: Path) -> tuple[ET.Element, list[ET.Element], list[ET.Element]]:
    root = ET.parse(path).getroot()
    lines = [e for e in root.iter(f"{SVG_NS}line") if "legend" not in e.get("class", "") and e.get("class")]
    polys = list(root.iter(f"{SVG_NS}polygon"))
    return root, lines, polys


@pytest.mark.parametrize("name", TYPES)
def test_svg_counts_colours_lengths(tmp_path: Path, name: str) -> None:
    d = _design(name)
    out = write_pattern(d, tmp_path / "p.svg")
    root, lines, polys = _svg_lines(out)
    n, k = d.cells, d.k
    counts = Counter(e.get("class") for e in lines)
    assert counts["mountain"] + counts["valley"] == k * (2 * n - 1)
    assert abs(counts["mountain"] - counts["valley"]) <= k  # alternating along every ribbon
    sec = counts["secondary-mountain"] + counts["secondary-valley"]
    assert sec == (k * 2 * n if d.rigidized else 0)
    colour = {
        "mountain": "#ff0000",
        "valley": "#0000ff",
        "secondary-mountain": "#ff0000",
        "secondary-valley": "#0000ff",
    }
    for e in lines:
        assert e.get("stroke") == colour[e.get("class")]
        assert (e.get("stroke-dasharray") is not None) == e.get("class").startswith("secondary")
        length = math.dist((float(e.get("x1")), float(e.get("y1"))), (float(e.get("x2")), float(e.get("y2"))))
        expected = d.side_mm if e.get("class") in ("mountain", "valley") else 2.0 * d.r0_mm
        assert length == pytest.approx(expected, rel=1e-5)
    assert len(polys) == k
    for p in polys:
        assert p.get("stroke") == "#000000"
        pts = np.array([[float(v) for v in xy.split(",")] for xy in p.get("points").split()])
        # free edges per ribbon: 2n polygons of 2k edges, minus 2 per crease
        assert len(pts) == 2 * n * 2 * k - 2 * (2 * n - 1)
        seg = np.linalg.norm(np.roll(pts, -1, axis=0) - pts, axis=1)
        np.testing.assert_allclose(seg, d.side_mm, rtol=1e-5)
    # legend lists the secondary creases only for RIOS; scale bar is 10 mm at 1 unit = 1 mm
    legend = {e.get("class").split()[1] for e in root.iter(f"{SVG_NS}line") if "legend" in e.get("class", "")}
    assert ("secondary-mountain" in legend) == d.rigidized
    w = float(root.get("width").removesuffix("mm"))
    assert w == pytest.approx(float(root.get("viewBox").split()[2]))
    bar = next(e for e in root.iter(f"{SVG_NS}line") if e.get("id") == "scale-bar")
    assert float(bar.get("x2")) - float(bar.get("x1")) == pytest.approx(10.0)
    texts = [t.text or "" for t in root.iter(f"{SVG_NS}text")]
    for i in range(k):
        assert any(f"ribbon {i} of {k}" in t and f"n = {n}" in t and d.name in t and "base" in t for t in texts)


def test_svg_glue_tabs_and_one_ribbon(tmp_path: Path) -> None:
    d = _design("RIOS-6")
    out = write_pattern(d, tmp_path / "t.svg", glue_tab_mm=3.0)
    _, lines, polys = _svg_lines(out)
    assert Counter(e.get("class") for e in lines)["glue-fold"] == d.k - 1
    lens = sorted(len(p.get("points").split()) for p in polys)
    plain = 2 * d.cells * 2 * d.k - 2 * (2 * d.cells - 1)
    assert lens == [plain] + [plain + 2] * (d.k - 1)  # ribbon 0 carries no tab
    one = write_pattern(d, tmp_path / "one.svg", ribbon=1)
    _, lines1, polys1 = _svg_lines(one)
    assert len(polys1) == 1 and polys1[0].get("data-ribbon") == "1"
    assert len(lines1) == (2 * d.cells - 1) + 2 * d.cells


def test_sheet_uses_pattern_coordinates_and_edge_ids() -> None:
    d = _design("RIOS-4")
    pat = flat_pattern(d, gap_mm=RIBBON_GAP_MM)
    sheet = pattern_sheet(pat)
    np.testing.assert_array_equal(sheet.crease_segments_mm, pat.vertices_coords[pat.edges_vertices[sheet.crease_edge]])
    assert set(pat.topology.edges_kind[sheet.crease_edge]) == {1, 2}


def test_glue_tab_depth_is_validated() -> None:
    d = _design("IOS-4")
    pat = flat_pattern(d)
    for bad in (0.0, -1.0, d.side_mm / 2, math.nan):
        with pytest.raises(InvalidParameterError, match="glue_tab_mm"):
            pattern_sheet(pat, glue_tab_mm=bad)
    with pytest.raises(InvalidParameterError, match="ribbon"):
        pattern_sheet(pat, ribbon=2)


# --- DXF -----------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["IOS-4", "RIOS-4", "RIOS-6", "IOS-8"])
def test_dxf_round_trip(tmp_path: Path, name: str) -> None:
    d = _design(name)
    out = write_pattern(d, tmp_path / "p.dxf", glue_tab_mm=0.3 * d.side_mm)
    doc = ezdxf.readfile(out)
    names = {layer.dxf.name for layer in doc.layers}
    assert {"CUT", "MOUNTAIN", "VALLEY", "SECONDARY_MOUNTAIN", "SECONDARY_VALLEY"} <= names
    assert doc.units == ezdxf.units.MM
    msp = doc.modelspace()
    by_layer: dict[str, list[float]] = {}
    for e in msp.query("LINE"):
        by_layer.setdefault(e.dxf.layer, []).append(float((e.dxf.end - e.dxf.start).magnitude))
    n, k = d.cells, d.k
    primary = by_layer.get("MOUNTAIN", []) + by_layer.get("VALLEY", [])
    tabs = k - 1
    assert len(primary) == k * (2 * n - 1) + tabs  # glue-tab folds are scored as mountains
    np.testing.assert_allclose(primary, d.side_mm, rtol=1e-9)
    sec = by_layer.get("SECONDARY_MOUNTAIN", []) + by_layer.get("SECONDARY_VALLEY", [])
    assert len(sec) == (2 * n * k if d.rigidized else 0)
    np.testing.assert_allclose(sec, 2 * d.r0_mm, rtol=1e-9)
    cuts = list(msp.query("LWPOLYLINE[layer=='CUT']"))
    assert len(cuts) == k and all(c.closed for c in cuts)
    perimeter = sum(
        float(np.sum(np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1)))
        for p in (np.array([v[:2] for v in c.get_points()]) for c in cuts)
    )
    free = k * (2 * n * 2 * k - 2 * (2 * n - 1))
    depth = 0.3 * d.side_mm
    tab_extra = tabs * (2 * depth * math.sqrt(2) + (d.side_mm - 2 * depth) - d.side_mm)
    assert perimeter == pytest.approx(free * d.side_mm + tab_extra, rel=1e-9)


# --- PDF -----------------------------------------------------------------------------------
def _pdf_pages(data: bytes) -> tuple[int, list[list[float]], list[bytes]]:
    boxes = [[float(v) for v in m.split()] for m in re.findall(rb"/MediaBox\s*\[([^\]]*)\]", data)]
    pages = len(re.findall(rb"/Type\s*/Page(?![s\w])", data))
    streams = []
    for m in re.finditer(rb"stream\r?\n(.*?)\r?\nendstream", data, re.S):
        try:
            streams.append(zlib.decompress(m.group(1)))
        except zlib.error:
            streams.append(m.group(1))
    return pages, boxes, streams


def _segments_pt(streams: list[bytes]) -> list[float]:
    """Lengths (pt) of every two-point ``x y m x y l`` path in the content streams."""
    num = rb"(-?\d+(?:\.\d+)?)"
    pat = re.compile(num + rb"\s+" + num + rb"\s+m\s+" + num + rb"\s+" + num + rb"\s+l\s")
    out = []
    for s in streams:
        for m in pat.finditer(s):
            x1, y1, x2, y2 = (float(v) for v in m.groups())
            out.append(math.hypot(x2 - x1, y2 - y1))
    return out


@pytest.mark.parametrize("paper", ["a4", "letter"])
def test_pdf_pages_size_and_true_scale(tmp_path: Path, paper: str) -> None:
    d = _design("IOS-4", cells=4)  # 113 mm long: one page
    out = write_pattern(d, tmp_path / "p.pdf", paper=paper)
    data = out.read_bytes()
    assert data.startswith(b"%PDF")
    pages, boxes, streams = _pdf_pages(data)
    assert pages == 1
    w, h = PAPER_SIZES_MM[paper]
    assert sorted(boxes[0][2:]) == pytest.approx(sorted([w * PT_PER_MM, h * PT_PER_MM]), abs=0.01)
    lengths = np.array(_segments_pt(streams))
    # 1 mm on the sheet is 1 mm on paper: primary creases are a, the scale bars 10 mm
    n_a = np.sum(np.isclose(lengths, d.side_mm * PT_PER_MM, atol=0.02))
    assert n_a >= d.k * (2 * d.cells - 1)
    assert np.sum(np.isclose(lengths, 10.0 * PT_PER_MM, atol=0.02)) >= 2


def test_pdf_tiles_a_long_ribbon_with_marks(tmp_path: Path) -> None:
    d = _design("IOS-12", cells=8)  # 6 ribbons about 310 mm long: two strips, too high to share a page
    opts = PatternOptions()
    sheet = build_sheet(d, opts)
    layout = tile_layout(sheet, "a4")
    assert layout.pages == 2 and layout.columns == 2
    assert layout.columns * (layout.area_mm[0] - TILE_OVERLAP_MM) + TILE_OVERLAP_MM >= sheet.width_mm
    assert {t.page for t in layout.tiles} == set(range(layout.pages))
    marks = _alignment_marks(layout, sheet)
    assert marks.shape == (2, 2)  # two marks in the one overlap
    overlap_x = layout.tiles[1].origin_mm[0]
    assert np.all((marks[:, 0] > overlap_x) & (marks[:, 0] < overlap_x + TILE_OVERLAP_MM))
    out = write_pattern(d, tmp_path / "long.pdf")
    pages, boxes, streams = _pdf_pages(out.read_bytes())
    assert pages == layout.pages == len(boxes)
    # every primary crease appears at true length on some page
    lengths = np.array(_segments_pt(streams))
    assert np.sum(np.isclose(lengths, d.side_mm * PT_PER_MM, atol=0.02)) >= d.k * (2 * d.cells - 1)


def test_pdf_stacks_strips_of_a_long_low_pattern_on_one_page(tmp_path: Path) -> None:
    d = _design("IOS-4", cells=20)  # 2 ribbons, 566 mm long, 58 mm high
    sheet = build_sheet(d, PatternOptions())
    layout = tile_layout(sheet, "letter")
    assert layout.rows == 1 and layout.columns >= 3 and layout.pages == 1
    tiles = sorted(layout.tiles, key=lambda t: t.column)
    for a, b in itertools.pairwise(tiles):
        assert b.origin_mm[0] - a.origin_mm[0] == pytest.approx(a.size_mm[0] - TILE_OVERLAP_MM)  # overlap
        assert a.at_mm[1] - (b.at_mm[1] + b.size_mm[1]) > 0  # stacked, not overlapping on the page
    pw, ph = layout.page_mm
    for t in tiles:
        assert t.at_mm[0] >= 10.0 - 1e-9 and t.at_mm[0] + t.size_mm[0] <= pw - 10.0 + 1e-9
        assert t.at_mm[1] >= 10.0 and t.at_mm[1] + t.size_mm[1] <= ph - 10.0 + 1e-9
    out = write_pattern(d, tmp_path / "strips.pdf", paper="letter")
    pages, _, streams = _pdf_pages(out.read_bytes())
    assert pages == 1
    lengths = np.array(_segments_pt(streams))
    assert np.sum(np.isclose(lengths, d.side_mm * PT_PER_MM, atol=0.02)) >= d.k * (2 * d.cells - 1)


def test_pdf_grid_of_tiles_for_a_tall_pattern(tmp_path: Path) -> None:
    d = Design.from_type("IOS-20", r0_mm=12.0, cells=1)  # 10 ribbons stacked: taller than a page
    sheet = build_sheet(d, PatternOptions())
    layout = tile_layout(sheet, "a4")
    assert layout.rows >= 2 and layout.pages == layout.rows * layout.columns
    assert (
        len(_alignment_marks(layout, sheet))
        == 2 * (layout.rows - 1) * layout.columns + 2 * (layout.columns - 1) * layout.rows
    )
    pages, boxes, _ = _pdf_pages(write_pattern(d, tmp_path / "tall.pdf").read_bytes())
    assert pages == layout.pages == len(boxes)


def test_pattern_rejects_bad_paths_and_paper(tmp_path: Path) -> None:
    d = _design("IOS-4")
    with pytest.raises(InvalidParameterError, match="output"):
        write_pattern(d, tmp_path / "p.png")
    with pytest.raises(InvalidParameterError, match="paper"):
        write_pattern(d, tmp_path / "p.pdf", paper="a3")
    with pytest.raises(InvalidParameterError, match="output"):
        write_pattern(d, tmp_path / "missing" / "p.svg")
    assert set(PATTERN_FORMATS) == {".svg", ".dxf", ".pdf", ".fold"}


@settings(max_examples=15)
@given(
    k=st.integers(2, 7),
    rigid=st.booleans(),
    cells=st.integers(1, 4),
    frac=st.floats(0.05, 0.45),
)
def test_outline_encloses_the_facets_and_tabs(k: int, rigid: bool, cells: int, frac: float) -> None:
    """Each cut loop is counter-clockwise and encloses 2n facets plus its tab (trapezoid) exactly."""
    d = Design.from_type(("R" if rigid else "") + f"IOS-{2 * k}", side_mm=6.0, cells=cells)
    depth = frac * d.side_mm
    sheet = pattern_sheet(flat_pattern(d, gap_mm=RIBBON_GAP_MM), glue_tab_mm=depth)
    tab_area = depth * (d.side_mm - depth)  # parallel sides a and a - 2 depth, height depth
    for i, loop in zip(sheet.ribbons, sheet.outlines_mm, strict=True):
        area = 0.5 * float(np.sum(loop[:, 0] * np.roll(loop[:, 1], -1) - np.roll(loop[:, 0], -1) * loop[:, 1]))
        expected = 2 * cells * d.facet_area_mm2 + (tab_area if i > 0 else 0.0)
        assert area == pytest.approx(expected, rel=1e-9)
    lo, hi = sheet.bounds_mm[:2], sheet.bounds_mm[2:]
    pts = np.concatenate([*sheet.outlines_mm, sheet.crease_segments_mm.reshape(-1, 2)])
    assert np.all(pts >= lo) and np.all(pts <= hi)
