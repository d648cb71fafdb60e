"""The 6-DOF safety-area pipeline (release at the nominal point, local/geodetic impacts, the
2-D safety area and Ec) with a vacuum flat-ground stand-in for the 6-DOF ChunkSolver, so that
every step has an exact oracle."""

import types

import numpy as np
import pytest

import debrisjax.safety._run_sixdof as run_module
from debrisjax._constants import G0
from debrisjax._status import Status
from debrisjax.distributions import Dispersion
from debrisjax.footprint import LaunchSite, vincenty_direct
from debrisjax.safety import (
    Breakup,
    Fixed,
    FragmentClass,
    Maxwell,
    NominalTrajectory,
    PopulationGrid,
    expected_casualties_2d,
    run_sixdof_safety_area,
    safety_area_2d,
)


class VacuumSolver:
    """A ChunkSolver stand-in: a vacuum fall (g = G0) from the release state to the altitude 0,
    moved over the ellipsoid along the horizontal velocity's azimuth (Vincenty)."""

    def __init__(self, scenario, names, lanes):
        self.names, self.lanes = names, lanes

    def __call__(self, values):
        vn, ve, vd = (values[f"initial.velocity_{a}"] for a in ("north", "east", "down"))
        h = values["initial.altitude"]
        t = (-vd + np.sqrt(vd**2 + 2.0 * G0 * h)) / G0
        azimuth = np.degrees(np.arctan2(ve, vn))
        lat, lon, _ = vincenty_direct(
            np.degrees(values["site.latitude"]), np.degrees(values["site.longitude"]),
            azimuth, np.hypot(vn, ve) * t,
        )  # fmt: skip
        status = np.full(len(h), int(Status.IMPACT))
        return {"impact_latitude": np.radians(lat), "impact_longitude": np.radians(lon),
                "impact_time": t, "status": status}  # fmt: skip


SITE = LaunchSite(5.236, -52.775, 93.0)
TRAJECTORY = NominalTrajectory(
    time=np.array([0.0, 10.0, 20.0]), x=np.array([0.0, 2000.0, 8000.0]),
    altitude=np.array([0.0, 3000.0, 9000.0]), speed=np.array([0.0, 400.0, 700.0]),
    flight_path_angle=np.radians([90.0, 60.0, 45.0]),
)  # fmt: skip


def _config(breakups, population=None, samples=400):
    fragments = tuple(
        FragmentClass(f"class {c}", 2, 1.5, types.SimpleNamespace(dispersion=Dispersion((), ())),
                      breakup, {})
        for c, breakup in enumerate(breakups)
    )  # fmt: skip
    return types.SimpleNamespace(
        name="vacuum", site=SITE, trajectory=TRAJECTORY, failure_times=np.array([10.0, 20.0]),
        probabilities=np.array([0.01, 0.02]), fragments=fragments, population=population,
        samples=samples, seed=4, lanes=64, containment=0.99, bootstrap=50, confidence=0.9,
        resolved={}, model="sixdof",
    )  # fmt: skip


@pytest.fixture
def vacuum(monkeypatch):
    monkeypatch.setattr(run_module, "ChunkSolver", VacuumSolver)


def test_without_increment_every_fragment_lands_on_the_ground_track(vacuum):
    run = run_sixdof_safety_area(_config([Breakup(Fixed(0.0))]), samples=8)
    for f, time in enumerate(run.failure_times):
        state = TRAJECTORY.state_at([time])
        v, gamma, h = state["speed"][0], state["flight_path_angle"][0], state["altitude"][0]
        vd = -v * np.sin(gamma)
        fall = (-vd + np.sqrt(vd**2 + 2.0 * G0 * h)) / G0
        x, y = run.impact_local(f, 0)
        # the release point and the impact are on the site's geodesic along the azimuth
        assert np.allclose(x, state["x"][0] + v * np.cos(gamma) * fall, atol=1e-3, rtol=0.0)
        assert np.allclose(y, 0.0, atol=1e-3)


def test_draws_are_reproducible_and_independent_of_lanes(vacuum):
    config = _config([Breakup(Maxwell(20.0)), Breakup(Fixed(5.0))])
    a = run_sixdof_safety_area(config, samples=50, lanes=7)
    b = run_sixdof_safety_area(config, samples=50, lanes=64)
    for f in range(2):
        for c in range(2):
            for key, column in a.impacts[f][c].items():  # the stand-in's Vincenty iterates
                exact = not key.startswith("impact_")  # to the batch's convergence: outputs
                same = np.array_equal if exact else np.allclose  # agree to rounding only
                assert same(column, b.impacts[f][c][key]), key
    assert not np.array_equal(a.impacts[0][0]["impact_x"], a.impacts[1][0]["impact_x"])


