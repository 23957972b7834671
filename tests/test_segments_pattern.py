"""``pattern --segments``: one sheet per chirality part, RIOS creases only in RIOS segments, joining notes."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from origami_spring.cli import main
from origami_spring.export.segment_patterns import _global_ids, part_sheet, pattern_parts
from origami_spring.export.sheet import SECONDARY_MOUNTAIN, SECONDARY_VALLEY
from origami_spring.geometry.segmented import fold_segments, run_topology
from origami_spring.geometry.segments import SpringDesign
from origami_spring.geometry.topology import SECONDARY


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(argv)
    return code, capsys.readouterr().err


@pytest.mark.parametrize("suffix", [".svg", ".fold"])
def test_one_segment_spec_writes_the_uniform_pattern(
    suffix: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    a, b = tmp_path / f"u{suffix}", tmp_path / f"s{suffix}"
    assert run(["pattern", "RIOS-4", "-n", "3", "-o", str(a)], capsys)[0] == 0
    assert run(["pattern", "--segments", "RIOS-4:3", "-o", str(b)], capsys)[0] == 0
    assert a.read_text() == b.read_text()


def test_rios_creases_only_in_rios_segment_faces_with_the_segmented_fold_ids() -> None:
    spring = SpringDesign.from_spec("IOS-4:2,RIOS-4:1,IOS-4:1")
    (part,) = pattern_parts(spring)
    whole = fold_segments(spring, [0.3])
    _, layer_seg = run_topology(spring, 0, 3)
    top = part.pattern.topology
    assert np.array_equal(top.edges_vertices, whole.topology.edges_vertices)
    sec = np.flatnonzero(top.edges_kind == SECONDARY)
    assert sec.size == 2 * spring.k * 1 * (spring.k - 1)  # one RIOS cell: 2k faces, k-1 diagonals each
    assert set(layer_seg[top.edges_faces[sec, 0]].tolist()) == {1}
    sheet = part_sheet(part)
    drawn = sheet.crease_edge[np.isin(sheet.crease_class, [SECONDARY_MOUNTAIN, SECONDARY_VALLEY])]
    assert sorted(drawn.tolist()) == sec.tolist()


def test_flip_gives_two_parts_whose_numbered_corners_are_glued(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = "RIOS-4:1:right,IOS-4:2:left"
    code, err = run(["pattern", "--segments", spec, "-o", str(tmp_path / "t.svg")], capsys)
    assert code == 0 and err.count("wrote") == 2
    for n in (1, 2):
        assert "glue the top polygon of part 1" in (tmp_path / f"t-part{n}.svg").read_text()
    assert run(["pattern", "--segments", spec, "--z", "0.3", "-o", str(tmp_path / "t.fold")], capsys)[0] == 0
    doc = json.loads((tmp_path / "t-part2.fold").read_text())
    assert "glue the top polygon of part 1" in doc["frame_description"]
    # corner number n of part 1 and of part 2 fold to one point of the spring at z~ = 0
    spring = SpringDesign.from_spec(spec)
    parts = pattern_parts(spring)
    tops = [p.topology for p in parts]
    xyz = fold_segments(spring, [0.0]).vertices_coords[0]
    at = []
    for part in parts:
        marks = sorted(part.corner_marks, key=lambda m: m[1])
        local = part.pattern.vertices_folded[[v for v, _ in marks]]
        at.append(xyz[_global_ids(local, part.index, tops)])
    assert len(at[0]) == 2 * spring.k
    assert np.max(np.linalg.norm(at[0] - at[1], axis=1)) < 1e-9


def test_bad_segment_spec_exits_2_with_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, err = run(["pattern", "--segments", "IOS-4:2,IOS-6:2", "-o", str(tmp_path / "x.svg")], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "IOS-6" in err
    assert not list(tmp_path.iterdir())
