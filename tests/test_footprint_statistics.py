"""Footprint statistics, kernel densities, geodetic export and figure against independent oracles:
Gaussian theory (scipy.stats), scipy's KDE, published geodesics and numerical meridian arcs."""

import json
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from matplotlib.figure import Figure
from scipy import integrate, special, stats

from debrisjax import footprint as fp
from debrisjax import io as dio
from debrisjax.footprint import _density
from debrisjax.plotting import plot_footprint

MEAN = np.array([25e3, -800.0])  # m
COV = np.array([[4e6, 1.2e6], [1.2e6, 1e6]])  # m^2: sigma 2 km x 1 km, correlation 0.6
N = 20_000
SITE = fp.LaunchSite(latitude=45.0, longitude=10.0, azimuth=60.0)
KML = "{http://www.opengis.net/kml/2.2}"


@pytest.fixture(scope="module")
def points():
    p = np.random.default_rng(2024).multivariate_normal(MEAN, COV, N)
    return p[:, 0], p[:, 1]


@pytest.fixture(scope="module")
def statistics(points):
    return fp.footprint_statistics(*points, n_bootstrap=400, seed=1)


@pytest.fixture(scope="module")
def grid(points):
    return fp.impact_grid(*points, bins=120)


@pytest.fixture(scope="module")
def planar():
    x = np.random.default_rng(7).normal(12e3, 1.5e3, N)
    return x, fp.footprint_statistics(x, n_bootstrap=200), fp.impact_grid(x, bins=150)


def _binomial_bounds(p, n=N):
    """The binomial 99.9 % interval of a sample fraction with success probability p."""
    return np.array(stats.binom.interval(0.999, n, p)) / n


def test_mean_and_covariance_converge(statistics):
    assert statistics.n == N and statistics.dimension == 2
    mean_se = np.sqrt(np.diag(COV) / N)
    assert np.all(np.abs(statistics.mean - MEAN) < 4 * mean_se)
    variance = np.diag(COV)
    cov_se = np.sqrt((COV**2 + np.outer(variance, variance)) / N)  # Gaussian sample covariance
    assert np.all(np.abs(statistics.covariance - COV) < 4 * cov_se)


@pytest.mark.parametrize("k", [1, 2, 3])
def test_sigma_ellipse_holds_chi2_share(statistics, k):
    ellipse = statistics.ellipses[k - 1]
    assert ellipse.sigma == k
    assert ellipse.probability == pytest.approx(stats.chi2.cdf(k**2, 2), abs=1e-12)
    low, high = _binomial_bounds(ellipse.probability)
    assert low <= ellipse.fraction <= high, (ellipse.fraction, low, high)
    values, vectors = np.linalg.eigh(COV)
    assert ellipse.semi_major == pytest.approx(k * math.sqrt(values[1]), rel=0.02)
    assert ellipse.semi_minor == pytest.approx(k * math.sqrt(values[0]), rel=0.02)
    true_angle = math.degrees(math.atan2(vectors[1, 1], vectors[0, 1])) % 180
    assert ellipse.orientation % 180 == pytest.approx(true_angle, abs=1.0)
    ring = ellipse.boundary
    assert np.array_equal(ring[0], ring[-1])
    d = ring - statistics.mean
    mahalanobis = np.einsum("ni,ij,nj->n", d, np.linalg.inv(statistics.covariance), d)
    np.testing.assert_allclose(mahalanobis, k**2, rtol=1e-9)
    assert np.sum(d[:-1, 0] * d[1:, 1] - d[1:, 0] * d[:-1, 1]) > 0  # counterclockwise
    e = ellipse.extents  # the ring's vertices touch its bounding box to within 1 - cos(2.5 deg)
    box = np.array([e.x_min, e.x_max, e.y_min, e.y_max])
    ring_box = np.array([ring[:, 0].min(), ring[:, 0].max(), ring[:, 1].min(), ring[:, 1].max()])
    half = k * np.sqrt(np.diag(statistics.covariance)).repeat(2)
    assert np.all(np.abs(ring_box - box) <= (1 - math.cos(math.radians(2.5))) * half)


