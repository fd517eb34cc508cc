/* Internal to the kernel's C files (not part of bz_kernel.h): the shape's evaluation
 * rows, its derivatives at one time and the safeguarded Newton refinement of one
 * bracketed local maximum, shared by the peaks of one shape (bz_peaks.c) and of a
 * shaped motion, a sum of shifted copies (bz_shaped.c).
 *
 * Static inline, so that each caller gets the evaluation inlined into its loops (the
 * refinement takes its function as a pointer, constant at every call site).
 */
#ifndef BZ_SHAPE_H
#define BZ_SHAPE_H

#include <math.h>

#define MAX_ORDER 5
/* Safeguarded Newton steps per bracket at most, and the convergence in t_r
 * (bezier_profile._MAX_REFINE_STEPS, bezier_profile._STEP_TOL). */
#define MAX_REFINE_STEPS 40
#define STEP_TOL 1e-9
/* The Newton start stays this fraction of the cell away from its ends. */
#define START_MARGIN 0.05
#define PATH_ODD 5 /* c_1, c_3, c_5, c_7, c_9 */

typedef struct {
    /* s^(r) as a polynomial in w^2 (times w for even r): p[r][j] */
    double p[MAX_ORDER + 1][PATH_ODD];
    double t1, t3; /* u(t) = 1/2 + t1 tau + t3 tau^3, tau = t - 1/2 */
} shape_rows;

/* The rows of the shape (m_t, m_p) (bz_peaks.c). */
void bz_shape_rows(shape_rows *rows, double m_t, double m_p);

static inline double horner5(const double *p, double x) {
    return (((p[4] * x + p[3]) * x + p[2]) * x + p[1]) * x + p[0];
}

/* Derivatives lowest..highest (0 the position, <= 5) at t (eq 11 and Faa di Bruno;
 * out has 6 slots, the others untouched). Inlined with constant orders, those not
 * asked for cost nothing; each one asked for is the same arithmetic whatever the
 * range is. */
static inline void shape_eval_range(const shape_rows *rows, double t, int lowest,
                                    int highest, double out[6]) {
    const double tau = t - 0.5, tau2 = tau * tau;
    const double u1 = rows->t1 + 3.0 * rows->t3 * tau2;
    const double u2 = 6.0 * rows->t3 * tau;
    const double u3 = 6.0 * rows->t3;
    /* u^(4) = u^(5) = 0: the time law is cubic. */
    const double w = tau * (rows->t1 + rows->t3 * tau2), w2 = w * w; /* u(t) - 1/2 */
    const double *p0 = rows->p[0], *p1 = rows->p[1], *p2 = rows->p[2];
    const double *p3 = rows->p[3], *p4 = rows->p[4], *p5 = rows->p[5];
    const double s1 = horner5(p1, w2);
    const double s2 = w * (((p2[4] * w2 + p2[3]) * w2 + p2[2]) * w2 + p2[1]);
    const double s3 = ((p3[4] * w2 + p3[3]) * w2 + p3[2]) * w2 + p3[1];
    const double u1_2 = u1 * u1, u1_3 = u1_2 * u1, u1u2 = u1 * u2, u2_2 = u2 * u2;
    if (lowest <= 0) out[0] = 0.5 + w * horner5(p0, w2);
    out[1] = s1 * u1;
    out[2] = s2 * u1_2 + s1 * u2;
    out[3] = s3 * u1_3 + 3.0 * s2 * u1u2 + s1 * u3;
    if (highest < 4) return;
    const double s4 = w * ((p4[4] * w2 + p4[3]) * w2 + p4[2]);
    out[4] = s4 * (u1_2 * u1_2) + 6.0 * s3 * (u1_2 * u2) + s2 * (4.0 * u1 * u3 + 3.0 * u2_2);
    if (highest < 5) return;
    const double s5 = (p5[4] * w2 + p5[3]) * w2 + p5[2];
    out[5] = s5 * (u1_3 * u1_2) + 10.0 * s4 * (u1_3 * u2) +
             s3 * (10.0 * u1_2 * u3 + 15.0 * u1u2 * u2) + s2 * (10.0 * u2 * u3);
}

/* Position and derivatives 0..5 at t. */
static inline void shape_eval(const shape_rows *rows, double t, double out[6]) {
    shape_eval_range(rows, t, 0, MAX_ORDER, out);
}

/* A smooth function's derivatives 0..5 at x (6 slots), given its data. */
typedef void (*bz_eval_fn)(const void *data, double x, double out[6]);

/* Refine the local maximum of |f^(order)| bracketed in [lo, hi] (slope of |f^(order)|
 * > 0 at lo, <= 0 at hi) from start by safeguarded Newton steps on f^(order+1) = 0
 * (bezier_profile.refine_maxima), f = eval(data, .). Returns the largest |f^(order)|
 * met; *where its time. Every value is attained: never above the supremum. */
static inline double refine_maximum(bz_eval_fn eval, const void *data, int order, double lo,
                                    double hi, double start, double *where) {
    double best = 0.0, x = start, d[6];
    *where = start;
    for (int step = 0; step < MAX_REFINE_STEPS; ++step) {
        eval(data, x, d);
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
        /* Newton is trusted where |f^(order)| is concave; a step past the bracket is
         * clipped to its end, and a second push out of the same end bisects. */
        const int trusted = dg < 0.0 && isfinite(trial);
        const double clipped = fmin(fmax(trial, lo), hi);
        const int stalled = clipped == x && trial != x;
        const int take = trusted && !stalled;
        x = take ? clipped : 0.5 * (lo + hi);
        if ((take && fabs(newton) <= STEP_TOL) || hi - lo <= STEP_TOL) break;
    }
    eval(data, x, d);
    if (fabs(d[order]) > best) {
        best = fabs(d[order]);
        *where = x;
    }
    return best;
}

#endif
