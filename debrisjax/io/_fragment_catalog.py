"""Reading the fragment catalog of a safety-area config into `debrisjax.safety.FragmentClass`es:
classes of fragments, each with a count, a body with its aerodynamics, its own dispersion, a
casualty area and a breakup velocity-increment distribution.

    [breakup]
    delta_v = { dist = "maxwell", sigma = "20 m/s" }     # the default of every class

    [[fragment]]
    name = "tank section"          # distinct names: a class's random stream derives from it
    count = 2                      # fragments of this class per breakup (integer >= 1)
    casualty_area = "8 m^2"        # area on the ground where a person would be hit [m^2]
    delta_v = { dist = "fixed", value = "5 m/s" }        # optional: overrides [breakup]
    solver = "rodas5p"             # optional, like rtol, atol, max_steps: replaces the
                                   # shared [simulation] value for this class
    [fragment.initial]             # optional: angle_of_attack, pitch_rate at release (0)
    [fragment.body]                # like [body] of a scenario (preset allowed)
    [fragment.body.aero]           # like [body.aero]
    [fragment.dispersion]          # like [dispersion], for this class's parameters

delta_v dists: "maxwell" (sigma), "fixed" (value), "uniform" (low, high), "normal" (mean, std;
truncated at 0), "lognormal" (median, sigma: dimensionless); speeds take units. A class's
solver = "auto" is decided from its nominal body, released at the vehicle's state at the first
failure time (one solver per class).
"""

import dataclasses

from .._config_error import ConfigError
from ..distributions import LogNormal, TruncatedNormal, Uniform
from ..safety import RELEASE_KEYS, SIXDOF_RELEASE_KEYS, Breakup, Fixed, FragmentClass, Maxwell
from ._config import read_simulation, scenario_from_dict
from ._schema import Reader

DELTA_V = {
    "maxwell": ("sigma",),
    "fixed": ("value",),
    "uniform": ("low", "high"),
    "normal": ("mean", "std"),
    "lognormal": ("median", "sigma"),
}
"""delta_v dist -> its keys (every speed >= 0; sigma, std and median > 0)."""
_MAGNITUDES = {
    "maxwell": Maxwell,
    "fixed": Fixed,
    "uniform": Uniform,
    "normal": lambda mean, std: TruncatedNormal(mean, std, 0.0, float("inf")),
    "lognormal": LogNormal,
}
"""delta_v dist -> its distribution, from the values of its keys in order."""
CLASS_SIMULATION_KEYS = ("solver", "rtol", "atol", "max_steps")
"""[[fragment]] keys that override the shared [simulation] value of the same name."""
FRAGMENT_KEYS = (
    "name", "count", "casualty_area", "delta_v", *CLASS_SIMULATION_KEYS, "initial", "body",
    "dispersion",
)  # fmt: skip


def read_delta_v(reader: Reader, spec, where: str) -> tuple[Breakup, dict]:
    """A delta_v table (see the module docstring) -> (`Breakup`, resolved table)."""
    if not isinstance(spec, dict) or "dist" not in spec:
        raise ConfigError(
            f"{where} = {spec!r}: expected a table with dist = one of "
            f'{", ".join(repr(d) for d in DELTA_V)}, e.g. {{ dist = "maxwell", sigma = '
            '"20 m/s" }',
            key=where,
        )
    dist = reader.choice(spec, where, "dist", tuple(DELTA_V))
    keys = DELTA_V[dist]
    reader.table(spec, where, ("dist", *keys), required=keys, context=f" for dist '{dist}'")
    v = {
        key: reader.quantity(
            spec, where, key, "dimensionless" if dist == "lognormal" and key == "sigma" else "speed"
        )
        for key in keys
    }
    for key in (k for k in keys if k != "mean"):
        strict = key in ("sigma", "std", "median")
        if not (v[key] > 0.0 if strict else v[key] >= 0.0):
            raise ConfigError(
                f"{where}.{key} = {spec[key]!r}: must be {'>' if strict else '>='} 0",
                key=f"{where}.{key}",
            )
    if dist == "uniform" and not v["high"] > v["low"]:
        raise ConfigError(
            f"{where}.high = {spec['high']!r}: must be above low = {spec['low']!r}",
            key=f"{where}.high",
        )
    magnitude = _MAGNITUDES[dist](*(v[key] for key in keys))
    return Breakup(magnitude), {"dist": dist, **v}


@dataclasses.dataclass(frozen=True)
class FragmentModel:
    """What differs between the models' classes: the keys of [fragment.initial] with their
    defaults, the release keys a class may not disperse (and why), and the config's shared
    [dispersion] table added to every class's (6-DOF only)."""

    initial: dict
    release_keys: tuple[str, ...]
    release_source: str
    shared_dispersion: dict | None = None


