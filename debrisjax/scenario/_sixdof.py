"""`SixDofScenario`: a checked 6-DOF set-up in SI units (a config with `[simulation] model =
"sixdof"`), the sibling of `Scenario` with the same `simulate()`."""

import dataclasses
import typing

from .._config_error import core_errors
from ..distributions import Dispersion, no_dispersion

if typing.TYPE_CHECKING:  # the 6-DOF core is imported on first use: planar runs start faster
    from ..sixdof import RigidBody, SixDofEnvironment, SixDofFlight, SixDofInitial

SIXDOF_MODEL = "sixdof"
"""[simulation] model of the 6-DOF rigid body over a WGS-84 or flat Earth."""


@dataclasses.dataclass(frozen=True, eq=False)
class SixDofScenario:
    """A fully checked 6-DOF set-up, in SI units.

    `body`, `initial` and `environment` are the arguments of `debrisjax.sixdof.simulate_sixdof`;
    `solver`, `rtol`, `atol`, `max_time` [s], `output_step` [s] and `max_steps` its settings.
    `resolved` is the whole config with defaults filled and every quantity in SI (JSON-
    serialisable); `units` maps each resolved key path to its SI unit. `site`: latitude,
    longitude, altitude, heading of the site [rad, m].
    """

    name: str
    body: "RigidBody"
    initial: "SixDofInitial"
    environment: "SixDofEnvironment"
    solver: str
    rtol: float
    atol: float
    max_time: float
    output_step: float
    max_steps: int
    resolved: dict
    units: dict = dataclasses.field(default_factory=dict)
    site: dict | None = None
    model: str = SIXDOF_MODEL
    batch_index: None = None
    """Always `None`: a 6-DOF config holds one body (as `Scenario.batch_index`)."""
    dispersion: Dispersion = dataclasses.field(default_factory=no_dispersion)
    """Distributions of uncertain parameters ([dispersion]); empty when not given."""
    derived: frozenset = frozenset()
    """Key paths the config computed from others: body.inertia when no inertia was given (it
    then scales with a new mass in `build_case`)."""

    def parameters(self) -> dict[str, float]:
        """Every continuous parameter as {key path: SI value} (`sixdof_parameters`)."""
        from ._sixdof_parameters import sixdof_parameters

        return sixdof_parameters(self)

    def simulate_keywords(self) -> dict:
        """The keywords of `simulate_sixdof` that [simulation] sets, the trajectory sampled
        every `output_step` [s]."""
        return dict(
            solver=self.solver,
            rtol=self.rtol,
            atol=self.atol,
            max_time=self.max_time,
            saveat=self.output_step,
            max_steps=self.max_steps,
        )

    def simulate(self) -> "SixDofFlight":
        """Run `simulate_sixdof` with `simulate_keywords()`."""
        from ..sixdof import simulate_sixdof

        with core_errors("simulation"):
            return simulate_sixdof(
                self.body, self.initial, self.environment, **self.simulate_keywords()
            )
