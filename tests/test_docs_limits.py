"""docs/limits.md states the limits the code enforces (the table's values are the constants)."""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import pytest

DOC = Path(__file__).parents[1] / "docs" / "limits.md"


def _rows() -> list[tuple[str, str]]:
    rows = []
    for line in DOC.read_text(encoding="utf-8").splitlines():
        m = re.match(r"^\| [^|]+ \| ([^|]+) \| `([a-z_.]+)\.([A-Z_]+)` \|", line)
        if m:
            rows.append((m.group(1).strip(), f"{m.group(2)}.{m.group(3)}"))
    return rows


def test_the_table_lists_the_main_limits() -> None:
    names = {name for _, name in _rows()}
    assert len(names) >= 30
    assert {"geometry.design.MAX_SIDES", "mechanics.fit.MAX_FIT_POINTS", "studio.params.MAX_RUN_STEPS"} <= names


@pytest.mark.parametrize(("stated", "name"), _rows())
def test_each_stated_limit_is_the_constant(stated: str, name: str) -> None:
    module, attr = name.rsplit(".", 1)
    value = getattr(importlib.import_module(f"origami_spring.{module}"), attr)
    numbers = [float(x) for x in re.findall(r"[0-9]+(?:\.[0-9]+)?", stated)]
    expected = [float(v) for v in value] if isinstance(value, tuple) else [float(value)]
    assert numbers[-len(expected) :] == expected, f"{name} = {value!r}, the table says {stated!r}"
