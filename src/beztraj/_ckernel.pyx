# cython: language_level=3, boundscheck=False, wraparound=False, initializedcheck=False
# cython: cdivision=True, embedsignature=False
"""Thin wrapper over the C99 kernel in ``csrc/`` (see ``bz_kernel.h``).

Every function takes C-contiguous float64 arrays the caller has validated and
shaped (``beztraj.kernel``, ``beztraj.solvers.compiled`` do that) and writes into
output arrays it is given; the loops over arrays run without the GIL. The optimal
family's functions (``SwitchProgram``, ``seven_segment_*``) also check their arrays'
shapes against each other (``ValueError``).
"""

from libc.math cimport fmax, fmin
from cpython.buffer cimport (
    PyBUF_C_CONTIGUOUS,
    PyBUF_FORMAT,
    PyBUF_WRITABLE,
    PyBuffer_Release,
    PyObject_GetBuffer,
)

cdef extern from "bz_kernel.h" nogil:
    ctypedef struct bz_piece:
        int order
        double t
        double value

    ctypedef struct bz_context:
        double single[3][2]
        double single_peaks[3][3]
        double powers[3][3]
        double stationary[2]
        double stationary_peaks[3]
        int table_nx, table_nz
        const double *table_x
        const double *table_z
        const double *table_shapes
        double table_z_min
        int grid_nt, grid_np
        const double *grid_shapes
        const double *grid_terms

    int bz_init()
    int BZ_MAX_PIECES
    double BZ_DURATION_ROUND_UP
    int BZ_OK
    void bz_shape_derivatives(double m_t, double m_p, double t, int max_order, double *out)
    int bz_peaks_and_maxima(double m_t, double m_p, double *peaks, bz_piece *pieces,
                            int capacity)
    double bz_cbrt(double x)
    double bz_duration(const double *peaks, double distance, double v, double a, double j)
    void bz_limit_terms(const double *peaks, double distance, double v, double a, double j,
                        double *terms)
    int bz_regime(const double *terms)
    void bz_shaped_peaks(double m_t, double m_p, double duration, int n_impulses,
                         const double *amplitudes, const double *times, double stop,
                         int n_samples, double *out)
    double BZ_REACHED_RTOL
    int BZ_MAX_IMPULSES
    double BZ_SHAPED_SEARCH_RTOL
    int bz_unit_shaped_peaks(double m_t, double m_p, double duration, int n_impulses,
                             const double *amplitudes, const double *times,
                             const double *normalized, int refine, double *out)
    ctypedef struct bz_shaped_problem:
        int n_joints
        const double *m_t
        const double *m_p
        const double *distance
        const double *limits
        const double *normalized
        int n_impulses
        const double *amplitudes
        const double *times
        int refine
    double bz_shortest_shaped(const bz_shaped_problem *problem, double lo, double hi,
                              double first, int *trials)
    ctypedef struct bz_shaped_joint:
        double distance
        double limits[3]
        int n_impulses
        double amplitudes[16]
        double times[16]
        double bounds[4]
        double last
        long calls, trials
    double bz_shaped_objective(bz_shaped_joint *joint, const double *x)
    ctypedef double (*bz_objective_fn)(void *data, const double *x) noexcept nogil
    int bz_nelder_mead(bz_objective_fn f, void *data, int n, double *x, double xatol,
                       double fatol, int maxiter, double *best)
    int bz_solve_joint(const bz_context *ctx, double distance, double v, double a, double j,
                       double *out)
    ctypedef struct bz_switch_program:
        int order
        int n
        const double *levels
        double control_limit
        const double *limits
        const double *state_scales
        double scale_t
        double duration
        double accel_limit
        int n_constraints
        const int *constraint_sizes
        const double *pole_re
        const double *pole_im
        const double *bounds
    void bz_switch_sizes(const bz_switch_program *prog, int *m_eq, int *m_in)
    int bz_switch_evaluate(const bz_switch_program *prog, const double *x, double *eq,
                           double *eq_jac, double *in_, double *in_jac)
    double BZ_SEVEN_LIMIT_MARGIN
    double BZ_SEVEN_PEAK_ROUNDING
    void bz_seven_segment_timing(long n, const double *distance, const double *v,
                                 const double *a, const double *g, const double *duration,
                                 double *out)
    void bz_seven_segment_segments(long n, const double *t_j, const double *t_a,
                                   const double *t_c, const double *jerk, double *segments)
    void bz_seven_segment_sync(long n_problems, int n_dof, const double *distance,
                               const double *v, const double *a, const double *j,
                               double *timing, double *segments, double *peaks,
                               double *own_duration, double *duration)


