"""`solver = "auto"`: explicit or stiff, from the eigenvalues of the body's Jacobian."""

import equinox as eqx
import jax
import numpy as np
from jax.flatten_util import ravel_pytree

from ._body import Body
from ._environment import Environment
from ._initial import InitialConditions
from ._validation import is_concrete
from .dynamics import AbstractModel

STIFFNESS_THRESHOLD = 10.0
"""Stiff when the fastest decay rate exceeds this many times the fastest oscillation rate."""

EXPLICIT, STIFF = "tsit5", "rodas5p"


def stiffness_ratio(
    model: AbstractModel, body: Body, initial: InitialConditions, env: Environment
) -> float:
    """max(-Re lambda) / max(max |Im lambda|, max Re lambda, min(smallest nonzero |lambda|,
    max(-Re lambda))) over the eigenvalues lambda of d(vector field)/d(state) at release,
    and also at the same state slowed to a tenth of its speed (a strongly damped pitch mode
    separates from the others as the fragment slows). Large values mean a decay much faster
    than the motion an explicit solver must follow anyway: stiffness. A growing mode (a
    tumbling body past its static stability, whose pitch eigenvalues are +-sqrt(...)) is such
    motion too: any solver must resolve it."""
    ratios = []
    for scale in (1.0, 0.1):
        slowed = eqx.tree_at(lambda i: i.speed, initial, initial.speed * scale)
        state = model.initial_state(body, slowed, env)
        flat, unravel = ravel_pytree(state)

        def field(flat_state, unravel=unravel):
            return ravel_pytree(model.vector_field(0.0, unravel(flat_state), body, env))[0]

        eigenvalues = np.linalg.eigvals(np.asarray(jax.jacfwd(field)(flat)))
        decay = float(np.max(-eigenvalues.real, initial=0.0))
        growth = float(np.max(eigenvalues.real, initial=0.0))
        magnitudes = np.abs(eigenvalues)
        slowest = float(np.min(magnitudes[magnitudes > 1e-12], initial=np.inf))
        oscillation = float(np.max(np.abs(eigenvalues.imag)))
        motion = max(oscillation, growth, min(slowest, decay), 1e-12)
        ratios.append(decay / motion)
    return max(ratios)


def choose_solver(model, body, initial, env) -> str:
    """ "rodas5p" if `stiffness_ratio` > STIFFNESS_THRESHOLD, else "tsit5". Needs concrete
    inputs (the choice decides what is compiled)."""
    if not is_concrete((body, initial)):
        raise ValueError(
            'simulation.solver = "auto" needs concrete inputs (it is decided before '
            "compilation): choose a solver by name under jit/vmap"
        )
    ratio = stiffness_ratio(model, body, initial, env)
    return STIFF if ratio > STIFFNESS_THRESHOLD else EXPLICIT
