"""Python bad input is an InputError with one line naming the field (issue 14, item 5)."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

import beztraj
from beztraj.errors import InputError
from beztraj.problem import TIME_SCALE_RANGE, Problem


def _one_line(err: pytest.ExceptionInfo[InputError]) -> str:
    text = str(err.value)
    assert "\n" not in text
    return text


@pytest.mark.parametrize("field", range(5))
def test_masked_arrays_refused(field: int) -> None:
    args = [[0.0], [1.0], [1.0], [1.0], [1.0]]
    args[field] = np.ma.array(args[field], mask=[True])
    with pytest.raises(InputError, match="masked arrays are not accepted") as err:
        beztraj.plan(*args)
    _one_line(err)
    batch = [np.zeros((1, 1)), np.ones((1, 1)), [1.0], [1.0], [1.0]]
    batch[field] = np.ma.array(batch[field], mask=True)
    with pytest.raises(InputError, match="masked arrays are not accepted"):
        beztraj.plan_batch(*batch)


def test_apso_must_be_settings() -> None:
    with pytest.raises(InputError, match="^apso: must be an APSOSettings, got dict$"):
        beztraj.plan([0.0], [1.0], [1.0], [1.0], [1.0], solver="apso", apso={"n_particles": 3})


@pytest.mark.parametrize(
    "t", ["0.5", ["0.5"], [True], np.ma.array([0.5]), None, [[0.1], [0.2, 0.3]]]
)
def test_at_time_refuses_non_numbers(t: object) -> None:
    traj = beztraj.plan([0.0], [1.0], [1.0], [1.0], [1.0])
    with pytest.raises(InputError, match="^t: ") as err:
        traj.at_time(t)
    _one_line(err)


def test_sample_with_the_smallest_subnormal_dt() -> None:
    traj = beztraj.plan([0.0], [1.0], [1.0], [1.0], [1.0])
    with pytest.raises(InputError, match="^dt: 5e-324 s gives more than 50,000,000 samples"):
        traj.sample(5e-324)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -1.0, 1e-120])
def test_plan_problem_validates_a_hand_built_problem(bad: float) -> None:
    one = np.ones(1)
    problem = Problem(np.zeros(1), one, one, one, np.array([bad]), ("j1",))
    with pytest.raises(InputError, match=r"^max_jerk\[0\]: ") as err:
        beztraj.plan_problem(problem)
    _one_line(err)
    nan_goal = Problem(np.zeros(1), np.array([np.nan]), one, one, one, ("j1",))
    with pytest.raises(InputError, match=r"^goal\[0\]: must be finite"):
        beztraj.plan_problem(nan_goal)
    with pytest.raises(InputError, match="^problem: must be a beztraj Problem"):
        beztraj.plan_problem({"start": [0.0]})  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (np.nan, r"^max_jerk\[2, 1\]: must be finite, got nan$"),
        (-1.0, r"^max_jerk\[2, 1\]: must be > 0, got -1.0$"),
        (1e-120, r"^max_jerk\[2, 1\]: must be in \[1e-100, 1e\+100\]"),
    ],
)
def test_plan_batch_names_row_and_column(value: float, message: str) -> None:
    j = np.ones((3, 2))
    j[2, 1] = value
    with pytest.raises(InputError, match=message):
        beztraj.plan_batch(np.zeros((3, 2)), np.ones((3, 2)), np.ones(2), np.ones(2), j)


def test_plan_batch_time_scale_error_names_row_and_column() -> None:
    goal = np.ones((3, 2))
    goal[2, 1] = 1e30
    j = np.ones((3, 2))
    j[2, 1] = 1e-100
    with pytest.raises(InputError, match=r"^max_jerk\[2, 1\]: too small for"):
        beztraj.plan_batch(np.zeros((3, 2)), goal, np.full(2, 1e100), np.full(2, 1e100), j)


# Found by search: the exact time scale is past 1e40 s (in rationals) although its
# float evaluation rounds to 1e40 s exactly.
_PAST_THE_EDGE = [
    ([0.0], [1.0000000000000002e20], [1e100], [1e100], [1e-100]),
    ([0.0], [1.0000000000000003e20], [1e100], [1e100], [1e-100]),
    ([0.0], [1.0000000000000001e-20], [1e100], [1e-100], [1e100]),
]


@pytest.mark.parametrize("problem", _PAST_THE_EDGE)
def test_range_check_is_exact_at_the_edge(problem) -> None:
    start, goal, v, a, j = (x[0] for x in problem)
    d = Fraction(goal) - Fraction(start)
    bound = Fraction(TIME_SCALE_RANGE[1])
    assert d / Fraction(j) > bound**3 or d / Fraction(a) > bound**2  # exactly past
    assert max(d / v, math.sqrt(d / a), float(np.cbrt(d / j))) <= 1e40  # float: not
    with pytest.raises(InputError, match="too small for"):
        beztraj.plan(*problem)
    with pytest.raises(InputError, match=r"\[0, 0\]: too small for"):
        beztraj.plan_batch(*(np.array([x]) for x in problem[:2]), *problem[2:])


def test_range_check_accepts_the_edge_itself() -> None:
    """Exactly at the bound is inside (the range is inclusive)."""
    traj = beztraj.plan([0.0], [1e40], [1.0], [1e100], [1e100])
    assert math.isfinite(traj.duration)
