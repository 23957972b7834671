"""The bar-and-hinge model of a whole spring, built from the design.

Discretisation (N5B8 generalised to 2k-gon panels; Filipov et al. 2017, "Bar and hinge models for
scalable analysis of origami", IJSS 124, Sec. 3; Liu & Paulino 2017 MERLIN, n-gon panels):

* nodes: the polygon vertices plus one centre node per facet;
* bars: every polygon edge and a fan centre -> vertex (2k triangles per facet);
* fold hinges on the primary creases (wings: the centres of the two facets);
* on RIOS, fold hinges on the secondary crease w_0 - w_k: the fan bars centre -> w_0 and
  centre -> w_k lie on that long diagonal (it passes through the centre of the regular polygon),
  so the fan already triangulates the facet along it;
* bending hinges on all other fan bars (wings: the neighbouring vertices), where IOS facets buckle.

Geometry: rest lengths from :func:`~origami_spring.geometry.pattern.flat_pattern` (the cut sheet does not
stretch); start coordinates from :func:`~origami_spring.geometry.folded.fold` at the free state z~0 (Table S2
via :func:`origami_spring.mechanics.preset_params`, or a given value). The lattice facets are not
flat (ERRATA 7), so the start is not in equilibrium with the flat rest lengths: the solver relaxes
it first (:func:`origami_spring.solver.newton.relax`). Rest fold angles are the lattice's dihedral
angles at z~0.

Stiffness (Filipov et al. 2017, Eqs. 8-12; Liu & Paulino 2017), plate rigidity
``D = E t^3 / (12 (1 - nu^2))`` (N mm):

* bar ``EA = E t A_T / L0 * L0 = E t sum(A_T) / L0`` with ``sum(A_T)`` the area of the (one or two)
  fan triangles on the bar: on an equilateral lattice this gives the sheet's in-plane modulus
  ``E t`` exactly (a triangular truss of EA/L = sqrt(3)/2 E t has 2D modulus E t, nu = 1/3);
* crease ``kappa_F = D / L*`` per unit crease length, ``L*`` the crease length scale
  (Filipov 2017 Eq. 12; default ``L* = 5 t``, set it or calibrate ``kappa_F`` to a force curve);
* panel bending ``k_B = C_B D (D_p / t)^(1/3)`` with ``C_B = 0.55`` and ``D_p`` the panel
  diagonal (Filipov 2017 Eq. 11), spread along the fan: ``kappa_B = k_B / D_p`` per unit length, so
  the two fan hinges along one diagonal (length r0 each) add up to ``k_B``.

Tie models (how the k ribbons are joined; Note S4: "the boundaries of facets and the creases in
contact were tied together"):

``vertices``
    one node per lattice vertex H_s, shared by every facet that touches it (the continuum model's
    assumption; :class:`~origami_spring.geometry.topology.Topology` ids).
``creases``
    each ribbon has its own copy of every vertex (the flat pattern's vertices); the copies are merged
    only at the two ends of each primary crease, with the facets of the other ribbons whose polygon
    edge lies along that crease. In the interior every lattice vertex is an end of some crease, so
    this differs from ``vertices`` only near the two end facets, where vertices that lie on no
    crease stay separate (the end facets can open away from each other).
``ends``
    as fabricated: each ribbon has its own copy of every vertex, and the copies are merged only on
    the glued end polygons (the first and the last facet of every ribbon, where the k ribbons are
    stacked and glued at the base polygons). In between, the ribbons are joined by nothing: the
    interleave is held by contact alone (the path followers switch the penalty contact on for this
    tie), so ribbons may slide along and separate from each other.

    Its start is not the mid-surface lattice, where the ribbons touch at zero gap along every crease
    (a ribbon's crease lies on the polygon edges of the ribbons it wraps: Note S4's tied boundaries),
    but that lattice opened by the sheet thickness t where ribbons cross (:func:`layer_offset`), so
    that the gaps are positive (a barrier contact law can start there).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design, check_design
from origami_spring.geometry.folded import fold
from origami_spring.geometry.pattern import FlatPattern, flat_pattern
from origami_spring.geometry.topology import PRIMARY, SECONDARY
from origami_spring.solver.elements import BarSet, HingeSet, bar_lengths, dihedral_angles

__all__ = [
    "BENDING",
    "C_B",
    "HINGE_KINDS",
    "LAYER_TILT",
    "PRIMARY_FOLD",
    "SECONDARY_FOLD",
    "TIE_MODELS",
    "SpringModel",
    "Stiffness",
    "build_model",
    "build_model_on",
    "check_tie",
    "free_state_z",
    "layer_offset",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
TIE_MODELS: tuple[str, ...] = ("vertices", "creases", "ends")

#: Hinge kind codes (``SpringModel.hinge_kind``).
PRIMARY_FOLD, SECONDARY_FOLD, BENDING = 0, 1, 2
HINGE_KINDS: tuple[str, str, str] = ("primary", "secondary", "bending")
#: Filipov et al. 2017 panel-bending coefficient (Eq. 11).
C_B: float = 0.55
#: Tilt c of the outward move of a w_1 crease-end copy towards its facet's centre, k >= 4 (:func:`layer_offset`).
LAYER_TILT: float = 0.5


@dataclass(frozen=True)
class Stiffness:
    """Stiffness of the bar-and-hinge model.

    Attributes
    ----------
    crease_N_per_rad : float, kappa_F, crease stiffness per unit length, N mm / rad / mm.
    bending_N_per_rad : float, kappa_B, panel bending stiffness per unit fan-hinge length.
    membrane_N_per_mm : float, E t, in-plane rigidity of the sheet, N/mm.
    source : str, how the values were obtained.
    """

    crease_N_per_rad: float
    bending_N_per_rad: float
    membrane_N_per_mm: float
    source: str

    def __post_init__(self) -> None:
        for name in ("crease_N_per_rad", "bending_N_per_rad", "membrane_N_per_mm"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and 0 < v <= 1e12):
                raise invalid(name, v, "a positive finite stiffness, at most 1e12")

    @classmethod
    def from_material(cls, design: Design, *, crease_length_scale_mm: float | None = None) -> Stiffness:
        """Filipov et al. 2017 (Eqs. 11-12) from the design's E, nu, t; ``L*`` defaults to 5 t."""
        mat = design.material
        t = mat.thickness_mm
        if not t < design.side_mm:  # a thin sheet; also keeps t**3 finite (thickness 1e300 overflowed)
            raise invalid("thickness_mm", t, f"a sheet thickness below the facet side a = {design.side_mm:g} mm")
        lstar = 5.0 * t if crease_length_scale_mm is None else crease_length_scale_mm
        if not (math.isfinite(lstar) and lstar > 0):
            raise invalid("crease_length_scale_mm", lstar, "a positive finite length, mm")
        plate = mat.youngs_modulus_MPa * t**3 / (12.0 * (1.0 - mat.poisson**2))
        diag = 2.0 * design.r0_mm
        k_b = C_B * plate * (diag / t) ** (1.0 / 3.0)
        return cls(
            crease_N_per_rad=plate / lstar,
            bending_N_per_rad=k_b / diag,
            membrane_N_per_mm=mat.youngs_modulus_MPa * t,
            source=f"Filipov et al. 2017 Eqs. 11-12, L* = {lstar:g} mm, C_B = {C_B}",
        )

    def with_crease(self, crease_N_per_rad: float, source: str) -> Stiffness:
        """Same model with another crease stiffness (a calibration)."""
        if not (math.isfinite(crease_N_per_rad) and crease_N_per_rad > 0):
            raise invalid("crease_stiffness", crease_N_per_rad, "a positive finite number, N/rad")
        return Stiffness(crease_N_per_rad, self.bending_N_per_rad, self.membrane_N_per_mm, source)


