"""Figures of simulated falls (matplotlib, Agg canvas)."""

from ._flight import plot_flight as plot_flight
