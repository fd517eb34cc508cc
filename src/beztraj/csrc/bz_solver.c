/* The exact shape solver: the global minimum of eq 14 over the shape box.
 *
 * Mirrors beztraj.solvers.exact step by step, one joint at a time:
 *   1. the single-limit certificate (minimize_shapes);
 *   2. inside the shipped table, a trust-region SLP from the interpolated optimal
 *      shapes of the cell's corners, one start per basin they hold
 *      (_minimize_from_table);
 *   3. outside it, the direct multi-start: the best local minima of the coarse
 *      shape grid and the best single-term minimizer (_minimize_direct).
 * The SLP (_slp) solves the 2-D minimax LP of the linearized pieces exactly by
 * enumerating its vertices (_minimax_lp) and tries a Newton/KKT step on the one or
 * two pieces that bind at the LP's step (_newton_steps); a trial is kept only if the
 * certified duration decreases.
 */
#include <math.h>
#include <string.h>

#include "bz_kernel.h"

#define M_T_LOWER 0.0
#define M_T_UPPER 0.75
#define M_P_LOWER 0.0
#define M_P_UPPER 1.5
/* exact._RADIUS_START, _RADIUS_STOP, _MAX_ITERATIONS, _FD_STEP, _HESS_STEP_T/P,
 * _BINDING_RTOL, _BASIN_STARTS, _SAME_BASIN, _TABLE_RADIUS_MIN: see there. */
#define RADIUS_START 0.04
#define RADIUS_STOP 1e-9
#define MAX_ITERATIONS 200
#define FD_STEP 1e-6
#define HESS_STEP_T 1e-4
#define HESS_STEP_P 1e-2
#define BINDING_RTOL 1e-9
#define BASIN_STARTS 3
#define SAME_BASIN 0.05
#define TABLE_RADIUS_MIN 1e-4
/* Starts of one problem at most: 4 table groups, or 3 grid basins + 1 single term. */
#define MAX_STARTS 4
/* A step whose decrease is at least this share of the predicted one grows the trust
 * radius by up to FAST_GROWTH (next_radius). */
#define GOOD_MODEL 0.9
#define FAST_GROWTH 8.0
/* Width of a cell of the peak search's grid (bz_peaks.c: 1/2 over 32 cells). */
#define GRID_CELL (0.5 / 32)

static const double EXPONENTS[3] = {1.0, 0.5, 1.0 / 3.0};

/* A shape with its certified cost and its smooth pieces to first order; the second
 * order (Hessian) of a piece is computed only when a Newton step needs it. */
typedef struct {
    double x[2];
    double cost;
    double peaks[3];
    int n;
    bz_piece piece[BZ_MAX_PIECES];
    double value[BZ_MAX_PIECES];    /* term value c S^e of the piece */
    double grad[BZ_MAX_PIECES][2];  /* its gradient in (m_t, m_p) */
    double dval[BZ_MAX_PIECES][2];  /* gradient of the piece's S (envelope theorem) */
    double sign[BZ_MAX_PIECES];
    double scale[BZ_MAX_PIECES];    /* d(c S^e)/dS */
    double scale2[BZ_MAX_PIECES];   /* d2(c S^e)/dS2 */
} state;

static double clip(double v, double lo, double hi) { return fmin(fmax(v, lo), hi); }

static double shape_cost(const double peaks[3], const double c[3]) {
    /* exact.shape_costs(...).max(): the certified duration in coefficient units. */
    const double t1 = c[0] * peaks[0], t2 = c[1] * sqrt(peaks[1]), t3 = c[2] * bz_cbrt(peaks[2]);
    double t = t1 > t2 ? t1 : t2;
    return t3 > t ? t3 : t;
}

/* exact._pieces at shape x: returns 0, or -1 if the shape has too many pieces or a
 * non-finite value (then the caller falls back). */