def test_three_sigma_extents_and_bootstrap_intervals(statistics):
    true = {"x_min": 19e3, "x_max": 31e3, "y_min": -3800.0, "y_max": 2200.0}  # mean -/+ 3 sigma
    assert statistics.extents == statistics.ellipses[2].extents
    for name, value in true.items():
        low = getattr(statistics.extents_low, name)
        high = getattr(statistics.extents_high, name)
        assert low < getattr(statistics.extents, name) < high
        assert low <= value <= high, (name, low, value, high)
    document = json.loads(json.dumps(statistics.to_dict()))
    assert document["bootstrap"]["extents_3sigma_ci_m"]["x_max"] == [
        statistics.extents_low.x_max,
        statistics.extents_high.x_max,
    ]
    assert len(document["ellipses"]) == 3 and document["n_samples"] == N


def test_bootstrap_interval_coverage():
    """Over 400 independent Gaussian footprints of 300 impacts, each 95 % percentile interval
    covers the true 3-sigma extent in 87-99 % of them (percentile bootstrap of a standard
    deviation under-covers a little at this N: about 93 % measured)."""
    rng = np.random.default_rng(11)
    true = np.array([1.0 - 3.0, 1.0 + 3.0, -6.0, 6.0])
    hits = np.zeros(4)
    for seed in range(400):
        s = fp.footprint_statistics(
            rng.normal(1, 1, 300), rng.normal(0, 2, 300), n_bootstrap=200, seed=seed
        )
        low = np.array(list(s.extents_low.to_dict().values()))
        high = np.array(list(s.extents_high.to_dict().values()))
        hits += (low <= true) & (true <= high)
    assert np.all((0.87 <= hits / 400) & (hits / 400 <= 0.99)), hits / 400


@pytest.mark.parametrize("p", [0.5, 0.97, 0.99])
def test_containment_contours_match_gaussian_hdr(grid, p):
    """The Gaussian's HDR holding p is its Mahalanobis ellipse r^2 = -2 ln(1 - p), of area
    pi r^2 sqrt(det C) and density level (1 - p) / (2 pi sqrt(det C)). The KDE's region keeps that
    area to first order in the bandwidth (within 4 %). Its level, a tail quantile of smoothed
    densities, is raised by the smoothing: -1 %, +19 %, +40 % measured at p = 0.5, 0.97, 0.99
    (scipy's full-covariance KDE: 0 %, +26 %, +60 %), so it is held to [0.9, 1.5] x analytic."""
    (contour,) = fp.containment_contours(grid, levels=(p,))
    root_det = math.sqrt(np.linalg.det(COV))
    assert contour.area == pytest.approx(-2 * math.pi * math.log1p(-p) * root_det, rel=0.04)
    assert 0.9 <= contour.level / ((1 - p) / (2 * math.pi * root_det)) <= 1.5
    assert abs(contour.fraction - p) <= 2 / N
    assert abs(contour.kde_mass - p) < 0.03  # the smoothing moves mass out of the region
    assert len(contour.lines) == 1 and np.array_equal(contour.lines[0][0], contour.lines[0][-1])


def test_kde_matches_scipy_and_brute_force():
    """On points symmetric in y (zero sample correlation) scipy's full-covariance KDE has our
    diagonal bandwidth; the cell probabilities equal a direct sum of normal CDF differences."""
    rng = np.random.default_rng(3)
    x, y = rng.normal(0, 300, 250), rng.normal(0, 100, 250)
    x, y = np.concatenate([x, x]), np.concatenate([y, -y])
    g = fp.impact_grid(x, y, bins=(30, 20))
    kde = stats.gaussian_kde(np.stack([x, y]))
    np.testing.assert_allclose(g.bandwidth, np.sqrt(np.diag(kde.covariance)), rtol=1e-12)
    px = np.diff(special.ndtr((g.x_edges[None] - x[:, None]) / g.bandwidth[0]), axis=1)
    py = np.diff(special.ndtr((g.y_edges[None] - y[:, None]) / g.bandwidth[1]), axis=1)
    np.testing.assert_allclose(g.kde_probability, py.T @ px / x.size, atol=1e-15)
    centre = (g.x_centres[14], g.y_centres[9])
    assert g.density[9, 14] == pytest.approx(kde(centre)[0], rel=0.01)  # cell mean ~ point value
    assert g.kde_probability.sum() == pytest.approx(1.0, abs=1e-6)


