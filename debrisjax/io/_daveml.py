"""DAVE-ML 2.0 files (AIAA S-119, https://daveml.org) to `debrisjax.sixdof.DaveMLFunction`
and to a `RigidBody`: variables with initial values, minValue/maxValue limits and MathML
calculations, and functions of gridded tables (breakpointDef, griddedTableDef, linear
interpolation). Ungridded tables and the simple independentVarPts form are not read."""

import functools
import math
import pathlib
import xml.etree.ElementTree as ET

from .._config_error import ConfigError, core_errors
from ..sixdof import DaveMLAero, DaveMLFunction, GriddedTable, RigidBody
from ._daveml_units import unit_to_si
from ._files import read_text
from ._mathml import expression, local, references

EXTRAPOLATIONS = ("neither", "min", "max", "both")
"""The values of an independentVarRef's extrapolate attribute."""


def _children(element, tag: str) -> list:
    return [child for child in element if local(child.tag) == tag]


def _child(element, tag: str):
    found = _children(element, tag)
    return found[0] if found else None


def _float(text, where: str) -> float | None:
    if text is None:
        return None
    try:
        return float(text)
    except ValueError:
        raise ConfigError(f"{where}: {text!r} is not a number") from None


def _floats(text, where: str) -> tuple[float, ...]:
    return tuple(_float(item, where) for item in (text or "").replace(",", " ").split())


def _variable(element, path, fields: dict) -> None:
    """Adds one variableDef to `fields` (the future `DaveMLFunction`'s dicts by name)."""
    var_id = element.get("varID")
    where = f"{path}: variable {var_id!r}"
    if not var_id:
        raise ConfigError(f"{path}: a variableDef without varID (name {element.get('name')!r})")
    if var_id in fields["units"]:
        raise ConfigError(f"{where}: defined twice", key=var_id)
    unit = element.get("units", "")
    scale = unit_to_si(unit)
    if scale is None:
        raise ConfigError(
            f"{where}: unknown unit {unit!r} (DAVE-ML unit symbols such as ft, "
            "ft2, ft_s, slug, slugft2, kg, m, m_s, rad, deg, rad_s, deg_s, nd, _rad)",
            key=var_id,
        )
    name = element.get("name") or var_id
    fields["units"][var_id], fields["to_si"][var_id] = unit, scale
    limits = (_float(element.get("minValue"), where), _float(element.get("maxValue"), where))
    if limits != (None, None):
        fields["limits"][var_id] = limits
    calculation = _child(element, "calculation")
    math_element = None if calculation is None else _child(calculation, "math")
    if math_element is not None and len(math_element):
        fields["calculations"][var_id] = expression(math_element[0], where)
    elif element.get("initialValue") is not None:
        fields["constants"][var_id] = _float(element.get("initialValue"), where)
    if _child(element, "isInput") is not None:
        fields["inputs"][name] = var_id
    if _child(element, "isOutput") is not None:
        fields["outputs"][name] = var_id


def _table(element, breakpoints: dict, tables: dict, where: str) -> tuple[tuple, tuple]:
    """(breakpoints, data) of the gridded table of one <function>; `breakpoints` {bpID:
    values}, `tables` {gtID: griddedTableDef element}."""
    definition = _child(element, "functionDefn")
    table = None if definition is None else _child(definition, "griddedTableDef")
    reference = None if definition is None else _child(definition, "griddedTableRef")
    if table is None and reference is not None:
        table = tables.get(reference.get("gtID"))
        if table is None:
            raise ConfigError(
                f"{where}: griddedTableRef to undefined gtID {reference.get('gtID')!r}"
            )
    if table is None:
        raise ConfigError(f"{where}: only functions of a griddedTableDef are read")
    refs = _child(table, "breakpointRefs")
    bp_ids = [ref.get("bpID") for ref in ([] if refs is None else _children(refs, "bpRef"))]
    undefined = [bp_id for bp_id in bp_ids if bp_id not in breakpoints]
    if undefined:
        raise ConfigError(f"{where}: undefined breakpointDef {undefined}")
    points = tuple(breakpoints[bp_id] for bp_id in bp_ids)
    values = _child(table, "dataTable")
    data = _floats(None if values is None else values.text, where)
    if math.prod(map(len, points)) != len(data) or not points:
        shape = "x".join(str(len(p)) for p in points)
        raise ConfigError(f"{where}: a table of {len(data)} values for breakpoints {shape}")
    return points, data


def _function(element, breakpoints, tables, path) -> tuple[str, tuple]:
    """(dependent varID, expression) of one <function> of a gridded table."""
    dependent = _child(element, "dependentVarRef")
    where = f"{path}: function {element.get('name')!r}"
    if dependent is None:
        raise ConfigError(f"{where}: no dependentVarRef")
    points, data = _table(element, breakpoints, tables, where)
    refs = _children(element, "independentVarRef")
    if len(refs) != len(points):
        raise ConfigError(
            f"{where}: {len(refs)} independentVarRef for {len(points)} breakpoint sets"
        )
    for ref, bp in zip(refs, points, strict=True):
        if ref.get("extrapolate", "neither") not in EXTRAPOLATIONS:
            raise ConfigError(
                f"{where}: extrapolate={ref.get('extrapolate')!r} (one of {EXTRAPOLATIONS})"
            )
        if ref.get("interpolate", "linear") != "linear":
            raise ConfigError(f"{where}: interpolate={ref.get('interpolate')!r} (only 'linear')")
        if list(bp) != sorted(set(bp)):
            raise ConfigError(f"{where}: breakpoints {list(bp)} are not strictly increasing")
    table = GriddedTable(
        points,
        data,
        tuple(ref.get("extrapolate", "neither") for ref in refs),
        tuple((_float(ref.get("min"), where), _float(ref.get("max"), where)) for ref in refs),
    )
    arguments = tuple(("ci", ref.get("varID")) for ref in refs)
    return dependent.get("varID"), ("table", table, *arguments)


