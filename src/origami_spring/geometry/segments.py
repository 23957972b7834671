"""A programmable spring: an ordered list of segments of one polygon family, glued end to end.

The paper closes by proposing to "combine IOSs and RIOSs" to break the symmetric stretch-twist
coupling, and its transformer is two IOS-4 of opposite chirality glued together (Fig. 6). A
:class:`SpringDesign` is that idea in general: every segment shares the polygon (2k sides) and the
size (side a), and has its own number of cells, chirality and rigidization (IOS or RIOS). A uniform
spring is the one-segment, right-handed case.

Chirality: ``right`` is the lattice of :func:`~origami_spring.geometry.folded.fold` (layers turn
counter-clockwise seen from +z as they rise, positive twist); ``left`` is its mirror image, whose
twist has the opposite sign.

Two ways to write a spring:

* spec string (``--segments``): ``"IOS-4:4:right,IOS-4:4:left"`` or ``"RIOS-6:2,IOS-6:4,RIOS-6:2"``,
  each item ``TYPE:CELLS[:CHIRALITY]`` (chirality ``right`` by default);
* TOML file (``--spec spring.toml``)::

      r0_mm = 10.0          # or side_mm = ...; neither: r0 = 10 mm
      [[segment]]
      type = "IOS-4"
      cells = 4
      chirality = "right"   # optional
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design, parse_type, type_name

__all__ = [
    "CHIRALITIES",
    "MAX_SEGMENTS",
    "MAX_SPEC_BYTES",
    "MAX_TOTAL_CELLS",
    "Chirality",
    "SegmentSpec",
    "SpringDesign",
    "load_spec",
    "parse_segments",
    "spring_from_spec_text",
]

Chirality = Literal["right", "left"]
CHIRALITIES: tuple[Chirality, ...] = ("right", "left")

#: Largest number of segments. The series solve costs one bracketed solve per distinct segment type
#: (at most 2 per polygon: IOS and RIOS), so the limit guards the per-segment folding and the record
#: size, not the solve: 256 segments of one cell fold in well under a second.
MAX_SEGMENTS: int = 256
#: Largest total number of cells, the same bound as ``--cells`` (memory of the folded lattice).
MAX_TOTAL_CELLS: int = 10_000
#: Largest spec string or TOML file accepted, bytes (a 256-segment spec is under 8 kB).
MAX_SPEC_BYTES: int = 65_536

_ITEM_HELP = "TYPE:CELLS[:CHIRALITY] items separated by commas, e.g. IOS-4:4:right,IOS-4:4:left"


def _check_chirality(value: object, name: str) -> Chirality:
    for c in CHIRALITIES:
        if value == c:
            return c
    raise invalid(name, value, "right or left")


@dataclass(frozen=True)
class SegmentSpec:
    """One segment of a spring.

    Attributes
    ----------
    k : int, ribbons (polygon sides 2k), shared by every segment of a spring.
    cells : int, unit cells n of this segment (>= 1).
    rigidized : bool, True for RIOS (secondary creases in this segment only).
    chirality : "right" (the lattice of ``fold``, positive twist) or "left" (its mirror image).
    """

    k: int
    cells: int
    rigidized: bool = False
    chirality: Chirality = "right"

    def __post_init__(self) -> None:
        if isinstance(self.k, bool) or not isinstance(self.k, int) or self.k < 2:
            raise invalid("k", self.k, "an integer >= 2 (polygon sides 2k >= 4)")
        if isinstance(self.cells, bool) or not isinstance(self.cells, int) or not 1 <= self.cells <= MAX_TOTAL_CELLS:
            raise invalid("cells", self.cells, f"an integer in [1, {MAX_TOTAL_CELLS}]")
        _check_chirality(self.chirality, "chirality")

    @property
    def name(self) -> str:
        """Type name, e.g. ``"RIOS-6"``."""
        return type_name(self.k, self.rigidized)

    @property
    def sign(self) -> int:
        """+1 for right, -1 for left: the sign of this segment's twist."""
        return 1 if self.chirality == "right" else -1

    @property
    def spec(self) -> str:
        """``TYPE:CELLS:CHIRALITY``."""
        return f"{self.name}:{self.cells}:{self.chirality}"


