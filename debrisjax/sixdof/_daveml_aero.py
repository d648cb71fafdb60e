"""Body-axis aerodynamics from a DAVE-ML function (`DaveMLFunction`): the AIAA standard
inputs in, the total coefficients out, loads as in `ConstantAero`."""

import functools

import jax.numpy as jnp

from .._ranges import Checked
from ._aero import AbstractBodyAero, _ratio, safe_norm, wind_axis_force
from ._daveml import DaveMLFunction, evaluate_daveml

_FORCE_NAMES = tuple(f"aeroBodyForceCoefficient_{axis}" for axis in "XYZ")
_MOMENT_NAMES = tuple(f"aeroBodyMomentCoefficient_{axis}" for axis in ("Roll", "Pitch", "Yaw"))


def standard_inputs(v_air, rates, speed_of_sound):
    """{AIAA name: SI value} of the inputs a DAVE-ML aero model may read: trueAirspeed
    [m/s], bodyAngularRate_Roll/Pitch/Yaw [rad/s], angleOfAttack atan2(w, u) and
    angleOfSideslip asin(v / V) [rad], mach. At V = 0 the airspeed is replaced by 1 m/s
    (the loads are multiplied by qbar = 0 there) and both angles are 0."""
    u, v, w = v_air
    speed = safe_norm(v_air)
    plane = safe_norm(jnp.stack([u, w]))
    return {
        "trueAirspeed": jnp.where(speed > 0, speed, 1.0),
        "bodyAngularRate_Roll": rates[0],
        "bodyAngularRate_Pitch": rates[1],
        "bodyAngularRate_Yaw": rates[2],
        "angleOfAttack": jnp.arctan2(_ratio(w, plane, 0.0), _ratio(u, plane, 1.0)),
        "angleOfSideslip": jnp.arcsin(jnp.clip(_ratio(v, speed, 0.0), -1.0, 1.0)),
        "mach": speed / speed_of_sound,
    }


class DaveMLAero(AbstractBodyAero):
    """Aerodynamics from a DAVE-ML function. Its inputs (those of `standard_inputs` that it
    declares) are converted from SI to the file's units; its outputs, by AIAA name:
    totalCoefficientOfDrag CD along -v_air and totalCoefficientOfLift CL along the wind
    axes' -z (as `ConstantAero`), aeroBodyForceCoefficient_X/Y/Z along the body axes,
    aeroBodyMomentCoefficient_Roll/Pitch/Yaw (C_l, C_m, C_n); an output the file does not
    define is 0. Force = qbar S C_F, moment = qbar S (b C_l, c C_m, b C_n), with the
    function's referenceWingArea, referenceWingSpan and referenceWingChord (in SI) where it
    defines them, else the body's. The loads vanish at V = 0."""

    function: DaveMLFunction

    def checked_fields(self) -> tuple[Checked, ...]:
        return ()

    def loads(self, v_air, rates, density, speed_of_sound, body):
        function = self.function
        supplied = standard_inputs(v_air, rates, speed_of_sound)
        values = evaluate_daveml(
            function,
            {
                name: supplied[name] / function.to_si[var_id]
                for name, var_id in function.inputs.items()
                if name in supplied
            },
        )
        coefficient = functools.partial(function.output, values, default=0.0)
        area = function.output(values, "referenceWingArea", body.reference_area)
        span = function.output(values, "referenceWingSpan", body.span)
        chord = function.output(values, "referenceWingChord", body.chord)
        speed = safe_norm(v_air)
        half_rho_s_v = 0.5 * density * area * speed
        wind = wind_axis_force(
            v_air, coefficient("totalCoefficientOfDrag"), 0.0, coefficient("totalCoefficientOfLift")
        )
        body_axes = jnp.stack([coefficient(name) * speed for name in _FORCE_NAMES])
        c_l, c_m, c_n = (coefficient(name) for name in _MOMENT_NAMES)
        moment = half_rho_s_v * speed * jnp.stack([span * c_l, chord * c_m, span * c_n])
        return half_rho_s_v * (wind + body_axes), moment
