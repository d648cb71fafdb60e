"""Safety-area configs: TOML with units, every value checked, errors naming the key.

Schema (a plain number is SI; a string carries units):

    name            optional; default the file's stem
    [launch]        trajectory = "file.csv" (see `debrisjax.io.read_nominal_trajectory`), or
    [launch.gravity_turn]  mass, thrust, propellant_mass, burn_time, reference_area,
                    drag_coefficient, pitch_time, pitch_kick, altitude (default
                    simulation.ground_altitude), initial_speed = 0, step = "0.05 s" (see
                    `debrisjax.safety.GravityTurn`); thrust must exceed the lift-off weight
    [failure]       times = [...] (strictly increasing, >= 0, inside the trajectory, each with
                    the vehicle above the ground), probabilities = [...] (optional: the
                    probability of a failure at each time per launch, each in [0, 1], sum <= 1)
    [breakup]       delta_v = { dist = ... } (see `debrisjax.io._fragment_catalog`)
    [[fragment]]    the classes of the catalog (see `debrisjax.io._fragment_catalog`)
    [population]    strip = "file.csv" (see `debrisjax.io.read_population_strip`); 6-DOF:
                    grid = "file.csv" or "file.geojson" (`debrisjax.io.read_population_grid`)
    [safety]        samples = 100 (per class and failure time), seed = 0, containment = 0.99
                    (probability of the containment intervals), bootstrap = 1000 (resamples of
                    the confidence intervals), confidence = 0.95 (their level), lanes = 64
                    (fragments per compiled vmapped solve: speed only, results do not change)
    [atmosphere], [wind], [simulation]   as in a scenario, shared by every class (a class may
                    set its own solver, rtol, atol, max_steps)

With [simulation] model = "sixdof" (`debrisjax.io._safety_sixdof`): [site] latitude,
longitude, azimuth (required: the launch site and azimuth of the trajectory's downrange x),
altitude; [earth], [wind] in 6-DOF syntax; [dispersion] (optional) added to every class's
dispersion (e.g. "wind.speed_factor", "wind.rotation"); the class bodies in 6-DOF syntax and
[fragment.initial] rates = [p, q, r] (default 0).
"""

import dataclasses
import pathlib

import numpy as np

from .._config_error import ConfigError
from .._constants import G0
from ..montecarlo import DEFAULT_LANES
from ..safety import FragmentClass, GravityTurn, SafetyConfig
from ..scenario import SIXDOF_MODEL
from ._config import read_simulation, read_toml
from ._fragment_catalog import PLANAR_FRAGMENTS, read_delta_v, read_fragment
from ._model_choice import is_sixdof
from ._population_grid import read_population_grid
from ._safety_sixdof import SIXDOF_KEYS, check_planar_tables, sixdof_fragments
from ._safety_tables import read_nominal_trajectory, read_population_strip
from ._safety_units import quantity
from ._schema import Reader
from ._units import parse_quantity

TOP_KEYS = (
    "name", "launch", "failure", "breakup", "fragment", "population", "safety",
    "atmosphere", "wind", "simulation", *SIXDOF_KEYS,
)  # fmt: skip
GRAVITY_TURN = {
    "mass": "mass",
    "thrust": "force",
    "propellant_mass": "mass",
    "burn_time": "time",
    "reference_area": "area",
    "drag_coefficient": "dimensionless",
    "pitch_time": "time",
    "pitch_kick": "angle",
    "altitude": "length",
    "initial_speed": "speed",
    "step": "time",
}
"""[launch.gravity_turn] key -> dimension (the last three are optional)."""
SAFETY_KEYS = ("samples", "seed", "containment", "bootstrap", "confidence", "lanes")


def _ground(data: dict) -> tuple[str, object]:
    """(key, raw value) of the ground altitude: a 6-DOF config's site.altitude when given,
    else simulation.ground_altitude (default 0)."""
    site = data.get("site")
    if is_sixdof(data) and isinstance(site, dict) and "altitude" in site:
        return "site.altitude", site["altitude"]
    sim = data.get("simulation", {})
    return "simulation.ground_altitude", sim.get("ground_altitude", 0.0) if isinstance(
        sim, dict
    ) else 0.0


def load_safety_config(path) -> SafetyConfig:
    """A `SafetyConfig` from a TOML file; every problem is a `ConfigError` naming the key."""
    path = pathlib.Path(path)
    return safety_config_from_dict(read_toml(path), path.resolve().parent, default_name=path.stem)


