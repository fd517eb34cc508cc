r"""Accelerated particle swarm optimization of the shape ``(m_t, m_p)`` (eq 15-17).

Each particle is a shape; its cost is the minimal duration of eq 14. One update is

.. math:: x_i^{k+1} = (1 - \beta) x_i^k + \beta x_{gb}^k + \alpha_k (r - 0.5),
          \qquad \alpha_k = \alpha_0 \gamma^k,

with ``r`` uniform in ``[0, 1)`` per particle and coordinate, and positions clipped
to the parameter box. The paper's settings are the defaults: 50 particles,
30 iterations, :math:`\alpha_k = 0.7^k` (``alpha0 = 1``, ``gamma = 0.7``, ``k`` from
1), :math:`\beta = 0.5`.

The paper does not say how ``alpha`` relates to the parameter ranges (``m_t`` spans
0.75, ``m_p`` spans 1.5). By default the step is in raw parameter units, as printed;
``scale_to_bounds=True`` multiplies it by each coordinate's range instead.

The whole swarm of every joint is one array: an iteration is a single call of the
certified peak kernel on ``n_joints * n_particles`` shapes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from beztraj import bezier_profile, kernel
from beztraj.errors import InputError
from beztraj.solvers.solution import (
    STATIONARY_SHAPE,
    ShapeSolution,
    joint_durations,
    regimes_from_terms,
)
from beztraj.timing import JointMoves, limit_terms

__all__ = ["MAX_SWARM_SHAPES", "APSOSettings", "solve_apso"]


#: Most shapes one APSO iteration evaluates (particles times joints): the whole
#: swarm is one array, and the certified peak kernel needs about
#: ``_BYTES_PER_SHAPE`` of intermediates per shape, so this bounds an iteration
#: near 0.8 GB (the paper's 6 joints x 50 particles are 300 shapes).
MAX_SWARM_SHAPES = 100_000
#: Peak memory of :func:`beztraj.bezier_profile.normalized_peaks` per shape, bytes (measured).
_BYTES_PER_SHAPE = 8_000


@dataclass(frozen=True)
class APSOSettings:
    """Settings of the accelerated PSO (Han et al. 2026, section 4.1).

    Attributes
    ----------
    n_particles : int
        Swarm size (paper: 50).
    n_iterations : int
        Updates after the initial swarm (paper: 30).
    alpha0, alpha_decay : float
        Random step ``alpha_k = alpha0 * alpha_decay**k`` (paper: 1 and 0.7).
    beta : float
        Attraction to the global best, in ``(0, 1]`` (paper: 0.5).
    scale_to_bounds : bool
        Multiply the random step by each parameter's range (not in the paper).
    """

    n_particles: int = 50
    n_iterations: int = 30
    alpha0: float = 1.0
    alpha_decay: float = 0.7
    beta: float = 0.5
    scale_to_bounds: bool = False

    def __post_init__(self) -> None:
        for name in ("n_particles", "n_iterations"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise InputError(f"{name}: must be an integer >= 1, got {value!r}")
        if self.n_particles > MAX_SWARM_SHAPES:
            raise InputError(
                f"n_particles: must be <= {MAX_SWARM_SHAPES:,} (the peak kernel needs about "
                f"{_BYTES_PER_SHAPE // 1000} KB per particle and joint), got {self.n_particles:,}"
            )
        if self.n_particles * self.n_iterations > 10_000_000:
            raise InputError("n_particles: swarm too large (n_particles * n_iterations > 1e7)")
        for name, lo, hi in (("alpha0", 0.0, 10.0), ("alpha_decay", 0.0, 1.0), ("beta", 0.0, 1.0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InputError(f"{name}: must be a number, got {type(value).__name__}")
            if not lo <= float(value) <= hi:
                raise InputError(f"{name}: must be in [{lo}, {hi}], got {value!r}")


_LOWER = np.array([bezier_profile.M_T_BOUNDS[0], bezier_profile.M_P_BOUNDS[0]])
_UPPER = np.array([bezier_profile.M_T_BOUNDS[1], bezier_profile.M_P_BOUNDS[1]])


def solve_apso(
    limits: JointMoves, rng: np.random.Generator, settings: APSOSettings | None = None
) -> ShapeSolution:
    """Optimize every joint's shape with the accelerated PSO of eq 17.

    Parameters
    ----------
    limits : JointMoves
        ``|D|`` and limits, shape (n,).
    rng : numpy.random.Generator
        Source of all randomness (the global state is never used).
    settings : APSOSettings, optional
        Defaults to the paper's.

    Returns
    -------
    ShapeSolution
        With ``cost_history`` (n_iterations + 1, n) and ``best_path``.

    Examples
    --------
    >>> import numpy as np
    >>> one = np.ones(1)
    >>> sol = solve_apso(JointMoves(one, one, one, one), np.random.default_rng(0))
    >>> sol.cost_history.shape, bool(sol.durations[0] <= sol.cost_history[0, 0])
    ((31, 1), True)
    """
    settings = settings or APSOSettings()
    n = limits.distance.shape[0]
    p = settings.n_particles
    if n * p > MAX_SWARM_SHAPES:
        raise InputError(
            f"n_particles: {p:,} particles x {n} joints = {n * p:,} shapes per iteration, "
            f"more than the {MAX_SWARM_SHAPES:,} that fit in memory (about "
            f"{_BYTES_PER_SHAPE // 1000} KB each)"
        )
    width = _UPPER - _LOWER
    step_scale = width if settings.scale_to_bounds else np.ones(2)
    x = _LOWER + width * rng.random((n, p, 2))
    cost = joint_durations(x[..., 0], x[..., 1], limits)
    best = np.argmin(cost, axis=1)
    rows = np.arange(n)
    g = x[rows, best].copy()
    g_cost = cost[rows, best].copy()
    history = [g_cost.copy()]
    path = [g.copy()]
    for k in range(1, settings.n_iterations + 1):
        alpha = settings.alpha0 * settings.alpha_decay**k
        r = rng.random((n, p, 2))
        x = (1.0 - settings.beta) * x + settings.beta * g[:, None, :]
        x += alpha * step_scale * (r - 0.5)
        np.clip(x, _LOWER, _UPPER, out=x)
        cost = joint_durations(x[..., 0], x[..., 1], limits)
        best = np.argmin(cost, axis=1)
        improved = cost[rows, best] < g_cost
        g[improved] = x[rows[improved], best[improved]]
        g_cost[improved] = cost[rows[improved], best[improved]]
        history.append(g_cost.copy())
        path.append(g.copy())
    moving = limits.distance > 0.0
    m_t = np.where(moving, g[:, 0], STATIONARY_SHAPE[0])
    m_p = np.where(moving, g[:, 1], STATIONARY_SHAPE[1])
    peaks = kernel.normalized_peaks(m_t, m_p)
    terms = limit_terms(
        peaks, limits.distance, limits.max_velocity, limits.max_acceleration, limits.max_jerk
    )
    return ShapeSolution(
        m_t=m_t,
        m_p=m_p,
        durations=np.where(moving, g_cost, 0.0),
        normalized_peaks=peaks,
        evaluations=p * (settings.n_iterations + 1),
        regimes=regimes_from_terms(terms),
        cost_history=np.array(history),
        best_path=np.array(path),
    )