static int evaluate(state *s, double m_t, double m_p, const double c[3]) {
    s->x[0] = m_t;
    s->x[1] = m_p;
    s->n = bz_peaks_and_maxima(m_t, m_p, s->peaks, s->piece, BZ_MAX_PIECES);
    if (s->n < 0) return -1;
    /* The first three pieces are the grid's largest values; a refined maximum of the
     * same order within one grid cell and not below it is the same maximum, located
     * better: the grid piece is then dropped (the numpy solver keeps it as a near
     * duplicate plane; only the LP's and the steps' work differ). */
    int kept = 0;
    for (int p = 0; p < s->n; ++p) {
        int drop = 0;
        if (p < 3) {
            for (int q = 3; q < s->n && !drop; ++q)
                drop = s->piece[q].order == s->piece[p].order &&
                       s->piece[q].value >= s->piece[p].value &&
                       fabs(s->piece[q].t - s->piece[p].t) <= GRID_CELL;
        }
        if (!drop) s->piece[kept++] = s->piece[p];
    }
    s->n = kept;
    s->cost = shape_cost(s->peaks, c);
    if (!isfinite(s->cost)) return -1;
    const double h = FD_STEP;
    /* Envelope theorem: d|s^(r)(t*)|/dx = sign * ds^(r)/dx at the fixed t*; in m_t a
     * central difference, in m_p exact (the path is linear in m_p). */
    double plus[BZ_MAX_PIECES], minus[BZ_MAX_PIECES], dmp[BZ_MAX_PIECES];
    bz_piece_derivatives(m_t, m_p, h, s->n, s->piece, plus, minus, dmp);
    for (int p = 0; p < s->n; ++p) {
        const int o = s->piece[p].order;
        const double sum = plus[p] + minus[p];
        const double sign = sum > 0.0 ? 1.0 : (sum < 0.0 ? -1.0 : 0.0);
        s->sign[p] = sign;
        s->dval[p][0] = (plus[p] - minus[p]) * (sign / (2.0 * h));
        s->dval[p][1] = sign * dmp[p];
        const double e = EXPONENTS[o - 1], cc = c[o - 1], v = s->piece[p].value;
        s->value[p] = cc * pow(v, e);
        if (v > 0.0) {
            s->scale[p] = cc * e * pow(v, e - 1.0);
            s->scale2[p] = cc * e * (e - 1.0) * pow(v, e - 2.0);
        } else {
            s->scale[p] = s->scale2[p] = 0.0;
        }
        s->grad[p][0] = s->dval[p][0] * s->scale[p];
        s->grad[p][1] = s->dval[p][1] * s->scale[p];
        if (!isfinite(s->value[p]) || !isfinite(s->grad[p][0]) || !isfinite(s->grad[p][1]))
            return -1;
    }
    return 0;
}

/* exact._piece_hessians for piece p of s, through the term's power. */
static void piece_hessian(const state *s, int p, double hess[2][2]) {
    const double a = HESS_STEP_T, b = HESS_STEP_P;
    const double m_t = s->x[0], m_p = s->x[1], t = s->piece[p].t, sign = s->sign[p];
    const int o = s->piece[p].order;
    const double mt[6] = {m_t, m_t + a, m_t - a, m_t, m_t + a, m_t - a};
    const double mp[6] = {m_p, m_p, m_p, m_p + b, m_p + b, m_p + b};
    double f[6], g[6], f_tt = 0.0;
    for (int q = 0; q < 6; ++q) {
        double d[6];
        bz_shape_derivatives(mt[q], mp[q], t, o + 2, d);
        f[q] = sign * d[o];
        g[q] = sign * d[o + 1];
        if (q == 0) f_tt = sign * d[o + 2];
    }
    double h00 = (f[1] - 2.0 * f[0] + f[2]) / (a * a);
    double h01 = ((f[4] - f[1]) - (f[5] - f[2])) / (2.0 * a * b);
    double h11 = 0.0; /* every piece is linear in m_p at a fixed time (eq 13) */
    const double tx0 = (g[1] - g[2]) / (2.0 * a), tx1 = (g[3] - g[0]) / b;
    const double inverse = f_tt < 0.0 ? 1.0 / f_tt : 0.0;
    h00 -= tx0 * tx0 * inverse;
    h01 -= tx0 * tx1 * inverse;
    h11 -= tx1 * tx1 * inverse;
    const double sc = s->scale[p], sc2 = s->scale2[p];
    const double g0 = s->dval[p][0], g1 = s->dval[p][1];
    hess[0][0] = h00 * sc + g0 * g0 * sc2;
    hess[0][1] = h01 * sc + g0 * g1 * sc2;
    hess[1][0] = h01 * sc + g1 * g0 * sc2;
    hess[1][1] = h11 * sc + g1 * g1 * sc2;
}

