"""The interface of a model of motion: state, vector field and observables of one body."""

import abc

import equinox as eqx
from jaxtyping import Array, Float, PyTree

from .._body import Body
from .._environment import Environment
from .._initial import InitialConditions
from ._extra_event import ExtraEvent


class AbstractModel(eqx.Module):
    """Equations of motion of ONE body in a vertical plane (vmap for batches).

    A model owns its state layout (a PyTree of scalars) and says how to build it from the
    user's initial conditions, how it evolves, and what it means physically (`observables`).
    """

    @abc.abstractmethod
    def initial_state(self, body: Body, initial: InitialConditions, env: Environment) -> PyTree:
        """State at t = 0."""

    @abc.abstractmethod
    def vector_field(self, t, state: PyTree, body: Body, env: Environment) -> PyTree:
        """d state / dt at time t [s]."""

    @abc.abstractmethod
    def observables(self, t, state: PyTree, body: Body, env: Environment) -> dict[str, Array]:
        """Physical quantities at (t, state), each a scalar in SI units. Keys at least:
        x, z [m], u, w (ground-relative velocity) [m/s], airspeed [m/s], gamma (air-relative
        flight-path angle, wrapped to (-pi, pi]) [rad], theta (pitch angle, unwrapped) [rad],
        q [rad/s], alpha (wrapped) [rad], density [kg/m^3]."""

    @abc.abstractmethod
    def altitude(self, t, state: PyTree) -> Float[Array, ""]:
        """Altitude Z [m] (the ground event is Z - h_ground)."""

    @abc.abstractmethod
    def vertical_speed(self, t, state: PyTree, body: Body, env: Environment) -> Float[Array, ""]:
        """dZ/dt [m/s] (the apogee event is its down-crossing of 0)."""

    @abc.abstractmethod
    def check_environment(self, env: Environment) -> None:
        """Raise `ValueError` for an environment the model cannot handle."""

    @abc.abstractmethod
    def extra_event(self, body: Body, env: Environment) -> ExtraEvent | None:
        """The model's own event besides the ground and the apogee (`ExtraEvent`), or `None`
        without one."""
