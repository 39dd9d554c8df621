"""The WebGL 1 constants under their former name: ``tinygl.gl.enums`` re-exports ``tinygl.core.enums``."""
from tinygl.core.enums import *  # noqa: F401,F403