def safety_config_from_dict(
    data: dict, base_dir=".", *, default_name="safety-area"
) -> SafetyConfig:
    """A `SafetyConfig` from a parsed config; relative file paths are taken from `base_dir`."""
    reader = Reader(pathlib.Path(base_dir))
    reader.table(data, "", TOP_KEYS, required=("launch", "failure", "fragment"))
    name = reader.string(data, "", "name", default_name)
    sim = data.get("simulation", {})
    ground_key, raw_ground = _ground(data)
    ground = parse_quantity(raw_ground, "length", ground_key)
    failure = reader.table(
        data["failure"], "failure", ("times", "probabilities"), required=("times",)
    )
    times = _times(failure["times"])
    trajectory, launch = _read_launch(reader, data["launch"], float(times[-1]), ground)
    try:
        states = trajectory.state_at(times)
    except ValueError as exc:
        raise ConfigError(f"failure.times: {exc}", key="failure.times") from None
    for i, altitude in enumerate(states["altitude"]):
        if not altitude > ground:
            raise ConfigError(
                f"failure.times[{i}] = {float(times[i])!r} s: the vehicle is at altitude "
                f"{altitude:.6g} m there, not above {ground_key} = {ground!r} m",
                key=f"failure.times[{i}]",
            )
    probabilities = _probabilities(failure.get("probabilities"), len(times))
    first = {k: float(v[0]) for k, v in states.items()}
    sixdof = is_sixdof(data)
    if sixdof:
        fragments, model, site_resolved = sixdof_fragments(reader, data, first, _read_fragments)
    else:
        check_planar_tables(data)
        fragments, model, site_resolved = _read_fragments(reader, data, first), None, {}
    atmosphere = _atmosphere(fragments[0].scenario)
    for i, altitude in enumerate(states["altitude"]):
        try:
            atmosphere.check_altitude(altitude, f"failure.times[{i}] altitude")
        except ValueError as exc:
            raise ConfigError(str(exc), key=f"failure.times[{i}]") from None
    population, population_resolved = _read_population(reader, data.get("population"), sixdof)
    s = reader.table(data.get("safety", {}), "safety", SAFETY_KEYS)
    safety = {
        "samples": reader.integer(s, "safety", "samples", 100, low=2),
        "seed": reader.integer(s, "safety", "seed", 0, low=0),
        "containment": _fraction(reader, s, "safety", "containment", 0.99),
        "bootstrap": reader.integer(s, "safety", "bootstrap", 1000, low=10),
        "confidence": _fraction(reader, s, "safety", "confidence", 0.95),
        "lanes": reader.integer(s, "safety", "lanes", DEFAULT_LANES),
    }
    resolved = {
        "name": name,
        "launch": launch,
        "failure": {
            "times": times.tolist(),
            **({} if probabilities is None else {"probabilities": probabilities.tolist()}),
        },
        "fragment": [f.resolved for f in fragments],
        **({} if population is None else {"population": population_resolved}),
        "safety": safety,
        **{k: fragments[0].scenario.resolved[k] for k in ("atmosphere", "wind")},
        "simulation": read_simulation(Reader(reader.base_dir), sim),  # without class overrides
        **site_resolved,
    }
    return SafetyConfig(
        name=name,
        trajectory=trajectory,
        failure_times=times,
        probabilities=probabilities,
        fragments=fragments,
        population=population,
        **safety,
        resolved=resolved,
        **({} if model is None else {"model": "sixdof", "site": model}),
    )


def _times(raw) -> np.ndarray:
    if not isinstance(raw, list) or not raw:
        raise ConfigError(
            f'failure.times = {raw!r}: expected a non-empty list of times, e.g. ["10 s", "20 s"]',
            key="failure.times",
        )
    times = np.array([parse_quantity(v, "time", f"failure.times[{i}]") for i, v in enumerate(raw)])
    for i, t in enumerate(times):
        if t < 0.0 or (i > 0 and t <= times[i - 1]):
            raise ConfigError(
                f"failure.times[{i}] = {raw[i]!r}: times must be >= 0 s and strictly increasing",
                key=f"failure.times[{i}]",
            )
    return times


