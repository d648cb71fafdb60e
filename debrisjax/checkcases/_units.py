"""The English units of NASA/TM-2015-218675, exactly."""

FOOT = 0.3048
"""[m] (international foot)."""
SLUG = 14.59390294
"""[kg] (the TM's value; 1 lbf = 1 slug ft/s^2)."""
POUND_FORCE = SLUG * FOOT
"""[N]."""
RANKINE = 5.0 / 9.0
"""[K]."""
DEGREE = 3.141592653589793 / 180.0
"""[rad]."""
