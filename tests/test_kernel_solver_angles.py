"""The solver's primary-crease rest angles are the kernel's true dihedral omega1_dihedral (ERRATA 8).

The solver measures a hinge (wing i, crease j-k, wing l) by Liu & Paulino's theta in [0, 2 pi), pi
when flat; its primary hinges have the two facet centres as wings. ``omega1_dihedral`` is the angle
between the half-planes from the crease to the two facet centroids, 0 folded flat and pi unfolded.
Both are the same angle read from the two sides: the unsigned dihedral is min(theta, 2 pi - theta).
The lattice is the start geometry, so at the free state the two must agree to round-off.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from origami_spring import Design, build_model, folding_angles
from origami_spring.solver.model import PRIMARY_FOLD


@pytest.mark.parametrize(
    ("name", "z0", "tie"),
    [
        ("IOS-4", 0.242, "vertices"),
        ("RIOS-6", 0.319, "creases"),
        ("IOS-8", 0.6, "vertices"),
        ("RIOS-4", 0.385, "vertices"),
    ],
)
def test_primary_rest_angles_are_omega1_dihedral_errata_8(name: str, z0: float, tie: str) -> None:
    d = Design.from_type(name, cells=2)
    model = build_model(d, z0=z0, tie=tie)
    theta = model.hinges.rest_angle[model.hinge_kind == PRIMARY_FOLD]
    assert theta.size == d.ribbons * (2 * d.cells - 1)  # every crease between consecutive facets of a ribbon
    ang = folding_angles(d, z0)
    unsigned = np.minimum(theta, 2.0 * math.pi - theta)
    np.testing.assert_allclose(unsigned, ang.omega1_dihedral[0], rtol=1e-12)
    # the solver orients every primary hinge so that the fold reads as the small angle
    assert np.all(theta < math.pi)
    # and it is the true dihedral, not the paper's phi + phi' (they differ by ERRATA 8's ~1e-2 rad)
    assert np.all(np.abs(theta - ang.omega1[0]) > 1e-3)
