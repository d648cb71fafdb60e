"""[body] and [body.aero] of a 6-DOF config -> (`RigidBody`, resolved table), SI.

The inertia tensor is `inertia = [[...], [...], [...]]` about the centre of mass in body axes
(x nose, y right, z down), or its components `Ixx, Iyy, Izz` and products `Ixy, Ixz, Iyz`
(Ixy = integral of x y dm; the tensor holds -Ixy off the diagonal, as `RigidBody`). A scalar
`inertia` keeps its planar meaning, the transverse moment Iyy = Izz. Defaults, as the planar
model's solid cylinder: Iyy = Izz = m (3 r^2 + l^2) / 12, Ixx = m r^2 / 2, products 0.
"""

import importlib
import math

import numpy as np

from .. import sixdof
from .._body import default_pitch_inertia
from .._config_error import ConfigError, core_errors
from ..scenario import AERO_KEYS
from ..sixdof import AxisymmetricAero, ConstantAero, RigidBody
from ._checked import checked, matrix, range_checked
from ._schema import REQUIRED, Reader
from ._sections import read_aero, with_preset

COMPONENTS = ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")
_INDEX = {"xx": (0, 0), "yy": (1, 1), "zz": (2, 2), "xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
SIXDOF_BODY_KEYS = (
    "preset",
    "name",
    "mass",
    "length",
    "radius",
    "reference_area",
    "inertia",
    *COMPONENTS,
    "span",
    "chord",
    "cp_cm_distance",
    "aero",
)
CONSTANT_AERO_KEYS = ("CD", "CY", "CL", "Cl", "Cm", "Cn", "Clp", "Clr", "Cmq", "Cnp", "Cnr")
"""[body.aero] keys of model "constant": CD (required), the others default 0 (per radian)."""
AXISYMMETRIC_MODELS = tuple(model for model in AERO_KEYS if model != "constant")
"""The planar [body.aero] models, which a 6-DOF config turns into `AxisymmetricAero`."""
SIXDOF_AERO_MODELS = (*AXISYMMETRIC_MODELS, "constant", "daveml")


def read_rigid_body(reader: Reader, data) -> tuple[RigidBody, dict]:
    """[body] of a 6-DOF config -> (`RigidBody`, resolved table). `preset` as for planar."""
    preset = data.get("preset") if isinstance(data, dict) else None
    if preset is not None:
        data = with_preset(data)
    t = reader.table(data, "body", SIXDOF_BODY_KEYS, required=("mass", "length", "aero"))
    mass = checked(reader, t, "body", "mass", "mass")
    length = checked(reader, t, "body", "length", "length")
    radius = checked(reader, t, "body", "radius", "length", None)
    area = checked(reader, t, "body", "reference_area", "area", None)
    if area is None:
        area = range_checked(
            "body.reference_area", math.pi * _radius(radius, "reference_area") ** 2
        )
    span = checked(reader, t, "body", "span", "length", length)
    chord = checked(reader, t, "body", "chord", "length", length)
    d = checked(reader, t, "body", "cp_cm_distance", "length", None)
    moments, products = read_inertia(reader, t, mass, length, radius)
    aero, aero_resolved = read_sixdof_aero(reader, t["aero"], d, chord)
    with core_errors("body"):
        body = RigidBody(
            mass, moments, aero, reference_area=area, span=span, chord=chord, products=products
        )
    resolved = {
        **({} if preset is None else {"preset": preset}),
        "name": reader.string(t, "body", "name", "body"),
        "mass": mass,
        "length": length,
        **({} if radius is None else {"radius": radius}),
        "reference_area": area,
        "inertia": (np.asarray(body.inertia) + 0.0).tolist(),  # no negative zeros
        "span": span,
        "chord": chord,
        **({} if d is None else {"cp_cm_distance": d}),
        "aero": aero_resolved,
    }
    return body, resolved


_DEFAULT_FORMULAS = {
    "reference_area": "pi r^2",
    "Ixx": "m r^2 / 2",
    "Iyy": "m (3 r^2 + l^2) / 12",
    "Izz": "m (3 r^2 + l^2) / 12",
}


def _radius(radius, key: str) -> float:
    """body.radius, needed for the default of body.`key`."""
    if radius is None:
        raise ConfigError(
            f"body.radius is missing: needed for the default body.{key} = "
            f"{_DEFAULT_FORMULAS[key]}; give body.radius or body.{key}",
            key="body.radius",
        )
    return radius


def read_inertia(reader: Reader, t: dict, mass, length, radius):
    """(moments (Ixx, Iyy, Izz), products (Ixy, Ixz, Iyz)) [kg m^2] of [body] (module
    docstring); `RigidBody` checks that the tensor is physical."""
    given = [key for key in COMPONENTS if key in t]
    reader.units["body.inertia"] = "kg m^2"
    if not isinstance(t.get("inertia"), list):
        return _from_components(reader, t, mass, length, radius)
    if given:
        raise ConfigError(
            f"body.inertia is a tensor and body.{given[0]} is given too: give the tensor or "
            "its components, not both",
            key=f"body.{given[0]}",
        )
    tensor = matrix(reader, t, "body", "inertia", "inertia")
    for i, j in _INDEX.values():
        if tensor[i, j] != tensor[j, i]:
            raise ConfigError(
                f"body.inertia[{i}][{j}] = {tensor[i, j]!r} kg m^2 and body.inertia[{j}][{i}] = "
                f"{tensor[j, i]!r} kg m^2: the inertia tensor must be symmetric",
                key="body.inertia",
            )
        row = "body.inertia" if i == j else "body.products_of_inertia"
        range_checked(f"body.inertia[{i}][{j}]", tensor[i, j], row=row)
    moments = np.diag(tensor).copy()
    return moments, 0.0 - np.array([tensor[0, 1], tensor[0, 2], tensor[1, 2]])


def _component(reader: Reader, t: dict, key: str):
    """body.`key` [kg m^2] checked against body.inertia (moments) or body.products_of_inertia,
    or None."""
    value = reader.quantity(t, "body", key, "inertia", None)
    row = "body.inertia" if key in ("Ixx", "Iyy", "Izz") else "body.products_of_inertia"
    return None if value is None else range_checked(f"body.{key}", value, t[key], row=row)


def _from_components(reader: Reader, t: dict, mass, length, radius):
    """Moments and products of body.Ixx ... body.Iyz and a scalar body.inertia (Iyy = Izz),
    the moments' defaults from the solid cylinder."""
    transverse = checked(reader, t, "body", "inertia", "inertia", None)
    both = [key for key in ("Iyy", "Izz") if key in t]
    if transverse is not None and both:
        raise ConfigError(
            f"body.inertia = {t['inertia']!r} (the transverse moment Iyy = Izz) and "
            f"body.{both[0]} are both given: give one",
            key=f"body.{both[0]}",
        )
    value = {key: _component(reader, t, key) for key in COMPONENTS}
    if value["Ixx"] is None:
        value["Ixx"] = range_checked(
            "body.Ixx", 0.5 * mass * _radius(radius, "Ixx") ** 2, row="body.inertia"
        )
    for key in ("Iyy", "Izz"):
        if value[key] is None and transverse is not None:
            value[key] = transverse
        elif value[key] is None:
            pitch = default_pitch_inertia(mass, length, _radius(radius, key))
            value[key] = range_checked(f"body.{key}", pitch, row="body.inertia")
    moments = np.array([value[key] for key in COMPONENTS[:3]])
    return moments, np.array([value[key] or 0.0 for key in COMPONENTS[3:]])


def read_sixdof_aero(reader: Reader, data, cp_cm_distance, chord):
    """[body.aero] of a 6-DOF config -> (aero model, resolved table): a planar model
    (`AXISYMMETRIC_MODELS`, plus its roll damping Clp) as `AxisymmetricAero`, whose moments
    all take the chord as reference length (CM_alpha from cp_cm_distance d: -CL_alpha d /
    chord); "constant" (`CONSTANT_AERO_KEYS`) as `ConstantAero`; or "daveml" (`file`) as
    `DaveMLAero`."""
    path = "body.aero"
    if not isinstance(data, dict):
        reader.table(data, path, ())  # raises: not a table
    model = reader.choice(data, path, "model", SIXDOF_AERO_MODELS)
    context = f" for model '{model}'"
    if model == "constant":
        t = reader.table(data, path, ("model", *CONSTANT_AERO_KEYS), context=context)
        values = {
            key: checked(reader, t, path, key, "dimensionless", REQUIRED if key == "CD" else 0.0)
            for key in CONSTANT_AERO_KEYS
        }
        with core_errors(path):
            return ConstantAero(**values), {"model": model, **values}
    if model == "daveml":
        t = reader.table(data, path, ("model", "file"), required=("file",), context=context)
        file = reader.file(t, path, "file")
        return _daveml_aero(file), {"model": model, "file": str(file)}
    planar = {key: value for key, value in data.items() if key != "Clp"}
    aero, resolved = read_aero(reader, planar, cp_cm_distance, chord)
    Clp = checked(reader, data, path, "Clp", "dimensionless", 0.0)
    with core_errors(path):
        return AxisymmetricAero(aero, Clp=Clp), {**resolved, "Clp": Clp}


def _daveml_aero(file):
    """`debrisjax.sixdof.DaveMLAero` of the DAVE-ML file read by `debrisjax.io.load_daveml`,
    where this version has both."""
    load = getattr(importlib.import_module(__package__), "load_daveml", None)
    aero = getattr(sixdof, "DaveMLAero", None)
    if load is None or aero is None:
        raise ConfigError(
            "body.aero.model = 'daveml': this version has no DAVE-ML reader "
            "(debrisjax.io.load_daveml, debrisjax.sixdof.DaveMLAero); use model 'constant' or "
            "a planar model",
            key="body.aero.model",
        )
    with core_errors("body.aero.file"):
        return aero(load(file))
