"""FOLD 1.2 export: the crease pattern of every ribbon, each ribbon alone, and the folded form.

Layout of the file (built for Origami Simulator, whose importer reads only the top level):

* top level: the complete crease pattern of the ribbons asked for (all by default), laid out side
  by side as :func:`~origami_spring.geometry.pattern.flat_pattern` places them, 2D coordinates in mm, with
  ``vertices_coords, edges_vertices, edges_assignment, edges_foldAngle, faces_vertices`` (faces
  counter-clockwise) and ``vertices_vertices, vertices_edges`` (counter-clockwise round each
  vertex, so that ``C`` edges could be added and imported);
* ``file_frames``: one ``creasePattern`` frame per ribbon alone, then one ``foldedForm`` frame
  per z~ of the stretch (``frames``; one at z~ by default), each with ``frame_parent: 0`` (the top
  level) and ``frame_inherit: true`` (FOLD 1.2): it restates only ``vertices_coords`` (the 3D
  coordinates of :func:`~origami_spring.geometry.folded.fold`; vertex v of the sheet sits at its
  folded vertex) and ``edges_foldAngle``, and inherits the vertices' order, edges, assignments and
  faces of the sheet, so a viewer can play the stretch frame by frame.

Assignments are upper case M, V, B (F is not needed; no J, no C). ``edges_foldAngle`` is in
DEGREES (the only place degrees appear) with the FOLD sign convention: valley positive, mountain
negative, 0 for boundary edges. Its magnitude is the fold angle at z~ from the 3D model: primary
creases ``180 - omega1_dihedral``, secondary creases ``omega2_dihedral`` (ERRATA 8; ``folding_angles``),
a glue-tab fold -180 (flat under the base polygon). The top level's angles are those of the free
state z~0 (Table S2) unless ``z`` is given, so a FOLD simulator folds each ribbon into the
spring's zig-zag; at z~ = 0 the spring is folded flat (primary creases +-180, secondary 0).
Mountain/valley are as seen from the printed side, which faces +z in the sheet frame. Custom data sit under
``ospring:`` keys.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from origami_spring._version import __version__
from origami_spring.errors import invalid
from origami_spring.export.sheet import GlueTabs, check_ribbons, glue_tabs
from origami_spring.geometry.design import Design, check_design
from origami_spring.geometry.folded import fold as fold_spring
from origami_spring.geometry.folded import folding_angles
from origami_spring.geometry.kinematics import check_z
from origami_spring.geometry.pattern import FlatPattern, flat_pattern
from origami_spring.geometry.topology import EDGE_KINDS, PRIMARY, SECONDARY, Topology
from origami_spring.io import atomic_write_text, check_output_path, json_text

__all__ = [
    "FOLD_SPEC",
    "MAX_FOLD_FRAMES",
    "FoldedFrames",
    "edge_fold_angles_deg",
    "fold_document",
    "free_state_z",
    "write_fold",
]

#: FOLD specification version written.
FOLD_SPEC = 1.2
#: Most ``foldedForm`` frames in one file: each costs ~60 bytes per vertex (IOS-8, n = 8: ~40 kB).
MAX_FOLD_FRAMES = 1000

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def _vertex_rings(coords: FloatArray, edges: IntArray) -> tuple[list[list[int]], list[list[int]]]:
    """vertices_vertices and vertices_edges, each vertex's neighbours sorted counter-clockwise."""
    nv = coords.shape[0]
    ends = np.concatenate([edges, edges[:, ::-1]])
    eid = np.r_[np.arange(edges.shape[0]), np.arange(edges.shape[0])]
    d = coords[ends[:, 1]] - coords[ends[:, 0]]
    order = np.lexsort((np.arctan2(d[:, 1], d[:, 0]), ends[:, 0]))
    vv: list[list[int]] = [[] for _ in range(nv)]
    ve: list[list[int]] = [[] for _ in range(nv)]
    for row in order:
        vv[int(ends[row, 0])].append(int(ends[row, 1]))
        ve[int(ends[row, 0])].append(int(eid[row]))
    return vv, ve


