"""A tracked trajectory: the observed positions and attitudes of a falling body over time."""

import equinox as eqx
import numpy as np

TRACK_COLUMNS = {"x": "m", "z": "m", "theta": "rad"}
"""The observable columns of a track and their SI units: downrange position x, altitude z and
body pitch theta above the horizontal (theta = gamma + alpha, unwrapped over full turns)."""


class Track(eqx.Module):
    """Observations of one fall at `t` (n,) [s], strictly increasing, in the track's own clock
    (the release is at `t = track.t0`, fitted or 0).

    `values[name]` (n,) [SI, `TRACK_COLUMNS`] for each observed column; `sigma[name]` (n,)
    its per-point standard deviation [SI], or `None` when not given (a common sigma is then
    given by the caller or estimated from the fit's residuals). `theta` is unwrapped (no jump
    of more than half a turn between consecutive points)."""

    t: np.ndarray
    values: dict[str, np.ndarray]
    sigma: dict[str, np.ndarray | None]

    def __init__(self, t, values, sigma=None):
        self.t = np.asarray(t, dtype=float)
        self.values = {name: np.asarray(v, dtype=float) for name, v in values.items()}
        sigma = sigma or {}
        self.sigma = {
            name: None if sigma.get(name) is None else np.asarray(sigma[name], dtype=float)
            for name in self.values
        }

    def __check_init__(self):
        if self.t.ndim != 1 or self.t.size < 1:
            raise ValueError(f"track: t must be a 1-D array of times, got shape {self.t.shape}")
        if not np.all(np.isfinite(self.t)) or np.any(np.diff(self.t) <= 0):
            raise ValueError("track: t must be finite and strictly increasing")
        if not self.values:
            raise ValueError(f"track: no observed column; give any of {', '.join(TRACK_COLUMNS)}")
        for name, values in self.values.items():
            if name not in TRACK_COLUMNS:
                raise ValueError(
                    f"track: unknown column {name!r}; known: {', '.join(TRACK_COLUMNS)}"
                )
            if values.shape != self.t.shape or not np.all(np.isfinite(values)):
                raise ValueError(f"track: {name} must hold {self.t.size} finite values")
            sigma = self.sigma.get(name)
            if sigma is not None and (
                sigma.shape != self.t.shape or not np.all(np.isfinite(sigma) & (sigma > 0))
            ):
                raise ValueError(f"track: sigma_{name} must hold {self.t.size} positive values")

    @property
    def columns(self) -> tuple[str, ...]:
        """The observed columns, in `TRACK_COLUMNS` order."""
        return tuple(name for name in TRACK_COLUMNS if name in self.values)

    @property
    def size(self) -> int:
        """The number of observations: points times observed columns."""
        return self.t.size * len(self.values)
