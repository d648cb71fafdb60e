"""Installed versions of the packages behind a result (run identities, program-cache keys)."""

import importlib.metadata


def installed_versions(names) -> dict[str, str]:
    """{distribution name: its installed version, or "unknown" where it is not installed}."""
    out = {}
    for name in names:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "unknown"
    return out