cdef double _objective(void *joint, const double *x) noexcept nogil:
    return bz_shaped_objective(<bz_shaped_joint *>joint, x)


# The kernel's constant tables, once, before any thread runs.
if bz_init() != 0:
    raise ImportError("beztraj._ckernel: the kernel's tables lack their symmetry")

DURATION_ROUND_UP = BZ_DURATION_ROUND_UP
MAX_PIECES = BZ_MAX_PIECES
REACHED_RTOL = BZ_REACHED_RTOL
MAX_IMPULSES = BZ_MAX_IMPULSES
SHAPED_SEARCH_RTOL = BZ_SHAPED_SEARCH_RTOL


def normalized_peaks(const double[::1] m_t, const double[::1] m_p, double[:, ::1] out):
    """Certified S_1, S_2, S_3 of shapes (n,) into out (3, n)."""
    cdef Py_ssize_t i, n = m_t.shape[0]
    cdef double p[3]
    with nogil:
        for i in range(n):
            bz_peaks_and_maxima(m_t[i], m_p[i], p, NULL, 0)
            out[0, i] = p[0]
            out[1, i] = p[1]
            out[2, i] = p[2]


def local_maxima(double m_t, double m_p):
    """Peaks of one shape and its local maxima: (peaks, orders, times, values)."""
    cdef bz_piece pieces[64]
    cdef double p[3]
    cdef int k, count = bz_peaks_and_maxima(m_t, m_p, p, pieces, 64)
    if count < 0:
        raise RuntimeError("local_maxima: more than 64 local maxima")
    return (
        [p[0], p[1], p[2]],
        [pieces[k].order for k in range(count)],
        [pieces[k].t for k in range(count)],
        [pieces[k].value for k in range(count)],
    )


def shape_derivatives(const double[::1] m_t, const double[::1] m_p, const double[::1] t,
                      int max_order, double[:, ::1] out):
    """Derivatives 0..max_order of shapes at times, all (n,), into out (max_order + 1, n)."""
    cdef Py_ssize_t i, r, n = t.shape[0]
    cdef double d[6]
    with nogil:
        for i in range(n):
            bz_shape_derivatives(m_t[i], m_p[i], t[i], max_order, d)
            for r in range(max_order + 1):
                out[r, i] = d[r]


def motion_derivatives(const double[::1] m_t, const double[::1] m_p, const double[::1] t,
                       double[:, ::1] out):
    """Orders 0-3 of shapes at times t, all (n,), into out (4, n); exactly at rest
    outside (0, 1): (0, 0, 0, 0) for t <= 0 and (1, 0, 0, 0) for t >= 1 (eq 12)."""
    cdef Py_ssize_t i, r, n = t.shape[0]
    cdef double d[6]
    with nogil:
        for i in range(n):
            if t[i] <= 0.0 or t[i] >= 1.0:
                out[0, i] = 0.0 if t[i] <= 0.0 else 1.0
                out[1, i] = 0.0
                out[2, i] = 0.0
                out[3, i] = 0.0
            else:
                bz_shape_derivatives(m_t[i], m_p[i], t[i], 3, d)
                for r in range(4):
                    out[r, i] = d[r]


def durations(const double[:, ::1] peaks, const double[::1] distance,
              const double[::1] v, const double[::1] a, const double[::1] j,
              double[::1] out):
    """Eq 14 with the round-up, for peaks (3, n) and (n,) distances and limits."""
    cdef Py_ssize_t i, n = distance.shape[0]
    cdef double p[3]
    with nogil:
        for i in range(n):
            p[0] = peaks[0, i]
            p[1] = peaks[1, i]
            p[2] = peaks[2, i]
            out[i] = bz_duration(p, distance[i], v[i], a[i], j[i])


