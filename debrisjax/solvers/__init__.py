"""Solvers that diffrax does not ship."""

from ._rodas5p import Rodas5P as Rodas5P
from ._ros23 import Ros23 as Ros23