def test_probability_grids_sum_to_one(grid, points):
    assert grid.kde_probability.sum() == pytest.approx(1.0, abs=1e-3)
    assert grid.histogram_probability.sum() == 1.0
    assert grid.kde_probability.shape == grid.histogram_probability.shape == (120, 120)
    half = fp.impact_grid(*points, bins=40, extent=(25e3, 40e3, -5e3, 5e3))
    assert 0.4 < half.kde_probability.sum() < 0.6 and 0.4 < half.histogram_probability.sum() < 0.6
    np.testing.assert_allclose(grid.density * grid.cell_area, grid.kde_probability)


def test_grid_is_chunked_and_chunk_independent(points, monkeypatch):
    """Each chunk's arrays hold at most `_CHUNK` (2^21) values, 16 MiB: memory grows as N + cells,
    not N x cells (1e5 samples on 200 x 200 cells: 35 MiB peak by tracemalloc), and the result
    does not depend on the chunk size."""
    shapes = []
    cell_masses = _density._cell_masses

    def spy(centres, h, edges):
        shapes.append((centres.size, edges.size))
        return cell_masses(centres, h, edges)

    monkeypatch.setattr(_density, "_cell_masses", spy)
    reference = fp.impact_grid(*points, bins=100)
    assert len(shapes) == 4 and sum(c for c, _ in shapes) == 2 * N
    assert max(c * (2 * e) for c, e in shapes) <= _density._CHUNK
    monkeypatch.setattr(_density, "_CHUNK", 2**18)  # 16 chunks
    chunked = fp.impact_grid(*points, bins=100)
    np.testing.assert_allclose(chunked.kde_probability, reference.kde_probability, atol=1e-17)


def _dms(degrees, minutes, seconds):
    return math.copysign(abs(degrees) + minutes / 60 + seconds / 3600, degrees)


def test_vincenty_direct_flinders_peak_to_buninyong():
    """Geoscience Australia's worked example of Vincenty's direct formula (GRS80; WGS84 differs
    by < 1 mm here)."""
    lat, lon, azimuth = fp.vincenty_direct(
        _dms(-37, 57, 3.72030), _dms(144, 25, 29.52440), _dms(306, 52, 5.37), 54972.271
    )
    assert abs(lat - _dms(-37, 39, 10.15610)) < 1e-7
    assert abs(lon - _dms(143, 55, 35.38390)) < 1e-7
    assert abs(azimuth % 360 - (_dms(127, 10, 25.07) + 180) % 360) < 1e-5


def test_vincenty_direct_meridian_and_equator():
    a, f = fp._geodetic.WGS84_A, fp._geodetic.WGS84_F
    e2 = f * (2 - f)
    meridian = integrate.quad(
        lambda p: a * (1 - e2) / (1 - e2 * math.sin(p) ** 2) ** 1.5, 0, math.radians(1)
    )[0]
    assert meridian == pytest.approx(110_574.4, abs=0.1)
    lat, lon, _ = fp.vincenty_direct(0.0, 0.0, 0.0, [meridian, 111.2e3])
    assert abs(lat[0] - 1.0) < 1e-9 and abs(lat[1] - 1.0057) < 1e-4
    np.testing.assert_allclose(lon, 0.0, atol=1e-12)
    lat, lon, azimuth = fp.vincenty_direct(0.0, 179.5, 90.0, 1e5)  # along the equator, wrapped
    assert abs(lat) < 1e-12 and azimuth == pytest.approx(90.0)
    assert lon == pytest.approx(179.5 + math.degrees(1e5 / a) - 360.0, abs=1e-9)


