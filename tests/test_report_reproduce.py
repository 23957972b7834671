"""``reproduce`` end to end: the page parses, tables pair paper and computed columns, figures are
valid images, and the CSV numbers are the library's."""

from __future__ import annotations

import csv
import json
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from origami_spring import Design, radius_ratio
from origami_spring.cli import main
from origami_spring.mechanics import force_per_crease_length, preset_params, xi_from_z0
from origami_spring.report import STEPS, ReportTable, ReproduceResult, reproduce
from origami_spring.report.solver_part import run_solver, solver_table
from origami_spring.robots import eject, ejector_spring, paper_pos, transformer_design, transformer_motion

#: Every test here on one xdist worker, so that the module fixture runs once (``--dist loadgroup``);
#: slow (the fixture runs ``reproduce`` with the solver), so scheduled first.
pytestmark = [pytest.mark.xdist_group("report"), pytest.mark.slow]

#: Progress messages of the one ``reproduce`` run of this module.
_SEEN: list[str] = []


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> ReproduceResult:
    """One run for the whole module, with the solver part for RIOS-4 in a worker process (``jobs=2``: it runs
    while the other steps draw; the README test runs ``--no-solver``)."""
    return reproduce(
        tmp_path_factory.mktemp("report"),
        progress=_SEEN.append,
        crawl_cycles=4,
        solver=True,
        solver_types=("RIOS-4",),
        jobs=2,
    )


def test_progress_reports_every_step_in_order(report: ReproduceResult) -> None:
    assert [s for s in _SEEN if s in STEPS] == list(STEPS)
    solver_step = _SEEN.index("structural solver")
    assert solver_step < _SEEN.index("solver segmented springs") < _SEEN.index("solver RIOS-4") < solver_step + 3


def test_the_solver_table_of_the_worker_run_equals_the_serial_run(report: ReproduceResult) -> None:
    serial, _ = run_solver(("RIOS-4",), jobs=1)
    ours, theirs = report.tables["solver_fig2_fig3b"], solver_table(serial)
    assert ours.columns == theirs.columns
    keep = [i for i, c in enumerate(ours.columns) if c != "computed solver time (s)"]
    assert [[r[i] for i in keep] for r in ours.rows] == [[r[i] for i in keep] for r in theirs.rows]
    assert "in 1 worker process" in report.optional["structural solver"]
    assert set(report.solver_seconds) == {"RIOS-4"}


def test_solver_part(report: ReproduceResult) -> None:
    t = report.tables["solver_fig2_fig3b"]
    assert t.column("type") == ["RIOS-4"]
    assert t.column("computed complete") == [True]
    assert (report.out / "figures" / "solver_fig2_twist.png").is_file()
    assert "solver_fig2_fig3b" in report.index_html.read_text(encoding="utf-8")
    assert any(line.startswith("Solver max bar strain") for line in _summary_lines(report))


def test_sliding_part_is_the_stored_study(report: ReproduceResult) -> None:
    from origami_spring.solver.sliding import load_sliding_study

    command, rows = load_sliding_study()
    t = report.tables["solver_sliding"]
    assert t.column("type") == [r.design for r in rows] and {"vertices", "ends"} <= set(t.column("computed tie"))
    assert t.column("computed solver force there (N)") == [r.force_end_N for r in rows]
    assert command in t.notes and "study_sliding.py" in command


def test_solver_segments_part(report: ReproduceResult) -> None:
    t = report.tables["solver_segments"]
    flip = [r for r in t.records() if r["spring"] == "IOS-4:2:right,IOS-4:2:left"]
    assert [r["segment"] for r in flip] == ["1: IOS-4:2:right", "2: IOS-4:2:left", "total"]
    assert all(r["computed complete"] is True for r in flip)
    assert (report.out / "figures" / "solver_segments.png").is_file()


def _summary_lines(report: ReproduceResult) -> list[str]:
    return list(json.loads((report.out / "report.json").read_text(encoding="utf-8"))["summary"])


def _csv(report: ReproduceResult, table_id: str) -> list[dict[str, str]]:
    with open(report.out / "tables" / f"{table_id}.csv", newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


class _Checker(HTMLParser):
    VOID = frozenset({"meta", "img", "br", "hr", "link", "input"})

    def __init__(self) -> None:
        super().__init__()
        self.stack: list[str] = []
        self.tables: list[str] = []
        self.imgs: list[str] = []
        self.errors: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag == "table":
            self.tables.append(a.get("id") or "")
        if tag == "img":
            self.imgs.append(a.get("src") or "")
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag: str) -> None:
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"unbalanced </{tag}> (open: {self.stack[-3:]})")
        else:
            self.stack.pop()


def test_html_parses_and_is_self_contained(report: ReproduceResult) -> None:
    text = report.index_html.read_text(encoding="utf-8")
    p = _Checker()
    p.feed(text)
    assert p.errors == [] and p.stack == []
    assert sorted(p.tables) == sorted(report.tables)
    assert p.imgs and all(s.startswith("data:image/png;base64,") for s in p.imgs)
    assert 'src="http' not in text and "<link" not in text and "<script" not in text
    assert "What this reproduction finds" in text