@dataclass(frozen=True)
class SpringModel:
    """Nodes, bars and hinges of one spring, with its supports.

    Attributes
    ----------
    tie : "vertices", "creases" or "ends"
    z0 : float, free-state extension ratio z~0 of the start geometry.
    z0_source : str, where z0 came from ("given", Table S2).
    x0 : (N, 3) float, start (lattice) node coordinates at z~0, mm.
    bars : BarSet, rest lengths from the flat pattern.
    bar_kind : (B,) int, 0 polygon edge, 1 fan bar.
    bar_facet : (B,) int, facet of the bar (the first one for a crease bar).
    lattice_length_mm : (B,) float, bar lengths in the start (lattice) geometry, mm.
    hinges : HingeSet, rest angles from the start geometry.
    hinge_kind : (H,) int, PRIMARY_FOLD, SECONDARY_FOLD or BENDING.
    facet_nodes : (F, 2k) int, node ids of each facet's vertices.
    facet_centre : (F,) int, centre node of each facet.
    bottom_centre, top_centre : int, centre nodes of the end facets (layers 0 and 2kn-1).
    bottom_anchor, top_anchor : int, vertex w_0 of each end facet (locks rotation about the axis).
    """

    design: Design
    tie: str
    z0: float
    z0_source: str
    stiffness: Stiffness
    x0: FloatArray
    bars: BarSet
    bar_kind: IntArray
    bar_facet: IntArray
    lattice_length_mm: FloatArray
    hinges: HingeSet
    hinge_kind: IntArray
    facet_nodes: IntArray
    facet_centre: IntArray
    bottom_centre: int
    top_centre: int
    bottom_anchor: int
    top_anchor: int

    @property
    def n_nodes(self) -> int:
        return int(self.x0.shape[0])

    @property
    def n_dofs(self) -> int:
        return 3 * self.n_nodes

    def end_length_mm(self, x: FloatArray) -> float:
        """Axial distance between the end facets' centres at ``x`` (N, 3) mm: the spring's length, mm."""
        return float(x[self.top_centre, 2] - x[self.bottom_centre, 2])


