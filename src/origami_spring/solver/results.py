"""Tables, summaries, snap-through events and deformed meshes from a traced path.

Extension ratios: ``z`` is the paper's extension ratio, Eq. 5 with the
preset lambda, counted from the free state: ``z = z~0 + (L - L_free) / (lambda l_f)`` (the FEA
reached z~ = 0.8 with 150 mm of stretch, ERRATA 6). ``z_geometric`` is the lattice's own value,
``z~0 + (L - L_free) / (2 k n a (k-1)/(k+1))`` (the lattice's rise per unit z~, ERRATA 6), left
empty (NaN) where it reaches 1: beyond that no lattice state has the simulated length.
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import asdict, dataclass
from operator import attrgetter
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.export.mesh import triangulate
from origami_spring.io import atomic_write_bytes, atomic_write_text, check_output_path
from origami_spring.ranges import check_index
from origami_spring.solver.elements import bar_energy, bar_lengths, hinge_energy
from origami_spring.solver.model import HINGE_KINDS, PRIMARY_FOLD, SpringModel
from origami_spring.solver.result import PathResult

if TYPE_CHECKING:
    import trimesh

__all__ = [
    "CSV_COLUMNS",
    "MESH_SUFFIXES",
    "SnapThrough",
    "compute_columns",
    "facet_fields",
    "path_table",
    "snap_throughs",
    "summary",
    "write_deformed_mesh",
    "write_energy_map_png",
    "write_path_csv",
    "write_summary",
    "z_from_length",
]

FloatArray = NDArray[np.float64]

#: Per-increment CSV columns (the simulate contract), then ``z_geometric``, ``energy_contact_mJ`` (penalty
#: contact, 0 when off) and ``hinge_pass_through`` (hinges whose panels passed through each other).
#: ``interpenetrations`` counts intersecting fan-triangle pairs (:func:`.contact.interpenetrations`).
CSV_COLUMNS: tuple[str, ...] = (
    "step",
    "z",
    "length_mm",
    "twist_rad",
    "force_N",
    "torque_Nmm",
    "energy_fold_mJ",
    "energy_bend_mJ",
    "energy_stretch_mJ",
    "iterations",
    "residual",
    "converged",
    "interpenetrations",
    "z_geometric",
    "energy_contact_mJ",
    "hinge_pass_through",
)
MESH_SUFFIXES: tuple[str, ...] = (".glb", ".ply")


def z_from_length(model: SpringModel, length_mm: FloatArray, free_length_mm: float) -> tuple[FloatArray, FloatArray]:
    """(z paper, z geometric) for simulated lengths (m,) mm (Eq. 5 through :meth:`Design.z_from_stretch`);
    geometric NaN where >= 1."""
    d = model.design
    dl = np.asarray(length_mm, dtype=np.float64) - free_length_mm
    z_paper = np.asarray(d.z_from_stretch(dl, model.z0, "paper"))
    z_geo = np.asarray(d.z_from_stretch(dl, model.z0, "geometric"))  # lattice rise per unit z~
    return z_paper, np.where(z_geo < 1.0, z_geo, np.nan)


#: Column -> the :class:`Increment` attribute it reads (``z`` and ``z_geometric`` are computed from ``length_mm``).
_INCREMENT_ATTRS: dict[str, str] = {
    **{c: c for c in ("step", "stretch_mm", "length_mm", "twist_rad", "force_N", "torque_Nmm", "iterations")},
    **{c: c for c in ("converged", "interpenetrations", "hinge_pass_through")},
    "residual": "residual_N",
    **{f"energy_{p}_mJ": f"energy.{p}_mJ" for p in ("fold", "bend", "stretch", "contact")},
}


def compute_columns(result: PathResult) -> dict[str, FloatArray]:
    """Columns of :data:`CSV_COLUMNS` and ``stretch_mm``, each (m,) over the converged increments
    (``interpenetrations`` NaN where not checked); use :attr:`PathResult.columns`, which computes them once."""
    inc = result.increments
    cols = {name: np.array([attrgetter(a)(i) for i in inc], dtype=float) for name, a in _INCREMENT_ATTRS.items()}
    cols["z"], cols["z_geometric"] = z_from_length(result.model, cols["length_mm"], inc[0].length_mm)
    cols["interpenetrations"][cols["interpenetrations"] < 0] = np.nan
    return {name: cols[name] for name in (*CSV_COLUMNS, "stretch_mm")}


def path_table(result: PathResult) -> dict[str, FloatArray]:
    """Columns of :data:`CSV_COLUMNS` (and ``stretch_mm``), each (m,): :attr:`PathResult.columns`."""
    return result.columns


def _csv_cell(name: str, v: float) -> str:
    if name == "converged":
        return "true" if v else "false"
    if math.isnan(v):
        return ""
    return str(int(v)) if name in ("step", "iterations", "interpenetrations", "hinge_pass_through") else f"{v:.10g}"


def _csv_text(cols: dict[str, FloatArray]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    w.writerows([_csv_cell(name, float(cols[name][r])) for name in CSV_COLUMNS] for r in range(len(cols["step"])))
    return buf.getvalue()


def write_path_csv(result: PathResult, path: str | Path) -> Path:
    """Write the per-increment CSV atomically."""
    p = check_output_path(path, (".csv",))
    return atomic_write_text(p, _csv_text(path_table(result)))


@dataclass(frozen=True)
class SnapThrough:
    """A force drop along the path.

    Attributes
    ----------
    step : int, the increment after the drop.
    stretch_mm : float, end displacement where it happened, mm.
    z : float, paper extension ratio there.
    force_before_N, force_after_N : float, N.
    """

    step: int
    stretch_mm: float
    z: float
    force_before_N: float
    force_after_N: float

    @property
    def drop_N(self) -> float:
        return self.force_before_N - self.force_after_N


def snap_throughs(result: PathResult, *, min_drop_N: float | None = None) -> list[SnapThrough]:
    """Force drops while stretching (tension increasing): each is one snap-through.

    ``min_drop_N`` defaults to 1 % of the largest |force| on the path.
    """
    cols = path_table(result)
    f = cols["force_N"]
    sign = 1.0 if result.increments[-1].stretch_mm >= 0 else -1.0
    tol = 0.01 * float(np.abs(f).max()) if min_drop_N is None else min_drop_N
    after = (np.flatnonzero(sign * (f[:-1] - f[1:]) > tol) + 1).tolist()
    inc = result.increments
    return [
        SnapThrough(inc[i].step, inc[i].stretch_mm, float(cols["z"][i]), float(f[i - 1]), float(f[i])) for i in after
    ]


def facet_fields(model: SpringModel, x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Per-facet max |bar strain| (F,) and strain-energy density (F,) mJ/mm^2 at ``x`` (N, 3) mm.

    Bar and bending-hinge energy goes to the facet of the element; crease energy is split between
    the two facets of the crease.
    """
    nf = model.facet_nodes.shape[0]
    strain = np.abs(bar_lengths(x, model.bars) / model.bars.rest_length_mm - 1.0)
    fs = np.zeros(nf)
    np.maximum.at(fs, model.bar_facet, strain)
    energy = np.zeros(nf)
    np.add.at(energy, model.bar_facet, bar_energy(x, model.bars, hessian=False).energy_mJ)
    he = hinge_energy(x, model.hinges, hessian=False).energy_mJ
    facet_of = np.full(model.n_nodes, -1)
    facet_of[model.facet_centre] = np.arange(nf)
    crease = model.hinge_kind == PRIMARY_FOLD  # wings: the two facets' centres; fan hinges: axis from the centre
    np.add.at(energy, facet_of[model.hinges.nodes[crease][:, [0, 3]]].ravel(), np.repeat(0.5 * he[crease], 2))
    np.add.at(energy, facet_of[model.hinges.nodes[~crease, 1]], he[~crease])
    return fs, energy / model.design.facet_area_mm2


