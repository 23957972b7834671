"""The bar-and-hinge model of a segmented spring, chirality flips included.

A *run* (consecutive segments of one chirality) has exactly the combinatorics of the uniform
spring of its total cells (:func:`~origami_spring.geometry.segmented.run_topology`), so its model
is :func:`~.model.build_model_on` of the run's carrier design (k, a, the run's cells; RIOS when any of its
segments is) with one change: in the facets of IOS segments the two fan hinges along the
secondary diagonal w_0 - w_k are bending hinges (panel bending stiffness kappa_B, the IOS
behaviour) instead of secondary fold hinges.

Geometry has one source, :func:`~origami_spring.geometry.segmented.fold_segments` with every
segment at its own free state z~0 (Table S2 of its type; or every one at the given ``z0``): each
run's nodes are the whole spring's folded vertices (read through the combined ``faces_vertices``,
so a left-handed run is the mirror image y -> -y exactly as ``fold_segments`` places it, and a
shared ribbon-joint vertex sits at the mean of its two segments' positions). Rest fold angles and
lattice bar lengths are measured on that geometry, run by run. ``SpringModel.z0`` is the
length-weighted mean ``sum(lambda l_f z~0_i) / sum(lambda l_f)`` (paper description) that the path
followers' z~ <-> mm conversions use.

Hinge orientation: a reflection maps the solver's hinge angle theta to 2 pi - theta, so in a
left-handed run every hinge lists its wings the other way round (l, j, k, i); every primary hinge
then reads the fold as the small angle, the kernel's true dihedral ``omega1_dihedral`` of its
segment's z~0 (ERRATA 8), as in a right-handed spring. Energies are unchanged by the reordering.

Chirality flip (a glued joint between runs, Fig. 6a's transformer): the runs' models are joined
with the glued end polygons *shared*: the top facet of the lower run and the base facet of the
upper run become one set of 2k vertex nodes (the glued pairs ``Joint.vertex_pairs``) and one
centre node, each at the mean of the two runs' positions (the polygons are apart by
``Joint.gap_mm`` at z~ > 0 because the lattice facets are not flat, ERRATA 7). Both facets keep
their bars and hinges on those shared nodes: the joint panel is two sheets glued face to face,
with twice one sheet's membrane and bending stiffness (bonded sheets would be stiffer in bending;
the panel is nearly rigid either way). The rest angles of the hinges at the joint are each run's
own lattice angles, measured before the two polygons are merged, so the glued joint carries no
built-in fold; the start is not in equilibrium there and the solver's relaxation settles it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from operator import attrgetter
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.segments import SpringDesign
from origami_spring.solver.elements import BarSet, HingeSet, bar_lengths
from origami_spring.solver.model import SpringModel, Stiffness, build_model_on, check_tie, free_state_z

if TYPE_CHECKING:
    from origami_spring.geometry.segmented import Joint
    from origami_spring.solver.result import PathResult

__all__ = [
    "SeriesComparison",
    "build_segments_model",
    "carrier_design",
    "compare_with_series",
    "kinematic_twists",
    "segment_end_facets",
    "segment_extensions",
    "segment_twists",
    "segments_comparison",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def carrier_design(spring: SpringDesign) -> Design:
    """k, a and total cells of ``spring``; RIOS when any segment is."""
    return Design(
        k=spring.k, side_mm=spring.side_mm, cells=spring.cells, rigidized=any(s.rigidized for s in spring.segments)
    )


@dataclass(frozen=True)
class _Run:
    """One run's model on the whole spring's geometry and each vertex node's folded-vertex id (N_v,)."""

    model: SpringModel
    node_vertex: IntArray


