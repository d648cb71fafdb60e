"""The parts of a self-contained Leaflet page: a folium Map whose only asset, Leaflet 1.9.4
(vendored in `leaflet/`, BSD-2-Clause), is inlined in the page instead of linked from a CDN,
and the legend control."""

import base64
import html
import pathlib
import re

import folium
from branca.element import Element, MacroElement
from folium.template import Template

LEAFLET = pathlib.Path(__file__).parent / "leaflet"
"""leaflet.js, leaflet.css and the layer-control icons of Leaflet 1.9.4 (npm package dist/)."""


class OfflineMap(folium.Map):
    """A folium Map that links no asset: folium's jQuery, Bootstrap, Awesome Markers and
    glyphicons (for markers with icons, unused here) are dropped and Leaflet's JS and CSS are
    written into the page's head."""

    default_js = []
    default_css = []
    glyphicons_css = ""

    def render(self, **kwargs):
        header = self.get_root().header
        header.add_child(_Inline("style", _leaflet_css()), name="leaflet_css")
        header.add_child(_Inline("script", (LEAFLET / "leaflet.js").read_text()), name="leaflet")
        super().render(**kwargs)


class _Inline(Element):
    """A <style> or <script> element with its text, kept out of Jinja's hands."""

    _template = Template("<{{ this.tag }}>{{ this.text }}</{{ this.tag }}>")

    def __init__(self, tag: str, text: str):
        super().__init__()
        if f"</{tag}" in text:
            raise ValueError(f"an inlined <{tag}> may not contain '</{tag}'")
        self.tag, self.text = tag, text


def _leaflet_css() -> str:
    """leaflet.css with its layer-control icons as data URIs; the default marker icon's path
    (read by L.Icon.Default, which these maps do not use) is dropped."""
    css = (LEAFLET / "leaflet.css").read_text()

    def inline(match: re.Match) -> str:
        path = LEAFLET / match.group(1)
        if not path.exists():
            return "none"
        return "url(data:image/png;base64," + base64.b64encode(path.read_bytes()).decode() + ")"

    return re.sub(r"url\(images/([\w.-]+\.png)\)", inline, css)


class Legend(MacroElement):
    """A Leaflet control at the bottom left listing (label, CSS colour or background) entries,
    with an optional title and notes under them."""

    _template = Template(
        """{% macro script(this, kwargs) %}
        var {{ this.get_name() }} = L.control({position: "bottomleft"});
        {{ this.get_name() }}.onAdd = function () {
            var div = L.DomUtil.create("div", "debrisjax-legend");
            div.innerHTML = {{ this.html | tojson }};
            return div;
        };
        {{ this.get_name() }}.addTo({{ this._parent.get_name() }});
        {% endmacro %}"""
    )

    def __init__(self, entries: list[tuple[str, str]], title: str = "", notes: tuple = ()):
        super().__init__()
        rows = [
            f'<div><span style="display:inline-block;width:28px;height:10px;margin-right:6px;'
            f'background:{swatch}"></span>{html.escape(label)}</div>'
            for label, swatch in entries
        ]
        heading = [f"<b>{html.escape(title)}</b>"] if title else []
        small = [f"<div style='font-size:11px'>{html.escape(note)}</div>" for note in notes]
        self.html = (
            '<div style="background:rgba(255,255,255,0.9);padding:6px 8px;font:12px sans-serif;'
            'border-radius:4px;box-shadow:0 0 4px rgba(0,0,0,0.3)">'
            + "".join(heading + rows + small)
            + "</div>"
        )
