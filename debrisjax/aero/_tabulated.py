"""Tabulated full-circle coefficients, interpolated by periodic cubic splines (C2, period 2*pi)."""

import csv
import math
import pathlib
from collections.abc import Callable
from typing import final

import equinox as eqx
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, ArrayLike, Float

from .._validation import check_range, is_concrete
from ._abstract import AbstractAero

_COLUMNS = ("alpha_deg", "CL", "CD", "CM")
_TWO_PI = 2.0 * math.pi


def _as_float(x) -> Array:
    return jnp.asarray(x, dtype=float)


def _periodic_spline(x, y, xp):
    """Per-interval coefficients (n, 4, m) of the periodic cubic spline through (x_i, y_i).

    `x` (n,) strictly increasing knots [rad] within one period 2*pi, `y` (n, m) values. On
    [x_i, x_{i+1}] (x_n = x_0 + 2 pi), y = c0 + c1 u + c2 u^2 + c3 u^3 with u = x - x_i. The second
    derivatives M_i solve the cyclic tridiagonal system (indices mod n, d_i = (y_{i+1} - y_i) / h_i)
        h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i - d_{i-1}),
    diagonally dominant, solved densely (n is small). `xp` is numpy or jax.numpy.
    """
    n = x.shape[0]
    h = xp.diff(xp.concatenate([x, x[:1] + _TWO_PI]))
    h_prev = xp.roll(h, 1)
    d = (xp.roll(y, -1, axis=0) - y) / h[:, None]
    shift = xp.roll(xp.eye(n), 1, axis=1)  # shift[i, (i + 1) % n] = 1
    matrix = xp.diag(2.0 * (h_prev + h)) + h[:, None] * shift + h_prev[:, None] * shift.T
    M = xp.linalg.solve(matrix, 6.0 * (d - xp.roll(d, 1, axis=0)))
    M_next = xp.roll(M, -1, axis=0)
    c1 = d - h[:, None] * (2.0 * M + M_next) / 6.0
    c3 = (M_next - M) / (6.0 * h[:, None])
    return xp.stack([y, c1, 0.5 * M, c3], axis=1)


def _check_table(columns: dict, where: str, label: Callable[[int], str]) -> None:
    """Raise `ValueError` (naming `where`, the row and the column) unless the table is valid."""
    alpha = columns["alpha_deg"]
    n = alpha.shape[0]
    if n < 4:
        raise ValueError(f"{where}: the table has {n} rows; a periodic spline needs at least 4")
    for name, column in columns.items():
        bad = np.flatnonzero(~np.isfinite(column))
        if bad.size:
            i = bad[0]
            raise ValueError(f"{where}: {label(i)}: {name} = {column[i]:g} is not a finite number")
    outside = np.flatnonzero((alpha < 0.0) | (alpha >= 360.0))
    if outside.size:
        i = outside[0]
        raise ValueError(f"{where}: {label(i)}: alpha_deg = {alpha[i]:g} is outside [0, 360) deg")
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


