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

A parameter at the edge of its valid range (`debrisjax._ranges`, e.g. a ground altitude of
0 m, the lowest altitude of USSA76) has one side of its stencil outside it: that fall is
"non_physical", and the difference is taken on the other side instead, second order,
(-3 m(p) + 4 m(p + h) - m(p + 2 h)) / (2 h) or its mirror (two more solves: p + 2 h, and p
again by the stencil's program), with the flags of p, p + h and p + 2 h.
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
    `FLAG_MISMATCH`, `FLAG_REGIME`, `FLAG_STATUS` (0: the derivative is trustworthy),
    `one_sided` (*k, n): the parameter lies at the edge of its valid range and its difference
    is one-sided (round-off enters it about 4 times as much as a central one's).
    """

    metrics: tuple[str, ...] = eqx.field(static=True)
    parameters: tuple[str, ...] = eqx.field(static=True)
    rel_step: float = eqx.field(static=True)
    tolerance: float = eqx.field(static=True)
    steps: np.ndarray
    finite_difference: np.ndarray
    flags: np.ndarray
    one_sided: np.ndarray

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
    vmapped blocks of `lanes`; two more for each parameter at the edge of its valid range) and
    the flags of the module docstring."""
    s = sensitivity
    n = len(s.parameters)
    points = np.reshape(s.input_values, (-1, len(s.inputs)))
    steps = fd_steps(points[:, :n], rel_step)
    count = points.shape[0]
    free = free_keys(scenario, s.parameters, s.explicit)
    longest = float(np.nanmax(s.impact_time))

    def solve(at, deltas):
        """(values (e, m), status (e,), full_rotations (e,)) at points `at` + `deltas`."""

        def run(times):
            out = evaluate(
                scenario, s.inputs, s.parameters, free, s.metrics, at, deltas, times, lanes
            )
            return out, out[3]

        return covering_falls(run, scenario, s.inputs, at, s.metrics, s.alpha_step, longest)[:3]

    signs = np.array([-1.0, 1.0])[None, :, None, None]  # (1, 2, 1, 1): p - h_j e_j, p + h_j e_j
    deltas = signs * steps[:, None, :, None] * np.eye(n)  # (k, 2, n, n)
    values, status, rotations = solve(np.repeat(points, 2 * n, axis=0), deltas.reshape(-1, n))
    values = values.reshape(count, 2, n, -1)
    status, rotations = status.reshape(count, 2, n), rotations.reshape(count, 2, n)
    fd = (values[:, 1] - values[:, 0]) / (2 * steps[:, :, None])  # (k, n, m)
    one_sided = _one_sided(solve, points, steps, values, status, rotations, fd)
    fd = np.swapaxes(fd, 1, 2)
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
        one_sided=one_sided.reshape(np.shape(s.point)),
    )


def _one_sided(solve, points, steps, values, status, rotations, fd) -> np.ndarray:
    """Where one side of a stencil is non_physical (outside the valid range), replace the
    central difference in `fd` (k, n, m) by the second-order one-sided one on the other side,
    (-3 m(p) + 4 m(p + h) - m(p + 2 h)) / (2 h) (or its mirror), and that side's `values`,
    `status`, `rotations` (k, 2, n) by those at p +- 2 h, in place. Returns where (k, n)."""
    outside = status == Status.NON_PHYSICAL
    mask = outside[:, 0] ^ outside[:, 1]
    one_sided = np.argwhere(mask)  # (e, 2): fragment i, parameter j
    if one_sided.size == 0:
        return mask
    i, j = one_sided[:, 0], one_sided[:, 1]
    side = np.where(outside[i, 0, j], 0, 1)  # the side outside the range
    direction = np.where(side == 0, 1.0, -1.0)  # toward the inside
    e = len(i)
    # p +- 2 h, then p itself, solved by the stencil's program: the centre of the Jacobian's
    # own program rounds differently, and a one-sided difference does not cancel that.
    far = np.zeros((2 * e, steps.shape[1]))
    far[np.arange(e), j] = 2.0 * direction * steps[i, j]
    solved, solved_status, solved_rotations = solve(np.tile(points[i], (2, 1)), far)
    far_values, at_p = solved[:e], solved[e:]
    far_status, far_rotations = solved_status[:e], solved_rotations[:e]
    near = values[i, 1 - side, j]
    fd[i, j] = (
        direction[:, None] * (-3.0 * at_p + 4.0 * near - far_values) / (2.0 * steps[i, j][:, None])
    )
    values[i, side, j] = far_values
    status[i, side, j] = far_status
    rotations[i, side, j] = far_rotations
    return mask


def _three(stencil, centre, count: int, n: int) -> np.ndarray:
    """(k, n, 3): the stencil's values at p - h_j, the centre's at p, the stencil's at p + h_j."""
    centre = np.broadcast_to(np.reshape(centre, (count, 1)), (count, n))
    return np.stack([stencil[:, 0], centre, stencil[:, 1]], axis=-1)
