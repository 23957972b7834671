"""Contact between facets, split by idea: broad phase (:mod:`.broad`), exact interpenetration test
(:mod:`.intersect`), pair laws (:mod:`.laws`, their equations and parameters; :mod:`.kernels`, compiled), the pairs
as energy terms (:mod:`.terms`) and the active set as a value (:mod:`.active`)."""

from origami_spring.solver.contact.active import (
    CONTACT_REFRESHES,
    TANGENT_SKIN_RATIO,
    VERLET_SKIN_RATIO,
    ActiveSet,
    CandidateLists,
    ContactGeometry,
    PairSet,
    merge_pairs,
    rebuild,
)
from origami_spring.solver.contact.broad import (
    facet_segments,
    facet_triangles,
    point_box_pairs,
    triangle_candidate_pairs,
)
from origami_spring.solver.contact.intersect import Interpenetration, interpenetrations, triangles_intersect
from origami_spring.solver.contact.laws import (
    CONTACT_DISTANCE_FRACTION,
    CONTACT_EDGE_FADE,
    CONTACT_PARALLEL_FADE,
    CONTACT_STIFFNESS_FACTOR,
    ContactLaw,
)
from origami_spring.solver.contact.terms import EdgeEdgeTerm, LiveWatch, NodeTriangleTerm

__all__ = [
    "CONTACT_DISTANCE_FRACTION",
    "CONTACT_EDGE_FADE",
    "CONTACT_PARALLEL_FADE",
    "CONTACT_REFRESHES",
    "CONTACT_STIFFNESS_FACTOR",
    "TANGENT_SKIN_RATIO",
    "VERLET_SKIN_RATIO",
    "ActiveSet",
    "CandidateLists",
    "ContactGeometry",
    "ContactLaw",
    "EdgeEdgeTerm",
    "Interpenetration",
    "LiveWatch",
    "NodeTriangleTerm",
    "PairSet",
    "facet_segments",
    "facet_triangles",
    "interpenetrations",
    "merge_pairs",
    "point_box_pairs",
    "rebuild",
    "triangle_candidate_pairs",
    "triangles_intersect",
]
