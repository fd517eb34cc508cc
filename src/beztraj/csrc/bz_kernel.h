/* beztraj compiled kernel: the certified peaks of the paper's shape, eq 14's final
 * arithmetic and the exact shape solver (Han, Song & Pak 2026, eq 6-14).
 *
 * C99, libm only, no global state: every function is reentrant and may run on
 * several threads at once. The algorithms mirror the numpy reference
 * (beztraj.profile.peaks_and_maxima, beztraj.solvers.exact), which the tests
 * compare against.
 */
#ifndef BZ_KERNEL_H
#define BZ_KERNEL_H

#include <float.h>

/* Durations are rounded up by this factor (about 45 ulp) so that peaks recomputed
 * from them never exceed a limit through rounding alone (profile.DURATION_ROUND_UP). */
#define BZ_DURATION_ROUND_UP (1.0 + 1e-14)

/* Local maxima one shape may have (grid maxima plus refined brackets); a shape with
 * more is reported as an overflow (never seen: typical shapes have 4-8). */
#define BZ_MAX_PIECES 48

/* One local maximum of |s^(order)| in time: a smooth piece of the peak S_order. */
typedef struct {
    int order;     /* 1, 2 or 3 */
    double t;      /* normalized time in [0, 1/2] */
    double value;  /* |s^(order)(t)|, at T = 1 */
} bz_piece;

/* Computes the kernel's constant tables; call once before anything else (not
 * thread-safe: the wrapper calls it at import). Returns 0, or -1 if the tables lack
 * the symmetry the evaluation relies on (never, in exact dyadic arithmetic). */
int bz_init(void);

/* Normalized position and its time derivatives 0..max_order (<= 5) at time t. */
void bz_shape_derivatives(double m_t, double m_p, double t, int max_order, double out[6]);

/* Derivatives 0..5 of the normalized position in m_p at a fixed time (exact: the
 * path is linear in m_p). */
void bz_shape_derivatives_dmp(double m_t, double t, double out[6]);

/* For each piece, s^(order) at its time for the shapes (m_t + h, m_p) and
 * (m_t - h, m_p), and its exact derivative in m_p at (m_t, m_p). */
void bz_piece_derivatives(double m_t, double m_p, double h, int n, const bz_piece *pieces,
                          double *plus, double *minus, double *dmp);

/* Certified peaks S_1, S_2, S_3 of one shape. With pieces != NULL also the local
 * maxima behind them (grid maxima first, then every refined bracket); returns their
 * count, or -1 if there are more than capacity (the peaks are still right). */
int bz_peaks_and_maxima(double m_t, double m_p, double peaks[3], bz_piece *pieces,
                        int capacity);

/* Cube root, the one used by every runtime path: faithful (error < 1 ulp, correctly
 * rounded but for near-halfway cases), deterministic and exact under scaling by
 * powers of 8 (glibc's cbrt is not: cbrt(8 x) != 2 cbrt(x) for some x). */
double bz_cbrt(double x);

/* Sampled peaks of the shaped unit move (beztraj.shaping.shaped_peaks): n_samples
 * times in [0, stop] of sum_i amplitudes[i] s(u((t - times[i]) / duration)); out =
 * the largest |velocity|, |acceleration|, |jerk| (1/s, 1/s^2, 1/s^3). */
void bz_shaped_peaks(double m_t, double m_p, double duration, int n_impulses,
                     const double *amplitudes, const double *times, double stop, int n_samples,
                     double out[3]);

/* The shaped duration search stops when its bracket is this tight (relative): far
 * below the 6 digits any table prints. */
#define BZ_SHAPED_SEARCH_RTOL 1e-12

/* Impulses of one shaper at most (ZV has 2, ZVD 3). */
#define BZ_MAX_IMPULSES 16

/* Peaks of the shaped unit move sum_i amplitudes[i] s(u((t - times[i]) / duration))
 * (amplitudes > 0, times increasing from 0, s): out = the suprema of |velocity|,
 * |acceleration|, |jerk| (1/s, 1/s^2, 1/s^3). Per smooth piece between the breakpoints
 * times[i] and times[i] + duration, a bracketing grid of 64 cells per unit of t /
 * duration (at least 8), every bracketed local maximum refined: refine = 1 by
 * safeguarded Newton to machine precision (certified), refine = 0 by one Newton step
 * from the bracket's secant estimate (a lower bound close to the supremum). With
 * copies that do not overlap, max_i amplitudes[i] S_r / duration^r exactly, with
 * S_r = normalized[r - 1] (computed if NULL). Returns 0, or -1 for n_impulses outside
 * 1..BZ_MAX_IMPULSES. */
int bz_unit_shaped_peaks(double m_t, double m_p, double duration, int n_impulses,
                         const double *amplitudes, const double *times,
                         const double *normalized, int refine, double out[3]);

