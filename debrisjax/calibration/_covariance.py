"""The Gauss-Newton covariance of a fit and its identifiability diagnostics
(docs/calibration.md, "Covariance" and "Identifiability")."""

from collections.abc import Sequence

import numpy as np

CONDITION_WARNING = 1e6
"""A fit warns when the condition number of its column-scaled J^T J exceeds this."""
CORRELATION_WARNING = 0.99
"""A fit warns about each pair of keys whose |correlation| exceeds this."""


def covariance(jacobian: np.ndarray):
    """(covariance (k, k), std (k,), correlation (k, k), condition number) from the
    Jacobian (m, k) of the normalised residuals with respect to the keys in SI.

    covariance = (J^T J)^-1, computed as D (S^T S)^-1 D with the column scaling
    D = diag(1 / |J_j|) and S = J D, whose condition number is reported; a singular S^T S
    gives a pseudo-inverse (infinite condition number)."""
    norms = np.linalg.norm(jacobian, axis=0)
    scale = np.where(norms > 0.0, 1.0 / np.where(norms > 0.0, norms, 1.0), 0.0)
    normal = (jacobian * scale).T @ (jacobian * scale)
    singular = np.linalg.svd(normal, compute_uv=False)
    condition = singular[0] / singular[-1] if singular[-1] > 0.0 else np.inf
    inverse = np.linalg.pinv(normal) if not np.isfinite(condition) else np.linalg.inv(normal)
    cov = scale[:, None] * inverse * scale[None, :]
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(std, std)
    return cov, std, np.nan_to_num(corr), float(condition)


def identifiability_warnings(
    keys: Sequence[str], correlation: np.ndarray, condition: float
) -> list[str]:
    """A warning for a condition number above `CONDITION_WARNING` and one for each pair of
    keys whose |correlation| exceeds `CORRELATION_WARNING`."""
    out = []
    if not condition <= CONDITION_WARNING:
        out.append(
            f"the fit is ill-conditioned (condition number {condition:.3g} of the "
            f"column-scaled J^T J > {CONDITION_WARNING:g}): some combination of "
            f"{', '.join(keys)} is not determined by this track"
        )
    for i in range(len(keys)):
        for j in range(i + 1, len(keys)):
            rho = float(correlation[i, j])
            if abs(rho) > CORRELATION_WARNING:
                out.append(
                    f"{keys[i]} and {keys[j]} are not separable from this track "
                    f"(correlation {rho:.3f})"
                )
    return out
