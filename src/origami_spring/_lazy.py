"""Public names of a package that load their module on first use (PEP 562).

A package lists, per defining module, the names it re-exports (``"name"``, or ``"alias=name"`` for an old
name kept as an alias); :func:`lazy_exports` gives it the module ``__getattr__`` and ``__dir__`` that import a
module when one of its names is first read and cache the value in the package's namespace. Type checkers
read the same names from the package's ``if TYPE_CHECKING:`` imports.

A public name may also be a submodule's name (``origami_spring.solver.supports`` defines ``supports``): importing
the submodule would bind the module over the name, so the package ignores that binding (:class:`_Package`) and
the name stays the function, as in an eager ``__init__``; the submodule is in ``sys.modules`` as usual.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable
from types import ModuleType
from typing import Any


class _Package(ModuleType):
    """A package with lazy exports: the import system's binding of a submodule whose name is an export is dropped."""

    def __setattr__(self, name: str, value: Any) -> None:
        table = self.__dict__.get("_lazy_table", {})
        if name in table and isinstance(value, ModuleType) and value.__name__ == f"{self.__name__}.{name}":
            return
        super().__setattr__(name, value)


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
    namespace["_lazy_table"] = table
    sys.modules[package].__class__ = _Package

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
