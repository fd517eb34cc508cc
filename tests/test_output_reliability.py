"""Reliable outputs (issue 14, items 2 and 3): ranges, memory bounds, streaming, atomicity.

Every fault here was reproduced on the code before the fix: each test fails there.
"""

from __future__ import annotations

import json
import os
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import beztraj
from beztraj import motion as motion_module
from beztraj.cli import main
from beztraj.errors import InputError
from beztraj.io import atomic
from beztraj.io.export import encode_samples, read_samples, sample_motion, write_samples
from beztraj.shaping import make_shaper, plan_shaped
from beztraj.solvers import APSOSettings

EXAMPLES = Path(__file__).parent.parent / "examples"
PAPER_TOML = EXAMPLES / "paper_6dof.toml"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def long_move() -> beztraj.Trajectory:
    """A 44,668 s move: 44.7 M samples at 1 ms, under the 50 M sample cap."""
    traj = beztraj.plan([0.0], [1.0], [1.0], [1.0], [1.0])
    scale = 44_668.0 / traj.duration
    return beztraj.plan([0.0], [scale**3], [scale**2], [scale], [1.0])


# --- item 2: range checks -----------------------------------------------------------
@pytest.mark.parametrize("value", [1e-310, 1e-31, 1e31, 1e308])
def test_natural_frequency_outside_the_range(value: float) -> None:
    with pytest.raises(InputError, match=r"^natural_frequency: must be in \[1e-30, 1e\+30\]"):
        beztraj.plan([0.0], [1.0], [1.0], [1.0], [1.0], shaper="zv", natural_frequency=value)


def test_damping_ratio_range() -> None:
    with pytest.raises(InputError, match=r"^damping_ratio: .*\[0, 0.99\]"):
        make_shaper("zvd", 10.0, 0.995)
    shaper = make_shaper("zvd", 10.0, 0.99)
    assert min(shaper.amplitudes) > 0.0


def test_cli_vibration_natural_frequency_one_line(capsys) -> None:
    code, out, err = run(capsys, "vibration", "--natural-frequency", "1e-310")
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("beztraj: error: --natural-frequency: ")


@pytest.mark.parametrize("omega", [1e-30, 1e30])
def test_shaped_plan_at_the_frequency_edges(omega: float) -> None:
    m = plan_shaped([0.0], [1.0], [1.0], [1.0], [1.0], shaper="zvd", natural_frequency=omega)
    assert np.isfinite(m.duration) and m.duration >= m.inner.duration + m.shaper.delay
    assert np.all(np.isfinite(m.certified_peaks)) and np.all(m.certified_peaks > 0.0)
    assert np.all(m.certified_peaks <= np.ones((3, 1)))
    q, *rest = m.at_time(np.array([0.0, m.duration]))
    assert q[:, 0].tolist() == [0.0, 1.0] and all(np.all(x == 0.0) for x in rest)


def test_shaped_duration_is_never_below_the_exact_sum() -> None:
    """A delay far longer than the move: the sum rounds, the duration rounds up."""
    m = plan_shaped([0.0], [1.0], [1e10], [1e10], [1e10], shaper="zv", natural_frequency=1e-9)
    from fractions import Fraction

    assert Fraction(m.duration) >= Fraction(m.inner.duration) + Fraction(m.shaper.delay)
    assert m.at_time(m.duration)[0].tolist() == [1.0]


def test_apso_sizes_bounded_before_allocating() -> None:
    with pytest.raises(InputError, match="^n_particles: must be <= 100,000"):
        APSOSettings(n_particles=10_000_000, n_iterations=1)
    settings = APSOSettings(n_particles=40_000, n_iterations=1)
    with pytest.raises(InputError, match="^n_particles: 40,000 particles x 3 joints"):
        beztraj.plan(
            [0.0] * 3, [1.0] * 3, [1.0] * 3, [1.0] * 3, [1.0] * 3, solver="apso", apso=settings
        )


@pytest.mark.parametrize("dt", [5e-324, 1e-300])
def test_subnormal_dt_is_bad_input(dt: float) -> None:
    traj = beztraj.plan([0.0], [1.0], [1.0], [1.0], [1.0])
    with pytest.raises(InputError, match="^dt: "):
        traj.sample(dt)


# --- item 2: memory bounds and streaming --------------------------------------------
def test_long_move_sampling_is_bounded_before_allocating(long_move) -> None:
    assert long_move.duration == pytest.approx(44_668.0, rel=1e-9)
    assert motion_module.sample_count(long_move.duration, 0.001) < motion_module.MAX_SAMPLES
    with pytest.raises(InputError, match="^dt: 44,668,00[0-9] samples of 1 joint"):
        long_move.sample(0.001)