def _frame(
    coords: FloatArray, edges: IntArray, assignment: list[str], angles: FloatArray, faces: list[list[int]], title: str
) -> dict[str, Any]:
    """A ``creasePattern`` frame: coordinates (V, 2) mm, fold angles (E,) degrees, with its vertex rings."""
    coords = np.round(coords, 9)  # as written, so the ring order is that of the file's numbers
    vv, ve = _vertex_rings(coords[:, :2], edges)
    return {
        "frame_title": title,
        "frame_classes": ["creasePattern"],
        "frame_attributes": ["2D", "manifold", "orientable", "nonSelfTouching"],
        "frame_unit": "mm",
        "vertices_coords": coords.tolist(),
        "vertices_vertices": vv,
        "vertices_edges": ve,
        "edges_vertices": edges.tolist(),
        "edges_assignment": assignment,
        "edges_foldAngle": [round(float(a), 9) for a in angles],
        "faces_vertices": faces,
    }


def edge_fold_angles_deg(top: Topology, design: Design, z: float) -> FloatArray:
    """(E,) float, degrees, FOLD sign: every edge of ``top`` folded as ``design`` at z~ (ERRATA 8)."""
    ang = folding_angles(design, z)
    primary = 180.0 - math.degrees(float(ang.omega1_dihedral[0]))
    secondary = math.degrees(float(ang.omega2_dihedral[0]))
    mag = np.where(top.edges_kind == PRIMARY, primary, np.where(top.edges_kind == SECONDARY, secondary, 0.0))
    sign = np.where(top.edges_assignment == "V", 1.0, np.where(top.edges_assignment == "M", -1.0, 0.0))
    return np.asarray(mag * sign, dtype=np.float64)


class FoldedFrames(Protocol):
    """The folded states of a sheet: 3D vertex positions (V, 3) mm and edge fold angles (E,) degrees."""

    def vertices_coords(self, z: float) -> FloatArray: ...

    def edge_angles_deg(self, z: float) -> FloatArray: ...


@dataclass(frozen=True)
class _UniformFrames:
    pattern: FlatPattern

    def vertices_coords(self, z: float) -> FloatArray:
        return fold_spring(self.pattern.design, z).vertices_coords[0]

    def edge_angles_deg(self, z: float) -> FloatArray:
        return edge_fold_angles_deg(self.pattern.topology, self.pattern.design, z)


def free_state_z(design: Design) -> float:
    """The free state z~0 of ``design``'s type (Table S2, r0 = 10 mm, n = 8)."""
    from origami_spring.mechanics.params import TABLE_S2

    row = TABLE_S2.get(design.name)
    if row is None:
        raise invalid("z", None, f"a z~ in [0, 1): Table S2 gives the free state only for {', '.join(TABLE_S2)}")
    return float(row.z0)


def _check_frames(frames: tuple[float, ...] | list[float]) -> list[float]:
    values = list(frames)
    if not 1 <= len(values) <= MAX_FOLD_FRAMES:
        raise invalid("frames", len(values), f"between 1 and {MAX_FOLD_FRAMES} values of z~")
    return [float(v) for v in check_z(np.asarray(values, dtype=np.float64), "frames")]


def _tab_coords_3d(pattern: FlatPattern, tabs: GlueTabs, folded_xyz: FloatArray) -> FloatArray:
    """(T, 2, 3) float, mm: tab corners T1, T2 folded 180 deg onto their base facet.

    With P, Q the fold line's folded ends and C the facet's centroid, a point at (s along P->Q,
    d out of the polygon) in the sheet goes to P + s e + d n, e = (Q-P)/|Q-P| and n the unit
    vector from the line towards C, perpendicular to it: the tab lies flat against the facet.
    """
    p = folded_xyz[pattern.vertices_folded[tabs.flat_vertices[:, 0]]]
    q = folded_xyz[pattern.vertices_folded[tabs.flat_vertices[:, 1]]]
    c = folded_xyz[pattern.topology.faces_vertices[tabs.ribbon]].mean(axis=1)  # facet t = i: polygon 0 of ribbon i
    e = (q - p) / np.linalg.norm(q - p, axis=1, keepdims=True)
    w = (c - p) - np.sum((c - p) * e, axis=1, keepdims=True) * e
    n = w / np.linalg.norm(w, axis=1, keepdims=True)
    s, d = tabs.offsets_mm[..., :1], tabs.offsets_mm[..., 1:]
    return np.asarray(p[:, None] + s * e[:, None] + d * n[:, None], dtype=np.float64)


