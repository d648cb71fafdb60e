"""DAVE-ML files: the NASA check cases' brick and cannonball models against hand
calculations and `ConstantAero`, units, limits, MathML, gridded tables and the errors of
broken files."""

import importlib.resources
import math

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from debrisjax.io import ConfigError, load_daveml, load_daveml_body
from debrisjax.sixdof import ConstantAero, evaluate_daveml

DATA = importlib.resources.files("debrisjax") / "checkcases" / "data"
FT, SLUG = 0.3048, 14.59390294
BRICK = (DATA / "brick_aero.dml", DATA / "brick_inertia.dml")
CANNONBALL = (DATA / "cannonball_aero.dml", DATA / "cannonball_inertia.dml")


def _file(tmp_path, body: str, name="model.dml"):
    """A DAVE-ML file of `body` (variableDefs etc.) in the DAVE-ML and MathML namespaces."""
    path = tmp_path / name
    path.write_text(
        '<DAVEfunc xmlns="http://daveml.org/2010/DAVEML"><fileHeader name="test"/>'
        f"{body}</DAVEfunc>"
    )
    return path


def _variable(var_id, units="nd", math_ml=None, **attributes):
    extra = "".join(f' {key}="{value}"' for key, value in attributes.items())
    calculation = (
        f'<calculation><math xmlns="http://www.w3.org/1998/Math/MathML">{math_ml}</math>'
        "</calculation>"
        if math_ml
        else ""
    )
    head = f'<variableDef name="{var_id}" varID="{var_id}" units="{units}"{extra}>'
    return f"{head}{calculation}<isOutput/></variableDef>"


def test_brick_damping_coefficients_are_the_hand_formulas():
    brick = load_daveml(BRICK[0])
    p, q, r, speed = 0.7, -0.3, 1.1, 20.0  # rad/s, ft/s
    values = evaluate_daveml(
        brick,
        {"trueAirspeed": speed, "bodyAngularRate_Roll": p, "QB": q, "bodyAngularRate_Yaw": r},
    )
    span, chord = 0.33333, 0.66667  # ft, as in the file
    assert values["Cl"] == pytest.approx(-1.0 * p * span / (2 * speed), rel=1e-15)
    assert values["Cm"] == pytest.approx(-1.0 * q * chord / (2 * speed), rel=1e-15)
    assert values["Cn"] == pytest.approx(-1.0 * r * span / (2 * speed), rel=1e-15)
    assert values["CD"] == 0.01


def test_brick_min_airspeed_keeps_the_rates_finite_at_rest():
    brick = load_daveml(BRICK[0])
    values = evaluate_daveml(brick, {"VRW": 0.0, "PB": 2.0, "QB": 0.0, "RB": 0.0})
    assert float(values["VRW"]) == 0.5  # minValue, ft/s
    assert values["Cl"] == pytest.approx(-2.0 * 0.33333 / (2 * 0.5), rel=1e-15)


def test_brick_loads_equal_constant_aero_with_the_same_damping():
    body = load_daveml_body(*BRICK)
    damping = ConstantAero(CD=0.01, Clp=-1.0, Cmq=-1.0, Cnr=-1.0)  # the file's coefficients
    oracle = eqx.tree_at(lambda b: b.aero, body, damping)
    v_air, rates = jnp.array([12.0, -3.0, 5.0]), jnp.array([0.4, -1.3, 2.2])
    for got, want in zip(
        body.aero.loads(v_air, rates, 1.1, 330.0, body),
        oracle.aero.loads(v_air, rates, 1.1, 330.0, oracle),
        strict=True,
    ):
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-16)


def test_loads_vanish_at_rest_with_finite_derivatives():
    body = load_daveml_body(*BRICK)
    rates = jnp.array([1.0, 2.0, 3.0])
    force, moment = body.aero.loads(jnp.zeros(3), rates, 1.2, 340.0, body)
    assert np.all(np.asarray(force) == 0.0) and np.all(np.asarray(moment) == 0.0)
    jacobian = jax.jit(jax.jacfwd(lambda v: body.aero.loads(v, rates, 1.2, 340.0, body)))(
        jnp.zeros(3)
    )
    assert all(np.all(np.isfinite(np.asarray(part))) for part in jacobian)


