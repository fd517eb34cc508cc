"""Build of the compiled kernel ``beztraj._ckernel`` (C99 + a thin Cython wrapper).

Everything else about the package is declared in ``pyproject.toml``. Needs a C
compiler (gcc or clang) and the Python headers; no OpenMP, libm only.
"""

from Cython.Build import cythonize
from setuptools import Extension, setup

CSRC = "src/beztraj/csrc"

kernel = Extension(
    "beztraj._ckernel",
    sources=[
        "src/beztraj/_ckernel.pyx",
        f"{CSRC}/bz_peaks.c",
        f"{CSRC}/bz_shaped.c",
        f"{CSRC}/bz_solver.c",
        f"{CSRC}/bz_switch.c",
        f"{CSRC}/bz_seven.c",
    ],
    depends=[f"{CSRC}/bz_kernel.h", f"{CSRC}/bz_shape.h"],
    include_dirs=[CSRC],
    # -ffp-contract=off: no fused multiply-adds the source does not ask for, so every
    # compiler rounds alike (results are compared to the bit across paths).
    extra_compile_args=["-std=c99", "-O2", "-ffp-contract=off"],
    libraries=["m"],
)

if __name__ == "__main__":  # (scripts/build_inplace.py reads ``kernel`` only)
    setup(ext_modules=cythonize([kernel], language_level=3))