def limit_terms(const double[:, ::1] peaks, const double[::1] distance,
                const double[::1] v, const double[::1] a, const double[::1] j,
                double[:, ::1] out):
    """Eq 14's three terms for peaks (3, n) and (n,) distances and limits, into (3, n)."""
    cdef Py_ssize_t i, n = distance.shape[0]
    cdef double p[3]
    cdef double t[3]
    with nogil:
        for i in range(n):
            p[0] = peaks[0, i]
            p[1] = peaks[1, i]
            p[2] = peaks[2, i]
            bz_limit_terms(p, distance[i], v[i], a[i], j[i], t)
            out[0, i] = t[0]
            out[1, i] = t[1]
            out[2, i] = t[2]


def shaped_peaks(double m_t, double m_p, double duration, const double[::1] amplitudes,
                 const double[::1] times, double stop, int n_samples, double[::1] out):
    """Sampled peaks of a shaped unit move into out (3,) (see bz_kernel.h)."""
    if times.shape[0] != amplitudes.shape[0] or out.shape[0] != 3 or n_samples < 1:
        raise ValueError("shaped_peaks: inconsistent arguments")
    with nogil:
        bz_shaped_peaks(m_t, m_p, duration, <int>amplitudes.shape[0], &amplitudes[0], &times[0],
                        stop, n_samples, &out[0])


cdef int _impulses(const double[::1] amplitudes, const double[::1] times) except -1:
    """The impulse count of a shaper (checked against the kernel's capacity)."""
    if times.shape[0] != amplitudes.shape[0] or not 1 <= amplitudes.shape[0] <= BZ_MAX_IMPULSES:
        raise ValueError(f"shaper: 1 to {BZ_MAX_IMPULSES} impulses, times and amplitudes alike")
    return <int>amplitudes.shape[0]


def unit_shaped_peaks(double m_t, double m_p, double duration, const double[::1] amplitudes,
                      const double[::1] times, const double[::1] normalized, bint refine,
                      double[::1] out):
    """Peaks of a shaped unit move into out (3,); normalized (3,) or empty (see bz_kernel.h)."""
    cdef int n = _impulses(amplitudes, times)
    cdef const double *s = NULL
    if out.shape[0] != 3 or normalized.shape[0] not in (0, 3):
        raise ValueError("unit_shaped_peaks: out (3,), normalized (3,) or (0,)")
    if normalized.shape[0] == 3:
        s = &normalized[0]
    with nogil:
        bz_unit_shaped_peaks(m_t, m_p, duration, n, &amplitudes[0], &times[0], s, refine,
                             &out[0])


def shortest_shaped(const double[::1] m_t, const double[::1] m_p, const double[::1] distance,
                    const double[:, ::1] limits, const double[:, ::1] normalized,
                    const double[::1] amplitudes, const double[::1] times, bint refine,
                    double lo, double hi, double first):
    """The duration search over joints (n,), limits and normalized (n, 3): (T, trials)."""
    cdef bz_shaped_problem p
    cdef int trials = 0
    cdef double found
    cdef Py_ssize_t n = m_t.shape[0]
    if (m_p.shape[0] != n or distance.shape[0] != n or limits.shape[0] != n
            or normalized.shape[0] != n or limits.shape[1] != 3 or normalized.shape[1] != 3
            or n < 1):
        raise ValueError("shortest_shaped: inconsistent joint arrays")
    p.n_impulses = _impulses(amplitudes, times)
    p.n_joints = <int>n
    p.m_t = &m_t[0]
    p.m_p = &m_p[0]
    p.distance = &distance[0]
    p.limits = &limits[0, 0]
    p.normalized = &normalized[0, 0]
    p.amplitudes = &amplitudes[0]
    p.times = &times[0]
    p.refine = refine
    with nogil:
        found = bz_shortest_shaped(&p, lo, hi, first, &trials)
    return found, trials


