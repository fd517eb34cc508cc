"""Type stub of the compiled kernel (``_ckernel.pyx`` over ``csrc/``)."""

import numpy as np
from numpy.typing import NDArray

_F = NDArray[np.float64]

DURATION_ROUND_UP: float
MAX_PIECES: int
REACHED_RTOL: float

def normalized_peaks(m_t: _F, m_p: _F, out: _F) -> None: ...
def local_maxima(
    m_t: float, m_p: float
) -> tuple[list[float], list[int], list[float], list[float]]: ...
def shape_derivatives(m_t: _F, m_p: _F, t: _F, max_order: int, out: _F) -> None: ...
def motion_derivatives(m_t: _F, m_p: _F, t: _F, out: _F) -> None: ...
def durations(peaks: _F, distance: _F, v: _F, a: _F, j: _F, out: _F) -> None: ...
def limit_terms(peaks: _F, distance: _F, v: _F, a: _F, j: _F, out: _F) -> None: ...
def shaped_peaks(
    m_t: float,
    m_p: float,
    duration: float,
    amplitudes: _F,
    times: _F,
    stop: float,
    n_samples: int,
    out: _F,
) -> None: ...

MAX_IMPULSES: int
SHAPED_SEARCH_RTOL: float

def unit_shaped_peaks(
    m_t: float,
    m_p: float,
    duration: float,
    amplitudes: _F,
    times: _F,
    normalized: _F,
    refine: bool,
    out: _F,
) -> None: ...
def shortest_shaped(
    m_t: _F,
    m_p: _F,
    distance: _F,
    limits: _F,
    normalized: _F,
    amplitudes: _F,
    times: _F,
    refine: bool,
    lo: float,
    hi: float,
    first: float,
) -> tuple[float, int]: ...

class ShapedObjective:
    @property
    def calls(self) -> int: ...
    @property
    def trials(self) -> int: ...
    def __init__(
        self, distance: float, limits: _F, amplitudes: _F, times: _F, bounds: _F
    ) -> None: ...
    def __call__(self, x: _F) -> float: ...
    def minimize(
        self, x0: _F, xatol: float, fatol: float, maxiter: int
    ) -> tuple[tuple[float, float], float, int]: ...

def cbrt(x: _F, out: _F) -> None: ...

class ExactSolver:
    def __init__(
        self,
        single: _F,
        single_peaks: _F,
        powers: _F,
        stationary: _F,
        stationary_peaks: _F,
        table_x: _F,
        table_z: _F,
        table_shapes: _F,
        table_z_min: float,
        grid_shapes: _F,
        grid_terms: _F,
        grid_nt: int,
        grid_np: int,
    ) -> None: ...
    def solve(self, distance: _F, v: _F, a: _F, j: _F, out: _F, lo: int, hi: int) -> int: ...

class SwitchProgram:
    @property
    def n(self) -> int: ...
    @property
    def n_eq(self) -> int: ...
    @property
    def n_in(self) -> int: ...
    def __init__(
        self,
        order: int,
        levels: _F,
        control_limit: float,
        limits: _F,
        state_scales: _F,
        scale_t: float,
        duration: float,
        accel_limit: float,
        constraint_sizes: NDArray[np.intc],
        pole_re: _F,
        pole_im: _F,
        bounds: _F,
    ) -> None: ...
    def evaluate(self, x: _F, eq: _F, eq_jac: _F, in_: _F, in_jac: _F) -> None: ...

SEVEN_LIMIT_MARGIN: float
SEVEN_PEAK_ROUNDING: float

def seven_segment_timing(
    distance: _F, v: _F, a: _F, g: _F, duration: _F | None, out: _F
) -> None: ...
def seven_segment_timing_one(
    distance: float, v: float, a: float, g: float
) -> tuple[float, float, float, float, float]: ...
def seven_segment_segments(t_j: _F, t_a: _F, t_c: _F, jerk: _F, segments: _F) -> None: ...
def seven_segment_sync(
    distance: _F, v: _F, a: _F, j: _F, timing: _F, own_duration: _F, duration: _F
) -> None: ...
def seven_segment_plan(
    distance: _F, v: _F, a: _F, j: _F, segments: _F, peaks: _F, own_duration: _F
) -> float: ...
