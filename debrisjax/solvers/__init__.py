"""Solvers that diffrax does not ship."""

from ._ros23 import Ros23 as Ros23
