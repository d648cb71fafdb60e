"""Batch configs: one `Scenario` per `[[body]]` table, sharing the other tables."""

import dataclasses
import pathlib
import re

from .._config_error import ConfigError
from ..scenario import Scenario
from ._config import default_config_path, read_toml, scenario_from_dict
from ._model_choice import is_sixdof

BATCH_CHUNK = 256
"""Bodies of a batch solved per vmapped call."""


def load_scenarios(path=None) -> list[Scenario]:
    """The scenarios of a TOML file: one per `[[body]]` of a batch config (in file order), or
    the one of a single `[body]` config. Raises `ConfigError` as `load_scenario`."""
    path = default_config_path() if path is None else pathlib.Path(path)
    return scenarios_from_dict(read_toml(path), path.resolve().parent, default_name=path.stem)


def scenarios_from_dict(data: dict, base_dir=".", *, default_name: str = "scenario"):
    """`load_scenarios` of a parsed config; relative file paths are taken from `base_dir`."""
    bodies = data.get("body") if isinstance(data, dict) else None
    if not isinstance(bodies, list) or is_sixdof(data):  # sixdof refuses [[body]] itself
        return [scenario_from_dict(data, base_dir, default_name=default_name)]
    if not bodies:
        raise ConfigError("body = []: a batch needs at least one [[body]] table", key="body")
    scenarios, names = [], {}
    for index, body in enumerate(bodies):
        single = {key: value for key, value in data.items() if key != "name"}
        single["body"] = body
        try:
            scenario = scenario_from_dict(
                single, base_dir, default_name=f"{default_name}_{index + 1}"
            )
        except ConfigError as exc:
            raise _in_batch(exc, index) from exc
        if scenario.name in names:
            raise ConfigError(
                f"body[{index}].name = {scenario.name!r}: already the name of "
                f"body[{names[scenario.name]}]; names in a batch must be distinct",
                key=f"body[{index}].name",
            )
        names[scenario.name] = index
        scenarios.append(dataclasses.replace(scenario, batch_index=index))
    return scenarios


def _in_batch(exc: ConfigError, index: int) -> ConfigError:
    """`exc` of one batch element, its body key paths written `body[index]...`."""
    message, key = str(exc), exc.key
    message = re.sub(r"^body\b", f"body[{index}]", message)
    if key is not None and re.match(r"^body\b", key):
        key = f"body[{index}]{key[4:]}"
    return ConfigError(message, key=key)


def _shared_settings(scenario: Scenario) -> dict:
    """The resolved config but for what a batch may vary: name, body, initial state."""
    return {k: v for k, v in scenario.resolved.items() if k not in ("name", "body", "initial")}


def simulate_scenarios(scenarios: list[Scenario]) -> list:
    """The `Flight` of every scenario, in order, each trajectory sampled every output_step up
    to its own impact, not up to max_time: a first solve without saved samples finds the
    impact times (`debrisjax.io._sized`). Scenarios that differ only in body and initial state
    run as `debrisjax.simulate_batch` calls (vmapped: one compile per aero model structure) of
    at most `BATCH_CHUNK` elements; otherwise each runs on its own."""
    first = scenarios[0]
    if any(_shared_settings(s) != _shared_settings(first) for s in scenarios[1:]):
        return [_sized_batch([s], len(scenarios))[0] for s in scenarios]
    flights = []
    for start in range(0, len(scenarios), BATCH_CHUNK):
        flights += _sized_batch(scenarios[start : start + BATCH_CHUNK], len(scenarios))
    return flights


def _sized_batch(scenarios: list[Scenario], held: int) -> list:
    """The flights of scenarios of shared settings, vmapped: impacts, then trajectories up to
    the longest of their falls (`held`: flights the caller keeps, for the memory check)."""
    from .. import simulate
    from .._config_error import core_errors
    from .._ensemble import simulate_batch
    from ..scenario import simulate_keywords
    from ._sized import output_times

    bodies, initials = [s.body for s in scenarios], [s.initial for s in scenarios]
    environment = scenarios[0].environment()

    def solve(saveat) -> list:
        kwargs = simulate_keywords(scenarios[0], saveat=saveat, solver=scenarios[0].solver)
        if len(scenarios) == 1:  # unbatched: e.g. solver = "auto" decides on concrete values
            return [simulate(bodies[0], initials[0], environment, **kwargs)]
        return simulate_batch(bodies, initials, environment=environment, **kwargs)

    with core_errors("simulation"):
        impacts = solve(None)
        times = output_times(scenarios, [float(f.impact.time) for f in impacts], held=held)
        return solve(times[0])
