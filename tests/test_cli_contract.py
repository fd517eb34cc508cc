"""The command line's exit-code contract (issue 6, item 5).

* 0: success;
* 2: bad input, exactly one line on stderr, ``beztraj: error: ...`` naming the field;
* 1: internal error, a message and a hint to report it; the traceback only with
  ``--debug``.

No output file is left behind on any failure. Each code is checked in a real
subprocess (``python -m beztraj.cli``) and in-process via
``beztraj.cli.main``.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from beztraj import cli

GOOD = {
    "start": [0.0, 0.5],
    "goal": [1.0, -0.5],
    "max_velocity": [1.0, 2.0],
    "max_acceleration": [2.0, 3.0],
    "max_jerk": [5.0, 6.0],
}

#: Bad inputs and the field the one stderr line must name.
BAD = [
    ({**GOOD, "max_jerk": [5.0, -1.0]}, [], "max_jerk[1]"),
    ({**GOOD, "goal": [1.0]}, [], "goal"),
    ({**GOOD, "start": [0.0, "x"]}, [], "start[1]"),
    ({**GOOD, "speed": 3}, [], "speed"),
    ({k: v for k, v in GOOD.items() if k != "max_velocity"}, [], "max_velocity"),
    ({**GOOD, "max_velocity": [1e-120, 1.0]}, [], "max_velocity[0]"),  # numerical range
    (GOOD, ["--dt", "0"], "--dt"),
    (GOOD, ["--solver", "nope"], "--solver"),
    (GOOD, ["--samples", "out.xlsx"], "--samples"),
]


def write_problem(folder: Path, doc) -> Path:
    path = folder / "problem.json"
    path.write_text(json.dumps(doc))
    return path


def run_subprocess(args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "beztraj.cli", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
    )


def leftovers(folder: Path, keep=("problem.json",)):
    return sorted(p.name for p in folder.iterdir() if p.name not in keep)


# --- exit 0 -------------------------------------------------------------------------
def test_success_subprocess(tmp_path):
    problem = write_problem(tmp_path, GOOD)
    proc = run_subprocess(["plan", str(problem), "--json", "--samples", "s.csv"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert json.loads(proc.stdout)["duration"] > 0.0
    assert leftovers(tmp_path) == ["s.csv"]


def test_success_in_process(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    problem = write_problem(tmp_path, GOOD)
    assert cli.main(["plan", str(problem), "--json"]) == 0
    out, err = capsys.readouterr()
    assert err == "" and json.loads(out)["solver"]


# --- exit 2 -------------------------------------------------------------------------
def _check_input_error(stderr: str, field: str):
    lines = stderr.splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith("beztraj: error: "), stderr
    assert field in lines[0], stderr
    assert "Traceback" not in stderr


@pytest.mark.parametrize("doc, extra, field", BAD)
def test_bad_input_in_process(tmp_path, capsys, monkeypatch, doc, extra, field):
    monkeypatch.chdir(tmp_path)
    problem = write_problem(tmp_path, doc)
    try:
        code = cli.main(["plan", str(problem), "--samples", "s.csv", *extra])
    except SystemExit as stop:  # argparse usage errors exit from the parser
        code = stop.code
    assert code == 2
    out, err = capsys.readouterr()
    _check_input_error(err, field)
    assert out == ""
    assert leftovers(tmp_path) == []  # neither s.csv nor a temporary file


@pytest.mark.parametrize("doc, extra, field", [BAD[5]])
def test_bad_input_subprocess(tmp_path, doc, extra, field):
    problem = write_problem(tmp_path, doc)
    proc = run_subprocess(["plan", str(problem), "--samples", "s.csv", *extra], tmp_path)
    assert proc.returncode == 2
    _check_input_error(proc.stderr, field)
    assert proc.stdout == ""
    assert leftovers(tmp_path) == []


def test_missing_file_and_unknown_command(tmp_path, capsys):
    assert cli.main(["plan", str(tmp_path / "absent.toml")]) == 2
    _check_input_error(capsys.readouterr().err, "PROBLEM")
    with pytest.raises(SystemExit) as stop:
        cli.main(["frobnicate"])
    assert stop.value.code == 2
    assert len(capsys.readouterr().err.splitlines()) == 1


# --- exit 1 -------------------------------------------------------------------------
def _boom(*args, **kwargs):
    raise RuntimeError("simulated internal failure")


def _check_internal(stderr: str, debug: bool):
    assert "beztraj: internal error: RuntimeError: simulated internal failure" in stderr
    assert "please report it" in stderr and "--debug" in stderr
    assert ("Traceback (most recent call last)" in stderr) is debug


@pytest.mark.parametrize("debug", [False, True])
@pytest.mark.parametrize("where", ["plan", "joint_trajectory_from_samples"])
def test_internal_error_in_process(tmp_path, capsys, monkeypatch, debug, where):
    # "joint_trajectory_from_samples" fails after the samples are encoded: the
    # all-or-nothing write must not leave s.csv behind either.
    monkeypatch.chdir(tmp_path)
    import beztraj.cli.plan as plan_cli

    monkeypatch.setattr(plan_cli, where, _boom)
    problem = write_problem(tmp_path, GOOD)
    argv = ["--debug"] * debug + ["plan", str(problem), "--samples", "s.csv", "--ros", "r.yaml"]
    assert cli.main(argv) == 1
    out, err = capsys.readouterr()
    _check_internal(err, debug)
    assert leftovers(tmp_path) == []


def _disk_full_on_fsync(monkeypatch, which):
    """Make the ``which``-th ``os.fsync`` fail as a full disk does (ENOSPC)."""
    import errno
    import os

    real_fsync = os.fsync
    calls = []

    def fsync(fd):
        calls.append(fd)
        if len(calls) == which:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real_fsync(fd)

    monkeypatch.setattr(os, "fsync", fsync)


@pytest.mark.parametrize(
    "which",
    [
        1,
        2,
    ],
)
def test_disk_full_while_writing_leaves_nothing(tmp_path, capsys, monkeypatch, which):
    monkeypatch.chdir(tmp_path)
    problem = write_problem(tmp_path, GOOD)
    _disk_full_on_fsync(monkeypatch, which)
    code = cli.main(["plan", str(problem), "--samples", "s.csv", "--ros", "r.yaml"])
    assert code == 2  # an OSError is reported as bad input naming the options
    _check_input_error(capsys.readouterr().err, "--samples")
    assert leftovers(tmp_path) == []


_SIMULATE = textwrap.dedent(
    """
    import sys
    import beztraj.cli.plan as plan_cli
    from beztraj.cli import main

    def boom(*args, **kwargs):
        raise RuntimeError("simulated internal failure")

    plan_cli.plan = boom
    sys.exit(main(sys.argv[1:]))
    """
)


@pytest.mark.parametrize("debug", [False, True])
def test_internal_error_subprocess(tmp_path, debug):
    problem = write_problem(tmp_path, GOOD)
    argv = ["--debug"] * debug + ["plan", str(problem), "--samples", "s.csv"]
    proc = subprocess.run(
        [sys.executable, "-c", _SIMULATE, *argv],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 1
    _check_internal(proc.stderr, debug)
    assert proc.stdout == ""
    assert leftovers(tmp_path) == []