def fold_document(
    design: Design,
    *,
    z: float | None = None,
    frames: tuple[float, ...] | list[float] | None = None,
    ribbon: int | None = None,
    glue_tab_mm: float | None = None,
    gap_mm: float = 5.0,
    pattern: FlatPattern | None = None,
    folded: FoldedFrames | None = None,
    description: str | None = None,
) -> dict[str, Any]:
    """The FOLD 1.2 document (a JSON-ready dict) of ``design``; see the module docstring.

    Parameters
    ----------
    z : extension ratio z~ in [0, 1) of the top level's ``edges_foldAngle`` (and of the one ``foldedForm`` frame
        when ``frames`` is None); None = the free state z~0 (Table S2).
    frames : z~ of each ``foldedForm`` frame (1 ... ``MAX_FOLD_FRAMES`` values in [0, 1)), or None.
    ribbon : export only this ribbon (0-based) at the top level; ``None`` for all.
    glue_tab_mm : glue-tab depth, mm (0 < depth < a/2), or ``None``.
    gap_mm : space between ribbons in the sheet, mm.
    pattern, folded : the sheet and its folded states when they are not ``design``'s own (one part
        of a segmented spring); both or neither. ``z`` is then required.
    description : text stored as the top level's ``frame_description`` (e.g. how parts are joined).
    """
    design = check_design(design)
    if (pattern is None) != (folded is None):
        raise invalid("pattern/folded", "one of them", "both or neither")
    if folded is not None and z is None:
        raise invalid("z", None, "a z~ in [0, 1) for a segmented spring (no single free state)")
    zz = free_state_z(design) if z is None else float(check_z(z, "z")[0])
    frame_z = [zz] if frames is None else _check_frames(frames)
    pattern = flat_pattern(design, gap_mm=gap_mm) if pattern is None else pattern
    folded = _UniformFrames(pattern) if folded is None else folded
    top = pattern.topology
    ribbons = check_ribbons(pattern, ribbon)
    tabs = None if glue_tab_mm is None else glue_tabs(pattern, glue_tab_mm, ribbons)
    # the selected ribbons' flat vertices, edges and faces, renumbered
    vids = np.flatnonzero(np.isin(pattern.vertices_ribbon, ribbons))
    remap = np.full(pattern.vertices_coords.shape[0], -1, dtype=np.int64)
    remap[vids] = np.arange(vids.size)
    xy, v_ribbon, v_folded = pattern.vertices_coords[vids], pattern.vertices_ribbon[vids], pattern.vertices_folded[vids]
    eids = np.flatnonzero(np.isin(top.edges_ribbon, ribbons))
    edges = remap[pattern.edges_vertices[eids]]
    assignment = [str(s) for s in top.edges_assignment[eids]]
    angles = folded.edge_angles_deg(zz)[eids]
    kinds = [EDGE_KINDS[int(c)] for c in top.edges_kind[eids]]
    e_ribbon, topo_id = top.edges_ribbon[eids], eids.copy()
    fids = np.flatnonzero(np.isin(top.faces_ribbon, ribbons))
    faces = remap[pattern.faces_ccw()[fids]].tolist()
    f_ribbon, f_index, f_layer = top.faces_ribbon[fids].tolist(), top.faces_index[fids].tolist(), fids.tolist()
    # each tab: its free fold line becomes a mountain fold; 2 vertices T1 T2, 3 boundary edges, 1 face P T1 T2 Q
    tab_folds = np.zeros(0, dtype=np.int64) if tabs is None else np.searchsorted(eids, tabs.edge)
    if tabs is not None and tabs.ribbon.size:
        n_tabs = tabs.ribbon.size
        t1 = xy.shape[0] + 2 * np.arange(n_tabs)
        p, q = remap[tabs.flat_vertices].T
        xy = np.vstack([xy, tabs.corners_mm[:, 1:3].reshape(-1, 2)])
        v_ribbon = np.r_[v_ribbon, np.repeat(tabs.ribbon, 2)]
        v_folded = np.r_[v_folded, np.full(2 * n_tabs, -1)]
        for at in tab_folds:
            assignment[at], kinds[at] = "M", "glue-fold"
        angles[tab_folds] = -180.0
        edges = np.vstack([edges, np.stack([p, t1, t1, t1 + 1, t1 + 1, q], axis=1).reshape(-1, 2)])
        angles = np.r_[angles, np.zeros(3 * n_tabs)]
        assignment += ["B"] * (3 * n_tabs)
        kinds += ["glue-tab"] * (3 * n_tabs)
        e_ribbon = np.r_[e_ribbon, np.repeat(tabs.ribbon, 3)]
        topo_id = np.r_[topo_id, np.full(3 * n_tabs, -1)]
        faces += np.stack([p, t1, t1 + 1, q], axis=1).tolist()
        f_ribbon += tabs.ribbon.tolist()
        f_index += [-1] * n_tabs
        f_layer += [-1] * n_tabs

    name = f"{design.name} r0={design.r0_mm:.4g} mm n={design.cells}"
    title = f"{name}: crease pattern" + ("" if ribbon is None else f", ribbon {ribbon}")
    top_frame = _frame(xy, edges, assignment, angles, faces, title)
    frame_list: list[dict[str, Any]] = []
    for i in ribbons:
        vsel = np.flatnonzero(v_ribbon == i)
        local = np.full(xy.shape[0], -1, dtype=np.int64)
        local[vsel] = np.arange(vsel.size)
        esel = np.flatnonzero(e_ribbon == i)
        fsel = [n for n, r in enumerate(f_ribbon) if r == i]
        frame = _frame(
            xy[vsel],
            local[edges[esel]],
            [assignment[e] for e in esel],
            angles[esel],
            [[int(local[v]) for v in faces[f]] for f in fsel],
            f"{name}: ribbon {int(i)} alone",
        )
        frame["ospring:ribbon"] = int(i)
        frame["ospring:vertices_parent"] = vsel.tolist()
        frame_list.append(frame)
    sheet_vertices = v_folded[v_folded >= 0]
    for zf in frame_z:
        xyz_f = folded.vertices_coords(zf)
        coords = xyz_f[sheet_vertices]
        ang_f = folded.edge_angles_deg(zf)[eids]
        ang_f[tab_folds] = -180.0
        if tabs is not None and tabs.ribbon.size:
            coords = np.vstack([coords, _tab_coords_3d(pattern, tabs, xyz_f).reshape(-1, 3)])
            ang_f = np.r_[ang_f, np.zeros(edges.shape[0] - eids.size)]
        frame_list.append(
            {
                "frame_title": f"{name}: folded at z~ = {zf:g}",
                "frame_classes": ["foldedForm"],
                "frame_attributes": ["3D", "selfTouching"],
                "frame_parent": 0,
                "frame_inherit": True,
                "vertices_coords": np.round(coords, 9).tolist(),
                "edges_foldAngle": [round(float(a), 9) for a in ang_f],
                "ospring:z": zf,
            }
        )
    design_keys = ("k", "ribbons", "cells", "side_mm", "r0_mm", "rigidized")
    return {
        "file_spec": FOLD_SPEC,
        "file_creator": f"origami-spring {__version__}",
        "file_title": name,
        "file_classes": ["singleModel"],
        **top_frame,
        **({} if description is None else {"frame_description": description}),
        "ospring:design": {"type": design.name, **{key: getattr(design, key) for key in design_keys}},
        "ospring:z": zz,
        "ospring:edges_kind": kinds,
        "ospring:edges_topology_id": topo_id.tolist(),
        "ospring:vertices_folded": v_folded.tolist(),
        "ospring:vertices_ribbon": v_ribbon.tolist(),
        "ospring:faces_ribbon": f_ribbon,
        "ospring:faces_index": f_index,
        "ospring:faces_layer": f_layer,
        "ospring:glue_tab_mm": None if tabs is None else tabs.depth_mm,
        "ospring:frames_z": frame_z,
        "file_frames": frame_list,
    }


def write_fold(
    design: Design,
    path: str | Path,
    *,
    z: float | None = None,
    frames: tuple[float, ...] | list[float] | None = None,
    ribbon: int | None = None,
    glue_tab_mm: float | None = None,
) -> Path:
    """Write :func:`fold_document` to ``path`` (suffix ``.fold``, lower case), atomically."""
    p = check_output_path(path, (".fold",))
    if p.suffix != ".fold":
        raise invalid("output", str(path), "a file name ending in .fold (lower case, for Origami Simulator)")
    doc = fold_document(design, z=z, frames=frames, ribbon=ribbon, glue_tab_mm=glue_tab_mm)
    return atomic_write_text(p, json_text(doc, indent=1) + "\n")
