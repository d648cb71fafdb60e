"""Why a Monte Carlo sample failed, as one line of text per sample.

A sample fails when its solve did not end in ground impact (any `Status` but `impact`) or
when an output is not finite. Its cause names the status and what ran out (the budget from
the config) or, for a non-physical draw, the offending input with its valid range.
"""

import numpy as np

from .. import check_inputs
from .._status import Status
from ..scenario import SIXDOF_MODEL, build_case, stepsize_controller
from ..sixdof import check_sixdof_inputs

_CAUSES = {
    Status.MAX_TIME: "no ground impact within simulation.max_time = {max_time:g} s",
    Status.MAX_STEPS: "used simulation.max_steps = {max_steps} solver steps in one segment "
    "before impact",
    Status.SOLVER_FAILURE: "the solver or the event root finder failed",
    Status.NON_PHYSICAL: "non-physical input, not integrated",
    Status.OUT_OF_ATMOSPHERE: "left the atmosphere model's altitude range",
    Status.BRANCH_POINT: "the third-order solution reached its branch point",
    Status.MAX_RESTARTS: "the model's restart budget was spent",
}


def failure_causes(scenario, values: dict, outputs: dict) -> np.ndarray:
    """The cause of failure of each sample, "" where it succeeded: (k,) str.

    `values`: {key path: (k,) SI inputs}; `outputs`: {column: (k,)} of `ChunkSolver`."""
    codes = np.asarray(outputs["status"])
    causes = np.full(len(codes), "", dtype=object)
    floats = [name for name, column in outputs.items() if np.asarray(column).dtype.kind == "f"]
    for i in np.flatnonzero(codes != Status.IMPACT):
        status = Status(int(codes[i]))
        causes[i] = f"{status.label}: {_cause(scenario, status, values, i)}"
    for i in np.flatnonzero(causes == ""):
        bad = [name for name in floats if not np.isfinite(outputs[name][i])]
        if bad:
            causes[i] = f"non-finite output: {', '.join(f'{n} = {outputs[n][i]}' for n in bad)}"
    return causes.astype(str)


def _cause(scenario, status: Status, values: dict, i: int) -> str:
    if status == Status.NON_PHYSICAL:
        try:  # the concrete twins of the traced checks: the message names the key and range
            case = build_case(scenario, {name: float(column[i]) for name, column in values.items()})
            if scenario.model == SIXDOF_MODEL:
                check_sixdof_inputs(case.body, case.initial, case.environment)
            else:
                controller = stepsize_controller(scenario)
                check_inputs(case.initial, case.environment, stepsize_controller=controller)
        except ValueError as exc:
            return str(exc)
    return _CAUSES[status].format(max_time=scenario.max_time, max_steps=scenario.max_steps)
