"""Checks of an aerodynamic table (docs/model.md section 4): the rows, full-circle coverage, the
mirror symmetry of a body tabulated on [0, 180] deg, and C_D >= 0 on the whole spline."""

from collections.abc import Callable

import numpy as np

from ._spline import TWO_PI

SYMMETRIES = ("none", "mirror")
"""`symmetry` of a table: "none" (it covers the full circle) or "mirror" (0 to 180 deg of a body
symmetric about its axis: C_L, C_M odd and C_D even about 0 and 180 deg)."""
MAX_ANGLES = 1440
"""Most angles on the circle (a 0.25 deg spacing): the spline's dense solve grows like n^3
(1440 angles: about 0.5 s)."""
_ZERO = 1e-9
"""Relative tolerance of "equal" and "zero": a fraction of the column's largest magnitude."""


def check_symmetry(symmetry, where: str) -> None:
    """Raise `ValueError` unless `symmetry` is one of `SYMMETRIES`."""
    if not isinstance(symmetry, str) or symmetry not in SYMMETRIES:
        options = ", ".join(repr(s) for s in SYMMETRIES)
        raise ValueError(f"{where}: symmetry = {symmetry!r}; expected one of {options}")


def mirror(columns: dict, xp) -> dict:
    """The full circle from rows on [0, 180] deg (first row 0, last 180 deg): each row 0 < a < 180
    repeated at 360 - a with C_L, C_M negated and C_D kept. `xp` is numpy or jax.numpy."""
    sign = {"alpha_deg": -1.0, "CL": -1.0, "CD": 1.0, "CM": -1.0}
    return {
        name: xp.concatenate([v, (360.0 if name == "alpha_deg" else 0.0) + sign[name] * v[-2:0:-1]])
        for name, v in columns.items()
    }


def full_circle(columns: dict, where: str, label: Callable[[int], str], symmetry: str) -> dict:
    """The checked table (numpy columns `alpha_deg, CL, CD, CM`) on [0, 360) deg: a last row at
    360 deg, which must repeat the row at 0 deg, dropped; with symmetry "mirror" the [0, 180] deg
    rows mirrored. Raises `ValueError` naming `where`, the row (`label(i)`) and the problem."""
    check_symmetry(symmetry, where)
    top = 180.0 if symmetry == "mirror" else 360.0
    _check_rows(columns, where, label, top)
    if symmetry == "mirror":
        _check_axes(columns, where, label)
        columns = mirror(columns, np)
    else:
        columns = _closed(columns, where, label)
    n = columns["alpha_deg"].shape[0]
    if not 4 <= n <= MAX_ANGLES:
        raise ValueError(
            f"{where}: the table gives {n} angles on the circle (symmetry = {symmetry!r}); a "
            f"periodic spline needs at least 4 and at most {MAX_ANGLES} (a 0.25 deg spacing)"
        )
    return columns


def _check_rows(columns: dict, where: str, label, top: float) -> None:
    alpha = columns["alpha_deg"]
    for name, column in columns.items():
        bad = np.flatnonzero(~np.isfinite(column))
        if bad.size:
            i = bad[0]
            raise ValueError(f"{where}: {label(i)}: {name} = {column[i]:g} is not a finite number")
    outside = np.flatnonzero((alpha < 0.0) | (alpha > top))
    if outside.size:
        i = outside[0]
        symmetric = " with symmetry = 'mirror'" if top < 360.0 else ""
        raise ValueError(
            f"{where}: {label(i)}: alpha_deg = {alpha[i]:g} is outside [0, {top:g}] deg{symmetric}"
        )
    backwards = np.flatnonzero(np.diff(alpha) <= 0.0)
    if backwards.size:
        i = backwards[0] + 1
        raise ValueError(
            f"{where}: {label(i)}: alpha_deg = {alpha[i]:g} does not exceed the previous row's "
            f"{alpha[i - 1]:g} (alpha_deg must be strictly increasing)"
        )
    negative = np.flatnonzero(columns["CD"] < 0.0)
    if negative.size:
        i = negative[0]
        raise ValueError(
            f"{where}: {label(i)}: CD = {columns['CD'][i]:g} is negative (must be >= 0)"
        )


