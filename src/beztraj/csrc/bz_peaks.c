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

#define PATH_DEGREE 10
#define TIME_DEGREE 4
#define MAX_ORDER 5
/* The bracketing grid on t_r in [0, 1/2] (profile._GRID_CELLS). */
#define GRID_CELLS 32
/* Safeguarded Newton steps per bracket at most, and the convergence in t_r
 * (profile._MAX_REFINE_STEPS, profile._STEP_TOL). */
#define MAX_REFINE_STEPS 40
#define STEP_TOL 1e-9
/* The Newton start stays this fraction of the cell away from its ends. */
#define START_MARGIN 0.05

/* Both curves in the power basis about their centre, w = x - 1/2: the path's
 * Bernstein form of degree 10 and the time law's of degree 4 become
 * sum_k c_k w^k with c_k = base_k + m slope_k. The base and slope coefficients are
 * dyadic rationals with small numerators, exact in double (bz_init computes them);
 * at |w| <= 1/2 the form is well conditioned, and by the curves' point symmetry
 * (s(1 - u) = 1 - s(u)) only odd powers remain besides c_0 = 1/2. */
static double path_base[PATH_DEGREE + 1], path_slope[PATH_DEGREE + 1];
static double time_base[TIME_DEGREE + 1], time_slope[TIME_DEGREE + 1];
static int initialized = 0;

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

void bz_init(void) {
    if (initialized) return;
    const double pb[PATH_DEGREE + 1] = {0, 0, 0, 0, 0, 0.5, 1, 1, 1, 1, 1};
    const double ps[PATH_DEGREE + 1] = {0, 0, 0, 0, 1, 0, -1, 0, 0, 0, 0};
    const double tb[TIME_DEGREE + 1] = {0, 0, 0.5, 1, 1};
    const double ts[TIME_DEGREE + 1] = {0, 1, 0, -1, 0};
    centered_power(pb, PATH_DEGREE, path_base);
    centered_power(ps, PATH_DEGREE, path_slope);
    centered_power(tb, TIME_DEGREE, time_base);
    centered_power(ts, TIME_DEGREE, time_slope);
    initialized = 1;
}

typedef struct {
    /* path[r][k]: coefficient of w^k in the r-th derivative, (k + r)!/k! c_{k+r} */
    double path[MAX_ORDER + 1][PATH_DEGREE + 1];
    double time[TIME_DEGREE + 1][TIME_DEGREE + 1];
} shape_rows;

static void derivative_rows(const double *base, const double *slope, double m, int degree,
                            int max_order, double *rows, int stride) {
    for (int k = 0; k <= degree; ++k) rows[k] = base[k] + m * slope[k];
    for (int r = 1; r <= max_order; ++r)
        for (int k = 0; k <= degree - r; ++k)
            rows[r * stride + k] = (double)(k + 1) * rows[(r - 1) * stride + k + 1];
}

static void shape_init(shape_rows *rows, double m_t, double m_p) {
    derivative_rows(path_base, path_slope, m_p, PATH_DEGREE, MAX_ORDER, &rows->path[0][0],
                    PATH_DEGREE + 1);
    derivative_rows(time_base, time_slope, m_t, TIME_DEGREE, TIME_DEGREE, &rows->time[0][0],
                    TIME_DEGREE + 1);
}

/* Derivatives 0..max_order at w of a curve: Horner's rule on w^2 over the powers of
 * one parity (the curve minus its centre value is odd, so its r-th derivative has
 * only odd powers for even r and only even powers for odd r). */
static void curve_derivatives(const double *rows, int stride, int degree, int max_order,
                              double w, double *out) {
    const double w2 = w * w;
    const int top = degree < max_order ? degree : max_order;
    for (int r = 0; r <= top; ++r) {
        const double *row = rows + r * stride;
        const int start = (r % 2 == 0) ? 1 : 0;
        int k = degree - r;
        if ((k - start) % 2 != 0) --k;
        double acc = 0.0;
        for (; k >= start; k -= 2) acc = acc * w2 + row[k];
        if (start == 1) acc *= w;
        out[r] = r == 0 ? row[0] + acc : acc;
    }
    for (int r = top + 1; r <= max_order; ++r) out[r] = 0.0;
}