@final
class TabulatedAero(AbstractAero):
    """Coefficients from a table over alpha in [0, 360) deg, each column (C_L, C_D, C_M)
    interpolated by a periodic cubic spline: C2 everywhere, period 2*pi, error O(h^4).

    Table: `alpha_deg` (n >= 4, strictly increasing, in [0, 360), not necessarily uniform) and the
    dimensionless columns `CL`, `CD` (>= 0 at the knots), `CM`; `CMq` <= 0 pitch damping. The
    spline coefficients are computed once, at construction (numpy for concrete tables, jax.numpy
    for traced ones). Between knots the spline may overshoot the tabulated values slightly.

    Fields: `knots` (n,) [rad]; `coeffs` (n, 4, 3): on [x_i, x_{i+1}], column j equals
    sum_k coeffs[i, k, j] (alpha - x_i)^k, columns ordered (C_L, C_D, C_M); `CMq`.
    """

    knots: Array  # (n,) [rad]
    coeffs: Array  # (n, 4, 3)
    CMq: Array = eqx.field(converter=_as_float)

    def __init__(
        self,
        alpha_deg: ArrayLike,
        CL: ArrayLike,
        CD: ArrayLike,
        CM: ArrayLike,
        CMq: ArrayLike = 0.0,
    ):
        values = (alpha_deg, CL, CD, CM)
        if is_concrete(values):
            xp = np
            columns = {k: np.asarray(v, dtype=float) for k, v in zip(_COLUMNS, values, strict=True)}
            shapes = {k: v.shape for k, v in columns.items()}
            if any(len(s) != 1 or s != shapes["alpha_deg"] for s in shapes.values()):
                raise ValueError(
                    f"body.aero: TabulatedAero columns must be 1-D arrays of one length; "
                    f"got shapes {shapes}"
                )
            _check_table(columns, "body.aero (TabulatedAero)", lambda i: f"entry {i}")
        else:
            xp = jnp
            columns = {
                k: jnp.asarray(v, dtype=float) for k, v in zip(_COLUMNS, values, strict=True)
            }
        x = xp.deg2rad(columns["alpha_deg"])
        y = xp.stack([columns["CL"], columns["CD"], columns["CM"]], axis=1)
        self.knots = jnp.asarray(x)
        self.coeffs = jnp.asarray(_periodic_spline(x, y, xp))
        self.CMq = CMq

    def __check_init__(self):
        check_range("body.aero.CMq", self.CMq, high=0.0)

    @classmethod
    def from_csv(cls, path: str | pathlib.Path, CMq: ArrayLike = 0.0) -> "TabulatedAero":
        """Read a CSV table: a header row naming (in any order, extra columns ignored) the columns
        `alpha_deg, CL, CD, CM`, then one row per angle; blank lines and lines starting with '#'
        are skipped. Raises `ValueError` naming the file, the row and the problem."""
        path = pathlib.Path(path)
        lines = [
            (number, line)
            for number, line in enumerate(path.read_text().splitlines(), start=1)
            if line.strip() and not line.lstrip().startswith("#")
        ]
        if not lines:
            raise ValueError(f"{path}: no header row (expected columns {', '.join(_COLUMNS)})")
        rows = list(csv.reader(line for _, line in lines))
        header = [name.strip() for name in rows[0]]
        missing = [name for name in _COLUMNS if header.count(name) != 1]
        if missing:
            raise ValueError(
                f"{path}: column(s) {', '.join(missing)} missing or repeated in the header row "
                f"(line {lines[0][0]}: {header}); expected {', '.join(_COLUMNS)}"
            )
        where = {name: header.index(name) for name in _COLUMNS}
        data = {name: [] for name in _COLUMNS}
        numbers = [number for number, _ in lines[1:]]
        for r, (number, row) in enumerate(zip(numbers, rows[1:], strict=True), start=1):
            if len(row) != len(header):
                raise ValueError(
                    f"{path}: row {r} (line {number}) has {len(row)} fields; header has "
                    f"{len(header)}"
                )
            for name, j in where.items():
                try:
                    data[name].append(float(row[j]))
                except ValueError:
                    raise ValueError(
                        f"{path}: row {r} (line {number}): {name} = {row[j].strip()!r} is not a "
                        "number"
                    ) from None
        columns = {name: np.asarray(v, dtype=float) for name, v in data.items()}
        _check_table(columns, str(path), lambda i: f"row {i + 1} (line {numbers[i]})")
        return cls(**columns, CMq=CMq)

    def coefficients(
        self, alpha: ArrayLike
    ) -> tuple[Float[Array, "..."], Float[Array, "..."], Float[Array, "..."]]:
        """`(C_L, C_D, C_M)` at angle of attack `alpha` [rad], reduced mod 2*pi; any shape."""
        alpha = jnp.asarray(alpha, dtype=float)
        offsets = self.knots - self.knots[0]
        t = jnp.mod(alpha - self.knots[0], _TWO_PI)
        i = jnp.clip(jnp.searchsorted(offsets, t, side="right") - 1, 0, offsets.shape[0] - 1)
        u = (t - offsets[i])[..., None]
        c = self.coeffs[i]
        y = c[..., 0, :] + u * (c[..., 1, :] + u * (c[..., 2, :] + u * c[..., 3, :]))
        return y[..., 0], y[..., 1], y[..., 2]