def test_local_frame_is_downrange_and_left():
    site = fp.LaunchSite(latitude=0.0, longitude=0.0, azimuth=90.0)  # firing east
    lat, lon = fp.local_to_geodetic(site, [1e5, 0.0, 0.0], [0.0, 1e5, -1e5])
    north = fp.vincenty_direct(0.0, 0.0, 0.0, 1e5)[0]
    np.testing.assert_allclose(lat, [0.0, north, -north], atol=1e-12)
    assert lon[0] > 0.89 and abs(lon[1]) < 1e-12


def test_geojson_is_valid_lon_lat_with_closed_rings(tmp_path, statistics, grid, points):
    contours = fp.containment_contours(grid)
    path = dio.write_geojson(
        tmp_path / "footprint.geojson",
        SITE,
        statistics=statistics,
        contours=contours,
        x=points[0],
        y=points[1],
    )
    assert [p.name for p in tmp_path.iterdir()] == ["footprint.geojson"]  # no temporary left
    document = json.loads(path.read_text())
    assert document["type"] == "FeatureCollection"
    kinds = [f["geometry"]["type"] for f in document["features"]]
    assert kinds == ["MultiPoint", "Point"] + ["Polygon"] * 5
    assert [f["properties"]["kind"] for f in document["features"]] == [
        "impacts",
        "mean",
        *["sigma_ellipse"] * 3,
        *["containment_contour"] * 2,
    ]
    impacts = np.array(document["features"][0]["geometry"]["coordinates"])
    assert impacts.shape == (N, 2)
    lat, lon = fp.local_to_geodetic(SITE, *points)
    np.testing.assert_allclose(impacts, np.stack([lon, lat], 1), atol=1e-9)  # [lon, lat]
    assert np.all(
        (10 < impacts[:, 0]) & (impacts[:, 0] < 11) & (45 < impacts[:, 1]) & (impacts[:, 1] < 46)
    )
    for feature in document["features"][2:]:
        (ring,) = np.array(feature["geometry"]["coordinates"])
        assert ring.shape[0] >= 4 and np.array_equal(ring[0], ring[-1])
        assert np.sum(ring[:-1, 0] * ring[1:, 1] - ring[1:, 0] * ring[:-1, 1]) > 0  # RFC 7946
    assert document["features"][4]["properties"]["sigma"] == 3.0


def test_kml_parses_with_placemarks(tmp_path, statistics, grid):
    contours = fp.containment_contours(grid, levels=(0.99,))
    path = dio.write_kml(
        tmp_path / "footprint.kml",
        SITE,
        statistics=statistics,
        contours=contours,
        x=MEAN[0] + np.array([0.0, 1e3]),
        y=[MEAN[1], MEAN[1]],
    )
    root = ET.parse(path).getroot()
    assert root.tag == f"{KML}kml"
    placemarks = root.findall(f"{KML}Document/{KML}Placemark")
    names = [p.findtext(f"{KML}name") for p in placemarks]
    assert names == [
        "impacts",
        "mean impact point",
        "1-sigma ellipse",
        "2-sigma ellipse",
        "3-sigma ellipse",
        "99 % containment contour",
    ]
    assert len(placemarks[0].findall(f".//{KML}Point")) == 2
    for placemark in placemarks[2:]:
        text = placemark.find(f".//{KML}LinearRing/{KML}coordinates").text.split()
        assert text[0] == text[-1] and len(text) >= 4
        lon, lat, _ = map(float, text[0].split(","))
        assert 10 < lon < 11 and 45 < lat < 46


