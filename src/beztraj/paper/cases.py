"""The paper's cases and its printed results (Han, Song & Pak 2026).

Inputs are Table 1 (6-DOF robot) and Table 4 (single-axis stage); printed results
are Table 2 (peaks before and after synchronization), Table 3 (the "Present" row)
and the residual vibration of section 4.2. The printed values are kept here only
to be shown beside what beztraj computes; nothing in the planner reads them.
"""

from __future__ import annotations

import math

from beztraj.problem import Problem, make_problem
from beztraj.vibration import TABLE4_BASE

__all__ = [
    "CITATION",
    "ERRATA",
    "TABLE4_BASE",
    "table1_problem",
    "TABLE2_PRINTED",
    "TABLE3_PRESENT",
    "TABLE4",
    "table4_move",
    "VIBRATION_PRINTED_UM",
]

CITATION = (
    'C. J. Han, K. R. Song, S.-G. Pak, "New Trajectory Planning Based on Bezier Curve '
    'Using Particle Swarm Optimization", Journal of Climbing and Walking Robots, 2026, '
    "doi:10.47852/bonviewJCWR62026914"
)


def table1_problem() -> Problem:
    """Table 1: the 6-DOF case, radians.

    Examples
    --------
    >>> p = table1_problem()
    >>> p.n_dof, p.max_jerk.tolist()
    (6, [30.0, 40.0, 40.0, 20.0, 20.0, 20.0])
    """
    pi = math.pi
    return make_problem(
        start=[0.0, -pi / 6, 0.0, -pi / 3, 0.0, 0.0],
        goal=[2 * pi / 3, pi / 6, pi / 4, pi / 3, -pi / 4, pi / 6],
        max_velocity=[8, 10, 10, 5, 5, 5],
        max_acceleration=[10, 12, 12, 8, 8, 8],
        max_jerk=[30, 40, 40, 20, 20, 20],
        joint_names=[f"joint{i}" for i in range(1, 7)],
    )


#: Table 2 as printed: per joint, (velocity, acceleration, jerk) before and after
#: synchronization, rad/s, rad/s², rad/s³.
TABLE2_PRINTED: dict[str, tuple[tuple[float, float, float], ...]] = {
    "before": (
        (3.02, 7.02, 29.99),
        (2.1, 6.74, 40.0),
        (1.73, 6.15, 40.0),
        (2.64, 5.34, 20.0),
        (1.37, 3.85, 20.0),
        (1.04, 3.37, 20.0),
    ),
    "after": (
        (2.64, 5.36, 20.0),
        (1.32, 2.67, 10.0),
        (0.99, 2.02, 7.52),
        (2.64, 5.34, 20.0),
        (0.99, 2.00, 7.5),
        (0.66, 1.33, 5.0),
    ),
}

#: Table 3, row "Present": execution time (s) and maximum jerk (rad/s³, joints 1, 4).
TABLE3_PRESENT = {"execution_time": 1.6594, "max_jerk": 20.0}

#: Table 4 and section 4.2: the single-axis stage and its flexible base.
TABLE4 = {
    "distance": 0.8,  # m
    "max_velocity": 1.24,  # m/s
    "max_acceleration": 6.0,  # m/s^2
    "max_jerk": 80.0,  # m/s^3
    "mass_ratio": TABLE4_BASE.mass_ratio,  # m2 / m1
    "natural_frequency": TABLE4_BASE.natural_frequency,  # rad/s (24 Hz)
    "damping_ratio": TABLE4_BASE.damping_ratio,
    "duration": 1.0,  # s, both profiles of Fig 7
}


def table4_move() -> tuple[list[float], list[float], list[float], list[float], list[float]]:
    """Table 4 as ``(start, goal, max_velocity, max_acceleration, max_jerk)`` of one axis.

    Examples
    --------
    >>> table4_move()[1], table4_move()[4]
    ([0.8], [80.0])
    """
    t4 = TABLE4
    return (
        [0.0],
        [t4["distance"]],
        [t4["max_velocity"]],
        [t4["max_acceleration"]],
        [t4["max_jerk"]],
    )


#: Section 4.2: residual vibration peak-to-peak as printed, micrometres.
VIBRATION_PRINTED_UM = {"bezier": 2.6, "asymmetric-sine-jerk": 4.8}

#: The paper's errata, as the report lists them (see also README.md).
ERRATA = (
    "Eq 7, matrix M: the row for u⁶ is printed 210 −1260 3150 −4200 −3150 −1260 210; "
    "its fifth entry is +3150 (C(10,4)·C(6,2)). beztraj works in the Bernstein basis "
    "and never uses the matrix.",
    "Eq 22 drops ω_n from the damping term; the correct equation, used here, is "
    "ẍ + 2ξω_n ẋ + ω_n² x = (m₂/m₁)·a.",
    "Bounds: the paper allows 0 ≤ W_j ≤ 1, but du/dt_r at t_r = 1/2 is 1.5 − 2·m_t, so "
    "the time law runs backwards for m_t > 0.75 (Fig 1, dashed). beztraj searches "
    "m_t ∈ [0, 0.75], m_p ∈ [0, 1.5].",
    "Eq 12's last sentence and Table 2's caption say “acceleration” twice; the second "
    "means jerk. “Calculating Equation (9) using Equation (8) yields Equation (11)” "
    "means eq 10 with eq 8.",
    "Peaks must not be under-estimated: a maximum taken on sample points misses the "
    "true one between samples. beztraj certifies every peak (bracketing plus Newton "
    "refinement, checked against an independent oracle).",
    "APSO step scale: the paper does not relate α to the parameter ranges (m_t spans "
    "0.75, m_p spans 1.5). beztraj keeps the printed α_k = 0.7^k in raw parameter units.",
    "Fig 7/8 comparison profile: Wu et al.'s locally asymmetric 15-segment sine-jerk "
    "profile (α = 1, β = 0.972) is not specified in the paper; the sine-jerk profile "
    "here is the symmetric sine-jerk S-curve, so its residual vibration is not the "
    "paper's 4.8 µm.",
)
