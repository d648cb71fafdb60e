"""Builders of the config sections: each returns the core object and its resolved table (SI)."""

import pathlib

import jax.numpy as jnp
import numpy as np

from .. import (
    Body,
    ConstantDragAero,
    ConstantWind,
    Environment,
    FullCircleAero,
    InitialConditions,
    LinearAero,
    ProfileWind,
    TabulatedAero,
)
from .._config_error import ConfigError, core_errors
from .._ranges import check
from ..aero import SYMMETRIES
from ..presets import preset_body
from ..scenario import AERO_CLASSES, AERO_KEYS, ATMOSPHERE_KEYS, INITIAL_KEYS, build_atmosphere
from ._files import csv_rows, number_at, read_text
from ._schema import REQUIRED, Reader

BODY_KEYS = (
    "preset",
    "name",
    "mass",
    "length",
    "radius",
    "reference_area",
    "inertia",
    "cp_cm_distance",
    "aero",
)
AERO_OPTIONS = {"table": ("symmetry",)}
"""[body.aero] keys by model that choose a variant (strings, not parameters)."""
_AERO_DIMENSIONS = {"CL_alpha": "per_angle", "CM_alpha": "per_angle"}


def read_body(reader: Reader, data) -> tuple[Body, dict]:
    """[body] and [body.aero] -> (`Body`, resolved table). With `preset = "NAME"` the preset's
    table is the base and the other keys override it ([body.aero] key by key, or as a whole when
    it names another aero model)."""
    preset = data.get("preset") if isinstance(data, dict) else None
    if preset is not None:
        data = with_preset(data)
    t = reader.table(data, "body", BODY_KEYS, required=("aero",))
    q = lambda key, dim, default=REQUIRED: reader.quantity(t, "body", key, dim, default)  # noqa: E731
    mass, length, radius = q("mass", "mass"), q("length", "length"), q("radius", "length")
    area, inertia = q("reference_area", "area", None), q("inertia", "inertia", None)
    d = q("cp_cm_distance", "length", None)
    reader.derived.update(
        f"body.{key}"
        for key, value in [("reference_area", area), ("inertia", inertia)]
        if value is None
    )
    _check_body(mass, length, radius, area, inertia, d)
    aero, aero_resolved = read_aero(reader, t["aero"], d, length)
    with core_errors("body"):
        body = Body(
            mass,
            length,
            radius,
            aero,
            reference_area=area,
            inertia=inertia,
            cp_cm_distance=0.0 if d is None else d,
        )
    resolved = {
        **({} if preset is None else {"preset": preset}),
        "name": reader.string(t, "body", "name", "body"),
        "mass": mass,
        "length": length,
        "radius": radius,
        "reference_area": float(body.reference_area),
        "inertia": float(body.inertia),
        "cp_cm_distance": float(body.cp_cm_distance),
        "aero": aero_resolved,
    }
    return body, resolved


_DEFAULTS = {
    "body.reference_area": ("body.radius", "pi r^2 from body.radius"),
    "body.inertia": ("body.mass", "m (3 r^2 + l^2) / 12 from body.mass, length and radius"),
}
"""Key of a default body value -> (the key it is blamed on, how it is derived)."""


def _check_body(mass, length, radius, area, inertia, d) -> None:
    """The checks of `Body` on its own values, before [body.aero] is read (CM_alpha may be
    derived from body.length); a default reference area or inertia out of its range is
    reported on the value it came from."""
    given = {"body.reference_area": area, "body.inertia": inertia}
    try:
        with core_errors("body"):
            Body(
                *(mass, length, radius, ConstantDragAero(1.0)),
                reference_area=area,
                inertia=inertia,
                cp_cm_distance=0.0 if d is None else d,
            )
    except ConfigError as exc:
        if exc.key not in _DEFAULTS or given[exc.key] is not None:
            raise
        source, how = _DEFAULTS[exc.key]
        value = {"body.radius": radius, "body.mass": mass}[source]
        raise ConfigError(
            f"{source} = {value!r} gives a default {exc.key} ({how}) out of its range: {exc}; "
            f"give {exc.key} explicitly",
            key=source,
        ) from exc