/* exact._minimax_lp: exact minimum of max_p value_p + grad_p . d over lo <= d <= hi. */
static double minimax_lp(const state *s, const double lo[2], const double hi[2], double step[2]) {
    int keep[BZ_MAX_PIECES], n = 0;
    const double reach0 = fmax(-lo[0], hi[0]), reach1 = fmax(-lo[1], hi[1]);
    double floor_ = -INFINITY;
    for (int p = 0; p < s->n; ++p) {
        const double bound = fabs(s->grad[p][0]) * reach0 + fabs(s->grad[p][1]) * reach1;
        const double low = s->value[p] - bound;
        if (low > floor_) floor_ = low;
    }
    for (int p = 0; p < s->n; ++p) {
        const double bound = fabs(s->grad[p][0]) * reach0 + fabs(s->grad[p][1]) * reach1;
        if (s->value[p] + bound >= floor_) keep[n++] = p;
    }
    double best = INFINITY;
    step[0] = lo[0];
    step[1] = lo[1];
#define TRY(P0, P1)                                                                         \
    do {                                                                                    \
        const double q0 = (P0), q1 = (P1);                                                  \
        if (q0 >= lo[0] && q0 <= hi[0] && q1 >= lo[1] && q1 <= hi[1]) {                     \
            double model = -INFINITY;                                                       \
            for (int i_ = 0; i_ < n; ++i_) {                                                \
                const int p_ = keep[i_];                                                    \
                const double m_ = s->value[p_] + (q0 * s->grad[p_][0] + q1 * s->grad[p_][1]); \
                if (m_ > model) model = m_;                                                 \
            }                                                                               \
            if (model < best) {                                                             \
                best = model;                                                               \
                step[0] = q0;                                                               \
                step[1] = q1;                                                               \
            }                                                                               \
        }                                                                                   \
    } while (0)
    TRY(lo[0], lo[1]);
    TRY(lo[0], hi[1]);
    TRY(hi[0], lo[1]);
    TRY(hi[0], hi[1]);
    /* Two planes equal on a box edge. */
    for (int axis = 0; axis < 2; ++axis) {
        const int other = 1 - axis;
        for (int side = 0; side < 2; ++side) {
            const double fixed = side == 0 ? lo[axis] : hi[axis];
            for (int i = 0; i < n; ++i) {
                for (int k = i + 1; k < n; ++k) {
                    const int a = keep[i], b = keep[k];
                    const double dg_axis = s->grad[a][axis] - s->grad[b][axis];
                    const double dg_other = s->grad[a][other] - s->grad[b][other];
                    const double df = s->value[b] - s->value[a];
                    const double free_ = (df - dg_axis * fixed) / dg_other;
                    if (axis == 0)
                        TRY(fixed, free_);
                    else
                        TRY(free_, fixed);
                }
            }
        }
    }
    /* Three planes meet. */
    for (int i = 0; i < n; ++i) {
        for (int k = i + 1; k < n; ++k) {
            for (int l = k + 1; l < n; ++l) {
                const int a = keep[i], b = keep[k], c = keep[l];
                const double g10 = s->grad[a][0] - s->grad[b][0], g11 = s->grad[a][1] - s->grad[b][1];
                const double g20 = s->grad[a][0] - s->grad[c][0], g21 = s->grad[a][1] - s->grad[c][1];
                const double r1 = s->value[b] - s->value[a], r2 = s->value[c] - s->value[a];
                const double det = g10 * g21 - g11 * g20;
                TRY((r1 * g21 - r2 * g11) / det, (g10 * r2 - g20 * r1) / det);
            }
        }
    }
#undef TRY
    return best;
}

