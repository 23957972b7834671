"""The meshes the page draws: folded spring, flat pattern and simulated frames, packed as binary.

Facet and edge ids are :class:`~origami_spring.geometry.topology.Topology`'s in the folded mesh,
the flat pattern and the solver's ``facet_nodes``, so one id highlights the same facet everywhere.
"""

from __future__ import annotations

import numpy as np

from origami_spring.geometry.design import DESCRIPTIONS, Design
from origami_spring.geometry.folded import fold
from origami_spring.geometry.pattern import flat_pattern
from origami_spring.studio.packing import pack

__all__ = ["ASSIGNMENT_CODES", "frame_bytes", "mesh_bytes"]

#: edges_assignment letters -> the uint8 codes sent to the page.
ASSIGNMENT_CODES: dict[str, int] = {"B": 0, "M": 1, "V": 2}


def _assignment_codes(letters: np.ndarray) -> np.ndarray:
    out = np.zeros(letters.shape, dtype=np.uint8)
    for letter, code in ASSIGNMENT_CODES.items():
        out[letters == letter] = code
    return out


def mesh_bytes(design: Design, z: float) -> bytes:
    """Topology, flat pattern and the folded vertices at z~, one binary message.

    Arrays: ``vertices_coords`` (V, 3) float32 mm; ``faces_vertices`` (F, 2k) int32;
    ``faces_ribbon`` (F,) uint8; ``edges_vertices`` (E, 2) int32; ``edges_assignment`` (E,) uint8
    (0 B, 1 M, 2 V); ``flat_vertices_coords`` (Vf, 2) float32 mm; ``flat_faces_vertices`` (F, 2k) int32;
    ``flat_edges_vertices`` (E, 2) int32. The header carries the design and ``length_scale_mm``
    (dz/dz~ of Eq. 5 in each description).
    """
    folded = fold(design, z)
    pat = flat_pattern(design)
    top = pat.topology
    header = {
        "type": design.name,
        "k": design.k,
        "cells": design.cells,
        "r0_mm": design.r0_mm,
        "side_mm": design.side_mm,
        "z": float(folded.z[0]),
        "length_scale_mm": {d: design.length_scale_mm(d) for d in DESCRIPTIONS},
    }
    return pack(
        header,
        {
            "vertices_coords": folded.vertices_coords[0].astype(np.float32),
            "faces_vertices": top.faces_vertices.astype(np.int32),
            "faces_ribbon": top.faces_ribbon.astype(np.uint8),
            "edges_vertices": top.edges_vertices.astype(np.int32),
            "edges_assignment": _assignment_codes(top.edges_assignment),
            "flat_vertices_coords": pat.vertices_coords.astype(np.float32),
            "flat_faces_vertices": pat.faces_vertices.astype(np.int32),
            "flat_edges_vertices": pat.edges_vertices.astype(np.int32),
        },
    )


def frame_bytes(design: Design, z: float) -> bytes:
    """The folded vertices at z~ only: ``vertices_coords`` (V, 3) float32, mm."""
    folded = fold(design, z)
    return pack({"z": float(folded.z[0])}, {"vertices_coords": folded.vertices_coords[0].astype(np.float32)})
