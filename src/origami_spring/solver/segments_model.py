"""The bar-and-hinge model of a segmented spring of one chirality.

A run of one chirality has exactly the combinatorics of the uniform spring of its total cells
(:func:`~origami_spring.geometry.segmented.run_topology`), so its model is :func:`build_model` of
the carrier design (k, a, total cells; RIOS when any segment is) with one change: in the facets of
IOS segments the two fan hinges along the secondary diagonal w_0 - w_k are bending hinges (panel
bending stiffness kappa_B, the IOS behaviour) instead of secondary fold hinges. Each segment
starts at its own free state z~0 (Table S2 of its type; or every one at the given ``z0``): the
start nodes are :func:`~origami_spring.geometry.segmented.fold_segments` at those z~ (the shared
joint vertices at the mean of the two segments' positions), the rest fold angles and lattice
lengths are measured there, and ``SpringModel.z0`` is the length-weighted mean
``sum(lambda l_f z~0_i) / sum(lambda l_f)`` (paper description) that the path followers' z~ <-> mm
conversions use.

A left-handed spring starts from the mirror image (y -> -y, as ``fold_segments`` places it): bar
lengths, hinge energies and supports are unchanged by the reflection and the twist changes sign.

A chirality flip (two end polygons glued face to face) is not modelled: :func:`build_segments_model`
refuses it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.segments import SpringDesign
from origami_spring.solver.elements import dihedral_angles
from origami_spring.solver.model import BENDING, SECONDARY_FOLD, SpringModel, Stiffness, build_model, free_state_z

__all__ = ["build_segments_model", "carrier_design", "series_at_extension"]


def carrier_design(spring: SpringDesign) -> Design:
    """k, a and total cells of ``spring``; RIOS when any segment is."""
    return Design(
        k=spring.k, side_mm=spring.side_mm, cells=spring.cells, rigidized=any(s.rigidized for s in spring.segments)
    )


def build_segments_model(
    spring: SpringDesign,
    *,
    tie: str = "vertices",
    z0: float | None = None,
    stiffness: Stiffness | None = None,
    design: Design | None = None,
) -> SpringModel:
    """Build the bar-and-hinge model of a one-chirality ``spring`` (module docstring).

    Parameters
    ----------
    spring : SpringDesign, segments of one chirality.
    tie, z0, stiffness : as :func:`~origami_spring.solver.model.build_model`.
    design : the carrier design with its material (default :func:`carrier_design`); k, a, cells
        and rigidization must be the carrier's.
    """
    if len(spring.runs()) > 1:
        raise invalid(
            "--segments",
            spring.spec,
            "segments of one chirality for simulate (a glued chirality flip is not modelled by the solver)",
        )
    carrier = carrier_design(spring)
    if design is None:
        design = carrier
    elif (design.k, design.side_mm, design.cells, design.rigidized) != (
        carrier.k,
        carrier.side_mm,
        carrier.cells,
        carrier.rigidized,
    ):
        raise invalid("design", design.name, f"the carrier design {carrier.name} n = {carrier.cells}")
    designs = spring.designs()
    starts = [free_state_z(d, z0) for d in designs]
    z_start = np.array([z for z, _ in starts])
    weights = np.array([d.length_scale_mm("paper") for d in designs])
    z_mean = float(np.sum(weights * z_start) / np.sum(weights))
    source = starts[0][1] if z0 is not None or len(set(z_start.tolist())) == 1 else "Table S2 per segment"
    model = build_model(design, tie=tie, z0=z_mean, stiffness=stiffness)
    from origami_spring.geometry.segmented import fold_segments, run_topology

    folded = fold_segments(spring, z_start[None, :]).vertices_coords[0]  # (V, 3), run-local ids
    top, _ = run_topology(spring, 0, len(spring.segments))
    x0 = model.x0.copy()
    x0[model.facet_nodes] = folded[top.faces_vertices]
    x0[model.facet_centre] = x0[model.facet_nodes].mean(axis=1)
    k = spring.k
    n_fan = model.facet_nodes.shape[0] * 2 * k
    n_prim = model.hinge_kind.size - n_fan
    face_ios = np.repeat([not s.rigidized for s in spring.segments], [2 * k * s.cells for s in spring.segments])
    kind = model.hinge_kind.copy()
    fan_kind = kind[n_prim:].reshape(-1, 2 * k)
    fan_kind[face_ios[:, None] & (fan_kind == SECONDARY_FOLD)] = BENDING
    kind[n_prim:] = fan_kind.ravel()
    kappa = np.where(kind == BENDING, model.stiffness.bending_N_per_rad, model.stiffness.crease_N_per_rad)
    hinges = replace(model.hinges, stiffness_per_length=kappa, rest_angle=dihedral_angles(x0, model.hinges.nodes))
    b = model.bars.nodes
    lattice = np.linalg.norm(x0[b[:, 1]] - x0[b[:, 0]], axis=1)
    return replace(model, hinge_kind=kind, hinges=hinges, x0=x0, lattice_length_mm=lattice, z0=z_mean, z0_source=source)


#: Force grid of :func:`series_at_extension`, N (0 and 4000 log-spaced values from 1e-5 to 1e3).
_FORCE_GRID_N = np.r_[0.0, np.geomspace(1e-5, 1e3, 4000)]


def series_at_extension(spring: SpringDesign, extension_mm: float) -> tuple[float, float]:
    """(twist_rad, force_N) of the series model at a geometric end extension from the free state.

    The series equilibrium (:func:`~origami_spring.mechanics.series.series_equilibrium`, Table S2
    presets, paper force description) on a force grid; the extension and the signed twist from
    the unloaded state (every segment at its z~0) are in the geometric description (the lattice,
    ERRATA 5-6), which the uniform IOS-4 solver follows best (docs/solver.md), and are
    interpolated at ``extension_mm`` (mm, >= 0; NaN beyond the grid's largest extension).
    """
    from origami_spring.mechanics.series import series_equilibrium

    st = series_equilibrium(spring, _FORCE_GRID_N)
    ext = st.length_mm_geometric.sum(axis=1)
    ext = ext - ext[0]
    tw = st.twist_rad("geometric")
    tw = tw - tw[0]
    if not 0.0 <= extension_mm <= ext[-1]:
        return float("nan"), float("nan")
    return float(np.interp(extension_mm, ext, tw)), float(np.interp(extension_mm, ext, _FORCE_GRID_N))
