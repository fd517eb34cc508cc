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
/* The search stops when its bracket is this tight (relative), and takes root-stretch
 * and secant steps this many times before it only bisects, for at most this many
 * bisections more. */
#define SEARCH_RTOL BZ_SHAPED_SEARCH_RTOL
#define FIXED_POINT_STEPS 20
#define BISECTION_STEPS 80

/* The copies active on one piece: f = sum_k weight[k] s(u(x - delay[k])). */
typedef struct {
    const shape_rows *rows;
    int n;
    double weight[BZ_MAX_IMPULSES];
    double delay[BZ_MAX_IMPULSES];
} shaped_piece;

/* Derivatives 1..highest of one copy, s(u(x - delay)), at x. Its argument is clamped
 * to its support [0, 1], where it rests at the ends: orders 1-3 are exact there
 * (eq 12: no velocity, acceleration or jerk), orders 4, 5 the one-sided limits from
 * inside the piece. */
static inline void copy_derivatives(const shape_rows *rows, double x, double delay,
                                    int highest, double d[6]) {
    const double arg = fmin(fmax(x - delay, 0.0), 1.0);
    shape_eval_range(rows, arg, 1, highest, d);
    if (arg <= 0.0 || arg >= 1.0) d[1] = d[2] = d[3] = 0.0;
}

/* Derivatives 1..highest of the piece's sum at x, in copy order (out has 6 slots;
 * out[0], the position, is not computed: 0). */
static inline void eval_piece_to(const shaped_piece *piece, double x, int highest,
                                 double out[6]) {
    for (int r = 0; r <= highest; ++r) out[r] = 0.0;
    for (int k = 0; k < piece->n; ++k) {
        double d[6];
        copy_derivatives(piece->rows, x, piece->delay[k], highest, d);
        for (int r = 1; r <= highest; ++r) out[r] += piece->weight[k] * d[r];
    }
}

/* Orders 1..5, as a bz_eval_fn (for refine_maximum, which reads orders >= 1). */
static void eval_piece(const void *data, double x, double out[6]) {
    eval_piece_to(data, x, MAX_ORDER, out);
}

/* The local maxima of |f^(r)|, r = 1..3, on one piece [lo, lo + width] of cells
 * cells: every grid value, and every bracket (slope of |f^(r)| > 0 at a cell's start,
 * <= 0 at its end) refined; peaks[r - 1] takes the largest. */