@dataclass(frozen=True)
class SpringDesign:
    """A spring made of segments glued end to end (bottom segment first).

    Attributes
    ----------
    segments : tuple of SegmentSpec, at least one, all of the same polygon (k).
    side_mm : float, polygon side a shared by every segment, mm.
    """

    segments: tuple[SegmentSpec, ...]
    side_mm: float

    def __post_init__(self) -> None:
        segs = self.segments
        if not isinstance(segs, tuple) or not segs:
            raise invalid("segments", segs, "a non-empty list of segments")
        if len(segs) > MAX_SEGMENTS:
            raise invalid("segments", f"{len(segs)} segments", f"at most {MAX_SEGMENTS}")
        _check_joinable(segs, "segments", ", ".join(s.name for s in segs))
        # every size check of Design applies (positive, finite)
        Design(k=segs[0].k, side_mm=self.side_mm)

    @classmethod
    def uniform(cls, design: Design) -> SpringDesign:
        """The one-segment, right-handed spring of a uniform design."""
        return cls((SegmentSpec(design.k, design.cells, design.rigidized, "right"),), design.side_mm)

    @classmethod
    def from_spec(cls, text: str, *, r0_mm: float | None = None, side_mm: float | None = None) -> SpringDesign:
        """Parse a spec string (:func:`parse_segments`) with one size (default r0 = 10 mm)."""
        segs = parse_segments(text)
        size = Design.from_type(segs[0].name, r0_mm=r0_mm, side_mm=side_mm)
        return cls(segs, size.side_mm)

    @property
    def k(self) -> int:
        """Ribbons (polygon sides 2k)."""
        return self.segments[0].k

    @property
    def cells(self) -> int:
        """Total number of unit cells."""
        return sum(s.cells for s in self.segments)

    @property
    def spec(self) -> str:
        """Canonical spec string, ``TYPE:CELLS:CHIRALITY`` items joined by commas."""
        return ",".join(s.spec for s in self.segments)

    @property
    def name(self) -> str:
        """The type name for a uniform spring, the canonical spec string otherwise."""
        return self.segments[0].name if self.is_uniform else self.spec

    @property
    def is_uniform(self) -> bool:
        """True for one right-handed segment (the spring ``Design`` describes on its own)."""
        return len(self.segments) == 1 and self.segments[0].chirality == "right"

    @property
    def r0_mm(self) -> float:
        """Circumradius r0 = a / (2 sin(pi/2k)), mm."""
        return self.side_mm / (2.0 * math.sin(math.pi / (2 * self.k)))

    def design(self, i: int) -> Design:
        """The uniform :class:`Design` of segment ``i`` (its own cells and rigidization)."""
        s = self.segments[i]
        return Design(k=s.k, side_mm=self.side_mm, cells=s.cells, rigidized=s.rigidized)

    def designs(self) -> tuple[Design, ...]:
        """One :class:`Design` per segment, bottom first."""
        return tuple(self.design(i) for i in range(len(self.segments)))

    def runs(self) -> list[tuple[int, int]]:
        """Maximal runs of consecutive segments of one chirality, as ``(first, stop)`` index ranges.

        A ribbon is continuous through a run; where the chirality flips the ribbons end and the
        two end polygons are glued face to face.
        """
        out: list[tuple[int, int]] = []
        start = 0
        for i in range(1, len(self.segments) + 1):
            if i == len(self.segments) or self.segments[i].chirality != self.segments[start].chirality:
                out.append((start, i))
                start = i
        return out


def _parse_item(item: str, index: int) -> SegmentSpec:
    parts = [p.strip() for p in item.split(":")]
    where = f"segment {index + 1} ({item.strip()!r})"
    if len(parts) not in (2, 3) or not parts[0]:
        raise invalid("--segments", item.strip(), _ITEM_HELP)
    try:
        k, rigid = parse_type(parts[0])
    except ValueError:
        raise invalid(
            "--segments", item.strip(), f"{where}: a type like IOS-4, RIOS-6 (polygon sides even, >= 4)"
        ) from None
    try:
        cells = int(parts[1])
    except ValueError:
        raise invalid("--segments", item.strip(), f"{where}: CELLS an integer in [1, {MAX_TOTAL_CELLS}]") from None
    if not 1 <= cells <= MAX_TOTAL_CELLS:
        raise invalid("--segments", item.strip(), f"{where}: CELLS an integer in [1, {MAX_TOTAL_CELLS}]")
    chir = parts[2].lower() if len(parts) == 3 else "right"
    if chir not in CHIRALITIES:
        raise invalid("--segments", item.strip(), f"{where}: CHIRALITY right or left")
    return SegmentSpec(k, cells, rigid, _check_chirality(chir, "chirality"))