def with_preset(data: dict) -> dict:
    """[body] with its preset's keys filled in (the given keys win)."""
    base = preset_body(data["preset"])
    aero = data.get("aero", {})
    if isinstance(aero, dict):
        same_model = aero.get("model", base["aero"]["model"]) == base["aero"]["model"]
        aero = {**base["aero"], **aero} if same_model else aero
    given = {key: value for key, value in data.items() if key not in ("preset", "aero")}
    return {**base, **given, "aero": aero}


def read_aero(reader: Reader, data, cp_cm_distance, length):
    """[body.aero] -> (aero model, resolved table). CM_alpha may come from body.cp_cm_distance
    d: CM_alpha = -CL_alpha d / l."""
    path = "body.aero"
    if not isinstance(data, dict):
        reader.table(data, path, ())  # raises: not a table
    model = reader.choice(data, path, "model", tuple(AERO_KEYS))
    keys = AERO_KEYS[model]
    allowed = ("model", *keys, *AERO_OPTIONS.get(model, ()))
    t = reader.table(data, path, allowed, context=f" for model '{model}'")
    if model == "table":
        return _read_table(reader, t, path)
    optional = {"CMq": 0.0, "CM_alpha": None}
    values = {
        key: reader.quantity(
            t, path, key, _AERO_DIMENSIONS.get(key, "dimensionless"), optional.get(key, REQUIRED)
        )
        for key in keys
    }
    if "CM_alpha" in values and values["CM_alpha"] is None:
        reader.derived.add(f"{path}.CM_alpha")
        if cp_cm_distance is None:
            raise ConfigError(
                f"{path}.CM_alpha is missing: expected a slope per angle (e.g. -0.1 per rad), "
                "or give body.cp_cm_distance (then CM_alpha = -CL_alpha d / l)",
                key=f"{path}.CM_alpha",
            )
    with core_errors(path):
        if model == "full_circle" and values["CM_alpha"] is None:
            del values["CM_alpha"]
            aero = FullCircleAero.from_cp_cm_distance(
                **values, cp_cm_distance=cp_cm_distance, length=length
            )
            values["CM_alpha"] = aero.CM_alpha
        elif model == "linear" and values["CM_alpha"] is None:
            values["CM_alpha"] = -values["CL_alpha"] * cp_cm_distance / length
            aero = LinearAero(**values)
        else:
            aero = AERO_CLASSES[model](**values)
    return aero, {"model": model, **{key: float(value) for key, value in values.items()}}


def _read_table(reader: Reader, t: dict, path: str):
    """[body.aero] of model "table" -> (`TabulatedAero`, resolved table)."""
    csv_path = reader.file(t, path, "table")
    symmetry = reader.choice(t, path, "symmetry", SYMMETRIES, "none")
    CMq = reader.quantity(t, path, "CMq", "dimensionless", 0.0)
    try:
        aero = TabulatedAero.from_csv(csv_path, CMq=CMq, symmetry=symmetry)
    except ValueError as exc:
        if str(exc).startswith(f"{path}.CMq"):
            raise ConfigError(str(exc), key=f"{path}.CMq") from exc
        given = f" (symmetry = {symmetry!r})" if symmetry != "none" else ""
        key = f"{path}.table"
        raise ConfigError(f"{key} = {t['table']!r}{given}: {exc}", key=key) from exc
    resolved = {"model": "table", "table": str(csv_path), "symmetry": symmetry, "CMq": CMq}
    return aero, resolved


