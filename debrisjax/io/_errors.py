"""The one exception of the configuration layer."""


class ConfigError(ValueError):
    """A configuration value that cannot be used.

    The message names the full key path (e.g. ``body.aero.CD0``), the value given and what is
    allowed; `key` holds that key path (``None`` for file-level errors such as TOML syntax).
    """

    def __init__(self, message: str, key: str | None = None):
        super().__init__(message)
        self.key = key
