"""The report's table type: named columns, paper and computed side by side, CSV and HTML views."""

from __future__ import annotations

import csv
import html
import io
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["Cell", "ReportTable", "finite", "format_cell", "number"]

#: One table cell: a number, a text, or None (nothing printed / not applicable).
Cell = float | int | str | bool | None


def number(v: Cell) -> float:
    """A numeric cell as a float (a text, a bool or an empty cell is an error: the table is not what was read)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise TypeError(f"expected a number in the report table, got {v!r}")
    return float(v)


def finite(v: float) -> float | None:
    """A float cell, or None (an empty cell) where ``v`` is NaN or infinite."""
    return float(v) if math.isfinite(v) else None


def format_cell(v: Cell, digits: int = 5) -> str:
    """Human-readable cell for the HTML page (CSV keeps full precision)."""
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return "NaN" if math.isnan(v) else "0" if abs(v) < 1e-12 else f"{v:.{digits}g}"
    return str(v)


@dataclass(frozen=True)
class ReportTable:
    """One table of the report.

    Attributes
    ----------
    id : file stem (``table_s2``); the CSV is ``tables/<id>.csv``.
    title : heading.
    columns : column names; paper values sit in columns named ``paper ...``, ours in ``computed ...``.
    rows : tuple of rows, each a tuple of :data:`Cell` (same length as ``columns``).
    notes : caption text (sources, errata references).
    """

    id: str
    title: str
    columns: tuple[str, ...]
    rows: tuple[tuple[Cell, ...], ...]
    notes: str = ""

    def __post_init__(self) -> None:
        for r in self.rows:
            if len(r) != len(self.columns):
                raise ValueError(f"table {self.id}: row of {len(r)} cells for {len(self.columns)} columns")
        if not all(any(c.startswith(kind) for c in self.columns) for kind in ("paper", "computed")):
            raise ValueError(f"table {self.id}: needs a 'paper ...' and a 'computed ...' column")

    @classmethod
    def from_records(
        cls,
        id: str,
        title: str,
        records: Sequence[Mapping[str, Cell]],
        notes: str = "",
        columns: Sequence[str] | None = None,
    ) -> ReportTable:
        """A table of rows given as column name -> cell mappings, the columns in the first row's order, or
        ``columns`` (which an empty table needs to keep its header)."""
        columns = tuple(columns) if columns is not None else (tuple(records[0]) if records else ())
        for r in records:
            if tuple(r) != columns:
                raise ValueError(f"table {id}: row with columns {tuple(r)} for {columns}")
        return cls(id, title, columns, tuple(tuple(r.values()) for r in records), notes)

    def column(self, name: str) -> list[Cell]:
        """All cells of one column."""
        i = self.columns.index(name)
        return [r[i] for r in self.rows]

    def records(self) -> list[dict[str, Cell]]:
        """The rows as column name -> cell mappings (cells are read by name, never by position)."""
        return [dict(zip(self.columns, r, strict=True)) for r in self.rows]

    def to_csv(self) -> str:
        """CSV text; floats with 12 significant digits, None as an empty field."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(self.columns)
        for r in self.rows:
            w.writerow(["" if v is None else (f"{v:.12g}" if isinstance(v, float) else v) for v in r])
        return buf.getvalue()

    def to_record(self) -> dict[str, Any]:
        """JSON-ready dict (NaN written as None)."""
        rows = [[None if isinstance(v, float) and math.isnan(v) else v for v in r] for r in self.rows]
        return {"id": self.id, "title": self.title, "notes": self.notes, "columns": list(self.columns), "rows": rows}

    def to_html(self) -> str:
        """An HTML ``<table>`` with paper columns and computed columns marked by class."""
        head = "".join(
            f'<th class="{"paper" if c.startswith("paper") else ("computed" if c.startswith("computed") else "")}">'
            f"{html.escape(c)}</th>"
            for c in self.columns
        )
        body = "".join(
            "<tr>" + "".join(f"<td>{html.escape(format_cell(v))}</td>" for v in r) + "</tr>" for r in self.rows
        )
        return (
            f'<table id="{html.escape(self.id)}"><caption>{html.escape(self.title)}</caption>'
            f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"
            + (f'<p class="note">{html.escape(self.notes)}</p>' if self.notes else "")
        )