def _dependency_order(calculations: dict, defined: set, path) -> tuple:
    """The calculations ((varID, expression), ...) so that each follows those it reads."""
    order, state = [], {}

    def visit(var_id, chain):
        if state.get(var_id) == "done" or var_id not in calculations:
            return
        if state.get(var_id) == "visiting":
            cycle = " -> ".join([*chain[chain.index(var_id) :], var_id])
            raise ConfigError(
                f"{path}: variable {var_id!r}: circular calculation {cycle}", key=var_id
            )
        state[var_id] = "visiting"
        for used in sorted(references(calculations[var_id])):
            if used not in defined:
                raise ConfigError(
                    f"{path}: variable {var_id!r}: undefined varID {used!r}", key=used
                )
            visit(used, [*chain, var_id])
        state[var_id] = "done"
        order.append((var_id, calculations[var_id]))

    for var_id in calculations:
        visit(var_id, [])
    return tuple(order)


def _implicit_inputs(root, fields) -> None:
    """Marks as inputs the variables with no initialValue, calculation or function (the
    DAVE-ML rule for files without isInput flags)."""
    for element in _children(root, "variableDef"):
        var_id = element.get("varID")
        if var_id not in fields["constants"] and var_id not in fields["calculations"]:
            fields["inputs"].setdefault(element.get("name") or var_id, var_id)


def _parse(path) -> ET.Element:
    where = f"DAVE-ML file {str(path)!r}"
    try:
        root = ET.fromstring(read_text(path, where))
    except ET.ParseError as exc:
        raise ConfigError(f"{where}: not well-formed XML: {exc}") from None
    if local(root.tag) != "DAVEfunc":
        raise ConfigError(f"{where}: the root element is <{local(root.tag)}>, not <DAVEfunc>")
    return root


def load_daveml(path) -> DaveMLFunction:
    """The DAVE-ML function of the file `path` (values in the file's units; `to_si` holds
    each variable's unit in SI). Raises `ConfigError` naming the file, the variable and the
    problem: malformed XML, unknown unit or MathML operator, undefined varID, circular
    calculations, malformed tables."""
    path = pathlib.Path(path)
    root = _parse(path)
    fields = {
        key: {}
        for key in ("constants", "calculations", "inputs", "outputs", "units", "to_si", "limits")
    }
    for element in _children(root, "variableDef"):
        _variable(element, path, fields)
    breakpoints = {
        bp.get("bpID"): _floats(getattr(_child(bp, "bpVals"), "text", None), f"{path}: bp")
        for bp in _children(root, "breakpointDef")
    }
    tables = {table.get("gtID"): table for table in _children(root, "griddedTableDef")}
    for element in _children(root, "function"):
        var_id, table = _function(element, breakpoints, tables, path)
        if var_id not in fields["units"]:
            raise ConfigError(f"{path}: function output {var_id!r} has no variableDef", key=var_id)
        fields["calculations"][var_id] = table
        fields["constants"].pop(var_id, None)
    _implicit_inputs(root, fields)
    header = _child(root, "fileHeader")
    order = _dependency_order(fields["calculations"], set(fields["units"]), path)
    return DaveMLFunction(
        **{**fields, "calculations": order},
        name=path.name if header is None else header.get("name", path.name),
    )


_REQUIRED = object()


def _constant(function: DaveMLFunction, name: str, path, default=_REQUIRED) -> float:
    """The SI value of the constant output `name`; `default` where the function has none."""
    var_id = function.outputs.get(name)
    if var_id is None and default is _REQUIRED:
        raise ConfigError(f"{path}: no output {name} (a variableDef named so, with isOutput)")
    if var_id is None:
        return default
    if var_id not in function.constants:
        raise ConfigError(f"{path}: {name} ({var_id!r}) must be a constant", key=var_id)
    return function.constants[var_id] * function.to_si[var_id]


def load_daveml_body(aero_path, inertia_path) -> RigidBody:
    """A `RigidBody` with `DaveMLAero` from two DAVE-ML files: the inertia file's totalMass,
    bodyMomentOfInertia_Roll/Pitch/Yaw and bodyProductOfInertia_XY/ZX/YZ, and the aero file's
    referenceWingArea, referenceWingSpan and referenceWingChord, all converted to SI. The
    products are AIAA S-119's, the integrals Ixy = sum(m x y) etc. that enter the tensor with
    a minus sign, as `RigidBody`'s (Ixy, Ixz, Iyz); a product not given is 0. A reference
    length not given is the diameter of the circle of area S (a sphere's diameter)."""
    aero, inertia = load_daveml(aero_path), load_daveml(inertia_path)
    mass = functools.partial(_constant, inertia, path=inertia_path)
    moments = [mass(f"bodyMomentOfInertia_{axis}") for axis in ("Roll", "Pitch", "Yaw")]
    products = [mass(f"bodyProductOfInertia_{axes}", default=0.0) for axes in ("XY", "ZX", "YZ")]
    area = _constant(aero, "referenceWingArea", aero_path)
    diameter = math.sqrt(4.0 * area / math.pi)
    span = _constant(aero, "referenceWingSpan", aero_path, diameter)
    chord = _constant(aero, "referenceWingChord", aero_path, diameter)
    with core_errors(str(inertia_path)):
        return RigidBody(
            mass("totalMass"),
            moments,
            DaveMLAero(aero),
            reference_area=area,
            span=span,
            chord=chord,
            products=products,
        )
