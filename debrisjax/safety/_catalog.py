"""The fragment catalog's classes (read from a safety-area config by `debrisjax.io`): each a
count of fragments per breakup, a body with its aerodynamics and dispersion, a casualty area and
a breakup velocity-increment distribution (docs/safety_area.md)."""

import dataclasses
import zlib

from ..scenario import Scenario
from ._breakup import Breakup

RELEASE_KEYS = ("initial.x", "initial.altitude", "initial.speed", "initial.flight_path_angle")
"""Set per fragment from the nominal trajectory and the breakup: not dispersible per class."""


@dataclasses.dataclass(frozen=True, eq=False)
class FragmentClass:
    """One class of the catalog: `count` fragments per breakup, each of `casualty_area`
    [m^2]; `scenario` (a `Scenario`, or a `SixDofScenario` in a 6-DOF config) holds its body,
    aero, dispersion, the shared environment and the shared [simulation] with the class's
    overrides (its [initial] is a placeholder: every sample's release state replaces it);
    `breakup` draws its velocity increments; `resolved` is its table in SI."""

    name: str
    count: int
    casualty_area: float
    scenario: Scenario
    breakup: Breakup
    resolved: dict

    @property
    def stream(self) -> int:
        """The class's 31-bit random stream id, CRC-32 of its name (independent of its place
        in the catalog)."""
        return zlib.crc32(self.name.encode()) & 0x7FFFFFFF
