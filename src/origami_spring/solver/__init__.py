"""Open structural solver: bar-and-hinge simulation of whole springs (issue 5).

``elements`` holds the element laws, ``model`` builds nodes/bars/hinges from a design, ``newton``
traces the equilibrium path under displacement control, ``results`` turns it into tables.
"""

from __future__ import annotations

from .elements import BarSet, ElementValues, HingeSet, bar_energy, dihedral_angles, hinge_energy
from .model import TIE_MODELS, SpringModel, Stiffness, build_model, free_state_z

__all__ = [
    "TIE_MODELS",
    "BarSet",
    "ElementValues",
    "HingeSet",
    "SpringModel",
    "Stiffness",
    "bar_energy",
    "build_model",
    "dihedral_angles",
    "free_state_z",
    "hinge_energy",
]
