"""Models of motion of one body."""

from ._abstract import AbstractModel as AbstractModel
from ._extra_event import ExtraEvent as ExtraEvent
from ._freefall import FreefallModel as FreefallModel
from ._freefall import FreefallState as FreefallState
from ._planar import PlanarModel as PlanarModel
from ._planar import PlanarState as PlanarState
from ._third_order import ThirdOrderModel as ThirdOrderModel
from ._third_order import ThirdOrderState as ThirdOrderState
from ._third_order import matching_label as matching_label