def free_state_z(design: Design, z0: float | None = None) -> tuple[float, str]:
    """The free state z~0: ``z0`` if given, else Table S2 through the mechanics module."""
    if z0 is not None:
        if not (math.isfinite(z0) and 0.0 < z0 < 1.0):
            raise invalid("z0", z0, "a number in (0, 1)")
        return float(z0), "given"
    from origami_spring.mechanics import preset_params

    try:
        return float(preset_params(design).z0), "Table S2 (mechanics.preset_params)"
    except ValueError:
        raise invalid("z0", None, f"a free state z~0 in (0, 1) (Table S2 has none for {design.name})") from None


def _crease_ties(pat: FlatPattern) -> IntArray:
    """(P, 2) flat-vertex pairs joined by the ``creases`` tie: the two ends of every primary crease with the
    copies on the facets of the other ribbons whose polygon edge lies along that crease (the facets between
    the crease's two facets)."""
    top = pat.topology
    flat_of = np.full((int(top.faces_ribbon.max()) + 1, top.n_vertices), -1, dtype=np.int64)  # (ribbon, vertex)
    flat_of[top.faces_ribbon[:, None], top.faces_vertices] = pat.faces_vertices
    prim = top.edges_of(PRIMARY)
    f, g = top.edges_faces[prim].T
    between = np.concatenate([np.arange(a + 1, b) for a, b in zip(f.tolist(), g.tolist(), strict=True)])
    crease = np.repeat(prim, g - f - 1)  # the crease of each facet in between
    ends = top.edges_vertices[crease]  # (T, 2)
    own, other = flat_of[top.edges_ribbon[crease, None], ends], flat_of[top.faces_ribbon[between, None], ends]
    return np.column_stack([own.ravel(), other.ravel()])


