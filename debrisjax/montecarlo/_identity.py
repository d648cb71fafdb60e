"""The identity of a Monte Carlo run: what a resumed run must share with the stored one for
equal results (the config, its derived keys, seed, sizes and the versions of the packages)."""

import hashlib
import json

from .._versions import installed_versions

_PACKAGES = ("debrisjax", "jax", "jaxlib", "diffrax", "equinox", "numpy", "pyarrow")


def canonical_json(value) -> bytes:
    """`value` as JSON with sorted keys and no spaces: equal configs give equal bytes."""
    return json.dumps(value, sort_keys=True, separators=(",", ":")).encode()


def config_hash(resolved: dict) -> str:
    """The sha256 (hex) of the canonical JSON of a resolved config."""
    return hashlib.sha256(canonical_json(resolved)).hexdigest()


def run_identity(scenario, seed: int, samples: int, chunk: int, lanes: int) -> dict:
    """What a resumed run must share with the stored one for equal results (the lanes of a
    compiled block too: XLA code for another width may round differently)."""
    return {
        "config_hash": config_hash(scenario.resolved),
        "config": scenario.resolved,
        "derived": sorted(scenario.derived),
        "seed": int(seed),
        "samples": int(samples),
        "chunk": int(chunk),
        "lanes": int(lanes),
        "versions": installed_versions(_PACKAGES),
    }