def _run_model(
    spring: SpringDesign,
    first: int,
    stop: int,
    design: Design,
    tie: str,
    z_mean: float,
    stiffness: Stiffness,
    coords: FloatArray,
    faces_vertices: IntArray,
) -> _Run:
    """The model of segments ``first ... stop-1`` (one chirality) on ``coords`` (V, 3) mm of the whole fold.

    ``faces_vertices`` (F_run, 2k) are the run's facets in the combined topology (a left-handed
    run's are listed in reversed order, w_0 first).
    """
    segs = spring.segments[first:stop]
    k = spring.k
    run_design = replace(design, cells=sum(s.cells for s in segs), rigidized=any(s.rigidized for s in segs))
    mirrored = segs[0].chirality == "left"
    mm = np.arange(2 * k)
    own = faces_vertices[:, (-mm) % (2 * k)] if mirrored else faces_vertices  # back to the run's own order
    rigidized = np.repeat([s.rigidized for s in segs], [2 * k * s.cells for s in segs])
    model = build_model_on(run_design, tie, z_mean, "", stiffness, coords[own], rigidized, mirrored)
    node_vertex = np.full(int(model.facet_centre[0]), -1, dtype=np.int64)
    node_vertex[model.facet_nodes] = own
    return _Run(model, node_vertex)


def build_segments_model(
    spring: SpringDesign,
    *,
    tie: str = "vertices",
    z0: float | None = None,
    stiffness: Stiffness | None = None,
    design: Design | None = None,
) -> SpringModel:
    """Build the bar-and-hinge model of ``spring``, glued chirality flips included (module docstring).

    ``tie``, ``z0``, ``stiffness`` as :func:`~origami_spring.solver.model.build_model`; ``design``: the
    carrier design with its material (default :func:`carrier_design`; k, a, cells and rigidization must
    be the carrier's).
    """
    from origami_spring.geometry.segmented import fold_segments

    check_tie(tie)
    carrier = carrier_design(spring)
    lattice = attrgetter("k", "side_mm", "cells", "rigidized")
    if design is None:
        design = carrier
    elif lattice(design) != lattice(carrier):
        raise invalid("design", design.name, f"the carrier design {carrier.name} n = {carrier.cells}")
    designs = spring.designs()
    starts = [free_state_z(d, z0) for d in designs]
    z_start = np.array([z for z, _ in starts])
    weights = np.array([d.length_scale_mm("paper") for d in designs])
    z_mean = float(np.sum(weights * z_start) / np.sum(weights))
    source = starts[0][1] if z0 is not None or len(set(z_start.tolist())) == 1 else "Table S2 per segment"
    stiff = Stiffness.from_material(design) if stiffness is None else stiffness
    fold = fold_segments(spring, z_start[None, :])
    coords = fold.vertices_coords[0]
    runs = spring.runs()
    face_off = np.r_[0, np.cumsum(np.bincount(fold.faces_run, minlength=len(runs)))]
    parts = [
        _run_model(spring, a, b, design, tie, z_mean, stiff, coords, fold.topology.faces_vertices[f0:f1])
        for (a, b), f0, f1 in zip(runs, face_off[:-1], face_off[1:], strict=True)
    ]
    if len(parts) == 1:
        model = parts[0].model
        return replace(model, design=design, z0=z_mean, z0_source=source)
    return _glue(parts, [j for j in fold.joints if j.kind == "glued"], design, z_mean, source)


