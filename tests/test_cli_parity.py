"""The command line does what the Python API does (issue 10, items 7 and 10)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import beztraj
from beztraj.cli import main

EXAMPLES = Path(__file__).parent.parent / "examples"
TWO_AXIS = EXAMPLES / "two_axis.json"
DOC = json.loads(TWO_AXIS.read_text())
ARGS = [DOC[k] for k in ("start", "goal", "max_velocity", "max_acceleration", "max_jerk")]


def run(capsys, *argv):
    try:
        code = main([str(a) for a in argv])
    except SystemExit as stop:
        code = stop.code
    out, err = capsys.readouterr()
    return code, out, err


def test_sync_phase(capsys):
    code, out, _ = run(capsys, "plan", TWO_AXIS, "--json", "--sync", "phase")
    assert code == 0
    doc = json.loads(out)
    ref = beztraj.plan(*ARGS, sync="phase", seed=1)
    assert doc["sync"] == "phase" and doc["duration"] == ref.duration
    assert [j["m_t"] for j in doc["joints"]] == ref.m_t.tolist()


def test_shaper(capsys):
    code, out, err = run(
        capsys,
        "plan",
        TWO_AXIS,
        "--json",
        "--shaper",
        "zv",
        "--natural-frequency",
        "150.8",
        "--damping-ratio",
        "0.03",
    )
    assert code == 0, err
    doc = json.loads(out)
    ref = beztraj.plan(*ARGS, shaper="zv", natural_frequency=150.8, damping_ratio=0.03)
    assert doc["shaper"] == "zv" and doc["duration"] == ref.duration
    assert [j["peak_jerk"] for j in doc["joints"]] == ref.peak_jerk.tolist()
    assert [j["name"] for j in doc["joints"]] == ["x", "y"]


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["--natural-frequency", "10"], "--natural-frequency: only used with --shaper"),
        (["--damping-ratio", "0.1"], "--damping-ratio: only used with --shaper"),
        (["--shaper", "zv"], "--natural-frequency: required with --shaper"),
        (["--shaper", "zvd", "--natural-frequency", "10", "--damping-ratio", "1.5"], "damping"),
        (["--sync", "both"], "--sync"),
        (["--shaper", "ei", "--natural-frequency", "10"], "--shaper"),
    ],
)
def test_shaper_and_sync_errors(tmp_path, capsys, argv, needle):
    out_file = tmp_path / "s.csv"
    code, out, err = run(capsys, "plan", TWO_AXIS, "--samples", out_file, *argv)
    assert code == 2 and out == "" and err.count("\n") == 1 and needle in err, err
    assert not out_file.exists()


def test_plot_takes_the_plan_options_and_prints_the_path(tmp_path, capsys):
    target = tmp_path / "p.png"
    code, out, err = run(
        capsys,
        "plot",
        TWO_AXIS,
        "-o",
        target,
        "--sync",
        "phase",
        "--normalized",
        "--velocity-scaling",
        "0.5",
    )
    assert code == 0, err
    assert out == f"wrote {target}\n" and target.stat().st_size > 0


def test_beztraj_alone_prints_usage_and_commands():
    proc = subprocess.run(
        [sys.executable, "-m", "beztraj.cli"], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.startswith("usage: beztraj")
    for command in ("plan", "paper", "plot", "vibration"):
        assert f"    {command}" in proc.stderr


# ----------------------------------------------------------------- plots


def _limit_lines(ax):
    return [ln for ln in ax.get_lines() if len(set(ln.get_ydata())) == 1 and ln.get_ydata()[0] != 0]


def test_shared_limits_stay_visible_per_joint():
    pytest.importorskip("matplotlib")
    from matplotlib.colors import to_hex

    traj = beztraj.plan([0, 0, 0], [1, 2, 1], [1, 1, 2], [2, 2, 2], [5, 5, 50])
    fig = traj.plot()
    velocity = fig.axes[1]
    lines = _limit_lines(velocity)
    at_one = [ln for ln in lines if ln.get_ydata()[0] == 1.0]
    # joints 1 and 2 share +1: two lines, two colours, dashes offset against each other
    assert len(at_one) == 2
    assert len({to_hex(ln.get_color()) for ln in at_one}) == 2
    # (matplotlib keeps the (offset, pattern) a line was given in _unscaled_dash_pattern)
    assert len({ln._unscaled_dash_pattern[0] for ln in at_one}) == 2
    # the legend is outside the axes (a figure legend)
    assert fig.legends and not any(ax.get_legend() for ax in fig.axes)


def test_normalized_plot_is_a_fraction_of_each_limit():
    pytest.importorskip("matplotlib")
    traj = beztraj.plan([0.0, 0.0], [1.0, 0.3], [1.0, 1.0], [2.0, 2.0], [5.0, 5000.0])
    fig = traj.plot(normalized=True)
    jerk_axis = fig.axes[3]
    curves = [ln for ln in jerk_axis.get_lines() if len(ln.get_ydata()) > 2]
    peak = [np.abs(ln.get_ydata()).max() for ln in curves]
    assert peak[0] == pytest.approx(traj.peak_jerk[0] / 5.0, rel=1e-3)
    assert peak[1] == pytest.approx(traj.peak_jerk[1] / 5000.0, rel=1e-3)
    assert {ln.get_ydata()[0] for ln in _limit_lines(jerk_axis)} == {1.0, -1.0}


@pytest.mark.parametrize(
    "options, needle",
    [
        ({"solver": "apso"}, r"^solver: 'apso' is not used with shaper"),
        ({"rng": np.random.default_rng(1)}, r"^rng: only used with solver='apso'"),
        ({"apso": beztraj.APSOSettings()}, r"^apso: only used with solver='apso'"),
        ({"sync": "phase"}, r"^sync: 'phase' is not available with shaper"),
        ({"seed": -1}, r"^seed: must be a non-negative integer"),
    ],
)
def test_shaped_plan_refuses_what_it_cannot_honour(options, needle):
    with pytest.raises(beztraj.InputError, match=needle):
        beztraj.plan(*ARGS, shaper="zv", natural_frequency=150.8, **options)


def test_shaped_plan_honours_names_scaling_and_bounds(tmp_path):
    # One shaped plan checked for everything plan() promises it (shaped plans are slow).
    shaped = beztraj.plan(
        *ARGS,
        joint_names=["x", "y"],
        shaper="zv",
        natural_frequency=150.8,
        velocity_scaling=0.5,
        min_position=[0.0, -0.2],
        max_position=[0.8, 0.1],
    )
    halved = [v * 0.5 for v in ARGS[2]]
    ref = beztraj.plan(
        ARGS[0], ARGS[1], halved, ARGS[3], ARGS[4], shaper="zv", natural_frequency=150.8
    )
    assert shaped.duration == ref.duration
    assert np.all(shaped.peak_velocity <= np.array(halved))
    assert shaped.joint_names == ("x", "y")
    np.testing.assert_array_equal(shaped.limits, [halved, ARGS[3], ARGS[4]])
    with pytest.raises(beztraj.InputError, match=r"^goal\[1\]: joint 'j2' at -0\.2 is below"):
        beztraj.plan(*ARGS, shaper="zv", natural_frequency=150.8, min_position=[0.0, -0.1])
    pytest.importorskip("matplotlib")
    fig = shaped.plot(tmp_path / "s.png", normalized=True)
    assert (tmp_path / "s.png").stat().st_size > 0
    assert [t.get_text() for t in fig.legends[0].get_texts()][:2] == ["x", "y"]


def test_cli_phase_with_shaper_is_refused(capsys):
    code, _, err = run(
        capsys, "plan", TWO_AXIS, "--sync", "phase", "--shaper", "zv", "--natural-frequency", "9"
    )
    assert code == 2 and "sync: 'phase' is not available with shaper" in err
