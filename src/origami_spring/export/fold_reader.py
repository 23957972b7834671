"""FOLD in: read a FOLD file (ours or anyone's), resolve frame inheritance, check what a simulator needs.

:func:`read_fold` validates the structure once (JSON object, ``vertices_coords`` and
``edges_vertices`` at the top level, every index in range, array lengths that agree) and raises
:class:`~origami_spring.errors.InvalidParameterError` naming the file and what is wrong.
:func:`resolve_frame` applies FOLD 1.2 inheritance (``frame_parent`` is a frame index, 0 = the top
level, i = ``file_frames[i-1]``; with ``frame_inherit: true`` every property the frame does not
restate comes from its parent, recursively). :func:`simulator_checks` lists what Origami
Simulator-style tools need: the pattern at the top level, ``faces_vertices``, ``edges_assignment``
in upper case without ``J``, ``edges_foldAngle`` for every crease within [-180, 180] with the sign
of its M/V assignment, and faces counter-clockwise in a 2D pattern. A file written by this toolkit
carries ``ospring:design``; :attr:`FoldSummary.design` rebuilds the :class:`Design` from it.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design

__all__ = ["MAX_FOLD_BYTES", "FoldCheck", "FoldSummary", "read_fold", "resolve_frame", "simulator_checks"]

#: Largest FOLD file read, bytes (an IOS-8, n = 10000 pattern with 1000 frames is far below).
MAX_FOLD_BYTES = 512 * 1024 * 1024


@dataclass(frozen=True)
class FoldCheck:
    """One check of :func:`simulator_checks`: its name, whether it holds, and a short detail."""

    name: str
    ok: bool
    detail: str


@dataclass(frozen=True)
class FoldSummary:
    """What :func:`read_fold` found.

    Attributes
    ----------
    path : the file.
    document : the parsed JSON object.
    n_vertices, n_edges, n_faces : top-level counts (faces 0 when absent).
    dimension : 2 or 3, of the top-level ``vertices_coords``.
    assignments : count of each ``edges_assignment`` value.
    frame_classes : ``frame_classes`` of the top level and of each ``file_frames`` entry.
    design : the toolkit design recovered from ``ospring:design``, or None for a foreign file.
    checks : :func:`simulator_checks` of the top level.
    """

    path: Path
    document: dict[str, Any]
    n_vertices: int
    n_edges: int
    n_faces: int
    dimension: int
    assignments: dict[str, int]
    frame_classes: list[list[str]]
    design: Design | None
    checks: list[FoldCheck]

    def lines(self) -> list[str]:
        """A short human-readable report, one fact per line."""
        doc = self.document
        out = [
            f"{self.path}: FOLD {doc.get('file_spec', '?')} by {doc.get('file_creator', 'unknown')}",
            f"top level: {self.n_vertices} vertices ({self.dimension}D), {self.n_edges} edges, {self.n_faces} faces",
            "assignments: " + (", ".join(f"{k} {v}" for k, v in sorted(self.assignments.items())) or "none"),
            f"frames: {len(self.frame_classes)} (" + "; ".join(",".join(c) or "-" for c in self.frame_classes) + ")",
        ]
        if self.design is not None:
            d = self.design
            out.append(f"origami-spring design: {d.name} r0 = {d.r0_mm:.6g} mm, a = {d.side_mm:.6g} mm, n = {d.cells}")
        else:
            out.append("origami-spring design: none (a foreign file)")
        out += [f"[{'ok' if c.ok else 'NO'}] {c.name}: {c.detail}" for c in self.checks]
        return out


def _bad(path: Path, what: str) -> Exception:
    return invalid("file", str(path), f"a FOLD file ({what})")


def _int_rows(path: Path, doc: dict[str, Any], key: str, n_ref: int, width: int | None) -> list[list[int]]:
    rows = doc[key]
    if not isinstance(rows, list):
        raise _bad(path, f"{key} must be an array")
    for row in rows:
        if not (isinstance(row, list) and row and all(isinstance(v, int) and not isinstance(v, bool) for v in row)):
            raise _bad(path, f"{key} must be arrays of integers")
        if width is not None and len(row) != width:
            raise _bad(path, f"each {key} entry must have {width} ids")
        if min(row) < 0 or max(row) >= n_ref:
            raise _bad(path, f"{key} refers to a vertex outside 0 ... {n_ref - 1}")
    return rows


def read_fold(path: str | Path) -> FoldSummary:
    """Read and validate a FOLD file; see the module docstring."""
    p = Path(path)
    if not p.is_file():
        raise invalid("file", str(path), "an existing FOLD file")
    if p.stat().st_size > MAX_FOLD_BYTES:
        raise _bad(p, f"at most {MAX_FOLD_BYTES // 2**20} MiB")
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise _bad(p, f"valid JSON; {type(exc).__name__} {exc}".split("\n")[0]) from None
    if not isinstance(doc, dict):
        raise _bad(p, "a JSON object at the top level")
    for key in ("vertices_coords", "edges_vertices"):
        if key not in doc:
            raise _bad(p, f"{key} missing at the top level")
    coords = doc["vertices_coords"]
    if not (isinstance(coords, list) and coords and all(isinstance(c, list) for c in coords)):
        raise _bad(p, "vertices_coords must be a non-empty array of coordinate arrays")
    try:
        xyz = np.asarray(coords, dtype=np.float64)
    except (TypeError, ValueError):
        raise _bad(p, "vertices_coords must hold numbers, 2 or 3 per vertex") from None
    if xyz.ndim != 2 or xyz.shape[1] not in (2, 3) or not np.all(np.isfinite(xyz)):
        raise _bad(p, "vertices_coords must hold finite numbers, 2 or 3 per vertex")
    nv = xyz.shape[0]
    edges = _int_rows(p, doc, "edges_vertices", nv, 2)
    faces = _int_rows(p, doc, "faces_vertices", nv, None) if "faces_vertices" in doc else []
    for key in ("edges_assignment", "edges_foldAngle"):
        if key in doc and (not isinstance(doc[key], list) or len(doc[key]) != len(edges)):
            raise _bad(p, f"{key} must have one entry per edge ({len(edges)})")
    frames = doc.get("file_frames", [])
    if not isinstance(frames, list) or not all(isinstance(f, dict) for f in frames):
        raise _bad(p, "file_frames must be an array of objects")
    for i in range(1, len(frames) + 1):
        resolve_frame(doc, i, p)
    classes = [list(doc.get("frame_classes", []))] + [list(f.get("frame_classes", [])) for f in frames]
    return FoldSummary(
        path=p,
        document=doc,
        n_vertices=nv,
        n_edges=len(edges),
        n_faces=len(faces),
        dimension=int(xyz.shape[1]),
        assignments=dict(Counter(str(a) for a in doc.get("edges_assignment", []))),
        frame_classes=classes,
        design=_toolkit_design(doc, p),
        checks=simulator_checks(doc),
    )


def resolve_frame(doc: dict[str, Any], index: int, path: Path | None = None) -> dict[str, Any]:
    """Frame ``index`` (0 = top level) with inherited properties filled in (FOLD 1.2)."""
    where = Path("<document>") if path is None else path
    frames = doc.get("file_frames", [])
    if not 0 <= index <= len(frames):
        raise invalid("frame", index, f"a frame index in [0, {len(frames)}]")
    seen: set[int] = set()
    chain: list[dict[str, Any]] = []
    i = index
    while True:
        if i in seen:
            raise _bad(where, f"frame_parent of frame {index} loops")
        seen.add(i)
        frame = {k: v for k, v in doc.items() if k != "file_frames"} if i == 0 else frames[i - 1]
        chain.append(frame)
        if i == 0 or not frame.get("frame_inherit", False):
            break
        parent = frame.get("frame_parent")
        if not (isinstance(parent, int) and 0 <= parent <= len(frames)):
            raise _bad(where, f"frame {i} inherits but its frame_parent {parent!r} is not a frame index")
        i = parent
    out: dict[str, Any] = {}
    for frame in reversed(chain):
        out.update(frame)
    return out


def _toolkit_design(doc: dict[str, Any], path: Path) -> Design | None:
    meta = doc.get("ospring:design")
    if meta is None:
        return None
    try:
        return Design.from_type(str(meta["type"]), side_mm=float(meta["side_mm"]), cells=int(meta["cells"]))
    except (KeyError, TypeError, ValueError) as exc:
        raise _bad(path, f"ospring:design unreadable: {exc}") from None


def _ccw_faces(doc: dict[str, Any]) -> FoldCheck:
    xyz = np.asarray(doc["vertices_coords"], dtype=np.float64)
    faces = doc.get("faces_vertices", [])
    if xyz.shape[1] == 3 and np.ptp(xyz[:, 2]) > 0:
        return FoldCheck("faces counter-clockwise", True, "not checked: the top level is 3D")
    bad = 0
    for f in faces:
        q = xyz[f, :2]
        if np.sum(q[:, 0] * np.roll(q[:, 1], -1) - np.roll(q[:, 0], -1) * q[:, 1]) <= 0:
            bad += 1
    return FoldCheck("faces counter-clockwise", bad == 0, f"{len(faces) - bad} of {len(faces)}")


def simulator_checks(doc: dict[str, Any]) -> list[FoldCheck]:
    """What a FOLD simulator needs of the top level (module docstring)."""
    n_edges = len(doc.get("edges_vertices", []))
    asg = [str(a) for a in doc.get("edges_assignment", [])]
    checks = [
        FoldCheck("faces_vertices", "faces_vertices" in doc, f"{len(doc.get('faces_vertices', []))} faces"),
        FoldCheck("edges_assignment", len(asg) == n_edges and n_edges > 0, f"{len(asg)} of {n_edges} edges"),
        FoldCheck(
            "assignments upper case, no J",
            all(a in ("M", "V", "B", "F", "U", "C") for a in asg),
            ", ".join(sorted(set(asg))) or "none",
        ),
    ]
    ang = doc.get("edges_foldAngle")
    if ang is None:
        checks.append(FoldCheck("edges_foldAngle", False, "absent: a simulator folds every crease to +-180"))
    else:
        vals = [float(a) if isinstance(a, (int, float)) else math.nan for a in ang]
        finite = all(math.isfinite(v) and -180.0 <= v <= 180.0 for v in vals)
        signed = all(
            (a != "M" or v <= 0) and (a != "V" or v >= 0) for a, v in zip(asg, vals, strict=False) if math.isfinite(v)
        )
        creases = [abs(v) for a, v in zip(asg, vals, strict=False) if a in ("M", "V") and math.isfinite(v)]
        flat = bool(creases) and all(c >= 179.999 for c in creases)
        checks.append(FoldCheck("edges_foldAngle in [-180, 180]", finite, f"{len(vals)} values, degrees"))
        checks.append(FoldCheck("fold angle signs (V >= 0, M <= 0)", signed, "FOLD convention"))
        checks.append(
            FoldCheck(
                "fold angles not all +-180",
                not flat,
                "every crease at +-180 folds each sheet flat" if flat else "a folded target state",
            )
        )
    if "faces_vertices" in doc:
        checks.append(_ccw_faces(doc))
    return checks