def _glue(parts: list[_Run], joints: list[Joint], design: Design, z_mean: float, source: str) -> SpringModel:
    """Join the runs' models, the glued end polygons of consecutive runs shared (module docstring)."""
    models = [p.model for p in parts]
    off = np.r_[0, np.cumsum([m.n_nodes for m in models])].astype(np.int64)
    parent = np.arange(off[-1], dtype=np.int64)
    for r, joint in enumerate(joints):
        lower, upper = parts[r], parts[r + 1]
        base, top = upper.model.facet_nodes[0], lower.model.facet_nodes[-1]
        upper_node = dict(zip(upper.node_vertex[base].tolist(), base.tolist(), strict=True))
        to_upper = dict(joint.vertex_pairs.tolist())
        glued = [upper_node[to_upper[v]] for v in lower.node_vertex[top].tolist()]
        parent[off[r + 1] + np.array(glued)] = off[r] + top
        parent[off[r + 1] + upper.model.facet_centre[0]] = off[r] + lower.model.facet_centre[-1]
    # the upper copies point at lower nodes; a lower node may itself be an upper copy of the joint below
    for _ in range(len(joints)):
        parent = parent[parent]
    roots, node = np.unique(parent, return_inverse=True)
    node = node.astype(np.int64)
    x0 = np.zeros((roots.size, 3))
    np.add.at(x0, node, np.concatenate([m.x0 for m in models]))
    x0 /= np.bincount(node, minlength=roots.size)[:, None]
    face_off = np.r_[0, np.cumsum([m.facet_nodes.shape[0] for m in models])].astype(np.int64)

    def cat(arrays: list[NDArray[Any]], shift: bool = False) -> NDArray[Any]:
        """The runs' ``arrays`` end to end; node ids (``shift``) renumbered to the glued nodes."""
        return np.concatenate([node[a + off[r]] if shift else a for r, a in enumerate(arrays)])

    def cat_set(cls: type[Any], sets: list[Any]) -> Any:
        """The runs' BarSets or HingeSets ``sets`` as one, nodes renumbered."""
        return cls(**{f.name: cat([getattr(s, f.name) for s in sets], f.name == "nodes") for f in fields(cls)})

    bars = cat_set(BarSet, [m.bars for m in models])
    facet_nodes = cat([m.facet_nodes for m in models], True)
    centre = cat([m.facet_centre for m in models], True)
    return SpringModel(
        design=design,
        tie=models[0].tie,
        z0=z_mean,
        z0_source=source,
        stiffness=models[0].stiffness,
        x0=x0,
        bars=bars,
        bar_kind=cat([m.bar_kind for m in models]),
        bar_facet=cat([m.bar_facet + face_off[r] for r, m in enumerate(models)]).astype(np.int64),
        lattice_length_mm=bar_lengths(x0, bars),
        hinges=cat_set(HingeSet, [m.hinges for m in models]),
        hinge_kind=cat([m.hinge_kind for m in models]),
        facet_nodes=facet_nodes,
        facet_centre=centre,
        bottom_centre=int(centre[0]),
        top_centre=int(centre[-1]),
        bottom_anchor=int(facet_nodes[0, 0]),
        top_anchor=int(facet_nodes[-1, 0]),
    )


def segment_end_facets(spring: SpringDesign) -> IntArray:
    """(S,) int: the model facet at the top of every segment (its last layer; the last is the top facet).

    The model's facets are the combined topology's, bottom to top, segment by segment, so segment
    i's top facet is ``2k (n_0 + ... + n_i) - 1``; at a chirality flip it is the lower of the two
    glued polygons.
    """
    return (np.cumsum([2 * spring.k * s.cells for s in spring.segments]) - 1).astype(np.int64)


def _facet_rotation(x: FloatArray, x_ref: FloatArray, nodes: IntArray) -> FloatArray:
    """Rotation about the axis of a facet's vertices about their mean, (m,) rad; ``x`` (m, N, 3)."""
    a = x[:, nodes, :2] - x[:, nodes, :2].mean(axis=1, keepdims=True)
    b = x_ref[nodes, :2] - x_ref[nodes, :2].mean(axis=0)
    za, zb = a[..., 0] + 1j * a[..., 1], b[:, 0] + 1j * b[:, 1]
    return np.asarray(np.angle(np.sum(za * np.conj(zb) / np.abs(zb) ** 2, axis=-1)))


def segment_twists(spring: SpringDesign, model: SpringModel, states: FloatArray) -> FloatArray:
    """(m, S) twist of every segment, rad, from node coordinates ``states`` (m, N, 3) mm, row 0 the free state.

    The bottom facet and every segment's top facet (:func:`segment_end_facets`) are measured alike:
    the rotation about the axis of the facet's vertices about their mean, from row 0, unwrapped
    along the rows. Segment i's twist is its top facet's rotation minus the one below it (the
    bottom facet's for segment 0). The bottom facet is held at its centre and its w_0 kept in a
    half-plane, but it tilts, and a tilted polygon's projection reads as a small rotation; measuring
    both ends alike takes that out (the path followers' ``twist_rad`` is the top facet's alone).
    """
    x = np.asarray(states, dtype=np.float64)
    facets = np.r_[0, segment_end_facets(spring)]
    cum = np.stack([_facet_rotation(x, x[0], model.facet_nodes[f]) for f in facets], axis=1)
    return np.asarray(np.diff(np.unwrap(cum, axis=0), axis=1))


