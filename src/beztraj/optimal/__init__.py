"""The ``optimal`` profile family: time-optimal rest-to-rest motion from jerk segments.

Beyond the paper. :mod:`~beztraj.optimal.segments` holds the shared representation
(one joint's profile as segments of linear jerk, with exact states and certified
peaks).
"""

from __future__ import annotations