/* Solve the 3x3 system m y = rhs by Gaussian elimination with partial pivoting;
 * returns the determinant (0 if singular, then y is unset). */
static double solve3(double m[3][3], double rhs[3], double y[3]) {
    double det = 1.0;
    for (int col = 0; col < 3; ++col) {
        int piv = col;
        for (int r = col + 1; r < 3; ++r)
            if (fabs(m[r][col]) > fabs(m[piv][col])) piv = r;
        if (m[piv][col] == 0.0) return 0.0;
        if (piv != col) {
            for (int k = 0; k < 3; ++k) {
                const double tmp = m[col][k];
                m[col][k] = m[piv][k];
                m[piv][k] = tmp;
            }
            const double tmp = rhs[col];
            rhs[col] = rhs[piv];
            rhs[piv] = tmp;
            det = -det;
        }
        det *= m[col][col];
        for (int r = col + 1; r < 3; ++r) {
            const double f = m[r][col] / m[col][col];
            for (int k = col; k < 3; ++k) m[r][k] -= f * m[col][k];
            rhs[r] -= f * rhs[col];
        }
    }
    for (int r = 2; r >= 0; --r) {
        double sum = rhs[r];
        for (int k = r + 1; k < 3; ++k) sum -= m[r][k] * y[k];
        y[r] = sum / m[r][r];
    }
    return det;
}

/* exact._newton_steps: a second-order step on the one or two binding pieces. */
static int newton_step(const state *s, int *binding, double step[2]) {
    /* The same maximum can be a piece twice (the grid's largest value and its
     * refined bracket): a later binding piece equal to an earlier one is dropped. */
    int original[BZ_MAX_PIECES];
    memcpy(original, binding, sizeof(int) * (size_t)s->n);
    for (int j = 0; j < s->n; ++j) {
        if (!binding[j]) continue;
        for (int i = 0; i < j; ++i) {
            if (!original[i]) continue;
            const double gi = fmax(fabs(s->grad[i][0]), fabs(s->grad[i][1]));
            const double dg = fmax(fabs(s->grad[i][0] - s->grad[j][0]),
                                   fabs(s->grad[i][1] - s->grad[j][1]));
            if (fabs(s->value[i] - s->value[j]) <= 1e-12 * fabs(s->value[i]) && dg <= 1e-9 * gi) {
                binding[j] = 0;
                break;
            }
        }
    }
    int count = 0, a = -1, b = -1;
    for (int p = 0; p < s->n; ++p) {
        if (!binding[p]) continue;
        if (count == 0) a = p;
        if (count == 1) b = p;
        ++count;
    }
    step[0] = step[1] = 0.0;
    int ok = 0;
    if (count == 1) {
        double h[2][2];
        piece_hessian(s, a, h);
        const double det = h[0][0] * h[1][1] - h[0][1] * h[1][0];
        if (det > 0.0 && h[0][0] > 0.0) {
            const double g0 = s->grad[a][0], g1 = s->grad[a][1];
            step[0] = -(h[1][1] * g0 - h[0][1] * g1) / det;
            step[1] = -(h[0][0] * g1 - h[1][0] * g0) / det;
            ok = 1;
        }
    } else if (count == 2) {
        double ha[2][2], hb[2][2];
        piece_hessian(s, a, ha);
        piece_hessian(s, b, hb);
        const double q0 = s->grad[a][0] - s->grad[b][0], q1 = s->grad[a][1] - s->grad[b][1];
        const double qq = q0 * q0 + q1 * q1;
        const double lam0 = clip(-(s->grad[b][0] * q0 + s->grad[b][1] * q1) / qq, 0.0, 1.0);
        double w[2][2];
        for (int r = 0; r < 2; ++r)
            for (int k = 0; k < 2; ++k) w[r][k] = lam0 * ha[r][k] + (1.0 - lam0) * hb[r][k];
        double m[3][3] = {{w[0][0], w[0][1], q0}, {w[1][0], w[1][1], q1}, {q0, q1, 0.0}};
        double rhs[3] = {-s->grad[b][0], -s->grad[b][1], s->value[b] - s->value[a]};
        const double t0 = -q1, t1 = q0;
        const double curvature =
            t0 * (w[0][0] * t0 + w[0][1] * t1) + t1 * (w[1][0] * t0 + w[1][1] * t1);
        if (curvature > 0.0 && qq > 0.0 && isfinite(qq)) {
            double y[3];
            const double det = solve3(m, rhs, y);
            if (det != 0.0 && isfinite(det) && isfinite(y[0]) && isfinite(y[1]) &&
                isfinite(y[2]) && y[2] >= 0.0 && y[2] <= 1.0) {
                step[0] = y[0];
                step[1] = y[1];
                ok = 1;
            }
        }
    }
    if (ok && !(isfinite(step[0]) && isfinite(step[1]) &&
                fmax(fabs(step[0]), fabs(step[1])) <= RADIUS_START))
        ok = 0;
    if (!ok) step[0] = step[1] = 0.0;
    return ok;
}

