/* Certified peaks of the paper's shape and eq 14's final arithmetic.
 *
 * Mirrors beztraj.profile: the path is the 10th-order Bezier curve with control
 * points [0, 0, 0, 0, m_p, 0.5, 1 - m_p, 1, 1, 1, 1] (eq 6, 12, 13), the time law the
 * 4th-order curve [0, m_t, 0.5, 1 - m_t, 1] (eq 8, 9); the chain rule (eq 11, Faa di
 * Bruno to order 5) composes them. Both stay in the Bernstein basis: each derivative
 * is a hodograph evaluated with the Bernstein triangle of its own degree.
 */
#include <math.h>
#include <stddef.h>

#include "bz_kernel.h"
#include "bz_shape.h"

#define PATH_DEGREE 10
#define TIME_DEGREE 4
/* The bracketing grid on t_r in [0, 1/2] (profile._GRID_CELLS). */
#define GRID_CELLS 32

/* Both curves in the power basis about their centre, w = x - 1/2: the path's
 * Bernstein form of degree 10 and the time law's of degree 4 become
 * 1/2 + sum_k c_k w^k with c_k = base_k + m slope_k. The base and slope
 * coefficients are dyadic rationals with small numerators, exact in double
 * (bz_init computes them from the control points); at |w| <= 1/2 the form is well
 * conditioned. By the curves' point symmetry (s(1 - u) = 1 - s(u)) only odd powers
 * remain: c_1, c_3, ..., c_9 for the path and c_1, c_3 for the time law (its
 * fourth difference vanishes: u(t) is cubic). Each derivative is then a short
 * polynomial in w^2, evaluated by Horner's rule in straight-line code. */
static double path_base[PATH_ODD], path_slope[PATH_ODD];
static double time_base[2], time_slope[2]; /* c_1, c_3 */

static void centered_power(const double *control, int degree, double *out) {
    double binom = 1.0; /* C(degree, i) */
    for (int k = 0; k <= degree; ++k) out[k] = 0.0;
    for (int i = 0; i <= degree; ++i) {
        double poly[PATH_DEGREE + 1] = {1.0};
        int deg = 0;
        for (int f = 0; f < degree; ++f) { /* (1/2 + w)^i (1/2 - w)^(degree - i) */
            const double sign = f < i ? 1.0 : -1.0;
            poly[deg + 1] = 0.0;
            for (int k = deg + 1; k >= 1; --k) poly[k] = 0.5 * poly[k] + sign * poly[k - 1];
            poly[0] *= 0.5;
            ++deg;
        }
        for (int k = 0; k <= degree; ++k) out[k] += control[i] * binom * poly[k];
        binom = binom * (double)(degree - i) / (double)(i + 1);
    }
}

int bz_init(void) {
    const double pb[PATH_DEGREE + 1] = {0, 0, 0, 0, 0, 0.5, 1, 1, 1, 1, 1};
    const double ps[PATH_DEGREE + 1] = {0, 0, 0, 0, 1, 0, -1, 0, 0, 0, 0};
    const double tb[TIME_DEGREE + 1] = {0, 0, 0.5, 1, 1};
    const double ts[TIME_DEGREE + 1] = {0, 1, 0, -1, 0};
    double b[PATH_DEGREE + 1], s[PATH_DEGREE + 1];
    centered_power(pb, PATH_DEGREE, b);
    centered_power(ps, PATH_DEGREE, s);
    /* The symmetry the evaluation relies on, exactly. */
    if (b[0] != 0.5 || s[0] != 0.0) return -1;
    for (int k = 2; k <= PATH_DEGREE; k += 2)
        if (b[k] != 0.0 || s[k] != 0.0) return -1;
    for (int j = 0; j < PATH_ODD; ++j) {
        path_base[j] = b[2 * j + 1];
        path_slope[j] = s[2 * j + 1];
    }
    centered_power(tb, TIME_DEGREE, b);
    centered_power(ts, TIME_DEGREE, s);
    if (b[0] != 0.5 || s[0] != 0.0 || b[2] != 0.0 || s[2] != 0.0 || b[4] != 0.0 || s[4] != 0.0)
        return -1;
    time_base[0] = b[1];
    time_slope[0] = s[1];
    time_base[1] = b[3];
    time_slope[1] = s[3];
    return 0;
}