static void faa_di_bruno(const double s[6], const double u[6], int max_order, double out[6]) {
    const double s0 = s[0], s1 = s[1], s2 = s[2], s3 = s[3], s4 = s[4], s5 = s[5];
    const double u1 = u[1], u2 = u[2], u3 = u[3], u4 = u[4], u5 = u[5];
    out[0] = s0;
    if (max_order >= 1) out[1] = s1 * u1;
    const double u1_2 = u1 * u1;
    if (max_order >= 2) out[2] = s2 * u1_2 + s1 * u2;
    const double u1_3 = u1_2 * u1, u1u2 = u1 * u2;
    if (max_order >= 3) out[3] = s3 * u1_3 + 3.0 * s2 * u1u2 + s1 * u3;
    if (max_order >= 4) {
        const double u2_2 = u2 * u2;
        out[4] = s4 * (u1_2 * u1_2) + 6.0 * s3 * (u1_2 * u2) + s2 * (4.0 * u1 * u3 + 3.0 * u2_2);
        out[4] += s1 * u4;
    }
    if (max_order >= 5) {
        out[5] = s5 * (u1_3 * u1_2) + 10.0 * s4 * (u1_3 * u2) +
                 s3 * (10.0 * u1_2 * u3 + 15.0 * u1u2 * u2) + s2 * (5.0 * u1 * u4 + 10.0 * u2 * u3) +
                 s1 * u5;
    }
}

static void shape_eval(const shape_rows *rows, double t, int max_order, double out[6]) {
    double u[6], s[6];
    curve_derivatives(&rows->time[0][0], TIME_DEGREE + 1, TIME_DEGREE, max_order, t - 0.5, u);
    for (int r = TIME_DEGREE + 1; r <= MAX_ORDER; ++r) u[r] = 0.0;
    curve_derivatives(&rows->path[0][0], PATH_DEGREE + 1, PATH_DEGREE, max_order,
                      u[0] - 0.5, s);
    for (int r = max_order + 1; r <= MAX_ORDER; ++r) s[r] = u[r] = 0.0;
    faa_di_bruno(s, u, max_order, out);
}

void bz_shape_derivatives(double m_t, double m_p, double t, int max_order, double out[6]) {
    shape_rows rows;
    shape_init(&rows, m_t, m_p);
    shape_eval(&rows, t, max_order, out);
}

/* Refine the local maximum of |s^(order)| bracketed in [lo, hi] (slope of |s^(order)|
 * > 0 at lo, <= 0 at hi) from start by safeguarded Newton steps on s^(order+1) = 0
 * (profile._refine_maxima). Returns the largest |s^(order)| met; *where its time. */
static double refine_maximum(const shape_rows *rows, int order, double lo, double hi,
                             double start, double *where) {
    double best = 0.0, x = start, d[6];
    *where = start;
    for (int step = 0; step < MAX_REFINE_STEPS; ++step) {
        shape_eval(rows, x, MAX_ORDER, d);
        const double f = d[order];
        if (fabs(f) > best) {
            best = fabs(f);
            *where = x;
        }
        const double sign = f < 0.0 ? -1.0 : 1.0;
        const double g = sign * d[order + 1];
        const double dg = sign * d[order + 2];
        if (g > 0.0)
            lo = x;
        else
            hi = x;
        const double newton = g / dg;
        const double trial = x - newton;
        /* Newton is trusted where |s^(order)| is concave; a step past the bracket is
         * clipped to its end, and a second push out of the same end bisects. */
        const int trusted = dg < 0.0 && isfinite(trial);
        const double clipped = fmin(fmax(trial, lo), hi);
        const int stalled = clipped == x && trial != x;
        const int take = trusted && !stalled;
        x = take ? clipped : 0.5 * (lo + hi);
        if ((take && fabs(newton) <= STEP_TOL) || hi - lo <= STEP_TOL) break;
    }
    shape_eval(rows, x, 3, d);
    if (fabs(d[order]) > best) {
        best = fabs(d[order]);
        *where = x;
    }
    return best;
}

int bz_peaks_and_maxima(double m_t, double m_p, double peaks[3], bz_piece *pieces,
                        int capacity) {
    shape_rows rows;
    double d[GRID_CELLS + 1][6];
    double slope[3][GRID_CELLS + 1];
    int at[3] = {0, 0, 0};
    shape_init(&rows, m_t, m_p);
    for (int g = 0; g <= GRID_CELLS; ++g) shape_eval(&rows, g * (0.5 / GRID_CELLS), 4, d[g]);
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
            const double value = refine_maximum(&rows, r + 1, lo, hi, start, &where);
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

double bz_duration(const double peaks[3], double distance, double v, double a, double j) {
    const double dist = fabs(distance);
    const double t1 = dist * peaks[0] / v;
    const double t2 = sqrt(dist * peaks[1] / a);
    const double t3 = bz_cbrt(dist * peaks[2] / j);
    double t = t1 > t2 ? t1 : t2;
    if (t3 > t) t = t3;
    return t * BZ_DURATION_ROUND_UP;
}
