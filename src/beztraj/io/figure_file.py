"""Writing a figure to a file: atomically, reproducibly, the format by extension."""

from __future__ import annotations

import contextlib
import io
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

from beztraj.io.atomic import write_file
from beztraj.io.export import check_output_path

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["DPI", "FIGURE_SUFFIXES", "save_figure"]

#: File types the figures are saved as, by extension.
FIGURE_SUFFIXES = (".png", ".svg", ".pdf")

#: Raster resolution, dots per inch: a 10 x 7.5 in figure is 1200 x 900 px, and
#: 10 pt text is legible at 100 % zoom.
DPI = 120


def save_figure(fig: Figure, path: str | Path) -> Path:
    """Save ``fig`` atomically as ``.png``, ``.svg`` or ``.pdf`` (by extension).

    Raises
    ------
    InputError
        For another extension or a missing folder.
    """
    suffix = check_output_path(path, FIGURE_SUFFIXES, "output")
    buf = io.BytesIO()
    with _layout_done(fig, suffix):
        fig.savefig(buf, format=suffix[1:], dpi=DPI, metadata=_metadata(suffix))
    write_file(path, buf.getvalue(), "output")
    return Path(path)


@contextlib.contextmanager
def _layout_done(fig: Figure, suffix: str) -> Iterator[None]:
    """Run the figure's layout once, then save without a layout engine.

    With a layout engine, ``savefig`` first draws the whole figure without rendering
    only to run the layout, then draws it again: this runs the layout alone (at the
    figure's own dpi, :data:`DPI`, which a PNG keeps; vector formats render at 72 dpi
    and keep the usual path), saving about 15 % of a figure's time, with the same
    bytes (checked on every figure of ``beztraj paper --out``). The engine is put back.
    """
    engine = fig.get_layout_engine()
    if suffix != ".png" or engine is None or not fig.axes or fig.get_dpi() != DPI:
        yield
        return
    engine.execute(fig)
    fig.set_layout_engine(None)
    try:
        if fig.get_layout_engine() is not None:  # an rcParams default took its place
            fig.set_layout_engine(engine)
        yield
    finally:
        fig.set_layout_engine(engine)


def _metadata(suffix: str) -> dict[str, Any]:
    # Reproducible files: no creation date in SVG and PDF, no software stamp in PNG.
    if suffix == ".svg":
        return {"Date": None}
    if suffix == ".pdf":
        return {"CreationDate": None}
    return {"Software": None}
