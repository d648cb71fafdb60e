"""6-DOF Monte Carlo footprints: the 2-D Gaussian oracle (a vacuum fall with a dispersed
horizontal release velocity lands on an exactly Gaussian pattern), bitwise reproducibility over
chunk sizes, kill and resume, non-physical draws recorded with their key, wind dispersions."""

import json
import math

import numpy as np
import pytest
import shapely
from scipy import stats
from test_montecarlo import kill_and_resume

from debrisjax.cli import main
from debrisjax.footprint import LaunchSite, geodesic_area, geodetic_to_local
from debrisjax.io import load_scenario, read_samples, run_footprint
from debrisjax.scenario import build_case, parameters
from debrisjax.sixdof import WindNED

VACUUM = """
name = "vacuum-gauss"
[site]
latitude = "45 deg"
longitude = "10 deg"
heading = "90 deg"
[earth]
model = "wgs84"
[body]
mass = "10 kg"
length = "0.5 m"
radius = "0.1 m"
[body.aero]
model = "constant"
CD = 0.0
[initial]
altitude = "2 km"
velocity_ned = ["0 m/s", "100 m/s", "0 m/s"]
[simulation]
model = "sixdof"
solver = "tsit5"
rtol = 1e-8
atol = 1e-8
max_time = "10 min"
[dispersion]
"initial.velocity_north" = { dist = "normal", std = "10 m/s" }
"initial.velocity_east" = { dist = "normal", std = "20 m/s" }
"""
SIGMA_NORTH, SIGMA_EAST = 10.0, 20.0
VACUUM_SAMPLES = 2000

TUMBLE = """
name = "tumbling-panel"
[site]
latitude = "5.2 deg"
longitude = "-52.8 deg"
heading = "93 deg"
[body]
mass = "4 kg"
length = "0.6 m"
reference_area = "0.24 m^2"
span = "0.6 m"
chord = "0.4 m"
Ixx = "0.12 kg*m^2"
Iyy = "0.05 kg*m^2"
Izz = "0.17 kg*m^2"
[body.aero]
model = "constant"
CD = 1.0
Clp = -0.05
Cmq = -0.05
Cnr = -0.05
[initial]
altitude = "300 m"
speed = "40 m/s"
flight_path_angle = "10 deg"
euler = ["93 deg", "10 deg", "0 deg"]
rates = ["60 deg/s", "-10 deg/s", "20 deg/s"]
[wind]
speed = "8 m/s"
direction_from = "60 deg"
[simulation]
model = "sixdof"
solver = "tsit5"
rtol = 1e-6
atol = 1e-6
max_time = "10 min"
[dispersion]
"body.aero.CD" = { dist = "lognormal", median = 1.0, sigma = 0.2 }
"body.mass" = { dist = "normal", std = "0.2 kg" }
"initial.yaw" = { dist = "uniform", low = "0 deg", high = "360 deg" }
"initial.roll_rate" = { dist = "normal", std = "30 deg/s" }
"wind.speed_factor" = { dist = "truncated_normal", mean = 1.0, std = 0.3, low = 0.0, high = 3.0 }
"wind.rotation" = { dist = "normal", mean = "0 deg", std = "20 deg" }
"""
SAMPLES = 600


def _columns(out) -> dict[str, np.ndarray]:
    table = read_samples(out)
    return {name: table[name].to_numpy() for name in table.column_names}


@pytest.fixture(scope="module")
def vacuum(tmp_path_factory):
    """The vacuum run through the CLI: its folder."""
    folder = tmp_path_factory.mktemp("vacuum")
    (folder / "vacuum.toml").write_text(VACUUM)
    out = folder / "out"
    args = ["footprint", str(folder / "vacuum.toml"), "--samples", str(VACUUM_SAMPLES)]
    assert main([*args, "--out", str(out), "--no-plots"]) == 0
    return out


def _fall_time(height=2000.0, latitude=45.0) -> float:
    """Vacuum fall time from `height` with the WGS-84 normal gravity (Somigliana) less the
    free-air gradient at mid-height: the oracle's scale factor."""
    phi = math.radians(latitude)
    g = 9.7803253359 * (1 + 0.00193185265241 * math.sin(phi) ** 2)
    g /= math.sqrt(1 - 0.00669437999013 * math.sin(phi) ** 2)
    return math.sqrt(2.0 * height / (g - 3.086e-6 * height / 2))


