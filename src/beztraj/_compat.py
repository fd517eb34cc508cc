"""Shims for the oldest supported Python (3.10)."""

from __future__ import annotations

import math
import sys
from collections.abc import Callable

import numpy as np

__all__ = ["cbrt"]


def _numpy_cbrt(x: float) -> float:
    """``np.cbrt`` of one float, accurate to about an ulp like ``math.cbrt``."""
    return float(np.cbrt(x))


#: Cube root of a float. ``math.cbrt`` exists from Python 3.11; ``x ** (1/3)`` is no
#: substitute (off by up to ~1e-14 relative for large ``x``, as 1/3 is inexact).
cbrt: Callable[[float], float] = (
    math.cbrt if sys.version_info >= (3, 11) else _numpy_cbrt  # type: ignore[attr-defined,unused-ignore]
)
