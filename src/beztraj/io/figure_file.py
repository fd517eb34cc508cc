"""Writing a figure to a file: atomically, reproducibly, the format by extension."""

from __future__ import annotations

import io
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
    fig.savefig(buf, format=suffix[1:], dpi=DPI, metadata=_metadata(suffix))
    write_file(path, buf.getvalue(), "output")
    return Path(path)


def _metadata(suffix: str) -> dict[str, Any]:
    # Reproducible files: no creation date in SVG and PDF, no software stamp in PNG.
    if suffix == ".svg":
        return {"Date": None}
    if suffix == ".pdf":
        return {"CreationDate": None}
    return {"Software": None}
