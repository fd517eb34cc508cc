#!/usr/bin/env python3
"""Standalone fuzz targets for beztraj's input edges (issue 6).

Each target takes arbitrary bytes and must end in a valid result or an
``InputError``; any other exception is a bug (a crash for the fuzzer). Targets:

* ``json``, ``toml``: ``load_problem_file`` on the bytes as a file;
* ``yaml``: ``beztraj.io.moveit.parse_joint_limits`` (needs PyYAML);
* ``urdf``: ``beztraj.io.urdf.parse_urdf_limits``;
* ``plan``: the bytes as float64 start, goal and limits of 1-4 joints; a plan must
  be finite and within its limits.

Run with atheris (coverage-guided, ``pip install atheris``) if it is installed,
else with hypothesis (random and mutating)::

    python fuzz/fuzz_targets.py json --examples 20000
    python fuzz/fuzz_targets.py urdf --atheris -atheris_runs=100000

See ``fuzz/README.md``.
"""

from __future__ import annotations

import argparse
import math
import struct
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from beztraj.errors import InputError

_DIR = Path(tempfile.mkdtemp(prefix="beztraj-fuzz-"))


def _file_target(suffix: str) -> Callable[[bytes], None]:
    from beztraj.io.problem_file import load_problem_file

    def target(data: bytes) -> None:
        path = _DIR / f"input{suffix}"
        path.write_bytes(data)
        try:
            load_problem_file(path)
        except InputError as err:
            assert "\n" not in str(err)

    return target


def _text_target(load: Callable[[str], object]) -> Callable[[bytes], None]:
    def target(data: bytes) -> None:
        try:
            load(data.decode("utf-8", errors="replace"))
        except InputError as err:
            assert "\n" not in str(err)

    return target


def _plan_target(data: bytes) -> None:
    import beztraj

    values = [x for (x,) in struct.iter_unpack("<d", data[: len(data) // 8 * 8])]
    n = len(values) // 5
    if not 1 <= n <= 4:
        return
    start, goal, v, a, j = (values[i * n : (i + 1) * n] for i in range(5))
    try:
        traj = beztraj.plan(start, goal, v, a, j)
    except InputError as err:
        assert "\n" not in str(err)
        return
    assert math.isfinite(traj.duration)
    peaks = np.stack([traj.peak_velocity, traj.peak_acceleration, traj.peak_jerk])
    limits = np.stack([v, a, j])
    assert np.all(np.isfinite(peaks)) and np.all(peaks <= limits * (1 + 1e-9))


def targets() -> dict[str, Callable[[bytes], None]]:
    """Target name -> callable(bytes)."""
    out = {"json": _file_target(".json"), "toml": _file_target(".toml"), "plan": _plan_target}
    try:
        from beztraj.io.moveit import parse_joint_limits

        out["yaml"] = _text_target(parse_joint_limits)
    except ImportError:  # pragma: no cover - loader not present
        pass
    try:
        from beztraj.io.urdf import parse_urdf_limits

        out["urdf"] = _text_target(parse_urdf_limits)
    except ImportError:  # pragma: no cover
        pass
    return out


SEEDS = {
    "json": b'{"start": [0, 1], "goal": [1, 0], "max_velocity": [1, 2], '
    b'"max_acceleration": [3, 4], "max_jerk": [5, 6], "seed": 1}',
    "toml": b"start = [0.0]\ngoal = [1.0]\nmax_velocity = [1]\nmax_acceleration = [2]\n"
    b'max_jerk = [3]\nsolver = "exact"\n',
    "yaml": b"joint_limits:\n  a: {has_velocity_limits: true, max_velocity: 2.0}\n",
    "urdf": b'<robot name="r"><joint name="a" type="revolute"><limit velocity="1"/></joint>'
    b"</robot>",
    "plan": struct.pack("<5d", 0.0, 1.0, 1.0, 2.0, 5.0),
}


def run_hypothesis(target: Callable[[bytes], None], seed: bytes, examples: int) -> None:
    """Random bytes and random edits of ``seed``, ``examples`` times."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    edits = st.lists(st.tuples(st.integers(0, 4096), st.binary(max_size=8)), max_size=8)

    def mutated(pair: tuple[bytes, list[tuple[int, bytes]]]) -> bytes:
        data = bytearray(pair[0])
        for pos, chunk in pair[1]:
            pos = pos % (len(data) + 1)
            data[pos : pos + len(chunk) // 2] = chunk
        return bytes(data)

    inputs = st.one_of(st.binary(max_size=2048), st.tuples(st.just(seed), edits).map(mutated))

    @settings(
        max_examples=examples,
        deadline=None,
        database=None,
        suppress_health_check=list(HealthCheck),
    )
    @given(data=inputs)
    def fuzz(data: bytes) -> None:
        target(data)

    fuzz()


def main(argv: list[str] | None = None) -> int:
    """Run one fuzz target; exit 0 when no input crashed it."""
    parser = argparse.ArgumentParser(description="beztraj fuzz targets")
    parser.add_argument("target", choices=sorted(targets()))
    parser.add_argument("--examples", type=int, default=10_000, help="hypothesis examples")
    parser.add_argument("--atheris", action="store_true", help="use atheris (coverage-guided)")
    args, rest = parser.parse_known_args(argv)
    target = targets()[args.target]
    if args.atheris:
        import atheris  # type: ignore[import-not-found]

        atheris.Setup([sys.argv[0], *rest], target)
        atheris.Fuzz()
        return 0
    run_hypothesis(target, SEEDS[args.target], args.examples)
    print(f"fuzz {args.target}: {args.examples} examples, no crash")
    return 0


if __name__ == "__main__":
    sys.exit(main())
