"""A design query from the page, validated once: the library's checks and the studio's limits.

Every limit is sized from its measured cost (``benchmarks/bench_studio.py``): the geometry of
IOS-8 with n = 32 (256 facets) is packed and drawn well inside one frame, so the page accepts up to
:data:`MAX_LAYERS` facets; the solver's cost grows with the facets and the increments, so a run is
limited to :data:`MAX_RUN_LAYERS` facets and :data:`MAX_RUN_STEPS` increments.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design, Material, check_description, parse_type
from origami_spring.geometry.kinematics import check_z

__all__ = [
    "MAX_LAYERS",
    "MAX_RUN_LAYERS",
    "MAX_RUN_STEPS",
    "MAX_SIDES",
    "MAX_SIZE_MM",
    "MAX_Z",
    "DesignQuery",
]

#: Largest polygon side count 2k on the page (vertices grow as 2kn (k - 1)).
MAX_SIDES = 24
#: Largest number of facets 2kn on the page (IOS-8 n = 64; a frame of V x 3 float32).
MAX_LAYERS = 512
#: Largest facet circumradius or side, mm.
MAX_SIZE_MM = 1000.0
#: Largest z~ of the slider (the kinematics is singular at 1).
MAX_Z = 0.99
#: Largest number of facets of a simulated spring (IOS-8 n = 4; ~1 s per 10 increments at n = 2).
MAX_RUN_LAYERS = 32
#: Largest nominal number of increments of a simulated stretch.
MAX_RUN_STEPS = 200


@dataclass(frozen=True)
class DesignQuery:
    """What the page sends: type, size, cells, material, description and z~.

    Attributes
    ----------
    type : str, IOS-2k or RIOS-2k.
    r0 : float or None, facet circumradius, mm (default 10 when ``side`` is None).
    side : float or None, facet side a, mm.
    cells : int, unit cells n.
    youngs_modulus : float, E, MPa.
    poisson : float, nu.
    thickness : float, t, mm.
    description : "paper" or "geometric" (twist and mm axis; ERRATA 5-6).
    z : float, extension ratio z~ in [0, MAX_Z].
    """

    type: str = "IOS-8"
    r0: float | None = None
    side: float | None = None
    cells: int = 8
    youngs_modulus: float = 1738.3
    poisson: float = 0.3
    thickness: float = 0.1
    description: str = "paper"
    z: float = 0.3

    def design(self) -> Design:
        """The validated :class:`Design` (raises :class:`InvalidParameterError`)."""
        k, _ = parse_type(self.type)
        if 2 * k > MAX_SIDES:
            raise invalid("type", self.type, f"polygon sides at most {MAX_SIDES} in the studio")
        for name, value in (("r0", self.r0), ("side", self.side)):
            if value is not None and not (math.isfinite(value) and 0.0 < value <= MAX_SIZE_MM):
                raise invalid(name, value, f"a positive finite number of mm, at most {MAX_SIZE_MM:g}")
        max_cells = MAX_LAYERS // (2 * k)
        if not 1 <= self.cells <= max_cells:
            raise invalid("cells", self.cells, f"an integer in [1, {max_cells}] ({MAX_LAYERS} facets at most)")
        material = Material(youngs_modulus_MPa=self.youngs_modulus, poisson=self.poisson, thickness_mm=self.thickness)
        return Design.from_type(self.type, r0_mm=self.r0, side_mm=self.side, cells=self.cells, material=material)

    def checked_z(self) -> float:
        """z~ validated in [0, MAX_Z]."""
        z = float(check_z(self.z)[0])
        if z > MAX_Z:
            raise invalid("z", self.z, f"a number in [0, {MAX_Z}]")
        return z

    def checked_description(self) -> str:
        return check_description(self.description)