/* Shaped joints whose common unshaped duration is searched: n_joints Bezier shapes,
 * distances |D| >= 0 (joints with 0 rest), limits (v, a, j) and the shapes' S_1..S_3,
 * both (n_joints, 3) row-major; one shaper; refine as in bz_unit_shaped_peaks. */
typedef struct {
    int n_joints;
    const double *m_t, *m_p, *distance;
    const double *limits;
    const double *normalized;
    int n_impulses;
    const double *amplitudes, *times;
    int refine;
} bz_shaped_problem;

/* Shrink a bracket (lo, hi] of unshaped durations (s) onto the shortest feasible one
 * met (the shaped planner's one duration search: its objective and its final
 * certified correction): T is feasible when every shaped peak / limit is
 * <= 1. On entry hi is feasible and lo >= 0 infeasible or not of interest; first is the
 * first trial. Each later trial is a secant step on phi(ln T) = ln max_r ratio_r^(1/r)
 * through the last two trials, or with one trial the root stretch T exp(phi); a trial
 * outside the bracket is replaced by its geometric middle (or hi / 2 while lo = 0),
 * one at a bracket end (phi = 0) is tried just inside it, and after 20 trials only
 * the middle is taken; no trial is closer than 1e-12 / 2 to a bracket end. Returns hi once hi <= lo (1 + 1e-12),
 * after at most 100 trials; *trials (if not NULL) their count. */
double bz_shortest_shaped(const bz_shaped_problem *problem, double lo, double hi,
                          double first, int *trials);

/* One joint of the shaped planner: its move, limits (v, a, j), shaper and the shape
 * box (m_t lower, upper, m_p lower, upper); last is the previous answer (0: none),
 * calls and trials count the objective's calls and the search's trials. */
typedef struct {
    double distance;
    double limits[3];
    int n_impulses;
    double amplitudes[BZ_MAX_IMPULSES], times[BZ_MAX_IMPULSES];
    double bounds[4];
    double last;
    long calls, trials;
} bz_shaped_joint;

/* The shaped planner's objective (shaping._optimize_joint) at the shape x = (m_t, m_p),
 * clipped to the box: the shortest unshaped duration (s) whose fast shaped peaks
 * (refine = 0) fit the limits, searched in (0, T_14] (T_14 the shape's eq-14
 * duration) from min(last, T_14): neighbouring shapes have nearly the same answer.
 * Updates last, calls and trials. */
double bz_shaped_objective(bz_shaped_joint *joint, const double x[2]);

/* A function of x (n,) to minimize, given its data. */
typedef double (*bz_objective_fn)(void *data, const double *x);

#define BZ_NM_MAX_DIM 4

/* Nelder-Mead minimization of f from x (n <= BZ_NM_MAX_DIM), step for step the one of
 * scipy.optimize.minimize(method="Nelder-Mead") without bounds or adaptation: stops
 * when the simplex is within xatol of its best vertex in every coordinate and fatol
 * in value, or after maxiter - 1 iterations. x receives the best vertex, *best its
 * value. Returns the iterations' count as scipy does (nit), or -1 for a bad n. */
int bz_nelder_mead(bz_objective_fn f, void *data, int n, double *x, double xatol,
                   double fatol, int maxiter, double *best);

/* Eq 14's three terms: |D| S1 / v, sqrt(|D| S2 / a), cbrt(|D| S3 / j) (s). */
void bz_limit_terms(const double peaks[3], double distance, double v, double a, double j,
                    double terms[3]);

/* Eq 14: the largest term times BZ_DURATION_ROUND_UP (s). */
double bz_duration(const double peaks[3], double distance, double v, double a, double j);

/* A limit counts as reached when its term is within this (relative) of the largest
 * (solvers.base.REACHED_RTOL). */
#define BZ_REACHED_RTOL 1e-6
/* Regime codes (solvers.base.Regime): 0, 1, 2 the one reached limit (v, a, j). */
#define BZ_REGIME_MIXED 3
#define BZ_REGIME_NONE 4

/* The regime of a joint from its three terms (solvers.base.regimes_from_terms). */
int bz_regime(const double terms[3]);

/* Everything the exact solver reads; filled once by the wrapper, then read-only. */
typedef struct {
    double single[3][2];        /* minimizers of S_1, S_2, S_3 alone (m_t, m_p) */
    double single_peaks[3][3];  /* [r][i]: S_{i+1} at minimizer r */
    double powers[3][3];        /* [r][i]: S_{i+1}^(1/(i+1)) at minimizer r */
    double stationary[2];       /* shape of a joint that does not move */
    double stationary_peaks[3];
    int table_nx, table_nz;
    const double *table_x;      /* (nx,) */
    const double *table_z;      /* (nz,) increasing */
    const double *table_shapes; /* (nx, nz, 2) */
    double table_z_min;
    int grid_nt, grid_np;
    const double *grid_shapes;  /* (nt * np, 2), m_t-major */
    const double *grid_terms;   /* (nt * np, 3): S_1, sqrt(S_2), cbrt(S_3) */
} bz_context;