def test_planar_footprint(planar, tmp_path):
    x, s, g = planar
    assert s.dimension == 1 and s.covariance[1, 1] == 0 and s.extents.y_min == s.extents.y_max == 0
    for k, ellipse in enumerate(s.ellipses, start=1):
        assert ellipse.probability == pytest.approx(
            stats.norm.cdf(k) - stats.norm.cdf(-k), abs=1e-12
        )
        low, high = _binomial_bounds(ellipse.probability)
        assert low <= ellipse.fraction <= high
        assert ellipse.semi_minor == 0 and ellipse.boundary.shape == (2, 2)
        np.testing.assert_allclose(
            ellipse.boundary[:, 0], s.mean[0] + np.array([-k, k]) * x.std(ddof=1)
        )
    assert s.extents_low.x_max < s.extents.x_max < s.extents_high.x_max
    assert s.extents_low.y_min == s.extents_high.y_max == 0
    json.dumps(s.to_dict())
    assert g.dimension == 1 and g.kde_probability.shape == (1, 150)
    assert g.kde_probability.sum() == pytest.approx(1.0, abs=1e-3)
    assert g.bandwidth[0] == pytest.approx(math.sqrt(stats.gaussian_kde(x).covariance[0, 0]))
    (contour,) = fp.containment_contours(g, levels=(0.95,))
    ((lo, _), (hi, _)) = contour.lines[0]
    np.testing.assert_allclose([lo, hi], 12e3 + np.array([-1, 1]) * 1.96 * 1.5e3, rtol=0.03)
    assert abs(contour.fraction - 0.95) <= 2 / N and len(contour.lines) == 1
    kinds = [
        f["geometry"]["type"]
        for f in dio.to_geojson(SITE, statistics=s, contours=(contour,))["features"]
    ]
    assert kinds == ["Point"] + ["LineString"] * 4
    figure = plot_footprint(s, x, contours=(contour,))
    figure.savefig(tmp_path / "planar.png")
    assert (tmp_path / "planar.png").read_bytes()[:4] == b"\x89PNG"


def test_coincident_points_do_not_crash():
    s = fp.footprint_statistics(np.full(5, 3.0), np.full(5, 1.0), n_bootstrap=10)
    assert s.dimension == 0 and all(e.fraction == 1.0 and e.semi_major == 0 for e in s.ellipses)
    with pytest.raises(ValueError, match="x has no spread"):
        fp.impact_grid(np.full(5, 3.0))


def test_plot_footprint(tmp_path, statistics, grid, points):
    figure = plot_footprint(
        statistics, *points, contours=fp.containment_contours(grid), max_points=5000
    )
    assert isinstance(figure, Figure)
    (ax,) = figure.axes
    assert ax.collections[0].get_offsets().shape == (5000, 2)
    assert ax.get_xlabel() == "downrange x [km]" and "[km]" in ax.get_ylabel()
    figure.savefig(tmp_path / "footprint.png")
    assert (tmp_path / "footprint.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: fp.footprint_statistics([]), "x holds 0 impact points"),
        (
            lambda: fp.footprint_statistics([1.0, np.nan]),
            r"x\[1\] = nan m is not valid: must be finite",
        ),
        (lambda: fp.footprint_statistics([1.0, 2.0], [1.0]), "y has shape"),
        (lambda: fp.footprint_statistics(np.ones((2, 2))), "x has shape"),
        (lambda: fp.footprint_statistics([1.0, 2.0], level=1.0), r"level = 1.0 .*\(0, 1\)"),
        (lambda: fp.footprint_statistics([1.0, 2.0], sigmas=(-1.0,)), "sigmas"),
        (lambda: fp.footprint_statistics([1.0, 2.0], n_bootstrap=0), "n_bootstrap = 0"),
        (lambda: fp.impact_grid([1.0, 2.0], bins=1), r"bins\[0\] = 1"),
        (lambda: fp.impact_grid([1.0, 2.0], [0.0, 1.0], extent=(1, 0, 0, 1)), "extent"),
        (
            lambda: fp.containment_contours(fp.impact_grid([1.0, 2.0]), levels=(0.5, 1.5)),
            r"levels = \[0.5 1.5\] .*\(0, 1\)",
        ),
        (lambda: fp.LaunchSite(95.0, 0.0, 0.0), r"site.latitude = 95.0 deg .*\(-90, 90\)"),
        (lambda: fp.local_to_geodetic(SITE, [np.inf]), r"x\[0\] = inf"),
    ],
)
def test_invalid_input_is_refused(call, message):
    with pytest.raises(ValueError, match=message):
        call()