def segment_extensions(spring: SpringDesign, model: SpringModel, states: FloatArray) -> FloatArray:
    """(m, S) extension of every segment from row 0 (the free state), mm, from ``states`` (m, N, 3) mm.

    Segment i's length is the axial distance between the vertex means of its top facet and of the
    one below (the bottom facet for segment 0), as :func:`segment_twists` measures them.
    """
    x = np.asarray(states, dtype=np.float64)
    facets = np.r_[0, segment_end_facets(spring)]
    height = np.stack([x[:, model.facet_nodes[f], 2].mean(axis=1) for f in facets], axis=1)
    length = np.diff(height, axis=1)
    return np.asarray(length - length[0])


def kinematic_twists(spring: SpringDesign, extension_mm: FloatArray) -> FloatArray:
    """(m, S) signed twist of every segment at its own extension from its free state, rad.

    The lattice's (geometric, ERRATA 5-6) twist-extension relation of each segment's design from
    its Table S2 z~0 (no force model), on a 4001-point z~ grid from z~0 to full extension,
    interpolated at ``extension_mm`` (m, S) mm; NaN where an extension is negative or beyond it.
    """
    from origami_spring.geometry.kinematics import kinematics

    ext = np.asarray(extension_mm, dtype=np.float64)
    out = np.full(ext.shape, np.nan)
    for i, (seg, design) in enumerate(zip(spring.segments, spring.designs(), strict=True)):
        z0, _ = free_state_z(design)
        kin = kinematics(design, np.linspace(z0, 1.0 - 1e-9, 4001))
        grow = kin.length_geometric_mm - kin.length_geometric_mm[0]
        twist = seg.sign * (kin.twist_geometric - kin.twist_geometric[0])
        inside = (ext[:, i] >= 0.0) & (ext[:, i] <= grow[-1])
        out[inside, i] = np.interp(ext[inside, i], grow, twist)
    return out


#: Force grid of :func:`_series_points`, N (0 and 4000 log-spaced values from 1e-5 to 1e3).
_FORCE_GRID_N = np.r_[0.0, np.geomspace(1e-5, 1e3, 4000)]


