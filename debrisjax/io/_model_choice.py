"""Which model a parsed config names, and the guard of the commands that run planar models
only; without importing the 6-DOF core (planar runs start faster)."""

from .._config_error import ConfigError
from ..scenario import SIXDOF_MODEL


def is_sixdof(data) -> bool:
    """Whether the parsed config names `[simulation] model = "sixdof"`."""
    sim = data.get("simulation") if isinstance(data, dict) else None
    return isinstance(sim, dict) and sim.get("model") == SIXDOF_MODEL


def planar_only(scenario, command: str):
    """`scenario` if it is planar, else `ConfigError`: `command` runs the planar models only."""
    if scenario.model == SIXDOF_MODEL:
        raise ConfigError(
            f"simulation.model = 'sixdof': `debrisjax {command}` runs the planar models only; "
            "`debrisjax simulate` and `validate` run 6-DOF configs",
            key="simulation.model",
        )
    return scenario
