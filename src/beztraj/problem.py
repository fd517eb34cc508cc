"""The planning problem: validated start, goal and limits of ``n_dof`` joints.

Validation happens here, once, for every public entry point (Python API and
command line); the solvers trust a :class:`Problem`. Every failure is an
:class:`~beztraj.errors.InputError` whose one-line message names the field.

Numerical range
---------------
Results are certified (finite, every reported peak the supremum to a relative
``1e-12`` and within its limit) for every input that :func:`make_problem` accepts.
Units do not matter, only magnitudes; the accepted range, found by experiment and
by bounding every intermediate of eq 14 away from float overflow and underflow
(see ``docs/numerical_range.md``), is:

* positions: ``|start|, |goal| <= POSITION_MAX = 1e100`` (so ``goal - start`` is
  finite);
* limits: ``LIMIT_RANGE = [1e-100, 1e100]`` for ``max_velocity``,
  ``max_acceleration`` and ``max_jerk``;
* each moving joint (``goal != start``) has a time scale
  ``tau = max(|D| / v_max, sqrt(|D| / a_max), cbrt(|D| / j_max))`` in
  ``TIME_SCALE_RANGE = [1e-40, 1e40]`` s. Its minimal duration (eq 14) is between
  ``tau`` and ``15 tau``, since ``S_1 <= 4.1``, ``S_2 <= 79.4``, ``S_3 <= 3288`` over
  the parameter box, so ``T**3`` and every peak ``|D| S_r / T**r`` stay normal
  floats: no overflow, no underflow, no NaN.

* each moving joint has ``|goal - start| >= DISPLACEMENT_MIN = 1e-150``, so that
  its peaks stay normal floats even when the slowest joint sets ``T``.

A joint with ``start == goal`` exactly is stationary and needs no time scale.
Outside the range :func:`make_problem` raises an
:class:`~beztraj.errors.InputError` naming the field and the allowed range,
rather than returning a wrong number.
"""

from __future__ import annotations

import functools
import itertools
import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from beztraj._compat import cbrt
from beztraj._types import BoolArray, FloatArray
from beztraj.errors import InputError
from beztraj.timing import time_scales

__all__ = [
    "as_limit",
    "POSITION_MAX",
    "LIMIT_RANGE",
    "TIME_SCALE_RANGE",
    "DISPLACEMENT_MIN",
    "Problem",
    "make_problem",
    "as_vector",
    "as_seed",
    "check_numerical_range",
    "check_problem",
    "index_text",
]


#: Most joints one problem may have; far above any machine, low enough that a
#: hostile file cannot ask for gigabytes.
MAX_DOF = 10_000

#: Largest accepted ``|start|`` and ``|goal|``: ``goal - start`` then cannot overflow,
#: and with :data:`LIMIT_RANGE` every ratio of eq 14 is a normal float.
POSITION_MAX = 1e100
#: Accepted range of every limit (units/s, units/s², units/s³), inclusive.
LIMIT_RANGE: tuple[float, float] = (1e-100, 1e100)
#: Accepted range of a moving joint's time scale
#: ``max(|D|/v_max, sqrt(|D|/a_max), cbrt(|D|/j_max))``, s, inclusive. Durations
#: are at most 15 times the time scale, so ``T**3`` lies in ``[1e-120, 4e123]`` and
#: every peak ``|D| S_r / T**r`` is a normal float (``>= 1e-263``, see the docs).
TIME_SCALE_RANGE: tuple[float, float] = (1e-40, 1e40)
#: Smallest nonzero ``|goal - start|``: a joint slowed down to the longest duration
#: allowed (1.5e41 s) keeps peaks ``>= 1e-150 * 1.34 / (1.5e41)**3 ~ 1e-272``, normal
#: floats (below it its jerk peak would underflow to a subnormal or 0).
DISPLACEMENT_MIN = 1e-150

_LIMIT_NAMES = ("max_velocity", "max_acceleration", "max_jerk")
#: Why a masked array is refused: a masked entry has no value to plan with.
MASKED_MESSAGE = "masked arrays are not accepted (a masked entry has no value); pass .filled(...)"