/* Rows of the path with odd power coefficients c and of the time law at m_t. */
static void rows_init(shape_rows *rows, const double c[PATH_ODD], double m_t) {
    /* w^k -> its derivatives: k!/(k-r)! w^(k-r), k = 2j + 1 */
    for (int j = 0; j < PATH_ODD; ++j) {
        const double k = (double)(2 * j + 1);
        rows->p[0][j] = c[j];
        rows->p[1][j] = k * c[j];
        rows->p[2][j] = j >= 1 ? k * (k - 1.0) * c[j] : 0.0;
        rows->p[3][j] = j >= 1 ? k * (k - 1.0) * (k - 2.0) * c[j] : 0.0;
        rows->p[4][j] = j >= 2 ? k * (k - 1.0) * (k - 2.0) * (k - 3.0) * c[j] : 0.0;
        rows->p[5][j] = j >= 2 ? k * (k - 1.0) * (k - 2.0) * (k - 3.0) * (k - 4.0) * c[j] : 0.0;
    }
    rows->t1 = time_base[0] + m_t * time_slope[0];
    rows->t3 = time_base[1] + m_t * time_slope[1];
}

void bz_shape_rows(shape_rows *rows, double m_t, double m_p) {
    double c[PATH_ODD];
    for (int j = 0; j < PATH_ODD; ++j) c[j] = path_base[j] + m_p * path_slope[j];
    rows_init(rows, c, m_t);
}

void bz_shape_derivatives(double m_t, double m_p, double t, int max_order, double out[6]) {
    shape_rows rows;
    double d[6];
    bz_shape_rows(&rows, m_t, m_p);
    shape_eval(&rows, t, d);
    for (int r = 0; r <= max_order && r <= MAX_ORDER; ++r) out[r] = d[r];
}

void bz_shape_derivatives_dmp(double m_t, double t, double out[6]) {
    /* The path is linear in m_p (eq 13) and the chain rule is linear in the path's
     * derivatives, so the path of the slope coefficients alone gives d/dm_p exactly
     * (its constant 1/2 enters only the position, which is not asked for). */
    shape_rows rows;
    rows_init(&rows, path_slope, m_t);
    shape_eval(&rows, t, out);
    out[0] -= 0.5;
}

void bz_piece_derivatives(double m_t, double m_p, double h, int n, const bz_piece *pieces,
                          double *plus, double *minus, double *dmp) {
    /* One set of rows per shape, shared by all pieces: m_t + h and m_t - h differ in
     * the time law only; d/dm_p is the slope coefficients' path (see above). */
    shape_rows up, down, slope;
    bz_shape_rows(&up, m_t + h, m_p);
    down = up;
    down.t1 = time_base[0] + (m_t - h) * time_slope[0];
    down.t3 = time_base[1] + (m_t - h) * time_slope[1];
    rows_init(&slope, path_slope, m_t);
    for (int p = 0; p < n; ++p) {
        double d[6];
        const int o = pieces[p].order;
        shape_eval(&up, pieces[p].t, d);
        plus[p] = d[o];
        shape_eval(&down, pieces[p].t, d);
        minus[p] = d[o];
        shape_eval(&slope, pieces[p].t, d);
        dmp[p] = d[o];
    }
}

/* The single shape as a bz_eval_fn (for refine_maximum). */
static void eval_shape(const void *rows, double t, double out[6]) { shape_eval(rows, t, out); }

