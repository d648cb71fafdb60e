"""`python -m debrisjax.cli`."""

from ._main import main

raise SystemExit(main())
