"""Folding instructions: the steps a person follows at a table, generated from the design's topology.

The order is the assembly order of the topology (ERRATA, "How the whole spring is assembled"):
layer t = 0 ... 2kn-1, bottom to top, is facet t, polygon j = t // k of ribbon i = t mod k. So

1. print the pattern (:func:`~origami_spring.export.patterns.write_pattern`, its page count from
   the same tiling) and cut the k ribbons along their outlines;
2. score every crease and pre-fold each ribbon into its zig-zag: the crease after polygon j and
   (RIOS) the secondary diagonal of polygon j are valleys for even j and mountains for odd j, seen
   from the printed side (``Topology.edges_assignment``);
3. stack the k base polygons (layers 0 ... k-1, polygon 0 of every ribbon), each turned by one
   lattice step beta from the one below, and glue them (glue tabs or a dot of glue);
4. one fold per remaining facet, t = k ... 2kn-1: ribbon t mod k folds over its crease after
   polygon j-1 (``Topology.edges_faces`` joins facets t-k and t), laying polygon j on top of the
   stack, where it rests on layer t-1, already placed;
5. glue the k top polygons (layers 2kn-k ... 2kn-1) together;
6. release: the spring opens to its free state (a picture at z~0).

Every facet is placed exactly once (steps 3 and 4), each resting on facets placed before it
(tested against the topology). Times are rough estimates for a first-time folder (``MINUTES``).
Pictures and files: :mod:`origami_spring.export.guide`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import arc_angles
from origami_spring.geometry.topology import PRIMARY, topology

__all__ = ["MAX_GUIDE_CELLS", "MINUTES", "STEP_KINDS", "Guide", "Step", "check_sequence", "folding_guide"]

#: Largest n for a guide: 2kn - k fold steps, each one picture (~0.15 s to draw, ~30 kB of PDF).
MAX_GUIDE_CELLS = 40
#: Rough minutes for each action (first-time folder, paper 80-120 g/m^2).
MINUTES: dict[str, float] = {
    "print_page": 1.0,
    "cut_ribbon": 3.0,
    "score_crease": 0.15,
    "prefold_crease": 0.15,
    "glue_base": 1.0,
    "fold": 0.5,
    "glue_top": 1.0,
}

#: Step kinds, in the order they appear.
STEP_KINDS: tuple[str, ...] = ("print", "prefold", "base", "fold", "top", "release")


@dataclass(frozen=True)
class Step:
    """One numbered step.

    Attributes
    ----------
    number : int, 1-based.
    kind : one of ``STEP_KINDS``.
    title, text : what to do.
    ribbon : the ribbon that moves (fold steps), else -1.
    facets : topology facets placed by this step (base: 0 ... k-1; fold: one facet t).
    placed_before : facets on the table before this step (the grey part of its picture).
    minutes : estimated time.
    """

    number: int
    kind: str
    title: str
    text: str
    ribbon: int
    facets: tuple[int, ...]
    placed_before: int
    minutes: float


@dataclass(frozen=True)
class Guide:
    """The whole guide: the design, its steps, the chirality and the estimated total time."""

    design: Design
    steps: tuple[Step, ...]
    chirality: str
    beta_deg: float
    pattern_pages: int
    paper: str

    @property
    def minutes(self) -> float:
        return float(sum(s.minutes for s in self.steps))


def folding_guide(design: Design, paper: str = "a4") -> Guide:
    """The steps for ``design`` (module docstring); ``paper`` is the pattern PDF's ("a4"/"letter")."""
    from origami_spring.export.patterns import PatternOptions, build_sheet
    from origami_spring.export.pdf import tile_layout

    if design.cells > MAX_GUIDE_CELLS:
        raise invalid("cells", design.cells, f"at most {MAX_GUIDE_CELLS} for folding instructions")
    options = PatternOptions(paper=paper)  # validates paper
    pages = tile_layout(build_sheet(design, options), options.paper.lower()).pages
    top = topology(design)
    k, n = design.k, design.cells
    n_layers = 2 * k * n
    beta = float(arc_angles(k, np.array([0.0]))[1][0])
    beta_deg = math.degrees(beta)
    chirality = "right-handed" if beta > 0 else "left-handed"
    primary_per_ribbon = 2 * n - 1
    secondary = 2 * n if design.rigidized else 0
    creases = primary_per_ribbon + secondary
    steps: list[Step] = []

    def add(kind: str, title: str, text: str, minutes: float, ribbon: int = -1, facets: tuple[int, ...] = ()) -> None:
        placed = sum(len(s.facets) for s in steps)
        steps.append(Step(len(steps) + 1, kind, title, text, ribbon, facets, placed, minutes))

    tab = " with --glue-tab" if k > 1 else ""
    add(
        "print",
        "Print and cut",
        f"Print the crease pattern ({pages} {paper.upper()} page{'s' if pages != 1 else ''}; "
        f"origami-spring pattern {design.name} --side {design.side_mm:.4g} --cells {n} -o ribbons.pdf{tab}) at 100 % "
        f"and check the 10 mm bar. Tape tiled strips at the numbered marks. Cut the {k} ribbons along their black "
        f"outlines; each has {2 * n} polygons of side a = {design.side_mm:.3g} mm and a BASE end.",
        pages * MINUTES["print_page"] + k * MINUTES["cut_ribbon"],
    )
    sec = (
        f" and the {secondary} dashed secondary creases (the long diagonal of every polygon: valley in even "
        "polygons, mountain in odd ones)"
        if design.rigidized
        else ""
    )
    add(
        "prefold",
        "Score and pre-fold every ribbon",
        f"Score all {creases} creases of each ribbon with a blunt point and a ruler. Pre-fold the "
        f"{primary_per_ribbon} primary creases (solid lines) back and forth: seen from the printed side, the crease "
        f"after polygon 0 is a valley (blue), then mountain (red), alternating{sec}. Each ribbon becomes a zig-zag.",
        k * creases * (MINUTES["score_crease"] + MINUTES["prefold_crease"]),
    )
    add(
        "base",
        f"Stack and glue the {k} base polygons",
        f"Lay the base polygon of ribbon 0 printed side up. Put the base of ribbon 1 on it, turned "
        f"{beta_deg:.1f} deg counter-clockwise (seen from above) so that its edges sit one step along the first "
        f"polygon's, and so on up to ribbon {k - 1}: every new layer turns the same way. Glue each base to the one "
        "below (glue tab or a dot of glue). The ribbons now fan out from the stack in order.",
        k * MINUTES["glue_base"],
        facets=tuple(range(k)),
    )
    crease_of = {int(top.edges_faces[e, 1]): int(e) for e in top.edges_of(PRIMARY)}
    for t in range(k, n_layers):
        i, j = t % k, t // k
        e = crease_of[t]
        mv = "valley" if top.edges_assignment[e] == "V" else "mountain"
        below = t - 1
        text = (
            f"Fold ribbon {i} over the crease after its polygon {j - 1} (a {mv} seen from the printed side) and lay "
            f"polygon {j} flat on top of the stack, onto polygon {below // k} of ribbon {below % k} (layer {below}), "
            f"turned {beta_deg:.1f} deg further counter-clockwise."
        )
        if design.rigidized:
            text += f" Keep its secondary diagonal ({'valley' if j % 2 == 0 else 'mountain'}) folded."
        add("fold", f"Layer {t}: fold ribbon {i}", text, MINUTES["fold"], ribbon=i, facets=(t,))
    add(
        "top",
        f"Glue the {k} top polygons",
        f"The last polygons (polygon {2 * n - 1} of every ribbon, layers {n_layers - k} ... {n_layers - 1}) lie on "
        "top. Glue each to the one below it so the stack cannot unwind; press for a minute.",
        k * MINUTES["glue_top"],
    )
    add(
        "release",
        "Release: the free state",
        f"Let go: the {chirality} spring opens to its free state (z~0 in Table S2 for the paper's types). "
        "Stretch and compress it gently a few times to settle the creases.",
        1.0,
    )
    return Guide(design, tuple(steps), chirality, beta_deg, pages, paper.lower())


def check_sequence(guide: Guide) -> None:
    """Raise ``ValueError`` unless every facet is placed once, each on facets already placed."""
    top = topology(guide.design)
    k = guide.design.k
    placed: list[int] = [f for s in guide.steps for f in s.facets]
    if sorted(placed) != list(range(top.n_faces)):
        raise ValueError("the steps do not place every facet exactly once")
    seen: set[int] = set()
    for f in placed:
        if f >= k:
            if f - 1 not in seen or f - k not in seen:
                raise ValueError(f"facet {f} is placed before the facets it rests on")
        seen.add(f)
