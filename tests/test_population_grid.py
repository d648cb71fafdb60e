"""PopulationGrid (regular lat/lon grids and polygons), its CSV / GeoJSON reader, and the 2-D
expected casualties on it (the uniform-grid identity of issue 17)."""

import json
import types

import numpy as np
import pytest
import shapely

from debrisjax.io import ConfigError, read_population_grid
from debrisjax.safety import PopulationGrid
from debrisjax.safety._casualties_2d import expected_casualties_2d


def _lattice(lat0, lon0, step, n_lat, n_lon, density):
    lat, lon = np.meshgrid(lat0 + step * np.arange(n_lat), lon0 + step * np.arange(n_lon))
    lon = (lon + 180.0) % 360.0 - 180.0
    return lat.ravel(), lon.ravel(), np.full(lat.size, density)


def test_regular_grid_lookup_by_cell_edges():
    lat, lon, _ = _lattice(10.0, 20.0, 0.5, 3, 4, 0.0)
    grid = PopulationGrid.regular(lat, lon, np.arange(lat.size) * 1e-6)
    # cell of centre (10.5, 21.0) covers [10.25, 10.75) x [20.75, 21.25)
    row = int(np.flatnonzero((lat == 10.5) & (lon == 21.0))[0])
    assert grid.cell_of([10.5, 10.26, 10.74], [21.0, 20.76, 21.24]).tolist() == [row] * 3
    assert grid.cell_of([9.74, 11.26, 10.0, 10.0], [20.0, 20.0, 19.74, 21.76]).tolist() == [-1] * 4
    assert grid.density_at([10.5, 0.0], [21.0, 0.0]).tolist() == [row * 1e-6, 0.0]


def test_regular_grid_across_the_antimeridian():
    lat, lon, rho = _lattice(-5.0, 179.0, 1.0, 2, 3, 2e-6)  # centres 179, -180, -179
    grid = PopulationGrid.regular(lat, lon, rho)
    assert np.all(grid.cell_of([-5.0, -5.0, -4.0, -4.0], [178.6, 179.9, -179.9, -178.6]) >= 0)
    assert grid.cell_of([-5.0, -5.0], [178.4, -178.4]).tolist() == [-1, -1]
    assert len(grid.cell_polygons()) == 6


def test_missing_lattice_cells_have_no_people():
    grid = PopulationGrid.regular([0.0, 0.0, 1.0, 3.0], [0.0, 1.0, 0.0, 0.0], [1.0] * 4)
    assert grid.density_at([2.0, 1.0], [0.0, 1.0]).tolist() == [0.0, 0.0]  # not listed
    assert grid.density_at([3.0, 1.0], [0.2, 0.0]).tolist() == [1.0, 1.0]