int bz_peaks_and_maxima(double m_t, double m_p, double peaks[3], bz_piece *pieces,
                        int capacity) {
    shape_rows rows;
    double d[GRID_CELLS + 1][6];
    double slope[3][GRID_CELLS + 1];
    int at[3] = {0, 0, 0};
    bz_shape_rows(&rows, m_t, m_p);
    for (int g = 0; g <= GRID_CELLS; ++g) shape_eval(&rows, g * (0.5 / GRID_CELLS), d[g]);
    /* At t = 0 the motion rests (eq 12): s, s', s'', s''' vanish exactly, so the
     * slopes there are known exactly too (rounding in the centred power form would
     * otherwise give them a random sign and could hide the jerk's first bracket). */
    d[0][0] = d[0][1] = d[0][2] = d[0][3] = 0.0;
    for (int r = 0; r < 3; ++r) {
        peaks[r] = fabs(d[0][r + 1]);
        for (int g = 0; g <= GRID_CELLS; ++g) {
            const double value = fabs(d[g][r + 1]);
            if (value > peaks[r]) {
                peaks[r] = value;
                at[r] = g;
            }
            slope[r][g] = d[g][r + 1] < 0.0 ? -d[g][r + 2] : d[g][r + 2];
        }
    }
    /* At t = 1/2 the slopes are known exactly, by symmetry: velocity and jerk are
     * even about it (slope 0); acceleration is odd and vanishes there, so |s''| falls
     * into it (slope -|s^(3)|). Rounding must not hide a bracket there. */
    slope[0][GRID_CELLS] = 0.0;
    slope[1][GRID_CELLS] = -fabs(d[GRID_CELLS][3]);
    slope[2][GRID_CELLS] = 0.0;
    int count = 0;
    if (pieces != NULL) {
        for (int r = 0; r < 3; ++r) {
            if (count < capacity) {
                pieces[count].order = r + 1;
                pieces[count].t = at[r] * (0.5 / GRID_CELLS);
                pieces[count].value = peaks[r];
            }
            ++count;
        }
    }
    double refined_peaks[3] = {peaks[0], peaks[1], peaks[2]};
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < GRID_CELLS; ++c) {
            const double s_lo = slope[r][c], s_hi = slope[r][c + 1];
            if (!(s_lo > 0.0 && s_hi <= 0.0)) continue;
            const double lo = c * (0.5 / GRID_CELLS), hi = (c + 1) * (0.5 / GRID_CELLS);
            /* Secant estimate of the slope's zero, kept off the bracket's ends. */
            const double secant = s_lo / (s_lo - s_hi);
            const double start =
                lo + (hi - lo) * fmin(fmax(secant, START_MARGIN), 1.0 - START_MARGIN);
            double where;
            const double value = refine_maximum(eval_shape, &rows, r + 1, lo, hi, start, &where);
            if (value > refined_peaks[r]) refined_peaks[r] = value;
            if (pieces != NULL) {
                if (count < capacity) {
                    pieces[count].order = r + 1;
                    pieces[count].t = where;
                    pieces[count].value = value;
                }
                ++count;
            }
        }
    }
    for (int r = 0; r < 3; ++r) peaks[r] = refined_peaks[r];
    return count <= capacity ? count : -1;
}

double bz_cbrt(double x) {
    if (x == 0.0 || !isfinite(x)) return x;
    int e;
    double m = frexp(fabs(x), &e); /* |x| = m 2^e, m in [1/2, 1) */
    int r = e % 3;
    if (r < 0) r += 3;
    m = ldexp(m, r); /* in [1/2, 4): the exponent left is a multiple of 3 */
    const int q = (e - r) / 3;
    /* Halley's iteration (cubic convergence) from a linear start (error < 0.1). */
    double y = 0.6 + 0.25 * m;
    for (int k = 0; k < 4; ++k) {
        const double y3 = y * y * y;
        y = y * (y3 + 2.0 * m) / (2.0 * y3 + m);
    }
    /* One Newton correction with the residual y^3 - m computed to twice working
     * precision (fma), so the result is within half an ulp plus a tiny error. */
    const double y2 = y * y;
    const double y2_err = fma(y, y, -y2);
    const double residual = fma(y2, y, -m) + y2_err * y;
    y -= residual / (3.0 * y2);
    return copysign(ldexp(y, q), x);
}

void bz_limit_terms(const double peaks[3], double distance, double v, double a, double j,
                    double terms[3]) {
    const double dist = fabs(distance);
    terms[0] = dist * peaks[0] / v;
    terms[1] = sqrt(dist * peaks[1] / a);
    terms[2] = bz_cbrt(dist * peaks[2] / j);
}

double bz_duration(const double peaks[3], double distance, double v, double a, double j) {
    double terms[3];
    bz_limit_terms(peaks, distance, v, a, j, terms);
    double t = terms[0] > terms[1] ? terms[0] : terms[1];
    if (terms[2] > t) t = terms[2];
    return t * BZ_DURATION_ROUND_UP;
}

int bz_regime(const double terms[3]) {
    double top = terms[0] > terms[1] ? terms[0] : terms[1];
    if (terms[2] > top) top = terms[2];
    if (!(top > 0.0)) return BZ_REGIME_NONE;
    int count = 0, which = 0;
    for (int r = 2; r >= 0; --r) {
        if (terms[r] >= top * (1.0 - BZ_REACHED_RTOL)) {
            ++count;
            which = r;
        }
    }
    return count == 1 ? which : BZ_REGIME_MIXED;
}
