import math

import numpy as np
import pytest

import beztraj
from beztraj.errors import InputError

GOOD = dict(
    start=[0, 0], goal=[1, 2], max_velocity=[1, 1], max_acceleration=[1, 1], max_jerk=[1, 1]
)


def call(**changes):
    kwargs = {**GOOD, **changes}
    return beztraj.plan(
        kwargs.pop("start"),
        kwargs.pop("goal"),
        kwargs.pop("max_velocity"),
        kwargs.pop("max_acceleration"),
        kwargs.pop("max_jerk"),
        **kwargs,
    )


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"goal": [1]}, "goal: has 1 entries, expected 2"),
        ({"start": []}, "start: must not be empty"),
        ({"start": [0, math.nan]}, "start[1]: must be finite"),
        ({"goal": [0, math.inf]}, "goal[1]: must be finite"),
        ({"max_velocity": [1, -1]}, "max_velocity[1]: must be > 0"),
        ({"max_jerk": [0, 1]}, "max_jerk[0]: must be > 0"),
        ({"max_acceleration": [1, "2"]}, "max_acceleration[1]: must be a number, got str"),
        ({"start": [True, 0]}, "start[0]: must be a number, got bool"),
        ({"start": "01"}, "start: must be a list of numbers"),
        ({"start": 3.0}, "start: must be a list of numbers"),
        ({"start": [[0, 0]]}, "start[0]: must be a number, got list"),
        ({"start": np.zeros((2, 1))}, "start: must be a 1-D list"),
        ({"solver": "nope"}, "solver: unknown solver 'nope'"),
        ({"seed": -1}, "seed: must be a non-negative integer"),
        ({"seed": 1.5}, "seed: must be a non-negative integer"),
        ({"joint_names": ["a"]}, "joint_names: has 1 entries, expected 2"),
        ({"joint_names": ["a", "a"]}, "joint_names: names must be unique"),
        ({"joint_names": ["a", ""]}, "joint_names[1]: must be a non-empty string"),
        ({"rng": 3}, "rng: must be a numpy.random.Generator"),
    ],
)
def test_bad_input_names_the_field(changes, message):
    with pytest.raises(ValueError) as info:
        call(**changes)
    assert isinstance(info.value, InputError)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_bad_dt():
    traj = call()
    for dt in (0.0, -1.0, math.nan, math.inf, "a", True):
        with pytest.raises(InputError, match="dt"):
            traj.sample(dt)


def test_bad_time():
    traj = call()
    with pytest.raises(InputError, match="t: must be finite"):
        traj.at_time(math.nan)
    with pytest.raises(InputError, match="t: must be a number"):
        traj.at_time("x")


def test_numpy_inputs_accepted():
    traj = beztraj.plan(np.zeros(2), np.array([1, 2]), np.ones(2), np.ones(2), np.ones(2))
    assert traj.n_dof == 2


def test_bad_apso_settings():
    with pytest.raises(InputError, match="n_particles"):
        beztraj.APSOSettings(n_particles=0)
    with pytest.raises(InputError, match="beta"):
        beztraj.APSOSettings(beta=2.0)