/* exact._next_radius: the trust radius after a step, from a parabola along it. */
static double next_radius(double radius, double step, double predicted, double gain) {
    const double curvature = predicted - gain;
    const double alpha = curvature > 0.0 ? predicted / (2.0 * curvature) : INFINITY;
    const double target = step > 0.0 ? alpha * step : radius;
    /* A step that went to the edge of the region and whose linear model predicted
     * its decrease well grows the radius faster than the numpy rule's doubling: a
     * start in a cell crossed by a basin switch has a radius far too small. */
    const double grow = gain >= GOOD_MODEL * predicted ? FAST_GROWTH : 2.0;
    const double out = gain > 0.0 ? clip(target, 0.25 * radius, grow * radius)
                                  : clip(target, 0.1 * radius, 0.5 * radius);
    return fmin(out, RADIUS_START);
}

/* exact._slp from one start: on return *cur holds the final shape and its peaks.
 * Returns 0, or -1 if an evaluation failed or the iterations ran out. */
static int slp(state *cur, state *work, double m_t, double m_p, double radius, const double c[3]) {
    state *trial_lp = work, *trial_nt = work + 1;
    if (evaluate(cur, clip(m_t, M_T_LOWER, M_T_UPPER), clip(m_p, M_P_LOWER, M_P_UPPER), c))
        return -1;
    double cap = INFINITY;
    for (int it = 0; it < MAX_ITERATIONS; ++it) {
        if (!(radius >= RADIUS_STOP)) return 0;
        const double *x = cur->x;
        const double lo[2] = {fmax(-radius, M_T_LOWER - x[0]), fmax(-radius, M_P_LOWER - x[1])};
        const double hi[2] = {fmin(radius, M_T_UPPER - x[0]), fmin(radius, M_P_UPPER - x[1])};
        double step[2], newton[2];
        const double model = minimax_lp(cur, lo, hi, step);
        /* A model that predicts no decrease means a stationary point: stop there
         * (the numpy solver evaluates the trials first and may still take one that
         * wins by rounding alone; the certified cost differs by ~1e-15 at most). */
        if (cur->cost - model <= 1e-15 * cur->cost) return 0;
        int binding[BZ_MAX_PIECES];
        const double threshold = model - BINDING_RTOL * fabs(model);
        for (int p = 0; p < cur->n; ++p)
            binding[p] =
                cur->value[p] + (cur->grad[p][0] * step[0] + cur->grad[p][1] * step[1]) >= threshold;
        int at_top_ok = 1; /* every binding piece is at the top (its value is the cost) */
        for (int p = 0; p < cur->n; ++p)
            if (binding[p] && !(cur->value[p] >= cur->cost * (1.0 - BINDING_RTOL))) at_top_ok = 0;
        const int has_newton = newton_step(cur, binding, newton);
        /* After a Newton trial that lost, the next one is at most half as long. */
        const double length = fmax(fabs(newton[0]), fabs(newton[1]));
        const double scale = length > 0.0 ? cap / length : 1.0;
        if (scale < 1.0) {
            newton[0] *= scale;
            newton[1] *= scale;
        }
        if (has_newton && evaluate(trial_nt, clip(x[0] + newton[0], M_T_LOWER, M_T_UPPER),
                                   clip(x[1] + newton[1], M_P_LOWER, M_P_UPPER), c))
            return -1;
        /* A Newton trial that lowers the certified cost is taken at once, without the
         * LP trial (the numpy solver evaluates both and keeps the better; the LP gets
         * its turn at the next iteration): near an optimum Newton wins almost every
         * time, and this halves the evaluations. The radius is then at least twice the
         * step, as after a win there. Not at the last step: the stop needs the LP's. */
        if (has_newton && length >= RADIUS_STOP && trial_nt->cost < cur->cost) {
            const double capped = fmax(fabs(newton[0]), fabs(newton[1]));
            cap = INFINITY;
            radius = fmin(fmax(2.0 * capped, 0.5 * radius), RADIUS_START);
            state tmp;
            memcpy(&tmp, cur, sizeof(state));
            memcpy(cur, trial_nt, sizeof(state));
            memcpy(trial_nt, &tmp, sizeof(state));
            continue;
        }
        if (evaluate(trial_lp, clip(x[0] + step[0], M_T_LOWER, M_T_UPPER),
                     clip(x[1] + step[1], M_P_LOWER, M_P_UPPER), c))
            return -1;
        const double predicted = cur->cost - model;
        const double gain = cur->cost - trial_lp->cost;
        state *chosen = gain > 0.0 ? trial_lp : NULL;
        radius = next_radius(radius, fmax(fabs(step[0]), fabs(step[1])), predicted, gain);
        /* A model that predicts no decrease means a stationary point: stop there. */
        if (predicted <= 1e-15 * cur->cost) radius = 0.0;
        if (has_newton) {
            const double capped = fmax(fabs(newton[0]), fabs(newton[1]));
            cap = 0.5 * capped;
            if (trial_nt->cost < trial_lp->cost && trial_nt->cost < cur->cost) {
                cap = INFINITY;
                chosen = trial_nt;
                /* A winning step, however short (capped), never shrinks the radius. */
                radius = fmin(fmax(2.0 * capped, radius), RADIUS_START);
            }
        }
        /* Converged: the binding pieces are the maximum here, their full Newton step
         * is below the stopping radius and the LP's step found no decrease. */
        if (has_newton && length < RADIUS_STOP && at_top_ok && gain <= 0.0) radius = 0.0;
        if (chosen != NULL) {
            /* Swap the chosen trial in as the current state. */
            state tmp;
            memcpy(&tmp, cur, sizeof(state));
            memcpy(cur, chosen, sizeof(state));
            memcpy(chosen, &tmp, sizeof(state));
        }
    }
    return radius >= RADIUS_STOP ? -1 : 0;
}

