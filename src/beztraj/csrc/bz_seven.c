/* The time-optimal 7-segment (bang-bang jerk) rest-to-rest profile in closed form, and
 * the profile of a given duration (beztraj.optimal.seven_segment).
 *
 * A jerk pulse +g of length t_j, an acceleration plateau t_a, a pulse -g, a cruise t_c
 * and the mirror image; the duration is 4 t_j + 2 t_a + t_c. Timings are written as
 * (t_j, t_a, t_c, v_p, a_p): the phase durations (s), the peak velocity and
 * acceleration. Inputs are trusted: limits finite and > 0, distances finite, >= 0
 * (a NaN distance counts as no move: the callers validate it first).
 */
#include <math.h>

#include "bz_kernel.h"


/* Newton steps that polish the closed-form cubic root: they take its residual to
 * rounding (on 1,500 random profiles a few ulps above the double root, the end
 * position's worst error falls from 3.6 to 2.6 eps). */
#define NEWTON_POLISH 2

/* The time-optimal timing of one joint: three cases, in order: the velocity limit is
 * reached (cruise >= 0); else the acceleration limit (D = v_p (t_j + v_p / A)); else
 * neither (D = 2 g t_j^3). */
static void own_timing(double d, double v, double a, double g, double out[5])
{
    double t_j, t_a;
    v *= 1.0 - BZ_SEVEN_LIMIT_MARGIN;
    a *= 1.0 - BZ_SEVEN_LIMIT_MARGIN;
    if (!(d > 0.0)) {
        out[0] = out[1] = out[2] = out[3] = out[4] = 0.0;
        return;
    }
    if (v * g >= a * a) {
        t_j = a / g;
        t_a = v / a - a / g;
    } else {
        t_j = sqrt(v / g);
        t_a = 0.0;
    }
    double accel_distance = v * (2.0 * t_j + t_a) / 2.0;
    if (2.0 * accel_distance <= d) {
        out[0] = t_j;
        out[1] = fmax(t_a, 0.0);
        out[2] = fmax((d - 2.0 * accel_distance) / v, 0.0);
        out[3] = v;
        out[4] = g * t_j;
        return;
    }
    t_j = a / g;
    double v_p = 2.0 * d / (t_j + sqrt(t_j * t_j + 4.0 * d / a));
    t_a = v_p / a - t_j;
    if (t_a >= 0.0) {
        out[0] = t_j;
        out[1] = t_a;
        out[2] = 0.0;
        out[3] = v_p;
        out[4] = a;
        return;
    }
    t_j = cbrt(d / (2.0 * g));
    out[0] = t_j;
    out[1] = out[2] = 0.0;
    out[3] = g * t_j * t_j;
    out[4] = g * t_j;
}

/* A timing's duration, summed in the order of its segments (the knot times'
 * running sum): a joint's own duration is its last knot, to the bit. */
static double timing_duration(const double timing[5])
{
    double t_j = timing[0], t_a = timing[1];
    return t_j + t_a + t_j + timing[2] + t_j + t_a + t_j;
}

/* The smaller positive root of x^3 + b x^2 + d for b < 0 < d: with beta = -b and
 * u = 1/x the largest root of u^3 - (beta/d) u + 1/d (Viete, no cancellation),
 * x = sqrt(3d/beta) / (2 cos(phi/3)), cos phi = -(3/(2 beta)) sqrt(3d/beta); Newton
 * steps that do not reduce the residual are refused. */
static double smaller_cubic_root(double b, double d)
{
    double beta = -b;
    double scale = sqrt(3.0 * d / beta);
    double phi = acos(fmin(fmax(-1.5 * scale / beta, -1.0), 1.0));
    double root = scale / (2.0 * cos(phi / 3.0));
    double residual = root * root * (root - beta) + d;
    for (int k = 0; k < NEWTON_POLISH; k++) {
        double slope = root * (3.0 * root - 2.0 * beta);
        if (slope == 0.0)
            break;
        double trial = root - residual / slope;
        double trial_residual = trial * trial * (trial - beta) + d;
        if (!(isfinite(trial) && fabs(trial_residual) < fabs(residual)))
            break;
        root = trial;
        residual = trial_residual;
    }
    return root;
}

/* The timing of duration T >= the own one: full jerk, the cruise velocity lowered to
 * V' <= v_p, from T = D/V' + V'/A + A/J (plateau, V' >= A^2/J) or, with w = sqrt(V'),
 * the smaller root of w^3 - (T sqrt J / 2) w^2 + D sqrt J / 2; the cruise fills T. A
 * duration not above the own one returns the own timing. */
