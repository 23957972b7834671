"""FOLD in: read back toolkit files (design recovered) and foreign files; one-line errors for malformed ones."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from origami_spring import Design, InvalidParameterError
from origami_spring.cli import main
from origami_spring.export.fold import write_fold
from origami_spring.export.fold_reader import read_fold, resolve_frame


def test_toolkit_file_recovers_its_design(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    d = Design.from_type("RIOS-6", r0_mm=12.0, cells=3)
    path = write_fold(d, tmp_path / "s.fold", frames=[0.2, 0.6])
    s = read_fold(path)
    assert s.design == d
    assert (s.n_faces, s.dimension) == (2 * d.k * d.cells, 2)
    assert s.assignments["V"] + s.assignments["M"] == d.k * (2 * d.cells - 1) + 2 * d.k * d.cells
    assert [c for c in s.frame_classes].count(["foldedForm"]) == 2
    assert all(c.ok for c in s.checks), [c for c in s.checks if not c.ok]
    assert main(["inspect", str(path)]) == 0
    out = capsys.readouterr().out
    assert "RIOS-6" in out and "[NO]" not in out


def test_foreign_file_is_reported_with_what_a_simulator_misses(tmp_path: Path) -> None:
    doc = {
        "file_spec": 1.1,
        "vertices_coords": [[0, 0], [1, 0], [1, 1], [0, 1]],
        "edges_vertices": [[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]],
        "edges_assignment": ["B", "B", "B", "B", "v"],
        "faces_vertices": [[0, 1, 2], [0, 3, 2]],
        "file_frames": [{"frame_parent": 0, "frame_inherit": True, "vertices_coords": [[0, 0, 0]] * 4}],
    }
    path = tmp_path / "foreign.fold"
    path.write_text(json.dumps(doc))
    s = read_fold(path)
    assert s.design is None and s.n_edges == 5 and s.assignments == {"B": 4, "v": 1}
    failed = {c.name for c in s.checks if not c.ok}
    assert failed == {"assignments upper case, no J", "edges_foldAngle", "faces counter-clockwise"}
    frame = resolve_frame(s.document, 1)
    assert frame["edges_vertices"] == doc["edges_vertices"] and len(frame["vertices_coords"][0]) == 3


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("{", "valid JSON"),
        ("[1, 2]", "JSON object"),
        ('{"vertices_coords": [[0, 0]]}', "edges_vertices missing"),
        ('{"vertices_coords": [[0, 0], [1, 0]], "edges_vertices": [[0, 2]]}', "outside"),
        ('{"vertices_coords": [[0, "x"]], "edges_vertices": []}', "numbers"),
        ('{"vertices_coords": [[0, 0], [1, 0]], "edges_vertices": [[0, 1]], "edges_assignment": []}', "one entry"),
        (
            '{"vertices_coords": [[0, 0], [1, 0]], "edges_vertices": [[0, 1]],'
            ' "file_frames": [{"frame_inherit": true, "frame_parent": 1}]}',
            "loops",
        ),
    ],
)
def test_malformed_files_give_one_line_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, match: str
) -> None:
    path = tmp_path / "bad.fold"
    path.write_text(text)
    with pytest.raises(InvalidParameterError, match=match):
        read_fold(path)
    assert main(["inspect", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("origami-spring: error: invalid file")
