"""Physical constants (SI). Sources: US Standard Atmosphere 1976 (NOAA-S/T 76-1562)."""

G0 = 9.80665
"""Standard gravity [m/s^2]."""

EARTH_RADIUS = 6356766.0
"""Effective Earth radius r0 of USSA76, also used by inverse-square gravity [m]."""
