"""The ``optimal`` profile family: time-optimal rest-to-rest motion from jerk segments.

Beyond the paper: the fastest motion under velocity, acceleration and jerk limits
(the 7-segment profile), optionally under a snap limit (jerk continuous) and
vibration-mode constraints (zero residual at a mode, or a bounded residual over a
frequency band). The data flow is problem -> joint solvers
(:mod:`~beztraj.optimal.seven_segment`; :mod:`~beztraj.optimal.vibration` for snap and
modes) -> synchronization (:mod:`~beztraj.optimal.planner`) -> the motion
(:mod:`~beztraj.optimal.trajectory`). Every joint's profile is a list of linear-jerk
segments (:mod:`~beztraj.optimal.segments`) with exact switch times.

Nothing under ``beztraj.optimal`` imports :mod:`beztraj.baselines` or
:mod:`beztraj.shaping`: the S-curve baseline takes its timing from here.
"""

from __future__ import annotations

from beztraj.optimal.planner import plan_optimal
from beztraj.optimal.trajectory import OptimalMotion

__all__ = ["OptimalMotion", "plan_optimal"]