/* Status of a solved joint. */
#define BZ_OK 0
#define BZ_NOT_CERTIFIED 1 /* the compiled search gave up: the caller falls back */

/* Optimal shape of one joint (eq 14 over the box) with certified peaks, its duration
 * and regime: out = (m_t, m_p, duration, S_1, S_2, S_3, regime). Returns a status. */
int bz_solve_joint(const bz_context *ctx, double distance, double v, double a, double j,
                   double out[7]);

/* The switch-time program of a bang-bang level sequence (bz_switch.c; mirrors
 * beztraj.optimal.switch_program.SwitchProgram's rows and their order). */
typedef struct {
    int order;                    /* 3: jerk control; 4: snap control */
    int n;                        /* segments */
    const double *levels;         /* (n,): -1, 0 or +1 */
    double control_limit;         /* U */
    const double *limits;         /* (order,): V, A, J[, S] */
    const double *state_scales;   /* (order,): distance, then the end v, a[, j] scales */
    double scale_t;               /* x = h / scale_t */
    double duration;              /* > 0: the sum(h) = duration row; else none */
    double accel_limit;           /* a nominal mode's residual scale A */
    int n_constraints;
    const int *constraint_sizes;  /* (n_constraints,): poles of each */
    const double *pole_re;        /* (sum of sizes,) */
    const double *pole_im;
    const double *bounds;         /* (n_constraints,): > 0 a band's bound, else nominal */
} bz_switch_program;

/* Rows of the equalities and the inequalities. */
void bz_switch_sizes(const bz_switch_program *prog, int *m_eq, int *m_in);

/* Values and Jacobians at x (n,): eq (m_eq,), eq_jac (m_eq, n), in (m_in,),
 * in_jac (m_in, n), row-major. Returns 0, or -1 when out of memory or n < 1. */
int bz_switch_evaluate(const bz_switch_program *prog, const double *x, double *eq,
                       double *eq_jac, double *in, double *in_jac);

/* The 7-segment profile is planned against the velocity and acceleration limits times
 * (1 - BZ_SEVEN_LIMIT_MARGIN), and the peaks it reports are its closed-form ones times
 * (1 + BZ_SEVEN_PEAK_ROUNDING). The segments' float durations put the exact motion they
 * define within a few ulps of the closed form (the cruise velocity g t_j (t_j + t_a)
 * carries the rounding of t_j = a/g and t_a = v/a - a/g, about 4 eps): the reported
 * peaks bound the motion's suprema and never exceed a limit
 * (tests/test_optimal_segments.py checks both against the exact suprema of the float
 * data). The duration grows by about 4e-15 (relative). */
#define BZ_SEVEN_LIMIT_MARGIN (16.0 * DBL_EPSILON)
#define BZ_SEVEN_PEAK_ROUNDING (8.0 * DBL_EPSILON)

/* The 7-segment profile (bz_seven.c; beztraj.optimal.seven_segment): timings
 * (t_j, t_a, t_c, v_p, a_p) written as out[k * n + i]. */
/* Time-optimal timings of n joints under (v, a) and jerk gain g; with duration
 * (n,), not NULL, the timings of those durations (the own one where not longer). */
void bz_seven_segment_timing(long n, const double *distance, const double *v, const double *a,
                             const double *g, const double *duration, double *out);
/* The segments (2, n, 7) of n timings: h, then jerk0 = jerk (+1, 0, -1, 0, -1, 0, +1)
 * (0 where t_j is 0), of pulse, plateau, pulse, cruise and the mirror image. */
void bz_seven_segment_segments(long n, const double *t_j, const double *t_a, const double *t_c,
                               const double *jerk, double *segments);
/* Time-synchronized plans of n_problems problems of n_dof joints (row-major): each
 * joint's own duration, each problem's common duration (the largest) and every joint's
 * profile of it, written where the pointer is not NULL: timing (5, n_problems * n_dof);
 * segments (2, n_problems * n_dof, 7), the durations h then the jerks jerk0 of pulse,
 * plateau, pulse, cruise and the mirror image; peaks (4, n_problems * n_dof),
 * the certified suprema of |v|, |a|, |j| and |snap| (= 0). */
void bz_seven_segment_sync(long n_problems, int n_dof, const double *distance, const double *v,
                           const double *a, const double *j, double *timing, double *segments,
                           double *peaks, double *own_duration, double *duration);

#endif
