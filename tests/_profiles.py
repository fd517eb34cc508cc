"""Hypothesis settings shared by the reliability tests (issue 6).

Profiles are registered, never loaded globally, so other test modules keep their own
settings. Each test builds its ``settings`` with ``parent=profile()``:

* ``beztraj-ci`` (default): derandomized, so CI runs the same examples every time,
  ``deadline=None`` because a plan's wall time varies on a shared machine;
* ``beztraj-long``: random, ten times the examples; select it with
  ``BEZTRAJ_HYPOTHESIS_PROFILE=beztraj-long pytest tests/test_properties.py``.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

_SUPPRESS = (HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much)

settings.register_profile(
    "beztraj-ci",
    derandomize=True,
    deadline=None,
    print_blob=True,
    database=None,
    suppress_health_check=_SUPPRESS,
)
settings.register_profile(
    "beztraj-long",
    derandomize=False,
    deadline=None,
    print_blob=True,
    suppress_health_check=_SUPPRESS,
)

#: Examples multiplier of the selected profile: 1 in CI, 10 for the long profile.
PROFILE_NAME = os.environ.get("BEZTRAJ_HYPOTHESIS_PROFILE", "beztraj-ci")
SCALE = 10 if PROFILE_NAME == "beztraj-long" else 1


def profile(max_examples: int) -> settings:
    """Settings of the selected profile with ``max_examples`` (times :data:`SCALE`)."""
    return settings(settings.get_profile(PROFILE_NAME), max_examples=max_examples * SCALE)