cdef class ShapedObjective:
    """The shaped planner's objective for one joint (bz_shaped_objective), called with a
    shape x (2,); minimize runs Nelder-Mead on it (bz_nelder_mead)."""

    cdef bz_shaped_joint joint

    def __init__(self, double distance, const double[::1] limits,
                 const double[::1] amplitudes, const double[::1] times,
                 const double[::1] bounds):
        cdef int i
        if limits.shape[0] != 3 or bounds.shape[0] != 4 or BZ_MAX_IMPULSES > 16:
            raise ValueError("ShapedObjective: limits (3,), bounds (4,)")
        self.joint.n_impulses = _impulses(amplitudes, times)
        self.joint.distance = distance
        for i in range(3):
            self.joint.limits[i] = limits[i]
        for i in range(4):
            self.joint.bounds[i] = bounds[i]
        for i in range(self.joint.n_impulses):
            self.joint.amplitudes[i] = amplitudes[i]
            self.joint.times[i] = times[i]
        self.joint.last = 0.0
        self.joint.calls = 0
        self.joint.trials = 0

    @property
    def calls(self):
        return self.joint.calls

    @property
    def trials(self):
        return self.joint.trials

    def __call__(self, x):
        cdef double p[2]
        p[0] = x[0]
        p[1] = x[1]
        with nogil:
            found = bz_shaped_objective(&self.joint, p)
        return found

    def minimize(self, x0, double xatol, double fatol, int maxiter):
        """Nelder-Mead from x0 (2,): (x, value, iterations)."""
        cdef double p[2]
        cdef double best = 0.0
        cdef int iterations
        p[0] = x0[0]
        p[1] = x0[1]
        with nogil:
            iterations = bz_nelder_mead(_objective, &self.joint, 2, p, xatol, fatol, maxiter,
                                        &best)
        return (p[0], p[1]), best, iterations


def cbrt(const double[::1] x, double[::1] out):
    """The kernel's cube root of x (n,) into out (n,)."""
    cdef Py_ssize_t i, n = x.shape[0]
    with nogil:
        for i in range(n):
            out[i] = bz_cbrt(x[i])


