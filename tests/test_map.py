"""The interactive footprint map (plotting.footprint_map) in a real headless Chromium, driven by
Playwright: the page loads with no console or page error and fetches nothing but map tiles
(answered here with a blank PNG), and its screenshot shows every layer in its colour (pixels
that change when that layer is switched off in the layer control, so the legend's swatches
do not count). The antimeridian case checks that a polygon split at 180 deg is drawn in one
piece with the shape of the unsplit box. Chromium is Debian's (/usr/bin/chromium, installed by
.ci/run); without it the test fails unless DEBRISJAX_NO_BROWSER=1."""

import io
import os
import pathlib

import numpy as np
import pytest
import shapely
from PIL import Image

from debrisjax.plotting import footprint_map, save_map
from debrisjax.plotting._map import COLOURS, IMPACT_COLOURS, POPULATION_OPACITY, POPULATION_SCALE

CHROMIUM = pathlib.Path("/usr/bin/chromium")
ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
ORIGIN = "http://debrisjax.test"
"""The page is served from this made-up origin by page.route, so that every request the
page makes, relative ones included, passes through the test's router."""
TILES = "https://tile.openstreetmap.org/"
SIZE = {"width": 1000, "height": 760}


@pytest.fixture(scope="module")
def browser():
    if os.environ.get("DEBRISJAX_NO_BROWSER") == "1":
        pytest.skip("DEBRISJAX_NO_BROWSER=1")
    if not CHROMIUM.exists():
        pytest.fail(f"{CHROMIUM} is missing: .ci/run installs it (apt-get install chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.fail("playwright is missing: pip install '.[test]'")
    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        yield chromium
        chromium.close()


def _blank_png() -> bytes:
    buffer = io.BytesIO()
    Image.new("RGB", (256, 256), "white").save(buffer, "PNG")
    return buffer.getvalue()


class Page:
    """A map page open in Chromium, with what it asked the network for and what went wrong."""

    def __init__(self, browser, html: str):
        self.page = browser.new_page(viewport=SIZE)
        self.errors, self.requests, self.tiles = [], [], []
        self.page.on("console", lambda m: m.type == "error" and self.errors.append(m.text))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        tile = _blank_png()

        def route(request_route):
            url = request_route.request.url
            if url == f"{ORIGIN}/map.html":
                request_route.fulfill(body=html, content_type="text/html")
            elif url.startswith(TILES):
                self.tiles.append(url)
                request_route.fulfill(body=tile, content_type="image/png")
            else:
                self.requests.append(url)
                request_route.abort()

        self.page.route("**/*", route)
        self.page.goto(f"{ORIGIN}/map.html", wait_until="load")
        self.page.wait_for_timeout(300)  # tiles and the canvas draw after load

    def screenshot(self) -> np.ndarray:
        """(height, width, 3) int RGB of the viewport, the controls (legend, layer control,
        scale, attribution) painted black -1 so that they never match a colour."""
        image = np.asarray(Image.open(io.BytesIO(self.page.screenshot())).convert("RGB"), int)
        rects = self.page.evaluate(
            "[...document.querySelectorAll('.leaflet-control')].map(e => {"
            "const r = e.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]})"
        )
        for left, top, right, bottom in rects:
            image[int(top) : int(np.ceil(bottom)) + 1, int(left) : int(np.ceil(right)) + 1] = -1
        return image

    def toggle(self, name: str):
        """Click the layer control's checkbox of overlay `name`; return after two frames."""
        self.page.evaluate(
            """name => new Promise(done => {
                const labels = [...document.querySelectorAll('.leaflet-control-layers label')];
                labels.find(l => l.textContent.trim() === name).querySelector('input').click();
                requestAnimationFrame(() => requestAnimationFrame(done));
            })""",
            name,
        )


def _layer_pixels(full, hidden, colour: str, alpha: float, tolerance: int = 16) -> int:
    """How many pixels changed when the layer was hidden and show `colour` composited with
    opacity `alpha` over what is under them."""
    rgb = np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)])
    expected = alpha * rgb + (1.0 - alpha) * hidden
    changed = np.abs(full - hidden).max(axis=-1) > tolerance
    matches = np.abs(full - expected).max(axis=-1) <= tolerance
    return int(np.sum(changed & matches & (full >= 0).all(axis=-1)))


