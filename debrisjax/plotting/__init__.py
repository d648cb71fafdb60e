"""Figures of simulated falls (planar and 6-DOF), calibrations, impact footprints and
safety-area envelopes (matplotlib, Agg canvas, no pyplot state), and the interactive,
self-contained footprint / safety-area map (folium, Leaflet inlined)."""

from ._animation import animate_flight as animate_flight
from ._calibration import plot_calibration_fit as plot_calibration_fit
from ._calibration import plot_calibration_residuals as plot_calibration_residuals
from ._calibration import write_calibration_figures as write_calibration_figures
from ._envelope import plot_envelope as plot_envelope
from ._flight import plot_flight as plot_flight
from ._footprint import plot_footprint as plot_footprint
from ._overlay import plot_overlay as plot_overlay
from ._overlay import plot_sweep as plot_sweep
from ._save import save_png as save_png
from ._sixdof import plot_sixdof_flight as plot_sixdof_flight
from ._tornado import plot_tornado as plot_tornado


def __getattr__(name: str):
    """`footprint_map` and `save_map` on first use: the map imports folium (0.4 s)."""
    if name in ("footprint_map", "save_map"):
        from . import _map

        return getattr(_map, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