def _end_ties(pat: FlatPattern) -> IntArray:
    """(P, 2) flat-vertex pairs joined by the ``ends`` tie: on the first and the last facet of every ribbon
    (the glued end polygons), every copy of a spring vertex with its first one."""
    top = pat.topology
    ends = (top.faces_index == 0) | (top.faces_index == top.faces_index.max())
    flat, fold = pat.faces_vertices[ends].ravel(), top.faces_vertices[ends].ravel()
    _, first, inverse = np.unique(fold, return_index=True, return_inverse=True)
    return np.column_stack([flat[first][inverse.ravel()], flat])


def layer_offset(pat: FlatPattern, facet_nodes: IntArray, x: FloatArray, thickness_mm: float) -> FloatArray:
    """Displacements (V, 3) mm of the vertex nodes ``x`` (V, 3) of an ``ends`` model that open the mid-surface
    lattice by the sheet thickness t where ribbons cross (module docstring, tie ``ends``).

    ``facet_nodes`` (F, 2k): node ids of the facets' vertices (one node per flat vertex, except the glued end
    polygons, whose shared nodes do not move). A crease-end copy (its flat vertex on two facets of its
    ribbon) moves out of the wedge of its two panels by ``-t b``, ``b`` the unit sum of the panels' in-plane
    unit normals to the crease (pointing into each panel, towards its centre); a copy on one facet (a vertex
    w_2 ... w_{k-1} lying along another ribbon's crease, inside that crease's wedge) moves into its facet by
    ``t u``, ``u`` the unit vector towards the facet's centre (the vertices' mean). The interleave's layer
    order decides the directions: at a lattice vertex H_s the ribbon whose crease ends there wraps the facets
    of the other ribbons in between (layers s-k ... s), so its copy goes outwards and theirs inwards. The
    wedge interiors are then free of the other ribbons' nodes.

    For k >= 4 (IOS-8) the crease-end copy that is w_1 of a facet (at the end of that facet's crease w_0 - w_1,
    where its polygon edge w_1 - w_2 runs along the next ribbon's crease) moves along ``-(b + c u)`` instead,
    normalised to t, ``u`` the unit vector towards that facet's centre, ``c`` = :data:`LAYER_TILT`: with ``-b``
    alone the fan triangle of the wrapped edge w_{k-1} - w_k of the next facet pokes through the wrapping
    panel next to its crease end (IOS-8 n = 2: 20 crossing triangle pairs at the start, which then does not
    relax). For k <= 3 the bisector alone leaves no crossing and is kept.
    """
    fv = pat.faces_vertices
    n_flat = pat.vertices_coords.shape[0]
    node_of = np.full(n_flat, -1, dtype=np.int64)
    node_of[fv.ravel()] = facet_nodes.ravel()
    copies = np.bincount(node_of, minlength=x.shape[0])
    centre = x[facet_nodes].mean(axis=1)
    k = fv.shape[1] // 2
    facets_of: dict[int, list[int]] = {}
    w1_of: dict[int, int] = {}  # flat vertex -> the facet it is w_1 of
    for f in range(fv.shape[0]):
        for v in fv[f]:
            facets_of.setdefault(int(v), []).append(f)
        w1_of[int(fv[f, 1])] = f
    disp = np.zeros_like(x)
    for v, fs in facets_of.items():
        node = int(node_of[v])
        if copies[node] != 1:
            continue
        p = x[node]
        if len(fs) == 2:
            other = next(int(u) for u in set(fv[fs[0]].tolist()) & set(fv[fs[1]].tolist()) if u != v)
            e = x[node_of[other]] - p
            e /= np.linalg.norm(e)
            inward = [(w := centre[f] - p) - (w @ e) * e for f in fs]
            b = sum(u / np.linalg.norm(u) for u in inward)
            if k >= 4 and v in w1_of:
                u = centre[w1_of[v]] - p
                b = b / np.linalg.norm(b) + LAYER_TILT * u / np.linalg.norm(u)
            disp[node] = -thickness_mm * b / np.linalg.norm(b)
        else:
            u = centre[fs[0]] - p
            disp[node] = thickness_mm * u / np.linalg.norm(u)
    return disp


