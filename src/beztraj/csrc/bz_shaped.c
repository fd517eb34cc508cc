/* Peaks of input-shaped unit moves and the shaped planner's duration search.
 *
 * A shaper convolves the unit move s(u(t / T)) with impulses A_i > 0 (sum 1) at
 * times t_i: f(t) = sum_i A_i s(u((t - t_i) / T)). In normalized time x = t / T the
 * copies start at the delays d_i = t_i / T, and between the sorted breakpoints
 * {d_i} u {d_i + 1} f is a polynomial: the sum of the copies active on that piece.
 * Mirrors beztraj.shapers.reference_unit_shaped_peaks (the numpy reference the tests
 * compare against) and the duration search of beztraj.shaping (Singer & Seering 1990;
 * Han, Song & Pak 2026, eq 8-14).
 */
#include <math.h>
#include <stddef.h>

#include "bz_kernel.h"
#include "bz_shape.h"

/* Bracketing cells per unit of normalized time: the density of the one-shape kernel
 * (32 cells on [0, 1/2]); shapers._CELLS_PER_UNIT. */
#define CELLS_PER_UNIT 64
/* Fewest cells on one piece (short overlap pieces); shapers._MIN_CELLS. */
#define MIN_CELLS 8
/* A piece lies inside one copy's support [d_i, d_i + 1], so it has at most this many
 * cells. */
#define MAX_CELLS CELLS_PER_UNIT
/* Search constants (shaping._SEARCH_RTOL, _FIXED_POINT_STEPS, _BISECTION_STEPS). */
#define SEARCH_RTOL 1e-12
#define FIXED_POINT_STEPS 20
#define BISECTION_STEPS 80

/* The copies active on one piece: f = sum_k weight[k] s(u(x - delay[k])). */
typedef struct {
    const shape_rows *rows;
    int n;
    double weight[BZ_MAX_IMPULSES];
    double delay[BZ_MAX_IMPULSES];
} shaped_piece;

/* Derivatives 0..5 of the piece's sum at x. Each copy's argument is clamped to its
 * support [0, 1], where it rests at the ends: orders 0-3 are exact there (eq 12:
 * s = 0 or 1, no velocity, acceleration or jerk), orders 4, 5 the one-sided limits
 * from inside the piece. */
static void eval_piece(const void *data, double x, double out[6]) {
    const shaped_piece *piece = data;
    for (int r = 0; r <= MAX_ORDER; ++r) out[r] = 0.0;
    for (int k = 0; k < piece->n; ++k) {
        double d[6];
        const double arg = fmin(fmax(x - piece->delay[k], 0.0), 1.0);
        shape_eval(piece->rows, arg, d);
        if (arg <= 0.0 || arg >= 1.0) {
            d[0] = arg <= 0.0 ? 0.0 : 1.0;
            d[1] = d[2] = d[3] = 0.0;
        }
        for (int r = 0; r <= MAX_ORDER; ++r) out[r] += piece->weight[k] * d[r];
    }
}

/* The local maxima of |f^(r)|, r = 1..3, on one piece [lo, lo + width] of cells
 * cells: every grid value, and every bracket (slope of |f^(r)| > 0 at a cell's start,
 * <= 0 at its end) refined; peaks[r - 1] takes the largest. */
static void piece_peaks(const shaped_piece *piece, double lo, double width, int cells,
                        int refine, double peaks[3]) {
    double x[MAX_CELLS + 1], slope[3][MAX_CELLS + 1];
    for (int g = 0; g <= cells; ++g) {
        double d[6];
        x[g] = lo + width * ((double)g / (double)cells);
        eval_piece(piece, x[g], d);
        for (int r = 0; r < 3; ++r) {
            slope[r][g] = d[r + 1] < 0.0 ? -d[r + 2] : d[r + 2];
            if (fabs(d[r + 1]) > peaks[r]) peaks[r] = fabs(d[r + 1]);
        }
    }
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < cells; ++c) {
            const double s_lo = slope[r][c], s_hi = slope[r][c + 1];
            if (!(s_lo > 0.0 && s_hi <= 0.0)) continue;
            const double a = x[c], b = x[c + 1];
            const double secant = s_lo / (s_lo - s_hi);
            const double start = a + (b - a) * fmin(fmax(secant, START_MARGIN), 1.0 - START_MARGIN);
            double best;
            if (refine) {
                double where;
                best = refine_maximum(eval_piece, piece, r + 1, a, b, start, &where);
            } else {
                /* One Newton step on f^(r+1) = 0 from the secant estimate (quadratic
                 * convergence): a lower bound close to the supremum. */
                double d[6];
                eval_piece(piece, start, d);
                const double trial = start - d[r + 2] / d[r + 3];
                const double newton = isnan(trial) ? start : fmin(fmax(trial, a), b);
                best = fabs(d[r + 1]);
                eval_piece(piece, newton, d);
                if (fabs(d[r + 1]) > best) best = fabs(d[r + 1]);
            }
            if (best > peaks[r]) peaks[r] = best;
        }
    }
}

