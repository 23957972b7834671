"""The folded 3D spring of a :class:`~origami_spring.geometry.segments.SpringDesign`, composed from ``fold``.

Nothing here re-derives a segment's geometry: every segment is :func:`~origami_spring.geometry.folded.fold`
of its own :class:`Design` at its own z~, placed by a rigid motion (a rotation about the axis and a
rise along it), and mirrored for the left chirality.

Runs and joints (:meth:`SpringDesign.runs`):

* Inside a *run* (consecutive segments of one chirality) the ribbons are continuous: segment i+1's
  lattice vertices H_0 ... H_k are segment i's H_M ... H_{M+k} (M = 2k n_i), its first facet of
  every ribbon is creased to segment i's last one, and the run's combinatorics are exactly those of
  the uniform spring of the run's total cells (``topology``), with the secondary creases kept only
  in the faces of RIOS segments. Segment i+1 is rotated and raised so that its H_0 lands on segment
  i's H_M; at equal z~ the other k shared vertices then coincide too (to round-off), and where the
  segments sit at different z~ (a series equilibrium of IOS and RIOS) each shared vertex takes the
  mean of the two segments' positions; the largest gap is reported in :class:`Joint`.
* Between runs the chirality flips; the two end polygons (the last facet of the lower run and the
  first of the upper) are separate sheets glued face to face, as the paper's transformer is built
  (Fig. 6a). The upper run is mirrored (y -> -y, every face's vertex order reversed so faces stay
  counter-clockwise seen from +z). The lower polygon's w_m is glued onto the upper base polygon's
  vertex m + s (``_glue_shift``: s = k - 1 above a right-handed run, k + 1 above a left-handed one,
  orders as in the combined topology); the upper run is rotated about the axis to the best fit of
  those pairs and raised so that the two glued polygons' centroids are at one height. Two equal
  segments of opposite chirality are then mirror images through the joint plane (the upper run is
  the reflection of the lower, to round-off), as the transformer is. At z~ = 0 the two polygons
  coincide vertex for vertex; at z~ > 0 the lattice facets are not flat (ERRATA 7) and a polygon's
  mirror image is not the polygon, so the glued vertices are kept apart (by twice their height
  from the polygon's centroid in the mirror-symmetric case) and their largest gap is reported.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.folded import FoldedSpring, fold
from origami_spring.geometry.kinematics import check_z, kinematics
from origami_spring.geometry.segments import SpringDesign
from origami_spring.geometry.topology import LATTICE, SECONDARY, Topology, freeze, topology

__all__ = ["Joint", "SegmentedFold", "fold_segments", "run_topology"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class Joint:
    """The joint between segment ``below`` and segment ``below + 1``.

    Attributes
    ----------
    below : int, index of the lower segment.
    kind : "ribbon" (same chirality: ribbons continue, vertices shared) or "glued" (chirality flips:
        the two end polygons are glued face to face).
    vertex_pairs : (p, 2) int, global vertex ids (lower, upper) that are one point at z~ = 0: for a
        ribbon joint the k+1 shared lattice vertices (both columns equal), for a glued joint the 2k
        vertices of the two end polygons, w_m of the lower with vertex m + s of the upper (module docstring).
    faces : (2,) int, for a glued joint the two glued facets (lower end, upper end); (-1, -1) otherwise.
    gap_mm : (m,) float, largest distance between the two segments' own positions of a pair, mm.
    """

    below: int
    kind: str
    vertex_pairs: IntArray
    faces: IntArray
    gap_mm: FloatArray


@dataclass(frozen=True)
class SegmentedFold:
    """A segmented spring folded at m states.

    Attributes
    ----------
    spring : SpringDesign
    z : (m, S) float, z~ of every segment.
    topology : Topology, the whole spring's combinatorics with FOLD's names (faces_vertices, edges_vertices,
        edges_assignment, edges_kind, edges_faces, faces_ribbon, faces_index, ...). ``faces_index`` counts
        along the ribbon within a run; ``faces_ribbon`` is in [0, k) (a run's ribbons are new sheets).
    vertices_coords : (m, V, 3) float, mm; axis along +z, the bottom H_0 at (r, 0, 0).
    faces_segment : (F,) int, segment of every facet.
    faces_run : (F,) int, run (sheet set) of every facet.
    edges_segment : (E,) int, segment of every edge (the lower one for a crease across a ribbon joint).
    joints : tuple of Joint, one per pair of consecutive segments.
    segments : tuple of FoldedSpring, each segment's own fold (own frame, right-handed, unplaced).
    """

    spring: SpringDesign
    z: FloatArray
    topology: Topology
    vertices_coords: FloatArray
    faces_segment: IntArray
    faces_run: IntArray
    edges_segment: IntArray
    joints: tuple[Joint, ...]
    segments: tuple[FoldedSpring, ...]

    def carrier_design(self) -> Design:
        """A uniform :class:`Design` with the spring's k, a and total cells, for exporters' labels."""
        rigid = any(s.rigidized for s in self.spring.segments)
        return Design(k=self.spring.k, side_mm=self.spring.side_mm, cells=self.spring.cells, rigidized=rigid)

    def folded(self) -> FoldedSpring:
        """This spring as a :class:`FoldedSpring` for the mesh and picture exporters.

        ``vertices_coords`` and ``topology`` are the whole spring's; ``design`` is
        :meth:`carrier_design` and ``kinematics`` is the carrier's at the first segment's z~, so
        use :class:`~origami_spring.mechanics.series.SeriesState` for whole-spring twist and length.
        """
        design = self.carrier_design()
        return FoldedSpring(
            design=design,
            topology=self.topology,
            kinematics=kinematics(design, self.z[:, 0]),
            vertices_coords=self.vertices_coords,
        )


def run_topology(spring: SpringDesign, first: int, stop: int) -> tuple[Topology, IntArray]:
    """Topology of the run of segments ``first ... stop-1`` and each face's segment, (F,) int.

    The uniform topology of the run's total cells (RIOS when any segment is), keeping secondary
    creases only in the faces of RIOS segments.
    """
    segs = spring.segments[first:stop]
    k = spring.k
    cells = sum(s.cells for s in segs)
    any_rigid = any(s.rigidized for s in segs)
    base = topology(Design(k=k, side_mm=spring.side_mm, cells=cells, rigidized=any_rigid))
    layer_seg = np.repeat(np.arange(first, stop), [2 * k * s.cells for s in segs]).astype(np.int64)
    if not any_rigid or all(s.rigidized for s in segs):
        return base, layer_seg
    rigid_face = np.asarray([spring.segments[i].rigidized for i in layer_seg])
    keep = np.ones(base.n_edges, dtype=bool)
    sec = base.edges_kind == SECONDARY
    keep[sec] = rigid_face[base.edges_faces[sec, 0]]
    new_id = np.cumsum(keep) - 1
    faces_secondary = np.where(rigid_face, new_id[np.maximum(base.faces_secondary, 0)], -1)
    top = replace(
        base,
        rigidized=True,
        faces_edges=new_id[base.faces_edges].astype(np.int64),
        faces_secondary=faces_secondary.astype(np.int64),
        edges_vertices=base.edges_vertices[keep],
        edges_kind=base.edges_kind[keep],
        edges_assignment=base.edges_assignment[keep],
        edges_ribbon=base.edges_ribbon[keep],
        edges_faces=base.edges_faces[keep],
        edges_index=base.edges_index[keep],
    )
    return freeze(top), layer_seg


def _shift(ids: IntArray, offset: int | np.integer) -> IntArray:
    """Ids moved by ``offset``, the -1 of "none" kept."""
    return np.where(ids >= 0, ids + offset, -1)


def _rotate(xyz: FloatArray, angle: FloatArray, rise: FloatArray) -> FloatArray:
    """Rotate (m, V, 3) about the z axis by ``angle`` (m,) rad and raise by ``rise`` (m,) mm."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    x, y = xyz[..., 0], xyz[..., 1]
    return np.stack([c * x - s * y, s * x + c * y, xyz[..., 2] + rise[:, None]], axis=-1)


def _glue_shift(k: int, lower_chirality: str) -> int:
    """Index shift s of a glued joint: the lower end polygon's w_m is glued onto the upper base polygon's
    vertex m + s (mod 2k), both in the combined topology's order (w_0 first, counter-clockwise from +z);
    the module docstring gives the choice (any other shift turns one half by a multiple of pi/k
    against its mirror image).
    """
    return k - 1 if lower_chirality == "right" else k + 1


def _check_segment_z(spring: SpringDesign, z: ArrayLike) -> FloatArray:
    arr = np.asarray(z, dtype=np.float64)
    n_seg = len(spring.segments)
    if arr.ndim <= 1:
        zz = check_z(arr)
        return np.repeat(zz[:, None], n_seg, axis=1)
    if arr.ndim != 2 or arr.shape[1] != n_seg:
        raise invalid("z", list(arr.shape), f"(m,) or (m, {n_seg}) extension ratios, one column per segment")
    check_z(arr.ravel())
    return arr


def _fold_run(
    spring: SpringDesign, first: int, stop: int, z: FloatArray
) -> tuple[FloatArray, list[FoldedSpring], list[Joint]]:
    """Coordinates (m, V_run, 3) of a run in its own right-handed frame, the segment folds, the ribbon joints."""
    k = spring.k
    top, _ = run_topology(spring, first, stop)
    m = z.shape[0]
    acc = np.zeros((m, top.n_vertices, 3))
    count = np.zeros(top.n_vertices)
    folds: list[FoldedSpring] = []
    joints: list[Joint] = []
    layer0 = 0
    angle, rise = np.zeros(m), np.zeros(m)
    prev_top: FloatArray | None = None
    for i in range(first, stop):
        f = fold(spring.design(i), z[:, i])
        folds.append(f)
        st = f.topology
        # local vertex id -> run vertex id
        lat = st.vertices_kind == LATTICE
        ids = np.where(
            lat,
            st.vertices_lattice_index + layer0,
            top.n_lattice + (st.vertices_face + layer0) * (k - 2) + (st.vertices_step - 1),
        ).astype(np.int64)
        placed = _rotate(f.vertices_coords, angle, rise)
        if prev_top is not None:
            shared = ids[: k + 1]
            gap = np.max(np.linalg.norm(placed[:, : k + 1] - prev_top, axis=-1), axis=1)
            pairs = np.stack([shared, shared], axis=1)
            joints.append(Joint(i - 1, "ribbon", pairs, np.array([-1, -1], dtype=np.int64), gap))
        acc[:, ids] += placed  # ids are distinct within one segment
        np.add.at(count, ids, 1.0)
        top_s = st.n_lattice - 1 - k  # H_M, M = 2k n_i: the next segment's H_0
        prev_top = placed[:, top_s : top_s + k + 1]
        h_m = placed[:, top_s]
        angle, rise = np.arctan2(h_m[:, 1], h_m[:, 0]), h_m[:, 2].copy()
        layer0 += st.n_faces
    return acc / count[None, :, None], folds, joints


def fold_segments(spring: SpringDesign, z: ArrayLike) -> SegmentedFold:
    """Fold ``spring`` with every segment at its z~ in [0, 1) (module docstring).

    ``z`` is (m,), one z~ for every segment (a kinematic state), or (m, S), one column per segment
    (e.g. ``SeriesState.z``).
    """
    zz = _check_segment_z(spring, z)
    m, k = zz.shape[0], spring.k
    runs = spring.runs()
    run_tops: list[Topology] = []
    run_layer_seg: list[IntArray] = []
    run_coords: list[FloatArray] = []
    folds: list[FoldedSpring] = []
    joints: list[Joint] = []
    for first, stop in runs:
        top, layer_seg = run_topology(spring, first, stop)
        xyz, f, jn = _fold_run(spring, first, stop, zz)
        if spring.segments[first].chirality == "left":
            xyz = xyz * np.array([1.0, -1.0, 1.0])
        run_tops.append(top)
        run_layer_seg.append(layer_seg)
        run_coords.append(xyz)
        folds.extend(f)
        joints.extend(jn)
    # global vertex ids: every run's lattice vertices first (bottom to top), then the large-pitch ones
    n_lat = [t.n_lattice for t in run_tops]
    n_large = [t.n_vertices - t.n_lattice for t in run_tops]
    lat_off = np.r_[0, np.cumsum(n_lat)].astype(np.int64)
    large_off = int(lat_off[-1]) + np.r_[0, np.cumsum(n_large)].astype(np.int64)
    face_off = np.r_[0, np.cumsum([t.n_faces for t in run_tops])].astype(np.int64)
    edge_off = np.r_[0, np.cumsum([t.n_edges for t in run_tops])].astype(np.int64)
    n_vertices = int(large_off[-1])
    coords = np.empty((m, n_vertices, 3))
    vmaps: list[IntArray] = []
    placed: list[Topology] = []  # each run's topology in the whole spring's vertex, face and edge ids
    angle, rise = np.zeros(m), np.zeros(m)
    for r, (top, xyz) in enumerate(zip(run_tops, run_coords, strict=True)):
        vid = np.arange(top.n_vertices)
        vmap = np.where(vid < top.n_lattice, lat_off[r] + vid, large_off[r] + vid - top.n_lattice).astype(np.int64)
        vmaps.append(vmap)
        faces = top.faces_vertices
        faces_edges = top.faces_edges
        mirrored = spring.segments[runs[r][0]].chirality == "left"
        if mirrored:  # keep w_0 first, reverse the winding; edge m is then the old edge -m-1
            mm = np.arange(2 * k)
            faces = faces[:, (-mm) % (2 * k)]
            faces_edges = faces_edges[:, (-mm - 1) % (2 * k)]
        if r > 0:
            lower_ids = placed[r - 1].faces_vertices[-1]  # the lower end polygon, combined order
            lower = coords[:, lower_ids]  # (m, 2k, 3)
            mm = np.arange(2 * k)
            paired = faces[0][(mm + _glue_shift(k, spring.segments[runs[r - 1][0]].chirality)) % (2 * k)]
            upper_own = xyz[:, paired]  # row m: the upper vertex glued onto the lower's w_m
            lo = lower[..., 0] + 1j * lower[..., 1]
            up = upper_own[..., 0] + 1j * upper_own[..., 1]
            angle = np.angle(np.sum(lo * np.conj(up), axis=1))  # best fit about the axis (exact when mirror-symmetric)
            rise = lower[..., 2].mean(axis=1) - upper_own[..., 2].mean(axis=1)
            xyz = _rotate(xyz, angle, rise)
            upper = xyz[:, paired]
            pairs = np.stack([lower_ids, vmap[paired]], axis=1)
            gap = np.max(np.linalg.norm(upper - lower, axis=-1), axis=1)
            glued = np.array([face_off[r] - 1, face_off[r]], dtype=np.int64)
            joints.append(Joint(runs[r][0] - 1, "glued", pairs.astype(np.int64), glued, gap))
        coords[:, vmap] = xyz
        placed.append(
            replace(
                top,
                vertices_lattice_index=_shift(top.vertices_lattice_index, lat_off[r]),
                vertices_face=_shift(top.vertices_face, face_off[r]),
                faces_vertices=vmap[faces],
                faces_edges=faces_edges + edge_off[r],
                faces_secondary=_shift(top.faces_secondary, edge_off[r]),
                edges_vertices=vmap[top.edges_vertices],
                edges_faces=_shift(top.edges_faces, face_off[r]),
            )
        )
    joints.sort(key=lambda j: j.below)
    order = np.argsort(np.concatenate(vmaps))  # vertex rows in global id order
    names = [f.name for f in fields(Topology) if f.name.startswith(("vertices_", "faces_", "edges_"))]
    arrays = {name: np.concatenate([getattr(t, name) for t in placed]) for name in names}
    combined = Topology(
        k=k,
        cells=spring.cells,
        rigidized=any(s.rigidized for s in spring.segments),
        n_lattice=int(lat_off[-1]),
        **{name: a[order] if name.startswith("vertices_") else a for name, a in arrays.items()},
    )
    faces_segment = np.concatenate(run_layer_seg).astype(np.int64)
    faces_run = np.repeat(np.arange(len(runs)), [t.n_faces for t in run_tops]).astype(np.int64)
    edges_segment = faces_segment[combined.edges_faces[:, 0]]
    for arr in (coords, faces_segment, faces_run, edges_segment):
        arr.setflags(write=False)
    return SegmentedFold(
        spring=spring,
        z=zz,
        topology=freeze(combined),
        vertices_coords=coords,
        faces_segment=faces_segment,
        faces_run=faces_run,
        edges_segment=edges_segment,
        joints=tuple(joints),
        segments=tuple(folds),
    )