def check_tie(tie: object) -> str:
    """``tie`` if it is one of :data:`TIE_MODELS`, else :class:`InvalidParameterError` naming it."""
    if not isinstance(tie, str) or tie not in TIE_MODELS:
        raise invalid("tie", tie, "one of " + ", ".join(TIE_MODELS))
    return tie


def build_model(
    design: Design,
    *,
    tie: str = "vertices",
    z0: float | None = None,
    stiffness: Stiffness | None = None,
) -> SpringModel:
    """Build the bar-and-hinge model of ``design`` with the ``tie`` model (module docstring), from the free
    state ``z0`` (default Table S2's) and ``stiffness`` (default :meth:`Stiffness.from_material`)."""
    design = check_design(design)
    check_tie(tie)
    z_start, z_source = free_state_z(design, z0)
    return build_model_on(
        design, tie, z_start, z_source, Stiffness.from_material(design) if stiffness is None else stiffness
    )


def build_model_on(
    design: Design,
    tie: str,
    z_start: float,
    z_source: str,
    stiff: Stiffness,
    faces_coords: FloatArray | None = None,
    rigidized_faces: NDArray[np.bool_] | None = None,
    mirrored: bool = False,
) -> SpringModel:
    """:func:`build_model` with checked arguments, on a given geometry (a run of a segmented spring).

    ``faces_coords`` (F, 2k, 3) mm: each facet's vertex positions, taken as they are (default: the
    design's fold at ``z_start``, opened by :func:`layer_offset` for tie ``ends``); ``rigidized_faces``
    (F,) bool: the facets whose fan hinges along w_0 - w_k are secondary folds (default: every facet
    of a RIOS design); ``mirrored``: every hinge lists its wings the other way round, (l, j, k, i).
    """
    pat = flat_pattern(design)
    top = pat.topology
    k = design.k
    nf = top.n_faces
    vf = pat.vertices_coords.shape[0]

    # flat vertex -> node id
    if tie == "vertices":
        flat_to_node = pat.vertices_folded
        n_vertex_nodes = top.n_vertices
        node_folded = np.arange(top.n_vertices)
    else:
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import connected_components

        pairs = _crease_ties(pat) if tie == "creases" else _end_ties(pat)
        ties = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(vf, vf))
        # components numbered in the order of their lowest flat vertex, which is the node's folded vertex
        n_vertex_nodes, labels = connected_components(ties, directed=False)
        flat_to_node = labels.astype(np.int64)
        node_folded = pat.vertices_folded[np.unique(flat_to_node, return_index=True)[1]]
    centre = n_vertex_nodes + np.arange(nf, dtype=np.int64)
    facet_nodes = flat_to_node[pat.faces_vertices]  # (F, 2k)
    x0 = np.empty((n_vertex_nodes + nf, 3))
    if faces_coords is not None:
        x0[facet_nodes] = faces_coords
    else:
        x0[:n_vertex_nodes] = fold(design, z_start).vertices_coords[0][node_folded]
        if tie == "ends":
            x0[:n_vertex_nodes] += layer_offset(pat, facet_nodes, x0[:n_vertex_nodes], design.material.thickness_mm)
    x0[n_vertex_nodes:] = x0[facet_nodes].mean(axis=1)

    # flat geometry (2D) of every node of every facet, for rest lengths
    flat_xy = pat.vertices_coords[pat.faces_vertices]  # (F, 2k, 2)
    flat_c = flat_xy.mean(axis=1)  # (F, 2)

    # --- bars ----------------------------------------------------------------------------
    tri_area = 0.5 * design.side_mm * design.apothem_mm  # each fan triangle of a regular 2k-gon
    poly_edges = np.flatnonzero(top.edges_kind != SECONDARY)
    e_nodes = flat_to_node[pat.edges_vertices[poly_edges]]
    e_xy = pat.vertices_coords[pat.edges_vertices[poly_edges]]
    e_len = np.linalg.norm(e_xy[:, 1] - e_xy[:, 0], axis=1)
    e_tris = np.where(top.edges_kind[poly_edges] == PRIMARY, 2.0, 1.0)
    fan_nodes = np.column_stack([np.repeat(centre, 2 * k), facet_nodes.ravel()])
    fan_len = np.linalg.norm(flat_xy - flat_c[:, None, :], axis=-1).ravel()
    bar_nodes = np.concatenate([e_nodes, fan_nodes]).astype(np.int64)
    rest = np.concatenate([e_len, fan_len])
    n_tris = np.concatenate([e_tris, np.full(fan_len.size, 2.0)])
    ea = stiff.membrane_N_per_mm * n_tris * tri_area / rest
    bar_kind = np.r_[np.zeros(e_len.size), np.ones(fan_len.size)].astype(np.int64)
    bar_facet = np.r_[top.edges_faces[poly_edges, 0], np.repeat(np.arange(nf), 2 * k)].astype(np.int64)
    bars = BarSet(nodes=bar_nodes, rest_length_mm=rest, ea_N=ea)

    # --- hinges --------------------------------------------------------------------------
    prim = top.edges_of(PRIMARY)
    pf = top.edges_faces[prim]
    h_prim = np.column_stack([centre[pf[:, 0]], flat_to_node[pat.edges_vertices[prim]], centre[pf[:, 1]]])
    ring = np.broadcast_to(centre[:, None], facet_nodes.shape)  # fan hinge m: wings w_{m-1}, w_{m+1}, axis c-w_m
    h_fan = np.stack([np.roll(facet_nodes, 1, axis=1), ring, facet_nodes, np.roll(facet_nodes, -1, axis=1)], axis=-1)
    h_fan = h_fan.reshape(-1, 4)
    fan_kind = np.full((nf, 2 * k), BENDING, dtype=np.int64)
    rigid = np.full(nf, design.rigidized) if rigidized_faces is None else rigidized_faces
    fan_kind[:, [0, k]] = np.where(rigid[:, None], SECONDARY_FOLD, BENDING)
    hinge_nodes = np.concatenate([h_prim, h_fan]).astype(np.int64)
    if mirrored:
        hinge_nodes = np.ascontiguousarray(hinge_nodes[:, [3, 1, 2, 0]])
    hinge_kind = np.r_[np.full(prim.size, PRIMARY_FOLD), fan_kind.ravel()].astype(np.int64)
    length = np.r_[np.full(prim.size, design.side_mm), fan_len]
    kappa = np.where(hinge_kind == BENDING, stiff.bending_N_per_rad, stiff.crease_N_per_rad)
    hinges = HingeSet(
        nodes=hinge_nodes, rest_angle=dihedral_angles(x0, hinge_nodes), length_mm=length, stiffness_per_length=kappa
    )
    return SpringModel(
        design=design,
        tie=tie,
        z0=z_start,
        z0_source=z_source,
        stiffness=stiff,
        x0=x0,
        bars=bars,
        bar_kind=bar_kind,
        bar_facet=bar_facet,
        lattice_length_mm=bar_lengths(x0, bars),
        hinges=hinges,
        hinge_kind=hinge_kind,
        facet_nodes=facet_nodes,
        facet_centre=centre,
        bottom_centre=int(centre[0]),
        top_centre=int(centre[-1]),
        bottom_anchor=int(facet_nodes[0, 0]),
        top_anchor=int(facet_nodes[-1, 0]),
    )


def check_model(value: object, name: str = "model") -> SpringModel:
    """``value`` if it is a :class:`SpringModel`, else the project's error (the public boundary)."""
    if not isinstance(value, SpringModel):
        raise invalid(name, value, "a SpringModel (from origami_spring.build_model(design))")
    return value
