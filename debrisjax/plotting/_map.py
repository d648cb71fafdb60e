"""The interactive footprint / safety-area map: impacts, sigma ellipses, containment contours,
the safety-area polygon, the launch ground track, the population grid and the site on one
self-contained Leaflet page (every asset inlined: it works offline), each a toggleable layer
with its own colour, a legend and a scale bar."""

import dataclasses
import html
import pathlib

import folium
import numpy as np

from ._map_geometry import (
    central_longitude,
    latlon_array,
    polygon_rings,
    population_cells,
    wrap_path,
    wrap_points,
    wrap_ring,
)
from ._map_page import Legend, OfflineMap

COLOURS = {
    "ellipses": "#1f77b4",
    "contours": "#ff7f0e",
    "safety_area": "#9467bd",
    "trajectory": "#17becf",
    "site": "#000000",
}
"""Line colour of each layer."""
IMPACT_COLOURS = ("#d62728", "#e377c2", "#bcbd22", "#8c564b", "#7f7f7f")
"""Colours of the impact points, one per status/class label (cycled)."""
POPULATION_SCALE = ("#c7e9c0", "#00441b")
"""Colours of the least and most densely populated cells (log scale in between)."""
POPULATION_OPACITY = 0.5
"""Fill opacity of the population cells (the layers under them show through)."""
DIGITS = 6
"""Decimals kept of a coordinate in degrees (1e-6 deg is 0.11 m of latitude)."""
MAX_POINTS = 20_000
"""Impact points drawn at most (a seeded random subset beyond; the legend says so)."""


def footprint_map(
    *,
    impacts=None,
    impact_labels=None,
    ellipses=(),
    contours=(),
    safety_area=None,
    trajectory=None,
    population=None,
    site=None,
    title: str = "",
    tiles: bool = True,
) -> folium.Map:
    """A Leaflet map (folium) of a footprint or safety area; `save_map` writes it.

    Arguments (all keyword-only and optional; degrees everywhere):
        impacts: (N, 2) latitude, longitude of the impact points, drawn on a canvas
            (`MAX_POINTS` at most); impact_labels: (N,) status/class labels, one layer each.
        ellipses, contours: lists of (name, geometry): a shapely Polygon/MultiPolygon in
            lon/lat, or an (M, 2) latitude, longitude ring.
        safety_area: a shapely Polygon/MultiPolygon in lon/lat.
        trajectory: (M, 2) latitude, longitude of the launch ground track.
        population: an object with `cell_polygons()` (list of (shapely polygon lon/lat, density
            people/km^2)), or (latitude (k,), longitude (k,), density (k,) [people/km^2][, dlat,
            dlon]) of a regular grid's cell centres; cells shaded by density (log scale).
        site: (latitude, longitude) of the launch site.
        title: the legend's heading and the page's title.
        tiles: an OpenStreetMap tile layer (fetched when online; offline the layers show on
            a plain background).

    Longitudes are moved by whole turns next to the content's circular-mean longitude, so
    that geometry split at the antimeridian is drawn in one piece. The view fits the
    content (the population grid only when there is nothing else)."""
    footprint = [
        *_impact_layers(impacts, impact_labels),
        *_area_layers(ellipses, contours, safety_area),
        *_line_layers(trajectory, site),
    ]
    cells = [_population_layer(population)] if population is not None else []
    if not footprint + cells:
        raise ValueError("footprint_map needs at least one layer; got none")
    center = central_longitude(np.concatenate([g.lonlat()[:, 0] for g in footprint or cells]))
    layers = [layer.wrapped(center) for layer in cells + footprint]
    fmap = OfflineMap(tiles=None, prefer_canvas=True, control_scale=True)
    if tiles:
        folium.TileLayer("OpenStreetMap", name="OpenStreetMap").add_to(fmap)
    for layer in layers:
        _draw(layer).add_to(fmap)
    folium.LayerControl(collapsed=False).add_to(fmap)
    notes = tuple(layer.note for layer in layers if layer.note)
    Legend([(g.name, g.swatch) for g in layers], title, notes).add_to(fmap)
    shown = np.concatenate([g.lonlat() for g in layers[len(cells) :] or layers])
    fmap.fit_bounds(_positions(np.array([shown.min(axis=0), shown.max(axis=0)])[:, ::-1]))
    if title:
        fmap.get_root().title = html.escape(title)
    return fmap


