"""`simulate_batch`: many bodies and release states in one vmapped solve per model structure."""

import jax
import jax.numpy as jnp
import numpy as np

from ._body import Body
from ._initial import InitialConditions
from ._results import Flight
from ._simulate import simulate


def _signature(body: Body, initial: InitialConditions):
    """What must agree for two elements to share a vmap: tree structure and leaf shapes."""
    leaves, structure = jax.tree_util.tree_flatten((body, initial))
    return structure, tuple(np.shape(leaf) for leaf in leaves)


def stack(trees: list):
    """PyTrees of one structure -> one PyTree with a leading batch axis."""
    return jax.tree_util.tree_map(lambda *x: jnp.stack([jnp.asarray(v) for v in x]), *trees)


def unstack(tree, count: int) -> list:
    """Inverse of `stack`: the `count` elements of a batched PyTree."""
    return [jax.tree_util.tree_map(lambda x, i=i: x[i], tree) for i in range(count)]


def simulate_batch(
    bodies: list[Body], initials: list[InitialConditions], **simulate_kwargs
) -> list[Flight]:
    """Simulate `bodies[i]` released at `initials[i]` for every i, vmapped.

    Bodies whose aero models differ in type or table size cannot share a vmap: elements are
    grouped by tree structure and leaf shapes, each group is one `jax.vmap(simulate)` (one
    compile per group), and the flights come back in input order. `initials` may also be one
    `InitialConditions` shared by all bodies. `simulate_kwargs` (`environment`, `solver`,
    `stepsize_controller`, `saveat`, ...) are shared by all elements; see
    `debrisjax.simulate`.

    **Returns:** a list of unbatched `Flight`s, one per body. Each element keeps its own
    status: one failing body does not affect the others.
    """
    bodies = list(bodies)
    if isinstance(initials, InitialConditions):
        initials = [initials] * len(bodies)
    initials = list(initials)
    if len(initials) != len(bodies):
        raise ValueError(f"got {len(bodies)} bodies but {len(initials)} initial conditions")
    groups: dict = {}
    for index, pair in enumerate(zip(bodies, initials, strict=True)):
        groups.setdefault(_signature(*pair), []).append(index)
    run = jax.vmap(lambda body, initial: simulate(body, initial, **simulate_kwargs))
    flights: list = [None] * len(bodies)
    for indices in groups.values():
        batched = run(stack([bodies[i] for i in indices]), stack([initials[i] for i in indices]))
        for i, flight in zip(indices, unstack(batched, len(indices)), strict=True):
            flights[i] = flight
    return flights