@pytest.mark.parametrize(
    ("lat", "lon", "rho", "message"),
    [
        ([0.0, 0.0, 1.0], [0.0, 1.0, 2.5], [1, 1, 1], "data row 3: longitude = 2.5 deg is not on"),
        ([0.0, 0.0, 0.0], [0.0, 1.0, 1.0], [1, 1, 1], "data row 3: centre (0.0, 1.0) deg repeats"),
        (
            [0.0, 1.0],
            [0.0, 1.0],
            [1.0, -2.0],
            "data row 2: density = -2.0 people/m.2: must be finite",
        ),
        ([0.0, 95.0], [0.0, 1.0], [1.0, 1.0], "data row 2: latitude = 95.0 deg: must be in"),
        ([3.0], [4.0], [1.0], "every row has the same centre"),
        ([0.0, 1e-7, 80.0], [0.0, 1.0, 2.0], [1, 1, 1], "spans 800000001 x 3 cells, more than"),
    ],
)
def test_regular_grid_errors_name_row_and_value(lat, lon, rho, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        PopulationGrid.regular(lat, lon, rho)


def test_polygons_lookup_and_overlap():
    a, b = shapely.box(0, 0, 1, 1), shapely.box(1, 0, 2, 1)  # share the edge lon = 1
    grid = PopulationGrid.polygons([a, b], [3.0, 5.0])
    assert grid.density_at([0.5, 0.5, 0.5, 0.5], [0.5, 1.5, 1.0, 2.5]).tolist() == [3, 5, 3, 0]
    with pytest.raises(ValueError, match=r"features\[1\]: overlaps features\[0\]"):
        PopulationGrid.polygons([a, shapely.box(0.5, 0, 1.5, 1)], [1.0, 1.0])


def test_read_csv_density_per_km2_by_default(tmp_path):
    path = tmp_path / "grid.csv"
    path.write_text("# people\nlatitude, longitude, density\n0, 0, 100\n0, 1, 50\n1, 0, 0\n")
    grid = read_population_grid(path)
    assert grid.density_at([0.0, 0.2], [0.0, 1.3]).tolist() == pytest.approx([1e-4, 5e-5])
    path.write_text("latitude [rad], longitude [deg], density [1/m^2]\n0, 0, 2\n0.01, 1, 3\n")
    grid = read_population_grid(path)
    assert grid.density_at([np.degrees(0.01)], [1.0]).tolist() == [3.0]


def test_read_errors_name_file_row_and_value(tmp_path):
    path = tmp_path / "grid.csv"
    path.write_text("latitude, longitude, density\n0, 0, 1\n0, 1, -4\n")
    with pytest.raises(ConfigError, match=r"grid\.csv'.*data row 2: density = -4e-06 people/m\^2"):
        read_population_grid(path)
    path.write_text("latitude, longitude, density\n0, 0, 1\n0, x, 4\n")
    with pytest.raises(ConfigError, match=r"grid\.csv'.*line 3"):
        read_population_grid(path)


def test_read_geojson(tmp_path):
    def feature(box, density):
        return {"type": "Feature", "geometry": shapely.geometry.mapping(box),
                "properties": {"density": density}}  # fmt: skip

    path = tmp_path / "grid.geojson"
    cells = [feature(shapely.box(0, 0, 1, 1), 200), feature(shapely.box(5, 5, 6, 7), 10)]
    path.write_text(json.dumps({"type": "FeatureCollection", "features": cells}))
    grid = read_population_grid(path)
    assert grid.density_at([0.5, 6.0, 3.0], [0.5, 5.5, 3.0]).tolist() == pytest.approx(
        [2e-4, 1e-5, 0.0]
    )
    cells[1]["properties"]["density"] = "many"
    path.write_text(json.dumps({"type": "FeatureCollection", "features": cells}))
    with pytest.raises(ConfigError, match=r"features\[1\]\.properties\.density = 'many'"):
        read_population_grid(path)


def _fake(population, impacts, probabilities=None):
    """A config and run with one failure time per entry of impacts ([(lat, lon)] per class)."""
    fragments = [
        types.SimpleNamespace(name=f"c{c}", count=c + 2, casualty_area=0.75 + c, stream=c)
        for c in range(len(impacts[0]))
    ]
    config = types.SimpleNamespace(
        name="t", population=population, fragments=fragments, confidence=0.9, bootstrap=200,
        probabilities=probabilities,
    )  # fmt: skip
    run = types.SimpleNamespace(
        failure_times=np.arange(len(impacts), dtype=float), seed=3,
        impact_geodetic=lambda f, c: impacts[f][c],
    )  # fmt: skip
    return config, run


def test_ec_on_a_uniform_grid_is_density_area_count_fraction_exactly():
    d = 2.0**-14  # people/m^2
    lat, lon, rho = _lattice(0.0, 0.0, 0.25, 9, 9, d)  # cells cover [-0.125, 2.125)^2 deg
    grid = PopulationGrid.regular(lat, lon, rho)
    rng = np.random.default_rng(0)
    impacts = [[tuple(rng.uniform(-1.0, 3.0, (2, n))) for n in (400, 37)] for _ in range(2)]
    p = np.array([0.01, 0.002])
    config, run = _fake(grid, impacts, p)
    result = expected_casualties_2d(config, run)
    totals = []
    for f, row in enumerate(result["failure_times"]):
        expected = 0.0
        for c, entry in enumerate(row["classes"]):
            la, lo = impacts[f][c]
            inside = np.count_nonzero((la >= -0.125) & (la < 2.125) & (lo >= -0.125) & (lo < 2.125))
            fragment = config.fragments[c]
            oracle = d * fragment.casualty_area * fragment.count * (inside / la.size)
            assert entry["ec"] == pytest.approx(oracle, rel=1e-15, abs=0.0)
            assert entry["outside_grid"] == la.size - inside and entry["hits"] == inside
            low, high = entry["ec_interval"]
            assert low <= entry["ec"] <= high
            expected += oracle
        assert row["ec"] == pytest.approx(expected, rel=1e-15)
        totals.append(expected)
    assert result["total"]["ec"] == pytest.approx(float(p @ totals), rel=1e-15)


def test_ec_is_zero_with_interval_zero_off_the_grid():
    grid = PopulationGrid.regular([0.0, 0.0], [0.0, 1.0], [1.0, 1.0])
    config, run = _fake(grid, [[(np.full(5, 40.0), np.full(5, 40.0))]])
    entry = expected_casualties_2d(config, run)["failure_times"][0]["classes"][0]
    assert entry["ec"] == 0.0 and entry["ec_interval"] == [0.0, 0.0] and entry["hits"] == 0


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("g.geojson", "{not json", "not JSON"),
        ("g.geojson", '{"type": "Feature"}', "expected a GeoJSON FeatureCollection"),
        ("g.geojson", '{"type": "FeatureCollection", "features": []}', "non-empty list"),
        ("g.geojson", '{"type": "FeatureCollection", "features": [{"properties": '
         '{"density": 1}, "geometry": {"type": "Point", "coordinates": [0, 0]}}]}',
         r"features\[0\]\.geometry\.type = 'Point'"),
        ("g.geojson", '{"type": "FeatureCollection", "features": [{"properties": '
         '{"density": 1}, "geometry": {"type": "Polygon", "coordinates": [[0, 0]]}}]}',
         r"features\[0\]\.geometry: not valid Polygon"),
        ("g.txt", "", "unknown suffix '.txt'"),
    ],
)  # fmt: skip
def test_read_refuses_malformed_files(tmp_path, name, text, message):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(ConfigError, match=message):
        read_population_grid(path)
