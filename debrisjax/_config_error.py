"""The one exception of the configuration layer, and the helpers that raise it: shared by the
scenario layer (parameter keys), the presets and `debrisjax.io` (which exports it)."""

import contextlib
import difflib
import re

_KEY_AT_START = re.compile(r"([A-Za-z_]\w*(?:\.\w+)+)\b")
"""A key path (e.g. `body.aero.CD0`) at the start of a core error message."""


class ConfigError(ValueError):
    """A configuration value that cannot be used.

    The message names the full key path (e.g. ``body.aero.CD0``), the value given and what is
    allowed; `key` holds that key path (``None`` for file-level errors such as TOML syntax).
    """

    def __init__(self, message: str, key: str | None = None):
        super().__init__(message)
        self.key = key


def suggestion(key: str, known) -> str:
    """' (did you mean 'X'?)' for the closest known key, case-insensitively, or ''."""
    lower = {name.lower(): name for name in known}
    match = difflib.get_close_matches(key.lower(), list(lower), n=1, cutoff=0.6)
    return f" (did you mean '{lower[match[0]]}'?)" if match else ""


@contextlib.contextmanager
def core_errors(key: str):
    """Re-raise a core `ValueError` as `ConfigError`, keeping its message (which names the
    field); `key` is the fallback key path, prefixed when the message names none."""
    try:
        yield
    except ConfigError:
        raise
    except ValueError as exc:
        message = str(exc)
        found = _KEY_AT_START.match(message)
        if found is None:
            message = f"{key}: {message}"
        raise ConfigError(message, key=found.group(1) if found else key) from exc
