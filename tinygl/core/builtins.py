"""GLSL's fragment built-in inputs as the pipeline hands them to a fragment shader, one batch at a time."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class FragmentBuiltins:
    """GLSL's fragment built-ins for a batch of M fragments: gl_FragCoord (M,4), gl_FrontFacing (M,), gl_PointCoord (M,2)."""

    FragCoord: np.ndarray
    FrontFacing: np.ndarray
    PointCoord: np.ndarray | None = None