def test_cannonball_drag_equals_constant_aero():
    body = load_daveml_body(*CANNONBALL)
    oracle = eqx.tree_at(lambda b: b.aero, body, ConstantAero(CD=0.1))
    v_air, rates = jnp.array([-40.0, 7.0, 130.0]), jnp.array([0.1, 0.2, -0.3])
    for got, want in zip(
        body.aero.loads(v_air, rates, 0.9, 300.0, body),
        oracle.aero.loads(v_air, rates, 0.9, 300.0, oracle),
        strict=True,
    ):
        np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-14)


def test_bodies_in_si():
    brick, ball = load_daveml_body(*BRICK), load_daveml_body(*CANNONBALL)
    assert brick.mass == 0.155404754 * SLUG
    assert list(np.asarray(brick.moments)) == [
        0.00189422 * SLUG * FT**2,
        0.006211019 * SLUG * FT**2,
        0.007194665 * SLUG * FT**2,
    ]
    assert (brick.reference_area, brick.span, brick.chord) == (
        0.22222 * FT**2,
        0.33333 * FT,
        0.66667 * FT,
    )
    assert ball.mass == SLUG and ball.reference_area == 0.1963495 * FT**2
    assert ball.span == pytest.approx(0.5 * FT, rel=1e-6)  # 6 in: the circle of area S


@pytest.mark.parametrize(
    ("unit", "si"),
    [
        ("ft", FT),
        ("ft2", FT**2),
        ("ft_s", FT),
        ("ft_s2", FT),
        ("slug", SLUG),
        ("slugft2", SLUG * FT**2),
        ("deg", math.pi / 180),
        ("deg_s", math.pi / 180),
        ("_rad", 1.0),
        ("_deg", 180 / math.pi),
        ("nd", 1.0),
        ("kgm2", 1.0),
        ("lbf", 0.45359237 * 9.80665),
    ],
)
def test_units(tmp_path, unit, si):
    function = load_daveml(_file(tmp_path, _variable("X", unit, initialValue=1)))
    assert function.to_si["X"] == pytest.approx(si, rel=1e-15)
    assert function.to_si["X"] == si or unit in ("ft_s2", "_deg")  # exact where no division


def test_mathml_operators_limits_and_piecewise(tmp_path):
    apply = "<apply><{}/>{}</apply>".format
    ci, cn = "<ci>{}</ci>".format, "<cn>{}</cn>".format
    body = "".join(
        [
            _variable("X", initialValue=-0.3),
            _variable("A", math_ml=apply("minus", ci("X"))),
            _variable("B", math_ml=apply("root", "<degree><cn>3</cn></degree>" + ci("A"))),
            _variable(
                "C", math_ml=apply("plus", apply("power", ci("B") + cn(2)) + apply("sin", ci("X")))
            ),
            _variable("D", math_ml=apply("times", cn(10) + ci("C")), maxValue=0.2),
            _variable(
                "E",
                math_ml="<piecewise><piece>"
                + ci("D")
                + apply("lt", ci("X") + cn(0))
                + "</piece><otherwise>"
                + cn(1)
                + "</otherwise></piecewise>",
            ),
        ]
    )
    values = evaluate_daveml(load_daveml(_file(tmp_path, body)), {})
    c = 0.3 ** (2 / 3) + math.sin(-0.3)
    assert float(values["C"]) == pytest.approx(c, rel=1e-15)
    assert float(values["D"]) == min(10 * c, 0.2)
    assert float(values["E"]) == float(values["D"])


