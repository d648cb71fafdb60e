"""The NASA atmospheric check cases (NASA/TM-2015-218675) run with the 6-DOF model: their
set-ups, the TM's output columns in English units, the deviations from reference data
(docs/checkcases.md)."""

from ._cases import CASES as CASES
from ._cases import DURATION as DURATION
from ._cases import OUTPUT_STEP as OUTPUT_STEP
from ._cases import TOLERANCE as TOLERANCE
from ._cases import CheckCase as CheckCase
from ._cases import run_case as run_case
from ._tm_table import TM_COLUMNS as TM_COLUMNS
from ._tm_table import deviations as deviations
from ._tm_table import tm_table as tm_table
from ._units import FOOT as FOOT
from ._units import POUND_FORCE as POUND_FORCE
from ._units import SLUG as SLUG
