"""papilio.morphology: what the animal is.

Four rigid bodies (spheroidal thorax and abdomen, two flat wings on a polynomial planform),
their mass properties computed from the shapes, the joints that fix them to the thorax, and
species presets stored as data files. See :mod:`papilio.morphology.butterfly` for the frames.
"""

from papilio.morphology.body import Joint, RigidBody
from papilio.morphology.butterfly import (
    BODY_NAMES,
    Butterfly,
    MassProperties,
    WingTorsion,
)
from papilio.morphology.catalog import available_presets, load_preset, preset_data
from papilio.morphology.planform import (
    PlateMoments,
    WingPlanform,
    butterfly_area_ratio_range,
    plate_body,
)
from papilio.morphology.shapes import Spheroid, spheroid_body

__all__ = [
    "BODY_NAMES",
    "Butterfly",
    "Joint",
    "MassProperties",
    "PlateMoments",
    "RigidBody",
    "Spheroid",
    "WingPlanform",
    "WingTorsion",
    "available_presets",
    "butterfly_area_ratio_range",
    "load_preset",
    "plate_body",
    "preset_data",
    "spheroid_body",
]
