"""Crease patterns of a segmented spring: one set of ribbons per chirality run, with joining instructions.

Nothing here re-derives geometry. A *part* is a run of consecutive segments of one chirality
(:meth:`~origami_spring.geometry.segments.SpringDesign.runs`); its ribbons are continuous across its
segments and its sheet is :func:`~origami_spring.geometry.pattern.flat_pattern` of the run's total
cells laid out on :func:`~origami_spring.geometry.segmented.run_topology` (secondary creases only in
the faces of RIOS segments; edge e of part r is edge ``e + edge_offset`` of
:func:`~origami_spring.geometry.segmented.fold_segments`). A left-handed part is the mirror image of
the right-handed sheet (every ribbon reflected about its own long axis; mountain and valley, as
seen from the printed side, are kept, because the folded left part is the mirror image of the
right one).

Where the chirality flips, the top end polygon of the lower part and the base polygon of the
upper part are glued face to face (:class:`~origami_spring.geometry.segmented.Joint`, kind
"glued"). Both polygons get their glued corners numbered 1 ... 2k on the sheet (a corner meets the
corner of the same number), and the caption (SVG/PDF/DXF) and the FOLD ``frame_description``
say which polygon goes on which and which sides touch (from the folded spring at z~ = 0, where the
two polygons coincide).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.export.fold import edge_fold_angles_deg, fold_document, free_state_z
from origami_spring.export.patterns import PatternOptions, write_pattern, write_sheet
from origami_spring.export.sheet import RIBBON_GAP_MM, Label, PatternSheet, pattern_sheet
from origami_spring.geometry.design import Design
from origami_spring.geometry.pattern import FlatPattern, flat_pattern
from origami_spring.geometry.segmented import fold_segments, run_topology
from origami_spring.geometry.segments import SpringDesign
from origami_spring.geometry.topology import Topology
from origami_spring.io import atomic_write_text, check_output_path, json_text

__all__ = ["PatternPart", "part_paths", "part_sheet", "pattern_parts", "write_segments_pattern"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

_SUFFIXES = (".svg", ".dxf", ".pdf", ".fold")


@dataclass(frozen=True)
class PatternPart:
    """One chirality run of a segmented spring, as a sheet of ribbons.

    Attributes
    ----------
    index : int, 0-based part number (bottom first).
    first, stop : int, its segments ``first ... stop-1``.
    spring : SpringDesign, the run alone (one chirality).
    design : Design, the carrier design (k, a, the run's total cells; RIOS when any segment is).
    topology : Topology, :func:`run_topology` of the run.
    pattern : FlatPattern, the sheet (mirrored for a left-handed run).
    edge_offset : int, edge e of this part is edge ``e + edge_offset`` of ``fold_segments(spring)``.
    corner_marks : tuple of (flat vertex id, number) — the numbered glued corners on this sheet.
    notes : tuple of str, caption lines (segments of the part, joining instructions).
    """

    index: int
    first: int
    stop: int
    spring: SpringDesign
    design: Design
    topology: Topology
    pattern: FlatPattern
    edge_offset: int
    corner_marks: tuple[tuple[int, int], ...]
    notes: tuple[str, ...]


def _mirror(pattern: FlatPattern) -> FlatPattern:
    """Reflect every ribbon of ``pattern`` about its own long (horizontal) axis."""
    b = pattern.ribbon_bounds_mm
    xy = pattern.vertices_coords.copy()
    mid = b[pattern.vertices_ribbon, 1] + b[pattern.vertices_ribbon, 3]
    xy[:, 1] = mid - xy[:, 1]
    return replace(pattern, vertices_coords=xy)


def _local_ids(global_ids: IntArray, tops: list[Topology]) -> tuple[IntArray, IntArray]:
    """(run, run-local vertex id) of global vertex ids of ``fold_segments``: the inverse of :func:`_global_ids`."""
    run = np.empty(sum(t.n_vertices for t in tops), dtype=np.int64)
    local = np.empty_like(run)
    for r, t in enumerate(tops):
        ids = np.arange(t.n_vertices, dtype=np.int64)
        g = _global_ids(ids, r, tops)
        run[g], local[g] = r, ids
    return run[global_ids], local[global_ids]


def _side(printed_up: bool, contact_up: bool) -> str:
    return "printed side" if printed_up == contact_up else "back"


def pattern_parts(spring: SpringDesign) -> tuple[PatternPart, ...]:
    """The sheets of ``spring``, one per chirality run, with numbered glue corners and caption lines."""
    runs = spring.runs()
    whole = fold_segments(spring, [0.0])
    xyz0 = whole.vertices_coords[0]
    tops = [run_topology(spring, first, stop)[0] for first, stop in runs]
    subs = [SpringDesign(spring.segments[first:stop], spring.side_mm) for first, stop in runs]
    designs = [
        Design(k=spring.k, side_mm=spring.side_mm, cells=sub.cells, rigidized=top.rigidized)
        for sub, top in zip(subs, tops, strict=True)
    ]
    left = [spring.segments[first].chirality == "left" for first, _ in runs]
    pats = [flat_pattern(design, gap_mm=RIBBON_GAP_MM, top=top) for design, top in zip(designs, tops, strict=True)]
    pats = [_mirror(pat) if mirrored else pat for pat, mirrored in zip(pats, left, strict=True)]
    marks: list[list[tuple[int, int]]] = [[] for _ in runs]
    joins: list[list[str]] = [[] for _ in runs]
    edge_off = np.r_[0, np.cumsum([t.n_edges for t in tops])].astype(np.int64)
    for joint in (j for j in whole.joints if j.kind == "glued"):
        r_lo, loc_lo = _local_ids(joint.vertex_pairs[:, 0], tops)
        r_hi, loc_hi = _local_ids(joint.vertex_pairs[:, 1], tops)
        lo, hi = int(r_lo[0]), int(r_hi[0])
        face_lo, face_hi = tops[lo].n_faces - 1, 0
        up: list[bool] = []
        for r, face in ((lo, face_lo), (hi, face_hi)):
            pat = pats[r]
            ccw = pat.faces_ccw()[face]  # printed side up in the sheet
            # the flat corners' run-local ids, mapped into the whole fold
            local = pat.vertices_folded[ccw]
            gids = _global_ids(local, r, tops)
            p = xyz0[gids]
            area = np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
            up.append(bool(area > 0))
        for number, (a, b) in enumerate(zip(loc_lo, loc_hi, strict=True), start=1):
            fa = _flat_corner(pats[lo], face_lo, int(a))
            fb = _flat_corner(pats[hi], face_hi, int(b))
            marks[lo].append((fa, number))
            marks[hi].append((fb, number))
        rib_lo = int(tops[lo].faces_ribbon[face_lo])
        pol_lo = int(tops[lo].faces_index[face_lo])
        text = (
            f"joint: glue the top polygon of part {lo + 1} (ribbon {rib_lo}, polygon {pol_lo}, right end; "
            f"its {_side(up[0], True)}) face to face onto the base polygon of part {hi + 1} "
            f"(ribbon 0, polygon 0, left end; its {_side(up[1], False)}), turned so that the corners with the "
            f"same number (1 ... {2 * spring.k}) meet"
        )
        joins[lo].append(text)
        joins[hi].append(text)
    parts: list[PatternPart] = []
    for r, (first, stop) in enumerate(runs):
        notes: tuple[str, ...] = ()
        if not spring.is_uniform:
            which = f"segment {stop}" if stop == first + 1 else f"segments {first + 1}-{stop}"
            head = (
                f"part {r + 1} of {len(runs)}: {which} of {spring.spec} (bottom first), "
                f"{spring.segments[first].chirality}-handed; secondary creases only in RIOS segments"
            )
            notes = (head, *joins[r])
        parts.append(
            PatternPart(
                index=r,
                first=first,
                stop=stop,
                spring=subs[r],
                design=designs[r],
                topology=tops[r],
                pattern=pats[r],
                edge_offset=int(edge_off[r]),
                corner_marks=tuple(marks[r]),
                notes=notes,
            )
        )
    return tuple(parts)


def _global_ids(local: IntArray, r: int, tops: list[Topology]) -> IntArray:
    """Global vertex ids in ``fold_segments`` (every run's lattice first, then every run's large-pitch vertices) of
    run ``r``'s local ids."""
    n_lat = np.array([t.n_lattice for t in tops])
    lat_off = np.r_[0, np.cumsum(n_lat)]
    large_off = lat_off[-1] + np.r_[0, np.cumsum([t.n_vertices - t.n_lattice for t in tops])]
    loc = np.asarray(local)
    return np.where(loc < n_lat[r], lat_off[r] + loc, large_off[r] + loc - n_lat[r]).astype(np.int64)


def _flat_corner(pattern: FlatPattern, face: int, local_vertex: int) -> int:
    """Flat vertex id of ``face``'s corner that folds to run-local vertex ``local_vertex``."""
    ids = pattern.faces_vertices[face]
    hit = ids[pattern.vertices_folded[ids] == local_vertex]
    return int(hit[0])


def part_sheet(part: PatternPart, *, ribbon: int | None = None, glue_tab_mm: float | None = None) -> PatternSheet:
    """The drawing of one part: :func:`pattern_sheet` with the caption and the numbered glue corners."""
    sheet = pattern_sheet(part.pattern, ribbon=ribbon, glue_tab_mm=glue_tab_mm, caption=part.notes)
    if not part.corner_marks:
        return sheet
    extra: list[Label] = []
    pat = part.pattern
    for vid, number in part.corner_marks:
        if ribbon is not None and int(pat.vertices_ribbon[vid]) != ribbon:
            continue
        faces = np.flatnonzero(np.any(pat.faces_vertices == vid, axis=1))
        centre = pat.vertices_coords[pat.faces_vertices[faces[0]]].mean(axis=0)
        p = pat.vertices_coords[vid]
        at = p + 0.25 * (centre - p)
        extra.append(Label(float(at[0] - 0.6), float(at[1] - 0.9), str(number), 2.0))
    return replace(sheet, labels=sheet.labels + tuple(extra))


@dataclass(frozen=True)
class _PartFrames:
    """Folded states of one part alone (``fold_segments`` of the run), every segment at one z~."""

    part: PatternPart

    def vertices_coords(self, z: float) -> FloatArray:
        return np.asarray(fold_segments(self.part.spring, [z]).vertices_coords[0])

    def edge_angles_deg(self, z: float) -> FloatArray:
        top = self.part.topology
        _, layer_seg = run_topology(self.part.spring, 0, len(self.part.spring.segments))
        seg = layer_seg[top.edges_faces[:, 0]]
        out = np.zeros(top.n_edges)
        for i in range(len(self.part.spring.segments)):
            sel = seg == i
            out[sel] = edge_fold_angles_deg(top, self.part.spring.design(i), z)[sel]
        return out


def part_paths(path: str | Path, parts: int) -> list[Path]:
    """Output files: ``path`` for one part, ``STEM-partN.SUFFIX`` (N = 1 ...) for several."""
    p = Path(path)
    if parts == 1:
        return [p]
    return [p.with_name(f"{p.stem}-part{n + 1}{p.suffix}") for n in range(parts)]


def write_segments_pattern(
    spring: SpringDesign,
    path: str | Path,
    *,
    paper: str = "a4",
    glue_tab_mm: float | None = None,
    z: float | None = None,
    ribbon: int | None = None,
    frames: tuple[float, ...] | None = None,
    inputs: tuple[str | Path | None, ...] = (),
) -> list[Path]:
    """Write the crease pattern of every part of ``spring``; the suffix picks the format.

    One part (one chirality): one file at ``path``. Several: one file per part
    (:func:`part_paths`), each with the joining instructions. ``z`` / ``frames`` are the FOLD
    folded states (every segment at one z~); None = the free state z~0 of Table S2 for a uniform
    spring, and the first segment's z~0 otherwise. ``inputs``: files no output may replace (a spec file).
    """
    p = check_output_path(path, _SUFFIXES, inputs=inputs)
    PatternOptions(paper=paper)  # the paper name is checked for every format, as for a uniform spring
    if spring.is_uniform:
        return [write_pattern(spring.design(0), p, paper=paper, glue_tab_mm=glue_tab_mm, z=z, ribbon=ribbon,
                              frames=frames)]  # fmt: skip
    parts = pattern_parts(spring)
    paths = [check_output_path(q, _SUFFIXES, inputs=inputs) for q in part_paths(p, len(parts))]
    if ribbon is not None and not 0 <= ribbon < spring.k:
        raise invalid("ribbon", ribbon, f"an integer in [0, {spring.k - 1}]")
    out: list[Path] = []
    for part, q in zip(parts, paths, strict=True):
        if p.suffix.lower() != ".fold":
            out.append(write_sheet(part_sheet(part, ribbon=ribbon, glue_tab_mm=glue_tab_mm), q, paper))
            continue
        doc = fold_document(
            part.design,
            z=free_state_z(spring.design(0)) if z is None else z,
            frames=frames,
            ribbon=ribbon,
            glue_tab_mm=glue_tab_mm,
            pattern=part.pattern,
            folded=_PartFrames(part),
            description=" | ".join(part.notes),
        )
        doc["ospring:segments"] = part.spring.spec
        doc["ospring:part"] = {"index": part.index, "parts": len(parts), "spring": spring.spec}
        topology_ids = doc["ospring:edges_topology_id"]
        doc["ospring:edges_segmented_id"] = [e + part.edge_offset if e >= 0 else -1 for e in topology_ids]
        out.append(atomic_write_text(q, json_text(doc, indent=1) + "\n"))
    return out
