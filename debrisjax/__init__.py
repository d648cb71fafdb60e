"""debrisjax: differentiable, vectorised simulation of the tumbling fall of rocket debris."""

import jax as _jax

_jax.config.update("jax_enable_x64", True)

__version__ = "0.1.0"