def _table_file(tmp_path, extrapolate="neither"):
    body = (
        _variable("ALPHA", "deg") + _variable("MACH") + _variable("CN")
        + '<breakpointDef bpID="A"><bpVals>0, 10, 20</bpVals></breakpointDef>'
        + '<breakpointDef bpID="M"><bpVals>0.5 1.5</bpVals></breakpointDef>'
        + '<griddedTableDef gtID="T"><breakpointRefs><bpRef bpID="A"/><bpRef bpID="M"/>'
        + "</breakpointRefs><dataTable>0, 1, 2, 4, 3, 9</dataTable></griddedTableDef>"
        + f'<function name="CN of alpha, mach"><independentVarRef varID="ALPHA" '
        f'extrapolate="{extrapolate}"/><independentVarRef varID="MACH"/>'
        '<dependentVarRef varID="CN"/><functionDefn><griddedTableRef gtID="T"/>'
        "</functionDefn></function>"
    )  # fmt: skip
    return _file(tmp_path, body.replace("<isOutput/>", "<isInput/>", 2))


def test_gridded_table_is_bilinear_and_holds_its_ends(tmp_path):
    function = load_daveml(_table_file(tmp_path))
    table = np.array([[0.0, 1.0], [2.0, 4.0], [3.0, 9.0]])  # alpha rows, mach columns

    def at(alpha, mach):
        return float(evaluate_daveml(function, {"ALPHA": alpha, "MACH": mach})["CN"])

    row = table[1] + 0.25 * (table[2] - table[1])  # alpha = 12.5
    assert at(12.5, 0.8) == pytest.approx(row[0] + 0.3 * (row[1] - row[0]), rel=1e-15)
    assert at(-5.0, 3.0) == 1.0 and at(25.0, 0.0) == 3.0  # extrapolate="neither": held


def test_gridded_table_extrapolates_where_asked(tmp_path):
    function = load_daveml(_table_file(tmp_path, extrapolate="both"))
    values = evaluate_daveml(function, {"ALPHA": 30.0, "MACH": 0.5})
    assert float(values["CN"]) == pytest.approx(4.0, rel=1e-15)  # 3 + (30 - 20) / 10 * (3 - 2)


_TABLE = (
    _variable("A").replace("<isOutput/>", "<isInput/>") + _variable("Y")
    + '<breakpointDef bpID="B"><bpVals>0 1 2</bpVals></breakpointDef>'
    + '<griddedTableDef gtID="T"><breakpointRefs><bpRef bpID="B"/></breakpointRefs>'
    + "<dataTable>{}</dataTable></griddedTableDef>"
    + '<function name="F"><independentVarRef varID="A"/><dependentVarRef varID="Y"/>'
    + '<functionDefn><griddedTableRef gtID="T"/></functionDefn></function>'
)  # fmt: skip


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("<variableDef", "not well-formed XML"),
        (_variable("X", "furlong", initialValue=1), "variable 'X': unknown unit 'furlong'"),
        (_variable("X", math_ml="<apply><cot/><cn>1</cn></apply>"), "unknown MathML op"),
        (_variable("X", math_ml="<apply><divide/><cn>1</cn></apply>"), "<divide> cannot take 1"),
        (_variable("X", math_ml="<ci>Y</ci>"), "variable 'X': undefined varID 'Y'"),
        (
            _variable("X", math_ml="<ci>Y</ci>") + _variable("Y", math_ml="<ci>X</ci>"),
            "circular calculation X -> Y -> X",
        ),
        (_variable("X", initialValue="one"), "variable 'X': 'one' is not a number"),
        (_TABLE.format("0 1 2 3"), "a table of 4 values for breakpoints 3"),
        (_TABLE.format("0 1 2").replace("/><dep", ' extrapolate="up"/><dep'), "extrapolate='up'"),
        (_variable("X", initialValue=1) * 2, "variable 'X': defined twice"),
        (_TABLE.format("0 1 2").replace('gtID="T"/>', 'gtID="U"/>'), "undefined gtID 'U'"),
    ],
)
def test_broken_files_name_the_file_the_variable_and_the_problem(tmp_path, body, message):
    path = _file(tmp_path, body, name="broken.dml")
    with pytest.raises(ConfigError, match="broken.dml") as error:
        load_daveml(path)
    assert message in str(error.value)