PLANAR_FRAGMENTS = FragmentModel(
    {"angle_of_attack": 0.0, "pitch_rate": 0.0}, RELEASE_KEYS,
    "(x, altitude, speed, flight-path angle) comes from the nominal trajectory and [breakup] "
    "delta_v",
)  # fmt: skip
SIXDOF_FRAGMENTS = FragmentModel(
    {"rates": [0.0, 0.0, 0.0]}, SIXDOF_RELEASE_KEYS,
    "(release point, altitude, velocity, attitude) comes from the nominal trajectory, [breakup] "
    "delta_v and the random attitude",
)  # fmt: skip


def read_class_simulation(reader: Reader, table: dict, where: str) -> dict:
    """The `CLASS_SIMULATION_KEYS` given in a [[fragment]] table, checked as in [simulation]
    (`read_simulation`), errors named under `where`."""
    given = {key: table[key] for key in CLASS_SIMULATION_KEYS if key in table}
    checked = read_simulation(reader, given, where)
    return {key: checked[key] for key in given}


def read_fragment(
    reader: Reader,
    data,
    index: int,
    shared: dict,
    placeholder: dict,
    default_breakup,
    model: FragmentModel = PLANAR_FRAGMENTS,
) -> FragmentClass:
    """[[fragment]] number `index` -> its `FragmentClass`. `shared` holds the [atmosphere],
    [wind] and [simulation] tables of every class (and [site], [earth] for 6-DOF),
    `placeholder` the release state of its [initial], `default_breakup` the (Breakup,
    resolved) of [breakup]. The class's solver, rtol, atol and max_steps replace those of the
    shared [simulation]."""
    where = f"fragment[{index}]"
    t = reader.table(
        data, where, FRAGMENT_KEYS, required=("name", "count", "casualty_area", "body")
    )
    name = reader.string(t, where, "name")
    count = reader.integer(t, where, "count", 1)
    area = reader.quantity(t, where, "casualty_area", "area")
    if not area >= 0.0:
        raise ConfigError(
            f"{where}.casualty_area = {t['casualty_area']!r}: must be >= 0 m^2",
            key=f"{where}.casualty_area",
        )
    if "delta_v" in t:
        breakup, breakup_resolved = read_delta_v(reader, t["delta_v"], f"{where}.delta_v")
    elif default_breakup is None:
        raise ConfigError(
            f"{where}.delta_v is missing: give [breakup] delta_v or a delta_v of every class",
            key=f"{where}.delta_v",
        )
    else:
        breakup, breakup_resolved = default_breakup
    overrides = read_class_simulation(reader, t, where)
    attitude = reader.table(t.get("initial", {}), f"{where}.initial", tuple(model.initial))
    dispersion = _dispersion(t.get("dispersion"), model.shared_dispersion, where)
    config = {
        "name": name,
        "body": t["body"],
        "initial": {**model.initial, **placeholder, **attitude},
        **shared,
        **({"dispersion": dispersion} if dispersion else {}),
    }
    simulation = shared.get("simulation", {})
    if overrides and isinstance(simulation, dict):  # else scenario_from_dict reports the table
        config["simulation"] = {**simulation, **overrides}
    try:
        scenario = scenario_from_dict(config, reader.base_dir)
    except ConfigError as exc:
        raise _in_fragment(exc, where, name) from None
    for key in scenario.dispersion.names:
        if key in model.release_keys:
            raise ConfigError(
                f'{where}.dispersion."{key}": the release state {model.release_source}; '
                "disperse only other keys",
                key=f'{where}.dispersion."{key}"',
            )
    resolved = {
        "name": name,
        "count": count,
        "casualty_area": area,
        "delta_v": breakup_resolved,
        **overrides,
        "body": scenario.resolved["body"],
        "initial": {k: scenario.resolved["initial"][k] for k in model.initial},
        **({"dispersion": scenario.resolved["dispersion"]} if dispersion else {}),
    }
    return FragmentClass(name, count, area, scenario, breakup, resolved)


def _dispersion(own, shared, where: str) -> dict | None:
    """A class's [fragment.dispersion] with the config's shared [dispersion] added; a key in
    both is an error (multivariate_normal lists are joined)."""
    if shared is None or not isinstance(own, dict | None):
        return own  # a non-table is reported by the dispersion reader
    merged = dict(own or {})
    for key, spec in shared.items():
        if key == "multivariate_normal":
            listed = lambda v: v if isinstance(v, list) else [v]  # noqa: E731
            merged[key] = listed(spec) + listed(merged.get(key, []))
        elif key in merged:
            raise ConfigError(
                f'{where}.dispersion."{key}": also in the shared [dispersion]; give each key once',
                key=f'{where}.dispersion."{key}"',
            )
        else:
            merged[key] = spec
    return merged


def _in_fragment(exc: ConfigError, where: str, name: str) -> ConfigError:
    """A class scenario's error on its own tables (body, initial, dispersion), keyed inside
    the [[fragment]] table; errors on the shared tables pass unchanged."""
    key = exc.key or ""
    head = key.split(".")[0]
    if head not in ("body", "initial", "dispersion", "name"):
        return exc
    message = str(exc)
    message = f"{where}.{message}" if message.startswith(head) else f"{where}: {message}"
    return ConfigError(f"{message} (fragment class {name!r})", key=f"{where}.{key}")