def _every_layer() -> dict:
    """Synthetic content near Kourou, each layer in its own place so that none hides
    another: 10^4 impacts in two classes, an ellipse, a contour (a MultiPolygon with a hole),
    a safety area, a ground track, 3 x 3 population cells and the site."""
    rng = np.random.default_rng(7)
    impacts = np.array([5.5, -52.4]) + 0.03 * rng.standard_normal((10_000, 2))
    ring = shapely.Point(-52.0, 5.5).buffer(0.15).exterior.coords
    contour = shapely.MultiPolygon(
        [shapely.Point(-52.6, 5.1).buffer(0.15).difference(shapely.Point(-52.6, 5.1).buffer(0.05))]
    )
    latitude, longitude = np.meshgrid([4.9, 5.0, 5.1], [-52.0, -51.9, -51.8])
    return dict(
        impacts=impacts,
        impact_labels=np.where(np.arange(10_000) % 2 == 0, "fragment", "stage"),
        ellipses=[("3 sigma", np.array(ring)[:, ::-1])],
        contours=[("99 %", contour)],
        safety_area=shapely.box(-52.9, 5.6, -52.7, 5.8),
        trajectory=np.array([[5.24, -52.77], [5.3, -52.6], [5.35, -52.45]]),
        population=(latitude.ravel(), longitude.ravel(), np.full(9, 250.0)),
        site=(5.24, -52.77),
        title="Synthetic footprint",
    )


LAYERS = [
    ("Impacts: fragment", IMPACT_COLOURS[0], 1.0),
    ("Impacts: stage", IMPACT_COLOURS[1], 1.0),
    ("Sigma ellipses", COLOURS["ellipses"], 1.0),
    ("Containment contours", COLOURS["contours"], 1.0),
    ("Safety area", COLOURS["safety_area"], 1.0),
    ("Launch ground track", COLOURS["trajectory"], 1.0),
    ("Launch site", COLOURS["site"], 1.0),
    ("Population density", POPULATION_SCALE[1], POPULATION_OPACITY),
]


def test_every_layer_loads_offline_and_shows(browser, tmp_path):
    path = save_map(footprint_map(**_every_layer()), tmp_path / "footprint.html")
    page = Page(browser, path.read_text())
    assert page.errors == []
    assert page.requests == []
    assert page.tiles, "the OpenStreetMap layer asked for no tile"
    full = page.screenshot()
    for name, colour, alpha in LAYERS:
        page.toggle(name)
        hidden = page.screenshot()
        page.toggle(name)
        assert _layer_pixels(full, hidden, colour, alpha) >= 20, name
    assert page.errors == []


def _across_the_antimeridian() -> list:
    """(footprint_map keywords, layer, expected width / height of its outline in pixels):
    a 2 x 1 deg box centred on 180 deg given as its two halves (2 cos(10.5 deg) across Web
    Mercator), and a circle of 0.3 deg given as a lat/lon ring with longitudes in
    [-180, 180) (cos(10.5 deg))."""
    halves = shapely.MultiPolygon(
        [shapely.box(179.0, 10.0, 180.0, 11.0), shapely.box(-180.0, 10.0, -179.0, 11.0)]
    )
    angle = np.linspace(0.0, 2.0 * np.pi, 200)
    longitude = (180.0 + 0.3 * np.cos(angle) + 180.0) % 360.0 - 180.0
    circle = np.column_stack([10.5 + 0.3 * np.sin(angle), longitude])
    ratio = np.cos(np.deg2rad(10.5))
    return [
        (dict(safety_area=halves, site=(10.5, 179.9)), "Safety area", 2.0 * ratio),
        (dict(ellipses=[("1 sigma", circle)], site=(10.5, -179.9)), "Sigma ellipses", ratio),
    ]


@pytest.mark.parametrize("keywords, layer, ratio", _across_the_antimeridian())
def test_geometry_across_the_antimeridian_is_drawn_in_one_piece(
    browser, tmp_path, keywords, layer, ratio
):
    fmap = footprint_map(**keywords, tiles=False)
    page = Page(browser, save_map(fmap, tmp_path / "antimeridian.html").read_text())
    assert page.errors == [] and page.requests == []
    full = page.screenshot()
    page.toggle(layer)
    rows, columns = np.nonzero(
        (np.abs(full - page.screenshot()).max(axis=-1) > 16) & (full >= 0).all(axis=-1)
    )
    width, height = np.ptp(columns) + 1, np.ptp(rows) + 1
    assert width / height == pytest.approx(ratio, rel=0.03)
    assert height > 200  # the view fits the geometry, not the whole world


