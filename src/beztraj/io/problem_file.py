"""Read a planning problem from a TOML or JSON file.

Keys: ``start``, ``goal``, ``max_velocity``, ``max_acceleration``, ``max_jerk``
(equal-length lists of numbers), optional ``joint_names``, ``solver``, ``seed``,
``min_position`` and ``max_position`` (position bounds per joint), and for the
``optimal`` family ``profile``, ``max_snap`` and ``[[modes]]`` tables (see
:mod:`beztraj.io.optimal_input`). Instead of ``start`` and ``goal`` a file may hold
``waypoints``, a list of two or more position rows (the first is the start, the
last the goal; the motion rests at each). A limit may be ``inf`` in TOML (no
limit), as long as each joint keeps a finite one. Unknown keys are an error, so a
typo is never ignored silently, and so is a JSON key given twice (as TOML refuses it).
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.io.optimal_input import check_profile, max_snap_from_value, modes_from_tables
from beztraj.modes import Mode
from beztraj.problem import Problem, as_seed, as_vector, make_problem
from beztraj.waypoints import as_waypoints

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib  # type: ignore[import-not-found, no-redef, unused-ignore]

__all__ = [
    "ProblemFile",
    "load_problem_file",
    "problem_from_mapping",
    "read_problem_document",
    "read_text_bounded",
]

#: Largest problem file read, bytes: far above any real problem, and a bound on
#: what a hostile file can make the parser do.
MAX_FILE_BYTES = 1 << 20

_REQUIRED = ("start", "goal", "max_velocity", "max_acceleration", "max_jerk")
_OPTIONAL = (
    "joint_names",
    "solver",
    "seed",
    "min_position",
    "max_position",
    "waypoints",
    "profile",
    "max_snap",
    "modes",
)


@dataclass(frozen=True)
class ProblemFile:
    """A validated problem and the options the file set (``None`` when absent).

    Attributes
    ----------
    problem : Problem
        The move; for a waypoint file, from the first waypoint to the last.
    solver : str or None
    seed : int or None
    waypoints : ndarray, shape (k, n_dof), or None
        The waypoint rows (``k >= 2``) when the file gives ``waypoints``.
    min_position, max_position : list of float, or None
        Position bounds per joint (``-inf``/``inf`` where none).
    velocity_scaling, acceleration_scaling : float or None
        Scaling defaults from a MoveIt ``joint_limits.yaml`` (set by the command
        line's loader; a problem file has none).
    """

    problem: Problem
    solver: str | None
    seed: int | None
    waypoints: FloatArray | None = None
    min_position: list[float] | None = None
    max_position: list[float] | None = None
    velocity_scaling: float | None = None
    acceleration_scaling: float | None = None
    #: The profile family (``"bezier"`` or ``"optimal"``), its snap limit and modes
    #: (:mod:`beztraj.io.optimal_input`).
    profile: str | None = None
    max_snap: float | list[float] | None = None
    modes: tuple[Mode, ...] = ()


def read_text_bounded(path: str | Path, field: str = "PROBLEM") -> str:
    """Read a UTF-8 text file of at most ``MAX_FILE_BYTES``; errors name ``field``."""
    p = Path(path)
    try:
        with p.open("rb") as fh:
            data = fh.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise InputError(f"{field}: no such file: {str(p)!r}") from None
    except IsADirectoryError:
        raise InputError(f"{field}: is a directory, not a file: {str(p)!r}") from None
    except OSError as err:
        raise InputError(f"{field}: cannot read {str(p)!r}: {err.strerror}") from None
    if len(data) > MAX_FILE_BYTES:
        raise InputError(f"{field}: file larger than {MAX_FILE_BYTES} bytes: {str(p)!r}")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(f"{field}: not UTF-8 text: {str(p)!r}") from None


def _reject_constant(name: str) -> Any:
    raise InputError(f"PROBLEM: JSON constant {name} is not a finite number")


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """A JSON object's pairs as a dict; a key given twice is an error (TOML refuses it too)."""
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise InputError(f"{key}: key given twice in the JSON file")
        out[key] = value
    return out


def read_problem_document(path: str | Path) -> Any:
    """Parse a ``.toml`` or ``.json`` problem file into its document, unvalidated.

    Raises
    ------
    InputError
        For an unreadable, oversized or malformed file, or an unknown suffix.
    """
    p = Path(path)
    text = read_text_bounded(p)
    suffix = p.suffix.lower()
    try:
        if suffix == ".toml":
            return tomllib.loads(text)
        if suffix == ".json":
            return json.loads(text, parse_constant=_reject_constant, object_pairs_hook=_unique_keys)
    except tomllib.TOMLDecodeError as err:
        raise InputError(f"PROBLEM: invalid TOML: {str(err).splitlines()[0]}") from None
    except json.JSONDecodeError as err:
        raise InputError(f"PROBLEM: invalid JSON: {err.msg} at line {err.lineno}") from None
    except RecursionError:
        raise InputError("PROBLEM: nested too deeply") from None
    except InputError:
        raise  # already one line naming the key (a duplicate, a NaN constant)
    except ValueError as err:  # e.g. an integer of more than 4300 digits
        raise InputError(f"PROBLEM: unreadable number: {str(err).splitlines()[0]}") from None
    raise InputError(f"PROBLEM: unknown file type {suffix!r}; use .toml or .json")


def load_problem_file(path: str | Path) -> ProblemFile:
    """Load and validate a ``.toml`` or ``.json`` problem file.

    Raises
    ------
    InputError
        For an unreadable or malformed file, a missing or unknown key, or any bad
        value (the message names the key).
    """
    return problem_from_mapping(read_problem_document(path))


def problem_from_mapping(data: Any) -> ProblemFile:
    """Validate a parsed problem document (a mapping of the keys above)."""
    if not isinstance(data, dict):
        raise InputError("PROBLEM: top level must be a table/object of keys")
    unknown = sorted(set(data) - set(_REQUIRED) - set(_OPTIONAL))
    if unknown:
        allowed = ", ".join(_REQUIRED + _OPTIONAL)
        raise InputError(f"{unknown[0]}: unknown key (allowed: {allowed})")
    waypoints = None
    if "waypoints" in data:
        both = [key for key in ("start", "goal") if key in data]
        if both:
            raise InputError(f"{both[0]}: give either waypoints or start and goal, not both")
        waypoints = as_waypoints(data["waypoints"])
        data = {**data, "start": list(waypoints[0]), "goal": list(waypoints[-1])}
    for key in _REQUIRED:
        if key not in data:
            raise InputError(f"{key}: missing required key")
    for key in _REQUIRED:
        value = data[key]
        if isinstance(value, float) and not math.isfinite(value):
            raise InputError(f"{key}: must be a list of numbers")
    problem = make_problem(
        data["start"],
        data["goal"],
        data["max_velocity"],
        data["max_acceleration"],
        data["max_jerk"],
        joint_names=data.get("joint_names"),
    )
    solver = data.get("solver")
    if solver is not None and not isinstance(solver, str):
        raise InputError(f"solver: must be a string, got {type(solver).__name__}")
    bounds = []
    for key in ("min_position", "max_position"):
        value = data.get(key)
        bounds.append(
            None
            if value is None
            else as_vector(key, value, problem.n_dof, allow_infinite=True).tolist()
        )
    profile = None if data.get("profile") is None else check_profile(data["profile"])
    max_snap = None if data.get("max_snap") is None else max_snap_from_value(data["max_snap"])
    modes = modes_from_tables(data["modes"]) if "modes" in data else ()
    return ProblemFile(
        problem,
        solver,
        as_seed(data.get("seed")),
        waypoints,
        bounds[0],
        bounds[1],
        profile=profile,
        max_snap=max_snap,
        modes=modes,
    )
