"""The library of named body presets (`bodies.toml` beside this file)."""

import functools
import importlib.resources
import pathlib
import tomllib

from .._config_error import ConfigError, suggestion

INFO_KEYS = ("description", "source")
"""Keys of a preset that describe it and are not [body] keys."""


def _library_file() -> pathlib.Path:
    return pathlib.Path(str(importlib.resources.files("debrisjax.presets") / "bodies.toml"))


@functools.cache
def _library() -> dict:
    path = _library_file()
    with open(path, "rb") as f:
        data = tomllib.load(f)
    for table in data.values():
        aero = table.get("aero", {})
        if "table" in aero:  # CSV paths are relative to this folder
            aero["table"] = str((path.parent / aero["table"]).resolve())
    return data


def preset_names() -> list[str]:
    """Names of the presets, in library order."""
    return list(_library())


def preset_info(name: str) -> dict:
    """`description` and `source` of preset `name`."""
    return {key: _get(name, "preset")[key] for key in INFO_KEYS}


def preset_body(name: str, key: str = "body.preset") -> dict:
    """The [body] table of preset `name` (a fresh copy; aero CSV paths absolute). Raises
    `ConfigError` naming `key`, with the closest name, for an unknown preset."""
    table = _get(name, key)
    body = {k: v for k, v in table.items() if k not in INFO_KEYS}
    body["aero"] = dict(body["aero"])
    return body


def _get(name, key: str) -> dict:
    library = _library()
    if not isinstance(name, str) or name not in library:
        hint = suggestion(name, library) if isinstance(name, str) else ""
        raise ConfigError(
            f"{key} = {name!r}: unknown preset{hint}; known presets: {', '.join(library)}",
            key=key,
        )
    return library[name]
