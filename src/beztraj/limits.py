r"""Joint limits a real robot brings: precedence, scaling, position bounds, "no limit".

Pure functions over per-joint arrays, used by :func:`beztraj.plan`,
:func:`beztraj.plan_waypoints` and the command line, so that every route applies
the same rules:

* **Precedence** (:func:`tightest`): when several sources (problem file, MoveIt
  ``joint_limits.yaml``, URDF) give a limit for the same joint and quantity, the
  tightest one wins: the smallest ``max_velocity``, ``max_acceleration``,
  ``max_jerk`` and ``max_position``, the largest ``min_position``. A limit the user
  gave is never widened.
* **Scaling** (:func:`scale_limits`), as MoveIt does it: ``velocity_scaling`` and
  ``acceleration_scaling`` in ``(0, 1]`` multiply the velocity and acceleration
  limits; jerk is not scaled.
* **Position bounds** (:func:`position_bounds`, :func:`check_positions`): start,
  goal and every waypoint must lie in ``[min_position, max_position]``. Between
  two rest points every motion of the Bezier family is monotone in each joint
  (the path :math:`s(u)` is monotone for :math:`m_p \in [0, 1.5]` and the time law
  :math:`u(t)` for :math:`m_t \in [0, 0.75]`, see the guide's errata), and so is an
  input-shaped one (a convex combination of shifted monotone motions), so end
  points inside the bounds keep the whole motion inside them. A motion that may
  overshoot is checked on its certified position extremes
  (:func:`check_position_extremes`).
* **No limit** (:func:`finite_equivalent_limits`): a limit may be ``inf`` as long
  as each joint keeps one finite limit; the solvers then see a finite stand-in that
  can never bind, so their result is the one without that limit.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.problem import Problem, as_vector, make_problem

__all__ = [
    "LIMIT_FIELDS",
    "RobotProblem",
    "robot_problem",
    "broadcast_limit",
    "check_position_extremes",
    "check_positions",
    "check_scaling",
    "finite_equivalent_limits",
    "position_bounds",
    "scale_limits",
    "tightest",
]


#: The kinematic limits a plan takes, in the order of eq 14.
LIMIT_FIELDS = ("max_velocity", "max_acceleration", "max_jerk")

#: Upper bounds of the normalized peaks ``S_1, S_2, S_3`` over the whole parameter
#: box (a 151 x 301 grid gives 4.071, 79.34, 3287.6; the problem module's numerical
#: range uses the same bounds).
_S_UPPER = (4.1, 79.4, 3288.0)
#: Lower bounds of ``S_1, S_2, S_3`` for *any* rest-to-rest unit move in unit time:
#: the mean speed is 1, bang-bang acceleration needs 4, bang-bang jerk needs 32.
_S_LOWER = (1.0, 4.0, 32.0)
#: Factor by which a stand-in for an infinite limit stays slack for every shape:
#: its eq-14 term is at most half of the largest finite term.
_SLACK = 2.0


def _is_number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def tightest(values: Sequence[float | None], lowest: bool = True) -> float | None:
    """The tightest of the given values (``None`` = not given by that source).

    Parameters
    ----------
    values : sequence of float or None
        One entry per source.
    lowest : bool
        ``True`` for upper limits (velocity, acceleration, jerk, ``max_position``):
        the smallest wins. ``False`` for ``min_position``: the largest wins.

    Returns
    -------
    float or None
        ``None`` when no source gives a value.

    Examples
    --------
    >>> tightest([2.0, None, 1.5]), tightest([-2.9, -3.1], lowest=False), tightest([None])
    (1.5, -2.9, None)
    """
    given = [float(v) for v in values if v is not None]
    if not given:
        return None
    return min(given) if lowest else max(given)


def broadcast_limit(name: str, value: ArrayLike, n: int) -> ArrayLike:
    """A scalar limit repeated for ``n`` joints; anything else is returned unchanged.

    Validation happens afterwards, in :func:`beztraj.problem.make_problem`.

    Examples
    --------
    >>> broadcast_limit("max_jerk", 5.0, 3)
    [5.0, 5.0, 5.0]
    >>> broadcast_limit("max_jerk", [1.0, 2.0], 2)
    [1.0, 2.0]
    """
    if _is_number(value) or (isinstance(value, np.ndarray) and value.ndim == 0):
        return [float(value)] * n  # type: ignore[arg-type]
    return value


def check_scaling(name: str, value: Any) -> float:
    """Validate a MoveIt-style scaling factor: a number in ``(0, 1]``.

    Raises
    ------
    InputError
        Naming ``name``.

    Examples
    --------
    >>> check_scaling("velocity_scaling", 0.5)
    0.5
    >>> check_scaling("velocity_scaling", 1.5)
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: velocity_scaling: must be in (0, 1], got 1.5
    """
    if not _is_number(value):
        raise InputError(f"{name}: must be a number in (0, 1], got {type(value).__name__}")
    try:
        as_float = float(value)
    except OverflowError:
        raise InputError(f"{name}: must be in (0, 1], got an integer too large") from None
    if not 0.0 < as_float <= 1.0:
        raise InputError(f"{name}: must be in (0, 1], got {as_float!r}")
    return as_float


def scale_limits(
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    velocity_scaling: float,
    acceleration_scaling: float,
) -> tuple[ArrayLike, ArrayLike]:
    """Scale velocity and acceleration limits as MoveIt does (jerk is not scaled).

    Parameters
    ----------
    max_velocity, max_acceleration : array_like, shape (n_dof,)
        Limits, units/s and units/s² (validated later by ``make_problem``).
    velocity_scaling, acceleration_scaling : float
        Factors in ``(0, 1]``; 1 leaves the limits as given.

    Returns
    -------
    max_velocity, max_acceleration : array_like
        Unchanged objects for a factor of 1, else float arrays.

    Examples
    --------
    >>> v, a = scale_limits([2.0, 4.0], [10.0, 10.0], 0.5, 1.0)
    >>> v.tolist(), a
    ([1.0, 2.0], [10.0, 10.0])
    """
    v_factor = check_scaling("velocity_scaling", velocity_scaling)
    a_factor = check_scaling("acceleration_scaling", acceleration_scaling)
    return _scaled("max_velocity", max_velocity, v_factor), _scaled(
        "max_acceleration", max_acceleration, a_factor
    )


def _scaled(name: str, value: ArrayLike, factor: float) -> ArrayLike:
    if factor == 1.0:
        return value
    return as_vector(name, value, allow_infinite=True) * factor


def position_bounds(
    min_position: ArrayLike | None, max_position: ArrayLike | None, n: int
) -> tuple[FloatArray, FloatArray]:
    """Validate position bounds; ``None`` (or an entry ``-inf``/``inf``) means unbounded.

    Parameters
    ----------
    min_position, max_position : array_like, shape (n,), or scalar, optional
        Lowest and highest allowed position per joint (rad, m, ...).
    n : int
        Number of joints.

    Returns
    -------
    lower, upper : ndarray, shape (n,)
        Read-only; ``-inf`` and ``inf`` where a joint is unbounded.

    Raises
    ------
    InputError
        For NaN, a wrong length, ``min_position[k] > max_position[k]``, a
        ``min_position`` of ``+inf`` or a ``max_position`` of ``-inf``.

    Examples
    --------
    >>> lo, hi = position_bounds([-1.0, None], None, 2)
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: min_position[1]: must be a number, got NoneType
    >>> lo, hi = position_bounds([-1.0, -math.inf], 2.0, 2)
    >>> lo.tolist(), hi.tolist()
    ([-1.0, -inf], [2.0, 2.0])
    """
    out = []
    for name, value, unbounded in (
        ("min_position", min_position, -math.inf),
        ("max_position", max_position, math.inf),
    ):
        if value is None:
            vec = np.full(n, unbounded)
        else:
            vec = np.array(as_vector(name, broadcast_limit(name, value, n), n, allow_infinite=True))
            wrong = np.flatnonzero(vec == -unbounded)
            if wrong.size:
                raise InputError(f"{name}[{wrong[0]}]: must not be {float(vec[wrong[0]])!r}")
        vec.setflags(write=False)
        out.append(vec)
    lower, upper = out
    crossed = np.flatnonzero(lower > upper)
    if crossed.size:
        k = int(crossed[0])
        raise InputError(
            f"min_position[{k}]: {float(lower[k])!r} is above max_position[{k}] = "
            f"{float(upper[k])!r}"
        )
    return lower, upper


def check_positions(
    field: str,
    positions: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    joint_names: Sequence[str],
) -> None:
    """Refuse positions outside ``[lower, upper]``, naming the joint, value and limit.

    Parameters
    ----------
    field : str
        What the positions are (``"start"``, ``"goal"``, ``"waypoints[2]"``).
    positions, lower, upper : ndarray, shape (n,)
        Positions and bounds (``-inf``/``inf`` for none).
    joint_names : sequence of str, length n
        For the message.

    Raises
    ------
    InputError
        E.g. ``goal[0]: joint 'panda_joint1' at 4.0 is above its max_position 2.9671``.

    Examples
    --------
    >>> import numpy as np
    >>> check_positions("goal", np.array([4.0]), np.array([-2.9671]),
    ...                 np.array([2.9671]), ["panda_joint1"])
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: goal[0]: joint 'panda_joint1' at 4.0 is above its max_position 2.9671
    """
    below = positions < lower
    above = positions > upper
    if not (below.any() or above.any()):
        return
    k = int(np.flatnonzero(below | above)[0])
    value = float(positions[k])
    if below[k]:
        raise InputError(
            f"{field}[{k}]: joint {joint_names[k]!r} at {value!r} is below its "
            f"min_position {float(lower[k])!r}"
        )
    raise InputError(
        f"{field}[{k}]: joint {joint_names[k]!r} at {value!r} is above its "
        f"max_position {float(upper[k])!r}"
    )


def check_position_extremes(
    lowest: FloatArray,
    highest: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    joint_names: Sequence[str],
) -> None:
    """Refuse a motion whose certified position extremes leave ``[lower, upper]``.

    For motions that may overshoot between rest points (profiles that are not
    monotone); ``lowest``/``highest`` are the certified infimum and supremum of
    each joint's position over the motion, shape (n,).

    Raises
    ------
    InputError
        Naming the joint, the extreme and the bound.

    Examples
    --------
    >>> import numpy as np
    >>> try:
    ...     check_position_extremes(np.array([-0.1]), np.array([1.0]), np.array([0.0]),
    ...                             np.array([2.0]), ["x"])
    ... except ValueError as err:
    ...     print(err)
    motion[0]: joint 'x' reaches -0.1 between rest points, below its min_position 0.0
    """
    for k in range(len(joint_names)):
        if lowest[k] < lower[k]:
            raise InputError(
                f"motion[{k}]: joint {joint_names[k]!r} reaches {float(lowest[k])!r} between "
                f"rest points, below its min_position {float(lower[k])!r}"
            )
        if highest[k] > upper[k]:
            raise InputError(
                f"motion[{k}]: joint {joint_names[k]!r} reaches {float(highest[k])!r} between "
                f"rest points, above its max_position {float(upper[k])!r}"
            )


def finite_equivalent_limits(
    distance: FloatArray,
    max_velocity: FloatArray,
    max_acceleration: FloatArray,
    max_jerk: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    r"""Replace infinite limits by finite ones that can never bind (eq 14).

    For a joint with ``|D| > 0`` and finite limits of the other quantities, any
    shape's eq-14 time is at least
    :math:`T_{low} = \max(|D| \underline S_1/v, \sqrt{|D| \underline S_2/a},
    \sqrt[3]{|D| \underline S_3/j})` over its finite terms, with the lower bounds
    :math:`\underline S = (1, 4, 32)` of every rest-to-rest move. An infinite limit
    of order ``r`` is replaced by :math:`2 |D| \bar S_r / T_{low}^r` with the upper
    bounds :math:`\bar S` over the parameter box, so that its term is at most half
    of :math:`T_{low}` for every shape: eq 14, and hence every solver's optimum, is
    the one without that limit. A joint that does not move gets 1 for each infinite
    limit (its limits do not enter the plan).

    Parameters
    ----------
    distance : ndarray, shape (n,)
        ``|D|``, units.
    max_velocity, max_acceleration, max_jerk : ndarray, shape (n,)
        Limits > 0, ``inf`` allowed, at least one finite per joint.

    Returns
    -------
    max_velocity, max_acceleration, max_jerk : ndarray, shape (n,)
        The same arrays when all are finite, else finite copies.

    Examples
    --------
    >>> import numpy as np
    >>> one = np.ones(1)
    >>> v, a, j = finite_equivalent_limits(one, np.full(1, np.inf), 4 * one, 32 * one)
    >>> float(v[0])  # T_low = 1 s: the velocity term 4.1/8.2 = 0.5 s never binds
    8.2
    """
    limits = (max_velocity, max_acceleration, max_jerk)
    if all(np.isfinite(x).all() for x in limits):
        return max_velocity, max_acceleration, max_jerk
    dist = np.asarray(distance, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = [
            (dist * s_low / lim) ** (1.0 / order)
            for order, (s_low, lim) in enumerate(zip(_S_LOWER, limits, strict=True), start=1)
        ]
        t_low = np.maximum.reduce(terms)
        out = []
        for order, (s_up, lim) in enumerate(zip(_S_UPPER, limits, strict=True), start=1):
            stand_in = _SLACK * dist * s_up / t_low**order
            stand_in = np.where(dist > 0.0, stand_in, 1.0)
            out.append(np.where(np.isfinite(lim), lim, stand_in))
    return out[0], out[1], out[2]


#: Limit containers that are never broadcast (checked by type, which is fast).
_VECTOR_TYPES = (list, tuple, np.ndarray)


@dataclass(frozen=True, eq=False, slots=True)
class RobotProblem:
    """A validated problem with the position bounds it was checked against.

    Attributes
    ----------
    problem : Problem
        Start, goal and the limits the plan uses (after scaling).
    min_position, max_position : ndarray, shape (n_dof,), or None
        The bounds, ``-inf``/``inf`` where a joint has none; ``None`` when no bound
        was given at all.
    """

    problem: Problem
    min_position: FloatArray | None
    max_position: FloatArray | None


def _joint_count(start: ArrayLike) -> int:
    try:
        return len(start)  # type: ignore[arg-type]
    except TypeError:
        return 1  # a scalar start: make_problem names the problem


def robot_problem(
    start: ArrayLike,
    goal: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    joint_names: Sequence[str] | None = None,
    *,
    min_position: ArrayLike | None = None,
    max_position: ArrayLike | None = None,
    velocity_scaling: float = 1.0,
    acceleration_scaling: float = 1.0,
) -> RobotProblem:
    """Validate a move with the options a robot brings: scalar limits, scaling, bounds.

    Scalar limits are repeated for every joint (as ``plan_batch`` does), the
    velocity and acceleration limits are scaled (:func:`scale_limits`), the problem
    is validated by :func:`~beztraj.problem.make_problem`, and start and goal are
    checked against the position bounds (:func:`check_positions`).

    Raises
    ------
    InputError
        One line naming the field.

    Examples
    --------
    >>> rp = robot_problem([0.0, 0.0], [1.0, 2.0], 2.0, [4.0, 4.0], 30.0,
    ...                    max_position=[1.5, 3.0], velocity_scaling=0.5)
    >>> rp.problem.max_velocity.tolist(), rp.problem.max_jerk.tolist()
    ([1.0, 1.0], [30.0, 30.0])
    >>> robot_problem([0.0], [4.0], 2.0, 4.0, 30.0, max_position=2.9671)
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: goal[0]: joint 'j1' at 4.0 is above its max_position 2.9671
    """
    limits = [max_velocity, max_acceleration, max_jerk]
    # Plain checks first: this runs on every plan (a few microseconds matter).
    if not (
        type(max_velocity) in _VECTOR_TYPES
        and type(max_acceleration) in _VECTOR_TYPES
        and type(max_jerk) in _VECTOR_TYPES
    ):
        n = _joint_count(start)
        limits = [broadcast_limit(name, x, n) for name, x in zip(LIMIT_FIELDS, limits, strict=True)]
    if not (
        type(velocity_scaling) is float
        and type(acceleration_scaling) is float
        and velocity_scaling == 1.0
        and acceleration_scaling == 1.0
    ):
        limits[0], limits[1] = scale_limits(
            limits[0], limits[1], velocity_scaling, acceleration_scaling
        )
    problem = make_problem(start, goal, limits[0], limits[1], limits[2], joint_names)
    if min_position is None and max_position is None:
        return RobotProblem(problem, None, None)
    lower, upper = position_bounds(min_position, max_position, problem.n_dof)
    check_positions("start", problem.start, lower, upper, problem.joint_names)
    check_positions("goal", problem.goal, lower, upper, problem.joint_names)
    return RobotProblem(problem, lower, upper)
