/* The switch-time program of a bang-bang structure: constraint values and exact
 * Jacobians in the scaled segment durations (beztraj.optimal.switch_program).
 *
 * The control level of each segment is fixed; x_i = h_i / scale_t are the unknowns.
 * Knot states are the plain Taylor sums (segments.float_knot_states); a longer segment
 * i shifts the end state of the later knots by its Taylor step, so
 *     d x^(e)_m / d h_i = sum_{f >= e} D_f(i) tau^(f-e) / (f-e)!,  tau = t_m - t_{i+1},
 * D_f(i) the rate of x^(f) at the end of segment i (the next derivative, or the
 * control). A mode's end state z(T) = (I(T) - a(T)) / lambda, with I = lambda z + a the
 * modal rate, I_{i+1} = e^{lambda h_i} I_i + h_i (j_i phi_1 + s_i h_i phi_2), and
 *     d z(T) / d h_i = e^{lambda L} I_{i+1} + D_2(i) L phi_1(lambda L)
 *                      + D_3(i) L^2 phi_2(lambda L),  L = T - t_{i+1}.
 * Interior extrema of a derivative sit where the next one vanishes: their gradient is
 * the one at a fixed local time (envelope theorem).
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bz_kernel.h"

/* Below this |x| the phi-functions use their Taylor series (modal._PHI_SERIES_RADIUS);
 * terms are added until the next ones are below 2**-60 (17 at |x| = 0.5, at most 20). */
#define PHI_SERIES_RADIUS 0.5
#define PHI_SERIES_TERMS 20

static void phi12(double complex x, double complex *phi1, double complex *phi2)
{
    if (cabs(x) < PHI_SERIES_RADIUS) {
        double complex s1 = 0.0, s2 = 0.0, t1 = 1.0, t2 = 0.5;
        for (int n = 0; n < PHI_SERIES_TERMS; n++) {
            s1 += t1;
            s2 += t2;
            if (cabs(t1) < 0x1p-60 && cabs(t2) < 0x1p-60)
                break;
            t1 = t1 * x / (n + 2);
            t2 = t2 * x / (n + 3);
        }
        *phi1 = s1;
        *phi2 = s2;
        return;
    }
    double complex em1 = cexp(x) - 1.0;
    *phi1 = em1 / x;
    *phi2 = (em1 - x) / (x * x);
}

static const double FACTORIAL[5] = {1.0, 1.0, 2.0, 6.0, 24.0};

/* tau^p / p! for p = 0..4 (p! as a divisor, as the reference). */
static double taylor_weight(double tau, int p)
{
    double w = 1.0;
    for (int k = 0; k < p; k++)
        w *= tau;
    return w / FACTORIAL[p];
}

void bz_switch_sizes(const bz_switch_program *prog, int *m_eq, int *m_in)
{
    int order = prog->order, n = prog->n;
    int eq = order, in = (order - 1) * (n + 1) + (order == 3 ? n : 3 * n);
    for (int c = 0; c < prog->n_constraints; c++) {
        int q = prog->constraint_sizes[c];
        if (prog->bounds[c] > 0.0)
            in += q;
        else
            eq += 2 * q;
    }
    if (prog->duration > 0.0)
        eq += 1;
    *m_eq = eq;
    *m_in = in;
}

/* One interior extremum row: x^(d) at local time tau of segment i, its gradient. */
static void interior_row(const bz_switch_program *prog, int d, int i, double tau,
                         const double *states, const double *d_states, const double *rates,
                         const double *h, double *val, double *jac)
{
    int order = prog->order, n = prog->n;
    double ctrl = prog->levels[i] * prog->control_limit;
    double value = 0.0;
    for (int c = 0; c < n; c++)
        jac[c] = 0.0;
    for (int e = d; e < order; e++) {
        double w = taylor_weight(tau, e - d);
        value += states[e * (n + 1) + i] * w;
        const double *grad = d_states + ((size_t)e * (n + 1) + i) * n;
        for (int c = 0; c < n; c++)
            jac[c] += grad[c] * w;
    }
    value += ctrl * taylor_weight(tau, order - d);
    /* A root beyond the segment is clipped to its end: the knot value, which also
     * moves with the segment's own length. */
    if (tau >= h[i] && h[i] > 0.0)
        jac[i] += rates[d * n + i] * prog->scale_t;
    double limit = prog->limits[d - 1];
    double ratio = value / limit;
    *val = 1.0 - ratio * ratio;
    for (int c = 0; c < n; c++)
        jac[c] *= -2.0 * value / (limit * limit);
}

static double clip(double x, double hi)
{
    return fmin(fmax(x, 0.0), hi);
}

