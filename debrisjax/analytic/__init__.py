"""Small-angle closed forms of the free-fall-coordinate model (docs/model.md section 3c): the test
oracle of the freefall dynamics and a quick regime estimate.

Constant density, C_L = CL_alpha alpha, C_D = CD0, C_M = CM_alpha alpha, C_Mq = 0:
V = V0/(1 + t/T) and alpha obeys an Euler-Cauchy equation in tau = 1 + t/T. Every function is
pure JAX (float64; jit, vmap and grad pass through; the real, complex and double-root cases are
selected with `jnp.where` and branch-safe formulas, so no NaN values or gradients).

    params = SmallAngleParameters.from_body(body, initial, rho)
    sol = small_angle_solution(params, t)        # alpha, alpha_dot, V, gamma
    regime_label(classify(params))               # 'oscillation', ...
"""

from ._limits import SmallAngleLimits as SmallAngleLimits
from ._limits import limits as limits
from ._parameters import SmallAngleParameters as SmallAngleParameters
from ._regime import DIVERGENCE as DIVERGENCE
from ._regime import LABELS as LABELS
from ._regime import MONOTONIC_DECAY as MONOTONIC_DECAY
from ._regime import OSCILLATION as OSCILLATION
from ._regime import Roots as Roots
from ._regime import classify as classify
from ._regime import local_period as local_period
from ._regime import max_real_root as max_real_root
from ._regime import oscillation_frequency as oscillation_frequency
from ._regime import regime_label as regime_label
from ._regime import roots as roots
from ._solution import SmallAngleSolution as SmallAngleSolution
from ._solution import small_angle_solution as small_angle_solution

__all__ = [
    "DIVERGENCE",
    "LABELS",
    "MONOTONIC_DECAY",
    "OSCILLATION",
    "Roots",
    "SmallAngleLimits",
    "SmallAngleParameters",
    "SmallAngleSolution",
    "classify",
    "limits",
    "local_period",
    "max_real_root",
    "oscillation_frequency",
    "regime_label",
    "roots",
    "small_angle_solution",
]