def test_cli_long_move_npz_and_ros_refused_before_writing(tmp_path, capsys) -> None:
    problem = tmp_path / "long.json"
    traj = beztraj.plan([0.0], [1.0], [1.0], [1.0], [1.0])
    s = 44_668.0 / traj.duration
    problem.write_text(
        json.dumps(
            {
                "start": [0.0],
                "goal": [s**3],
                "max_velocity": [s**2],
                "max_acceleration": [s],
                "max_jerk": [1.0],
            }
        )
    )
    for option, name in (("--samples", "x.npz"), ("--ros", "x.yaml")):
        code, _, err = run(capsys, "plan", problem, option, tmp_path / name)
        assert code == 2 and err.count("\n") == 1, err
        assert "--dt" in err or "dt:" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["long.json"]


def test_csv_and_json_stream_in_chunks(tmp_path, monkeypatch) -> None:
    traj = beztraj.plan([0.0, 1.0], [1.0, -2.0], [1.0, 2.0], [2.0, 3.0], [5.0, 7.0])
    dt = traj.duration / 3000.3
    whole = sample_motion(traj, dt, traj.joint_names)
    monkeypatch.setattr(motion_module, "CHUNK_VALUES", 9 * 997)  # many chunks, ragged end
    for suffix in (".csv", ".json"):
        path = tmp_path / f"x{suffix}"
        write_samples(path, traj, dt, traj.joint_names)
        assert path.read_bytes() == encode_samples(whole, suffix)
    doc = json.loads((tmp_path / "x.json").read_text())
    np.testing.assert_array_equal(np.array(doc["position"]), whole.position)
    np.testing.assert_array_equal(read_samples(tmp_path / "x.csv").jerk, whole.jerk)


def test_csv_export_memory_does_not_grow_with_length(tmp_path) -> None:
    """120,000 rows: the whole table as Python strings would be ~50 MB."""
    traj = beztraj.plan([0.0], [1.0], [1.0], [1.0], [1.0])
    dt = traj.duration / 120_000
    tracemalloc.start()
    try:
        write_samples(tmp_path / "x.csv", traj, dt, traj.joint_names)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert (tmp_path / "x.csv").stat().st_size > 8_000_000
    assert peak < 16_000_000


# --- item 3: all or nothing ---------------------------------------------------------
def _fail_on(monkeypatch, name: str) -> None:
    real = os.replace

    def replace(src, dst, *args, **kwargs):
        if Path(dst).name == name:
            raise PermissionError(1, "Operation not permitted")
        return real(src, dst, *args, **kwargs)

    monkeypatch.setattr(os, "replace", replace)


@pytest.mark.parametrize("existing", [False, True])
def test_failed_rename_restores_earlier_outputs(tmp_path, capsys, monkeypatch, existing) -> None:
    ok, locked = tmp_path / "ok.csv", tmp_path / "locked.yaml"
    if existing:
        ok.write_bytes(b"old samples\n")
        locked.write_bytes(b"old ros\n")
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    _fail_on(monkeypatch, "locked.yaml")
    code, _, err = run(capsys, "plan", PAPER_TOML, "--samples", ok, "--ros", locked)
    assert code == 2 and err.count("\n") == 1
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_write_files_restores_on_any_rename_failure(tmp_path, monkeypatch) -> None:
    names = ["a.txt", "b.txt", "c.txt"]
    (tmp_path / "b.txt").write_bytes(b"b before")
    _fail_on(monkeypatch, "c.txt")
    with pytest.raises(PermissionError):
        atomic.write_files([(tmp_path / n, n.encode(), "out") for n in names])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.txt"]
    assert (tmp_path / "b.txt").read_bytes() == b"b before"


def test_longest_valid_name_is_written(tmp_path, capsys) -> None:
    name = "x" * (255 - len(".csv")) + ".csv"
    code, _, err = run(capsys, "plan", PAPER_TOML, "--samples", tmp_path / name)
    assert code == 0, err
    assert [p.name for p in tmp_path.iterdir()] == [name]


def test_name_over_255_bytes_is_bad_input(tmp_path, capsys) -> None:
    name = "é" * 126 + ".csv"  # 256 bytes in UTF-8
    code, out, err = run(capsys, "plan", PAPER_TOML, "--samples", tmp_path / name)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "--samples: file name is 256 bytes" in err
    assert list(tmp_path.iterdir()) == []


def test_symlinked_output_is_followed(tmp_path, capsys) -> None:
    real = tmp_path / "real" / "traj.csv"
    real.parent.mkdir()
    real.write_bytes(b"old")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    code, _, err = run(capsys, "plan", PAPER_TOML, "--samples", link)
    assert code == 0, err
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert real.read_text().startswith("t,")
    assert sorted(p.name for p in real.parent.iterdir()) == ["traj.csv"]