def _colormap(values: FloatArray) -> NDArray[np.uint8]:
    from matplotlib import colormaps

    v = np.asarray(values, dtype=float)
    top = float(v.max()) if v.size and v.max() > 0 else 1.0
    rgba = colormaps["viridis"](np.clip(v / top, 0.0, 1.0))
    return np.asarray(np.round(rgba * 255), dtype=np.uint8)


def deformed_trimesh(model: SpringModel, x: FloatArray, field: str = "energy") -> trimesh.Trimesh:
    """Triangulated deformed spring, each facet coloured by ``field`` ("energy" density or "strain")."""
    strain, density = facet_fields(model, x)
    values = density if field == "energy" else strain
    tris, owner = triangulate(model.facet_nodes)
    import trimesh  # loaded on first use: a heavy import

    return trimesh.Trimesh(vertices=x, faces=tris, face_colors=_colormap(values)[owner], process=False)


def write_deformed_mesh(result: PathResult, path: str | Path, *, field: str = "energy", index: int = -1) -> Path:
    """Write the deformed mesh of increment ``index`` (GLB or PLY, per-facet colours; negative counts from the end)."""
    p = check_output_path(path, MESH_SUFFIXES)
    if not result.increments:
        got = f"a path with no recorded point ({result.outcome.value})"
        raise invalid("result", got, "a path with at least one recorded point")
    index = check_index("index", index, len(result.increments), "recorded points")
    mesh = deformed_trimesh(result.model, result.increments[index].x, field)
    if p.suffix.lower() == ".glb":
        import trimesh

        data = bytes(trimesh.Scene(mesh).export(file_type="glb"))
    else:
        buf = io.BytesIO()
        mesh.export(buf, file_type="ply")
        data = buf.getvalue()
    return atomic_write_bytes(p, data)