#: Joints up to which :func:`make_problem` first tries :func:`_small_problem`: for a
#: few joints, float arithmetic beats the ~20 numpy calls of the general checks.
SMALL_DOF = 32
_PLAIN_NUMBER_TYPES = frozenset({float, int})
#: :func:`_small_problem` accepts only inputs this far (relative) inside every edge
#: of the numerical range, so rounding differences between its float arithmetic
#: and the array checks cannot change a verdict; inputs nearer an edge (and every
#: bad input) take the general checks, which name the problem.
_INNER_MARGIN = 1e-9


@dataclass(frozen=True, eq=False, slots=True)
class Problem:
    """A rest-to-rest move of ``n_dof`` joints under velocity, acceleration, jerk limits.

    Build it with :func:`make_problem`, which validates; the arrays are read-only.

    Attributes
    ----------
    start, goal : ndarray, shape (n_dof,)
        Positions (rad, m or any unit).
    max_velocity, max_acceleration, max_jerk : ndarray, shape (n_dof,)
        Limits > 0, in units/s, units/s², units/s³.
    joint_names : tuple of str, length n_dof
        Names used in tables and files; default ``j1 .. jN``.
    """

    start: FloatArray
    goal: FloatArray
    max_velocity: FloatArray
    max_acceleration: FloatArray
    max_jerk: FloatArray
    joint_names: tuple[str, ...]

    @property
    def n_dof(self) -> int:
        """Number of joints."""
        return int(self.start.shape[0])

    @property
    def displacement(self) -> FloatArray:
        """``goal - start``, shape (n_dof,)."""
        out: FloatArray = self.goal - self.start
        return out


def _is_number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _fast_vector(value: Any, n: int | None) -> FloatArray | None:
    """Convert the common, valid case in a few array operations.

    ``None`` sends the input through the item-by-item checks of :func:`as_vector`,
    which name the problem.
    """
    if type(value) in (list, tuple):
        if not 0 < len(value) <= MAX_DOF or any(type(x) not in (float, int) for x in value):
            return None
        try:
            out = np.array(value, dtype=np.float64)
        except OverflowError:
            return None
    elif isinstance(value, np.ndarray) and value.ndim == 1 and value.dtype.kind in "iuf":
        if not 0 < value.size <= MAX_DOF:
            return None
        out = value.astype(np.float64)  # a copy
    else:
        return None
    if (n is not None and out.size != n) or not np.isfinite(out).all():
        return None
    out.setflags(write=False)
    return out


def as_vector(name: str, value: ArrayLike, n: int | None = None) -> FloatArray:
    """Validate a 1-D vector of finite real numbers (booleans and strings refused).

    Parameters
    ----------
    name : str
        Field name used in the error message.
    value : array_like, shape (n,)
        A sequence of numbers or a 1-D numeric array.
    n : int, optional
        Required length.

    Returns
    -------
    ndarray, shape (n,)
        A read-only float64 copy.

    Raises
    ------
    InputError
        Naming ``name`` and the problem.

    Examples
    --------
    >>> as_vector("start", [0, 1.5]).tolist()
    [0.0, 1.5]
    >>> as_vector("start", [0, True])
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: start[1]: must be a number, got bool
    """
    if isinstance(value, np.ma.MaskedArray):
        raise InputError(f"{name}: {MASKED_MESSAGE}")
    fast = _fast_vector(value, n)
    if fast is not None:
        return fast
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in "iuf":
            raise InputError(f"{name}: must hold real numbers, got dtype {value.dtype}")
        items: Sequence[Any] = value.reshape(-1).tolist() if value.ndim == 1 else [value]
        if value.ndim != 1:
            raise InputError(f"{name}: must be a 1-D list of numbers, got shape {value.shape}")
    elif isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise InputError(f"{name}: must be a list of numbers, got {type(value).__name__}")
    else:
        items = value
    if len(items) == 0:
        raise InputError(f"{name}: must not be empty")
    if len(items) > MAX_DOF:
        raise InputError(f"{name}: has {len(items)} entries, more than the {MAX_DOF} allowed")
    for i, item in enumerate(items):
        if not _is_number(item):
            raise InputError(f"{name}[{i}]: must be a number, got {type(item).__name__}")
        try:
            as_float = float(item)
        except OverflowError:  # an int beyond 1.8e308, e.g. from a JSON or TOML file
            raise InputError(
                f"{name}[{i}]: must be finite, got an integer too large for a float"
            ) from None
        if not math.isfinite(as_float):
            raise InputError(f"{name}[{i}]: must be finite, got {as_float!r}")
    if n is not None and len(items) != n:
        raise InputError(f"{name}: has {len(items)} entries, expected {n} (one per joint)")
    out = np.array([float(x) for x in items], dtype=np.float64)
    out.setflags(write=False)
    return out