static void timing_of_duration(double d, double a, double j, double big_t, const double own[5],
                               double out[5])
{
    if (!(d > 0.0) || !(big_t > timing_duration(own))) {
        for (int k = 0; k < 5; k++)
            out[k] = own[k];
        return;
    }
    a *= 1.0 - BZ_SEVEN_LIMIT_MARGIN;
    int use_plateau = own[3] >= a * a / j && big_t < d * j / (a * a) + 2.0 * a / j;
    double v_new;
    if (use_plateau) {
        double span = big_t - a / j;
        v_new = 2.0 * d / (span + sqrt(fmax(span * span - 4.0 * d / a, 0.0)));
    } else {
        double root_j = sqrt(j);
        double w = smaller_cubic_root(-big_t * root_j / 2.0, d * root_j / 2.0);
        v_new = w * w;
    }
    if (!(isfinite(v_new) && v_new > 0.0))
        v_new = own[3];
    v_new = fmin(v_new, own[3]);
    double t_j = use_plateau ? a / j : sqrt(v_new / j);
    double t_a = use_plateau ? v_new / a - a / j : 0.0;
    out[0] = t_j;
    out[1] = fmax(t_a, 0.0);
    out[2] = fmax(big_t - 4.0 * t_j - 2.0 * t_a, 0.0);
    out[3] = v_new;
    out[4] = j * t_j;
}

/* The seven segments of one timing: durations pulse, plateau, pulse, cruise and the
 * mirror image; jerks jerk * (+1, 0, -1, 0, -1, 0, +1), +0.0 where zero. */
static void write_segments(double t_j, double t_a, double t_c, double jerk, double *h,
                           double *jerk0)
{
    static const double signs[7] = {1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 1.0};
    const double phases[7] = {t_j, t_a, t_j, t_c, t_j, t_a, t_j};
    for (int s = 0; s < 7; s++) {
        h[s] = phases[s];
        jerk0[s] = jerk * signs[s] + 0.0;
    }
}

void bz_seven_segment_segments(long n, const double *t_j, const double *t_a, const double *t_c,
                               const double *jerk, double *segments)
{
    for (long i = 0; i < n; i++) {
        double moving_jerk = t_j[i] > 0.0 ? jerk[i] : 0.0;
        write_segments(t_j[i], t_a[i], t_c[i], moving_jerk, segments + 7 * i,
                       segments + 7 * (n + i));
    }
}

void bz_seven_segment_timing(long n, const double *distance, const double *v, const double *a,
                             const double *g, const double *duration, double *out)
{
    double own[5], timing[5];
    for (long i = 0; i < n; i++) {
        own_timing(distance[i], v[i], a[i], g[i], own);
        if (duration)
            timing_of_duration(distance[i], a[i], g[i], duration[i], own, timing);
        const double *chosen = duration ? timing : own;
        for (int k = 0; k < 3; k++)
            out[k * n + i] = chosen[k];
        out[3 * n + i] = chosen[3] * (1.0 + BZ_SEVEN_PEAK_ROUNDING);
        out[4 * n + i] = chosen[4] * (1.0 + BZ_SEVEN_PEAK_ROUNDING);
    }
}

void bz_seven_segment_sync(long n_problems, int n_dof, const double *distance, const double *v,
                           const double *a, const double *j, double *timing, double *segments,
                           double *peaks, double *own_duration, double *duration)
{
    long n = n_problems * (long)n_dof;
    double own[5], out[5];
    for (long p = 0; p < n_problems; p++) {
        double common = 0.0;
        for (int k = 0; k < n_dof; k++) {
            long i = p * n_dof + k;
            own_timing(distance[i], v[i], a[i], j[i], own);
            own_duration[i] = timing_duration(own);
            common = fmax(common, own_duration[i]);
        }
        duration[p] = common;
        for (int k = 0; k < n_dof; k++) {
            long i = p * n_dof + k;
            own_timing(distance[i], v[i], a[i], j[i], own);
            if (own_duration[i] < common)
                timing_of_duration(distance[i], a[i], j[i], common, own, out);
            else
                for (int c = 0; c < 5; c++)
                    out[c] = own[c];
            out[3] *= 1.0 + BZ_SEVEN_PEAK_ROUNDING;
            out[4] *= 1.0 + BZ_SEVEN_PEAK_ROUNDING;
            if (timing)
                for (int c = 0; c < 5; c++)
                    timing[c * n + i] = out[c];
            double jerk = out[0] > 0.0 ? j[i] : 0.0;
            if (segments)
                write_segments(out[0], out[1], out[2], jerk, segments + 7 * i,
                               segments + 7 * (n + i));
            if (peaks) {
                peaks[i] = out[3];
                peaks[n + i] = out[4];
                peaks[2 * n + i] = jerk;
                peaks[3 * n + i] = 0.0;
            }
        }
    }
}