/* Run the SLP from each start and keep the first best certified result. */
static int best_of_starts(int n, const double starts[][2], const double *radius,
                          const double c[3], double out[6]) {
    state s[3];
    double best = INFINITY;
    for (int k = 0; k < n; ++k) {
        if (slp(&s[0], &s[1], starts[k][0], starts[k][1], radius[k], c)) return -1;
        const double cost = shape_cost(s[0].peaks, c);
        if (cost < best) {
            best = cost;
            out[0] = s[0].x[0];
            out[1] = s[0].x[1];
            out[3] = s[0].peaks[0];
            out[4] = s[0].peaks[1];
            out[5] = s[0].peaks[2];
        }
    }
    return isfinite(best) ? 0 : -1;
}

/* Number of nodes <= v, minus one, clipped to a cell index (np.searchsorted right). */
static int cell_index(const double *nodes, int n, double v) {
    int lo = 0, hi = n; /* first index with nodes[i] > v */
    while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (nodes[mid] <= v)
            lo = mid + 1;
        else
            hi = mid;
    }
    int i = lo - 1;
    if (i < 0) i = 0;
    if (i > n - 2) i = n - 2;
    return i;
}

static double norm2(double a, double b) { return sqrt(a * a + b * b); }

/* exact._minimize_from_table for one problem at table coordinates (x, z). */
static int from_table(const bz_context *ctx, const double c[3], double x, double z,
                      double out[6]) {
    const int nx = ctx->table_nx, nz = ctx->table_nz;
    const int i = cell_index(ctx->table_x, nx, x), k = cell_index(ctx->table_z, nz, z);
    const double fx = (x - ctx->table_x[i]) / (ctx->table_x[i + 1] - ctx->table_x[i]);
    const double fz = (z - ctx->table_z[k]) / (ctx->table_z[k + 1] - ctx->table_z[k]);
    const double *sh = ctx->table_shapes;
    const int node[4][2] = {{i, k}, {i + 1, k}, {i, k + 1}, {i + 1, k + 1}};
    double corner[4][2];
    for (int q = 0; q < 4; ++q) {
        corner[q][0] = sh[(node[q][0] * nz + node[q][1]) * 2];
        corner[q][1] = sh[(node[q][0] * nz + node[q][1]) * 2 + 1];
    }
    const double weight[4] = {(1 - fx) * (1 - fz), fx * (1 - fz), (1 - fx) * fz, fx * fz};
    int group[4];
    for (int q = 0; q < 4; ++q) {
        group[q] = q;
        for (int r = 0; r < 4; ++r) {
            if (norm2(corner[q][0] - corner[r][0], corner[q][1] - corner[r][1]) < SAME_BASIN) {
                group[q] = r;
                break;
            }
        }
    }
    const double twist = norm2(corner[0][0] - corner[1][0] - corner[2][0] + corner[3][0],
                               corner[0][1] - corner[1][1] - corner[2][1] + corner[3][1]);
    double starts[MAX_STARTS][2], radius[MAX_STARTS];
    int n = 0;
    for (int q = 0; q < 4; ++q) {
        if (group[q] != q) continue;
        double w[4], total = 0.0, s0 = 0.0, s1 = 0.0;
        int all = 1;
        for (int r = 0; r < 4; ++r) {
            const int member = group[r] == q;
            all &= member;
            /* every member counts, even at weight 0 */
            w[r] = member ? weight[r] + 1e-300 : 0.0;
            s0 += w[r] * corner[r][0];
            s1 += w[r] * corner[r][1];
            total += w[r];
        }
        s0 /= total;
        s1 /= total;
        double spread = 0.0;
        for (int r = 0; r < 4; ++r)
            if (group[r] == q) spread = fmax(spread, norm2(corner[r][0] - s0, corner[r][1] - s1));
        starts[n][0] = s0;
        starts[n][1] = s1;
        radius[n] = clip(all ? twist : spread, TABLE_RADIUS_MIN, RADIUS_START);
        ++n;
    }
    return best_of_starts(n, (const double(*)[2])starts, radius, c, out);
}