def as_limit(name: str, value: ArrayLike, n: int) -> FloatArray:
    """Validate a limit vector: ``n`` finite numbers, each ``> 0``.

    Examples
    --------
    >>> as_limit("max_jerk", [1, 0], 2)
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: max_jerk[1]: must be > 0, got 0.0
    """
    vec = as_vector(name, value, n)
    if not (vec > 0.0).all():
        bad = np.flatnonzero(vec <= 0.0)
        raise InputError(f"{name}[{bad[0]}]: must be > 0, got {float(vec[bad[0]])!r}")
    return vec


def as_seed(value: Any) -> int | None:
    """Validate a random seed: a non-negative int, or ``None``.

    Examples
    --------
    >>> as_seed(3)
    3
    """
    if value is None or (type(value) is int and value >= 0):
        return value
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise InputError(f"seed: must be a non-negative integer, got {type(value).__name__}")
    if int(value) < 0:
        raise InputError(f"seed: must be a non-negative integer, got {int(value)}")
    return int(value)


def make_problem(
    start: ArrayLike,
    goal: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    joint_names: Sequence[str] | None = None,
) -> Problem:
    """Validate inputs and build a :class:`Problem`.

    Parameters
    ----------
    start, goal : array_like, shape (n_dof,)
        Positions; any finite numbers, ``start == goal`` allowed per joint.
    max_velocity, max_acceleration, max_jerk : array_like, shape (n_dof,)
        Limits, finite and > 0 (units/s, units/s², units/s³).
    joint_names : sequence of str, optional
        Unique, non-empty names; default ``j1 .. jN``.

    Raises
    ------
    InputError
        One line naming the field, e.g. ``max_jerk[1]: must be > 0, got 0.0``.

    Examples
    --------
    >>> p = make_problem([0, 1], [1, 1], [1, 1], [2, 2], [3, 3])
    >>> p.joint_names, p.displacement.tolist()
    (('j1', 'j2'), [1.0, 0.0])
    >>> make_problem([0], [1], [1], [0], [1])
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: max_acceleration[0]: must be > 0, got 0.0
    """
    small = _small_problem((start, goal, max_velocity, max_acceleration, max_jerk), joint_names)
    if small is not None:
        return small
    start_v = as_vector("start", start)
    n = start_v.shape[0]
    goal_v = as_vector("goal", goal, n)
    limits = []
    for name, value in (
        ("max_velocity", max_velocity),
        ("max_acceleration", max_acceleration),
        ("max_jerk", max_jerk),
    ):
        limits.append(as_limit(name, value, n))
    _check_range(start_v, goal_v, limits)
    names = _joint_names(joint_names, n)
    return Problem(start_v, goal_v, limits[0], limits[1], limits[2], names)


def check_problem(problem: object) -> Problem:
    """Validate a :class:`Problem` built without :func:`make_problem`; returns a checked copy.

    Raises
    ------
    InputError
        If ``problem`` is not a :class:`Problem` or breaks a rule of
        :func:`make_problem` (naming the field).
    """
    if not isinstance(problem, Problem):
        raise InputError(f"problem: must be a beztraj Problem, got {type(problem).__name__}")
    return make_problem(
        problem.start,
        problem.goal,
        problem.max_velocity,
        problem.max_acceleration,
        problem.max_jerk,
        problem.joint_names,
    )


