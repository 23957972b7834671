"""Mechanics of IOS/RIOS: the force-extension model (Eqs. 6-8), Table S2, and curve fitting.

Modules: :mod:`.geometry` (A1 ... C2 and the energy's angle terms from the folded geometry),
:mod:`.params` (Table S2/S3 presets, xi from z~0), :mod:`.model` (force, stiffness, energy),
:mod:`.fit` (least-squares fits of measured curves), :mod:`.columns` (the columns of
``origami-spring curve``: geometry and forces).
"""

from origami_spring.mechanics.columns import FORCE_COLUMNS as FORCE_COLUMNS
from origami_spring.mechanics.columns import curve_columns as curve_columns
from origami_spring.mechanics.columns import force_columns as force_columns
from origami_spring.mechanics.fit import FIT_PARAMETERS as FIT_PARAMETERS
from origami_spring.mechanics.fit import FitResult as FitResult
from origami_spring.mechanics.fit import fit_curve as fit_curve
from origami_spring.mechanics.fit import read_curve_csv as read_curve_csv
from origami_spring.mechanics.geometry import ANGLE_MODELS as ANGLE_MODELS
from origami_spring.mechanics.geometry import Coefficients as Coefficients
from origami_spring.mechanics.geometry import ShapeTerms as ShapeTerms
from origami_spring.mechanics.geometry import coefficients as coefficients
from origami_spring.mechanics.geometry import diagonal_crease_length_mm as diagonal_crease_length_mm
from origami_spring.mechanics.geometry import shape_terms as shape_terms
from origami_spring.mechanics.model import DESCRIPTIONS as DESCRIPTIONS
from origami_spring.mechanics.model import compression_work_mJ as compression_work_mJ
from origami_spring.mechanics.model import energy_mJ as energy_mJ
from origami_spring.mechanics.model import extension_mm as extension_mm
from origami_spring.mechanics.model import force_N as force_N
from origami_spring.mechanics.model import force_per_crease_length as force_per_crease_length
from origami_spring.mechanics.model import length_scale_mm as length_scale_mm
from origami_spring.mechanics.model import reduced_energy as reduced_energy
from origami_spring.mechanics.model import region as region
from origami_spring.mechanics.model import stiffness_N_per_mm as stiffness_N_per_mm
from origami_spring.mechanics.params import TABLE_S2 as TABLE_S2
from origami_spring.mechanics.params import TABLE_S3_MASS_G as TABLE_S3_MASS_G
from origami_spring.mechanics.params import MechanicsParams as MechanicsParams
from origami_spring.mechanics.params import paper_mass_g as paper_mass_g
from origami_spring.mechanics.params import params_for as params_for
from origami_spring.mechanics.params import preset_params as preset_params
from origami_spring.mechanics.params import xi_from_z0 as xi_from_z0