def summary(result: PathResult) -> dict[str, object]:
    """JSON-ready summary: sizes, timings, convergence, max strain and where, snaps."""
    m = result.model
    last = result.increments[-1]
    # the largest bar strain over the whole path (the end of loading for an out-and-back run)
    worst = max(result.increments, key=lambda inc: inc.max_strain)
    strain = bar_lengths(worst.x, m.bars) / m.bars.rest_length_mm - 1.0
    b = int(np.argmax(np.abs(strain)))
    t = result.timing
    cols = path_table(result)
    counts = {name: int(np.count_nonzero(m.hinge_kind == i)) for i, name in enumerate(HINGE_KINDS)}
    return {
        "type": m.design.name,
        "r0_mm": m.design.r0_mm,
        "cells": m.design.cells,
        "tie": m.tie,
        "twist": str(getattr(result.options, "twist", "free")),
        "z0": m.z0,
        "z0_source": m.z0_source,
        "stiffness": asdict(m.stiffness),
        "nodes": m.n_nodes,
        "dofs": m.n_dofs,
        "elements": {"bars": int(m.bars.nodes.shape[0]), "hinges": counts},
        "increments": len(result.increments) - 1,
        "complete": result.complete,
        "outcome": result.outcome.value,
        "message": result.message,
        "ms_per_iteration": result.ms_per_iteration,
        # every increment of the requested path converged (only converged points are ever recorded)
        "all_converged": result.complete,
        "cuts": result.cuts,
        "newton_iterations": result.newton_iterations,
        "relax_iterations": result.relax_iterations,
        # the Newton iterations allowed per increment (the sliding ribbons' tie takes more)
        "max_iterations": int(getattr(result.options, "max_iterations", 0)),
        "wall_time_s": t.total_s,
        "assembly_s": t.assembly_s,
        "solve_s": t.solve_s,
        "assembly_share": t.assembly_s / t.total_s if t.total_s > 0 else 0.0,
        "solve_share": t.solve_s / t.total_s if t.total_s > 0 else 0.0,
        "free_length_mm": result.increments[0].length_mm,
        "final": {
            "stretch_mm": last.stretch_mm,
            "z": float(cols["z"][-1]),
            "force_N": last.force_N,
            "twist_rad": last.twist_rad,
            "torque_Nmm": last.torque_Nmm,
        },
        "max_bar_strain": {
            "value": float(strain[b]),
            "bar": b,
            "facet": int(m.bar_facet[b]),
            "kind": "fan" if m.bar_kind[b] else "polygon edge",
            "step": worst.step,
            "stretch_mm": worst.stretch_mm,
        },
        "max_interpenetrations": int(np.nanmax(cols["interpenetrations"])),
        "interpenetrations_checked": "every increment"
        if getattr(result.options, "check_contact", False)
        else "start and end",
        "interpenetration": _interpenetration_summary(result, cols),
        "contact": bool(getattr(result.options, "contact", False)),
        "max_hinge_pass_through": int(cols["hinge_pass_through"].max()),
        "snap_throughs": [
            {"step": s.step, "stretch_mm": s.stretch_mm, "z": s.z, "force_drop_N": s.drop_N}
            for s in snap_throughs(result)
        ],
    }