def _probabilities(raw, count: int) -> np.ndarray | None:
    if raw is None:
        return None
    if not isinstance(raw, list) or len(raw) != count:
        raise ConfigError(
            f"failure.probabilities = {raw!r}: expected a list of {count} numbers (one per "
            "failure time)",
            key="failure.probabilities",
        )
    p = np.array(
        [
            parse_quantity(v, "dimensionless", f"failure.probabilities[{i}]")
            for i, v in enumerate(raw)
        ]
    )
    for i, value in enumerate(p):
        if not 0.0 <= value <= 1.0:
            raise ConfigError(
                f"failure.probabilities[{i}] = {raw[i]!r}: must be in [0, 1]",
                key=f"failure.probabilities[{i}]",
            )
    if p.sum() > 1.0 + 1e-12:
        raise ConfigError(
            f"failure.probabilities = {raw!r}: sum {p.sum():.6g} > 1 (they are exclusive events "
            "of one launch)",
            key="failure.probabilities",
        )
    return p


def _read_launch(reader: Reader, data, duration: float, ground: float):
    """[launch] -> (NominalTrajectory, resolved table)."""
    t = reader.table(data, "launch", ("trajectory", "gravity_turn"))
    if ("trajectory" in t) == ("gravity_turn" in t):
        raise ConfigError(
            "launch: give exactly one of launch.trajectory (a CSV file) or [launch.gravity_turn]",
            key="launch",
        )
    if "trajectory" in t:
        path = reader.file(t, "launch", "trajectory")
        return read_nominal_trajectory(path), {"trajectory": str(path)}
    where = "launch.gravity_turn"
    optional = ("altitude", "initial_speed", "step")
    g = reader.table(
        t["gravity_turn"],
        where,
        tuple(GRAVITY_TURN),
        required=[k for k in GRAVITY_TURN if k not in optional],
    )
    values = {
        key: quantity(g[key], dim, f"{where}.{key}")
        for key, dim in GRAVITY_TURN.items()
        if key in g
    }
    values.setdefault("altitude", ground)
    try:
        ascent = GravityTurn(**values)
    except ValueError as exc:
        key = str(exc).split(" = ")[0]
        raise ConfigError(str(exc), key=key) from None
    weight = ascent.mass * G0
    if not ascent.thrust > weight:
        raise ConfigError(
            f"{where}.thrust = {g['thrust']!r}: must exceed the lift-off weight mass * g0 = "
            f"{weight:.6g} N",
            key=f"{where}.thrust",
        )
    resolved = dataclasses.asdict(ascent)
    return ascent.simulate(max(duration, ascent.step)), {"gravity_turn": resolved}


def _atmosphere(scenario):
    """The atmosphere of a class scenario (planar or 6-DOF)."""
    return (
        scenario.environment.atmosphere if scenario.model == SIXDOF_MODEL else scenario.atmosphere
    )


def _read_fragments(
    reader: Reader, data: dict, placeholder: dict, model=PLANAR_FRAGMENTS, shared_keys=()
) -> tuple[FragmentClass, ...]:
    raw = data["fragment"]
    if not isinstance(raw, list) or not raw:
        raise ConfigError(
            "fragment: expected one or more [[fragment]] tables (the classes of the catalog)",
            key="fragment",
        )
    default = None
    if "breakup" in data:
        b = reader.table(data["breakup"], "breakup", ("delta_v",), required=("delta_v",))
        default = read_delta_v(reader, b["delta_v"], "breakup.delta_v")
    tables = ("atmosphere", "wind", "simulation", *shared_keys)
    shared = {k: data[k] for k in tables if k in data}
    fragments = tuple(
        read_fragment(reader, f, i, shared, placeholder, default, model) for i, f in enumerate(raw)
    )
    names = [f.name for f in fragments]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise ConfigError(
                f"fragment[{i}].name = {name!r}: already the name of "
                f"fragment[{names.index(name)}]; class names must be distinct (each names its "
                "random stream)",
                key=f"fragment[{i}].name",
            )
    return fragments


def _read_population(reader: Reader, data, sixdof: bool):
    """[population]: a strip (planar) or a grid (6-DOF) -> (population, resolved)."""
    if data is None:
        return None, {}
    key = "grid" if sixdof else "strip"
    t = reader.table(data, "population", (key,), required=(key,))
    path = reader.file(t, "population", key)
    read = read_population_grid if sixdof else read_population_strip
    return read(path, f"population.{key}"), {key: str(path)}


def _fraction(reader: Reader, table: dict, path: str, key: str, default: float) -> float:
    value = reader.quantity(table, path, key, "dimensionless", default)
    if not 0.0 < value < 1.0:
        raise ConfigError(f"{path}.{key} = {table[key]!r}: must be in (0, 1)", key=f"{path}.{key}")
    return value
