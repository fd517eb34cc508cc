"""Array type aliases shared by the package."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["BoolArray", "FloatArray", "IntArray", "Profile"]

#: Float arrays (positions, limits, times, peaks).
FloatArray = NDArray[np.float64]
#: Index arrays.
IntArray = NDArray[np.intp]
#: Masks.
BoolArray = NDArray[np.bool_]
#: A joint's linear-jerk segments ``(h, jerk0, snap)``, each of shape (n,): durations
#: (s), the jerk at each segment's start and its constant snap (the optimal family).
Profile = tuple[FloatArray, FloatArray, FloatArray]