def test_vacuum_footprint_is_the_gaussian_oracle(vacuum):
    footprint = json.loads((vacuum / "footprint.json").read_text())
    assert footprint["samples_used"] == VACUUM_SAMPLES and footprint["dimension"] == 2
    t = _fall_time()
    # x is east (heading 90 deg), y north (left of the heading): variances (sigma t)^2
    variance = np.diag(footprint["covariance_m2"])
    expected = np.array([(SIGMA_EAST * t) ** 2, (SIGMA_NORTH * t) ** 2])
    np.testing.assert_allclose(variance, expected, rtol=4 * math.sqrt(2 / VACUUM_SAMPLES))
    for ellipse in footprint["ellipses"]:
        p = 1 - math.exp(-0.5 * ellipse["sigma"] ** 2)  # 39.3, 86.5, 98.9 %
        low, high = stats.binom.interval(0.999, VACUUM_SAMPLES, p)
        assert low <= ellipse["fraction_inside"] * VACUUM_SAMPLES <= high, ellipse
        assert ellipse["probability"] == pytest.approx(p)
    # the contour holding fraction p has the true Gaussian's ellipse area pi r^2 sigma_x sigma_y
    # with r^2 = -2 ln(1 - p), the chi^2_2 quantile; its sample quantile has the relative
    # standard deviation sqrt(p (1 - p) / N) / (pdf(r^2) r^2), pdf(r^2) = (1 - p) / 2
    for contour in footprint["containment_contours"]:
        p = contour["probability"]
        r2 = -2 * math.log1p(-p)
        area = math.pi * r2 * SIGMA_EAST * SIGMA_NORTH * t**2
        spread = math.sqrt(p * (1 - p) / VACUUM_SAMPLES) / (0.5 * (1 - p) * r2)
        assert contour["area"] == pytest.approx(area, rel=3 * spread + 0.02), contour
        low, high = contour["area_interval_m2"]
        assert low <= contour["area_interval_grid_m2"] <= high
        assert high - low < (0.5 if p <= 0.99 else 3.0) * area  # 2 samples beyond 99.9 %
    collection = json.loads((vacuum / "footprint.geojson").read_text())
    kinds = {f["properties"]["kind"]: f["geometry"]["type"] for f in collection["features"]}
    assert kinds["sigma_ellipse"] == "Polygon" and kinds["impacts"] == "MultiPoint"
    regions = [f for f in collection["features"] if f["properties"]["kind"] == "containment_region"]
    for feature, contour in zip(regions, footprint["containment_contours"], strict=True):
        polygon = shapely.geometry.shape(feature["geometry"])
        assert polygon.is_valid and shapely.Point(10.0, 45.0).distance(polygon) > 0
        local = geodesic_area(polygon)
        assert local == pytest.approx(contour["area"], rel=0.02)  # polygon vs cell count
    assert "leaflet" in (vacuum / "footprint.html").read_text().lower()


def test_stored_impacts_match_their_local_coordinates(vacuum):
    """The table's latitude/longitude and the simulator's tangent-plane offsets agree."""
    columns = _columns(vacuum)
    site = LaunchSite(45.0, 10.0, 90.0)
    lat, lon = np.degrees(columns["impact_latitude"]), np.degrees(columns["impact_longitude"])
    x, y = geodetic_to_local(site, lat, lon)
    np.testing.assert_allclose(x, columns["impact_downrange"], atol=0.05)
    np.testing.assert_allclose(y, -columns["impact_crossrange"], atol=0.05)


@pytest.fixture(scope="module")
def tumble(tmp_path_factory):
    """(config path, reference columns) of the tumbling panel: 600 samples in chunks of 128."""
    folder = tmp_path_factory.mktemp("tumble")
    config = folder / "tumble.toml"
    config.write_text(TUMBLE)
    out = folder / "reference"
    run_footprint(load_scenario(config), SAMPLES, out, chunk=128, progress=False)
    return config, _columns(out)


def test_tumbling_run_lands_every_sample(tumble):
    _, columns = tumble
    assert set(columns["status"]) == {"impact"} and set(columns["failure"]) == {""}
    assert np.all(columns["impact_crossrange"] != 0.0) and np.ptp(columns["impact_downrange"]) > 1
    assert np.ptp(columns["wind.rotation"]) > 0 and columns["wind.speed_factor"].min() >= 0


@pytest.mark.parametrize("chunk, samples", [(7, 100), (600, SAMPLES)])
def test_chunk_size_and_run_length_do_not_change_results(tumble, tmp_path, chunk, samples):
    config, reference = tumble
    run_footprint(load_scenario(config), samples, tmp_path, chunk=chunk, progress=False)
    columns = _columns(tmp_path)
    for name in reference:
        np.testing.assert_array_equal(columns[name], reference[name][:samples], err_msg=name)


@pytest.mark.slow  # a subprocess per kill, each compiling the 6-DOF solve
def test_kill_and_resume(tumble, tmp_path):
    config, reference = tumble
    assert kill_and_resume(config, tmp_path / "run", reference, cycles=3, seed=3) >= 2