def _series_points(spring: SpringDesign, extensions_mm: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The series model's force (m,) N and segment twists (m, S) rad at end extensions (m,) mm from the free state.

    The series equilibrium (:func:`~origami_spring.mechanics.series.series_equilibrium`, Table S2
    presets, paper force description) on :data:`_FORCE_GRID_N`; the extension and the signed twists
    from the unloaded state (every segment at its z~0) are in the geometric description (the lattice,
    ERRATA 5-6), which the uniform IOS-4 solver follows best (docs/solver.md), interpolated at
    ``extensions_mm``; NaN where negative or beyond the grid's largest extension.
    """
    from origami_spring.mechanics.series import series_equilibrium

    st = series_equilibrium(spring, _FORCE_GRID_N)
    ext = st.length_mm_geometric.sum(axis=1)
    seg = st.segment_twist_rad("geometric")
    ext, seg = ext - ext[0], seg - seg[0]
    e = np.asarray(extensions_mm, dtype=np.float64)
    inside = (e >= 0.0) & (e <= ext[-1])
    per = np.stack([np.interp(e, ext, seg[:, i]) for i in range(seg.shape[1])], axis=-1)
    per[~inside] = np.nan
    return np.where(inside, np.interp(e, ext, _FORCE_GRID_N), np.nan), per


@dataclass(frozen=True)
class SeriesComparison:
    """A segmented solver run against the series model. Arrays over the m converged increments (row 0 free).

    Attributes
    ----------
    stretch_mm : (m,) float, end displacement from the free state, mm.
    force_N : (m,) float, the solver's end force, N.
    twist_rad : (m, S) float, each segment's twist in the solver (:func:`segment_twists`), rad.
    extension_mm : (m, S) float, each segment's extension in the solver (:func:`segment_extensions`), mm.
    lattice_twist_rad : (m, S) float, the lattice's twist of each segment at its solver extension
        (:func:`kinematic_twists`), rad; NaN where an extension is negative or past the full extension.
    series_twist_rad : (m, S) float, the series model's segment twists at the end extension, rad.
    series_force_N : (m,) float, the series model's force at the end extension, N.
    """

    spring: SpringDesign
    stretch_mm: FloatArray
    force_N: FloatArray
    twist_rad: FloatArray
    extension_mm: FloatArray
    lattice_twist_rad: FloatArray
    series_twist_rad: FloatArray
    series_force_N: FloatArray

    def lattice_error(self) -> FloatArray:
        """(m - 1,) |total twist - the lattice's total| / sum_i |lattice twist_i| over increments 1 ... m-1.

        Each segment against its own kinematics at its own extension, so the force model's split
        of the stretch between the segments does not enter; for one segment this is the relative
        twist error of a uniform spring, measured the same way.
        """
        lat = self.lattice_twist_rad[1:]
        return np.asarray(np.abs(self.twist_rad[1:].sum(axis=1) - lat.sum(axis=1)) / np.abs(lat).sum(axis=1))


def compare_with_series(spring: SpringDesign, model: SpringModel, result: PathResult) -> SeriesComparison:
    """The :class:`SeriesComparison` of a completed or partial path ``result`` of ``model`` (built for ``spring``)."""
    states = np.stack([inc.x for inc in result.increments])
    stretch_mm = np.array([inc.stretch_mm for inc in result.increments])
    ext = segment_extensions(spring, model, states)
    series_force, series_twist = _series_points(spring, stretch_mm)
    return SeriesComparison(
        spring=spring,
        stretch_mm=stretch_mm,
        force_N=np.array([inc.force_N for inc in result.increments]),
        twist_rad=segment_twists(spring, model, states),
        extension_mm=ext,
        lattice_twist_rad=kinematic_twists(spring, ext),
        series_twist_rad=series_twist,
        series_force_N=series_force,
    )


def segments_comparison(spring: SpringDesign, model: SpringModel, result: PathResult) -> str:
    """Two lines for ``simulate --segments``: the series model at the end extension, and the solver per segment.
    A value the models do not give (a segment past the lattice's full extension, or the series model's force
    past its grid) reads "out of range", and the series total is given only when every segment has one."""
    c = compare_with_series(spring, model, result)

    def vals(a: FloatArray, unit: str) -> str:
        return ", ".join(f"{v:.4g} {unit}" if math.isfinite(v) else "out of range" for v in a)

    series, force = c.series_twist_rad[-1], float(c.series_force_N[-1])
    if np.all(np.isfinite(series)) and math.isfinite(force):
        model_line = f"twist {float(np.sum(series)):.4g} rad (segments {vals(series, 'rad')}), force {force:.4g} N"
    else:
        model_line = (
            f"out of range (segments {vals(series, 'rad')}; force {vals(np.array([force]), 'N')}: the model's "
            "lattice or its force grid ends before this extension)"
        )
    return (
        f"series model ({spring.spec}) at the end extension {c.stretch_mm[-1]:.4g} mm (geometric, Table S2 "
        f"presets): {model_line}\n"
        f"solver per segment (end facets measured alike): twist {vals(c.twist_rad[-1], 'rad')} at extensions "
        f"{vals(c.extension_mm[-1], 'mm')}; the lattice at those extensions: {vals(c.lattice_twist_rad[-1], 'rad')}"
    )
    return (
        f"series model ({spring.spec}) at the end extension {c.stretch_mm[-1]:.4g} mm (geometric, Table S2 "
        f"presets): {model_line}\n"
        f"solver per segment (end facets measured alike): twist {vals(c.twist_rad[-1])} rad at extensions "
        f"{vals(c.extension_mm[-1])} mm; the lattice at those extensions: {vals(c.lattice_twist_rad[-1])} rad"
    )