def _interpenetration_summary(result: PathResult, cols: dict[str, FloatArray]) -> dict[str, object]:
    """Where facets interpenetrate: increments affected and the worst pairs at the worst increment."""
    from origami_spring.solver.contact import interpenetrations

    counts = np.nan_to_num(cols["interpenetrations"], nan=-1.0)
    worst = int(np.argmax(counts))
    ip = interpenetrations(result.model, result.increments[worst].x)
    fn = result.model.facet_nodes
    shared = np.array([bool(set(fn[f].tolist()) & set(fn[g].tolist())) for f, g in ip.facets], dtype=bool).reshape(-1)
    hit = np.flatnonzero(counts > 0)
    return {
        "increments_with_interpenetration": int(hit.size),
        "z_range": [float(cols["z"][hit].min()), float(cols["z"][hit].max())] if hit.size else None,
        "worst_step": int(result.increments[worst].step),
        "worst_z": float(cols["z"][worst]),
        "pairs_at_worst": ip.count,
        "pairs_of_facets_sharing_a_vertex": int(np.count_nonzero(shared)),
        "pairs_of_non_adjacent_facets": int(np.count_nonzero(~shared)),
        "facet_pairs": sorted({(int(f), int(g)) for f, g in ip.facets})[:20],
        "worst_pairs": ip.worst(5),
    }


def write_summary(result: PathResult, path: str | Path, extra: dict[str, object] | None = None) -> Path:
    """Write :func:`summary` (with the keys of ``extra`` added, e.g. an arc-length run's jumps) as JSON
    atomically."""
    p = check_output_path(path, (".json",))
    return atomic_write_text(p, json.dumps({**summary(result), **(extra or {})}, indent=2, allow_nan=False) + "\n")


def write_energy_map_png(results: list[PathResult], path: str | Path, *, field: str = "energy") -> Path:
    """PNG of the deformed springs side by side, facets coloured by energy density (or strain).

    The open analogue of Fig. 3b's Mises nephogram: one panel per result (e.g. IOS-4 and RIOS-4 at
    z~ = 0.8), a common colour scale, mJ/mm^2 for ``field="energy"``, |strain| for ``"strain"``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import colormaps
    from matplotlib.colors import Normalize
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    p = check_output_path(path, (".png",))
    values = []
    for r in results:
        strain, density = facet_fields(r.model, r.increments[-1].x)
        values.append(density if field == "energy" else strain)
    norm = Normalize(0.0, max(float(v.max()) for v in values) or 1.0)
    cmap = colormaps["viridis"]
    fig = plt.figure(figsize=(3.0 * len(results) + 1.0, 8.0))
    for i, (r, v) in enumerate(zip(results, values, strict=True)):
        ax = fig.add_subplot(1, len(results), i + 1, projection="3d")
        x = r.increments[-1].x
        polys = x[r.model.facet_nodes]
        ax.add_collection3d(Poly3DCollection(list(polys), facecolors=cmap(norm(v)), edgecolors="k", linewidths=0.2))
        lo, hi = x.min(axis=0), x.max(axis=0)
        ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]))
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(tuple(float(v) for v in np.maximum(hi - lo, 1e-9)), zoom=1.4)
        z_end = float(path_table(r)["z"][-1])
        ax.set_title(f"{r.model.design.name} z~={z_end:.2f}\nmax {v.max():.3g}", fontsize=9)
        ax.set_axis_off()
    label = "energy density, mJ/mm^2" if field == "energy" else "max |bar strain|"
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=fig.axes, shrink=0.5, label=label)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return atomic_write_bytes(p, buf.getvalue())
