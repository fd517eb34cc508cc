"""Array type aliases shared by the package."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["BoolArray", "FloatArray", "IntArray"]

#: Float arrays (positions, limits, times, peaks).
FloatArray = NDArray[np.float64]
#: Index arrays.
IntArray = NDArray[np.intp]
#: Masks.
BoolArray = NDArray[np.bool_]
