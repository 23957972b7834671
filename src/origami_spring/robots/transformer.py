"""The origami spring transformer (paper Fig. 6, ERRATA 12).

Two IOS-4 of opposite chirality are joined at the middle ("muscle"); a wheel is mounted at each
free end. The muscle is the two-segment spring ``IOS-4:n:right,IOS-4:n:left``
(:func:`transformer_spring`, :mod:`origami_spring.geometry.segments`), evaluated by the series model
(:func:`origami_spring.mechanics.series.kinematic_state`): both halves at the same z~.
Because the two halves twist in opposite senses, the middle rotates by the twist of ONE half
relative to both wheels, ``theta = n theta~`` (Eq. 1), while each half extends by
``z = lambda l_f z~`` (Eq. 5). For the paper's transformer (a = 10 mm side, n = 4 cells)
``lambda l_f = 1.205 * 2 * 10 * 4 = 96.4 mm`` (ERRATA 12; r0 = 10 mm would give 136.3 mm).

Both twist/length descriptions of :mod:`origami_spring.geometry.kinematics` (``paper``: Eq. 4 and Table S1
lambda; ``geometric``: the vertex lattice; ERRATA 5-6) are reported, never mixed.

Rolling: with the middle of the muscle as the part that turns against the wheels, a wheel of radius
R rolls a distance ``s = R theta`` (no slip).

Configurations (Fig. 6c, closed box -> upright body -> two-wheeled car) are reported as ranges of
z~ between two thresholds the user may set. The paper shows them only as photographs and gives no
numbers, so the defaults are stated as assumptions in every output: the closed box lasts up to the
free extension of IOS-4 (Table S2 z~0 = 0.242, the un-pressurised muscle) and the car starts at
``car_from_z = 0.5``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import check_z, kinematics
from origami_spring.geometry.segments import SegmentSpec, SpringDesign
from origami_spring.mechanics.series import kinematic_state
from origami_spring.ranges import LENGTH_RANGE_MM, check_number

__all__ = [
    "CONFIGURATIONS",
    "DEFAULT_BOX_UNTIL_Z",
    "DEFAULT_CAR_FROM_Z",
    "TransformerMotion",
    "transformer_design",
    "transformer_motion",
    "transformer_spring",
]

FloatArray = NDArray[np.float64]

#: Names of the three configurations of Fig. 6c, in the order they appear while inflating.
CONFIGURATIONS: tuple[str, str, str] = ("closed box", "upright body", "car")
#: Default upper z~ of the closed box: Table S2's free extension of IOS-4 (assumption, see module doc).
DEFAULT_BOX_UNTIL_Z: float = 0.242
#: Default lower z~ of the car configuration (assumption: the paper gives no number).
DEFAULT_CAR_FROM_Z: float = 0.5


def _both(paper: FloatArray, geometric: FloatArray) -> dict[str, list[float]]:
    return {"paper": paper.tolist(), "geometric": geometric.tolist()}


def transformer_design(*, side_mm: float | None = None, r0_mm: float | None = None, cells: int = 4) -> Design:
    """One half (IOS-4) of the transformer muscle.

    With neither size given the side is a = 10 mm, the reading under which the paper's
    ``z = 96.4 z~`` holds (ERRATA 12). ``cells`` is n per half (4 in the paper).
    """
    if side_mm is None and r0_mm is None:
        side_mm = 10.0
    return Design.from_type("IOS-4", side_mm=side_mm, r0_mm=r0_mm, cells=cells)


def transformer_spring(half: Design) -> SpringDesign:
    """The muscle as one spring: ``half`` (right-handed) below its mirror image (left-handed)."""
    right = SegmentSpec(half.k, half.cells, half.rigidized, "right")
    return SpringDesign((right, SegmentSpec(half.k, half.cells, half.rigidized, "left")), half.side_mm)


@dataclass(frozen=True)
class TransformerMotion:
    """Motion of the transformer over m extension ratios; arrays have shape (m,).

    Attributes
    ----------
    design : Design, one half of the muscle (IOS-4).
    z : extension ratio z~ of each half.
    lambda_lf_mm : lambda l_f of one half (paper description), mm: z = lambda_lf_mm * z~.
    extension_mm_paper, extension_mm_geometric : extension z of one half, mm.
    muscle_length_mm_paper, muscle_length_mm_geometric : both halves, 2 z, mm.
    theta_rad_paper, theta_rad_geometric : rotation of the middle, theta = n theta~, rad.
    rolling_mm_paper, rolling_mm_geometric : rolled distance R theta for the wheel radius, mm.
    wheel_radius_mm : R, mm.
    configuration : (m,) str, one of :data:`CONFIGURATIONS`.
    box_until_z, car_from_z : the thresholds used (z~).
    """

    design: Design
    z: FloatArray
    lambda_lf_mm: float
    extension_mm_paper: FloatArray
    extension_mm_geometric: FloatArray
    muscle_length_mm_paper: FloatArray
    muscle_length_mm_geometric: FloatArray
    theta_rad_paper: FloatArray
    theta_rad_geometric: FloatArray
    rolling_mm_paper: FloatArray
    rolling_mm_geometric: FloatArray
    wheel_radius_mm: float
    configuration: NDArray[np.str_]
    box_until_z: float
    car_from_z: float

    def configuration_ranges(self) -> list[dict[str, Any]]:
        """Each configuration as a z~ range with its extension (mm) and middle rotation (rad) ranges.

        Paper description (z = lambda_lf_mm z~, Eq. 4 twist). The car range is open at z~ -> 1,
        where ``extension_mm_to`` is lambda l_f and ``theta_rad_to`` is ``None``.
        """
        th = kinematics(self.design, np.array([0.0, self.box_until_z, self.car_from_z])).twist_paper
        edges = [0.0, self.box_until_z, self.car_from_z, 1.0]
        thetas: list[float | None] = [float(th[0]), float(th[1]), float(th[2]), None]
        return [
            {
                "configuration": name,
                "z_from": edges[i],
                "z_to": edges[i + 1],
                "extension_mm_from": self.lambda_lf_mm * edges[i],
                "extension_mm_to": self.lambda_lf_mm * edges[i + 1],
                "theta_rad_from": thetas[i],
                "theta_rad_to": thetas[i + 1],
            }
            for i, name in enumerate(CONFIGURATIONS)
        ]

    def to_record(self) -> dict[str, Any]:
        """JSON-ready dict (the ``transform --json`` output)."""
        d = self.design
        return {
            "type": "transformer (2 x IOS-4, opposite chirality)",
            "segments": transformer_spring(d).spec,
            "half": {"type": d.name, "side_mm": d.side_mm, "r0_mm": d.r0_mm, "cells": d.cells},
            "lambda": d.lambda_paper,
            "l_f_mm": d.l_f_mm,
            "lambda_lf_mm": self.lambda_lf_mm,
            "relation": "z = lambda_lf_mm * z~ (Eq. 5, ERRATA 12); theta = n * theta~ (Eq. 1)",
            "wheel_radius_mm": self.wheel_radius_mm,
            "configuration_thresholds": {
                "box_until_z": self.box_until_z,
                "car_from_z": self.car_from_z,
                "source": "user/default assumption; the paper gives no numbers (Fig. 6c photographs)",
            },
            "configurations": self.configuration_ranges(),
            "z": self.z.tolist(),
            "extension_mm": _both(self.extension_mm_paper, self.extension_mm_geometric),
            "muscle_length_mm": _both(self.muscle_length_mm_paper, self.muscle_length_mm_geometric),
            "theta_rad": _both(self.theta_rad_paper, self.theta_rad_geometric),
            "rolling_mm": _both(self.rolling_mm_paper, self.rolling_mm_geometric),
            "configuration": self.configuration.tolist(),
        }


def transformer_motion(
    design: Design,
    z: ArrayLike,
    *,
    wheel_radius_mm: float = 20.0,
    box_until_z: float = DEFAULT_BOX_UNTIL_Z,
    car_from_z: float = DEFAULT_CAR_FROM_Z,
) -> TransformerMotion:
    """Rotation of the middle, extension and rolling of the transformer at extension ratios ``z``.

    ``design`` is one half of the muscle (normally :func:`transformer_design`; any type is
    accepted), ``z`` the z~ of each half (float or (m,) in [0, 1)), ``wheel_radius_mm`` R (mm,
    > 0); the configuration thresholds satisfy 0 <= box_until_z <= car_from_z < 1.
    """
    zz = check_z(z)
    check_number("wheel_radius", wheel_radius_mm, LENGTH_RANGE_MM, "a radius in mm")
    if not (0.0 <= box_until_z <= car_from_z < 1.0):
        raise invalid("box_until_z/car_from_z", (box_until_z, car_from_z), "0 <= box_until_z <= car_from_z < 1")
    state = kinematic_state(transformer_spring(design), zz)
    lam_lf = design.length_scale_mm("paper")
    config = np.where(
        zz <= box_until_z, CONFIGURATIONS[0], np.where(zz < car_from_z, CONFIGURATIONS[1], CONFIGURATIONS[2])
    )
    return TransformerMotion(
        design=design,
        z=zz,
        lambda_lf_mm=lam_lf,
        # one half's extension; the muscle is the series sum of both halves
        extension_mm_paper=state.length_mm_paper[:, 0],
        extension_mm_geometric=state.length_mm_geometric[:, 0],
        muscle_length_mm_paper=state.length_mm("paper"),
        muscle_length_mm_geometric=state.length_mm("geometric"),
        # the middle turns against both wheels by the (signed) twist of the lower, right-handed half
        theta_rad_paper=state.twist_rad_paper[:, 0],
        theta_rad_geometric=state.twist_rad_geometric[:, 0],
        rolling_mm_paper=wheel_radius_mm * state.twist_rad_paper[:, 0],
        rolling_mm_geometric=wheel_radius_mm * state.twist_rad_geometric[:, 0],
        wheel_radius_mm=float(wheel_radius_mm),
        configuration=config,
        box_until_z=float(box_until_z),
        car_from_z=float(car_from_z),
    )
