"""Normalised sensitivities (elasticities) and the ranked table of `debrisjax sensitivity`."""

import numpy as np

from ._jacobian import Sensitivity
from ._smoothness import SmoothnessCheck, flag_label


def elasticities(sensitivity: Sensitivity) -> np.ndarray:
    """E_ij = (p_j / m_i) d m_i / d p_j (*k, m, n), dimensionless: the relative change of
    metric i per relative change of parameter j (% per %). NaN where m_i = 0; 0 where p_j = 0
    (a relative change of a zero parameter is no change)."""
    s = sensitivity
    value = np.asarray(s.value, float)[..., :, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(value != 0, s.point[..., None, :] / value, np.nan)
    return np.where(s.point[..., None, :] == 0, 0.0, ratio * s.jacobian)


def ranked_table(sensitivity: Sensitivity, check: SmoothnessCheck | None = None) -> list[dict]:
    """One row per (metric, parameter) of one fragment: metric, parameter (config key path),
    value (the parameter's value [SI]), derivative [SI per SI], elasticity, flag ('' when
    unchecked or trustworthy, else the names of `SmoothnessCheck` flags). Rows are grouped by
    metric in `sensitivity.metrics` order and ranked by |elasticity|, largest first (NaN last)."""
    s = sensitivity
    if np.ndim(s.value) != 1:
        raise ValueError(
            f"ranked_table: expected one fragment, got a batch of shape {np.shape(s.status)}; "
            "index the Sensitivity first (jax.tree_util.tree_map(lambda x: x[i], sensitivity))"
        )
    if check is not None and (check.metrics, check.parameters) != (s.metrics, s.parameters):
        raise ValueError("ranked_table: the check belongs to other metrics or parameters")
    elasticity = elasticities(s)
    rows = []
    for i, metric in enumerate(s.metrics):
        e = elasticity[i]
        for j in sorted(range(len(s.parameters)), key=lambda j, e=e: (np.isnan(e[j]), -abs(e[j]))):
            rows.append(
                {
                    "metric": metric,
                    "parameter": s.parameters[j],
                    "value": float(s.point[j]),
                    "derivative": float(s.jacobian[i, j]),
                    "elasticity": float(elasticity[i, j]),
                    "flag": "" if check is None else flag_label(check.flags[i, j]),
                }
            )
    return rows
