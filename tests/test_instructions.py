"""Folding instructions: the step sequence against the topology, and the PDF/HTML files it makes."""

from __future__ import annotations

import base64
import math
import re
from pathlib import Path

import numpy as np
import pytest

from origami_spring import Design, InvalidParameterError
from origami_spring.cli import main
from origami_spring.export.guide import STEPS_PER_PAGE, guide_pages, write_guide
from origami_spring.export.instructions import STEP_KINDS, check_sequence, folding_guide
from origami_spring.geometry.folded import fold
from origami_spring.geometry.topology import PRIMARY, topology

TYPES = ["IOS-4", "RIOS-6", "IOS-8"]


@pytest.mark.parametrize("name", [*TYPES, "RIOS-4"])
@pytest.mark.parametrize("cells", [1, 3])
def test_every_facet_placed_once_each_on_placed_ones(name: str, cells: int) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=cells)
    guide = folding_guide(d)
    top = topology(d)
    check_sequence(guide)
    kinds = [s.kind for s in guide.steps]
    assert kinds == sorted(kinds, key=STEP_KINDS.index)  # print, pre-fold, base, folds, top, release
    assert kinds.count("fold") == top.n_faces - d.k
    assert [s.number for s in guide.steps] == list(range(1, len(guide.steps) + 1))
    placed: list[int] = []
    crease = {(int(a), int(b)) for a, b in top.edges_faces[top.edges_of(PRIMARY)]}
    for step in guide.steps:
        assert step.placed_before == len(placed)
        for f in step.facets:
            if step.kind == "fold":
                # joined by a primary crease of its ribbon to a placed facet, lying on a placed facet of the
                # layer below (they share k+1 lattice vertices)
                assert any((g, f) in crease for g in placed)
                assert top.faces_ribbon[f] == step.ribbon
                below = [g for g in placed if len(set(top.faces_vertices[g]) & set(top.faces_vertices[f])) == d.k + 1]
                assert below
            placed.append(f)
    assert sorted(placed) == list(range(top.n_faces))
    assert guide.minutes > 0


def test_chirality_follows_the_folded_lattice() -> None:
    d = Design.from_type("IOS-6", r0_mm=10.0, cells=2)
    guide = folding_guide(d)
    h = fold(d, 0.3).vertices_coords[0][: topology(d).n_lattice]
    turn = np.unwrap(np.arctan2(h[:, 1], h[:, 0]))
    assert np.all(np.diff(h[:, 2]) > 0)
    assert guide.chirality == ("right-handed" if np.all(np.diff(turn) > 0) else "left-handed")


@pytest.mark.parametrize("name", TYPES)
def test_pdf_pages_match_the_steps(tmp_path: Path, name: str) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=1)
    out = tmp_path / "guide.pdf"
    assert main(["instructions", name, "--cells", "1", "-o", str(out), "--paper", "letter"]) == 0
    guide = folding_guide(d, "letter")
    pages = len(re.findall(rb"/Type\s*/Page\b", out.read_bytes()))
    assert pages == guide_pages(guide) == 1 + math.ceil(len(guide.steps) / STEPS_PER_PAGE)
    sizes = {m.groups() for m in re.finditer(rb"/MediaBox\s*\[\s*0\s+0\s+([\d.]+)\s+([\d.]+)\s*\]", out.read_bytes())}
    assert sizes == {(b"612", b"792")}  # Letter, points


def test_html_is_self_contained(tmp_path: Path) -> None:
    d = Design.from_type("RIOS-4", r0_mm=10.0, cells=1)
    out = write_guide(d, tmp_path / "guide.html")
    text = out.read_text()
    guide = folding_guide(d)
    assert text.count("<section") == len(guide.steps)
    sources = re.findall(r'src="([^"]+)"', text)
    assert len(sources) == len(guide.steps)
    for src in sources:
        assert src.startswith("data:image/png;base64,")
        assert base64.b64decode(src.split(",", 1)[1])[:8] == b"\x89PNG\r\n\x1a\n"
    assert not re.search(r'(href|src)="(?!data:)', text)


def test_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(InvalidParameterError, match="cells"):
        folding_guide(Design.from_type("IOS-4", cells=41))
    with pytest.raises(InvalidParameterError, match="paper"):
        folding_guide(Design.from_type("IOS-4", cells=1), "a3")
    assert main(["instructions", "IOS-4", "--cells", "1", "-o", str(tmp_path / "g.docx")]) == 2
    assert main(["instructions", "IOS-4", "--cells", "1", "--paper", "a5", "-o", str(tmp_path / "g.pdf")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(e.startswith("origami-spring: error: invalid") for e in err)
    assert not list(tmp_path.iterdir())
