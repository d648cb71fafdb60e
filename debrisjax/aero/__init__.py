"""Aerodynamic coefficient models: one interface (`AbstractAero`), several laws."""

from ._abstract import AbstractAero as AbstractAero
from ._abstract import AbstractAlphaAero as AbstractAlphaAero
from ._constant_drag import ConstantDragAero as ConstantDragAero
from ._full_circle import FullCircleAero as FullCircleAero
from ._linear import LinearAero as LinearAero
from ._table_checks import SYMMETRIES as SYMMETRIES
from ._tabulated import TabulatedAero as TabulatedAero