def test_missing_input_and_missing_mass_are_refused(tmp_path):
    brick = load_daveml(BRICK[0])
    with pytest.raises(ValueError, match=r"inputs \['bodyAngularRate_Pitch'"):
        evaluate_daveml(brick, {"VRW": 1.0, "PB": 0.0, "RB": 0.0})
    with pytest.raises(ConfigError, match="no output bodyMomentOfInertia_Roll"):
        load_daveml_body(BRICK[0], _file(tmp_path, _variable("X", initialValue=1)))


def test_file_constants_are_leaves_to_vmap_and_differentiate():
    body = load_daveml_body(*CANNONBALL)
    v_air, rates = jnp.array([3.0, -4.0, 12.0]), jnp.zeros(3)

    def force(cd):
        changed = eqx.tree_at(lambda b: b.aero.function.constants["CD"], body, cd)
        return changed.aero.loads(v_air, rates, 1.2, 340.0, changed)[0]

    drag_per_cd = -0.5 * 1.2 * body.reference_area * 13.0 * v_air  # -qbar S v_air / V
    np.testing.assert_allclose(jax.jit(jax.jacfwd(force))(0.1), drag_per_cd, rtol=1e-14)
    np.testing.assert_allclose(
        jax.jit(jax.vmap(force))(jnp.array([0.1, 0.3])),
        [0.1 * drag_per_cd, 0.3 * drag_per_cd],
        rtol=1e-14,
    )


def test_variables_without_a_value_or_flag_are_inputs(tmp_path):
    body = '<variableDef name="trueAirspeed" varID="V" units="m_s"/>' + _variable(
        "Y", math_ml="<apply><times/><cn>2</cn><ci>V</ci></apply>"
    )
    function = load_daveml(_file(tmp_path, body))
    assert function.inputs == {"trueAirspeed": "V"}
    assert float(evaluate_daveml(function, {"trueAirspeed": 3.0})["Y"]) == 6.0


def test_angle_and_mach_inputs_are_converted_to_the_file_units(tmp_path):
    times = "<apply><times/><cn>{}</cn><ci>{}</ci></apply>".format
    body = "".join(
        [
            '<variableDef name="angleOfAttack" varID="ALPHA" units="deg"><isInput/></variableDef>',
            '<variableDef name="mach" varID="M" units="nd"><isInput/></variableDef>',
            _variable("S", "ft2", initialValue=2.0).replace('name="S"', 'name="referenceWingArea"'),
            _variable("CL", math_ml=times(0.1, "ALPHA")).replace(
                'name="CL"', 'name="totalCoefficientOfLift"'
            ),
            _variable("CD", math_ml=times(0.2, "M")).replace(
                'name="CD"', 'name="totalCoefficientOfDrag"'
            ),
        ]
    )
    function = load_daveml(_file(tmp_path, body))
    body = eqx.tree_at(lambda b: b.aero.function, load_daveml_body(*CANNONBALL), function)
    v_air, sound = jnp.array([50.0, 10.0, 20.0]), 300.0
    alpha, mach = math.degrees(math.atan2(20.0, 50.0)), float(jnp.linalg.norm(v_air)) / sound
    oracle = ConstantAero(CL=0.1 * alpha, CD=0.2 * mach)
    oracle_body = eqx.tree_at(lambda b: (b.aero, b.reference_area), body, (oracle, 2.0 * FT**2))
    np.testing.assert_allclose(
        body.aero.loads(v_air, jnp.zeros(3), 1.0, sound, body)[0],
        oracle.loads(v_air, jnp.zeros(3), 1.0, sound, oracle_body)[0],
        rtol=1e-14,
    )
