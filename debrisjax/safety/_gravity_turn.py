"""A built-in nominal ascent: a point-mass gravity turn over a flat, non-rotating Earth.

State (x, z, u, w, m): downrange position, altitude, the velocity's components [m, m/s] and
the mass [kg]. With thrust T along the unit vector e, drag D = rho(z) |v|^2 C_D S / 2 (USSA76,
still air) against the velocity and constant gravity g0:

    m dv/dt = T e - D v / |v| - m g0 e_z,     dm/dt = -m_p / t_b  while t < t_b (else 0)

T acts for the burn time t_b, burning the propellant mass m_p at a constant rate. Vertical rise
(e = e_z) until the pitch time t_p; there the velocity is turned downrange by the pitch kick
(flight-path angle 90 deg -> 90 deg - kick); after it e = v / |v| (gravity turn; after burn-out
a ballistic coast with drag). Integrated by the classical fourth-order Runge-Kutta method with
steps of at most `step`, the pitch time and burn-out falling on step boundaries. A textbook
model (e.g. Wiesel, Spaceflight Dynamics, ch. 9) for the early, suborbital ascent: no Earth
curvature or rotation, no thrust pressure correction, no steering law beyond the kick.
"""

import dataclasses
import math

import jax
import jax.numpy as jnp
import numpy as np

from .._constants import G0
from ..atmosphere import USSA76
from ._trajectory import NominalTrajectory


@dataclasses.dataclass(frozen=True)
class GravityTurn:
    """Parameters of the ascent (SI): lift-off `mass` [kg], constant `thrust` [N] for
    `burn_time` [s] burning `propellant_mass` [kg], drag coefficient `drag_coefficient` on the
    `reference_area` [m^2], vertical rise until `pitch_time` [s], then a `pitch_kick` [rad];
    launch `altitude` [m] above sea level, vertical `initial_speed` [m/s] at t = 0 (e.g. a
    tower or rail exit), Runge-Kutta `step` [s]."""

    mass: float
    thrust: float
    propellant_mass: float
    burn_time: float
    reference_area: float
    drag_coefficient: float
    pitch_time: float
    pitch_kick: float
    altitude: float = 0.0
    initial_speed: float = 0.0
    step: float = 0.05

    def __post_init__(self):
        checks = [
            ("mass", self.mass > 0.0, "must be > 0 kg"),
            ("thrust", self.thrust >= 0.0, "must be >= 0 N"),
            (
                "propellant_mass",
                0.0 <= self.propellant_mass < self.mass,
                f"must be in [0, mass = {self.mass!r}) kg",
            ),
            ("burn_time", self.burn_time > 0.0, "must be > 0 s"),
            ("reference_area", self.reference_area > 0.0, "must be > 0 m^2"),
            ("drag_coefficient", self.drag_coefficient >= 0.0, "must be >= 0"),
            ("pitch_time", self.pitch_time >= 0.0, "must be >= 0 s"),
            ("pitch_kick", 0.0 <= self.pitch_kick < math.pi / 2, "must be in [0, 90) deg"),
            ("altitude", 0.0 <= self.altitude < 1e6, "must be in [0, 1000) km (USSA76)"),
            ("initial_speed", self.initial_speed >= 0.0, "must be >= 0 m/s"),
            ("step", self.step > 0.0, "must be > 0 s"),
        ]
        for name, ok, requirement in checks:
            value = getattr(self, name)
            if not (math.isfinite(value) and ok):
                raise ValueError(f"launch.gravity_turn.{name} = {value!r}: {requirement}")

    def simulate(self, duration: float) -> NominalTrajectory:
        """The ascent from t = 0 to `duration` [s] (> 0), one row per Runge-Kutta step."""
        if not (math.isfinite(duration) and duration > 0.0):
            raise ValueError(f"gravity turn duration = {duration!r} s: must be > 0")
        bounds = sorted(
            {0.0, duration, *(t for t in (self.pitch_time, self.burn_time) if t < duration)}
        )
        starts, widths = [], []
        for a, b in zip(bounds[:-1], bounds[1:], strict=True):
            n = max(math.ceil((b - a) / self.step), 1)
            starts.append(a + (b - a) * np.arange(n) / n)
            widths.append(np.full(n, (b - a) / n))
        start, width = np.concatenate(starts), np.concatenate(widths)
        flags = (start < self.burn_time, start < self.pitch_time, start == self.pitch_time)
        y0 = np.array([0.0, self.altitude, 0.0, self.initial_speed, self.mass])
        states = np.asarray(_integrate(self._constants(), y0, width, *flags))
        y = np.vstack([y0, states])
        speed = np.hypot(y[:, 2], y[:, 3])
        return NominalTrajectory(
            time=np.append(start, duration),
            x=y[:, 0],
            altitude=y[:, 1],
            speed=speed,
            flight_path_angle=np.where(speed > 0.0, np.arctan2(y[:, 3], y[:, 2]), np.pi / 2),
            source="gravity_turn",
        )

    def _constants(self) -> jax.Array:
        """(thrust, mass flow, C_D S, kick) as one array, so that one program serves all."""
        flow = self.propellant_mass / self.burn_time
        area = self.drag_coefficient * self.reference_area
        return jnp.array([self.thrust, flow, area, self.pitch_kick])


def _rate(c, y, thrusting, vertical):
    """d(x, z, u, w, m)/dt of the module docstring; flags select thrust and its direction."""
    thrust, flow, drag_area, _ = c
    velocity = y[2:4]
    speed = jnp.sqrt(jnp.sum(velocity**2))
    along = velocity / jnp.where(speed > 0.0, speed, 1.0)
    direction = jnp.where(vertical, jnp.array([0.0, 1.0]), along)
    rho = USSA76().density(y[1])
    force = jnp.where(thrusting, thrust, 0.0) * direction - 0.5 * rho * drag_area * speed * velocity
    accel = force / y[4] - jnp.array([0.0, G0])
    return jnp.concatenate([velocity, accel, jnp.where(thrusting, -flow, 0.0)[None]])


@jax.jit
def _integrate(c, y0, width, thrusting, vertical, kick):
    """States (n, 5) after each of n RK4 steps of widths `width` (n,); the velocity is turned
    by the pitch kick c[3] before the step flagged by `kick`."""

    def step(y, xs):
        h, thr, vert, turn = xs
        cos, sin = jnp.cos(c[3]), jnp.sin(c[3])
        u, w = y[2], y[3]
        kicked = y.at[2].set(u * cos + w * sin).at[3].set(w * cos - u * sin)
        y = jnp.where(turn, kicked, y)
        f = lambda state: _rate(c, state, thr, vert)  # noqa: E731
        k1 = f(y)
        k2 = f(y + 0.5 * h * k1)
        k3 = f(y + 0.5 * h * k2)
        k4 = f(y + h * k3)
        y = y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        return y, y

    xs = tuple(jnp.asarray(a) for a in (width, thrusting, vertical, kick))
    return jax.lax.scan(step, jnp.asarray(y0), xs)[1]