def test_every_table_has_paper_and_computed_columns(report: ReproduceResult) -> None:
    expected = {
        "table_s1",
        "table_s2",
        "table_s3",
        "fig2_twist",
        "fig_s6_radius",
        "fig_s10_s11_angles",
        "fig3c_force",
        "fig4a_ejection",
        "fig5b_crawler",
        "fig5c_cliff",
        "fig6_transformer",
        "errata",
        "solver_fig2_fig3b",
        "solver_sliding",
        "solver_segments",
    }
    assert set(report.tables) == expected
    for tid in expected:
        header = next(csv.reader(open(report.out / "tables" / f"{tid}.csv", encoding="utf-8")))
        assert any(h.startswith("paper") for h in header), tid
        assert any(h.startswith("computed") for h in header), tid


def test_every_figure_is_a_valid_image(report: ReproduceResult) -> None:
    names = {p.name for p in report.figures}
    for required in (
        "fig2_twist.png",
        "fig_s6_radius.png",
        "fig_s10_omega_b.png",
        "fig_s11_omega2.png",
        "fig3c_force.png",
        "fig4a_ejection.png",
        "fig5b_crawler.png",
        "fig6_transformer.png",
    ):
        assert required in names
    for p in report.figures:
        with Image.open(p) as im:
            im.verify()
        with Image.open(p) as im:
            assert im.format == "PNG" and im.size[0] > 300 and im.size[1] > 200


def test_csv_numbers_match_the_library(report: ReproduceResult) -> None:
    s2 = {(r["type"], r["quantity"]): r for r in _csv(report, "table_s2")}
    for name in ("IOS-4", "RIOS-6", "IOS-8"):
        xf, _ = xi_from_z0(name, float(s2[(name, "z~0")]["paper (Table S2)"]))
        assert float(s2[(name, "ξ_F")]["computed"]) == pytest.approx(xf, rel=1e-10)
    for r in _csv(report, "fig4a_ejection"):
        spring = paper_pos() if r["type"] == "POS" else Design.from_type(r["type"])
        e = eject(ejector_spring(spring))
        assert float(r["computed x/z0 (Eq. 9 as printed)"]) == pytest.approx(e.ratio_eq9, rel=1e-10)
        assert float(r["computed x/z0 (energy balance)"]) == pytest.approx(e.ratio_energy, rel=1e-10)
    s1 = [r for r in _csv(report, "table_s1") if r["quantity"].startswith("r / r0")]
    for r in s1:
        k = int(r["type"].split("-")[1]) // 2
        assert float(r["computed (paper description)"]) == pytest.approx(float(radius_ratio(k, 0.5)[0]), rel=1e-10)
    assert len(s1) == 5  # k = 2 ... 6
    f3 = [r for r in _csv(report, "fig3c_force") if r["type"] == "RIOS-8" and r["paper"].startswith("curve")]
    d = Design.from_type("RIOS-8")
    z = np.array([float(r["z~"]) for r in f3])
    np.testing.assert_allclose(
        [float(r["computed F~ (paper λ)"]) for r in f3], force_per_crease_length(d, preset_params(d), z), rtol=1e-10
    )
    t6 = _csv(report, "fig6_transformer")
    assert float(t6[0]["computed z (a = 10 mm)"]) == pytest.approx(
        transformer_motion(transformer_design(), 0.1).lambda_lf_mm
    )
    assert float(t6[0]["paper z = 96.4 z~ (mm)"]) == 96.4


def test_json_and_timing(report: ReproduceResult) -> None:
    rec = json.loads((report.out / "report.json").read_text(encoding="utf-8"))
    assert set(rec["tables"]) == set(report.tables)
    assert len(rec["summary"]) >= 8
    assert 0 < report.seconds == rec["seconds"]
    assert set(rec["step_seconds"]) == set(STEPS)
    assert rec["solver_seconds"] == report.solver_seconds and rec["solver_workers"] == 1
    assert set(rec["optional"]) == {"3D render", "structural solver"}
    assert not rec["optional"]["structural solver"].startswith("not run")
    assert "issue" not in json.dumps(rec["summary"]) + report.index_html.read_text(encoding="utf-8").lower()


def test_table_requires_paper_and_computed_columns() -> None:
    with pytest.raises(ValueError, match="paper"):
        ReportTable("x", "x", ("a", "computed b"), ((1, 2),))
    with pytest.raises(ValueError, match="row"):
        ReportTable("x", "x", ("paper a", "computed b"), ((1,),))


def test_cli_reproduce_refuses_a_file_as_out(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The success path (exit 0, the page's path printed) runs in tests/test_readme_commands.py."""
    (tmp_path / "f").write_text("x")
    assert main(["reproduce", "--out", str(tmp_path / "f"), "--quiet", "--no-solver"]) == 2
    assert capsys.readouterr().err.startswith("origami-spring: error: invalid --out:")
