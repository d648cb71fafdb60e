"""The benchmark case in plain NumPy for scipy's solve_ivp: the planar model of docs/model.md
section 2 (no wind, constant gravity), full-circle aerodynamics and USSA76 density below 86 km.

This is what a user without debrisjax would write; it is also an independent implementation
against which debrisjax's impact points are compared.
"""

import math

import numpy as np
from scipy.integrate import solve_ivp

G0 = 9.80665
R0 = 6356766.0
RSTAR = 8.31432
M0 = 0.0289644
_BASES = [0.0, 11e3, 20e3, 32e3, 47e3, 51e3, 71e3]
_LAPSE = [-6.5e-3, 0.0, 1e-3, 2.8e-3, 0.0, -2.8e-3, -2e-3]


def _base_states():
    temperatures, pressures = [288.15], [101325.0]
    for i in range(len(_BASES) - 1):
        t_b, p_b, lapse, dh = temperatures[-1], pressures[-1], _LAPSE[i], _BASES[i + 1] - _BASES[i]
        t_next = t_b + lapse * dh
        if lapse == 0.0:
            p_next = p_b * math.exp(-G0 * M0 * dh / (RSTAR * t_b))
        else:
            p_next = p_b * (t_b / t_next) ** (G0 * M0 / (RSTAR * lapse))
        temperatures.append(t_next)
        pressures.append(p_next)
    return temperatures, pressures


_T_BASE, _P_BASE = _base_states()


def density(z: float) -> float:
    """USSA76 density [kg/m^3] at geometric altitude z [m], 0 <= z <= 86 km."""
    h = R0 * z / (R0 + z)
    i = max(0, min(len(_BASES) - 1, int(np.searchsorted(_BASES, h, side="right")) - 1))
    t_b, p_b, lapse = _T_BASE[i], _P_BASE[i], _LAPSE[i]
    t = t_b + lapse * (h - _BASES[i])
    if lapse == 0.0:
        p = p_b * math.exp(-G0 * M0 * (h - _BASES[i]) / (RSTAR * t_b))
    else:
        p = p_b * (t_b / t) ** (G0 * M0 / (RSTAR * lapse))
    return p * M0 / (RSTAR * t)


def vector_field(t, y, body):
    x, z, u, w, theta, q = y
    mass, length, area, inertia, cd0, cl_alpha, cw, cm_alpha, cmq = body
    v = math.hypot(u, w)
    alpha = math.atan2(
        u * math.sin(theta) - w * math.cos(theta), u * math.cos(theta) + w * math.sin(theta)
    )
    s, c = math.sin(alpha), math.cos(alpha)
    c_l = cl_alpha * s * c
    c_d = cd0 + cl_alpha * s * s + cw * s * s * abs(s)
    c_m = cm_alpha * s
    half = 0.5 * density(max(z, 0.0)) * area * v
    return [
        u,
        w,
        half * (-c_d * u - c_l * w) / mass,
        half * (-c_d * w + c_l * u) / mass - G0,
        q,
        half * length * (v * c_m + cmq * q * length / 2.0) / inertia,
    ]


def _ground(t, y, body):
    return y[1]


_ground.terminal = True
_ground.direction = -1


def impact(y0, body, method, rtol, atol, max_time=3600.0):
    """Impact time [s], range [m] and number of steps of one scipy solve."""
    solution = solve_ivp(
        vector_field,
        (0.0, max_time),
        y0,
        method=method,
        rtol=rtol,
        atol=atol,
        events=_ground,
        args=(body,),
    )
    t_event = solution.t_events[0]
    if len(t_event) == 0:
        return math.nan, math.nan, len(solution.t) - 1
    return float(t_event[0]), float(solution.y_events[0][0][0]), len(solution.t) - 1