def _small_problem(vectors: tuple[Any, ...], joint_names: Sequence[str] | None) -> Problem | None:
    """:func:`make_problem` for a few joints given as plain numbers, or ``None``.

    Accepts only what the general checks accept: ``vectors`` (start, goal and the
    three limits) must each be a list or tuple of ``float``/``int`` or a 1-D real
    array, of one length ``n <= SMALL_DOF``, finite, and strictly inside the
    numerical range by ``_INNER_MARGIN``. ``None`` sends the input to the general
    checks (which raise for a bad input). The five vectors become one read-only
    ``(5, n)`` array whose rows the :class:`Problem` holds.
    """
    first = vectors[0]
    if type(first) in (list, tuple):
        n = len(first)
    elif type(first) is np.ndarray and first.ndim == 1:
        n = first.shape[0]
    else:
        return None
    if not 0 < n <= SMALL_DOF:
        return None
    plain = []
    for vec in vectors:
        kind = type(vec)
        if kind is list or kind is tuple:
            if len(vec) != n:
                return None
            plain.append(vec)
        elif kind is not np.ndarray or vec.shape != (n,) or vec.dtype.kind not in "iuf":
            return None
    if not set(map(type, itertools.chain.from_iterable(plain))) <= _PLAIN_NUMBER_TYPES:
        return None
    try:
        stacked = np.array(vectors, dtype=np.float64)
    except OverflowError:  # an int beyond the float range: the general checks name it
        return None
    lo = LIMIT_RANGE[0] * (1.0 + _INNER_MARGIN)
    hi = LIMIT_RANGE[1] * (1.0 - _INNER_MARGIN)
    t_lo = TIME_SCALE_RANGE[0] * (1.0 + _INNER_MARGIN)
    t_hi = TIME_SCALE_RANGE[1] * (1.0 - _INNER_MARGIN)
    d_min = DISPLACEMENT_MIN * (1.0 + _INNER_MARGIN)
    p_max = POSITION_MAX * (1.0 - _INNER_MARGIN)
    sqrt = math.sqrt
    # Every comparison is False for NaN, so non-finite values fall through to None.
    for q0, q1, v, a, j in zip(*stacked.tolist(), strict=True):
        if not (lo <= v <= hi and lo <= a <= hi and lo <= j <= hi):
            return None
        if not (-p_max <= q0 <= p_max and -p_max <= q1 <= p_max):
            return None
        dist = abs(q1 - q0)
        if dist != 0.0:
            tau = max(dist / v, sqrt(dist / a), cbrt(dist / j))
            if not (dist >= d_min and t_lo <= tau <= t_hi):
                return None
    names = _default_names(n) if joint_names is None else _joint_names(joint_names, n)
    stacked.setflags(write=False)
    return Problem(stacked[0], stacked[1], stacked[2], stacked[3], stacked[4], names)


@functools.lru_cache(maxsize=64)
def _default_names(n: int) -> tuple[str, ...]:
    """``("j1", ..., "jn")``."""
    return tuple(f"j{i + 1}" for i in range(n))


#: Relative distance to an edge under which the rule is decided in exact rationals:
#: the float time scale is within a few ulps of the exact one, far inside this.
_EXACT_MARGIN = 1e-12