int bz_switch_evaluate(const bz_switch_program *prog, const double *x, double *eq,
                       double *eq_jac, double *in, double *in_jac)
{
    if (prog->n < 1)
        return -1;
    const int order = prog->order, n = prog->n;
    const double U = prog->control_limit, st = prog->scale_t;
    /* h, jerk0, snap (n); t (n + 1); states (order, n + 1); rates (order, n);
     * d_states (order, n + 1, n); modal rates I (n + 1, complex). */
    size_t doubles = 3 * (size_t)n + (n + 1) + (size_t)order * (n + 1) + (size_t)order * n
                     + (size_t)order * (n + 1) * n;
    double *work = malloc(doubles * sizeof(double));
    double complex *modal = malloc((size_t)(n + 1) * sizeof(double complex));
    if (!work || !modal) {
        free(work);
        free(modal);
        return -1;
    }
    double *h = work, *j0 = h + n, *snap = j0 + n, *t = snap + n, *states = t + (n + 1);
    double *rates = states + order * (n + 1), *d_states = rates + order * n;
    double *p = states, *v = states + (n + 1), *a = states + 2 * (n + 1);
    double *jk = order == 4 ? states + 3 * (n + 1) : NULL;

    /* Segments (switch_program.profile_of) and knot states (float_knot_states). */
    double jerk = 0.0;
    for (int i = 0; i < n; i++) {
        h[i] = (x[i] > 0.0 || isnan(x[i]) ? x[i] : 0.0) * st; /* a NaN stays visible */
        double ctrl = prog->levels[i] * U;
        if (order == 3) {
            j0[i] = ctrl;
            snap[i] = 0.0;
        } else {
            j0[i] = jerk;
            snap[i] = ctrl;
            jerk += ctrl * h[i];
        }
    }
    p[0] = v[0] = a[0] = t[0] = 0.0;
    for (int i = 0; i < n; i++) {
        double hi = h[i], h2 = hi * hi, h3 = h2 * hi;
        a[i + 1] = a[i] + (j0[i] * hi + snap[i] * h2 / 2.0);
        v[i + 1] = v[i] + (a[i] * hi + j0[i] * h2 / 2.0 + snap[i] * h3 / 6.0);
        p[i + 1] = p[i] + (v[i] * hi + a[i] * h2 / 2.0 + j0[i] * h3 / 6.0
                           + snap[i] * h2 * h2 / 24.0);
        t[i + 1] = t[i] + hi;
    }
    if (jk) {
        for (int i = 0; i < n; i++)
            jk[i] = j0[i];
        jk[n] = j0[n - 1] + snap[n - 1] * h[n - 1];
    }
    /* D_f(i): the rate of x^(f) at the end of segment i. */
    for (int f = 0; f < order; f++)
        for (int i = 0; i < n; i++)
            rates[f * n + i] = f < order - 1 ? states[(f + 1) * (n + 1) + i + 1]
                                             : prog->levels[i] * U;
    for (int e = 0; e < order; e++)
        for (int m = 0; m <= n; m++) {
            double *row = d_states + ((size_t)e * (n + 1) + m) * n;
            for (int i = 0; i < n; i++) {
                if (i >= m) {
                    row[i] = 0.0;
                    continue;
                }
                double tau = t[m] - t[i + 1], sum = 0.0;
                for (int f = e; f < order; f++)
                    sum += rates[f * n + i] * taylor_weight(tau, f - e);
                row[i] = sum * st;
            }
        }

    /* Equalities: the end state, the nominal modes, the duration. */
    int r_eq = 0, r_in = 0;
    for (int e = 0; e < order; e++, r_eq++) {
        double scale = prog->state_scales[e];
        eq[r_eq] = states[e * (n + 1) + n] / scale - (e == 0 ? 1.0 : 0.0);
        const double *grad = d_states + ((size_t)e * (n + 1) + n) * n;
        for (int i = 0; i < n; i++)
            eq_jac[(size_t)r_eq * n + i] = grad[i] / scale;
    }
    /* Inequalities: the knots, as 1 - (x / X)^2 >= 0. */
    for (int e = 1; e < order; e++) {
        double limit = prog->limits[e - 1];
        for (int m = 0; m <= n; m++, r_in++) {
            double s = states[e * (n + 1) + m], ratio = s / limit;
            const double *grad = d_states + ((size_t)e * (n + 1) + m) * n;
            in[r_in] = 1.0 - ratio * ratio;
            for (int i = 0; i < n; i++)
                in_jac[(size_t)r_in * n + i] = -2.0 * s / (limit * limit) * grad[i];
        }
    }
    /* Interior extrema: order 3, v where a vanishes; order 4, a where j vanishes, then v at
     * each of the two roots of a (the row order SwitchProgram._evaluate documents). */
    if (order == 3) {
        for (int i = 0; i < n; i++, r_in++) {
            double ctrl = prog->levels[i] * U;
            double root = ctrl != 0.0 ? -a[i] / ctrl : 0.0;
            interior_row(prog, 1, i, clip(root, h[i]), states, d_states, rates, h, in + r_in,
                         in_jac + (size_t)r_in * n);
        }
    } else {
        for (int i = 0; i < n; i++, r_in++) {
            double ctrl = prog->levels[i] * U;
            double root = ctrl != 0.0 ? -jk[i] / ctrl : 0.0;
            interior_row(prog, 2, i, clip(root, h[i]), states, d_states, rates, h, in + r_in,
                         in_jac + (size_t)r_in * n);
        }
        for (int branch = 0; branch < 2; branch++)
            for (int i = 0; i < n; i++, r_in++) {
                double ctrl = prog->levels[i] * U, ai = a[i], ji = jk[i];
                double disc = ji * ji - 2.0 * ctrl * ai;
                double root = sqrt(fmax(disc, 0.0)), r;
                if (ctrl != 0.0)
                    r = branch == 0 ? (-ji + root) / ctrl : (-ji - root) / ctrl;
                else
                    r = branch == 0 ? (ji != 0.0 ? -ai / ji : 0.0) : 0.0;
                if (!isfinite(r) || !(disc >= 0.0))
                    r = 0.0;
                interior_row(prog, 1, i, clip(r, h[i]), states, d_states, rates, h, in + r_in,
                             in_jac + (size_t)r_in * n);
            }
    }
    /* Modes: a nominal one's real then imaginary rows; a band's |z| bound per pole. */
    const double *pole_re = prog->pole_re, *pole_im = prog->pole_im;
    for (int c = 0; c < prog->n_constraints; c++) {
        int q = prog->constraint_sizes[c];
        double bound = prog->bounds[c];
        for (int k = 0; k < q; k++) {
            double complex lam = pole_re[k] + I * pole_im[k];
            double complex phi1, phi2;
            modal[0] = 0.0;
            for (int i = 0; i < n; i++) {
                double complex xi = lam * h[i];
                phi12(xi, &phi1, &phi2);
                double complex piece = h[i] * (j0[i] * phi1 + snap[i] * h[i] * phi2);
                modal[i + 1] = cexp(xi) * modal[i] + piece;
            }
            double complex z = (modal[n] - a[n]) / lam;
            double *re_jac, *im_jac = NULL;
            double scale = 0.0, radius = 0.0, size = cabs(z);
            double complex unit = 0.0;
            if (bound > 0.0) {
                radius = bound * cimag(lam);
                unit = size > 0.0 ? conj(z) / size : 0.0;
                in[r_in] = 1.0 - size / radius;
                re_jac = in_jac + (size_t)r_in * n;
            } else {
                double mag = cabs(lam);
                scale = mag * mag / (cimag(lam) * prog->accel_limit);
                eq[r_eq + k] = creal(z * scale);
                eq[r_eq + q + k] = cimag(z * scale);
                re_jac = eq_jac + (size_t)(r_eq + k) * n;
                im_jac = eq_jac + (size_t)(r_eq + q + k) * n;
            }
            for (int i = 0; i < n; i++) {
                double rest = t[n] - t[i + 1];
                double complex y = lam * rest, q1, q2;
                phi12(y, &q1, &q2);
                double complex dz = cexp(y) * modal[i + 1] + rates[2 * n + i] * rest * q1;
                if (order == 4)
                    dz = dz + rates[3 * n + i] * (rest * rest) * q2;
                dz = dz * st;
                if (bound > 0.0) {
                    re_jac[i] = -creal(unit * dz) / radius;
                } else {
                    double complex rel = dz * scale;
                    re_jac[i] = creal(rel);
                    im_jac[i] = cimag(rel);
                }
            }
            if (bound > 0.0)
                r_in++;
        }
        if (!(bound > 0.0))
            r_eq += 2 * q;
        pole_re += q;
        pole_im += q;
    }
    if (prog->duration > 0.0) {
        double total = 0.0;
        for (int i = 0; i < n; i++)
            total += h[i];
        eq[r_eq] = total / prog->duration - 1.0;
        for (int i = 0; i < n; i++)
            eq_jac[(size_t)r_eq * n + i] = st / prog->duration;
        r_eq++;
    }
    free(work);
    free(modal);
    return 0;
}
