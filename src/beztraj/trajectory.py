"""The planned motion: an immutable, time-synchronized Bezier trajectory of ``n_dof`` joints."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from beztraj import kernel
from beztraj._types import FloatArray
from beztraj.motion import Immutable, Motion, frozen_array
from beztraj.position import correctly_rounded_positions

if TYPE_CHECKING:
    from beztraj.problem import Problem
    from beztraj.solvers.solution import ShapeSolution

__all__ = ["BezierMotion", "Trajectory"]


class BezierMotion(Immutable, Motion):
    r"""The paper's Bezier motion of ``n_dof`` joints with given shapes and duration.

    Joint ``k`` follows :math:`q_k(t) = q_{0,k} + D_k\, s_k(u_k(t / T))` with its own
    shape :math:`(m_{t,k}, m_{p,k})` and the common duration ``T`` (eq 8-11). The
    duration is an input here: :class:`Trajectory` is the planned, time-optimal
    case, and the shaped planner uses faster-than-eq-14 inner motions.

    Positions are the floats nearest to the exact positions
    (:func:`beztraj.position.correctly_rounded_positions`): they never step
    backwards and never leave ``[min(start, goal), max(start, goal)]``, to the bit,
    whatever the times asked for.

    Parameters
    ----------
    start, goal : array_like, shape (n_dof,)
        Positions.
    m_t, m_p : array_like, shape (n_dof,)
        Shape parameters inside :data:`beztraj.bezier_profile.M_T_BOUNDS`, ``M_P_BOUNDS``.
    duration : float
        ``T``, s, ``>= 0`` (0 only when no joint moves).
    normalized_peaks : array_like, shape (3, n_dof), optional
        Certified ``S_1, S_2, S_3`` of the shapes, if already known.

    Examples
    --------
    >>> m = BezierMotion([0.0], [1.0], [0.3], [0.5], 2.0)
    >>> m.at_time(1.0)[0].tolist()
    [0.5]
    """

    __slots__ = ("_duration", "goal", "m_p", "m_t", "normalized_peaks", "start")

    _duration: float
    start: FloatArray
    goal: FloatArray
    m_t: FloatArray
    m_p: FloatArray
    normalized_peaks: FloatArray

    def __init__(
        self,
        start: ArrayLike,
        goal: ArrayLike,
        m_t: ArrayLike,
        m_p: ArrayLike,
        duration: float,
        normalized_peaks: ArrayLike | None = None,
    ) -> None:
        setattr_ = object.__setattr__
        setattr_(self, "start", frozen_array(start))
        setattr_(self, "goal", frozen_array(goal))
        setattr_(self, "m_t", frozen_array(m_t))
        setattr_(self, "m_p", frozen_array(m_p))
        setattr_(self, "_duration", float(duration))
        if normalized_peaks is None:
            normalized_peaks = kernel.normalized_peaks(self.m_t, self.m_p)
        setattr_(self, "normalized_peaks", frozen_array(normalized_peaks))

    @property
    def duration(self) -> float:
        """Duration ``T``, s."""
        return float(self._duration)

    @property
    def n_dof(self) -> int:
        """Number of joints."""
        return int(self.start.shape[0])

    def _peaks(self, order: int, duration: FloatArray | float) -> FloatArray:
        """``|D| S_order / duration**order``, 0 for joints that do not move."""
        dist = np.abs(self.goal - self.start)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = dist * self.normalized_peaks[order - 1] / np.asarray(duration) ** order
        return frozen_array(np.where(dist > 0.0, out, 0.0))

    @property
    def peak_velocity(self) -> FloatArray:
        """Certified peak ``|qd|`` per joint, units/s, shape (n_dof,)."""
        return self._peaks(1, self.duration)

    @property
    def peak_acceleration(self) -> FloatArray:
        """Certified peak ``|qdd|`` per joint, units/s², shape (n_dof,)."""
        return self._peaks(2, self.duration)

    @property
    def peak_jerk(self) -> FloatArray:
        """Certified peak ``|qddd|`` per joint, units/s³, shape (n_dof,)."""
        return self._peaks(3, self.duration)

    def evaluate_unchecked(
        self, t: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """q, qd, qdd, qddd at trusted times ``t`` (:meth:`Motion.evaluate_unchecked`)."""
        qd, qdd, qddd = self.rates_unchecked(t)
        if self.duration <= 0.0:
            return np.broadcast_to(self.start, qd.shape).copy(), qd, qdd, qddd
        # The float nearest to the exact position: monotone and within
        # [min(start, goal), max(start, goal)] to the bit (beztraj.position).
        q = correctly_rounded_positions(self.start, self.goal, self.m_t, self.m_p, self.duration, t)
        return q, qd, qdd, qddd

    def rates_unchecked(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """qd, qdd, qddd at trusted times ``t`` (eq 11), without positions."""
        dist = self.goal - self.start
        if self.duration <= 0.0:
            zeros = np.zeros(t.shape + (self.n_dof,))
            return zeros, zeros.copy(), zeros.copy()
        t_r = np.clip(t / self.duration, 0.0, 1.0)[..., None]
        d = kernel.motion_derivatives(self.m_t, self.m_p, t_r)
        # The derivatives vanish exactly at t_r = 0 and 1 (eq 12), so clipping keeps
        # the motion at rest outside [0, T]; "+ 0.0" turns -0.0 into 0.0.
        qd = dist * d[1] / self.duration + 0.0
        qdd = dist * d[2] / self.duration**2 + 0.0
        qddd = dist * d[3] / self.duration**3 + 0.0
        return qd, qdd, qddd


class Trajectory(BezierMotion):
    r"""Time-synchronized rest-to-rest trajectory (eq 8-11, 18-20).

    Joint ``k`` follows :math:`q_k(t) = q_{0,k} + D_k\, s_k(u_k(t / T))` with its own
    shape :math:`(m_{t,k}, m_{p,k})` and the common duration ``T``. Build it with
    :func:`beztraj.plan`; all arrays are read-only copies.

    Attributes
    ----------
    problem : Problem
        The validated input.
    duration : float
        Synchronized duration ``T``, s (eq 18).
    joint_durations : ndarray, shape (n_dof,)
        Minimal duration of each joint alone, s (eq 14), with its own shape
        (``sync="time"``) or the shared one (``sync="phase"``).
    sync_factors : ndarray, shape (n_dof,)
        ``c_k = T_k / T`` (eq 19).
    m_t, m_p : ndarray, shape (n_dof,)
        Shape parameters per joint.
    normalized_peaks : ndarray, shape (3, n_dof)
        Certified ``S_1, S_2, S_3`` per joint.
    solver : str
        Name of the shape solver used.
    sync : str
        ``"time"`` (each joint its own shape, eq 18-20) or ``"phase"`` (one shared
        shape: a straight line in joint space).
    solution : ShapeSolution
        The solver's full output (cost history for plots, evaluations).
    """

    __slots__ = ("joint_durations", "problem", "solution", "solver", "sync", "sync_factors")

    problem: Problem
    joint_durations: FloatArray
    sync_factors: FloatArray
    solver: str
    sync: str
    solution: ShapeSolution

    def __init__(
        self,
        problem: Problem,
        solution: ShapeSolution,
        duration: float,
        sync_factors: FloatArray,
        solver: str,
        sync: str = "time",
    ) -> None:
        super().__init__(
            problem.start,
            problem.goal,
            solution.m_t,
            solution.m_p,
            duration,
            solution.normalized_peaks,
        )
        setattr_ = object.__setattr__
        setattr_(self, "problem", problem)
        setattr_(self, "solution", solution)
        setattr_(self, "joint_durations", frozen_array(solution.durations))
        setattr_(self, "sync_factors", frozen_array(sync_factors))
        setattr_(self, "solver", str(solver))
        setattr_(self, "sync", str(sync))

    def __repr__(self) -> str:
        return (
            f"Trajectory(n_dof={self.n_dof}, duration={self.duration:.6g} s, "
            f"solver={self.solver!r}, sync={self.sync!r})"
        )

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names, length n_dof."""
        return self.problem.joint_names

    @property
    def limits(self) -> FloatArray:
        """The limits the plan kept, shape (3, n_dof): velocity, acceleration, jerk.

        ``inf`` where a joint has no limit of that order.
        """
        p = self.problem
        return frozen_array([p.max_velocity, p.max_acceleration, p.max_jerk])

    @property
    def unsynchronized_peaks(self) -> FloatArray:
        """Peaks of each joint moving alone in its own minimal time, shape (3, n_dof).

        Rows: velocity (units/s), acceleration (units/s²), jerk (units/s³): the
        "before synchronization" columns of the paper's Table 2.
        """
        return frozen_array([self._peaks(r, self.joint_durations) for r in (1, 2, 3)])

    def plot(self, path: str | None = None, **kwargs: Any) -> Any:
        """Plot position, velocity, acceleration and jerk with the limits (needs ``plot`` extra).

        Imports matplotlib lazily; see :func:`beztraj.plots.plot_trajectory`.
        """
        import importlib

        # Imported here so that matplotlib stays out of the core.
        plots = importlib.import_module("beztraj.plots")
        return plots.plot_trajectory(self, path=path, **kwargs)
