"""The NASA atmospheric check cases (NASA/TM-2015-218675) run with the 6-DOF model."""
