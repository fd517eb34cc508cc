"""Regenerate ``src/beztraj/data/exact_table.npz``: optimal shapes on the table nodes.

Every node is solved by :func:`beztraj.solvers.exact.minimize_shapes` with
``table=False``: the single-limit certificate where it holds, otherwise the
multi-start direct solve (grid basins plus the best single-term minimizer), so the
table carries the direct solve's global guarantee. Deterministic; run

    .venv/bin/python benchmarks/build_exact_table.py [--out PATH]

after any change to the peak kernel or to the solver.
"""

from __future__ import annotations

import argparse
import pathlib
import time

import numpy as np

from beztraj.solvers import exact

OUT = pathlib.Path(__file__).resolve().parents[1] / "src" / "beztraj" / "data" / "exact_table.npz"


def solve_single_term_minimizers() -> np.ndarray:
    """Solve the global minimizers of ``S_1``, ``S_2``, ``S_3`` alone (multi-start).

    Returns
    -------
    ndarray, shape (3, 2)
        Row ``r``: the ``(m_t, m_p)`` minimizing ``S_{r+1}`` over the box. Shipped
        with the table; ``tests/test_exact_table.py`` re-solves and compares.
    """
    shapes, _ = exact.search.minimize_direct(np.eye(3), starts=None)
    return shapes


def solve_nodes(x: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Optimal shapes at the nodes ``x`` (nx,) by ``z`` (nz,), shape (nx, nz, 2)."""
    xx, zz = np.meshgrid(x, z, indexing="ij")
    coeffs = exact.table_node_coefficients(xx.ravel(), zz.ravel())
    shapes, _ = exact.minimize_shapes(coeffs, table=False)
    return shapes.reshape(x.size, z.size, 2)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", type=pathlib.Path, default=OUT)
    args = ap.parse_args()
    x, z = exact.data.table_nodes()
    t0 = time.perf_counter()
    # The single-term minimizers first: the node solves start from them.
    single = solve_single_term_minimizers()
    exact.single_term_minimizers.cache_clear()
    exact.data.table_file.cache_clear()
    exact.data.table_file()["single_shapes"] = single  # the nodes use the fresh ones
    shapes = solve_nodes(x, z)
    print(f"{x.size} x {z.size} nodes solved in {time.perf_counter() - t0:.1f} s")
    np.savez_compressed(args.out, x=x, z=z, shapes=shapes, single_shapes=single)
    print(f"wrote {args.out} ({args.out.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