def test_non_physical_draws_are_recorded_with_their_key(tmp_path, capsys):
    text = TUMBLE.replace('std = "0.2 kg"', 'std = "3 kg"')  # about 9 % of the masses < 0
    (tmp_path / "bad.toml").write_text(text)
    out = tmp_path / "out"
    args = ["footprint", str(tmp_path / "bad.toml"), "--samples", "200", "--out", str(out)]
    assert main([*args, "--no-plots"]) == 1
    assert "samples failed" in capsys.readouterr().err
    columns = _columns(out)
    bad = columns["status"] == "non_physical"
    assert bad.sum() > 0 and np.all(columns["body.mass"][bad] < 1e-6)
    assert np.all(columns["status"][~bad] == "impact")
    for cause in columns["failure"][bad]:
        assert cause.startswith("non_physical: body.mass = -") and "[1e-06, 1e+08] kg" in cause
    footprint = json.loads((out / "footprint.json").read_text())
    assert footprint["samples_used"] == (~bad).sum() and footprint["failed_excluded"] == bad.sum()


def test_a_non_physical_wind_draw_names_its_key(tmp_path):
    """A dispersed case is built with eqx.tree_at, which skips the constructors' checks: the
    failure cause still names the key and its range (`check_sixdof_inputs`)."""
    narrow = "mean = 1.0, std = 0.3, low = 0.0, high = 3.0 }"
    assert narrow in TUMBLE
    text = TUMBLE.replace(f'"truncated_normal", {narrow}', '"normal", mean = 1.0, std = 2.0 }')
    (tmp_path / "wind.toml").write_text(text)
    out = tmp_path / "out"
    summary = run_footprint(load_scenario(tmp_path / "wind.toml"), 64, out, progress=False)
    columns = _columns(out)
    bad = columns["status"] == "non_physical"
    assert summary["failed"] == bad.sum() > 0 and np.all(columns["wind.speed_factor"][bad] < 0)
    for cause in columns["failure"][bad]:
        assert cause.startswith("non_physical: wind.speed_factor = -") and "[0, 10]" in cause


def test_wind_speed_factor_and_rotation():
    """A rotation of 90 deg turns a wind from the north into a wind from the east; the factor
    scales the horizontal components only."""
    wind = WindNED.constant(north=-5.0, east=0.0, down=1.0)  # blowing south: from the north
    turned = WindNED((0.0, 1.0), -5.0, 0.0, 1.0, speed_factor=2.0, rotation=math.pi / 2)
    np.testing.assert_allclose(np.asarray(wind(100.0)), [-5.0, 0.0, 1.0])
    np.testing.assert_allclose(np.asarray(turned(100.0)), [0.0, -10.0, 1.0], atol=1e-12)
    with pytest.raises(ValueError, match=r"wind.speed_factor = -1.0 is not valid.*\[0, 10\]"):
        WindNED.constant().__class__((0.0, 1.0), 0.0, 0.0, 0.0, speed_factor=-1.0)


def test_traced_out_of_range_wind_factor_is_a_status(tumble):
    """The same range refuses a concrete factor and gives a traced one 'non_physical'."""
    import jax

    from debrisjax import Status
    from debrisjax._ranges import INPUT_KEYS
    from debrisjax.scenario import simulate_case

    scenario = load_scenario(tumble[0])
    assert parameters(scenario)["wind.speed_factor"] == 1.0

    def status(factor):
        impact = simulate_case(scenario, build_case(scenario, {"wind.speed_factor": factor}))
        return impact.impact.status, impact.impact.invalid_input

    codes, invalid = jax.jit(jax.vmap(status))(np.array([1.0, -0.5, 20.0]))
    assert codes.tolist() == [Status.IMPACT, Status.NON_PHYSICAL, Status.NON_PHYSICAL]
    assert [INPUT_KEYS[i] for i in invalid[1:]] == ["wind.speed_factor"] * 2


def test_unknown_dispersion_key_is_refused(tmp_path, capsys):
    text = TUMBLE.replace('"body.mass" = {', '"body.masss" = {')
    (tmp_path / "typo.toml").write_text(text)
    assert main(["footprint", str(tmp_path / "typo.toml"), "--samples", "10"]) == 2
    err = capsys.readouterr().err
    assert "'body.masss' is not a continuous parameter" in err and "body.mass" in err
    assert "Traceback" not in err


def test_packaged_example_disperses_the_wind_and_the_release():
    from debrisjax.io import default_config_path

    example = default_config_path().parent / "footprint_sixdof.toml"
    scenario = load_scenario(example)
    names = set(scenario.dispersion.names)
    assert {"wind.speed_factor", "wind.rotation", "initial.velocity_down"} <= names
    assert scenario.units["wind.rotation"] == "rad" and scenario.site["heading"] > 0
