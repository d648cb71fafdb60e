"""The config keys that are continuous parameters, by section and model, and the core classes
they build (docs/model.md sections 4, 5 and 9): the schema shared by the config reader
(`debrisjax.io`) and `build_case`."""

from .. import (
    USSA76,
    ConstantDensity,
    ConstantDragAero,
    ConstantGravity,
    Exponential,
    FullCircleAero,
    InverseSquareGravity,
    LinearAero,
    ScaledAtmosphere,
)

AERO_KEYS = {
    "full_circle": ("CD0", "CL_alpha", "CW", "CM_alpha", "CMq"),
    "linear": ("CD0", "CL_alpha", "CM_alpha", "CMq"),
    "table": ("table", "CMq"),
    "constant": ("CD",),
}
"""[body.aero] keys by model (CL_alpha, CM_alpha per radian; \"table\" is a CSV path)."""
INITIAL_KEYS = {
    "x": "length",
    "altitude": "length",
    "speed": "speed",
    "flight_path_angle": "angle",
    "angle_of_attack": "angle",
    "pitch_rate": "angular_rate",
}
"""[initial] keys -> their dimension (a name of `debrisjax.io` units)."""
ATMOSPHERE_KEYS = {
    "ussa76": ("density_scale",),
    "constant": ("density", "density_scale"),
    "exponential": ("density", "scale_height", "density_scale"),
}
"""[atmosphere] keys by model; density_scale (default 1) multiplies the model's density."""
AERO_CLASSES = {"full_circle": FullCircleAero, "linear": LinearAero, "constant": ConstantDragAero}
"""[body.aero] model -> its class, for the models built from their keys alone."""
GRAVITY_MODELS = {"constant": ConstantGravity, "inverse_square": InverseSquareGravity}
"""[simulation] gravity -> its class."""


def build_atmosphere(model: str, values: dict):
    """The atmosphere of [atmosphere] `model` from its resolved SI `values` (traceable). The
    density scale is folded into the density of the constant and exponential models, so that
    their types (which the third-order model checks) do not change."""
    scale = values["density_scale"]
    if model == "constant":
        return ConstantDensity(values["density"] * scale)
    if model == "exponential":
        return Exponential(values["density"] * scale, values["scale_height"])
    if isinstance(scale, float) and scale == 1.0:
        return USSA76()
    return ScaledAtmosphere(USSA76(), scale)
