"""Refusing up front the work whose results cannot fit in this machine's memory."""

import os
import pathlib

from .._config_error import ConfigError

MEMORY_LIMIT_ENV = "DEBRISJAX_MEMORY_LIMIT"
"""Environment variable: a memory budget [bytes] below the available memory."""


def available_memory() -> int:
    """Memory [bytes] this process may still use: the kernel's MemAvailable, bounded by the
    cgroup's limit (a container's) and by $DEBRISJAX_MEMORY_LIMIT."""
    limits = [_meminfo_available()]
    cgroup = pathlib.Path("/sys/fs/cgroup")
    limit, used = _read_int(cgroup / "memory.max"), _read_int(cgroup / "memory.current")
    if limit is not None and used is not None:
        limits.append(max(limit - used, 0))
    if os.environ.get(MEMORY_LIMIT_ENV):
        limits.append(_env_limit(os.environ[MEMORY_LIMIT_ENV]))
    known = [limit for limit in limits if limit is not None]
    return min(known) if known else 2**63


def check_fits(what: str, needed: float, key: str, advice: str) -> None:
    """`ConfigError` naming `key` if `needed` bytes exceed `available_memory()`."""
    free = available_memory()
    if needed > free:
        raise ConfigError(
            f"{key}: {what} needs about {needed / 2**30:.3g} GiB of memory, more than the "
            f"{free / 2**30:.3g} GiB available; {advice}",
            key=key,
        )


def _env_limit(text: str) -> int:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0:
        raise ConfigError(
            f"${MEMORY_LIMIT_ENV} = {text!r}: expected a number of bytes > 0", key=MEMORY_LIMIT_ENV
        )
    return int(min(value, 2**63))


def _meminfo_available() -> int | None:
    try:
        for line in pathlib.Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_AVPHYS_PAGES")
    except (ValueError, OSError):
        return None


def _read_int(path: pathlib.Path) -> int | None:
    """The integer in a one-line file (None if missing or "max")."""
    try:
        return int(path.read_text().strip())
    except (OSError, ValueError):
        return None
