"""The diffrax solvers selectable by name."""

import diffrax

from .solvers import Rodas5P, Ros23

SOLVERS = {
    "tsit5": diffrax.Tsit5,
    "dopri5": diffrax.Dopri5,
    "dopri8": diffrax.Dopri8,
    "kvaerno3": diffrax.Kvaerno3,
    "kvaerno4": diffrax.Kvaerno4,
    "kvaerno5": diffrax.Kvaerno5,
    "ros23": Ros23,
    "rodas5p": Rodas5P,
}
"""Name -> solver class. Tsit5/Dopri5/Dopri8 are explicit; Kvaerno* are stiff (ESDIRK); ros23
is the Rosenbrock 2(3) pair of MATLAB's ode23s and rodas5p the Rosenbrock 5(4) method Rodas5P of
Steinebach 2023 (both stiff, linearly implicit, Jacobian from JAX)."""


def resolve_solver(solver) -> diffrax.AbstractSolver:
    """A diffrax solver from a name in `SOLVERS` or an existing solver instance."""
    if isinstance(solver, diffrax.AbstractSolver):
        return solver
    if isinstance(solver, str) and solver.lower() in SOLVERS:
        return SOLVERS[solver.lower()]()
    raise ValueError(
        f"simulation.solver = {solver!r} is not valid: must be one of {sorted(SOLVERS)}"
        " or a diffrax.AbstractSolver"
    )
