"""Tabulated full-circle coefficients, interpolated by periodic cubic splines (C2, period 2*pi)."""

import pathlib
from typing import final

import equinox as eqx
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, ArrayLike, Float

from .._ranges import Checked, check_all
from .._validation import is_concrete
from ._abstract import AbstractAlphaAero
from ._spline import evaluate, periodic_spline
from ._table_checks import check_spline_drag, check_symmetry, full_circle, mirror
from ._table_csv import COLUMNS, read_table_csv


def _as_float(x) -> Array:
    return jnp.asarray(x, dtype=float)


@final
class TabulatedAero(AbstractAlphaAero):
    """Coefficients from a table over the full circle of alpha, each column (C_L, C_D, C_M)
    interpolated by a periodic cubic spline: C2 everywhere, period 2*pi, error O(h^4).

    Table: `alpha_deg` (strictly increasing, not necessarily uniform) and the dimensionless
    columns `CL`, `CD` (>= 0), `CM`; `CMq` <= 0 pitch damping. With `symmetry = "none"` the rows
    cover [0, 360] deg: a last row at 360 deg repeats the 0 deg row, and the gap across 360 deg
    is no wider than the largest spacing between rows. With `symmetry = "mirror"` (a body
    symmetric about its axis) they run from 0 to 180 deg and C(360 - a) = (-C_L, C_D, -C_M)(a).
    4 to 1440 angles on the circle. Concrete tables are checked (rows, coverage, and C_D >= 0 on
    the whole spline, not only at the rows: docs/model.md section 4) and their spline computed
    with numpy; traced tables are mirrored and splined with jax.numpy, unchecked.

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
        *,
        symmetry: str = "none",
    ):
        where = "body.aero (TabulatedAero)"
        check_symmetry(symmetry, where)
        values = (alpha_deg, CL, CD, CM)
        if is_concrete(values):
            xp = np
            columns = {k: np.asarray(v, dtype=float) for k, v in zip(COLUMNS, values, strict=True)}
            shapes = {k: v.shape for k, v in columns.items()}
            if any(len(s) != 1 or s != shapes["alpha_deg"] for s in shapes.values()):
                raise ValueError(
                    f"body.aero: TabulatedAero columns must be 1-D arrays of one length; "
                    f"got shapes {shapes}"
                )
            columns = full_circle(columns, where, lambda i: f"entry {i}", symmetry)
        else:
            xp = jnp
            columns = {k: jnp.asarray(v, dtype=float) for k, v in zip(COLUMNS, values, strict=True)}
            if symmetry == "mirror":
                columns = mirror(columns, jnp)
        x, coeffs = _spline(columns, xp)
        if xp is np:
            check_spline_drag(x, coeffs, where)
        self.knots = jnp.asarray(x)
        self.coeffs = jnp.asarray(coeffs)
        self.CMq = CMq

    def __check_init__(self):
        check_all(self, self.checked_fields())

    def checked_fields(self) -> tuple[Checked, ...]:
        return (Checked("body.aero.CMq", "CMq"), Checked("body.aero.table", "coeffs"))

    @classmethod
    def from_csv(
        cls, path: str | pathlib.Path, CMq: ArrayLike = 0.0, *, symmetry: str = "none"
    ) -> "TabulatedAero":
        """Read a CSV table: a header row naming (in any order, extra columns ignored) the columns
        `alpha_deg, CL, CD, CM`, then one row per angle; blank lines and lines starting with '#'
        are skipped. `symmetry` as in the constructor. Raises `ValueError` naming the file, the
        row and the problem (never quoting the file's text)."""
        columns, label = read_table_csv(path)
        full = full_circle(columns, str(path), label, symmetry)
        check_spline_drag(*_spline(full, np), str(path))
        return cls(**full, CMq=CMq)

    def coefficients(
        self, alpha: ArrayLike
    ) -> tuple[Float[Array, "..."], Float[Array, "..."], Float[Array, "..."]]:
        """`(C_L, C_D, C_M)` at angle of attack `alpha` [rad], reduced mod 2*pi; any shape."""
        y = evaluate(self.knots, self.coeffs, jnp.asarray(alpha, dtype=float), jnp)
        return y[..., 0], y[..., 1], y[..., 2]


def _spline(columns: dict, xp):
    """Knots [rad] and periodic-spline coefficients (n, 4, 3) of the columns (C_L, C_D, C_M)."""
    x = xp.deg2rad(columns["alpha_deg"])
    y = xp.stack([columns["CL"], columns["CD"], columns["CM"]], axis=1)
    return x, periodic_spline(x, y, xp)