/* exact._minimize_direct (with the single-term minimizers as the extra start). */
static int direct(const bz_context *ctx, const double c[3], double out[6]) {
    const int nt = ctx->grid_nt, np_ = ctx->grid_np;
    const double *terms = ctx->grid_terms;
#define GRID_COST(I)                                                                  \
    fmax(fmax(c[0] * terms[3 * (I)], c[1] * terms[3 * (I) + 1]), c[2] * terms[3 * (I) + 2])
    int best_idx[BASIN_STARTS];
    double best_cost[BASIN_STARTS];
    int found = 0;
    for (int a = 0; a < nt; ++a) {
        for (int b = 0; b < np_; ++b) {
            const int idx = a * np_ + b;
            const double cost = GRID_COST(idx);
            int minimum = 1;
            for (int da = -1; da <= 1 && minimum; ++da) {
                for (int db = -1; db <= 1; ++db) {
                    if (da == 0 && db == 0) continue;
                    const int aa = a + da, bb = b + db;
                    if (aa < 0 || aa >= nt || bb < 0 || bb >= np_) continue;
                    if (!(cost <= GRID_COST(aa * np_ + bb))) {
                        minimum = 0;
                        break;
                    }
                }
            }
            if (!minimum) continue;
            /* keep the BASIN_STARTS lowest, earlier index first on ties (stable) */
            int pos = found < BASIN_STARTS ? found : BASIN_STARTS;
            while (pos > 0 && cost < best_cost[pos - 1]) --pos;
            if (pos >= BASIN_STARTS) continue;
            const int last = found < BASIN_STARTS ? found : BASIN_STARTS - 1;
            for (int m = last; m > pos; --m) {
                best_cost[m] = best_cost[m - 1];
                best_idx[m] = best_idx[m - 1];
            }
            best_cost[pos] = cost;
            best_idx[pos] = idx;
            if (found < BASIN_STARTS) ++found;
        }
    }
#undef GRID_COST
    if (found == 0) return -1;
    double starts[MAX_STARTS][2], radius[MAX_STARTS];
    for (int k = 0; k < BASIN_STARTS; ++k) {
        /* fewer local minima than starts: repeat the best one */
        const int idx = k < found ? best_idx[k] : best_idx[0];
        starts[k][0] = ctx->grid_shapes[2 * idx];
        starts[k][1] = ctx->grid_shapes[2 * idx + 1];
        radius[k] = RADIUS_START;
    }
    int pick = 0;
    double pick_cost = INFINITY;
    for (int r = 0; r < 3; ++r) {
        const double cost = shape_cost(ctx->single_peaks[r], c);
        if (cost < pick_cost) {
            pick_cost = cost;
            pick = r;
        }
    }
    starts[BASIN_STARTS][0] = ctx->single[pick][0];
    starts[BASIN_STARTS][1] = ctx->single[pick][1];
    radius[BASIN_STARTS] = RADIUS_START;
    return best_of_starts(BASIN_STARTS + 1, (const double(*)[2])starts, radius, c, out);
}

