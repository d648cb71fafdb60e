"""`Scenario`: a fully checked simulation set-up in SI units (what a config file describes), and
the model of motion it names (docs/model.md sections 2-3b and 9)."""

import dataclasses

from .. import (
    AbstractAtmosphere,
    AbstractGravity,
    AbstractWind,
    Body,
    Environment,
    Flight,
    InitialConditions,
    dynamics,
)
from .._config_error import ConfigError, core_errors
from ..distributions import Dispersion, no_dispersion
from ._parameters import Case, parameters, simulate_case

MODELS = {
    "planar": "PlanarModel",
    "freefall": "FreefallModel",
    "freefall_third_order": "ThirdOrderModel",
}
"""[simulation] model -> its class in `debrisjax.dynamics`."""
BRANCHES = ("physical", "plus", "minus")
"""[simulation] branch of the third-order model: the root of its quadratic in V it follows."""


@dataclasses.dataclass(frozen=True, eq=False)
class Scenario:
    """A fully checked simulation set-up, in SI units.

    `resolved` is the whole config with defaults filled and every quantity in SI (m, kg, s,
    rad, rad/s, kg/m^3): JSON-serialisable, and itself a valid config. `units` maps each
    resolved key path (e.g. 'initial.altitude') to its SI unit ('' if dimensionless).
    """

    name: str
    body: Body
    initial: InitialConditions
    atmosphere: AbstractAtmosphere
    wind: AbstractWind
    gravity: AbstractGravity
    ground_altitude: float
    solver: str
    rtol: float
    atol: float
    max_time: float
    output_step: float
    model: str
    max_steps: int
    resolved: dict
    units: dict = dataclasses.field(default_factory=dict)
    branch: str | None = None
    batch_index: int | None = None
    """Position of the body in a `[[body]]` batch config; `None` for a single `[body]`."""
    dispersion: Dispersion = dataclasses.field(default_factory=no_dispersion)
    """Distributions of uncertain parameters ([dispersion]); empty when not given."""
    site: dict | None = None
    """[site] launch site: latitude, longitude [rad] and azimuth [rad from north, clockwise]
    of the downrange axis, or `None` (impact points are then local only)."""
    derived: frozenset = frozenset()
    """Key paths the config computed from others (default inertia, reference area, CM_alpha
    from cp_cm_distance); `build_case` re-derives them from new values."""

    def parameters(self) -> dict[str, float]:
        """Every continuous parameter as {config key path: SI value}; see `build_case`."""
        return parameters(self)

    def dynamics(self):
        """The model of motion (`debrisjax.dynamics`) named by [simulation] model."""
        return build_model(self.model, self.branch)

    def environment(self) -> Environment:
        """Atmosphere, wind, gravity and ground altitude as one `debrisjax.Environment`."""
        return Environment(self.atmosphere, self.wind, self.gravity, self.ground_altitude)

    def simulate(self) -> Flight:
        """Run `debrisjax.simulate`, sampling the trajectory every `output_step` [s]."""
        case = Case(self.body, self.initial, self.environment())
        with core_errors("simulation"):
            return simulate_case(self, case, saveat=self.output_step, solver=self.solver)


def build_model(name: str, branch: str | None = None):
    """The `debrisjax.dynamics` model of [simulation] model `name` (`branch`: third order)."""
    cls = getattr(dynamics, MODELS[name], None)
    if cls is None:
        raise ConfigError(
            f"simulation.model = {name!r}: not available yet (debrisjax.dynamics has no "
            f"{MODELS[name]} in this version); use 'planar'",
            key="simulation.model",
        )
    with core_errors("simulation.model"):
        return cls(branch=branch) if name == "freefall_third_order" else cls()