cdef class ExactSolver:
    """The exact solver's read-only data (certificates, table, grid) and its loop."""

    cdef bz_context ctx
    cdef object _keep

    def __init__(self, const double[:, ::1] single, const double[:, ::1] single_peaks,
                 const double[:, ::1] powers, const double[::1] stationary,
                 const double[::1] stationary_peaks, const double[::1] table_x,
                 const double[::1] table_z, const double[:, :, ::1] table_shapes,
                 double table_z_min, const double[:, ::1] grid_shapes,
                 const double[:, ::1] grid_terms, int grid_nt, int grid_np):
        cdef int r, i
        if (table_shapes.shape[0] != table_x.shape[0] or table_shapes.shape[1] != table_z.shape[0]
                or grid_shapes.shape[0] != grid_nt * grid_np
                or grid_terms.shape[0] != grid_nt * grid_np):
            raise ValueError("ExactSolver: inconsistent table or grid shapes")
        for r in range(3):
            self.ctx.single[r][0] = single[r, 0]
            self.ctx.single[r][1] = single[r, 1]
            self.ctx.stationary_peaks[r] = stationary_peaks[r]
            for i in range(3):
                self.ctx.single_peaks[r][i] = single_peaks[r, i]
                self.ctx.powers[r][i] = powers[r, i]
        self.ctx.stationary[0] = stationary[0]
        self.ctx.stationary[1] = stationary[1]
        self.ctx.table_nx = <int>table_x.shape[0]
        self.ctx.table_nz = <int>table_z.shape[0]
        self.ctx.table_x = &table_x[0]
        self.ctx.table_z = &table_z[0]
        self.ctx.table_shapes = &table_shapes[0, 0, 0]
        self.ctx.table_z_min = table_z_min
        self.ctx.grid_nt = grid_nt
        self.ctx.grid_np = grid_np
        self.ctx.grid_shapes = &grid_shapes[0, 0]
        self.ctx.grid_terms = &grid_terms[0, 0]
        # The C context points into these buffers: keep them alive.
        self._keep = (table_x, table_z, table_shapes, grid_shapes, grid_terms)

    def solve(self, object distance, object v, object a, object j, object out,
              Py_ssize_t lo, Py_ssize_t hi):
        """Solve joints lo..hi-1 of (n,) float64 arrays into out (7, n):
        m_t, m_p, T, S_1, S_2, S_3, regime (-1 where the compiled search did not
        certify the joint). Returns the count of those joints."""
        cdef Py_buffer bd, bv, ba, bj, bo
        cdef Py_ssize_t i, n
        cdef int failed = 0, status, k
        cdef double res[7]
        cdef double *o
        cdef const double *pd
        cdef const double *pv
        cdef const double *pa
        cdef const double *pj
        _acquire(distance, &bd, 0)
        try:
            _acquire(v, &bv, 0)
            try:
                _acquire(a, &ba, 0)
                try:
                    _acquire(j, &bj, 0)
                    try:
                        _acquire(out, &bo, 1)
                        try:
                            n = bd.len // 8
                            if (bv.len != bd.len or ba.len != bd.len or bj.len != bd.len
                                    or bo.len != 7 * bd.len or not 0 <= lo <= hi <= n):
                                raise ValueError("solve: inconsistent array sizes")
                            pd = <const double *>bd.buf
                            pv = <const double *>bv.buf
                            pa = <const double *>ba.buf
                            pj = <const double *>bj.buf
                            o = <double *>bo.buf
                            with nogil:
                                for i in range(lo, hi):
                                    status = bz_solve_joint(&self.ctx, pd[i], pv[i], pa[i],
                                                            pj[i], res)
                                    if status != BZ_OK:
                                        failed += 1
                                        res[6] = -1.0
                                    for k in range(7):
                                        o[k * n + i] = res[k]
                        finally:
                            PyBuffer_Release(&bo)
                    finally:
                        PyBuffer_Release(&bj)
                finally:
                    PyBuffer_Release(&ba)
            finally:
                PyBuffer_Release(&bv)
        finally:
            PyBuffer_Release(&bd)
        return failed


cdef int _acquire(object obj, Py_buffer *buf, bint writable) except -1:
    """A C-contiguous float64 buffer of obj (cheaper than a typed memoryview)."""
    cdef int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT
    if writable:
        flags |= PyBUF_WRITABLE
    PyObject_GetBuffer(obj, buf, flags)
    if buf.itemsize != 8 or buf.format == NULL or buf.format[0] != b'd' or buf.format[1] != 0:
        PyBuffer_Release(buf)
        raise ValueError("solve: arrays must be C-contiguous float64")
    return 0


cdef _shape(str name, tuple got, tuple want):
    if got != want:
        raise ValueError(f"{name}: shape {got}, expected {want}")