def test_safety_area_is_the_union_of_the_class_regions(vacuum):
    config = _config([Breakup(Maxwell(20.0)), Breakup(Fixed(40.0))])
    area = safety_area_2d(config, run_sixdof_safety_area(config))
    regions = [r for row in area.regions for r in row]
    assert all(r is not None and r.area > 0.0 for r in regions)
    for r in regions:  # every region inside the union, the union no larger than their sum
        assert area.local.buffer(1e-6).contains(r)
    assert area.local.area <= sum(r.area for r in regions) * (1 + 1e-12)
    overall = area.summary["overall"]
    # the lon/lat polygon's geodesic area matches the local plane's to 1e-3 at 30 km
    assert overall["safety_area_km2"] == pytest.approx(overall["safety_area_local_km2"], rel=1e-3)
    stats = area.summary["failure_times"][1]["classes"][0]["statistics"]
    assert stats["n_samples"] == 400 and len(stats["contours"]) == 3


def test_ec_on_a_grid_covering_every_impact(vacuum):
    lat = np.arange(4.0, 6.5, 0.25)
    lon = np.arange(-54.0, -51.0, 0.25)
    lat, lon = (a.ravel() for a in np.meshgrid(lat, lon))
    grid = PopulationGrid.regular(lat, lon, np.full(lat.size, 2.0**-12))
    config = _config([Breakup(Maxwell(20.0))], grid, samples=30)
    ec = expected_casualties_2d(config, run_sixdof_safety_area(config))
    for row in ec["failure_times"]:
        assert row["classes"][0]["outside_grid"] == 0
        assert row["ec"] == 2.0**-12 * 1.5 * 2  # density x casualty area x count, all inside
    assert ec["total"]["ec"] == pytest.approx(0.03 * 2.0**-12 * 3.0, rel=1e-15)


def test_release_keys_are_set_per_sample(vacuum):
    config = _config([Breakup(Fixed(10.0))])
    columns = run_sixdof_safety_area(config, samples=5).impacts[1][0]
    direction = np.stack([columns[f"delta_v_{a}"] for a in ("north", "east", "down")], axis=1)
    assert np.allclose(np.linalg.norm(direction, axis=1), 1.0)
    lat, lon, azimuth = vincenty_direct(SITE.latitude, SITE.longitude, SITE.azimuth, 8000.0)
    assert np.allclose(np.degrees(columns["site.latitude"]), lat)
    v = np.stack([columns[f"initial.velocity_{a}"] for a in ("north", "east", "down")], axis=1)
    nominal = 700.0 * np.array([np.cos(np.radians(45)) * np.cos(np.radians(azimuth)),
                                np.cos(np.radians(45)) * np.sin(np.radians(azimuth)),
                                -np.sin(np.radians(45))])  # fmt: skip
    assert np.allclose(v - nominal, 10.0 * direction, atol=1e-9)


def test_result_files(vacuum, tmp_path):
    import json

    import shapely.geometry

    from debrisjax.footprint import geodesic_area
    from debrisjax.io import write_safety_2d_results

    grid = PopulationGrid.regular([5.2, 5.2, 5.25], [-52.7, -52.65, -52.7], [1e-4, 2e-4, 0.0])
    config = _config([Breakup(Maxwell(20.0)), Breakup(Fixed(30.0))], grid, samples=60)
    run = run_sixdof_safety_area(config)
    area = safety_area_2d(config, run)
    paths = write_safety_2d_results(tmp_path, area, run, expected_casualties_2d(config, run), grid)
    names = sorted(p.name for p in paths)
    assert names == sorted(
        ["safety_area.json", "safety_area.geojson", "safety_area.kml", "impacts.csv",
         "casualties.json", "envelope.png", "safety_area.html"]
    )  # fmt: skip
    collection = json.loads((tmp_path / "safety_area.geojson").read_text())
    (feature,) = collection["features"]
    polygon = shapely.geometry.shape(feature["geometry"])
    assert polygon.is_valid
    km2 = area.summary["overall"]["safety_area_km2"]
    assert feature["properties"]["area_km2"] == km2
    assert geodesic_area(polygon) / 1e6 == pytest.approx(km2, rel=1e-9)
    assert "<Polygon>" in (tmp_path / "safety_area.kml").read_text()
    assert json.loads((tmp_path / "safety_area.json").read_text())["model"] == "sixdof"
    lines = (tmp_path / "impacts.csv").read_text().splitlines()
    assert len(lines) == 1 + 2 * 2 * 60 and "impact_x" in lines[0]


def test_safety_area_across_the_antimeridian(vacuum):
    import shapely

    site = LaunchSite(10.0, 179.84, 90.0)  # the first region lands across 180 deg
    config = _config([Breakup(Maxwell(30.0))], samples=300)
    config.site = site
    area = safety_area_2d(config, run_sixdof_safety_area(config))
    geometry = area.geodetic
    assert geometry.is_valid and geometry.geom_type == "MultiPolygon"  # cut at 180 deg
    lon = shapely.get_coordinates(geometry)[:, 0]
    assert lon.min() >= -180.0 and lon.max() <= 180.0 and lon.min() < 0.0 < lon.max()
    assert lon.max() == 180.0 and np.any(lon == -180.0)  # the pieces meet on the antimeridian
    overall = area.summary["overall"]
    assert overall["safety_area_km2"] == pytest.approx(overall["safety_area_local_km2"], rel=1e-3)
