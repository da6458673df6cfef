"""dragonwing: impact dynamics of flexible insect wings.

Implements and reproduces "Impact Dynamics of a Dragonfly Wing": a cantilever
Kirchhoff plate, its static deflection, its assumed-modes response to a
rectangular pressure pulse and the quasi-steady lift of the deformation.
"""

from .errors import ParameterError
from .params import (
    Air,
    Config,
    Discretisation,
    InitialConditions,
    Lift,
    Load,
    Plate,
    Static,
    TimeWindow,
)

__version__ = "0.1.0"

__all__ = [
    "Air",
    "Config",
    "Discretisation",
    "InitialConditions",
    "Lift",
    "Load",
    "ParameterError",
    "Plate",
    "Static",
    "TimeWindow",
    "__version__",
]