static void piece_peaks(const shaped_piece *piece, double lo, double width, int cells,
                        int refine, double peaks[3]) {
    double x[MAX_CELLS + 1], slope[3][MAX_CELLS + 1], sum[4][MAX_CELLS + 1];
    for (int g = 0; g <= cells; ++g) {
        x[g] = lo + width * ((double)g / (double)cells);
        sum[0][g] = sum[1][g] = sum[2][g] = sum[3][g] = 0.0;
    }
    /* Orders 1-4 on the grid, copy by copy (independent points, so the evaluations
     * overlap), each point's sum in copy order as eval_piece_to adds them. */
    for (int k = 0; k < piece->n; ++k) {
        const double weight = piece->weight[k];
        for (int g = 0; g <= cells; ++g) {
            double d[6];
            copy_derivatives(piece->rows, x[g], piece->delay[k], 4, d);
            for (int r = 0; r < 4; ++r) sum[r][g] += weight * d[r + 1];
        }
    }
    for (int g = 0; g <= cells; ++g) {
        for (int r = 0; r < 3; ++r) {
            slope[r][g] = sum[r][g] < 0.0 ? -sum[r + 1][g] : sum[r + 1][g];
            if (fabs(sum[r][g]) > peaks[r]) peaks[r] = fabs(sum[r][g]);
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
                eval_piece_to(piece, start, 5, d);
                const double trial = start - d[r + 2] / d[r + 3];
                const double newton = isnan(trial) ? start : fmin(fmax(trial, a), b);
                best = fabs(d[r + 1]);
                eval_piece_to(piece, newton, 3, d);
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
        /* A proposal at a bracket end itself (phi = 0: the binding ratio is 1 to
         * rounding, at a feasible or an infeasible trial) is tried just inside it by
         * the clamp, which ends the search if the other side is met there. */
        if (step >= FIXED_POINT_STEPS || !(lo <= proposal && proposal <= hi))
            proposal = lo > 0.0 ? sqrt(lo * hi) : 0.5 * hi;
        /* Never closer than the tolerance to a bracket end, so the bracket shrinks. */
        duration = fmin(fmax(proposal, lo * (1.0 + 0.5 * SEARCH_RTOL)),
                        hi * (1.0 - 0.5 * SEARCH_RTOL));
    }
    if (trials != NULL) *trials = step;
    return hi;
}

double bz_shaped_objective(bz_shaped_joint *joint, const double x[2]) {
    const double m_t = fmin(fmax(x[0], joint->bounds[0]), joint->bounds[1]);
    const double m_p = fmin(fmax(x[1], joint->bounds[2]), joint->bounds[3]);
    double normalized[3];
    bz_peaks_and_maxima(m_t, m_p, normalized, NULL, 0);
    const double *lim = joint->limits;
    const double plain = bz_duration(normalized, joint->distance, lim[0], lim[1], lim[2]);
    const double dist = fabs(joint->distance);
    const bz_shaped_problem problem = {1,          &m_t,       &m_p,       &dist,
                                       lim,        normalized, joint->n_impulses,
                                       joint->amplitudes,      joint->times, 0};
    /* Neighbouring shapes have nearly the same answer: start from the last one. */
    const double last = joint->last;
    const double first = last > 0.0 && last < plain ? last : plain;
    int trials = 0;
    const double found = bz_shortest_shaped(&problem, 0.0, plain, first, &trials);
    joint->last = found;
    joint->calls += 1;
    joint->trials += trials;
    return found;
}

/* Sort the simplex by value, stably (numpy's argsort of N + 1 <= 5 values is an
 * insertion sort). */
static void sort_simplex(int n, double sim[][BZ_NM_MAX_DIM], double fsim[]) {
    for (int i = 1; i <= n; ++i) {
        double f = fsim[i], v[BZ_NM_MAX_DIM];
        for (int k = 0; k < n; ++k) v[k] = sim[i][k];
        int j = i;
        for (; j > 0 && fsim[j - 1] > f; --j) {
            fsim[j] = fsim[j - 1];
            for (int k = 0; k < n; ++k) sim[j][k] = sim[j - 1][k];
        }
        fsim[j] = f;
        for (int k = 0; k < n; ++k) sim[j][k] = v[k];
    }
}

int bz_nelder_mead(bz_objective_fn f, void *data, int n, double *x, double xatol,
                   double fatol, int maxiter, double *best) {
    /* scipy.optimize's Nelder-Mead (adaptive=False, no bounds): reflection 1,
     * expansion 2, contraction 1/2, shrink 1/2; the initial simplex moves each
     * coordinate by 5 % (0.00025 if it is 0). */
    double sim[BZ_NM_MAX_DIM + 1][BZ_NM_MAX_DIM], fsim[BZ_NM_MAX_DIM + 1];
    double xbar[BZ_NM_MAX_DIM], xr[BZ_NM_MAX_DIM], xt[BZ_NM_MAX_DIM];
    if (n < 1 || n > BZ_NM_MAX_DIM) return -1;
    for (int j = 0; j <= n; ++j) {
        for (int k = 0; k < n; ++k) sim[j][k] = x[k];
        if (j > 0) sim[j][j - 1] = x[j - 1] != 0.0 ? (1.0 + 0.05) * x[j - 1] : 0.00025;
    }
    for (int j = 0; j <= n; ++j) fsim[j] = f(data, sim[j]);
    sort_simplex(n, sim, fsim);
    int iterations = 1;
    while (iterations < maxiter) {
        double dx = 0.0, df = 0.0;
        for (int j = 1; j <= n; ++j) {
            for (int k = 0; k < n; ++k) dx = fmax(dx, fabs(sim[j][k] - sim[0][k]));
            df = fmax(df, fabs(fsim[0] - fsim[j]));
        }
        if (dx <= xatol && df <= fatol) break;
        for (int k = 0; k < n; ++k) {
            double total = sim[0][k];
            for (int j = 1; j < n; ++j) total += sim[j][k];
            xbar[k] = total / n;
            xr[k] = 2.0 * xbar[k] - sim[n][k];
        }
        const double fxr = f(data, xr);
        int shrink = 0;
        if (fxr < fsim[0]) {
            for (int k = 0; k < n; ++k) xt[k] = 3.0 * xbar[k] - 2.0 * sim[n][k];
            const double fxe = f(data, xt);
            const double *keep = fxe < fxr ? xt : xr;
            for (int k = 0; k < n; ++k) sim[n][k] = keep[k];
            fsim[n] = fxe < fxr ? fxe : fxr;
        } else if (fxr < fsim[n - 1]) {
            for (int k = 0; k < n; ++k) sim[n][k] = xr[k];
            fsim[n] = fxr;
        } else if (fxr < fsim[n]) { /* outside contraction */
            for (int k = 0; k < n; ++k) xt[k] = 1.5 * xbar[k] - 0.5 * sim[n][k];
            const double fxc = f(data, xt);
            if (fxc <= fxr) {
                for (int k = 0; k < n; ++k) sim[n][k] = xt[k];
                fsim[n] = fxc;
            } else {
                shrink = 1;
            }
        } else { /* inside contraction */
            for (int k = 0; k < n; ++k) xt[k] = 0.5 * xbar[k] + 0.5 * sim[n][k];
            const double fxcc = f(data, xt);
            if (fxcc < fsim[n]) {
                for (int k = 0; k < n; ++k) sim[n][k] = xt[k];
                fsim[n] = fxcc;
            } else {
                shrink = 1;
            }
        }
        if (shrink) {
            for (int j = 1; j <= n; ++j) {
                for (int k = 0; k < n; ++k) sim[j][k] = sim[0][k] + 0.5 * (sim[j][k] - sim[0][k]);
                fsim[j] = f(data, sim[j]);
            }
        }
        ++iterations;
        sort_simplex(n, sim, fsim);
    }
    for (int k = 0; k < n; ++k) x[k] = sim[0][k];
    *best = fsim[0];
    return iterations;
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
