"""Random, mostly invalid configs and dispersions: loading one either gives scenarios or
raises `ConfigError`, never another exception."""

import copy
import tomllib

from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from debrisjax.io import ConfigError, default_config_path, flatten, scenarios_from_dict

EXAMPLES = default_config_path().parent
BASES = [
    tomllib.loads((EXAMPLES / name).read_text()) for name in ("default.toml", "footprint.toml")
]
PATHS = sorted(
    {tuple(key.split(".")) for base in BASES for key, _ in flatten(base) if "dispersion" not in key}
    | {("body",), ("initial",), ("wind", "profile"), ("wind", "speed"), ("body", "preset"),
       ("simulation", "max_steps"), ("atmosphere", "density"), ("site", "latitude"),
       ("body", "aero", "table"), ("dispersion",), ("extra",)}
)  # fmt: skip
PARAMETERS = ["body.mass", "body.aero.CD0", "initial.speed", "initial.angle_of_attack", "x.y"]
DISTRIBUTIONS = ["normal", "truncated_normal", "uniform", "lognormal", "choice", "bogus"]

numbers = st.one_of(
    st.integers(min_value=-(10**400), max_value=10**400),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, 1, -1, 0.5, 2**63, 10**19]),
)
quantities = st.sampled_from(
    ["10 km", "-1 kg", "0 m", "nan", "inf m", "1e999 m", "30 deg", "8 deg/s", "", "1/0 m",
     "10**10**10 kg", "1 Hz", "2 m^2", "0.035 /deg", "100 kg*m^2", "tsit5", "planar", "ussa76",
     "(", "1 m" * 80, "/dev/null", "nowhere.csv", "../examples/wind_profile.csv"]
)  # fmt: skip
scalars = st.one_of(numbers, quantities, st.booleans(), st.text(max_size=12))
values = st.one_of(
    scalars,
    st.lists(scalars, max_size=3),
    st.lists(st.lists(numbers, max_size=3), max_size=3),
    st.dictionaries(st.sampled_from(["model", "dist", "std", "x"]), scalars, max_size=2),
)
specs = st.fixed_dictionaries(
    {"dist": st.one_of(st.sampled_from(DISTRIBUTIONS), scalars, st.lists(scalars, max_size=2))},
    optional={
        key: st.one_of(scalars, st.lists(scalars, max_size=3))
        for key in ("mean", "std", "low", "high", "median", "sigma", "values", "weights")
    },
)
multivariate = st.fixed_dictionaries(
    {
        "keys": st.one_of(st.lists(st.sampled_from(PARAMETERS), max_size=3), scalars),
        "std": st.one_of(st.lists(scalars, max_size=3), scalars),
        "correlation": st.one_of(st.lists(st.lists(numbers, max_size=3), max_size=3), scalars),
    }
)
dispersions = st.dictionaries(
    st.sampled_from([*PARAMETERS, "multivariate_normal"]),
    st.one_of(specs, st.lists(multivariate, max_size=2), scalars),
    max_size=3,
)


def _set(data: dict, path: tuple, value) -> None:
    for key in path[:-1]:
        if not isinstance(data.get(key), dict):
            data[key] = {}
        data = data[key]
    data[path[-1]] = value


def _load(data: dict) -> None:
    try:
        scenarios_from_dict(data, EXAMPLES)
    except ConfigError:
        pass


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    base=st.sampled_from(BASES),
    edits=st.lists(st.tuples(st.sampled_from(PATHS), values), min_size=1, max_size=3),
)
@example(base=BASES[0], edits=[(("body", "length"), 1.3407807929942597e154)])  # squared: overflow
@example(base=BASES[0], edits=[(("body", "radius"), 1e200)])
def test_random_configs_fail_only_with_config_errors(base, edits):
    data = copy.deepcopy(base)
    for path, value in edits:
        _set(data, path, value)
    _load(data)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(dispersion=dispersions)
def test_random_dispersions_fail_only_with_config_errors(dispersion):
    data = copy.deepcopy(BASES[1])
    data["dispersion"].update(dispersion)
    _load(data)
