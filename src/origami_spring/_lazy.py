"""Public names of a package that load their module on first use (PEP 562).

A package lists, per defining module, the names it re-exports (``"name"``, or ``"alias=name"`` for an old
name kept as an alias); :func:`lazy_exports` gives it the module ``__getattr__`` and ``__dir__`` that import a
module when one of its names is first read and cache the value in the package's namespace. Type checkers
read the same names from the package's ``if TYPE_CHECKING:`` imports.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any


def lazy_exports(
    package: str, namespace: dict[str, Any], modules: dict[str, str]
) -> tuple[list[str], Callable[[str], Any], Callable[[], list[str]]]:
    """``(__all__, __getattr__, __dir__)`` of ``package`` (its ``globals()`` is ``namespace``) from ``modules``:
    defining module -> space-separated names (``alias=name`` for an alias)."""
    table: dict[str, tuple[str, str]] = {}
    for module, names in modules.items():
        for entry in names.split():
            alias, _, name = entry.partition("=")
            table[alias] = (module, name or alias)
    public = sorted(table)

    def __getattr__(name: str) -> Any:
        where = table.get(name)
        if where is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(where[0]), where[1])
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        dunders = (n for n in namespace if n.startswith("__") and n.endswith("__"))
        return sorted({*public, *dunders})

    return public, __getattr__, __dir__