int bz_unit_shaped_peaks(double m_t, double m_p, double duration, int n_impulses,
                         const double *amplitudes, const double *times,
                         const double *normalized, int refine, double out[3]) {
    if (n_impulses < 1 || n_impulses > BZ_MAX_IMPULSES) return -1;
    double scale[3];
    for (int r = 0; r < 3; ++r) scale[r] = pow(duration, -(double)(r + 1));
    double gap = INFINITY, top = amplitudes[0];
    for (int i = 1; i < n_impulses; ++i) {
        if (times[i] - times[i - 1] < gap) gap = times[i] - times[i - 1];
        if (amplitudes[i] > top) top = amplitudes[i];
    }
    if (n_impulses == 1 || gap >= duration) {
        /* Separate copies: the largest impulse sets every peak. */
        double s[3];
        if (normalized == NULL) {
            bz_peaks_and_maxima(m_t, m_p, s, NULL, 0);
            normalized = s;
        }
        for (int r = 0; r < 3; ++r) out[r] = top * normalized[r] * scale[r];
        return 0;
    }
    shape_rows rows;
    bz_shape_rows(&rows, m_t, m_p);
    double delay[BZ_MAX_IMPULSES], edge[2 * BZ_MAX_IMPULSES];
    int n_edges = 0;
    for (int i = 0; i < n_impulses; ++i) {
        delay[i] = times[i] / duration;
        edge[n_edges++] = delay[i];
        edge[n_edges++] = delay[i] + 1.0;
    }
    for (int i = 1; i < n_edges; ++i) { /* insertion sort, then drop repeats */
        const double e = edge[i];
        int k = i;
        for (; k > 0 && edge[k - 1] > e; --k) edge[k] = edge[k - 1];
        edge[k] = e;
    }
    int n_unique = 0;
    for (int i = 0; i < n_edges; ++i)
        if (n_unique == 0 || edge[i] != edge[n_unique - 1]) edge[n_unique++] = edge[i];
    double peaks[3] = {0.0, 0.0, 0.0};
    for (int p = 0; p + 1 < n_unique; ++p) {
        const double lo = edge[p], width = edge[p + 1] - edge[p], hi = lo + width;
        shaped_piece piece;
        piece.rows = &rows;
        piece.n = 0;
        for (int i = 0; i < n_impulses; ++i) {
            if (delay[i] <= lo && delay[i] + 1.0 >= hi) {
                piece.weight[piece.n] = amplitudes[i];
                piece.delay[piece.n] = delay[i];
                ++piece.n;
            }
        }
        if (piece.n == 0) continue; /* between separate copies: at rest */
        int cells = (int)ceil(CELLS_PER_UNIT * width);
        if (cells < MIN_CELLS) cells = MIN_CELLS;
        if (cells > MAX_CELLS) cells = MAX_CELLS; /* never: width <= 1 */
        piece_peaks(&piece, lo, width, cells, refine, peaks);
    }
    for (int r = 0; r < 3; ++r) out[r] = peaks[r] * scale[r];
    return 0;
}

/* Peak / limit of every joint at the unshaped duration T: the largest ratio, and
 * phi = ln max_r ratio_r^(1/r) (the secant's variable). */
