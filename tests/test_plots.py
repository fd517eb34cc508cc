"""Plots: Trajectory.plot, beztraj plot, valid image files, the missing-extra message."""

import builtins
import struct
import sys

import pytest

import beztraj
from beztraj.cli import main
from beztraj.errors import InputError

pytest.importorskip("matplotlib")

from beztraj import plots  # noqa: E402

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def png_size(data):
    """Width and height from a PNG's IHDR chunk (checks the signature too)."""
    assert data[:8] == PNG_MAGIC
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


@pytest.fixture(scope="module")
def traj():
    return beztraj.plan([0.0, 0.1], [0.8, -0.2], [1.24, 1.0], [6.0, 5.0], [80.0, 60.0])


def test_core_does_not_import_matplotlib():
    import subprocess

    code = (
        "import sys, beztraj, beztraj.cli, beztraj.io.export, beztraj.io.ros, beztraj.paper.report;"
        "beztraj.plan([0], [1], [1], [1], [1]);"
        "print('matplotlib' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_trajectory_plot_returns_figure_and_saves(tmp_path, traj):
    fig = traj.plot(tmp_path / "t.png", unit="m")
    assert len(fig.axes) == 4
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels == ["position\n[m]", "velocity\n[m/s]", "acceleration\n[m/s²]", "jerk\n[m/s³]"]
    assert fig.axes[-1].get_xlabel() == "time t [s]"
    # the limits are drawn: ±v_max of each joint on the velocity axes
    flat = [ln.get_ydata() for ln in fig.axes[1].get_lines() if len(ln.get_ydata()) == 2]
    ys = {round(float(y[0]), 9) for y in flat if y[0] == y[1]}
    assert {1.24, -1.24, 1.0, -1.0} <= ys
    width, height = png_size((tmp_path / "t.png").read_bytes())
    assert width >= 1000 and height >= 800


@pytest.mark.parametrize("suffix, magic", [(".svg", b"<?xml"), (".pdf", b"%PDF")])
def test_vector_formats(tmp_path, traj, suffix, magic):
    path = tmp_path / f"t{suffix}"
    plots.plot_trajectory(traj, path)
    assert path.read_bytes()[:8].startswith(magic)


def test_unknown_figure_suffix(tmp_path, traj):
    with pytest.raises(InputError, match="unknown file type '.jpg'"):
        plots.plot_trajectory(traj, tmp_path / "t.jpg")
    assert list(tmp_path.iterdir()) == []


def test_cli_plot(tmp_path, capsys):
    from pathlib import Path

    examples = Path(__file__).parent.parent / "examples"
    target = tmp_path / "p.png"
    assert main(["plot", str(examples / "two_axis.json"), "-o", str(target), "--unit", "m"]) == 0
    png_size(target.read_bytes())
    assert main(["plot", str(examples / "two_axis.json"), "-o", str(tmp_path / "p.gif")]) == 2
    err = capsys.readouterr().err
    assert "--output: unknown file type '.gif'" in err and err.count("\n") == 1


def test_missing_matplotlib_message(monkeypatch, traj):
    real_import = builtins.__import__

    def no_matplotlib(name, *args, **kwargs):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ImportError("No module named 'matplotlib'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_matplotlib)
    with pytest.raises(ImportError, match=r"pip install 'beztraj\[plot\]'"):
        traj.plot()


def test_png_layout_once_gives_the_same_bytes(tmp_path, traj):
    """``save_figure`` runs a PNG's layout once (no dry draw): the same file as savefig's."""
    import io

    from beztraj.io.figure_file import DPI, save_figure

    for make in (traj.plot, plots.plot_time_law):
        reference, fig = make(), make()
        buf = io.BytesIO()
        reference.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
        engine = fig.get_layout_engine()
        assert engine is not None
        save_figure(fig, tmp_path / "f.png")
        assert (tmp_path / "f.png").read_bytes() == buf.getvalue()
        assert fig.get_layout_engine() is engine  # put back
