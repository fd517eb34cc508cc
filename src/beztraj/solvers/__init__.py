"""Shape solvers: each maps per-joint limits to the optimal ``(m_t, m_p)`` of each joint.

Every solver returns a :class:`~beztraj.solvers.solution.ShapeSolution` whose peaks are
certified at the returned shapes. ``SOLVERS`` lists them by name.
"""

from __future__ import annotations

from beztraj.solvers.apso import APSOSettings, solve_apso
from beztraj.solvers.exact import solve_exact
from beztraj.solvers.solution import Regime, ShapeSolution, joint_durations

__all__ = [
    "APSOSettings",
    "Regime",
    "ShapeSolution",
    "SOLVERS",
    "joint_durations",
    "solve_apso",
    "solve_exact",
]

#: Names accepted by ``plan(..., solver=NAME)`` and ``--solver NAME``.
SOLVERS = ("exact", "apso")
