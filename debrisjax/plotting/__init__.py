"""Figures of simulated falls (matplotlib, Agg canvas, no pyplot state)."""

from ._animation import animate_flight as animate_flight
from ._flight import plot_flight as plot_flight
from ._overlay import plot_overlay as plot_overlay
from ._overlay import plot_sweep as plot_sweep
from ._tornado import plot_tornado as plot_tornado
