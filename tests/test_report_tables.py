"""Report tables: paper values pinned with their source, errata evidence, table contract."""

from __future__ import annotations

import math

import pytest

from origami_spring import Design
from origami_spring.report.errata import errata_table, facet_flatness_deviation
from origami_spring.report.geometry_tables import table_s1
from origami_spring.report.mechanics_tables import table_s2, table_s3
from origami_spring.report.robot_tables import ejection_table, transformer_table
from origami_spring.robots import ejection_ranking


def _cell(t, quantity: str, typ: str, col: str):  # type: ignore[no-untyped-def]
    i = t.columns.index(col)
    return next(r[i] for r in t.rows if r[0] == quantity and r[1] == typ)


def test_table_s1_misprints_ERRATA_2_3() -> None:
    t = table_s1()
    assert _cell(t, "Q = cos β at z~ = 0", "IOS-4", "paper (Table S1 as printed)") == pytest.approx(2 / 3)
    assert _cell(t, "Q = cos β at z~ = 0", "IOS-4", "paper (corrected, ERRATA 2-3)") == pytest.approx(0, abs=1e-12)
    assert _cell(t, "P = cos α at z~ = 0", "IOS-6", "paper (Table S1 as printed)") == pytest.approx(-5)
    assert _cell(t, "P = cos α at z~ = 0", "IOS-6", "computed (paper description)") == pytest.approx(0.5)
    assert math.isnan(_cell(t, "θ~ at z~ = 0.5 (rad/cell)", "IOS-6", "paper (Table S1 as printed)"))
    assert _cell(t, "λ", "IOS-8", "paper (Table S1 as printed)") == 1.007
    assert _cell(t, "λ", "IOS-10", "paper (Table S1 as printed)") is None  # ours: k = 5
    assert {r[1] for r in t.rows} == {"IOS-4", "IOS-6", "IOS-8", "IOS-10", "IOS-12"}


def test_table_s2_xi_TableS2_ERRATA_10() -> None:
    t = table_s2()
    assert _cell(t, "ξ_F", "IOS-4", "paper (Table S2)") == -2.031
    assert _cell(t, "ξ_F", "IOS-4", "computed") == pytest.approx(-2.031, abs=0.002)
    assert abs(_cell(t, "ξ_F", "RIOS-6", "computed − paper")) > 0.002


def test_table_s3_masses_TableS3() -> None:
    t = table_s3()
    rows = {r[0]: r for r in t.rows}
    assert rows["IOS-6"][1] == 0.795 and rows["POS"][1] == 0.198
    assert rows["IOS-6"][2] == pytest.approx(Design.from_type("IOS-6").mass_g)
    assert abs(rows["IOS-8"][3]) < 0.05


def test_errata_evidence() -> None:
    rows = {str(r[0]).split()[0]: r for r in errata_table(ejection_ranking()).rows}
    assert set(rows) == {str(i) for i in range(1, 14)}
    assert "96.40 mm" in rows["12"][3] and "136.33 mm" in rows["12"][3]
    assert "first: IOS-8" in rows["13"][3]
    assert "4.0000, 3.0000, 2.6667" in rows["5"][3]
    assert "7 of 9" in rows["10"][3]


@pytest.mark.parametrize(("name", "expected"), [("IOS-4", 0.022), ("IOS-6", 0.131), ("IOS-8", 0.207)])
def test_facet_flatness_ERRATA_7(name: str, expected: float) -> None:
    assert facet_flatness_deviation(Design.from_type(name), 0.5) == pytest.approx(expected, abs=0.002)


def test_robot_tables_paper_columns() -> None:
    t = ejection_table(ejection_ranking())
    assert t.column("paper (Fig. 4a, text)")[[r[0] for r in t.rows].index("RIOS-4")].startswith("best")
    tr = transformer_table()
    assert tr.rows[0][2] == 96.4 and tr.rows[0][4] == pytest.approx(96.4)
