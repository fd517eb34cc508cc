"""beztraj: smooth, time-optimal, jerk-limited point-to-point trajectories.

The method is Han, Song & Pak (2026), "New Trajectory Planning Based on Bezier
Curve Using Particle Swarm Optimization", Journal of Climbing and Walking Robots,
doi:10.47852/bonviewJCWR62026914: a 10th-order Bezier path, a 4th-order Bezier
time law, two shape parameters tuned for minimal time, and time synchronization.

>>> import beztraj
>>> traj = beztraj.plan([0.0, 0.0], [1.0, -0.5], [1.0, 1.0], [2.0, 2.0], [5.0, 5.0])
>>> traj.n_dof, bool(traj.peak_jerk.max() <= 5.0 * (1 + 1e-9))
(2, True)
"""

from __future__ import annotations

__version__ = "0.1.0"

from beztraj.api import plan, plan_problem
from beztraj.batch import BatchResult, plan_batch
from beztraj.errors import InputError
from beztraj.modes import Mode
from beztraj.motion import Motion
from beztraj.optimal import OptimalMotion
from beztraj.problem import Problem, make_problem
from beztraj.solvers import APSOSettings
from beztraj.trajectory import Trajectory
from beztraj.waypoints import WaypointMotion, plan_waypoints

__all__ = [
    "APSOSettings",
    "BatchResult",
    "InputError",
    "Mode",
    "Motion",
    "OptimalMotion",
    "Problem",
    "Trajectory",
    "WaypointMotion",
    "__version__",
    "make_problem",
    "plan",
    "plan_batch",
    "plan_problem",
    "plan_waypoints",
]
