"""Build the compiled kernel in place, for running from a source checkout.

    python scripts/build_inplace.py

Compiles ``beztraj._ckernel`` (the Extension of ``setup.py``) into ``src/beztraj/`` so
that ``PYTHONPATH=src python ...`` imports it. Needs Cython >= 3, any setuptools and a
C compiler with the Python headers. It runs setuptools from a temporary directory, so
the project's metadata (``pyproject.toml``, which needs setuptools >= 77) is not read:
an older setuptools in a shared environment can build the extension too.
``pip install .`` and ``pip install -e .`` build it the ordinary way.
"""

from __future__ import annotations

import os
import runpy
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    """Build; returns the exit code."""
    from setuptools import setup

    # The Extension is setup.py's, with its paths made absolute.
    spec = runpy.run_path(str(ROOT / "setup.py"), run_name="beztraj_build_spec")
    kernel = spec["kernel"]
    kernel.sources = [str(ROOT / p) for p in kernel.sources]
    kernel.depends = [str(ROOT / p) for p in kernel.depends]
    kernel.include_dirs = [str(ROOT / p) for p in kernel.include_dirs]
    from Cython.Build import cythonize

    with tempfile.TemporaryDirectory() as tmp:
        os.chdir(tmp)
        setup(
            name="beztraj-kernel",
            ext_modules=cythonize([kernel], language_level=3, quiet=True),
            script_args=["build_ext", "--build-lib", str(ROOT / "src"), "--build-temp", tmp],
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
