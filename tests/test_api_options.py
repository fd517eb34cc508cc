"""plan() honours or refuses every option on every route (bezier, shaped, optimal, waypoints)."""

import math

import numpy as np
import pytest

import beztraj
from beztraj.errors import InputError

TABLE4 = ([0.0], [0.8], [1.24], [6.0], [80.0])


@pytest.mark.parametrize(
    ("options", "field"),
    [
        ({"solver": "apso"}, "solver"),
        ({"rng": np.random.default_rng(0)}, "rng"),
        ({"apso": beztraj.APSOSettings()}, "apso"),
        ({"shaper": "zv"}, "shaper"),
        ({"natural_frequency": 150.8}, "natural_frequency"),
        ({"damping_ratio": 0.03}, "damping_ratio"),
    ],
)
def test_optimal_refuses_bezier_options(options, field):
    with pytest.raises(InputError, match=rf"^{field}: "):
        beztraj.plan(*TABLE4, profile="optimal", **options)


def test_optimal_refuses_infinite_limit():
    with pytest.raises(InputError, match="inf"):
        beztraj.plan([0.0], [0.8], [math.inf], [6.0], [80.0], profile="optimal")


def test_optimal_position_bounds_checked_at_the_ends():
    with pytest.raises(InputError, match="max_position"):
        beztraj.plan(*TABLE4, profile="optimal", max_position=0.5)
    motion = beztraj.plan(*TABLE4, profile="optimal", min_position=0.0, max_position=0.8)
    low, high = motion.position_range
    assert low[0] >= 0.0 and high[0] <= 0.8


def test_optimal_scaling_applies():
    plain = beztraj.plan(*TABLE4, profile="optimal")
    slow = beztraj.plan(*TABLE4, profile="optimal", velocity_scaling=0.5)
    assert slow.duration > plain.duration
    assert slow.peak_velocity[0] <= 0.62 * (1 + 1e-12)


def test_waypoints_take_the_optimal_profile():
    tour = beztraj.plan_waypoints([[0.0], [0.8], [0.2]], [1.24], [6.0], [80.0], profile="optimal")
    assert len(tour.segments) == 2
    assert all(isinstance(leg, beztraj.OptimalMotion) for leg in tour.segments)
    single = beztraj.plan(*TABLE4, profile="optimal")
    assert tour.segments[0].duration == single.duration
    q, qd, _, _ = tour.at_time(tour.segments[0].duration)
    assert q[0] == 0.8 and qd[0] == 0.0


def test_waypoint_legs_check_position_bounds():
    with pytest.raises(InputError, match="max_position"):
        beztraj.plan_waypoints([[0.0], [0.8], [0.2]], [1.24], [6.0], [80.0], max_position=0.5)