def read_initial(reader: Reader, data) -> tuple[InitialConditions, dict]:
    """[initial] -> (`InitialConditions`, resolved table)."""
    required = ("altitude", "speed", "flight_path_angle", "angle_of_attack")
    t = reader.table(data, "initial", tuple(INITIAL_KEYS))
    values = {
        key: reader.quantity(t, "initial", key, dim, REQUIRED if key in required else 0.0)
        for key, dim in INITIAL_KEYS.items()
    }
    with core_errors("initial"):
        return InitialConditions(**values), values


def read_atmosphere(reader: Reader, data):
    """[atmosphere] (default: USSA76) -> (atmosphere model, resolved table)."""
    if not isinstance(data, dict):
        reader.table(data, "atmosphere", ())  # raises: not a table
    model = reader.choice(data, "atmosphere", "model", tuple(ATMOSPHERE_KEYS), "ussa76")
    keys = ATMOSPHERE_KEYS[model]
    t = reader.table(data, "atmosphere", ("model", *keys), context=f" for model '{model}'")
    dims = {"density": "density", "scale_height": "length", "density_scale": "dimensionless"}
    defaults = {"density_scale": 1.0}
    values = {
        key: reader.quantity(t, "atmosphere", key, dims[key], defaults.get(key, REQUIRED))
        for key in keys
    }
    with core_errors("atmosphere"):
        check("atmosphere.density_scale", values["density_scale"])
        atmosphere = build_atmosphere(model, values)
    return atmosphere, {"model": model, **values}


def read_wind(reader: Reader, data):
    """[wind] (default: still air) -> (wind model, resolved table)."""
    t = reader.table(data, "wind", ("speed", "profile"))
    if "speed" in t and "profile" in t:
        raise ConfigError("wind: give either wind.speed or wind.profile, not both", key="wind")
    if "profile" in t:
        path = reader.file(t, "wind", "profile")
        altitudes, speeds = read_profile_csv(path, t["profile"])
        with core_errors("wind.profile"):
            wind = ProfileWind(jnp.asarray(altitudes), jnp.asarray(speeds))
        return wind, {"profile": str(path)}
    speed = reader.quantity(t, "wind", "speed", "speed", 0.0)
    with core_errors("wind"):
        return ConstantWind(speed), {"speed": speed}


def read_profile_csv(path: pathlib.Path, raw: str) -> tuple[np.ndarray, np.ndarray]:
    """Columns `altitude` [m] and `speed` [m/s] of a wind-profile CSV ('#' lines skipped)."""
    where, key = f"wind.profile = {raw!r}: {path}", "wind.profile"
    rows = csv_rows(read_text(path, where, key), where, key)
    header = [name.strip() for name in rows[0][1]] if rows else []
    missing = [name for name in ("altitude", "speed") if name not in header]
    if missing:
        raise ConfigError(
            f"{where}: the header row must name the columns altitude and speed (missing: "
            f"{', '.join(missing)})",
            key=key,
        )
    columns = [
        np.array([number_at(row, header.index(name), name, where, key) for row in rows[1:]])
        for name in ("altitude", "speed")
    ]
    return columns[0], columns[1]


def check_altitudes(atmosphere, altitude: float, ground: float, sixdof_env=None) -> None:
    """The ground must lie inside the atmosphere model, the release above the ground (at or
    above it for a 6-DOF environment `sixdof_env`) and inside the model: the ranges the
    solver also applies (`Environment.release_range`, `sixdof.release_range`)."""
    with core_errors("simulation.ground_altitude"):
        env = Environment(atmosphere, ground_altitude=ground)
        check("simulation.ground_altitude", ground, env.ground_range())
    if sixdof_env is None:
        release, where = env.release_range(), "above"
    else:
        from ..sixdof import release_range  # a planar config does not import the 6-DOF core

        release, where = release_range(sixdof_env), "at or above"
    try:
        check("initial.altitude", altitude, release)
    except ValueError as exc:
        raise ConfigError(
            f"{exc} ({where} simulation.ground_altitude = {ground!r} m, at most the atmosphere "
            f"model's top)",
            key="initial.altitude",
        ) from None
