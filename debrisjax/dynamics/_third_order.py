"""The third-order form of the free-fall-coordinate model (docs/model.md section 3b)."""

import equinox as eqx
import jax
import jax.numpy as jnp
from jaxtyping import Array

from .._body import Body, aerodynamic_constants
from .._environment import Environment
from .._initial import InitialConditions
from .._status import Status
from ._abstract import AbstractModel
from ._extra_event import ExtraEvent
from ._freefall import (
    check_uniform_gravity_constant_wind,
    freefall_observables,
    uniform_gravity,
)

BRANCHES = ("physical", "plus", "minus")


def _safe_div(num, den):
    """num / den, and 0 (zero gradient) where den = 0."""
    nonzero = den != 0
    return jnp.where(nonzero, num / jnp.where(nonzero, den, 1.0), 0.0)


def _safe_sqrt(x):
    """sqrt(max(x, 0)) with zero gradient (not NaN/inf) at and below 0."""
    positive = x > 0
    return jnp.where(positive, jnp.sqrt(jnp.where(positive, x, 1.0)), 0.0)


def _constants(body: Body, env: Environment, z):
    """(k, qa) at altitude z [m]."""
    return aerodynamic_constants(body, env.atmosphere.density(z))


def quadratic_coefficients(body: Body, k, qa, alpha, alpha_dot):
    """(P, Q, C_L, C_D) of alpha'' = P V^2 - Q V (constant density):

    P = qa C_M + k^2 C_L C_D + (l/2) qa C_Mq k C_L,
    Q = k C_L'(alpha) alpha' - (l/2) qa C_Mq alpha'.
    """
    c_l, c_d, c_m = body.aero.coefficients(alpha)
    dc_l = jax.grad(lambda a: body.aero.coefficients(a)[0])(alpha)
    half_l = body.length / 2.0
    cmq = body.aero.CMq
    p = qa * c_m + k**2 * c_l * c_d + half_l * qa * cmq * k * c_l
    q = k * dc_l * alpha_dot - half_l * qa * cmq * alpha_dot
    return p, q, c_l, c_d


def discriminant(p, q, alpha_ddot):
    """Delta = Q^2 + 4 P alpha'' (= (2 P V - Q)^2 along a true solution)."""
    return q**2 + 4.0 * p * alpha_ddot


def speed_root(p, q, alpha_ddot, sign):
    """The root V_s of P V^2 - Q V - alpha'' = 0 with label s = +1 ("plus", V = (Q + sqrt(Delta))
    / (2P)) or s = -1 ("minus"), Delta clipped at 0.

    Computed without cancellation: V = -2 alpha'' / (Q - s sqrt(Delta)) where s Q <= 0 (the
    denominator is then -s (|Q| + sqrt(Delta)), finite where P = 0: this is always the
    physical root at P = 0), else V = (Q + s sqrt(Delta)) / (2P) (no cancellation in the
    numerator). The two are equal where both are defined. A root at infinity (P = 0 and s Q > 0)
    and 0/0 are returned as 0; never NaN, with finite gradients."""
    sq = _safe_sqrt(discriminant(p, q, alpha_ddot))
    far = sign * q > 0
    return jnp.where(
        far, _safe_div(q + sign * sq, 2.0 * p), _safe_div(-2.0 * alpha_ddot, q - sign * sq)
    )


class ThirdOrderState(eqx.Module):
    """State of the third-order form (scalars): angle of attack `alpha` [rad] and its first two
    time derivatives `alpha_dot` [rad/s], `alpha_ddot` [rad/s^2]; the model's path angle `gamma`
    [rad] and absolute position `x`, `z` [m] (dX/dt = W + V cos(gamma), dZ/dt = V sin(gamma)
    - g t), for the ground event and the impact point; and the root label `sign` (+1 "plus",
    -1 "minus"; constant between branch points, flipped there on the physical branch)."""

    alpha: Array
    alpha_dot: Array
    alpha_ddot: Array
    gamma: Array
    x: Array
    z: Array
    sign: Array