static void shaped_ratios(const bz_shaped_problem *p, double duration, double *largest,
                          double *phi) {
    double top = 0.0, root = 0.0;
    for (int k = 0; k < p->n_joints; ++k) {
        if (!(p->distance[k] > 0.0)) continue;
        double unit[3];
        bz_unit_shaped_peaks(p->m_t[k], p->m_p[k], duration, p->n_impulses, p->amplitudes,
                             p->times, p->normalized + 3 * k, p->refine, unit);
        for (int r = 0; r < 3; ++r) {
            const double ratio = p->distance[k] * unit[r] / p->limits[3 * k + r];
            const double power = pow(ratio, 1.0 / (double)(r + 1));
            if (ratio > top) top = ratio;
            if (power > root) root = power;
        }
    }
    *largest = top;
    *phi = log(root);
}

double bz_shortest_shaped(const bz_shaped_problem *p, double lo, double hi, double first,
                          int *trials) {
    double duration = first, prev_x = 0.0, prev_phi = 0.0;
    int have_prev = 0, step = 0;
    for (; step < FIXED_POINT_STEPS + BISECTION_STEPS; ++step) {
        double largest, phi;
        shaped_ratios(p, duration, &largest, &phi);
        if (largest <= 1.0)
            hi = duration;
        else
            lo = duration;
        if (lo > 0.0 && hi <= lo * (1.0 + SEARCH_RTOL)) {
            ++step;
            break;
        }
        const double x = log(duration);
        double proposal;
        if (have_prev && phi != prev_phi)
            proposal = exp(x - phi * (x - prev_x) / (phi - prev_phi));
        else
            proposal = duration * exp(phi);
        prev_x = x;
        prev_phi = phi;
        have_prev = 1;
        /* A proposal at hi itself (phi = 0: exactly at the binding limit) is tried just
         * below it by the clamp, which ends the search if that is infeasible. */
        if (step >= FIXED_POINT_STEPS || !(lo < proposal && proposal <= hi))
            proposal = lo > 0.0 ? sqrt(lo * hi) : 0.5 * hi;
        /* Never closer than the tolerance to a bracket end, so the bracket shrinks. */
        duration = fmin(fmax(proposal, lo * (1.0 + 0.5 * SEARCH_RTOL)),
                        hi * (1.0 - 0.5 * SEARCH_RTOL));
    }
    if (trials != NULL) *trials = step;
    return hi;
}

double bz_shaped_objective(double m_t, double m_p, double distance, const double limits[3],
                           int n_impulses, const double *amplitudes, const double *times,
                           double last, int *trials) {
    double normalized[3];
    bz_peaks_and_maxima(m_t, m_p, normalized, NULL, 0);
    const double plain = bz_duration(normalized, distance, limits[0], limits[1], limits[2]);
    const double dist = fabs(distance);
    const bz_shaped_problem problem = {1,          &m_t,       &m_p,       &dist,
                                       limits,     normalized, n_impulses, amplitudes,
                                       times,      0};
    const double first = last > 0.0 && last < plain ? last : plain;
    return bz_shortest_shaped(&problem, 0.0, plain, first, trials);
}

void bz_shaped_peaks(double m_t, double m_p, double duration, int n_impulses,
                     const double *amplitudes, const double *times, double stop, int n_samples,
                     double out[3]) {
    /* shapers.shaped_peaks: samples t_k = linspace(0, stop, n_samples) of the shaped
     * unit move sum_i A_i s(u((t - t_i) / T)), its derivatives 1..3 at T = 1, their
     * largest magnitudes, scaled by T^-r. */
    shape_rows rows;
    bz_shape_rows(&rows, m_t, m_p);
    const double step = n_samples > 1 ? stop / (double)(n_samples - 1) : 0.0;
    double best[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < n_samples; ++k) {
        const double t = k == n_samples - 1 ? stop : (double)k * step;
        double total[3] = {0.0, 0.0, 0.0};
        for (int i = 0; i < n_impulses; ++i) {
            const double t_r = (t - times[i]) / duration;
            if (!(t_r > 0.0 && t_r < 1.0)) continue;
            double d[6];
            shape_eval(&rows, t_r, d);
            for (int r = 0; r < 3; ++r) total[r] += amplitudes[i] * d[r + 1];
        }
        for (int r = 0; r < 3; ++r)
            if (fabs(total[r]) > best[r]) best[r] = fabs(total[r]);
    }
    for (int r = 0; r < 3; ++r) out[r] = best[r] * pow(duration, -(double)(r + 1));
}
