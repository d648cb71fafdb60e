"""The NASA atmospheric check cases 1, 2 and 6 against the TM's reference run sim_04 at every
0.1 s (NASA/TM-2015-218675; data shipped in debrisjax/checkcases/data/), and the conservation
laws of the torque-free tumbling brick (case 2)."""

import pathlib

import jax.numpy as jnp
import numpy as np
import pytest

from debrisjax import checkcases
from debrisjax.checkcases import CASES, FOOT, POUND_FORCE, SLUG, deviations, run_case, tm_table
from debrisjax.sixdof import rotation_matrix

DATA = pathlib.Path(checkcases.__file__).parent / "data"
REFERENCES = {
    1: "Atmos_01_DroppedSphere_sim_04.csv",
    2: "Atmos_02_TumblingBrickNoDamping_sim_04.csv",
    6: "Atmos_06_DroppedSphereEllipsoidalNoWind_sim_04.csv",
}
LIMITS = {  # the acceptance limits, in the TM's units
    "altitudeMsl_ft": 0.01 / FOOT,
    **{f"feVelocity_ft_s_{a}": 1e-3 / FOOT for a in "XYZ"},
    **{f"bodyAngularRateWrtEi_deg_s_{a}": 1e-4 for a in ("Roll", "Pitch", "Yaw")},
    **{f"eulerAngle_deg_{a}": 0.01 for a in ("Yaw", "Pitch", "Roll")},
}


@pytest.fixture(scope="module")
def runs():
    return {n: run_case(CASES[n]) for n in REFERENCES}


def _reference(n):
    data = np.genfromtxt(DATA / REFERENCES[n], delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


@pytest.mark.parametrize("number", sorted(REFERENCES))
def test_case_matches_the_reference_run(runs, number):
    table = tm_table(runs[number])
    reference = _reference(number)
    assert np.array_equal(table["time"], reference["time"])
    found = deviations(table, reference)
    for name, limit in LIMITS.items():
        assert found[name]["max_abs_deviation"] < limit, (name, found[name])
    # the geodetic position and the gravitation model too
    assert found["latitude_deg"]["max_abs_deviation"] < 1e-9
    assert found["longitude_deg"]["max_abs_deviation"] < 1e-9
    assert found["localGravity_ft_s2"]["max_abs_deviation"] < 1e-9


def test_english_units_are_exact():
    assert FOOT == 0.3048 and SLUG == 14.59390294
    assert POUND_FORCE == pytest.approx(4.4482216152605, rel=1e-9)  # lbf = slug ft / s^2
    assert checkcases.TM_COLUMNS["altitudeMsl_ft"][1] == 1.0 / 0.3048


def test_torque_free_brick_conserves_energy_momentum_and_the_quaternion_norm(runs):
    """Case 2 has no aerodynamic load: rotational energy and the inertial angular momentum
    are constants of the motion; the quaternion stays on the unit sphere."""
    state = runs[2].state
    body = CASES[2].body
    inertia = np.asarray(body.inertia)
    rates = np.asarray(state.rates)
    energy = 0.5 * np.einsum("ni,ij,nj->n", rates, inertia, rates)
    matrices = np.stack([np.asarray(rotation_matrix(q)) for q in state.quaternion])
    momentum = np.einsum("nij,jk,nk->ni", matrices, inertia, rates)
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-10
    assert np.max(np.abs(momentum - momentum[0])) < 1e-10 * np.linalg.norm(momentum[0])
    norms = np.sqrt(np.sum(np.asarray(state.quaternion) ** 2, axis=1))
    assert np.max(np.abs(norms - 1)) < 1e-12
    assert float(jnp.max(runs[2].columns["quaternion_norm"])) == pytest.approx(1.0, abs=1e-12)


def test_deviations_compare_angles_modulo_a_full_turn():
    table = {"time": np.array([0.0, 0.1]), "eulerAngle_deg_Yaw": np.array([179.9, -179.9])}
    reference = {"time": np.array([0.0, 0.1]), "eulerAngle_deg_Yaw": np.array([-179.9, 179.9])}
    found = deviations(table, reference)["eulerAngle_deg_Yaw"]
    assert found["max_abs_deviation"] == pytest.approx(0.2)
    assert found["percent_of_max_reference"] == pytest.approx(100 * 0.2 / 179.9)


def test_checkcases_command_writes_the_tm_tables_and_the_deviations(tmp_path, capsys):
    import json

    from debrisjax.cli import main

    assert main(["checkcases", "--cases", "6,1", "--out", str(tmp_path)]) == 0
    header = (tmp_path / "case_06.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["time", "eiPosition_ft_X"] and "altitudeMsl_ft" in header
    rows = np.loadtxt(tmp_path / "case_01.csv", delimiter=",", skiprows=1)
    assert rows.shape == (301, len(header)) and rows[-1, 0] == 30.0
    report = json.loads((tmp_path / "checkcases.json").read_text())["cases"]
    assert sorted(report) == ["01", "06"]
    altitude = report["06"]["deviations"]["altitudeMsl_ft"]
    assert altitude["max_abs_deviation"] < 0.01 / FOOT
    assert "altitudeMsl_ft" in capsys.readouterr().out


def test_checkcases_command_refuses_an_unknown_case(tmp_path, capsys):
    from debrisjax.cli import main

    assert main(["checkcases", "--cases", "1,4", "--out", str(tmp_path)]) == 2
    assert "--cases: '4' is not a check case: must be one of 1, 2, 3, 6, 7, 8, 9, 10" in (
        capsys.readouterr().err
    )
