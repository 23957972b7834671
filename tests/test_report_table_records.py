"""``ReportTable.from_records``: rows given by column name build the same table as rows by position."""

from __future__ import annotations

import math

import pytest

from origami_spring.report.table import ReportTable, finite


def test_records_build_the_positional_table() -> None:
    rows = [{"type": "IOS-4", "paper x": 1.0, "computed x": 2.5}, {"type": "RIOS-4", "paper x": None, "computed x": 3}]
    t = ReportTable.from_records("t", "title", rows, "notes")
    assert t == ReportTable(
        "t", "title", ("type", "paper x", "computed x"), (("IOS-4", 1.0, 2.5), ("RIOS-4", None, 3)), "notes"
    )
    assert t.records() == rows


def test_records_with_other_columns_are_refused() -> None:
    rows = [{"paper x": 1.0, "computed x": 2.0}, {"computed x": 2.0, "paper x": 1.0}]  # same keys, other order
    with pytest.raises(ValueError, match="columns"):
        ReportTable.from_records("t", "title", rows)


def test_finite_cells() -> None:
    assert finite(1.5) == 1.5 and finite(math.nan) is None and finite(-math.inf) is None


def test_an_empty_table_keeps_the_columns_it_is_given() -> None:
    t = ReportTable.from_records("t", "title", [], columns=("type", "paper x", "computed x"))
    assert t.columns == ("type", "paper x", "computed x") and t.rows == ()
    assert t.to_csv() == "type,paper x,computed x\n"
    with pytest.raises(ValueError, match="paper"):  # without them the empty table has no header
        ReportTable.from_records("t", "title", [])
