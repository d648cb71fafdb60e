"""Named bodies (`[body] preset = "NAME"` in a config): geometry, mass and aero with sources."""

from ._library import preset_body as preset_body
from ._library import preset_info as preset_info
from ._library import preset_names as preset_names
