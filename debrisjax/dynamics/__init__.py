"""Models of motion of one body."""

from ._abstract import AbstractModel as AbstractModel
from ._planar import PlanarModel as PlanarModel
from ._planar import PlanarState as PlanarState