def _polar_caps() -> list:
    """(footprint_map keywords, layer) of the cap north of 80 deg: as
    footprint.to_geodetic_geometry closes it (along 80 deg from -180 to 180, back along the
    pole), and as an (M, 2) lat/lon ring along 80 deg that crosses the antimeridian."""
    longitude = np.linspace(-180.0, 180.0, 73)
    closed = np.concatenate(
        [np.column_stack([longitude, np.full(73, 80.0)]), [[180, 90], [-180, 90]]]
    )
    ring = np.column_stack([np.full(73, 80.0), (longitude + 360.0) % 360.0 - 180.0])
    return [
        (dict(safety_area=shapely.Polygon(closed)), "Safety area"),
        (dict(ellipses=[("cap", ring)]), "Sigma ellipses"),
    ]


@pytest.mark.parametrize("keywords, layer", _polar_caps())
def test_a_cap_around_the_pole_is_drawn_as_a_band_across_the_world(
    browser, tmp_path, keywords, layer
):
    """Web Mercator draws the cap as a band from 80 deg to the top of the world (85.05 deg):
    its outline's top and bottom rows and its left and right columns are lines along the
    whole of the outline's box."""
    fmap = footprint_map(**keywords, tiles=False)
    page = Page(browser, save_map(fmap, tmp_path / "pole.html").read_text())
    assert page.errors == [] and page.requests == []
    full = page.screenshot()
    page.toggle(layer)
    outline = (np.abs(full - page.screenshot()).max(axis=-1) > 16) & (full >= 0).all(axis=-1)
    rows, columns = np.nonzero(outline)
    box = outline[rows.min() : rows.max() + 1, columns.min() : columns.max() + 1]
    assert box.shape[1] > 400 and box.shape[0] > 20
    for edge in (
        box[:3].any(axis=0),
        box[-3:].any(axis=0),
        box[:, :3].any(axis=1),
        box[:, -3:].any(axis=1),
    ):
        assert edge.mean() > 0.95


def test_the_page_links_no_asset():
    html = footprint_map(site=(0.0, 0.0)).get_root().render()
    assert "<script src=" not in html and "<link rel=" not in html
    assert "Leaflet 1.9.4" in html


def test_impacts_beyond_the_limit_are_subsampled_with_a_note():
    impacts = np.zeros((25_000, 2))
    html = footprint_map(impacts=impacts, tiles=False).get_root().render()
    assert "20000 of 25000 points shown" in html


class _Cells:
    """A population grid as safety.PopulationGrid shows itself to the map."""

    def cell_polygons(self):
        boxes = [shapely.box(x, 0.0, x + 0.1, 0.1) for x in (0.0, 0.1, 0.2, 0.3)]
        return list(zip(boxes, [1.0, 10.0, 10_000.0, 0.0], strict=True))


def test_population_cells_are_shaded_on_a_log_scale():
    """Densities 1, 10 and 10^4 people/km^2 sit at 0, 1/4 and 1 of the way from #c7e9c0 to
    #00441b: #c7e9c0, (199 - 199/4, 233 - 165/4, 192 - 165/4) rounded = #95c097, #00441b;
    the empty cell is left out."""
    html = footprint_map(population=_Cells(), tiles=False).get_root().render()
    assert all(f'"{c}"' in html for c in ("#c7e9c0", "#95c097", "#00441b"))
    assert '"10 people/km^2"' in html and '"0 people/km^2"' not in html
    assert "population: 1 to 1e+04 people/km^2" in html


def test_the_notebook_view_links_no_asset():
    html = footprint_map(site=(0.0, 0.0))._repr_html_()
    assert "Leaflet 1.9.4" in html and "src=&quot;http" not in html and "<script src=" not in html


@pytest.mark.parametrize(
    "keywords, message",
    [
        (dict(impacts=np.zeros((3, 3))), "impacts must be an \\(M, 2\\)"),
        (dict(trajectory=[[95.0, 0.0], [0.0, 0.0]]), "trajectory: latitude must lie"),
        (dict(safety_area=shapely.Point(0, 0)), "safety_area.*got a Point"),
        (dict(population=([0.0, 1.0], [0.0, 1.0], [-1.0, 2.0])), "density must be >= 0"),
        (dict(impacts=np.zeros((2, 2)), impact_labels=["a"]), "impact_labels must be \\(2,\\)"),
        ({}, "at least one layer"),
    ],
)
def test_bad_input_is_refused(keywords, message):
    with pytest.raises(ValueError, match=message):
        footprint_map(**keywords)
