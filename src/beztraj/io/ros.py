"""ROS 2 ``trajectory_msgs/msg/JointTrajectory`` documents, as YAML or JSON.

The document has the message's own field names, so it can be sent as-is, e.g.
``ros2 topic pub --once /arm_controller/joint_trajectory
trajectory_msgs/msg/JointTrajectory "$(cat traj.yaml)"``, or loaded with
``yaml.safe_load`` and copied field by field into a message::

    header: {stamp: {sec: 0, nanosec: 0}, frame_id: ''}
    joint_names: [joint1, ...]
    points:
    - positions: [...]        # units (rad or m), one per joint
      velocities: [...]       # units/s
      accelerations: [...]    # units/s²
      time_from_start: {sec: 0, nanosec: 0}

A zero header stamp means "start on receipt" to the joint trajectory controllers.
Points are the controller clock ``0, dt, 2 dt, ...`` closed by a point at exactly
the motion's duration (to the nanosecond of ``builtin_interfaces/Duration``), where
the positions are exactly the goal and the velocities and accelerations zero.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from beztraj.errors import InputError
from beztraj.io.atomic import write_file
from beztraj.io.export import Samples, check_output_path, sample_motion
from beztraj.motion import Motion, sample_count

__all__ = [
    "MAX_DOCUMENT_VALUES",
    "ROS_SUFFIXES",
    "check_document_size",
    "duration_message",
    "encode_joint_trajectory",
    "joint_trajectory",
    "joint_trajectory_from_samples",
    "require_yaml",
    "write_joint_trajectory",
]

#: File types ``--ros`` writes, by extension.
ROS_SUFFIXES = (".yaml", ".yml", ".json")

_NS_PER_S = 1_000_000_000
#: Most numbers (times and joint values) one JointTrajectory document may hold:
#: each costs about 100 bytes as a Python object and again as YAML text, so this
#: keeps a document near 1 GB (about 2,800 s of a 6-joint arm at 1 ms).
MAX_DOCUMENT_VALUES = 10_000_000


def check_document_size(duration: float, dt: float, n_dof: int) -> None:
    """Refuse, before sampling, a document above :data:`MAX_DOCUMENT_VALUES` (naming ``dt``)."""
    values = sample_count(duration, dt) * (1 + 3 * n_dof)
    if values > MAX_DOCUMENT_VALUES:
        raise InputError(
            f"dt: {dt!r} s gives a JointTrajectory of {values:,} numbers over {duration:g} s, "
            f"more than the {MAX_DOCUMENT_VALUES:,} a document may hold; use a larger dt"
        )


#: ``builtin_interfaces/Duration.sec`` is an int32.
_MAX_SEC = 2**31 - 1


def duration_message(seconds: float) -> dict[str, int]:
    """``builtin_interfaces/Duration`` of ``seconds``, rounded to the nearest nanosecond.

    Examples
    --------
    >>> duration_message(1.6594)
    {'sec': 1, 'nanosec': 659400000}
    >>> duration_message(0.0)
    {'sec': 0, 'nanosec': 0}
    """
    ns = round(float(seconds) * _NS_PER_S)
    sec, nanosec = divmod(ns, _NS_PER_S)
    if not 0 <= sec <= _MAX_SEC:
        raise InputError(f"time_from_start: {seconds!r} s does not fit a ROS Duration")
    return {"sec": int(sec), "nanosec": int(nanosec)}


def joint_trajectory_from_samples(samples: Samples) -> dict[str, Any]:
    """Build the JointTrajectory document from already sampled data.

    Samples whose time rounds to the nanosecond of the previous one are dropped
    (ROS requires strictly increasing ``time_from_start``); the last is kept.
    """
    ns = np.rint(samples.t * _NS_PER_S).astype(np.int64)
    keep = np.ones(ns.size, dtype=bool)
    keep[:-1] = ns[:-1] < ns[-1]  # never a point at or after the final one
    keep[1:-1] &= np.diff(ns[:-1]) > 0
    points = []
    for i in np.flatnonzero(keep):
        points.append(
            {
                "positions": samples.position[i].tolist(),
                "velocities": samples.velocity[i].tolist(),
                "accelerations": samples.acceleration[i].tolist(),
                "time_from_start": duration_message(float(samples.t[i])),
            }
        )
    return {
        "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
        "joint_names": list(samples.joint_names),
        "points": points,
    }


def joint_trajectory(motion: Motion, dt: float, joint_names: tuple[str, ...]) -> dict[str, Any]:
    """Sample ``motion`` every ``dt`` s into a JointTrajectory document.

    Parameters
    ----------
    motion : Motion
        A rest-to-rest motion of ``n_dof`` joints.
    dt : float
        Controller period, s (1 ms typical; 2 ms or 8 ms for some arms).
    joint_names : tuple of str, length n_dof
        The controller's joint names.

    Returns
    -------
    dict
        ``header``, ``joint_names``, ``points`` (see the module docstring); plain
        ``int``, ``float``, ``str``, ``list`` and ``dict`` only.
    """
    if dt < 1e-9:
        raise InputError(f"dt: {dt!r} s is below the 1 ns resolution of ROS time")
    check_document_size(motion.duration, dt, motion.n_dof)
    return joint_trajectory_from_samples(sample_motion(motion, dt, joint_names))


def encode_joint_trajectory(doc: dict[str, Any], suffix: str, field: str = "suffix") -> bytes:
    """Serialize ``doc`` for ``suffix`` (``.yaml``, ``.yml`` or ``.json``).

    ``field`` names the output in errors (another suffix, PyYAML missing).

    YAML is written by PyYAML's ``safe_dump`` (the ``yaml`` extra), with the
    numbers of each point on one line; floats keep ``repr`` precision.
    """
    if suffix == ".json":
        return (json.dumps(doc, allow_nan=False, indent=1) + "\n").encode("utf-8")
    if suffix in (".yaml", ".yml"):
        yaml = require_yaml(field)
        text: str = yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=1 << 16)
        return text.encode("utf-8")
    raise InputError(f"{field}: unknown file type {suffix!r}; use {', '.join(ROS_SUFFIXES)}")


def require_yaml(field: str) -> Any:
    """Import PyYAML or raise an :class:`InputError` naming ``field`` and the extra."""
    try:
        import yaml
    except ImportError:  # pragma: no cover - PyYAML is in the test environment
        raise InputError(f"{field}: YAML files need PyYAML: pip install 'beztraj[yaml]'") from None
    return yaml


def write_joint_trajectory(
    path: str | Path,
    motion: Motion,
    dt: float,
    joint_names: tuple[str, ...],
    field: str = "path",
) -> int:
    """Write the JointTrajectory document of ``motion`` to ``path`` atomically.

    ``field`` names ``path`` in error messages.

    Returns
    -------
    int
        The number of points written.
    """
    suffix = check_output_path(path, ROS_SUFFIXES, field)
    doc = joint_trajectory(motion, dt, joint_names)
    write_file(path, encode_joint_trajectory(doc, suffix, field), field)
    return len(doc["points"])