cdef class SwitchProgram:
    """A level sequence's switch-time program (``bz_switch.c``): rows at many points."""

    cdef bz_switch_program prog
    cdef object _keep
    cdef readonly int n, n_eq, n_in

    def __init__(self, int order, const double[::1] levels, double control_limit,
                 const double[::1] limits, const double[::1] state_scales, double scale_t,
                 double duration, double accel_limit, const int[::1] constraint_sizes,
                 const double[::1] pole_re, const double[::1] pole_im,
                 const double[::1] bounds):
        cdef int m_eq = 0, m_in = 0
        cdef Py_ssize_t c, poles = 0
        if order != 3 and order != 4:
            raise ValueError(f"order: 3 or 4, got {order}")
        if not 0 < levels.shape[0] < 1 << 20:
            raise ValueError(f"levels: 1 to 2**20 segments, got {levels.shape[0]}")
        _shape("limits", (limits.shape[0],), (order,))
        _shape("state_scales", (state_scales.shape[0],), (order,))
        for c in range(constraint_sizes.shape[0]):
            if constraint_sizes[c] < 1:
                raise ValueError("constraint_sizes: every constraint needs a pole")
            poles += constraint_sizes[c]
        _shape("pole_re", (pole_re.shape[0],), (poles,))
        _shape("pole_im", (pole_im.shape[0],), (poles,))
        _shape("bounds", (bounds.shape[0],), (constraint_sizes.shape[0],))
        self._keep = (levels, limits, state_scales, constraint_sizes, pole_re, pole_im,
                      bounds)
        self.prog.order = order
        self.prog.n = levels.shape[0]
        self.prog.levels = &levels[0]
        self.prog.control_limit = control_limit
        self.prog.limits = &limits[0]
        self.prog.state_scales = &state_scales[0]
        self.prog.scale_t = scale_t
        self.prog.duration = duration
        self.prog.accel_limit = accel_limit
        self.prog.n_constraints = constraint_sizes.shape[0]
        self.prog.constraint_sizes = &constraint_sizes[0] if constraint_sizes.shape[0] else NULL
        self.prog.pole_re = &pole_re[0] if poles else NULL
        self.prog.pole_im = &pole_im[0] if poles else NULL
        self.prog.bounds = &bounds[0] if bounds.shape[0] else NULL
        bz_switch_sizes(&self.prog, &m_eq, &m_in)
        self.n, self.n_eq, self.n_in = self.prog.n, m_eq, m_in

    def evaluate(self, const double[:, ::1] x, double[:, ::1] eq, double[:, :, ::1] eq_jac,
                 double[:, ::1] in_, double[:, :, ::1] in_jac):
        """Rows at each point x (k, n) into eq (k, m_eq), eq_jac (k, m_eq, n), in_, in_jac."""
        cdef Py_ssize_t k, k_pts = x.shape[0]
        cdef int status = 0
        _shape("x", (x.shape[0], x.shape[1]), (k_pts, self.n))
        _shape("eq", (eq.shape[0], eq.shape[1]), (k_pts, self.n_eq))
        _shape("eq_jac", (eq_jac.shape[0], eq_jac.shape[1], eq_jac.shape[2]),
               (k_pts, self.n_eq, self.n))
        _shape("in_", (in_.shape[0], in_.shape[1]), (k_pts, self.n_in))
        _shape("in_jac", (in_jac.shape[0], in_jac.shape[1], in_jac.shape[2]),
               (k_pts, self.n_in, self.n))
        with nogil:
            for k in range(k_pts):
                status = bz_switch_evaluate(&self.prog, &x[k, 0], &eq[k, 0], &eq_jac[k, 0, 0],
                                            &in_[k, 0], &in_jac[k, 0, 0])
                if status != 0:
                    break
        if status != 0:
            raise MemoryError("bz_switch_evaluate")


#: The 7-segment closed form plans against the velocity and acceleration limits times
#: ``1 - SEVEN_LIMIT_MARGIN`` and reports its peaks times ``1 + SEVEN_PEAK_ROUNDING``
#: (csrc/bz_kernel.h).
SEVEN_LIMIT_MARGIN = BZ_SEVEN_LIMIT_MARGIN
SEVEN_PEAK_ROUNDING = BZ_SEVEN_PEAK_ROUNDING


def seven_segment_timing(const double[::1] distance, const double[::1] v, const double[::1] a,
                         const double[::1] g, duration, double[:, ::1] out):
    """7-segment timings of n joints (all (n,)) into out (5, n); ``duration`` (n,) or None."""
    cdef const double[::1] big_t
    cdef const double *t_ptr = NULL
    cdef Py_ssize_t n = distance.shape[0]
    for name, column in (("v", v), ("a", a), ("g", g)):
        _shape(name, (column.shape[0],), (n,))
    _shape("out", (out.shape[0], out.shape[1]), (5, n))
    if duration is not None:
        big_t = duration
        _shape("duration", (big_t.shape[0],), (n,))
        t_ptr = &big_t[0] if n else NULL
    if n == 0:
        return
    with nogil:
        bz_seven_segment_timing(n, &distance[0], &v[0], &a[0], &g[0], t_ptr, &out[0, 0])


