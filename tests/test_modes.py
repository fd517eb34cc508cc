import math

import numpy as np
import pytest

from beztraj.errors import InputError
from beztraj.modes import DEFAULT_RESIDUAL_RATIO, Mode, as_modes


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"natural_frequency": 0.0}, "natural_frequency"),
        ({"natural_frequency": -3.0}, "natural_frequency"),
        ({"natural_frequency": math.inf}, "natural_frequency"),
        ({"natural_frequency": math.nan}, "natural_frequency"),
        ({"natural_frequency": "10"}, "natural_frequency"),
        ({"natural_frequency": 10.0, "damping_ratio": 1.0}, "damping_ratio"),
        ({"natural_frequency": 10.0, "damping_ratio": -0.1}, "damping_ratio"),
        ({"natural_frequency": 10.0, "damping_ratio": math.nan}, "damping_ratio"),
        ({"natural_frequency": 10.0, "tolerance": 0.5}, "tolerance"),
        ({"natural_frequency": 10.0, "tolerance": -0.01}, "tolerance"),
        ({"natural_frequency": 10.0, "tolerance": math.nan}, "tolerance"),
        ({"natural_frequency": 10.0, "max_residual": 0.0}, "max_residual"),
        ({"natural_frequency": 10.0, "max_residual": math.inf}, "max_residual"),
        ({"natural_frequency": 10.0, "joints": ()}, "joints"),
        ({"natural_frequency": 10.0, "joints": (-1,)}, "joints"),
        ({"natural_frequency": 10.0, "joints": 3}, "joints"),
        ({"natural_frequency": 10**400}, "natural_frequency"),
        ({"natural_frequency": 10.0, "damping_ratio": -(10**400)}, "damping_ratio"),
    ],
)
def test_bad_mode_names_the_field_in_one_line(kwargs, field):
    with pytest.raises(InputError) as err:
        Mode(**kwargs)
    message = str(err.value)
    assert message.startswith(f"{field}:")
    assert "\n" not in message


def test_mode_is_frozen_and_normalized():
    m = Mode(np.float64(150.8), 0, 0.1, joints=[0, "x"])
    assert type(m.natural_frequency) is float and m.damping_ratio == 0.0
    assert m.joints == (0, "x")
    with pytest.raises(AttributeError):
        m.tolerance = 0.2  # type: ignore[misc]
    assert m.applies_to(0) and m.applies_to(3, "x") and not m.applies_to(1, "y")
    assert Mode(10.0).applies_to(7)


def test_band_and_residual_bound():
    m = Mode(100.0, 0.05, 0.2)
    low, high = m.band
    assert math.isclose(low, 80.0) and math.isclose(high, 120.0)
    freqs = m.band_frequencies(5)
    assert freqs[0] == low and freqs[-1] == high and freqs.size == 5
    assert Mode(100.0).band_frequencies(5).tolist() == [100.0]
    # Scale-aware: relative to the static deflection a_max / omega^2.
    assert math.isclose(m.residual_bound(4.0), DEFAULT_RESIDUAL_RATIO * 4.0 / 100.0**2)
    assert Mode(100.0, tolerance=0.1, max_residual=1e-9).residual_bound(4.0) == 1e-9
    assert math.isclose(m.damped_frequency, 100.0 * math.sqrt(1 - 0.05**2))
    assert m.pole == complex(-5.0, m.damped_frequency)


def test_as_modes():
    assert as_modes(None) == ()
    assert len(as_modes([Mode(1.0), Mode(2.0)])) == 2
    with pytest.raises(InputError, match="^modes:"):
        as_modes([Mode(1.0), 3.0])
    with pytest.raises(InputError, match="^modes:"):
        as_modes("150")