def save_map(fmap: folium.Map, path) -> pathlib.Path:
    """Write `fmap` as one self-contained HTML file at `path`; the path."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(fmap.get_root().render(), encoding="utf-8")
    return path


@dataclasses.dataclass(frozen=True)
class _Layer:
    """One overlay: points, a path or polygons (lon/lat rings), in one colour; population
    cells carry their own fill colours."""

    name: str
    colour: str
    points: np.ndarray | None = None
    """(N, 2) latitude, longitude [deg]."""
    path: np.ndarray | None = None
    """(M, 2) latitude, longitude [deg]."""
    polygons: tuple = ()
    """(tooltip, parts, fill colour) each; a part is a list of (n, 2) lon/lat [deg] rings,
    exterior first."""
    radius: float = 3.0
    """Radius of a point [px]."""
    weight: float = 2.0
    """Width of the lines [px]."""
    fill_opacity: float = 0.08
    swatch: str = ""
    """The legend's CSS background (the colour unless given)."""
    note: str = ""
    """A line under the legend."""

    def __post_init__(self):
        if not self.swatch:
            object.__setattr__(self, "swatch", self.colour)

    def lonlat(self) -> np.ndarray:
        """(k, 2) longitude, latitude [deg] of every vertex."""
        arrays = [a[:, ::-1] for a in (self.points, self.path) if a is not None]
        rings = [r for _, parts, _ in self.polygons for part in parts for r in part]
        return np.concatenate(arrays + rings)

    def wrapped(self, center: float) -> "_Layer":
        """This layer with its longitudes moved next to `center` (points one by one, the
        path and each ring as a whole: `wrap_points`, `wrap_path`, `wrap_ring`)."""

        def moved(latlon, wrap):
            return None if latlon is None else np.column_stack([latlon[:, 0], wrap(latlon[:, 1])])

        polygons = tuple(
            (label, [[wrap_ring(r, center) for r in part] for part in parts], fill)
            for label, parts, fill in self.polygons
        )
        return dataclasses.replace(
            self,
            points=moved(self.points, lambda lon: wrap_points(lon, center)),
            path=moved(self.path, lambda lon: wrap_path(lon, center)),
            polygons=polygons,
        )


def _impact_layers(impacts, labels) -> list[_Layer]:
    """One points layer per impact label (one layer when there are no labels)."""
    if impacts is None:
        return []
    points = latlon_array(impacts, "impacts")
    labels = np.full(len(points), "") if labels is None else np.asarray(labels).astype(str)
    if labels.shape != (len(points),):
        raise ValueError(
            f"impact_labels must be ({len(points)},), one per impact; got shape {labels.shape}"
        )
    rng = np.random.default_rng(0)
    layers = []
    for k, label in enumerate(np.unique(labels)):
        chosen = points[labels == label]
        name = f"Impacts: {label}" if label else "Impacts"
        note = ""
        if len(chosen) > MAX_POINTS:
            note = f"{name}: {MAX_POINTS} of {len(chosen)} points shown (random subset)"
            chosen = chosen[np.sort(rng.choice(len(chosen), MAX_POINTS, replace=False))]
        colour = IMPACT_COLOURS[k % len(IMPACT_COLOURS)]
        layers.append(_Layer(name, colour, points=chosen, note=note))
    return layers


def _area_layers(ellipses, contours, safety_area) -> list[_Layer]:
    """The ellipses, the contours and the safety area, one polygons layer each."""
    groups = [
        ("Sigma ellipses", "ellipses", ellipses),
        ("Containment contours", "contours", contours),
    ]
    if safety_area is not None:
        groups.append(("Safety area", "safety_area", [("safety area", safety_area)]))
    layers = []
    for name, key, items in groups:
        polygons = tuple(
            (str(label), polygon_rings(geometry, f"{key}[{label!r}]"), COLOURS[key])
            for label, geometry in items
        )
        if polygons:
            layers.append(_Layer(name, COLOURS[key], polygons=polygons))
    return layers


