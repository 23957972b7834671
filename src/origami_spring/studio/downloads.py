"""Files of the current design, written by the same writers as the CLI into a private temp folder.

``svg``/``dxf``/``pdf``/``fold``: :func:`~origami_spring.export.patterns.write_pattern` (as
``origami-spring pattern``; the FOLD folded frame at the page's z~); ``glb``/``stl``:
:func:`~origami_spring.export.mesh.write_mesh` of the spring folded to z~ (as ``origami-spring mesh``);
``csv``: the ``origami-spring curve`` table (z~ = 0 ... 0.9, 46 rows, the CLI's default);
``guide``: the folding instructions as one self-contained HTML page (as ``origami-spring
instructions … -o guide.html``; at most the guide's cell limit).
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.folded import fold
from origami_spring.mechanics.columns import curve_columns

__all__ = ["DOWNLOADS", "Download", "download"]

#: z~ of the CSV rows: the CLI's ``curve --z 0:0.9:46``.
CSV_Z = np.linspace(0.0, 0.9, 46)


def _pattern(design: Design, z: float, path: Path) -> None:
    from origami_spring.export.patterns import write_pattern

    write_pattern(design, path, z=z)


def _mesh(design: Design, z: float, path: Path) -> None:
    from origami_spring.export.mesh import write_mesh

    write_mesh(fold(design, z), path)


def _csv(design: Design, z: float, path: Path) -> None:
    from origami_spring.io import atomic_write_text, csv_text

    atomic_write_text(path, csv_text(curve_columns(design, CSV_Z)))


def _guide(design: Design, z: float, path: Path) -> None:
    from origami_spring.export.guide import write_guide

    write_guide(design, path)


@dataclass(frozen=True)
class Download:
    """One downloadable format: file suffix, media type and writer ``(design, z, path)``."""

    suffix: str
    media_type: str
    write: Callable[[Design, float, Path], None]


#: Format name -> how it is written.
DOWNLOADS: dict[str, Download] = {
    "svg": Download(".svg", "image/svg+xml", _pattern),
    "dxf": Download(".dxf", "application/dxf", _pattern),
    "pdf": Download(".pdf", "application/pdf", _pattern),
    "fold": Download(".fold", "application/json", _pattern),
    "glb": Download(".glb", "model/gltf-binary", _mesh),
    "stl": Download(".stl", "model/stl", _mesh),
    "csv": Download(".csv", "text/csv", _csv),
    "guide": Download(".html", "text/html", _guide),
}


def download(design: Design, z: float, fmt: str) -> tuple[bytes, str, str]:
    """``(content, media type, file name)`` of ``design`` at z~ in format ``fmt``.

    The file is written inside a fresh temporary folder that is removed before returning.
    """
    spec = DOWNLOADS.get(fmt)
    if spec is None:
        raise invalid("format", fmt, "one of " + ", ".join(DOWNLOADS))
    name = f"{design.name}_n{design.cells}_z{z:.3f}{spec.suffix}"
    with tempfile.TemporaryDirectory(prefix="origami-studio-") as folder:
        path = Path(folder) / name
        spec.write(design, z, path)
        return path.read_bytes(), spec.media_type, name
