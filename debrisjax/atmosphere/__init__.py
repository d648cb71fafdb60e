"""Atmosphere models: density, pressure, temperature and speed of sound against altitude."""

from ._abstract import AbstractAtmosphere as AbstractAtmosphere
from ._scaled import ScaledAtmosphere as ScaledAtmosphere
from ._simple import ConstantDensity as ConstantDensity
from ._simple import Exponential as Exponential
from ._ussa76 import USSA76 as USSA76