int bz_solve_joint(const bz_context *ctx, double distance, double v, double a, double j,
                   double out[7]) {
    const double d = fabs(distance);
    if (d == 0.0) {
        out[0] = ctx->stationary[0];
        out[1] = ctx->stationary[1];
        out[2] = 0.0;
        out[3] = ctx->stationary_peaks[0];
        out[4] = ctx->stationary_peaks[1];
        out[5] = ctx->stationary_peaks[2];
        out[6] = BZ_REGIME_NONE;
        return BZ_OK;
    }
    /* exact.joint_coefficients, divided by their largest (only ratios matter). */
    double c[3] = {d / v, sqrt(d / a), bz_cbrt(d / j)};
    const double top = fmax(fmax(c[0], c[1]), c[2]);
    if (!(top > 0.0 && isfinite(top))) return BZ_NOT_CERTIFIED;
    for (int r = 0; r < 3; ++r) c[r] /= top;
    int status = -1;
    /* 1. Certificate r: term r is active and no other term exceeds it at its own
     * minimizer; the first that holds. */
    for (int r = 0; r < 3 && status != 0; ++r) {
        if (!(c[r] > 0.0)) continue;
        const double own = ctx->powers[r][r] * c[r];
        int ok = 1;
        for (int i = 0; i < 3; ++i)
            if (!(ctx->powers[r][i] * c[i] <= own)) ok = 0;
        if (ok) {
            out[0] = ctx->single[r][0];
            out[1] = ctx->single[r][1];
            out[3] = ctx->single_peaks[r][0];
            out[4] = ctx->single_peaks[r][1];
            out[5] = ctx->single_peaks[r][2];
            status = 0;
        }
    }
    if (status != 0) {
        /* exact.table_coordinates */
        const double *pw = ctx->powers[2];
        const double h = fmax(c[0] * pw[0], c[1] * pw[1]) / pw[2];
        const double z = log10(c[2] / h);
        const double x = c[1] / (c[0] + c[1]);
        if (z >= ctx->table_z_min && z <= 0.0)
            status = from_table(ctx, c, x, z, out);
        else
            status = direct(ctx, c, out);
    }
    if (status != 0) return BZ_NOT_CERTIFIED;
    double terms[3];
    bz_limit_terms(out + 3, d, v, a, j, terms);
    out[2] = bz_duration(out + 3, d, v, a, j);
    out[6] = bz_regime(terms);
    if (!(isfinite(out[2]) && out[2] > 0.0)) return BZ_NOT_CERTIFIED;
    return BZ_OK;
}
