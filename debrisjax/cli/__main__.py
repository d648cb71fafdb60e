"""`python -m debrisjax.cli`."""

from ._main import console_main

console_main()