def _small(value: float, column) -> bool:
    return abs(value) <= _ZERO * max(1.0, float(np.max(np.abs(column))))


def _closed(columns: dict, where: str, label) -> dict:
    """The rows on [0, 360) deg: a row at 360 deg dropped (it must repeat the 0 deg row); refuses
    a table whose gap across 360 deg is wider than its largest spacing between rows."""
    alpha = columns["alpha_deg"]
    n = alpha.shape[0]
    if alpha[-1] == 360.0:
        same = alpha[0] == 0.0 and all(
            _small(columns[k][-1] - columns[k][0], columns[k]) for k in ("CL", "CD", "CM")
        )
        if not same:
            raise ValueError(
                f"{where}: {label(n - 1)}: a row at alpha_deg = 360 is the 0 deg row again: it "
                "needs a first row at 0 deg with the same CL, CD and CM"
            )
        columns = {name: v[:-1] for name, v in columns.items()}
        alpha = columns["alpha_deg"]
    gap = alpha[0] + 360.0 - alpha[-1]
    spacing = float(np.max(np.diff(alpha), initial=0.0))
    if gap > spacing:
        raise ValueError(
            f"{where}: alpha_deg from {alpha[-1]:g} to {alpha[0] + 360.0:g} deg is missing: "
            f"the table covers {alpha[0]:g} to {alpha[-1]:g} deg, and the gap of {gap:g} deg "
            f"across 360 deg is wider than its largest spacing between rows ({spacing:g} deg); "
            "tabulate the full circle, or give 0 to 180 deg of a body symmetric about its axis "
            "with symmetry = 'mirror'"
        )
    return columns


def _check_axes(columns: dict, where: str, label) -> None:
    """A mirrored table starts at 0 and ends at 180 deg, where C_L and C_M (odd) vanish."""
    alpha = columns["alpha_deg"]
    n = alpha.shape[0]
    if alpha[0] != 0.0 or alpha[-1] != 180.0:
        raise ValueError(
            f"{where}: with symmetry = 'mirror' the rows must run from alpha_deg = 0 to 180 deg "
            f"(the symmetry axes); they run from {alpha[0]:g} to {alpha[-1]:g} deg"
        )
    for i in (0, n - 1):
        for name in ("CL", "CM"):
            value = columns[name][i]
            if not _small(value, columns[name]):
                raise ValueError(
                    f"{where}: {label(i)}: {name} = {value:g} at alpha_deg = {alpha[i]:g}; with "
                    "symmetry = 'mirror' CL and CM are odd about 0 and 180 deg and vanish there"
                )


def check_spline_drag(knots, coeffs, where: str) -> None:
    """Raise `ValueError` naming the angle [deg] and the value where the C_D spline (column 1 of
    `coeffs` (n, 4, 3) on `knots` (n,) [rad]) is negative: its exact minimum on each interval,
    at an end or where the cubic's derivative c1 + 2 c2 u + 3 c3 u^2 vanishes."""
    h = np.diff(np.append(knots, knots[0] + TWO_PI))
    c0, c1, c2, c3 = coeffs[:, :, 1].T
    disc = c2 * c2 - 3.0 * c1 * c3
    with np.errstate(divide="ignore", invalid="ignore"):
        root = -(c2 + np.copysign(np.sqrt(np.maximum(disc, 0.0)), c2))  # no cancellation
        u = np.stack([np.zeros_like(h), root / (3.0 * c3), c1 / root])
    inside = np.isfinite(u) & (u >= 0.0) & (u <= h) & ((disc >= 0.0) | (u == 0.0))
    u = np.where(inside, u, 0.0)
    value = c0 + u * (c1 + u * (c2 + u * c3))
    k, i = np.unravel_index(np.argmin(value), value.shape)
    if value[k, i] < 0.0:
        alpha = np.rad2deg(knots[i] + u[k, i]) % 360.0
        after = np.rad2deg(knots[(i + 1) % knots.shape[0]])
        raise ValueError(
            f"{where}: the cubic spline through the table gives CD = {value[k, i]:.3g} < 0 at "
            f"alpha = {alpha:.2f} deg (between the rows at {np.rad2deg(knots[i]):g} and "
            f"{after:g} deg): add rows there or smooth the CD column"
        )