def _float_scales(
    start: FloatArray, goal: FloatArray, limits: list[FloatArray]
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``|D|``, the three ratios of the time scale (shape (3, n)) and their maximum."""
    dist = np.abs(goal - start)
    scales = time_scales(dist, *limits)
    return dist, scales, scales.max(axis=0)


def _near_edge(dist: FloatArray, tau: FloatArray) -> BoolArray:
    """Moving joints whose float time scale or displacement is within the margin of an edge."""
    t_lo, t_hi = TIME_SCALE_RANGE
    margin = _EXACT_MARGIN
    near = np.zeros(dist.shape, dtype=bool)
    for edge, value in ((t_lo, tau), (t_hi, tau), (DISPLACEMENT_MIN, dist)):
        near |= np.abs(value - edge) <= margin * edge
    return near & (dist > 0.0)


def _exact_verdict(
    start: float, goal: float, v: float, a: float, j: float
) -> tuple[bool, bool, bool]:
    """``(tiny, too_long, too_short)`` of one joint in exact rational arithmetic.

    The documented rule itself: ``|D|`` is ``goal - start`` exactly, the bounds are
    the float constants as the rationals they are, and ``tau >= B`` is decided as
    ``|D| / limit >= B**r`` (r = 1, 2, 3), with no root taken.
    """
    dist = abs(Fraction(goal) - Fraction(start))
    if dist == 0:
        return False, False, False
    t_lo, t_hi = Fraction(TIME_SCALE_RANGE[0]), Fraction(TIME_SCALE_RANGE[1])
    ratios = [(dist / Fraction(limit), r) for limit, r in ((v, 1), (a, 2), (j, 3))]
    tiny = dist < Fraction(DISPLACEMENT_MIN)
    too_long = any(x > t_hi**r for x, r in ratios)
    too_short = all(x < t_lo**r for x, r in ratios)
    return tiny, too_long, too_short


def _scale_flags(
    start: FloatArray, goal: FloatArray, limits: list[FloatArray]
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray, BoolArray, BoolArray]:
    """``|D|``, ratios, ``tau`` and the masks ``tiny, too_long, too_short`` of every joint.

    Floats decide where the answer is clear; joints within ``_EXACT_MARGIN`` of an
    edge are decided in exact rationals (:func:`_exact_verdict`), so the check is
    the documented rule to the last bit.
    """
    t_lo, t_hi = TIME_SCALE_RANGE
    dist, scales, tau = _float_scales(start, goal, limits)
    moving = dist > 0.0
    tiny = moving & (dist < DISPLACEMENT_MIN)
    too_long = tau > t_hi
    too_short = moving & (tau < t_lo)
    for k in np.flatnonzero(_near_edge(dist, tau)):
        tiny[k], too_long[k], too_short[k] = _exact_verdict(
            float(start[k]), float(goal[k]), *(float(x[k]) for x in limits)
        )
    return dist, scales, tau, tiny, too_long, too_short


def _in_range(start: FloatArray, goal: FloatArray, limits: list[FloatArray]) -> bool:
    """Whether every rule of :func:`_check_range` holds (the fast, common answer)."""
    lo, hi = LIMIT_RANGE
    stacked = np.stack(limits)
    if not ((stacked >= lo).all() and (stacked <= hi).all()):
        return False
    if max(np.abs(start).max(), np.abs(goal).max()) > POSITION_MAX:
        return False
    _, _, _, tiny, too_long, too_short = _scale_flags(start, goal, limits)
    return not bool(np.any(tiny | too_long | too_short))


def check_numerical_range(
    start: FloatArray,
    goal: FloatArray,
    max_velocity: FloatArray,
    max_acceleration: FloatArray,
    max_jerk: FloatArray,
) -> None:
    """Refuse finite, positive-limit inputs outside the certified numerical range.

    For entry points that validate arrays themselves (batches): the arguments are
    float arrays of one shape, already finite with limits ``> 0``; they are checked
    element by element, and an error names the field and the index (``[row, col]``
    for 2-D arrays).

    Raises
    ------
    InputError
        Naming the field, the index and the allowed range.

    Examples
    --------
    >>> import numpy as np
    >>> one = np.ones(1)
    >>> check_numerical_range(0 * one, one, one, one, one)  # in range: returns None
    >>> try:
    ...     check_numerical_range(0 * one, one, one, one, 1e-120 * one)
    ... except ValueError as err:
    ...     print(str(err)[:45])
    max_jerk[0]: must be in [1e-100, 1e+100] (cer
    """
    shape = np.shape(start)
    limits = [np.ravel(x) for x in (max_velocity, max_acceleration, max_jerk)]
    _check_range(np.ravel(start), np.ravel(goal), limits, shape)


def index_text(k: int, shape: tuple[int, ...]) -> str:
    """The index of flat element ``k`` of an array of ``shape``, as ``"2"`` or ``"2, 1"``.

    Examples
    --------
    >>> index_text(7, (3, 3)), index_text(7, (9,))
    ('2, 1', '7')
    """
    return ", ".join(str(int(i)) for i in np.unravel_index(k, shape))


def _check_range(
    start: FloatArray,
    goal: FloatArray,
    limits: list[FloatArray],
    shape: tuple[int, ...] | None = None,
) -> None:
    """Refuse inputs outside the certified numerical range (see the module docstring).

    ``shape`` is the shape of the caller's arrays (flat inputs by default), for the
    index in the message.
    """
    if _in_range(start, goal, limits):
        return
    where = shape if shape is not None else start.shape
    for name, vec in (("start", start), ("goal", goal)):
        bad = np.flatnonzero(np.abs(vec) > POSITION_MAX)
        if bad.size:
            raise InputError(
                f"{name}[{index_text(int(bad[0]), where)}]: |{name}| must be <= {POSITION_MAX:g} "
                f"(certified numerical range), got {float(vec[bad[0]])!r}"
            )
    lo, hi = LIMIT_RANGE
    for name, vec in zip(_LIMIT_NAMES, limits, strict=True):
        bad = np.flatnonzero((vec < lo) | (vec > hi))
        if bad.size:
            raise InputError(
                f"{name}[{index_text(int(bad[0]), where)}]: must be in [{lo:g}, {hi:g}] "
                f"(certified numerical range), got {float(vec[bad[0]])!r}"
            )
    dist, scales, tau, tiny, too_long, too_short = _scale_flags(start, goal, limits)
    if tiny.any():
        k = int(np.flatnonzero(tiny)[0])
        raise InputError(
            f"goal[{index_text(k, where)}]: |goal - start| = {float(dist[k]):g} is nonzero but "
            f"below {DISPLACEMENT_MIN:g} (certified numerical range; use goal == start for a "
            "joint that does not move)"
        )
    t_lo, t_hi = TIME_SCALE_RANGE
    if too_long.any():
        k = int(np.flatnonzero(too_long)[0])
        name = _LIMIT_NAMES[int(np.argmax(scales[:, k]))]
        raise InputError(
            f"{name}[{index_text(k, where)}]: too small for |goal - start| = {float(dist[k]):g}: "
            f"the time scale max(|D|/v, sqrt(|D|/a), cbrt(|D|/j)) = {float(tau[k]):g} s "
            f"exceeds {t_hi:g} s (certified range [{t_lo:g}, {t_hi:g}] s)"
        )
    if too_short.any():
        k = int(np.flatnonzero(too_short)[0])
        raise InputError(
            f"goal[{index_text(k, where)}]: |goal - start| = {float(dist[k]):g} is too small "
            f"for the limits: the time scale max(|D|/v, sqrt(|D|/a), cbrt(|D|/j)) = "
            f"{float(tau[k]):g} s is below {t_lo:g} s (certified range [{t_lo:g}, {t_hi:g}] s; "
            "use goal == start for a joint that does not move)"
        )


def _joint_names(joint_names: Sequence[str] | None, n: int) -> tuple[str, ...]:
    if joint_names is None:
        return _default_names(n)
    if isinstance(joint_names, str) or not isinstance(joint_names, Sequence):
        raise InputError("joint_names: must be a list of strings")
    if len(joint_names) != n:
        raise InputError(f"joint_names: has {len(joint_names)} entries, expected {n}")
    for i, name in enumerate(joint_names):
        if not isinstance(name, str) or not name.strip():
            raise InputError(f"joint_names[{i}]: must be a non-empty string")
        if any(c in name for c in ',"\n\r'):
            raise InputError(f"joint_names[{i}]: must not contain commas, quotes or newlines")
    if len(set(joint_names)) != n:
        raise InputError("joint_names: names must be unique")
    return tuple(joint_names)