def _line_layers(trajectory, site) -> list[_Layer]:
    """The ground track (a path) and the site (one point)."""
    layers = []
    if trajectory is not None:
        path = latlon_array(trajectory, "trajectory")
        layers.append(_Layer("Launch ground track", COLOURS["trajectory"], path=path))
    if site is not None:
        point = latlon_array(np.reshape(np.asarray(site, float), (1, -1)), "site")
        layers.append(_Layer("Launch site", COLOURS["site"], points=point, radius=6.0))
    return layers


def _population_layer(population) -> _Layer:
    """The populated cells, filled by log density from POPULATION_SCALE's first colour
    (least dense) to its second."""
    cells = population_cells(population)
    if not cells:
        raise ValueError("population has no cell of positive density")
    density = np.array([d for _, d in cells])
    low, high = np.log10(density.min()), np.log10(density.max())
    share = (np.log10(density) - low) / (high - low) if high > low else np.ones(len(cells))
    polygons = tuple(
        (f"{d:.4g} people/km^2", parts, _blend(*POPULATION_SCALE, t))
        for (parts, d), t in zip(cells, share, strict=True)
    )
    return _Layer(
        "Population density",
        POPULATION_SCALE[1],
        polygons=polygons,
        weight=0.0,
        fill_opacity=POPULATION_OPACITY,
        swatch=f"linear-gradient(to right, {POPULATION_SCALE[0]}, {POPULATION_SCALE[1]})",
        note=f"population: {_span(density)} people/km^2 (log colour scale)",
    )


def _span(values: np.ndarray) -> str:
    """ "low to high" of `values`, or the one value."""
    low, high = f"{values.min():.3g}", f"{values.max():.3g}"
    return low if low == high else f"{low} to {high}"


def _blend(low: str, high: str, share: float) -> str:
    """The colour `share` (0 to 1) of the way from `low` to `high` (#rrggbb)."""
    a, b = (np.array([int(c[i : i + 2], 16) for i in (1, 3, 5)]) for c in (low, high))
    return "#" + "".join(f"{round(v):02x}" for v in a + share * (b - a))


def _draw(layer: _Layer) -> folium.FeatureGroup:
    """`layer` as a folium overlay: canvas circle markers, a polyline or GeoJSON polygons."""
    group = folium.FeatureGroup(name=layer.name)
    if layer.points is not None:
        points = {"type": "MultiPoint", "coordinates": _positions(layer.points[:, ::-1])}
        marker = folium.CircleMarker(
            radius=layer.radius, color=layer.colour, weight=0, fill=True, fill_opacity=1.0
        )
        folium.GeoJson(points, marker=marker, name=layer.name).add_to(group)
    if layer.path is not None:
        folium.PolyLine(_positions(layer.path), color=layer.colour, weight=3).add_to(group)
    if layer.polygons:
        _polygons_geojson(layer).add_to(group)
    return group


def _polygons_geojson(layer: _Layer) -> folium.GeoJson:
    """A layer's polygons as one GeoJSON FeatureCollection, a tooltip on each."""
    features = [
        {
            "type": "Feature",
            "properties": {"name": label, "fill": fill},
            "geometry": {
                "type": "MultiPolygon",
                "coordinates": [[_positions(r) for r in part] for part in parts],
            },
        }
        for label, parts, fill in layer.polygons
    ]

    def style(feature):
        return {
            "color": layer.colour,
            "weight": layer.weight,
            "fillColor": feature["properties"]["fill"],
            "fillOpacity": layer.fill_opacity,
        }

    return folium.GeoJson(
        {"type": "FeatureCollection", "features": features},
        style_function=style,
        tooltip=folium.GeoJsonTooltip(fields=["name"], labels=False),
        name=layer.name,
    )


def _positions(array: np.ndarray) -> list:
    """An (n, 2) array as rounded nested lists (GeoJSON positions or Leaflet lat/lngs)."""
    return np.round(array, DIGITS).tolist()
