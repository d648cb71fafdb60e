"""Where a derivative is only local: a central finite-difference check of every entry.

Each parameter p_j is stepped by h_j = rel_step * s_j, s_j = |p_j| (1 SI unit where p_j = 0;
the default rel_step = 1e-3), and the metrics are solved at p - h_j e_j and p + h_j e_j. An
entry is flagged

- `mismatch` when the derivative and the central difference (m(p + h) - m(p - h)) / (2 h)
  disagree: in normalised units (x s_j / max(|m_i|, 1)) by more than `tolerance` (default
  1e-2) times the larger of the two plus a noise floor 10 max(rtol, atol) / rel_step of the
  solver's tolerances;
- `regime` when `full_rotations` differs among p - h, p and p + h (the body gains or loses a
  turn relative to the flow inside the stencil: an extra rotation before impact, or the
  switch between oscillation and rotation);
- `status` when one of the three falls did not end with ground impact.

`regime` and `status` flag every metric of that parameter. A flagged entry is a local
derivative that does not describe the response to a change of the size of the step.
"""

import equinox as eqx
import numpy as np

from .._status import Status
from ._functions import covering_falls, evaluate, free_keys
from ._jacobian import Sensitivity

FLAG_MISMATCH, FLAG_REGIME, FLAG_STATUS = 1, 2, 4
"""Bits of `SmoothnessCheck.flags`."""
FLAG_NAMES = {FLAG_MISMATCH: "mismatch", FLAG_REGIME: "regime", FLAG_STATUS: "status"}
DEFAULT_REL_STEP = 1e-3
"""Relative finite-difference step of `check_smoothness`."""
DEFAULT_TOLERANCE = 1e-2
"""Relative disagreement between derivative and finite difference that flags an entry."""


class SmoothnessCheck(eqx.Module):
    """Finite differences of a `Sensitivity` and the flags they raise.

    Shapes as in `Sensitivity` (*k = () or (k,)): `steps` (*k, n) the steps h_j [SI],
    `finite_difference` (*k, m, n) [SI per SI], `flags` (*k, m, n) integer bit sets of
    `FLAG_MISMATCH`, `FLAG_REGIME`, `FLAG_STATUS` (0: the derivative is trustworthy).
    """

    metrics: tuple[str, ...] = eqx.field(static=True)
    parameters: tuple[str, ...] = eqx.field(static=True)
    rel_step: float = eqx.field(static=True)
    tolerance: float = eqx.field(static=True)
    steps: np.ndarray
    finite_difference: np.ndarray
    flags: np.ndarray

    def labels(self) -> np.ndarray:
        """`flags` as strings (*k, m, n): '' or names joined by '+', e.g. 'mismatch+regime'."""
        return np.vectorize(flag_label, otypes=[str])(self.flags)


def flag_label(flags: int) -> str:
    """The names of the bits set in `flags`, joined by '+' ('' for none)."""
    return "+".join(name for bit, name in FLAG_NAMES.items() if int(flags) & bit)


def parameter_scale(point: np.ndarray) -> np.ndarray:
    """s = |p|, or 1 (SI unit) where p = 0: the scale of the steps and of the comparison."""
    return np.where(point == 0, 1.0, np.abs(point))


def fd_steps(point: np.ndarray, rel_step: float) -> np.ndarray:
    """Central-difference steps h = rel_step * s [SI] (`parameter_scale`), shaped as `point`."""
    if not (np.isfinite(rel_step) and 0 < rel_step < 1):
        raise ValueError(f"rel_step = {rel_step!r}: must be a number in (0, 1)")
    return rel_step * parameter_scale(point)


def smoothness_flags(
    derivative, finite_difference, point, value, rotations, status, *, tolerance, noise
) -> np.ndarray:
    """Flag bits (*k, m, n) from a derivative and its central difference (*k, m, n) at `point`
    (*k, n) with metric values `value` (*k, m); `rotations` and `status` (*k, n, 3) of the
    falls at p - h, p, p + h of each parameter. See the module docstring."""
    scale = parameter_scale(point)[..., None, :] / np.maximum(np.abs(value), 1.0)[..., None]
    a, b = derivative * scale, finite_difference * scale
    close = np.abs(a - b) <= tolerance * np.maximum(np.abs(a), np.abs(b)) + noise
    regime = np.any(rotations != rotations[..., 1:2], axis=-1)[..., None, :]
    failed = np.any(status != Status.IMPACT, axis=-1)[..., None, :]
    flags = np.where(close, 0, FLAG_MISMATCH) | np.where(regime, FLAG_REGIME, 0)
    return flags | np.where(failed, FLAG_STATUS, 0)


def check_smoothness(
    scenario,
    sensitivity: Sensitivity,
    *,
    rel_step: float = DEFAULT_REL_STEP,
    tolerance: float = DEFAULT_TOLERANCE,
    lanes: int = 64,
) -> SmoothnessCheck:
    """Central finite differences of every entry of `sensitivity` (2 n solves per fragment, in
    vmapped blocks of `lanes`) and the flags of the module docstring."""
    s = sensitivity
    n = len(s.parameters)
    points = np.reshape(s.input_values, (-1, len(s.inputs)))
    steps = fd_steps(points[:, :n], rel_step)
    count = points.shape[0]
    deltas = np.concatenate(
        [-steps[:, :, None] * np.eye(n), steps[:, :, None] * np.eye(n)], axis=1
    )  # (k, 2n, n): p - h_j e_j for every j, then p + h_j e_j
    stencil = np.repeat(points[:, None, :], 2 * n, axis=1)
    free = free_keys(scenario, s.parameters, s.explicit)

    def run(times):
        out = evaluate(
            scenario,
            s.inputs,
            s.parameters,
            free,
            s.metrics,
            stencil.reshape(-1, len(s.inputs)),
            deltas.reshape(-1, n),
            times,
            lanes,
        )
        return out, out[3]

    longest = float(np.nanmax(s.impact_time))
    values, status, rotations, _ = covering_falls(
        run, scenario, s.inputs, points, s.metrics, s.alpha_step, longest
    )
    values = values.reshape(count, 2, n, -1)
    fd = np.swapaxes((values[:, 1] - values[:, 0]) / (2 * steps[:, :, None]), 1, 2)
    flags = smoothness_flags(
        np.reshape(s.jacobian, fd.shape),
        fd,
        points[:, :n],
        np.reshape(s.value, (count, -1)),
        _three(rotations, s.full_rotations, count, n),
        _three(status, s.status, count, n),
        tolerance=tolerance,
        noise=10.0 * max(scenario.rtol, scenario.atol) / rel_step,
    )
    shape = np.shape(s.jacobian)
    return SmoothnessCheck(
        metrics=s.metrics,
        parameters=s.parameters,
        rel_step=float(rel_step),
        tolerance=float(tolerance),
        steps=steps.reshape(np.shape(s.point)),
        finite_difference=fd.reshape(shape),
        flags=flags.reshape(shape),
    )


def _three(stencil, centre, count: int, n: int) -> np.ndarray:
    """(k, n, 3): the stencil's values at p - h_j, the centre's at p, the stencil's at p + h_j."""
    stencil = stencil.reshape(count, 2, n)
    centre = np.broadcast_to(np.reshape(centre, (count, 1)), (count, n))
    return np.stack([stencil[:, 0], centre, stencil[:, 1]], axis=-1)