def parse_segments(text: str) -> tuple[SegmentSpec, ...]:
    """Parse ``"TYPE:CELLS[:CHIRALITY],..."`` into segments (validated: one polygon, limits)."""
    if not isinstance(text, str):
        raise invalid("--segments", text, _ITEM_HELP)
    if len(text.encode()) > MAX_SPEC_BYTES:
        raise invalid("--segments", f"{len(text)} characters", f"a spec of at most {MAX_SPEC_BYTES} bytes")
    items = [t for t in text.split(",")]
    if not text.strip() or all(not t.strip() for t in items):
        raise invalid("--segments", text, "a non-empty list: " + _ITEM_HELP)
    if any(not t.strip() for t in items):
        raise invalid("--segments", text, "no empty items: " + _ITEM_HELP)
    if len(items) > MAX_SEGMENTS:
        raise invalid("--segments", f"{len(items)} segments", f"at most {MAX_SEGMENTS}")
    segs = tuple(_parse_item(t, i) for i, t in enumerate(items))
    _check_joinable(segs, "--segments", text)
    return segs


def _check_joinable(segs: tuple[SegmentSpec, ...], name: str, shown: str) -> None:
    """One polygon (the segments share the joints) and at most :data:`MAX_TOTAL_CELLS` cells in all."""
    if len({s.k for s in segs}) > 1:
        raise invalid(name, shown, "segments of one polygon (all -4, all -6, ...): they share the joints")
    total = sum(s.cells for s in segs)
    if total > MAX_TOTAL_CELLS:
        raise invalid(name, f"{total} cells in all", f"at most {MAX_TOTAL_CELLS} cells in all")


def _number(doc: dict[str, Any], key: str, where: str) -> float | None:
    if key not in doc:
        return None
    v = doc[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise invalid(f"{where}: {key}", v, "a positive number of mm")
    return float(v)


def spring_from_spec_text(text: str, where: str = "spec") -> SpringDesign:
    """Parse the TOML spec format (module docstring); ``where`` names the source in errors."""
    if len(text.encode()) > MAX_SPEC_BYTES:
        raise invalid(where, f"{len(text.encode())} bytes", f"a spec file of at most {MAX_SPEC_BYTES} bytes")
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise invalid(where, str(exc), "a TOML file with [[segment]] tables (type, cells, chirality)") from None
    allowed_top = {"r0_mm", "side_mm", "segment"}
    extra = sorted(set(doc) - allowed_top)
    if extra:
        raise invalid(f"{where}: key", extra[0], "one of r0_mm, side_mm, [[segment]]")
    raw = doc.get("segment")
    if not isinstance(raw, list) or not raw:
        raise invalid(f"{where}: segment", raw, "one or more [[segment]] tables")
    if len(raw) > MAX_SEGMENTS:
        raise invalid(f"{where}: segment", f"{len(raw)} segments", f"at most {MAX_SEGMENTS}")
    items: list[str] = []
    for i, seg in enumerate(raw):
        name = f"{where}: segment {i + 1}"
        if not isinstance(seg, dict):
            raise invalid(name, seg, "a table with type, cells and optional chirality")
        extra = sorted(set(seg) - {"type", "cells", "chirality"})
        if extra:
            raise invalid(f"{name}: key", extra[0], "type, cells or chirality")
        t, c, ch = seg.get("type"), seg.get("cells"), seg.get("chirality", "right")
        if not isinstance(t, str):
            raise invalid(f"{name}: type", t, "a type name like IOS-4 or RIOS-6")
        if isinstance(c, bool) or not isinstance(c, int):
            raise invalid(f"{name}: cells", c, f"an integer in [1, {MAX_TOTAL_CELLS}]")
        if not isinstance(ch, str):
            raise invalid(f"{name}: chirality", ch, "right or left")
        items.append(f"{t}:{c}:{ch}")
    segs = parse_segments(",".join(items))
    r0, side = _number(doc, "r0_mm", where), _number(doc, "side_mm", where)
    size = Design.from_type(segs[0].name, r0_mm=r0, side_mm=side)
    return SpringDesign(segs, size.side_mm)


def load_spec(path: str | Path) -> SpringDesign:
    """Read a TOML spec file (module docstring). The file is only read."""
    p = Path(path)
    if not p.is_file():
        raise invalid("--spec", str(path), "an existing TOML file")
    if p.stat().st_size > MAX_SPEC_BYTES:
        raise invalid("--spec", str(path), f"a spec file of at most {MAX_SPEC_BYTES} bytes")
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise invalid("--spec", str(path), "a UTF-8 TOML file") from None
    return spring_from_spec_text(text, f"--spec {p.name}")
