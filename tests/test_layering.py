"""The layers of debrisjax (docs/architecture.md): no package imports one above it, no import
cycle between subpackages, no import of another subpackage's private module. An `ast` walk over
every module of `debrisjax/`, lazy imports inside functions included."""

import ast
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).parents[1]
PACKAGE = ROOT / "debrisjax"
CORE = "debrisjax"
"""The layer name of the root package's own modules (`debrisjax/__init__.py`, `debrisjax/_*.py`)."""
LAYERS = (
    (CORE, "aero", "atmosphere", "distributions", "dynamics", "solvers", "analytic", "sixdof"),
    ("checkcases", "presets", "scenario"),
    ("footprint", "montecarlo"),
    ("calibration", "safety", "sensitivity"),
    ("plotting",),
    ("io", "video"),
    ("cli",),
)
"""Bottom to top. A package may import any package of a lower layer; the physics core (first
layer) is one unit whose packages import each other; the packages of any other layer are
independent of each other."""
RANK = {name: rank for rank, layer in enumerate(LAYERS) for name in layer}


def imported_modules(source: str, module: str) -> list[tuple[int, str]]:
    """(line, absolute dotted name) of every `debrisjax` module or name imported by `source`,
    the code of module `module` (dotted, e.g. "debrisjax.io._config"; a package's
    `__init__` is the package's name with ".__init__")."""
    here = module.split(".")
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = here[: -node.level] if node.level else []
            parent = ".".join([*base, *([node.module] if node.module else [])])
            found += [(node.lineno, f"{parent}.{alias.name}") for alias in node.names]
    return [(line, name) for line, name in found if name.split(".")[0] == CORE]


def package_of(name: str) -> str:
    """The layer-table name of an imported dotted `name`: its subpackage, or `CORE` for the
    root package's own modules and names."""
    parts = name.split(".")
    return parts[1] if len(parts) > 1 and (PACKAGE / parts[1]).is_dir() else CORE


def home_of(module: str) -> str:
    """The layer-table name of the package that holds dotted `module` (a file's module)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 2 else CORE


def problems(source: str, module: str) -> list[str]:
    """Every upward import and every import of another subpackage's private module in
    `source`, the code of `module` (dotted name)."""
    here = home_of(module)
    out = []
    for line, name in imported_modules(source, module):
        there = package_of(name)
        parts = name.split(".")
        where = f"{module}:{line} imports {name}"
        if there != here and there != CORE and len(parts) > 2 and parts[2].startswith("_"):
            out.append(f"{where}: a private module of debrisjax.{there}")
        if there == here:
            continue
        if there not in RANK or here not in RANK:
            out.append(f"{where}: {here if here not in RANK else there} is not in LAYERS")
        elif RANK[there] > RANK[here] or (RANK[there] == RANK[here] and RANK[here] > 0):
            out.append(f"{where}: {there} is not below {here} in LAYERS")
    return out


def modules():
    """(dotted name, source) of every module of the package."""
    for path in sorted(PACKAGE.rglob("*.py")):
        yield ".".join(path.relative_to(ROOT).with_suffix("").parts), path.read_text()


def dependencies() -> dict[str, set[str]]:
    """{subpackage: the other subpackages it imports} (the core left out)."""
    graph = {}
    for module, source in modules():
        here = home_of(module)
        for _, name in imported_modules(source, module):
            there = package_of(name)
            if CORE not in (here, there) and there != here:
                graph.setdefault(here, set()).add(there)
    return graph


def cycle(graph: dict[str, set[str]]) -> list[str]:
    """One cycle of `graph` as [a, b, ..., a], or []."""
    done, path = set(), []

    def visit(node):
        if node in path:
            return [*path[path.index(node) :], node]
        if node in done:
            return []
        path.append(node)
        for after in sorted(graph.get(node, ())):
            found = visit(after)
            if found:
                return found
        path.pop()
        done.add(node)
        return []

    for node in sorted(graph):
        found = visit(node)
        if found:
            return found
    return []


def test_no_upward_or_private_import():
    found = [problem for module, source in modules() for problem in problems(source, module)]
    assert not found, "\n".join(found)


def test_no_cycle_between_subpackages():
    assert cycle(dependencies()) == []


def test_every_subpackage_is_in_one_layer():
    packages = {path.parent.name for path in PACKAGE.glob("*/__init__.py")}
    listed = [name for layer in LAYERS for name in layer if name != CORE]
    assert sorted(listed) == sorted(packages)


def test_docs_list_the_same_layers():
    """docs/architecture.md's layer table: one row per layer, bottom first, naming its packages
    as `debrisjax.NAME` (the core as `debrisjax`)."""
    text = (ROOT / "docs" / "architecture.md").read_text()
    rows = [line for line in text.splitlines() if re.match(r"\|\s*\d+\s*\|", line)]
    documented = [tuple(re.findall(r"`(debrisjax(?:\.\w+)?)`", row.split("|")[2])) for row in rows]
    expected = [tuple(CORE if n == CORE else f"debrisjax.{n}" for n in layer) for layer in LAYERS]
    assert [sorted(layer) for layer in documented] == [sorted(layer) for layer in expected]


@pytest.mark.parametrize(
    ("module", "source", "caught"),
    [
        ("debrisjax.scenario._parameters", "from ..io import load_scenario", "not below"),
        ("debrisjax.montecarlo._run", "from debrisjax.safety import run_safety_area", "below"),
        ("debrisjax.footprint._density", "from ..montecarlo import ChunkSolver", "not below"),
        ("debrisjax.io._config", "from ..scenario._keys import AERO_KEYS", "private module"),
        ("debrisjax.io._config", "from ..scenario import _keys", "private module"),
        ("debrisjax.cli._main", "import debrisjax.io._writers", "private module"),
        ("debrisjax.safety._run", "def f():\n    from ..plotting import plot_envelope", "below"),
        ("debrisjax.newpackage._x", "from .. import simulate", "not in LAYERS"),
    ],
)
def test_the_checker_catches_a_bad_import(module, source, caught):
    """A synthetic bad import (upward, private, lazy, unknown package) is reported."""
    found = problems(source, module)
    assert any(caught in problem for problem in found), found


def test_the_checker_passes_good_imports():
    assert problems("from ..io._writers import atomic_write", "debrisjax.io._config") == []
    assert problems("from .._body import Body\nfrom ..aero import X", "debrisjax.dynamics._a") == []
    assert problems("from ..scenario import build_case", "debrisjax.montecarlo._engine") == []


def test_the_checker_finds_a_cycle():
    assert cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert cycle({"a": {"b"}, "b": set()}) == []