def flip_label(t, state: ThirdOrderState) -> ThirdOrderState:
    """The state continued from a branch point of the physical branch: the root label
    flipped."""
    return eqx.tree_at(lambda s: s.sign, state, -state.sign)


def _label_sign(branch):
    return {"plus": 1.0, "minus": -1.0}[branch]


class ThirdOrderModel(AbstractModel):
    """Third-order ODE for alpha of the free-fall-coordinate model (docs/model.md section 3b),
    for CONSTANT DENSITY only (an atmosphere whose `is_uniform()` holds: `ConstantDensity`, or
    a `ScaledAtmosphere` of it; USSA76 and `Exponential` are refused with `ValueError`: their
    d rho/dZ makes alpha'' depend on gamma and z, and USSA76's jumps at the layer bases, which
    is not implemented). Uniform gravity and no (or constant) wind.

    alpha'' = P V^2 - Q V with V eliminated by the root of label s (`speed_root`);
    alpha''' = d/dt [P V^2 - Q V] along (A)-(C) with V' = -k V^2 C_D (JAX forward-mode autodiff,
    using C_L' and C_L'' of the aero model), and gamma' = k V C_L.

    `branch`:
    - "physical": start with s = sign(2 P0 V0 - Q0) (see `matching_label`) and flip s at each
      Delta = 0 event (a restart of the solve: `simulate` allows `max_branch_points` of them,
      then ends with status "max_restarts"). Follows `FreefallModel` only to about sqrt(rtol)
      after a branch point (the right side is non-Lipschitz there).
    - "plus" / "minus": a fixed root label; the run ends with status "branch_point" where Delta
      reaches 0 or goes negative (its time is the impact time field), or at t = 0 if the
      label's root is not a positive finite speed.
    """

    branch: str = eqx.field(static=True, default="physical")
    max_branch_points: int = eqx.field(static=True, default=256)

    def __check_init__(self):
        if self.branch not in BRANCHES:
            raise ValueError(
                f"model.branch = {self.branch!r} is not valid: must be one of {BRANCHES}"
            )
        if self.max_branch_points < 0:
            raise ValueError("model.max_branch_points must be >= 0")

    def check_environment(self, env: Environment) -> None:
        check_uniform_gravity_constant_wind("ThirdOrderModel", env)
        if not env.atmosphere.is_uniform():
            raise ValueError(
                "ThirdOrderModel is implemented for ConstantDensity only, got "
                f"{type(env.atmosphere).__name__} (USSA76's d rho/dZ jumps at layer bases; "
                "re-initialisation there is not implemented): use FreefallModel"
            )

    def _speed(self, state: ThirdOrderState, body: Body, env: Environment):
        k, qa = _constants(body, env, state.z)
        p, q, c_l, c_d = quadratic_coefficients(body, k, qa, state.alpha, state.alpha_dot)
        return speed_root(p, q, state.alpha_ddot, state.sign), k, c_l, c_d

    def initial_state(self, body: Body, initial: InitialConditions, env: Environment):
        alpha0 = jnp.asarray(initial.angle_of_attack, float)
        v0 = jnp.asarray(initial.speed, float)
        z0 = jnp.asarray(initial.altitude, float)
        k, qa = _constants(body, env, z0)
        c_l = body.aero.coefficients(alpha0)[0]
        alpha_dot = initial.pitch_rate - k * v0 * c_l
        p, q, _, _ = quadratic_coefficients(body, k, qa, alpha0, alpha_dot)
        if self.branch == "physical":
            sign = jnp.where(2.0 * p * v0 - q >= 0, 1.0, -1.0)
        else:
            sign = jnp.asarray(_label_sign(self.branch))
        return ThirdOrderState(
            alpha=alpha0,
            alpha_dot=jnp.asarray(alpha_dot, float),
            alpha_ddot=p * v0**2 - q * v0,
            gamma=jnp.asarray(initial.flight_path_angle, float),
            x=jnp.asarray(initial.x, float),
            z=z0,
            sign=sign,
        )

    def vector_field(self, t, state: ThirdOrderState, body: Body, env: Environment):
        k, qa = _constants(body, env, state.z)
        v, _, c_l, c_d = self._speed(state, body, env)

        def rhs(alpha, alpha_dot, speed):
            p, q, _, _ = quadratic_coefficients(body, k, qa, alpha, alpha_dot)
            return p * speed**2 - q * speed

        dv = -k * v**2 * c_d
        _, alpha_dddot = jax.jvp(
            rhs, (state.alpha, state.alpha_dot, v), (state.alpha_dot, state.alpha_ddot, dv)
        )
        return ThirdOrderState(
            alpha=state.alpha_dot,
            alpha_dot=state.alpha_ddot,
            alpha_ddot=alpha_dddot,
            gamma=k * v * c_l,
            x=env.wind(state.z) + v * jnp.cos(state.gamma),
            z=v * jnp.sin(state.gamma) - uniform_gravity(env) * t,
            sign=jnp.zeros_like(state.sign),
        )

    def branch_function(self, t, state: ThirdOrderState, body: Body, env: Environment):
        """With ratio = Delta / (Q^2 + 4 |P alpha''|) in [-1, 1]: sqrt(ratio) where ratio > 0,
        else ratio (its down-crossing of 0 is the branch point); -1 where the label's root is
        not a positive finite speed."""
        k, qa = _constants(body, env, state.z)
        p, q, _, _ = quadratic_coefficients(body, k, qa, state.alpha, state.alpha_dot)
        delta = discriminant(p, q, state.alpha_ddot)
        scale = q**2 + 4.0 * jnp.abs(p * state.alpha_ddot)
        v = speed_root(p, q, state.alpha_ddot, state.sign)
        ok = (v > 0) | ((v == 0) & (state.alpha_ddot == 0))
        ratio = _safe_div(delta, scale)
        # sqrt(ratio) ~ |2 P V - Q| is linear in t before a branch point, so the root finder's
        # tolerance on the function value (1e-9) locates it to ~1e-9 s (ratio itself, ~ t^2,
        # only to ~3e-5 s). Past it Delta stays at round-off level (~ -1e-10): kept as is, so
        # that the function is continuous there.
        return jnp.where(ok, jnp.where(ratio > 0, _safe_sqrt(ratio), ratio), -1.0)

    def extra_event(self, body: Body, env: Environment) -> ExtraEvent:
        """The branch-point event (`branch_function`): on the physical branch each of the
        first `max_branch_points` flips the root label (`flip_label`), the next ends the fall
        with "max_restarts"; on a fixed label the first ends it with "branch_point"."""
        function = lambda t, y: self.branch_function(t, y, body, env)  # noqa: E731
        if self.branch == "physical":
            return ExtraEvent(function, Status.MAX_RESTARTS, self.max_branch_points, flip_label)
        return ExtraEvent(function, Status.BRANCH_POINT, 0, flip_label)

    def observables(self, t, state: ThirdOrderState, body: Body, env: Environment):
        v, k, c_l, _ = self._speed(state, body, env)
        theta, q = state.alpha + state.gamma, state.alpha_dot + k * v * c_l
        return freefall_observables(t, state.x, state.z, v, state.gamma, theta, q, env)

    def altitude(self, t, state: ThirdOrderState):
        return state.z

    def vertical_speed(self, t, state: ThirdOrderState, body: Body, env: Environment):
        """dZ/dt = V sin(gamma) - g t [m/s] (V from the root, so it needs the body)."""
        v = self._speed(state, body, env)[0]
        return v * jnp.sin(state.gamma) - uniform_gravity(env) * t


def matching_label(body: Body, initial: InitialConditions, env: Environment) -> str:
    """The fixed root label ("plus" or "minus") whose root is V0 at t = 0: the sign of
    2 P0 V0 - Q0 (its root is V = (Q + s sqrt(Delta)) / (2P) with sqrt(Delta) = |2 P V0 - Q0|)."""
    state = ThirdOrderModel("physical").initial_state(body, initial, env)
    return "plus" if float(state.sign) > 0 else "minus"