def seven_segment_timing_one(double distance, double v, double a, double g):
    """The time-optimal timing of one joint: (t_j, t_a, t_c, v_p, a_p)."""
    cdef double out[5]
    bz_seven_segment_timing(1, &distance, &v, &a, &g, NULL, out)
    return out[0], out[1], out[2], out[3], out[4]


def seven_segment_segments(const double[::1] t_j, const double[::1] t_a, const double[::1] t_c,
                           const double[::1] jerk, double[:, :, ::1] segments):
    """The segments (2, n, 7) (h, jerk0) of n timings (n,) and jerks (n,)."""
    cdef Py_ssize_t n = t_j.shape[0]
    for name, column in (("t_a", t_a), ("t_c", t_c), ("jerk", jerk)):
        _shape(name, (column.shape[0],), (n,))
    _shape("segments", (segments.shape[0], segments.shape[1], segments.shape[2]), (2, n, 7))
    if n == 0:
        return
    with nogil:
        bz_seven_segment_segments(n, &t_j[0], &t_a[0], &t_c[0], &jerk[0], &segments[0, 0, 0])


def seven_segment_sync(const double[:, ::1] distance, const double[:, ::1] v,
                       const double[:, ::1] a, const double[:, ::1] j, double[:, ::1] timing,
                       double[:, ::1] own_duration, double[::1] duration):
    """Synchronized plans of (N, n_dof) joints: timing (5, N * n_dof), own_duration
    (N, n_dof), duration (N,)."""
    cdef Py_ssize_t n_problems = distance.shape[0], n_dof = distance.shape[1]
    shape = (n_problems, n_dof)
    for name, column in (("v", v), ("a", a), ("j", j), ("own_duration", own_duration)):
        _shape(name, (column.shape[0], column.shape[1]), shape)
    _shape("timing", (timing.shape[0], timing.shape[1]), (5, n_problems * n_dof))
    _shape("duration", (duration.shape[0],), (n_problems,))
    if n_dof >= 1 << 30:
        raise ValueError(f"distance: at most 2**30 joints, got {n_dof}")
    if n_problems == 0 or n_dof == 0:
        return
    with nogil:
        bz_seven_segment_sync(n_problems, <int>n_dof, &distance[0, 0], &v[0, 0], &a[0, 0],
                              &j[0, 0], &timing[0, 0], NULL, NULL, &own_duration[0, 0],
                              &duration[0])


def seven_segment_plan(const double[::1] distance, const double[::1] v, const double[::1] a,
                       const double[::1] j, double[:, :, ::1] segments, double[:, ::1] peaks,
                       double[::1] own_duration):
    """One synchronized plan of n joints (n,): segments (2, n, 7) (h, jerk0), peaks (4, n),
    own (n,); returns the common duration."""
    cdef Py_ssize_t n_dof = distance.shape[0]
    cdef double duration = 0.0
    # Compared in C first (a single plan's hot path); the message only on a mismatch.
    if (v.shape[0] != n_dof or a.shape[0] != n_dof or j.shape[0] != n_dof
            or own_duration.shape[0] != n_dof or segments.shape[0] != 2
            or segments.shape[1] != n_dof or segments.shape[2] != 7 or peaks.shape[0] != 4
            or peaks.shape[1] != n_dof):
        for name, column in (("v", v), ("a", a), ("j", j), ("own_duration", own_duration)):
            _shape(name, (column.shape[0],), (n_dof,))
        _shape("segments", (segments.shape[0], segments.shape[1], segments.shape[2]),
               (2, n_dof, 7))
        _shape("peaks", (peaks.shape[0], peaks.shape[1]), (4, n_dof))
    if n_dof >= 1 << 30:
        raise ValueError(f"distance: at most 2**30 joints, got {n_dof}")
    if n_dof == 0:
        return duration
    with nogil:
        bz_seven_segment_sync(1, <int>n_dof, &distance[0], &v[0], &a[0], &j[0], NULL,
                              &segments[0, 0, 0], &peaks[0, 0], &own_duration[0], &duration)
    return duration
