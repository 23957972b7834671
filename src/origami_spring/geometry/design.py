"""The design: a frozen description of one interleaved origami spring (IOS or RIOS).

A spring of the family IOS-2k is folded from ``k`` ribbons, each a chain of ``2 n`` regular
``2k``-gons of side ``a`` (circumradius ``r0 = a / (2 sin(pi / 2k))``), interleaved around a common
axis (paper, "Construction of the origami spring", Note S1). RIOS adds the secondary creases of the
origami rigidization method (Fig. 3a). Everything else in the package is derived from a
:class:`Design`.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np

from origami_spring.errors import invalid
from origami_spring.ranges import check_count, check_number

__all__ = [
    "DESCRIPTIONS",
    "MAX_CELLS",
    "MAX_SIDES",
    "MAX_VERTICES",
    "PAPER",
    "PAPER_TYPES",
    "SIZE_RANGE_MM",
    "Description",
    "Design",
    "Material",
    "check_description",
    "check_design",
    "geometric_lambda",
    "paper_lambda",
    "parse_type",
    "type_name",
]

#: The two named descriptions of twist and length (ERRATA 5-6).
Description = Literal["paper", "geometric"]
DESCRIPTIONS: tuple[Description, ...] = ("paper", "geometric")


def check_description(description: str, name: str = "description") -> Description:
    """Validate a description name (``"paper"`` or ``"geometric"``) and return it typed."""
    for d in DESCRIPTIONS:
        if description == d:
            return d
    raise invalid(name, description, "one of " + ", ".join(DESCRIPTIONS))


#: Table S1, lambda (Eq. 5) for the three polygon families of the paper, keyed by k.
_PAPER_LAMBDA: dict[int, float] = {2: 1.205, 3: 1.110, 4: 1.007}

#: The six types of the paper, in its order.
PAPER_TYPES: tuple[str, ...] = ("IOS-4", "RIOS-4", "IOS-6", "RIOS-6", "IOS-8", "RIOS-8")

_TYPE_RE = re.compile(r"^\s*(R?)IOS-?(\d+)\s*$", re.IGNORECASE)


#: Polygon sides 2k accepted, [4, MAX_SIDES]. The folded lattice has ~2k^2 n vertices; IOS-200 with
#: n = 8 folds in about 1 s. Beyond that the facets are indistinguishable from circles.
MAX_SIDES = 200
#: Unit cells n accepted, [1, MAX_CELLS] (also bounded by :data:`MAX_VERTICES`).
MAX_CELLS = 10_000
#: Largest folded lattice, vertices 2kn(k-1) + k + 1: about 0.3 s and 50 MB per z~ at the limit.
MAX_VERTICES = 2_000_000
#: Sizes r0 and a accepted, mm: 1 micrometre to 1 km (squares of lengths stay far from overflow).
SIZE_RANGE_MM: tuple[float, float] = (1e-3, 1e6)
#: Young's modulus, MPa: soft foams to diamond.
MODULUS_RANGE_MPA: tuple[float, float] = (1e-3, 1e7)
#: Sheet thickness, mm.
THICKNESS_RANGE_MM: tuple[float, float] = (1e-4, 100.0)
#: Mass density, g/mm^3 (aerogels to osmium).
DENSITY_RANGE_G_MM3: tuple[float, float] = (1e-7, 0.03)


@dataclass(frozen=True)
class Material:
    """Sheet material.

    Attributes
    ----------
    youngs_modulus_MPa : float
        Young's modulus E, MPa (= N/mm^2). Default 1738.3 MPa, paper Note S3.
    poisson : float
        Poisson's ratio nu. Default 0.3, Note S4.
    thickness_mm : float
        Sheet thickness t, mm. Default 0.1 mm, Note S4.
    density_g_per_mm3 : float
        Mass density, g/mm^3. Default 6.09e-4 g/mm^3 (61 g/m^2 at 0.1 mm): the least-squares fit
        of Table S3's masses of IOS-4/6/8 (r0 = 10 mm, n = 8) to density x thickness x pattern
        area (each within 5 %).
    name : str
        Label.
    """

    youngs_modulus_MPa: float = 1738.3
    poisson: float = 0.3
    thickness_mm: float = 0.1
    density_g_per_mm3: float = 6.09e-4
    name: str = "paper (Note S3/S4)"

    def __post_init__(self) -> None:
        # stored as Python floats: numpy scalars pass the check and must not reach later laws as such
        for name, bounds, what in (
            ("youngs_modulus_MPa", MODULUS_RANGE_MPA, "a number of MPa"),
            ("thickness_mm", THICKNESS_RANGE_MM, "a number of mm"),
            ("density_g_per_mm3", DENSITY_RANGE_G_MM3, "a number of g/mm^3"),
        ):
            object.__setattr__(self, name, check_number(name, getattr(self, name), bounds, what))
        nu = self.poisson
        if isinstance(nu, bool) or not isinstance(nu, (int, float)) or not (math.isfinite(nu) and -1.0 < nu < 0.5):
            raise invalid("poisson", nu, "a finite number in (-1, 0.5)")
        if not isinstance(self.name, str):
            raise invalid("name", self.name, "a string")


#: The paper's sheet (Notes S3, S4).
PAPER = Material()


def parse_type(name: str) -> tuple[int, bool]:
    """Parse a type name into ``(k, rigidized)``.

    ``"IOS-4"`` -> (2, False); ``"rios-6"`` -> (3, True); ``"IOS-10"`` -> (5, False).
    The number is the polygon's side count 2k: even and at least 4.
    """
    m = _TYPE_RE.match(name) if isinstance(name, str) else None
    if m is None:
        raise invalid("type", name, "a name like IOS-4, RIOS-6, IOS-10 (polygon sides even, >= 4)")
    sides = int(m.group(2))
    if sides < 4 or sides % 2 or sides > MAX_SIDES:
        raise invalid("type", name, f"polygon sides even, 4 ... {MAX_SIDES} (IOS-4, IOS-6, IOS-8, IOS-10, ...)")
    return sides // 2, bool(m.group(1))


def type_name(k: int, rigidized: bool) -> str:
    """Inverse of :func:`parse_type`: ``(2, True)`` -> ``"RIOS-4"``."""
    k = check_count("k", k, 2, MAX_SIDES // 2)
    return f"{'R' if rigidized else ''}IOS-{2 * k}"


def paper_lambda(k: int) -> float | None:
    """Table S1's lambda for k = 2, 3, 4; ``None`` for other k (the paper does not give it)."""
    k = check_count("k", k, 2, MAX_SIDES // 2)
    return _PAPER_LAMBDA.get(k)


def geometric_lambda(k: int) -> float:
    """lambda implied by the vertex lattice (ERRATA 6): cell rise at z~ -> 1 over l_f per cell.

    ``lambda_geo = 2k (k-1)/(k+1) a / (2 a cot(pi/2k)) = k (k-1) tan(pi/2k) / (k+1)``:
    2/3, sqrt(3)/2, 0.994 for k = 2, 3, 4.
    """
    k = check_count("k", k, 2, MAX_SIDES // 2)
    return k * (k - 1) * math.tan(math.pi / (2 * k)) / (k + 1)


LambdaSource = Literal["paper", "geometric"]


@dataclass(frozen=True)
class Design:
    """One interleaved origami spring.

    Attributes
    ----------
    k : int
        Number of ribbons (>= 2); the facets are regular 2k-gons. IOS-4: k = 2.
    side_mm : float
        Polygon side a, mm.
    cells : int
        Number of unit cells n (>= 1); each ribbon has 2n polygons, the spring 2kn layers.
    rigidized : bool
        True for RIOS (secondary creases along one long diagonal of each facet, Fig. 3a).
    material : Material
        Sheet material.
    """

    k: int
    side_mm: float
    cells: int = 8
    rigidized: bool = False
    material: Material = field(default=PAPER)

    def __post_init__(self) -> None:
        check_count("k", self.k, 2, MAX_SIDES // 2)
        check_number("side", self.side_mm, SIZE_RANGE_MM, "a number of mm")
        check_count("cells", self.cells, 1, MAX_CELLS)
        if not isinstance(self.rigidized, bool):
            raise invalid("rigidized", self.rigidized, "True or False")
        if not isinstance(self.material, Material):
            raise invalid("material", self.material, "a Material")
        k, n = int(self.k), int(self.cells)
        vertices = 2 * k * n * (k - 1) + k + 1
        if vertices > MAX_VERTICES:
            raise invalid(
                "cells",
                n,
                f"at most {max(1, (MAX_VERTICES - k - 1) // (2 * k * (k - 1)))} for IOS-{2 * k} "
                f"(the folded lattice is limited to {MAX_VERTICES:,} vertices)",
            )
        object.__setattr__(self, "k", k)
        object.__setattr__(self, "cells", n)
        object.__setattr__(self, "side_mm", float(self.side_mm))

    @classmethod
    def from_type(
        cls,
        name: str,
        *,
        r0_mm: float | None = None,
        side_mm: float | None = None,
        cells: int = 8,
        material: Material = PAPER,
    ) -> Design:
        """Build from a type name and one size (``r0_mm`` circumradius or ``side_mm``).

        With neither size given, ``r0_mm = 10`` (the paper's springs, Figs 3-5).
        """
        k, rigidized = parse_type(name)
        if r0_mm is not None and side_mm is not None:
            raise invalid("r0/side", f"r0 {r0_mm} side {side_mm}", "only one of r0 and side")
        if side_mm is None:
            lo, hi = SIZE_RANGE_MM
            per_r0 = 2.0 * math.sin(math.pi / (2 * k))  # side / r0
            r0_range = (max(lo, lo / per_r0), min(hi, hi / per_r0))  # r0 and the side in SIZE_RANGE_MM
            side_mm = per_r0 * check_number(
                "r0", 10.0 if r0_mm is None else r0_mm, r0_range, f"a number of mm for {name}"
            )
        return cls(k=k, side_mm=float(side_mm), cells=cells, rigidized=rigidized, material=material)

    def with_cells(self, cells: int) -> Design:
        """Same spring with another number of unit cells."""
        return replace(self, cells=cells)

    @property
    def sides(self) -> int:
        """Polygon side count 2k."""
        return 2 * self.k

    @property
    def ribbons(self) -> int:
        """Number of ribbons n_pr = k."""
        return self.k

    @property
    def name(self) -> str:
        """Type name, e.g. ``"RIOS-6"``."""
        return type_name(self.k, self.rigidized)

    @property
    def r0_mm(self) -> float:
        """Circumradius r0 = a / (2 sin(pi/2k)), mm (Table S1 row a: a = sqrt(2) r0 for k = 2)."""
        return self.side_mm / (2.0 * math.sin(math.pi / (2 * self.k)))

    @property
    def apothem_mm(self) -> float:
        """Inradius a / (2 tan(pi/2k)), mm: half the distance between a facet's two creases."""
        return self.side_mm / (2.0 * math.tan(math.pi / (2 * self.k)))

    @property
    def layers(self) -> int:
        """Number of stacked facets 2kn."""
        return 2 * self.k * self.cells

    @property
    def l_f_mm(self) -> float:
        """l_f: ribbon length when fully unfolded, 2 n a cot(pi/2k), mm (Eq. 5, Table S1).

        2an, 2 sqrt(3) an, 2 (sqrt(2)+1) an for k = 2, 3, 4.
        """
        return 2.0 * self.cells * 2.0 * self.apothem_mm

    @property
    def primary_crease_length_mm(self) -> float:
        """Total primary-crease length used to normalise force, 2 a n n_pr, mm (F~, Fig. 3c)."""
        return 2.0 * self.side_mm * self.cells * self.ribbons

    @property
    def lambda_paper(self) -> float | None:
        """Table S1's lambda, or ``None`` where the paper does not give one."""
        return paper_lambda(self.k)

    @property
    def lambda_geometric(self) -> float:
        """The vertex lattice's lambda (ERRATA 6)."""
        return geometric_lambda(self.k)

    @property
    def lambda_for_paper_description(self) -> tuple[float, LambdaSource]:
        """lambda used by the ``paper`` description and where it comes from.

        Table S1 for k = 2, 3, 4; otherwise the geometric value, labelled ``"geometric"`` because
        the paper does not know lambda for that polygon.
        """
        lam = paper_lambda(self.k)
        return (self.lambda_geometric, "geometric") if lam is None else (lam, "paper")

    @property
    def facet_area_mm2(self) -> float:
        """Area of one regular 2k-gon, mm^2."""
        return 0.5 * 2 * self.k * self.side_mm * self.apothem_mm

    @property
    def sheet_area_mm2(self) -> float:
        """Total area of all ribbons (2kn polygons), mm^2."""
        return self.layers * self.facet_area_mm2

    @property
    def mass_g(self) -> float:
        """Mass from material density, thickness and pattern area, g."""
        return self.sheet_area_mm2 * self.material.thickness_mm * self.material.density_g_per_mm3

    def length_scale_mm(self, description: str = "paper") -> float:
        """dz/dz~ = lambda l_f of the whole spring, mm (Eq. 5, ERRATA 6).

        ``paper``: Table S1 lambda (the geometric value for k outside 2-4, as labelled by
        :attr:`lambda_for_paper_description`); ``geometric``: the lattice lambda, so that
        z = 2kn a sin(phi').
        """
        desc = check_description(description)
        lam = self.lambda_for_paper_description[0] if desc == "paper" else self.lambda_geometric
        return lam * self.l_f_mm

    def stretch_mm(self, z: Any, z0: float = 0.0, description: str = "paper") -> Any:
        """Stretch from the state z~0, mm: (z~ - z~0) lambda l_f (Eq. 5).

        ``z`` a float (returns a float) or an array of any shape (returns a float array).
        """
        scale = self.length_scale_mm(description)
        if np.ndim(z) == 0:
            return (float(z) - z0) * scale
        return (np.asarray(z, dtype=np.float64) - z0) * scale

    def z_from_stretch(self, stretch_mm: Any, z0: float = 0.0, description: str = "paper") -> Any:
        """Inverse of :meth:`stretch_mm`: z~ = z~0 + stretch / (lambda l_f); ``stretch_mm`` in mm."""
        scale = self.length_scale_mm(description)
        if np.ndim(stretch_mm) == 0:
            return z0 + float(stretch_mm) / scale
        return z0 + np.asarray(stretch_mm, dtype=np.float64) / scale


def check_design(value: object, name: str = "design") -> Design:
    """``value`` if it is a :class:`Design`, else :class:`InvalidParameterError` (the public boundary)."""
    if not isinstance(value, Design):
        raise invalid(name, value, "a Design (e.g. Design.from_type('IOS-4', r0_mm=10, cells=8))")
    return value
