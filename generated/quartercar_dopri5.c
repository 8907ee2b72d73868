/* quartercar_dopri5.c: Dormand-Prince 5(4) step kernels over lanes.
 *
 * Written by `make derive` (sympy 1.14.0, casadi 3.8.2); do not edit.
 * The tableau and controller constants come from derive/tableau.py; the
 * controller is that of Hairer's dopri5.f (DOPCOR). Python (runner/dopri5.py)
 * drives the integration: it chooses the lanes, their stops, output times
 * and road segments, and handles the events that these kernels report. One
 * call advances every active lane by one attempt.
 */
#include <math.h>
#include <string.h>

#include "quartercar.h"

/* tableau */
static const double C[7] = { 0.0, 0.2, 0.3, 0.8, 0.8888888888888888, 1.0, 1.0 };
/* (the stage matrix a enters through the generated M_dp5_stages functions) */
static const double E[7] = { 0.0012326388888888888, 0.0, -0.0042527702905061394, 0.03697916666666667, -0.05086379716981132, 0.0419047619047619, -0.025 };
static const double D[7] = { -1.1270175653862835, 0.0, 2.675424484351598, -5.685526961588504, 3.5219323679207912, -1.7672812570757455, 2.382468931778144 };

/* controller */
static const double SAFE = 0.9;
static const double FACC1 = 1.0 / 0.2;
static const double FACC2 = 1.0 / 10.0;
static const double BETA = 0.04;
static const double EXPO1 = 0.17;
static const double FACOLD_MIN = 0.0001;
static const double UROUND = 2.3e-16;
static const double STRETCH = 1.01;

/* lanes whose stages the blocked kernels compute together (derive/blocks.py) */
#define QC_DP5_BLOCK 8

/* On x86-64 Linux with GCC or Clang the blocked kernels are also compiled for
 * AVX2, chosen at load time where the CPU has it (4 lanes per instruction
 * instead of SSE2's 2). Without FMA contraction (AVX2 has none; build with
 * -ffp-contract=off where it would) each lane's results stay those of the
 * scalar functions, bit for bit. Define QC_DP5_NO_CLONES to leave them out. */
#if defined(__x86_64__) && defined(__linux__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(QC_DP5_NO_CLONES)
#define QC_DP5_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define QC_DP5_CLONES
#endif

int64_t quartercar_dp5_lanes_size(void) { return (int64_t)sizeof(qc_dp5_lanes); }

/* min and max without libm calls (the operands are finite where they are used) */
static double min2(double a, double b) { return a < b ? a : b; }
static double max2(double a, double b) { return a > b ? a : b; }

/* x^y for the controller (err^EXPO1, facold^BETA; DOPCOR's ERR**EXPO1 and
 * FACOLD**BETA): exp(y log x) in branch-free arithmetic that a compiler
 * vectorises over a block of lanes, for normal x > 0 (pow_applies;
 * controller_pow sends the others to pow). Against libm's pow: within 5 ulp
 * for the controller's errors (|log x| <= 30), growing as |y log x| / 2 ulp
 * beyond (the rounding of exp's argument); tests/test_dopri5.py measures it.
 * log: x = 2^e m with m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(s),
 * s = (m - 1) / (m + 1), |s| < 0.172, its series to s^23; exp: y log x =
 * k log 2 + r, |r| <= log(2) / 2, Taylor to r^13, 2^k from the bits. */
static double as_double(uint64_t bits) {
    double x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

static uint64_t as_bits(double x) {
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    return bits;
}

static inline double qc_pow(double x, double y) {
    const double LN2_HI = 6.93147180369123816490e-01, LN2_LO = 1.90821492927058770002e-10;
    const double SHIFT = 6755399441055744.0; /* 1.5 * 2^52: adding it rounds to an integer */
    const uint64_t bits = as_bits(x);
    /* exponent e (as a double) and mantissa m in [1, 2), then in [sqrt(1/2), sqrt(2)) */
    double e = as_double(as_bits(SHIFT) | (bits >> 52)) - (SHIFT + 1023.0);
    double m = as_double((bits & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL);
    const double big = (double)(m > 1.41421356237309504880);
    double s, s2, log_m, z, k, r, p;
    uint64_t k_bits;
    m = m - 0.5 * big * m;
    e = e + big;
    s = (m - 1.0) / (m + 1.0);
    s2 = s * s;
    log_m = 2.0 * s * (1.0 + s2 * (1.0 / 3 + s2 * (1.0 / 5 + s2 * (1.0 / 7 + s2 * (1.0 / 9
        + s2 * (1.0 / 11 + s2 * (1.0 / 13 + s2 * (1.0 / 15 + s2 * (1.0 / 17 + s2 * (1.0 / 19
        + s2 * (1.0 / 21 + s2 * (1.0 / 23))))))))))));
    z = y * (e * LN2_HI + (log_m + e * LN2_LO));
    k_bits = as_bits(z * 1.44269504088896340736 + SHIFT);  /* SHIFT + k, k = round(z / log 2) */
    k = as_double(k_bits) - SHIFT;
    r = (z - k * LN2_HI) - k * LN2_LO;
    p = 1.0 + r * (1.0 + r * (1.0 / 2 + r * (1.0 / 6 + r * (1.0 / 24 + r * (1.0 / 120
        + r * (1.0 / 720 + r * (1.0 / 5040 + r * (1.0 / 40320 + r * (1.0 / 362880
        + r * (1.0 / 3628800 + r * (1.0 / 39916800 + r * (1.0 / 479001600
        + r * (1.0 / 6227020800.0)))))))))))));
    /* 2^k: |y log x| <= 745 |y|, within the normal exponents for |y| < 1 */
    return p * as_double((k_bits - as_bits(SHIFT) + 1023) << 52);
}

/* 1 where qc_pow applies: normal x > 0 (not 0, subnormal, infinite or NaN). */
static int pow_applies(double x) {
    return x >= 2.2250738585072014e-308 && x <= 1.7976931348623157e308;
}

static double controller_pow(double x, double y) {
    return pow_applies(x) ? qc_pow(x, y) : pow(x, y);
}

#define FLAG_REJECTED 1
#define FLAG_LAST 2

/* The checks at the top of DOPCOR's step loop, for lane i. */
static void top_of_step(qc_dp5_lanes *s, int64_t i) {
    double t = s->t[i], h = s->h[i];
    if (s->nstep[i] >= s->max_steps) {
        s->event[i] = QC_DP5_MAX_STEPS;
        return;
    }
    if (0.1 * fabs(h) <= fabs(t) * UROUND) {
        s->event[i] = QC_DP5_STEP_TOO_SMALL;
        return;
    }
    if ((t + STRETCH * h - s->t_stop[i]) * s->direction > 0.0) {
        s->h[i] = s->t_stop[i] - t;
        s->flags[i] |= FLAG_LAST;
    }
}

/* 1 for an event the caller must handle now (not none, not a retired or finished lane). */
static int pending(const qc_dp5_lanes *s, int64_t i) {
    return s->event[i] != QC_DP5_NONE && s->event[i] != QC_DP5_RETIRED &&
           s->event[i] != QC_DP5_FINISHED;
}

int64_t quartercar_dp5_prepare(qc_dp5_lanes *s) {
    int64_t i, events = 0;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] == QC_DP5_NONE) top_of_step(s, i);
        events += pending(s, i);
    }
    return events;
}

/* CONTD5 as a polynomial in theta: power-basis coefficients of one quantity. */
static void power_basis(const double r[5], double q[5]) {
    q[0] = r[0];
    q[1] = r[1] + r[2];
    q[2] = r[3] + r[4] - r[2];
    q[3] = -(r[3] + 2.0 * r[4]);
    q[4] = r[4];
}

static double poly(const double q[5], double x) {
    return q[0] + x * (q[1] + x * (q[2] + x * (q[3] + x * q[4])));
}

static double dpoly(const double q[5], double x) {
    return q[1] + x * (2.0 * q[2] + x * (3.0 * q[3] + x * 4.0 * q[4]));
}

/* max |p(theta)| over theta in [0, end]: the end points and the interior
 * critical points, bracketed on 8 sub-intervals (a zero of p' at a
 * sub-interval's start counts there) and bisected until p, which departs from
 * its value at a critical point by at most max |p''| d^2 / 2 at a distance d,
 * is known there to 1e-14 of the maximum (curvature: a bound of |p''| on
 * [0, end]; ends: max(|p(0)|, |p(end)|)). */
static double abs_max(const double q[5], double end, double curvature, double ends) {
    double best = ends, lo, hi, flo, mid, fmid;
    int j, it;
    for (j = 0; j < 8; ++j) {
        lo = j / 8.0 * end;
        hi = (j + 1) / 8.0 * end;
        flo = dpoly(q, lo);
        if (!(flo * dpoly(q, hi) < 0.0)) {  /* no sign change inside; p' may vanish at lo */
            if (flo == 0.0) best = max2(best, fabs(poly(q, lo)));
            continue;
        }
        for (it = 0; it < 60 && curvature * (hi - lo) * (hi - lo) > 2e-14 * best; ++it) {
            mid = 0.5 * (lo + hi);
            fmid = dpoly(q, mid);
            if (flo * fmid <= 0.0) {
                hi = mid;
            } else {
                lo = mid;
                flo = fmid;
            }
        }
        mid = fabs(poly(q, 0.5 * (lo + hi)));
        if (mid > best) best = mid;
    }
    return best;
}

/* max(peak, max |p(theta)| over theta in [0, end]), searching the interior
 * only when bounds leave it open: where |p'| > 0 (p is monotonic), and where
 * p departs from its chord by at most max |p''| end^2 / 8, the end points
 * settle it (to 1e-13 of their value for the second bound). */
static double raised_peak(const double q[5], double end, double peak) {
    const double a2 = fabs(q[2]), a3 = fabs(q[3]), a4 = fabs(q[4]);
    const double ends = max2(fabs(q[0]), fabs(poly(q, end)));
    double curvature, chord;
    peak = max2(peak, ends);
    if (fabs(q[1]) > (2.0 * a2 + (3.0 * a3 + 4.0 * a4 * end) * end) * end) return peak;
    curvature = 2.0 * a2 + (6.0 * a3 + 12.0 * a4 * end) * end;
    chord = curvature * end * end / 8.0;
    if (ends + chord <= peak || chord <= 1e-13 * ends) return peak;
    return max2(peak, abs_max(q, end, curvature, ends));
}

/* The error estimate of lane i, once its seven stages k[i] and y_new[i] are
 * computed (from err_terms = h sum_j e_j k_j when given); n is the state
 * dimension (a constant in the model kernels, so that the compiler
 * specialises the inlined copy). */
static inline double error_norm(const qc_dp5_lanes *s, int64_t i, const int64_t n,
                                const double *err_terms) {
    const double *y = s->y + i * n, *y_new = s->y_new + i * n, *k = s->k + i * 7 * n;
    double err = 0.0, sk, ei;
    int64_t m, j;
    for (m = 0; m < n; ++m) {
        if (err_terms) {
            ei = err_terms[m];
        } else {
            ei = 0.0;
            for (j = 0; j < 7; ++j) ei += E[j] * k[j * n + m];
            ei = s->h[i] * ei;
        }
        sk = s->atol + s->rtol * max2(fabs(y[m]), fabs(y_new[m]));
        ei = ei / sk;
        err += ei * ei;
    }
    return sqrt(err / (double)n);
}

/* The controller of lane i given its error estimate err, with fac11 =
 * err^EXPO1 and facold_beta = facold^BETA. A rejected step is done here
 * (returns 0). An accepted one (returns 1) has its dense-output coefficients
 * and the next step *hnew; accept_step ends it. */
static inline int decide_step(qc_dp5_lanes *s, int64_t i, const int64_t n, double err,
                              double fac11, double facold_beta, const double *d5_terms,
                              double *hnew) {
    double *y = s->y + i * n, *y_new = s->y_new + i * n, *k = s->k + i * 7 * n;
    double *dense = s->dense + i * 5 * n;
    const double h = s->h[i];
    double fac;
    int64_t m, j;
    s->nstep[i] += 1;
    s->nfev[i] += 6;
    if (!isfinite(err)) {
        s->event[i] = QC_DP5_NONFINITE;
        s->accepted[i] = 0;
        return 0;
    }
    fac = fac11 / facold_beta;
    fac = max2(FACC2, min2(FACC1, fac / SAFE));
    if (err > 1.0) {
        s->h[i] = h / min2(FACC1, fac11 / SAFE);
        s->accepted[i] = 0;
        s->flags[i] = FLAG_REJECTED;
        if (s->naccept[i] >= 1) s->nreject[i] += 1;
        top_of_step(s, i);
        return 0;
    }
    *hnew = h / fac;
    s->facold[i] = max2(err, FACOLD_MIN);
    s->naccept[i] += 1;
    s->accepted[i] = 1;
    for (m = 0; m < n; ++m) {
        double ydiff = y_new[m] - y[m], bspl = h * k[m] - ydiff, d5 = 0.0;
        if (d5_terms) {
            d5 = d5_terms[m];
        } else {
            for (j = 0; j < 7; ++j) d5 += D[j] * k[j * n + m];
            d5 = h * d5;
        }
        dense[m] = y[m];
        dense[n + m] = ydiff;
        dense[2 * n + m] = bspl;
        dense[3 * n + m] = -h * k[6 * n + m] + ydiff - bspl;
        dense[4 * n + m] = d5;
    }
    return 1;
}

/* The end of the step lane i's decide_step accepted: outputs over (t, t_new]
 * (theta in (0, end]: a step cut short at an event ends before 1), the state
 * y_new[i] at t_new becomes y[i], and k[i, 0] the last stage (FSAL) unless the
 * caller restarts the derivative (cut). */
static inline void accept_step(qc_dp5_lanes *s, int64_t i, const int64_t n, double hnew,
                               double end, int cut) {
    double *y = s->y + i * n, *y_new = s->y_new + i * n, *k = s->k + i * 7 * n;
    const double *dense = s->dense + i * 5 * n;
    const double h = s->h[i];
    const int last = (s->flags[i] & FLAG_LAST) && !cut;
    const double t_new = last ? s->t_stop[i] : s->t[i] + end * h;  /* (end * h is h at 1) */
    int64_t m, j, e;
    s->t_old[i] = s->t[i];
    s->h_old[i] = h;
    /* peaks of |w . y(t)| over the step, p(theta) = r0 + theta (r1 + (1 - theta) (r2
     * + theta (r3 + (1 - theta) r4))); the search is skipped when the bound
     * |r0| + |r1| + |r2| / 4 + 4 |r3| / 27 + |r4| / 16 >= max |p| on [0, 1]
     * (the maxima of theta (1 - theta), theta^2 (1 - theta), theta^2 (1 - theta)^2)
     * shows the step cannot raise the peak */
    for (e = 0; e < s->n_peaks; ++e) {
        double r[5] = {0, 0, 0, 0, 0}, q[5], *peak = s->peaks + i * s->n_peaks + e;
        const double *w = s->peak_weights + e * n;
        for (m = 0; m < n; ++m) {
            if (w[m] == 0.0) continue;  /* (weights pick states: most are 0) */
            for (j = 0; j < 5; ++j) r[j] += w[m] * dense[j * n + m];
        }
        if (fabs(r[0]) + fabs(r[1]) + 0.25 * fabs(r[2]) + (4.0 / 27.0) * fabs(r[3])
            + 0.0625 * fabs(r[4]) > *peak) {
            power_basis(r, q);
            *peak = raised_peak(q, end, *peak);
        }
    }
    /* states at the output times in (t_old, t_new] */
    for (e = s->next_eval[i];
         e < s->n_eval && (s->t_eval[e] - t_new) * s->direction <= 0.0; ++e) {
        double theta = (s->t_eval[e] - s->t_old[i]) / h, theta1 = 1.0 - theta;
        double *out = s->y_eval + s->lane_id[i] * n * s->n_eval + e;
        s->mode_eval[s->lane_id[i] * s->n_eval + e] = s->mode[i];
        for (m = 0; m < n; ++m)
            out[m * s->n_eval] = dense[m] + theta * (dense[n + m] + theta1 * (dense[2 * n + m]
                + theta * (dense[3 * n + m] + theta1 * dense[4 * n + m])));
    }
    s->next_eval[i] = e;
    for (m = 0; m < n; ++m) {
        y[m] = y_new[m];
        if (!cut) k[m] = k[6 * n + m];
    }
    s->t[i] = t_new;
    /* the history of a single trajectory (the caller keeps room for a row) */
    if (i == 0 && s->hist_count < s->hist_capacity) {
        double *row = s->hist + s->hist_count * (4 + 6 * n);
        row[0] = t_new;
        row[1] = s->t_old[i];
        row[2] = h;
        for (m = 0; m < n; ++m) row[3 + m] = y[m];
        for (m = 0; m < 5 * n; ++m) row[3 + n + m] = dense[m];
        row[3 + 6 * n] = (double)s->mode[i];
        s->hist_count += 1;
    }
    if (fabs(hnew) > s->hmax) hnew = s->direction * s->hmax;
    if (s->flags[i] & FLAG_REJECTED) hnew = s->direction * min2(fabs(hnew), fabs(h));
    if (last) {
        if (t_new == s->t_end) {
            s->event[i] = QC_DP5_FINISHED;
            s->n_finished += 1;
        } else {
            s->event[i] = QC_DP5_REACHED_STOP;
        }
    }
    s->flags[i] = 0;
    s->h[i] = hnew;
    if (s->event[i] == QC_DP5_NONE) top_of_step(s, i);
}

/* Error estimate and controller of lane i after its stages: see decide_step. */
static inline int control_step(qc_dp5_lanes *s, int64_t i, const int64_t n,
                               const double *err_terms, const double *d5_terms, double *hnew) {
    const double err = error_norm(s, i, n, err_terms);
    return decide_step(s, i, n, err, controller_pow(err, EXPO1),
                       controller_pow(s->facold[i], BETA), d5_terms, hnew);
}

/* One whole step of lane i after its stages (no events inside steps). */
static inline void finish_step(qc_dp5_lanes *s, int64_t i, const int64_t n,
                               const double *err_terms, const double *d5_terms) {
    double hnew;
    if (control_step(s, i, n, err_terms, d5_terms, &hnew)) accept_step(s, i, n, hnew, 1.0, 0);
}

int64_t quartercar_dp5_finish(qc_dp5_lanes *s) {
    int64_t i, events = 0;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        finish_step(s, i, s->n_states, 0, 0);
        events += pending(s, i);
    }
    return events;
}
/* The piece of lane i's current road segment [lo, hi] that holds argument a
 * (the last one whose knot is <= a; lo before the first knot): a walk of a few
 * pieces from the cursor, where the previous evaluation was (lanes move
 * forward, rejected steps a little back), else a bisection. */
static int64_t road_piece(const qc_dp5_lanes *s, int64_t i, double a) {
    const double *knot = s->road_knots;
    const int64_t lo = s->road_lo[i], hi = s->road_hi[i];
    int64_t j = s->road_piece[i], walk, top;
    if (j < lo || j > hi) j = lo;
    for (walk = 0; walk < 8; ++walk) {
        if (j < hi && a >= knot[j + 1]) {
            ++j;
        } else if (j > lo && a < knot[j]) {
            --j;
        } else {
            return j;
        }
    }
    j = lo;  /* knot[j] <= a < knot[top + 1] (or j = lo, top = hi) */
    top = hi;
    while (j < top) {
        const int64_t mid = j + (top - j + 1) / 2;
        if (a >= knot[mid]) {
            j = mid;
        } else {
            top = mid - 1;
        }
    }
    return j;
}

/* The value of piece j at the road argument a (the same arithmetic as
 * runner/roads/pieces.py's numpy evaluation). */
static inline double piece_value(const qc_dp5_lanes *s, int64_t j, double a) {
    const double *c = s->road_coef + 4 * j, d = a - s->road_knots[j];
    double xr = c[0] + d * (c[1] + d * (c[2] + d * c[3]));
    if (s->road_wave) {
        const double *w = s->road_wave + 3 * j;
        xr += w[0] * cos(w[1] * a + w[2]);
    }
    return xr;
}

/* Road displacement xr [m] of lane i at time t: on the piece of its current
 * segment at the road argument a = scale t + shift (wrapped into one period),
 * c0 + c1 d + c2 d^2 + c3 d^3 (d = a - knot) plus the piece's cosine, minus
 * the lane's level. */
static double road(qc_dp5_lanes *s, int64_t i, double t) {
    const double period = s->road_period[i];
    double a = s->road_scale[i] * t + s->road_shift[i];
    int64_t j;
    if (period > 0.0) a = a - period * floor((a - s->road_knots[s->road_lo[i]]) / period);
    j = road_piece(s, i, a);
    s->road_piece[i] = j;
    return piece_value(s, j, a) - s->road_level[i];
}

/* The road of lane i at its stage times t + C[j] h, j = 1..6, into
 * u[(j - 1) * stride]: as road(), without the search where the lane's segment
 * is one piece (the closed-form roads), and once where that piece is a
 * constant (c0 + d (0 + d (0 + d 0)) is c0 for any finite d, and so is a
 * cosine of amplitude 0 added). Not inlined: inlined into the blocked
 * kernels' AVX2 clones it makes them slower. */
static void road_stages(qc_dp5_lanes *s, int64_t i, double h, double *u, int stride) {
    const double t = s->t[i];
    int j;
    if (s->road_lo[i] == s->road_hi[i] && !(s->road_period[i] > 0.0)) {
        const int64_t piece = s->road_lo[i];
        const double *c = s->road_coef + 4 * piece;
        const double scale = s->road_scale[i], shift = s->road_shift[i];
        const double level = s->road_level[i];
        if (c[1] == 0.0 && c[2] == 0.0 && c[3] == 0.0 &&
            (!s->road_wave || s->road_wave[3 * piece] == 0.0)) {
            for (j = 1; j < 7; ++j) u[(j - 1) * stride] = c[0] - level;
            return;
        }
        for (j = 1; j < 7; ++j)
            u[(j - 1) * stride] = piece_value(s, piece, scale * (t + C[j] * h) + shift) - level;
        return;
    }
    for (j = 1; j < 7; ++j) u[(j - 1) * stride] = road(s, i, t + C[j] * h);
}


/* ---- hybrid models: integrated mode by mode (see M_mode_eval in quartercar.h) ---- */
typedef int (*qc_indicators_fn)(const double *x, const double *u, const double *p, int mode,
                                double *z);

/* The state of lane i's last accepted step (CONTD5) at theta, into x. */
static void dense_state(const qc_dp5_lanes *s, int64_t i, double theta, double *x) {
    const double *dense = s->dense + i * 5 * 4, theta1 = 1.0 - theta;
    int m;
    for (m = 0; m < 4; ++m)
        x[m] = dense[m] + theta * (dense[4 + m] + theta1 * (dense[8 + m]
            + theta * (dense[12 + m] + theta1 * dense[16 + m])));
}

/* The smallest event indicator of lane i's mode at state x and time t; NaN
 * and failures count as crossed (-1). */
static double lowest_indicator(qc_dp5_lanes *s, int64_t i, qc_indicators_fn indicators,
                               const double *x, double t) {
    double z[QUARTERCAR_N_INDICATORS], xr = road(s, i, t), lowest;
    int m;
    if (indicators(x, &xr, s->p + i * s->n_params, s->mode[i], z)) return -1.0;
    lowest = z[0];
    for (m = 1; m < QUARTERCAR_N_INDICATORS; ++m)
        if (!(z[m] >= lowest)) lowest = z[m];
    return lowest == lowest ? lowest : -1.0;
}

/* Where on lane i's accepted step (theta in (0, 1]) an indicator first
 * crosses zero, given that one is negative at the end (g_end): Illinois
 * regula falsi on the dense output, to 1e-12 of the step. Returns the theta
 * just past the crossing, with the state there in x. */
static double locate_event(qc_dp5_lanes *s, int64_t i, qc_indicators_fn indicators,
                           double g_end, double *x) {
    const double t = s->t[i], h = s->h[i];
    double lo = 0.0, hi = 1.0, g_hi = g_end, g_lo, mid, g;
    double x_mid[4];
    int side = 0, it, m;
    g_lo = lowest_indicator(s, i, indicators, s->y + i * 4, t);
    for (it = 0; it < 100 && hi - lo > 1e-12; ++it) {
        mid = g_lo > 0.0 ? (lo * g_hi - hi * g_lo) / (g_hi - g_lo) : 0.5 * (lo + hi);
        if (!(mid > lo && mid < hi)) mid = 0.5 * (lo + hi);
        dense_state(s, i, mid, x_mid);
        g = lowest_indicator(s, i, indicators, x_mid, t + mid * h);
        if (g < 0.0) {
            hi = mid;
            g_hi = g;
            for (m = 0; m < 4; ++m) x[m] = x_mid[m];
            if (side < 0) g_lo *= 0.5;
            side = -1;
        } else {
            lo = mid;
            g_lo = g;
            if (side > 0) g_hi *= 0.5;
            side = 1;
        }
    }
    return hi;
}

/* One attempt of lane i of model passive (p has 5 columns): the road at the
 * stage times, then the stages, error terms and dense-output row in one
 * CasADi function. Returns 1 when the lane has an event. */
static int passive_lane_step(qc_dp5_lanes *s, int64_t i) {
    const casadi_real *arg[passive_dp5_stages_SZ_ARG + 1] = {0};
    casadi_real *res[passive_dp5_stages_SZ_RES + 1] = {0};
    casadi_int iw[passive_dp5_stages_SZ_IW + 1];
    casadi_real w[passive_dp5_stages_SZ_W + 1];
    double u[6], h = s->h[i], err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p = s->p + i * 5;
    road_stages(s, i, h, u, 1);
    q[0] = 1.0 / p[0];
    q[1] = 1.0 / p[1];
    arg[0] = s->y + i * 4;
    arg[1] = s->k + i * 28;
    arg[2] = &h;
    arg[3] = u;
    arg[4] = p;
    arg[5] = q;
    res[0] = s->y_new + i * 4;
    res[1] = s->k + i * 28 + 4;
    res[2] = err_terms;
    res[3] = d5_terms;
    passive_dp5_stages(arg, res, iw, w, 0);
    finish_step(s, i, 4, err_terms, d5_terms);
    return pending(s, i);
}

/* passive_dp5_stages over a block of QC_DP5_BLOCK lanes (derive/blocks.py). */
QC_DP5_CLONES static void passive_dp5_stages_block(const double *restrict in0, const double *restrict in1, const double *restrict in2, const double *restrict in3, const double *restrict in4, const double *restrict in5, double *restrict out0, double *restrict out1, double *restrict out2, double *restrict out3) {
    int l;
    for (l = 0; l < QC_DP5_BLOCK; ++l) {
        double w0, w1, w2, w3, w4, w5, w6, w7, w8, w9, w10, w11;
        double w12, w13, w14, w15, w16, w17, w18, w19, w20, w21, w22, w23;
        double w24, w25, w26, w27, w28, w29, w30, w31, w32, w33, w34, w35;
        double w36, w37, w38, w39, w40, w41, w42, w43, w44, w45, w46, w47;
        w0 = in0[0 * QC_DP5_BLOCK + l];
        w1 = in2[0 * QC_DP5_BLOCK + l];
        w2 = 0.09114583333333333;
        w3 = in1[0 * QC_DP5_BLOCK + l];
        w4 = w2 * w3;
        w5 = 0.44923629829290207;
        w6 = in0[2 * QC_DP5_BLOCK + l];
        w7 = 0.075;
        w8 = in1[2 * QC_DP5_BLOCK + l];
        w9 = w7 * w8;
        w10 = 0.225;
        w11 = in5[0 * QC_DP5_BLOCK + l];
        w12 = in4[3 * QC_DP5_BLOCK + l];
        w13 = in0[3 * QC_DP5_BLOCK + l];
        w14 = 0.2;
        w15 = in1[3 * QC_DP5_BLOCK + l];
        w16 = w14 * w15;
        w16 = w1 * w16;
        w16 = w13 + w16;
        w17 = w12 * w16;
        w18 = in0[1 * QC_DP5_BLOCK + l];
        w19 = in1[1 * QC_DP5_BLOCK + l];
        w20 = w14 * w19;
        w20 = w1 * w20;
        w20 = w18 + w20;
        w21 = in4[2 * QC_DP5_BLOCK + l];
        w22 = w20 * w21;
        w17 = w17 + w22;
        w22 = w14 * w8;
        w22 = w1 * w22;
        w22 = w6 + w22;
        w23 = w12 * w22;
        w17 = w17 - w23;
        w14 = w14 * w3;
        w14 = w1 * w14;
        w14 = w0 + w14;
        w23 = w14 * w21;
        w17 = w17 - w23;
        w17 = w11 * w17;
        w23 = w10 * w17;
        w9 = w9 + w23;
        w9 = w1 * w9;
        w9 = w6 + w9;
        w23 = w5 * w9;
        w4 = w4 + w23;
        w23 = 0.6510416666666666;
        w24 = 0.9777777777777777;
        w25 = w24 * w8;
        w26 = -3.7333333333333334;
        w27 = w26 * w17;
        w25 = w25 + w27;
        w27 = 3.5555555555555554;
        w28 = w7 * w15;
        w29 = in5[1 * QC_DP5_BLOCK + l];
        w30 = w12 * w22;
        w31 = in3[0 * QC_DP5_BLOCK + l];
        w32 = in4[4 * QC_DP5_BLOCK + l];
        w31 = w31 * w32;
        w30 = w30 + w31;
        w14 = w14 * w21;
        w30 = w30 + w14;
        w14 = w12 * w16;
        w30 = w30 - w14;
        w14 = w20 * w21;
        w30 = w30 - w14;
        w20 = w20 * w32;
        w30 = w30 - w20;
        w30 = w29 * w30;
        w20 = w10 * w30;
        w28 = w28 + w20;
        w28 = w1 * w28;
        w28 = w13 + w28;
        w20 = w12 * w28;
        w14 = w7 * w19;
        w31 = w10 * w16;
        w14 = w14 + w31;
        w14 = w1 * w14;
        w14 = w18 + w14;
        w31 = w14 * w21;
        w20 = w20 + w31;
        w31 = w12 * w9;
        w20 = w20 - w31;
        w7 = w7 * w3;
        w10 = w10 * w22;
        w7 = w7 + w10;
        w7 = w1 * w7;
        w7 = w0 + w7;
        w10 = w7 * w21;
        w20 = w20 - w10;
        w20 = w11 * w20;
        w10 = w27 * w20;
        w25 = w25 + w10;
        w25 = w1 * w25;
        w25 = w6 + w25;
        w10 = w23 * w25;
        w4 = w4 + w10;
        w10 = -0.322376179245283;
        w31 = 2.9525986892242035;
        w33 = w31 * w8;
        w34 = -11.595793324188385;
        w35 = w34 * w17;
        w33 = w33 + w35;
        w35 = 9.822892851699436;
        w36 = w35 * w20;
        w33 = w33 + w36;
        w36 = -0.2908093278463649;
        w37 = w24 * w15;
        w38 = w26 * w30;
        w37 = w37 + w38;
        w38 = w12 * w9;
        w39 = in3[1 * QC_DP5_BLOCK + l];
        w39 = w39 * w32;
        w38 = w38 + w39;
        w7 = w7 * w21;
        w38 = w38 + w7;
        w7 = w12 * w28;
        w38 = w38 - w7;
        w7 = w14 * w21;
        w38 = w38 - w7;
        w14 = w14 * w32;
        w38 = w38 - w14;
        w38 = w29 * w38;
        w14 = w27 * w38;
        w37 = w37 + w14;
        w37 = w1 * w37;
        w37 = w13 + w37;
        w14 = w12 * w37;
        w7 = w24 * w19;
        w39 = w26 * w16;
        w7 = w7 + w39;
        w39 = w27 * w28;
        w7 = w7 + w39;
        w7 = w1 * w7;
        w7 = w18 + w7;
        w39 = w7 * w21;
        w14 = w14 + w39;
        w39 = w12 * w25;
        w14 = w14 - w39;
        w24 = w24 * w3;
        w26 = w26 * w22;
        w24 = w24 + w26;
        w27 = w27 * w9;
        w24 = w24 + w27;
        w24 = w1 * w24;
        w24 = w0 + w24;
        w27 = w24 * w21;
        w14 = w14 - w27;
        w14 = w11 * w14;
        w27 = w36 * w14;
        w33 = w33 + w27;
        w33 = w1 * w33;
        w33 = w6 + w33;
        w27 = w10 * w33;
        w4 = w4 + w27;
        w27 = 0.13095238095238096;
        w26 = 2.8462752525252526;
        w39 = w26 * w8;
        w40 = -10.757575757575758;
        w41 = w40 * w17;
        w39 = w39 + w41;
        w41 = 8.906422717743473;
        w42 = w41 * w20;
        w39 = w39 + w42;
        w42 = 0.2784090909090909;
        w43 = w42 * w14;
        w39 = w39 + w43;
        w43 = -0.2735313036020583;
        w44 = w31 * w15;
        w45 = w34 * w30;
        w44 = w44 + w45;
        w45 = w35 * w38;
        w44 = w44 + w45;
        w45 = w12 * w25;
        w46 = in3[2 * QC_DP5_BLOCK + l];
        w46 = w46 * w32;
        w45 = w45 + w46;
        w24 = w24 * w21;
        w45 = w45 + w24;
        w24 = w12 * w37;
        w45 = w45 - w24;
        w24 = w7 * w21;
        w45 = w45 - w24;
        w7 = w7 * w32;
        w45 = w45 - w7;
        w45 = w29 * w45;
        w7 = w36 * w45;
        w44 = w44 + w7;
        w44 = w1 * w44;
        w44 = w13 + w44;
        w7 = w12 * w44;
        w24 = w31 * w19;
        w46 = w34 * w16;
        w24 = w24 + w46;
        w46 = w35 * w28;
        w24 = w24 + w46;
        w46 = w36 * w37;
        w24 = w24 + w46;
        w24 = w1 * w24;
        w24 = w18 + w24;
        w46 = w24 * w21;
        w7 = w7 + w46;
        w46 = w12 * w33;
        w7 = w7 - w46;
        w31 = w31 * w3;
        w34 = w34 * w22;
        w31 = w31 + w34;
        w35 = w35 * w9;
        w31 = w31 + w35;
        w36 = w36 * w25;
        w31 = w31 + w36;
        w31 = w1 * w31;
        w31 = w0 + w31;
        w36 = w31 * w21;
        w7 = w7 - w36;
        w7 = w11 * w7;
        w36 = w43 * w7;
        w39 = w39 + w36;
        w39 = w1 * w39;
        w39 = w6 + w39;
        w36 = w27 * w39;
        w4 = w4 + w36;
        w4 = w1 * w4;
        w4 = w0 + w4;
        out0[0 * QC_DP5_BLOCK + l] = w4;
        w36 = w2 * w19;
        w35 = w5 * w28;
        w36 = w36 + w35;
        w35 = w23 * w37;
        w36 = w36 + w35;
        w35 = w10 * w44;
        w36 = w36 + w35;
        w35 = w26 * w15;
        w34 = w40 * w30;
        w35 = w35 + w34;
        w34 = w41 * w38;
        w35 = w35 + w34;
        w34 = w42 * w45;
        w35 = w35 + w34;
        w34 = w12 * w33;
        w46 = in3[3 * QC_DP5_BLOCK + l];
        w46 = w46 * w32;
        w34 = w34 + w46;
        w31 = w31 * w21;
        w34 = w34 + w31;
        w31 = w12 * w44;
        w34 = w34 - w31;
        w31 = w24 * w21;
        w34 = w34 - w31;
        w24 = w24 * w32;
        w34 = w34 - w24;
        w34 = w29 * w34;
        w24 = w43 * w34;
        w35 = w35 + w24;
        w35 = w1 * w35;
        w35 = w13 + w35;
        w24 = w27 * w35;
        w36 = w36 + w24;
        w36 = w1 * w36;
        w36 = w18 + w36;
        out0[1 * QC_DP5_BLOCK + l] = w36;
        w24 = w2 * w8;
        w31 = w5 * w20;
        w24 = w24 + w31;
        w31 = w23 * w14;
        w24 = w24 + w31;
        w31 = w10 * w7;
        w24 = w24 + w31;
        w31 = w12 * w35;
        w46 = w26 * w19;
        w47 = w40 * w16;
        w46 = w46 + w47;
        w47 = w41 * w28;
        w46 = w46 + w47;
        w47 = w42 * w37;
        w46 = w46 + w47;
        w47 = w43 * w44;
        w46 = w46 + w47;
        w46 = w1 * w46;
        w18 = w18 + w46;
        w46 = w18 * w21;
        w31 = w31 + w46;
        w46 = w12 * w39;
        w31 = w31 - w46;
        w26 = w26 * w3;
        w40 = w40 * w22;
        w26 = w26 + w40;
        w41 = w41 * w9;
        w26 = w26 + w41;
        w42 = w42 * w25;
        w26 = w26 + w42;
        w43 = w43 * w33;
        w26 = w26 + w43;
        w26 = w1 * w26;
        w0 = w0 + w26;
        w26 = w0 * w21;
        w31 = w31 - w26;
        w31 = w11 * w31;
        w26 = w27 * w31;
        w24 = w24 + w26;
        w24 = w1 * w24;
        w6 = w6 + w24;
        out0[2 * QC_DP5_BLOCK + l] = w6;
        w2 = w2 * w15;
        w5 = w5 * w38;
        w2 = w2 + w5;
        w23 = w23 * w45;
        w2 = w2 + w23;
        w10 = w10 * w34;
        w2 = w2 + w10;
        w10 = w12 * w39;
        w23 = in3[4 * QC_DP5_BLOCK + l];
        w23 = w23 * w32;
        w10 = w10 + w23;
        w0 = w0 * w21;
        w10 = w10 + w0;
        w0 = w12 * w35;
        w10 = w10 - w0;
        w0 = w18 * w21;
        w10 = w10 - w0;
        w18 = w18 * w32;
        w10 = w10 - w18;
        w10 = w29 * w10;
        w27 = w27 * w10;
        w2 = w2 + w27;
        w2 = w1 * w2;
        w13 = w13 + w2;
        out0[3 * QC_DP5_BLOCK + l] = w13;
        out1[0 * QC_DP5_BLOCK + l] = w22;
        out1[1 * QC_DP5_BLOCK + l] = w16;
        out1[2 * QC_DP5_BLOCK + l] = w17;
        out1[3 * QC_DP5_BLOCK + l] = w30;
        out1[4 * QC_DP5_BLOCK + l] = w9;
        out1[5 * QC_DP5_BLOCK + l] = w28;
        out1[6 * QC_DP5_BLOCK + l] = w20;
        out1[7 * QC_DP5_BLOCK + l] = w38;
        out1[8 * QC_DP5_BLOCK + l] = w25;
        out1[9 * QC_DP5_BLOCK + l] = w37;
        out1[10 * QC_DP5_BLOCK + l] = w14;
        out1[11 * QC_DP5_BLOCK + l] = w45;
        out1[12 * QC_DP5_BLOCK + l] = w33;
        out1[13 * QC_DP5_BLOCK + l] = w44;
        out1[14 * QC_DP5_BLOCK + l] = w7;
        out1[15 * QC_DP5_BLOCK + l] = w34;
        out1[16 * QC_DP5_BLOCK + l] = w39;
        out1[17 * QC_DP5_BLOCK + l] = w35;
        out1[18 * QC_DP5_BLOCK + l] = w31;
        out1[19 * QC_DP5_BLOCK + l] = w10;
        out1[20 * QC_DP5_BLOCK + l] = w6;
        out1[21 * QC_DP5_BLOCK + l] = w13;
        w30 = w12 * w13;
        w17 = w36 * w21;
        w30 = w30 + w17;
        w17 = w12 * w6;
        w30 = w30 - w17;
        w17 = w4 * w21;
        w30 = w30 - w17;
        w11 = w11 * w30;
        out1[22 * QC_DP5_BLOCK + l] = w11;
        w30 = w12 * w6;
        w17 = in3[5 * QC_DP5_BLOCK + l];
        w17 = w17 * w32;
        w30 = w30 + w17;
        w4 = w4 * w21;
        w30 = w30 + w4;
        w12 = w12 * w13;
        w30 = w30 - w12;
        w21 = w36 * w21;
        w30 = w30 - w21;
        w36 = w36 * w32;
        w30 = w30 - w36;
        w29 = w29 * w30;
        out1[23 * QC_DP5_BLOCK + l] = w29;
        w30 = 0.0012326388888888888;
        w36 = w30 * w3;
        w32 = -0.0042527702905061394;
        w21 = w32 * w9;
        w36 = w36 + w21;
        w21 = 0.03697916666666667;
        w12 = w21 * w25;
        w36 = w36 + w12;
        w12 = -0.05086379716981132;
        w4 = w12 * w33;
        w36 = w36 + w4;
        w4 = 0.0419047619047619;
        w17 = w4 * w39;
        w36 = w36 + w17;
        w17 = -0.025;
        w16 = w17 * w6;
        w36 = w36 + w16;
        w36 = w1 * w36;
        out2[0 * QC_DP5_BLOCK + l] = w36;
        w36 = w30 * w19;
        w16 = w32 * w28;
        w36 = w36 + w16;
        w16 = w21 * w37;
        w36 = w36 + w16;
        w16 = w12 * w44;
        w36 = w36 + w16;
        w16 = w4 * w35;
        w36 = w36 + w16;
        w16 = w17 * w13;
        w36 = w36 + w16;
        w36 = w1 * w36;
        out2[1 * QC_DP5_BLOCK + l] = w36;
        w36 = w30 * w8;
        w16 = w32 * w20;
        w36 = w36 + w16;
        w16 = w21 * w14;
        w36 = w36 + w16;
        w16 = w12 * w7;
        w36 = w36 + w16;
        w16 = w4 * w31;
        w36 = w36 + w16;
        w16 = w17 * w11;
        w36 = w36 + w16;
        w36 = w1 * w36;
        out2[2 * QC_DP5_BLOCK + l] = w36;
        w30 = w30 * w15;
        w32 = w32 * w38;
        w30 = w30 + w32;
        w21 = w21 * w45;
        w30 = w30 + w21;
        w12 = w12 * w34;
        w30 = w30 + w12;
        w4 = w4 * w10;
        w30 = w30 + w4;
        w17 = w17 * w29;
        w30 = w30 + w17;
        w30 = w1 * w30;
        out2[3 * QC_DP5_BLOCK + l] = w30;
        w30 = -1.1270175653862835;
        w3 = w30 * w3;
        w17 = 2.675424484351598;
        w9 = w17 * w9;
        w3 = w3 + w9;
        w9 = -5.685526961588504;
        w25 = w9 * w25;
        w3 = w3 + w25;
        w25 = 3.5219323679207912;
        w33 = w25 * w33;
        w3 = w3 + w33;
        w33 = -1.7672812570757455;
        w39 = w33 * w39;
        w3 = w3 + w39;
        w39 = 2.382468931778144;
        w6 = w39 * w6;
        w3 = w3 + w6;
        w3 = w1 * w3;
        out3[0 * QC_DP5_BLOCK + l] = w3;
        w19 = w30 * w19;
        w28 = w17 * w28;
        w19 = w19 + w28;
        w37 = w9 * w37;
        w19 = w19 + w37;
        w44 = w25 * w44;
        w19 = w19 + w44;
        w35 = w33 * w35;
        w19 = w19 + w35;
        w13 = w39 * w13;
        w19 = w19 + w13;
        w19 = w1 * w19;
        out3[1 * QC_DP5_BLOCK + l] = w19;
        w8 = w30 * w8;
        w20 = w17 * w20;
        w8 = w8 + w20;
        w14 = w9 * w14;
        w8 = w8 + w14;
        w7 = w25 * w7;
        w8 = w8 + w7;
        w31 = w33 * w31;
        w8 = w8 + w31;
        w11 = w39 * w11;
        w8 = w8 + w11;
        w8 = w1 * w8;
        out3[2 * QC_DP5_BLOCK + l] = w8;
        w30 = w30 * w15;
        w17 = w17 * w38;
        w30 = w30 + w17;
        w9 = w9 * w45;
        w30 = w30 + w9;
        w25 = w25 * w34;
        w30 = w30 + w25;
        w33 = w33 * w10;
        w30 = w30 + w33;
        w39 = w39 * w29;
        w30 = w30 + w39;
        w1 = w1 * w30;
        out3[3 * QC_DP5_BLOCK + l] = w1;
    }
}

/* One attempt of the QC_DP5_BLOCK lanes rows[] of model passive with the blocked
 * stages (their arrays lane-interleaved), then each lane's controller.
 * Returns the number of lanes with an event. */
QC_DP5_CLONES static int64_t passive_block_step(qc_dp5_lanes *s, const int64_t *rows) {
    enum { W = QC_DP5_BLOCK, N = 4, S = 7 };
    double y[N * W], k1[N * W], h[W], u[(S - 1) * W], p[5 * W], q[2 * W];
    double y_new[N * W], k[(S - 1) * N * W], err[N * W], d5[N * W], d5_l[N];
    double norm[W], fac11[W], facold[W], facold_beta[W], hnew;
    int64_t i, events = 0;
    int l, j;
    for (l = 0; l < W; ++l) {
        i = rows[l];
        h[l] = s->h[i];
        for (j = 0; j < N; ++j) {
            y[j * W + l] = s->y[i * N + j];
            k1[j * W + l] = s->k[i * S * N + j];
        }
        road_stages(s, i, h[l], u + l, W);
        for (j = 0; j < 5; ++j) p[j * W + l] = s->p[i * 5 + j];
        q[0 * W + l] = 1.0 / p[0 * W + l];
        q[1 * W + l] = 1.0 / p[1 * W + l];
    }
    passive_dp5_stages_block(y, k1, h, u, p, q, y_new, k, err, d5);
    /* the error estimates and the controller's powers over the block (as error_norm) */
    for (l = 0; l < W; ++l) norm[l] = 0.0;
    for (j = 0; j < N; ++j) {
        for (l = 0; l < W; ++l) {
            double sk = s->atol + s->rtol * max2(fabs(y[j * W + l]), fabs(y_new[j * W + l]));
            double ei = err[j * W + l] / sk;
            norm[l] += ei * ei;
        }
    }
    for (l = 0; l < W; ++l) norm[l] = sqrt(norm[l] / (double)N);
    for (l = 0; l < W; ++l) facold[l] = s->facold[rows[l]];
    for (l = 0; l < W; ++l) {  /* controller_pow: vectorised, then the rare others */
        fac11[l] = qc_pow(norm[l], EXPO1);
        facold_beta[l] = qc_pow(facold[l], BETA);
    }
    for (l = 0; l < W; ++l) {
        if (!pow_applies(norm[l])) fac11[l] = pow(norm[l], EXPO1);
        if (!pow_applies(facold[l])) facold_beta[l] = pow(facold[l], BETA);
    }
    for (l = 0; l < W; ++l) {
        i = rows[l];
        /* the state and the last stage (the controller, the dense output and
         * FSAL need no other) */
        for (j = 0; j < N; ++j) {
            s->y_new[i * N + j] = y_new[j * W + l];
            s->k[i * S * N + (S - 1) * N + j] = k[((S - 2) * N + j) * W + l];
            d5_l[j] = d5[j * W + l];
        }
        if (decide_step(s, i, N, norm[l], fac11[l], facold_beta[l], d5_l, &hnew))
            accept_step(s, i, N, hnew, 1.0, 0);
        events += pending(s, i);
    }
    return events;
}

/* One attempted step of every active lane of model passive: whole
 * blocks of lanes with the blocked stages, the rest lane by lane (the same
 * arithmetic). Returns the number of lanes with an event. */
int64_t passive_dp5_step(qc_dp5_lanes *s) {
    int64_t i, events = 0;
    int64_t rows[QC_DP5_BLOCK];
    int n_rows = 0, r;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        rows[n_rows++] = i;
        if (n_rows == QC_DP5_BLOCK) {
            events += passive_block_step(s, rows);
            n_rows = 0;
        }
    }
    for (r = 0; r < n_rows; ++r) events += passive_lane_step(s, rows[r]);
    return events;
}

/* One attempt of lane i of model skyhook (p has 6 columns): the road at the
 * stage times, then the stages, error terms and dense-output row in one
 * CasADi function. Returns 1 when the lane has an event. */
static int skyhook_lane_step(qc_dp5_lanes *s, int64_t i) {
    const casadi_real *arg[skyhook_dp5_stages_SZ_ARG + 1] = {0};
    casadi_real *res[skyhook_dp5_stages_SZ_RES + 1] = {0};
    casadi_int iw[skyhook_dp5_stages_SZ_IW + 1];
    casadi_real w[skyhook_dp5_stages_SZ_W + 1];
    double u[6], h = s->h[i], err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p = s->p + i * 6;
    road_stages(s, i, h, u, 1);
    q[0] = 1.0 / p[0];
    q[1] = 1.0 / p[1];
    arg[0] = s->y + i * 4;
    arg[1] = s->k + i * 28;
    arg[2] = &h;
    arg[3] = u;
    arg[4] = p;
    arg[5] = q;
    res[0] = s->y_new + i * 4;
    res[1] = s->k + i * 28 + 4;
    res[2] = err_terms;
    res[3] = d5_terms;
    skyhook_dp5_stages(arg, res, iw, w, 0);
    finish_step(s, i, 4, err_terms, d5_terms);
    return pending(s, i);
}

/* skyhook_dp5_stages over a block of QC_DP5_BLOCK lanes (derive/blocks.py). */
QC_DP5_CLONES static void skyhook_dp5_stages_block(const double *restrict in0, const double *restrict in1, const double *restrict in2, const double *restrict in3, const double *restrict in4, const double *restrict in5, double *restrict out0, double *restrict out1, double *restrict out2, double *restrict out3) {
    int l;
    for (l = 0; l < QC_DP5_BLOCK; ++l) {
        double w0, w1, w2, w3, w4, w5, w6, w7, w8, w9, w10, w11;
        double w12, w13, w14, w15, w16, w17, w18, w19, w20, w21, w22, w23;
        double w24, w25, w26, w27, w28, w29, w30, w31, w32, w33, w34, w35;
        double w36, w37, w38, w39, w40, w41, w42, w43, w44, w45, w46, w47;
        double w48, w49, w50;
        w0 = in0[0 * QC_DP5_BLOCK + l];
        w1 = in2[0 * QC_DP5_BLOCK + l];
        w2 = 0.09114583333333333;
        w3 = in1[0 * QC_DP5_BLOCK + l];
        w4 = w2 * w3;
        w5 = 0.44923629829290207;
        w6 = in0[2 * QC_DP5_BLOCK + l];
        w7 = 0.075;
        w8 = in1[2 * QC_DP5_BLOCK + l];
        w9 = w7 * w8;
        w10 = 0.225;
        w11 = in5[0 * QC_DP5_BLOCK + l];
        w12 = in0[1 * QC_DP5_BLOCK + l];
        w13 = 0.2;
        w14 = in1[1 * QC_DP5_BLOCK + l];
        w15 = w13 * w14;
        w15 = w1 * w15;
        w15 = w12 + w15;
        w16 = in4[2 * QC_DP5_BLOCK + l];
        w17 = w15 * w16;
        w18 = in4[4 * QC_DP5_BLOCK + l];
        w19 = w13 * w8;
        w19 = w1 * w19;
        w19 = w6 + w19;
        w20 = w18 * w19;
        w17 = w17 - w20;
        w20 = w13 * w3;
        w20 = w1 * w20;
        w20 = w0 + w20;
        w21 = w20 * w16;
        w17 = w17 - w21;
        w21 = in4[5 * QC_DP5_BLOCK + l];
        w22 = w18 * w21;
        w23 = in0[3 * QC_DP5_BLOCK + l];
        w24 = in1[3 * QC_DP5_BLOCK + l];
        w13 = w13 * w24;
        w13 = w1 * w13;
        w13 = w23 + w13;
        w25 = w22 * w13;
        w17 = w17 + w25;
        w17 = w11 * w17;
        w25 = w10 * w17;
        w9 = w9 + w25;
        w9 = w1 * w9;
        w9 = w6 + w9;
        w25 = w5 * w9;
        w4 = w4 + w25;
        w25 = 0.6510416666666666;
        w26 = 0.9777777777777777;
        w27 = w26 * w8;
        w28 = -3.7333333333333334;
        w29 = w28 * w17;
        w27 = w27 + w29;
        w29 = 3.5555555555555554;
        w30 = w7 * w14;
        w31 = w10 * w13;
        w30 = w30 + w31;
        w30 = w1 * w30;
        w30 = w12 + w30;
        w31 = w30 * w16;
        w32 = w18 * w9;
        w31 = w31 - w32;
        w32 = w7 * w3;
        w33 = w10 * w19;
        w32 = w32 + w33;
        w32 = w1 * w32;
        w32 = w0 + w32;
        w33 = w32 * w16;
        w31 = w31 - w33;
        w7 = w7 * w24;
        w33 = in5[1 * QC_DP5_BLOCK + l];
        w34 = in3[0 * QC_DP5_BLOCK + l];
        w35 = in4[3 * QC_DP5_BLOCK + l];
        w34 = w34 * w35;
        w20 = w20 * w16;
        w34 = w34 + w20;
        w20 = w15 * w16;
        w34 = w34 - w20;
        w15 = w15 * w35;
        w34 = w34 - w15;
        w15 = w18 * w21;
        w20 = w15 * w19;
        w34 = w34 + w20;
        w21 = w18 * w21;
        w20 = w21 * w13;
        w34 = w34 - w20;
        w34 = w33 * w34;
        w10 = w10 * w34;
        w7 = w7 + w10;
        w7 = w1 * w7;
        w7 = w23 + w7;
        w10 = w22 * w7;
        w31 = w31 + w10;
        w31 = w11 * w31;
        w10 = w29 * w31;
        w27 = w27 + w10;
        w27 = w1 * w27;
        w27 = w6 + w27;
        w10 = w25 * w27;
        w4 = w4 + w10;
        w10 = -0.322376179245283;
        w20 = 2.9525986892242035;
        w36 = w20 * w8;
        w37 = -11.595793324188385;
        w38 = w37 * w17;
        w36 = w36 + w38;
        w38 = 9.822892851699436;
        w39 = w38 * w31;
        w36 = w36 + w39;
        w39 = -0.2908093278463649;
        w40 = w26 * w14;
        w41 = w28 * w13;
        w40 = w40 + w41;
        w41 = w29 * w7;
        w40 = w40 + w41;
        w40 = w1 * w40;
        w40 = w12 + w40;
        w41 = w40 * w16;
        w42 = w18 * w27;
        w41 = w41 - w42;
        w42 = w26 * w3;
        w43 = w28 * w19;
        w42 = w42 + w43;
        w43 = w29 * w9;
        w42 = w42 + w43;
        w42 = w1 * w42;
        w42 = w0 + w42;
        w43 = w42 * w16;
        w41 = w41 - w43;
        w26 = w26 * w24;
        w28 = w28 * w34;
        w26 = w26 + w28;
        w28 = in3[1 * QC_DP5_BLOCK + l];
        w28 = w28 * w35;
        w32 = w32 * w16;
        w28 = w28 + w32;
        w32 = w30 * w16;
        w28 = w28 - w32;
        w30 = w30 * w35;
        w28 = w28 - w30;
        w30 = w15 * w9;
        w28 = w28 + w30;
        w30 = w21 * w7;
        w28 = w28 - w30;
        w28 = w33 * w28;
        w29 = w29 * w28;
        w26 = w26 + w29;
        w26 = w1 * w26;
        w26 = w23 + w26;
        w29 = w22 * w26;
        w41 = w41 + w29;
        w41 = w11 * w41;
        w29 = w39 * w41;
        w36 = w36 + w29;
        w36 = w1 * w36;
        w36 = w6 + w36;
        w29 = w10 * w36;
        w4 = w4 + w29;
        w29 = 0.13095238095238096;
        w30 = 2.8462752525252526;
        w32 = w30 * w8;
        w43 = -10.757575757575758;
        w44 = w43 * w17;
        w32 = w32 + w44;
        w44 = 8.906422717743473;
        w45 = w44 * w31;
        w32 = w32 + w45;
        w45 = 0.2784090909090909;
        w46 = w45 * w41;
        w32 = w32 + w46;
        w46 = -0.2735313036020583;
        w47 = w20 * w14;
        w48 = w37 * w13;
        w47 = w47 + w48;
        w48 = w38 * w7;
        w47 = w47 + w48;
        w48 = w39 * w26;
        w47 = w47 + w48;
        w47 = w1 * w47;
        w47 = w12 + w47;
        w48 = w47 * w16;
        w49 = w18 * w36;
        w48 = w48 - w49;
        w49 = w20 * w3;
        w50 = w37 * w19;
        w49 = w49 + w50;
        w50 = w38 * w9;
        w49 = w49 + w50;
        w50 = w39 * w27;
        w49 = w49 + w50;
        w49 = w1 * w49;
        w49 = w0 + w49;
        w50 = w49 * w16;
        w48 = w48 - w50;
        w20 = w20 * w24;
        w37 = w37 * w34;
        w20 = w20 + w37;
        w38 = w38 * w28;
        w20 = w20 + w38;
        w38 = in3[2 * QC_DP5_BLOCK + l];
        w38 = w38 * w35;
        w42 = w42 * w16;
        w38 = w38 + w42;
        w42 = w40 * w16;
        w38 = w38 - w42;
        w40 = w40 * w35;
        w38 = w38 - w40;
        w40 = w15 * w27;
        w38 = w38 + w40;
        w40 = w21 * w26;
        w38 = w38 - w40;
        w38 = w33 * w38;
        w39 = w39 * w38;
        w20 = w20 + w39;
        w20 = w1 * w20;
        w20 = w23 + w20;
        w39 = w22 * w20;
        w48 = w48 + w39;
        w48 = w11 * w48;
        w39 = w46 * w48;
        w32 = w32 + w39;
        w32 = w1 * w32;
        w32 = w6 + w32;
        w39 = w29 * w32;
        w4 = w4 + w39;
        w4 = w1 * w4;
        w4 = w0 + w4;
        out0[0 * QC_DP5_BLOCK + l] = w4;
        w39 = w2 * w14;
        w40 = w5 * w7;
        w39 = w39 + w40;
        w40 = w25 * w26;
        w39 = w39 + w40;
        w40 = w10 * w20;
        w39 = w39 + w40;
        w40 = w30 * w24;
        w42 = w43 * w34;
        w40 = w40 + w42;
        w42 = w44 * w28;
        w40 = w40 + w42;
        w42 = w45 * w38;
        w40 = w40 + w42;
        w42 = in3[3 * QC_DP5_BLOCK + l];
        w42 = w42 * w35;
        w49 = w49 * w16;
        w42 = w42 + w49;
        w49 = w47 * w16;
        w42 = w42 - w49;
        w47 = w47 * w35;
        w42 = w42 - w47;
        w47 = w15 * w36;
        w42 = w42 + w47;
        w47 = w21 * w20;
        w42 = w42 - w47;
        w42 = w33 * w42;
        w47 = w46 * w42;
        w40 = w40 + w47;
        w40 = w1 * w40;
        w40 = w23 + w40;
        w47 = w29 * w40;
        w39 = w39 + w47;
        w39 = w1 * w39;
        w39 = w12 + w39;
        out0[1 * QC_DP5_BLOCK + l] = w39;
        w47 = w2 * w8;
        w49 = w5 * w31;
        w47 = w47 + w49;
        w49 = w25 * w41;
        w47 = w47 + w49;
        w49 = w10 * w48;
        w47 = w47 + w49;
        w49 = w30 * w14;
        w37 = w43 * w13;
        w49 = w49 + w37;
        w37 = w44 * w7;
        w49 = w49 + w37;
        w37 = w45 * w26;
        w49 = w49 + w37;
        w37 = w46 * w20;
        w49 = w49 + w37;
        w49 = w1 * w49;
        w12 = w12 + w49;
        w49 = w12 * w16;
        w37 = w18 * w32;
        w49 = w49 - w37;
        w30 = w30 * w3;
        w43 = w43 * w19;
        w30 = w30 + w43;
        w44 = w44 * w9;
        w30 = w30 + w44;
        w45 = w45 * w27;
        w30 = w30 + w45;
        w46 = w46 * w36;
        w30 = w30 + w46;
        w30 = w1 * w30;
        w0 = w0 + w30;
        w30 = w0 * w16;
        w49 = w49 - w30;
        w30 = w22 * w40;
        w49 = w49 + w30;
        w49 = w11 * w49;
        w30 = w29 * w49;
        w47 = w47 + w30;
        w47 = w1 * w47;
        w6 = w6 + w47;
        out0[2 * QC_DP5_BLOCK + l] = w6;
        w2 = w2 * w24;
        w5 = w5 * w28;
        w2 = w2 + w5;
        w25 = w25 * w38;
        w2 = w2 + w25;
        w10 = w10 * w42;
        w2 = w2 + w10;
        w10 = in3[4 * QC_DP5_BLOCK + l];
        w10 = w10 * w35;
        w0 = w0 * w16;
        w10 = w10 + w0;
        w0 = w12 * w16;
        w10 = w10 - w0;
        w12 = w12 * w35;
        w10 = w10 - w12;
        w12 = w15 * w32;
        w10 = w10 + w12;
        w12 = w21 * w40;
        w10 = w10 - w12;
        w10 = w33 * w10;
        w29 = w29 * w10;
        w2 = w2 + w29;
        w2 = w1 * w2;
        w23 = w23 + w2;
        out0[3 * QC_DP5_BLOCK + l] = w23;
        out1[0 * QC_DP5_BLOCK + l] = w19;
        out1[1 * QC_DP5_BLOCK + l] = w13;
        out1[2 * QC_DP5_BLOCK + l] = w17;
        out1[3 * QC_DP5_BLOCK + l] = w34;
        out1[4 * QC_DP5_BLOCK + l] = w9;
        out1[5 * QC_DP5_BLOCK + l] = w7;
        out1[6 * QC_DP5_BLOCK + l] = w31;
        out1[7 * QC_DP5_BLOCK + l] = w28;
        out1[8 * QC_DP5_BLOCK + l] = w27;
        out1[9 * QC_DP5_BLOCK + l] = w26;
        out1[10 * QC_DP5_BLOCK + l] = w41;
        out1[11 * QC_DP5_BLOCK + l] = w38;
        out1[12 * QC_DP5_BLOCK + l] = w36;
        out1[13 * QC_DP5_BLOCK + l] = w20;
        out1[14 * QC_DP5_BLOCK + l] = w48;
        out1[15 * QC_DP5_BLOCK + l] = w42;
        out1[16 * QC_DP5_BLOCK + l] = w32;
        out1[17 * QC_DP5_BLOCK + l] = w40;
        out1[18 * QC_DP5_BLOCK + l] = w49;
        out1[19 * QC_DP5_BLOCK + l] = w10;
        out1[20 * QC_DP5_BLOCK + l] = w6;
        out1[21 * QC_DP5_BLOCK + l] = w23;
        w34 = w39 * w16;
        w18 = w18 * w6;
        w34 = w34 - w18;
        w18 = w4 * w16;
        w34 = w34 - w18;
        w22 = w22 * w23;
        w34 = w34 + w22;
        w11 = w11 * w34;
        out1[22 * QC_DP5_BLOCK + l] = w11;
        w34 = in3[5 * QC_DP5_BLOCK + l];
        w34 = w34 * w35;
        w4 = w4 * w16;
        w34 = w34 + w4;
        w16 = w39 * w16;
        w34 = w34 - w16;
        w39 = w39 * w35;
        w34 = w34 - w39;
        w15 = w15 * w6;
        w34 = w34 + w15;
        w21 = w21 * w23;
        w34 = w34 - w21;
        w33 = w33 * w34;
        out1[23 * QC_DP5_BLOCK + l] = w33;
        w34 = 0.0012326388888888888;
        w21 = w34 * w3;
        w15 = -0.0042527702905061394;
        w39 = w15 * w9;
        w21 = w21 + w39;
        w39 = 0.03697916666666667;
        w35 = w39 * w27;
        w21 = w21 + w35;
        w35 = -0.05086379716981132;
        w16 = w35 * w36;
        w21 = w21 + w16;
        w16 = 0.0419047619047619;
        w4 = w16 * w32;
        w21 = w21 + w4;
        w4 = -0.025;
        w22 = w4 * w6;
        w21 = w21 + w22;
        w21 = w1 * w21;
        out2[0 * QC_DP5_BLOCK + l] = w21;
        w21 = w34 * w14;
        w22 = w15 * w7;
        w21 = w21 + w22;
        w22 = w39 * w26;
        w21 = w21 + w22;
        w22 = w35 * w20;
        w21 = w21 + w22;
        w22 = w16 * w40;
        w21 = w21 + w22;
        w22 = w4 * w23;
        w21 = w21 + w22;
        w21 = w1 * w21;
        out2[1 * QC_DP5_BLOCK + l] = w21;
        w21 = w34 * w8;
        w22 = w15 * w31;
        w21 = w21 + w22;
        w22 = w39 * w41;
        w21 = w21 + w22;
        w22 = w35 * w48;
        w21 = w21 + w22;
        w22 = w16 * w49;
        w21 = w21 + w22;
        w22 = w4 * w11;
        w21 = w21 + w22;
        w21 = w1 * w21;
        out2[2 * QC_DP5_BLOCK + l] = w21;
        w34 = w34 * w24;
        w15 = w15 * w28;
        w34 = w34 + w15;
        w39 = w39 * w38;
        w34 = w34 + w39;
        w35 = w35 * w42;
        w34 = w34 + w35;
        w16 = w16 * w10;
        w34 = w34 + w16;
        w4 = w4 * w33;
        w34 = w34 + w4;
        w34 = w1 * w34;
        out2[3 * QC_DP5_BLOCK + l] = w34;
        w34 = -1.1270175653862835;
        w3 = w34 * w3;
        w4 = 2.675424484351598;
        w9 = w4 * w9;
        w3 = w3 + w9;
        w9 = -5.685526961588504;
        w27 = w9 * w27;
        w3 = w3 + w27;
        w27 = 3.5219323679207912;
        w36 = w27 * w36;
        w3 = w3 + w36;
        w36 = -1.7672812570757455;
        w32 = w36 * w32;
        w3 = w3 + w32;
        w32 = 2.382468931778144;
        w6 = w32 * w6;
        w3 = w3 + w6;
        w3 = w1 * w3;
        out3[0 * QC_DP5_BLOCK + l] = w3;
        w14 = w34 * w14;
        w7 = w4 * w7;
        w14 = w14 + w7;
        w26 = w9 * w26;
        w14 = w14 + w26;
        w20 = w27 * w20;
        w14 = w14 + w20;
        w40 = w36 * w40;
        w14 = w14 + w40;
        w23 = w32 * w23;
        w14 = w14 + w23;
        w14 = w1 * w14;
        out3[1 * QC_DP5_BLOCK + l] = w14;
        w8 = w34 * w8;
        w31 = w4 * w31;
        w8 = w8 + w31;
        w41 = w9 * w41;
        w8 = w8 + w41;
        w48 = w27 * w48;
        w8 = w8 + w48;
        w49 = w36 * w49;
        w8 = w8 + w49;
        w11 = w32 * w11;
        w8 = w8 + w11;
        w8 = w1 * w8;
        out3[2 * QC_DP5_BLOCK + l] = w8;
        w34 = w34 * w24;
        w4 = w4 * w28;
        w34 = w34 + w4;
        w9 = w9 * w38;
        w34 = w34 + w9;
        w27 = w27 * w42;
        w34 = w34 + w27;
        w36 = w36 * w10;
        w34 = w34 + w36;
        w32 = w32 * w33;
        w34 = w34 + w32;
        w1 = w1 * w34;
        out3[3 * QC_DP5_BLOCK + l] = w1;
    }
}

/* One attempt of the QC_DP5_BLOCK lanes rows[] of model skyhook with the blocked
 * stages (their arrays lane-interleaved), then each lane's controller.
 * Returns the number of lanes with an event. */
QC_DP5_CLONES static int64_t skyhook_block_step(qc_dp5_lanes *s, const int64_t *rows) {
    enum { W = QC_DP5_BLOCK, N = 4, S = 7 };
    double y[N * W], k1[N * W], h[W], u[(S - 1) * W], p[6 * W], q[2 * W];
    double y_new[N * W], k[(S - 1) * N * W], err[N * W], d5[N * W], d5_l[N];
    double norm[W], fac11[W], facold[W], facold_beta[W], hnew;
    int64_t i, events = 0;
    int l, j;
    for (l = 0; l < W; ++l) {
        i = rows[l];
        h[l] = s->h[i];
        for (j = 0; j < N; ++j) {
            y[j * W + l] = s->y[i * N + j];
            k1[j * W + l] = s->k[i * S * N + j];
        }
        road_stages(s, i, h[l], u + l, W);
        for (j = 0; j < 6; ++j) p[j * W + l] = s->p[i * 6 + j];
        q[0 * W + l] = 1.0 / p[0 * W + l];
        q[1 * W + l] = 1.0 / p[1 * W + l];
    }
    skyhook_dp5_stages_block(y, k1, h, u, p, q, y_new, k, err, d5);
    /* the error estimates and the controller's powers over the block (as error_norm) */
    for (l = 0; l < W; ++l) norm[l] = 0.0;
    for (j = 0; j < N; ++j) {
        for (l = 0; l < W; ++l) {
            double sk = s->atol + s->rtol * max2(fabs(y[j * W + l]), fabs(y_new[j * W + l]));
            double ei = err[j * W + l] / sk;
            norm[l] += ei * ei;
        }
    }
    for (l = 0; l < W; ++l) norm[l] = sqrt(norm[l] / (double)N);
    for (l = 0; l < W; ++l) facold[l] = s->facold[rows[l]];
    for (l = 0; l < W; ++l) {  /* controller_pow: vectorised, then the rare others */
        fac11[l] = qc_pow(norm[l], EXPO1);
        facold_beta[l] = qc_pow(facold[l], BETA);
    }
    for (l = 0; l < W; ++l) {
        if (!pow_applies(norm[l])) fac11[l] = pow(norm[l], EXPO1);
        if (!pow_applies(facold[l])) facold_beta[l] = pow(facold[l], BETA);
    }
    for (l = 0; l < W; ++l) {
        i = rows[l];
        /* the state and the last stage (the controller, the dense output and
         * FSAL need no other) */
        for (j = 0; j < N; ++j) {
            s->y_new[i * N + j] = y_new[j * W + l];
            s->k[i * S * N + (S - 1) * N + j] = k[((S - 2) * N + j) * W + l];
            d5_l[j] = d5[j * W + l];
        }
        if (decide_step(s, i, N, norm[l], fac11[l], facold_beta[l], d5_l, &hnew))
            accept_step(s, i, N, hnew, 1.0, 0);
        events += pending(s, i);
    }
    return events;
}

/* One attempted step of every active lane of model skyhook: whole
 * blocks of lanes with the blocked stages, the rest lane by lane (the same
 * arithmetic). Returns the number of lanes with an event. */
int64_t skyhook_dp5_step(qc_dp5_lanes *s) {
    int64_t i, events = 0;
    int64_t rows[QC_DP5_BLOCK];
    int n_rows = 0, r;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        rows[n_rows++] = i;
        if (n_rows == QC_DP5_BLOCK) {
            events += skyhook_block_step(s, rows);
            n_rows = 0;
        }
    }
    for (r = 0; r < n_rows; ++r) events += skyhook_lane_step(s, rows[r]);
    return events;
}

/* One attempted step of every active lane of model skyhook_onoff (p has 6
 * columns), each with the stage function of its mode: the road at the stage
 * times, then the stages, error terms and dense-output row in one CasADi
 * function. Returns the number of lanes with an event. */
int64_t skyhook_onoff_dp5_step(qc_dp5_lanes *s) {
    const casadi_real *arg[skyhook_onoff_dp5_stages_damper_SZ_ARG + skyhook_onoff_dp5_stages_sliding_SZ_ARG + 1] = {0};
    casadi_real *res[skyhook_onoff_dp5_stages_damper_SZ_RES + skyhook_onoff_dp5_stages_sliding_SZ_RES + 1] = {0};
    casadi_int iw[skyhook_onoff_dp5_stages_damper_SZ_IW + skyhook_onoff_dp5_stages_sliding_SZ_IW + 1];
    casadi_real w[skyhook_onoff_dp5_stages_damper_SZ_W + skyhook_onoff_dp5_stages_sliding_SZ_W + 1];
    double u[6], h, err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p;
    int64_t i, events = 0;
    /* the law's coefficient below and above the surface: these parameters */
    const int below = 4, above = 5;
    double hnew, g, end, xr;
    int mode;
    arg[2] = &h;
    arg[3] = u;
    arg[5] = q;
    res[2] = err_terms;
    res[3] = d5_terms;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        h = s->h[i];
        road_stages(s, i, h, u, 1);
        arg[0] = s->y + i * 4;
        arg[1] = s->k + i * 28;
        arg[4] = p = s->p + i * 6;
        q[0] = 1.0 / p[0];
        q[1] = 1.0 / p[1];
        res[0] = s->y_new + i * 4;
        res[1] = s->k + i * 28 + 4;
        mode = s->mode[i];
        if (mode == QUARTERCAR_MODE_SLIDING) {
            skyhook_onoff_dp5_stages_sliding(arg, res, iw, w, 0);
        } else {
            arg[6] = p + (mode == QUARTERCAR_MODE_ABOVE ? above : below);
            skyhook_onoff_dp5_stages_damper(arg, res, iw, w, 0);
        }
        if (control_step(s, i, 4, err_terms, d5_terms, &hnew)) {
            /* an indicator of the mode negative at the step's end: the step ends
             * at its first crossing, where the mode changes and f restarts */
            double *y_new = s->y_new + i * 4;
            g = lowest_indicator(s, i, skyhook_onoff_indicators_eval, y_new,
                                 s->flags[i] & FLAG_LAST ? s->t_stop[i] : s->t[i] + h);
            end = g < 0.0 ? locate_event(s, i, skyhook_onoff_indicators_eval, g, y_new) : 1.0;
            accept_step(s, i, 4, hnew, end, g < 0.0);
            if (g < 0.0) {
                xr = road(s, i, s->t[i]);
                skyhook_onoff_mode_eval(s->y + i * 4, &xr, p, mode, s->mode + i);
                s->nslide[i] += s->mode[i] == QUARTERCAR_MODE_SLIDING;
                if (skyhook_onoff_rhs_mode_eval(s->y + i * 4, &xr, p, s->mode[i],
                                             s->k + i * 28))
                    s->event[i] = QC_DP5_NONFINITE;
                s->nfev[i] += 1;
            }
        }
        events += pending(s, i);
    }
    return events;
}

void skyhook_onoff_dp5_restart(qc_dp5_lanes *s, int64_t n_rows, const int64_t *rows) {
    int64_t r, i;
    int was;
    double xr;
    for (r = 0; r < n_rows; ++r) {
        i = rows[r];
        xr = road(s, i, s->t[i]);
        was = s->mode[i];
        skyhook_onoff_mode_eval(s->y + i * 4, &xr, s->p + i * 6, was,
                             s->mode + i);
        s->nslide[i] += s->mode[i] == QUARTERCAR_MODE_SLIDING && was != QUARTERCAR_MODE_SLIDING;
        if (skyhook_onoff_rhs_mode_eval(s->y + i * 4, &xr, s->p + i * 6,
                                     s->mode[i], s->k + i * 28))
            s->event[i] = QC_DP5_NONFINITE;
    }
}

/* One attempt of lane i of model skyhook_clipped (p has 7 columns): the road at the
 * stage times, then the stages, error terms and dense-output row in one
 * CasADi function. Returns 1 when the lane has an event. */
static int skyhook_clipped_lane_step(qc_dp5_lanes *s, int64_t i) {
    const casadi_real *arg[skyhook_clipped_dp5_stages_SZ_ARG + 1] = {0};
    casadi_real *res[skyhook_clipped_dp5_stages_SZ_RES + 1] = {0};
    casadi_int iw[skyhook_clipped_dp5_stages_SZ_IW + 1];
    casadi_real w[skyhook_clipped_dp5_stages_SZ_W + 1];
    double u[6], h = s->h[i], err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p = s->p + i * 7;
    road_stages(s, i, h, u, 1);
    q[0] = 1.0 / p[0];
    q[1] = 1.0 / p[1];
    arg[0] = s->y + i * 4;
    arg[1] = s->k + i * 28;
    arg[2] = &h;
    arg[3] = u;
    arg[4] = p;
    arg[5] = q;
    res[0] = s->y_new + i * 4;
    res[1] = s->k + i * 28 + 4;
    res[2] = err_terms;
    res[3] = d5_terms;
    skyhook_clipped_dp5_stages(arg, res, iw, w, 0);
    finish_step(s, i, 4, err_terms, d5_terms);
    return pending(s, i);
}

/* skyhook_clipped_dp5_stages over a block of QC_DP5_BLOCK lanes (derive/blocks.py). */
QC_DP5_CLONES static void skyhook_clipped_dp5_stages_block(const double *restrict in0, const double *restrict in1, const double *restrict in2, const double *restrict in3, const double *restrict in4, const double *restrict in5, double *restrict out0, double *restrict out1, double *restrict out2, double *restrict out3) {
    int l;
    for (l = 0; l < QC_DP5_BLOCK; ++l) {
        double w0, w1, w2, w3, w4, w5, w6, w7, w8, w9, w10, w11;
        double w12, w13, w14, w15, w16, w17, w18, w19, w20, w21, w22, w23;
        double w24, w25, w26, w27, w28, w29, w30, w31, w32, w33, w34, w35;
        double w36, w37, w38, w39, w40, w41, w42, w43, w44, w45, w46, w47;
        double w48, w49, w50, w51, w52, w53;
        w0 = in0[0 * QC_DP5_BLOCK + l];
        w1 = in2[0 * QC_DP5_BLOCK + l];
        w2 = 0.09114583333333333;
        w3 = in1[0 * QC_DP5_BLOCK + l];
        w4 = w2 * w3;
        w5 = 0.44923629829290207;
        w6 = in0[2 * QC_DP5_BLOCK + l];
        w7 = 0.075;
        w8 = in1[2 * QC_DP5_BLOCK + l];
        w9 = w7 * w8;
        w10 = 0.225;
        w11 = in0[1 * QC_DP5_BLOCK + l];
        w12 = 0.2;
        w13 = in1[1 * QC_DP5_BLOCK + l];
        w14 = w12 * w13;
        w14 = w1 * w14;
        w14 = w11 + w14;
        w15 = in4[2 * QC_DP5_BLOCK + l];
        w16 = w14 * w15;
        w17 = in5[0 * QC_DP5_BLOCK + l];
        w16 = w16 * w17;
        w18 = in0[3 * QC_DP5_BLOCK + l];
        w19 = in1[3 * QC_DP5_BLOCK + l];
        w20 = w12 * w19;
        w20 = w1 * w20;
        w20 = w18 + w20;
        w21 = w12 * w8;
        w21 = w1 * w21;
        w21 = w6 + w21;
        w22 = w20 - w21;
        w22 = w17 * w22;
        w23 = 0.0;
        w24 = w21 * w21;
        w25 = w21 * w20;
        w24 = w24 - w25;
        w24 = w23 < w24;
        w25 = in4[5 * QC_DP5_BLOCK + l];
        w26 = in4[4 * QC_DP5_BLOCK + l];
        w27 = in4[6 * QC_DP5_BLOCK + l];
        w28 = w27 * w21;
        w29 = w21 - w20;
        w28 = w28 / w29;
        w28 = fmax(w26, w28);
        w28 = fmin(w25, w28);
        w28 = w24 ? w28 : 0;
        w24 = !w24;
        w24 = w24 ? w26 : 0;
        w28 = w28 + w24;
        w22 = w22 * w28;
        w16 = w16 + w22;
        w12 = w12 * w3;
        w12 = w1 * w12;
        w12 = w0 + w12;
        w22 = w12 * w15;
        w22 = w22 * w17;
        w16 = w16 - w22;
        w22 = w10 * w16;
        w9 = w9 + w22;
        w9 = w1 * w9;
        w9 = w6 + w9;
        w22 = w5 * w9;
        w4 = w4 + w22;
        w22 = 0.6510416666666666;
        w28 = 0.9777777777777777;
        w24 = w28 * w8;
        w29 = -3.7333333333333334;
        w30 = w29 * w16;
        w24 = w24 + w30;
        w30 = 3.5555555555555554;
        w31 = w7 * w13;
        w32 = w10 * w20;
        w31 = w31 + w32;
        w31 = w1 * w31;
        w31 = w11 + w31;
        w32 = w31 * w15;
        w32 = w32 * w17;
        w33 = w7 * w19;
        w34 = in3[0 * QC_DP5_BLOCK + l];
        w35 = in4[3 * QC_DP5_BLOCK + l];
        w34 = w34 * w35;
        w36 = in5[1 * QC_DP5_BLOCK + l];
        w34 = w34 * w36;
        w12 = w12 * w15;
        w12 = w12 * w36;
        w34 = w34 + w12;
        w12 = w21 - w20;
        w37 = w36 * w12;
        w38 = w21 * w21;
        w39 = w21 * w20;
        w38 = w38 - w39;
        w38 = w23 < w38;
        w39 = w27 * w21;
        w39 = w39 / w12;
        w39 = fmax(w26, w39);
        w39 = fmin(w25, w39);
        w39 = w38 ? w39 : 0;
        w38 = !w38;
        w38 = w38 ? w26 : 0;
        w39 = w39 + w38;
        w37 = w37 * w39;
        w34 = w34 + w37;
        w37 = w14 * w15;
        w37 = w37 * w36;
        w34 = w34 - w37;
        w14 = w14 * w35;
        w14 = w14 * w36;
        w34 = w34 - w14;
        w14 = w10 * w34;
        w33 = w33 + w14;
        w33 = w1 * w33;
        w33 = w18 + w33;
        w14 = w33 - w9;
        w14 = w17 * w14;
        w37 = w9 * w9;
        w39 = w9 * w33;
        w37 = w37 - w39;
        w37 = w23 < w37;
        w39 = w27 * w9;
        w38 = w9 - w33;
        w39 = w39 / w38;
        w39 = fmax(w26, w39);
        w39 = fmin(w25, w39);
        w39 = w37 ? w39 : 0;
        w37 = !w37;
        w37 = w37 ? w26 : 0;
        w39 = w39 + w37;
        w14 = w14 * w39;
        w32 = w32 + w14;
        w7 = w7 * w3;
        w10 = w10 * w21;
        w7 = w7 + w10;
        w7 = w1 * w7;
        w7 = w0 + w7;
        w10 = w7 * w15;
        w10 = w10 * w17;
        w32 = w32 - w10;
        w10 = w30 * w32;
        w24 = w24 + w10;
        w24 = w1 * w24;
        w24 = w6 + w24;
        w10 = w22 * w24;
        w4 = w4 + w10;
        w10 = -0.322376179245283;
        w14 = 2.9525986892242035;
        w39 = w14 * w8;
        w37 = -11.595793324188385;
        w38 = w37 * w16;
        w39 = w39 + w38;
        w38 = 9.822892851699436;
        w12 = w38 * w32;
        w39 = w39 + w12;
        w12 = -0.2908093278463649;
        w40 = w28 * w13;
        w41 = w29 * w20;
        w40 = w40 + w41;
        w41 = w30 * w33;
        w40 = w40 + w41;
        w40 = w1 * w40;
        w40 = w11 + w40;
        w41 = w40 * w15;
        w41 = w41 * w17;
        w42 = w28 * w19;
        w43 = w29 * w34;
        w42 = w42 + w43;
        w43 = in3[1 * QC_DP5_BLOCK + l];
        w43 = w43 * w35;
        w43 = w43 * w36;
        w7 = w7 * w15;
        w7 = w7 * w36;
        w43 = w43 + w7;
        w7 = w9 - w33;
        w44 = w36 * w7;
        w45 = w9 * w9;
        w46 = w9 * w33;
        w45 = w45 - w46;
        w45 = w23 < w45;
        w46 = w27 * w9;
        w46 = w46 / w7;
        w46 = fmax(w26, w46);
        w46 = fmin(w25, w46);
        w46 = w45 ? w46 : 0;
        w45 = !w45;
        w45 = w45 ? w26 : 0;
        w46 = w46 + w45;
        w44 = w44 * w46;
        w43 = w43 + w44;
        w44 = w31 * w15;
        w44 = w44 * w36;
        w43 = w43 - w44;
        w31 = w31 * w35;
        w31 = w31 * w36;
        w43 = w43 - w31;
        w31 = w30 * w43;
        w42 = w42 + w31;
        w42 = w1 * w42;
        w42 = w18 + w42;
        w31 = w42 - w24;
        w31 = w17 * w31;
        w44 = w24 * w24;
        w46 = w24 * w42;
        w44 = w44 - w46;
        w44 = w23 < w44;
        w46 = w27 * w24;
        w45 = w24 - w42;
        w46 = w46 / w45;
        w46 = fmax(w26, w46);
        w46 = fmin(w25, w46);
        w46 = w44 ? w46 : 0;
        w44 = !w44;
        w44 = w44 ? w26 : 0;
        w46 = w46 + w44;
        w31 = w31 * w46;
        w41 = w41 + w31;
        w28 = w28 * w3;
        w29 = w29 * w21;
        w28 = w28 + w29;
        w30 = w30 * w9;
        w28 = w28 + w30;
        w28 = w1 * w28;
        w28 = w0 + w28;
        w30 = w28 * w15;
        w30 = w30 * w17;
        w41 = w41 - w30;
        w30 = w12 * w41;
        w39 = w39 + w30;
        w39 = w1 * w39;
        w39 = w6 + w39;
        w30 = w10 * w39;
        w4 = w4 + w30;
        w30 = 0.13095238095238096;
        w29 = 2.8462752525252526;
        w31 = w29 * w8;
        w46 = -10.757575757575758;
        w44 = w46 * w16;
        w31 = w31 + w44;
        w44 = 8.906422717743473;
        w45 = w44 * w32;
        w31 = w31 + w45;
        w45 = 0.2784090909090909;
        w7 = w45 * w41;
        w31 = w31 + w7;
        w7 = -0.2735313036020583;
        w47 = w14 * w13;
        w48 = w37 * w20;
        w47 = w47 + w48;
        w48 = w38 * w33;
        w47 = w47 + w48;
        w48 = w12 * w42;
        w47 = w47 + w48;
        w47 = w1 * w47;
        w47 = w11 + w47;
        w48 = w47 * w15;
        w48 = w48 * w17;
        w49 = w14 * w19;
        w50 = w37 * w34;
        w49 = w49 + w50;
        w50 = w38 * w43;
        w49 = w49 + w50;
        w50 = in3[2 * QC_DP5_BLOCK + l];
        w50 = w50 * w35;
        w50 = w50 * w36;
        w28 = w28 * w15;
        w28 = w28 * w36;
        w50 = w50 + w28;
        w28 = w24 - w42;
        w51 = w36 * w28;
        w52 = w24 * w24;
        w53 = w24 * w42;
        w52 = w52 - w53;
        w52 = w23 < w52;
        w53 = w27 * w24;
        w53 = w53 / w28;
        w53 = fmax(w26, w53);
        w53 = fmin(w25, w53);
        w53 = w52 ? w53 : 0;
        w52 = !w52;
        w52 = w52 ? w26 : 0;
        w53 = w53 + w52;
        w51 = w51 * w53;
        w50 = w50 + w51;
        w51 = w40 * w15;
        w51 = w51 * w36;
        w50 = w50 - w51;
        w40 = w40 * w35;
        w40 = w40 * w36;
        w50 = w50 - w40;
        w40 = w12 * w50;
        w49 = w49 + w40;
        w49 = w1 * w49;
        w49 = w18 + w49;
        w40 = w49 - w39;
        w40 = w17 * w40;
        w51 = w39 * w39;
        w53 = w39 * w49;
        w51 = w51 - w53;
        w51 = w23 < w51;
        w53 = w27 * w39;
        w52 = w39 - w49;
        w53 = w53 / w52;
        w53 = fmax(w26, w53);
        w53 = fmin(w25, w53);
        w53 = w51 ? w53 : 0;
        w51 = !w51;
        w51 = w51 ? w26 : 0;
        w53 = w53 + w51;
        w40 = w40 * w53;
        w48 = w48 + w40;
        w14 = w14 * w3;
        w37 = w37 * w21;
        w14 = w14 + w37;
        w38 = w38 * w9;
        w14 = w14 + w38;
        w12 = w12 * w24;
        w14 = w14 + w12;
        w14 = w1 * w14;
        w14 = w0 + w14;
        w12 = w14 * w15;
        w12 = w12 * w17;
        w48 = w48 - w12;
        w12 = w7 * w48;
        w31 = w31 + w12;
        w31 = w1 * w31;
        w31 = w6 + w31;
        w12 = w30 * w31;
        w4 = w4 + w12;
        w4 = w1 * w4;
        w4 = w0 + w4;
        out0[0 * QC_DP5_BLOCK + l] = w4;
        w12 = w2 * w13;
        w38 = w5 * w33;
        w12 = w12 + w38;
        w38 = w22 * w42;
        w12 = w12 + w38;
        w38 = w10 * w49;
        w12 = w12 + w38;
        w38 = w29 * w19;
        w37 = w46 * w34;
        w38 = w38 + w37;
        w37 = w44 * w43;
        w38 = w38 + w37;
        w37 = w45 * w50;
        w38 = w38 + w37;
        w37 = in3[3 * QC_DP5_BLOCK + l];
        w37 = w37 * w35;
        w37 = w37 * w36;
        w14 = w14 * w15;
        w14 = w14 * w36;
        w37 = w37 + w14;
        w14 = w39 - w49;
        w40 = w36 * w14;
        w53 = w39 * w39;
        w51 = w39 * w49;
        w53 = w53 - w51;
        w53 = w23 < w53;
        w51 = w27 * w39;
        w51 = w51 / w14;
        w51 = fmax(w26, w51);
        w51 = fmin(w25, w51);
        w51 = w53 ? w51 : 0;
        w53 = !w53;
        w53 = w53 ? w26 : 0;
        w51 = w51 + w53;
        w40 = w40 * w51;
        w37 = w37 + w40;
        w40 = w47 * w15;
        w40 = w40 * w36;
        w37 = w37 - w40;
        w47 = w47 * w35;
        w47 = w47 * w36;
        w37 = w37 - w47;
        w47 = w7 * w37;
        w38 = w38 + w47;
        w38 = w1 * w38;
        w38 = w18 + w38;
        w47 = w30 * w38;
        w12 = w12 + w47;
        w12 = w1 * w12;
        w12 = w11 + w12;
        out0[1 * QC_DP5_BLOCK + l] = w12;
        w47 = w2 * w8;
        w40 = w5 * w32;
        w47 = w47 + w40;
        w40 = w22 * w41;
        w47 = w47 + w40;
        w40 = w10 * w48;
        w47 = w47 + w40;
        w40 = w29 * w13;
        w51 = w46 * w20;
        w40 = w40 + w51;
        w51 = w44 * w33;
        w40 = w40 + w51;
        w51 = w45 * w42;
        w40 = w40 + w51;
        w51 = w7 * w49;
        w40 = w40 + w51;
        w40 = w1 * w40;
        w11 = w11 + w40;
        w40 = w11 * w15;
        w40 = w40 * w17;
        w51 = w38 - w31;
        w51 = w17 * w51;
        w53 = w31 * w31;
        w14 = w31 * w38;
        w53 = w53 - w14;
        w53 = w23 < w53;
        w14 = w27 * w31;
        w52 = w31 - w38;
        w14 = w14 / w52;
        w14 = fmax(w26, w14);
        w14 = fmin(w25, w14);
        w14 = w53 ? w14 : 0;
        w53 = !w53;
        w53 = w53 ? w26 : 0;
        w14 = w14 + w53;
        w51 = w51 * w14;
        w40 = w40 + w51;
        w29 = w29 * w3;
        w46 = w46 * w21;
        w29 = w29 + w46;
        w44 = w44 * w9;
        w29 = w29 + w44;
        w45 = w45 * w24;
        w29 = w29 + w45;
        w7 = w7 * w39;
        w29 = w29 + w7;
        w29 = w1 * w29;
        w0 = w0 + w29;
        w29 = w0 * w15;
        w29 = w29 * w17;
        w40 = w40 - w29;
        w29 = w30 * w40;
        w47 = w47 + w29;
        w47 = w1 * w47;
        w6 = w6 + w47;
        out0[2 * QC_DP5_BLOCK + l] = w6;
        w2 = w2 * w19;
        w5 = w5 * w43;
        w2 = w2 + w5;
        w22 = w22 * w50;
        w2 = w2 + w22;
        w10 = w10 * w37;
        w2 = w2 + w10;
        w10 = in3[4 * QC_DP5_BLOCK + l];
        w10 = w10 * w35;
        w10 = w10 * w36;
        w0 = w0 * w15;
        w0 = w0 * w36;
        w10 = w10 + w0;
        w0 = w31 - w38;
        w22 = w36 * w0;
        w5 = w31 * w31;
        w47 = w31 * w38;
        w5 = w5 - w47;
        w5 = w23 < w5;
        w47 = w27 * w31;
        w47 = w47 / w0;
        w47 = fmax(w26, w47);
        w47 = fmin(w25, w47);
        w47 = w5 ? w47 : 0;
        w5 = !w5;
        w5 = w5 ? w26 : 0;
        w47 = w47 + w5;
        w22 = w22 * w47;
        w10 = w10 + w22;
        w22 = w11 * w15;
        w22 = w22 * w36;
        w10 = w10 - w22;
        w11 = w11 * w35;
        w11 = w11 * w36;
        w10 = w10 - w11;
        w30 = w30 * w10;
        w2 = w2 + w30;
        w2 = w1 * w2;
        w18 = w18 + w2;
        out0[3 * QC_DP5_BLOCK + l] = w18;
        out1[0 * QC_DP5_BLOCK + l] = w21;
        out1[1 * QC_DP5_BLOCK + l] = w20;
        out1[2 * QC_DP5_BLOCK + l] = w16;
        out1[3 * QC_DP5_BLOCK + l] = w34;
        out1[4 * QC_DP5_BLOCK + l] = w9;
        out1[5 * QC_DP5_BLOCK + l] = w33;
        out1[6 * QC_DP5_BLOCK + l] = w32;
        out1[7 * QC_DP5_BLOCK + l] = w43;
        out1[8 * QC_DP5_BLOCK + l] = w24;
        out1[9 * QC_DP5_BLOCK + l] = w42;
        out1[10 * QC_DP5_BLOCK + l] = w41;
        out1[11 * QC_DP5_BLOCK + l] = w50;
        out1[12 * QC_DP5_BLOCK + l] = w39;
        out1[13 * QC_DP5_BLOCK + l] = w49;
        out1[14 * QC_DP5_BLOCK + l] = w48;
        out1[15 * QC_DP5_BLOCK + l] = w37;
        out1[16 * QC_DP5_BLOCK + l] = w31;
        out1[17 * QC_DP5_BLOCK + l] = w38;
        out1[18 * QC_DP5_BLOCK + l] = w40;
        out1[19 * QC_DP5_BLOCK + l] = w10;
        out1[20 * QC_DP5_BLOCK + l] = w6;
        out1[21 * QC_DP5_BLOCK + l] = w18;
        w34 = w12 * w15;
        w34 = w34 * w17;
        w16 = w18 - w6;
        w16 = w17 * w16;
        w20 = w6 * w6;
        w21 = w6 * w18;
        w20 = w20 - w21;
        w20 = w23 < w20;
        w21 = w27 * w6;
        w2 = w6 - w18;
        w21 = w21 / w2;
        w21 = fmax(w26, w21);
        w21 = fmin(w25, w21);
        w21 = w20 ? w21 : 0;
        w20 = !w20;
        w20 = w20 ? w26 : 0;
        w21 = w21 + w20;
        w16 = w16 * w21;
        w34 = w34 + w16;
        w16 = w4 * w15;
        w16 = w16 * w17;
        w34 = w34 - w16;
        out1[22 * QC_DP5_BLOCK + l] = w34;
        w16 = in3[5 * QC_DP5_BLOCK + l];
        w16 = w16 * w35;
        w16 = w16 * w36;
        w4 = w4 * w15;
        w4 = w4 * w36;
        w16 = w16 + w4;
        w4 = w6 - w18;
        w17 = w36 * w4;
        w21 = w6 * w6;
        w20 = w6 * w18;
        w21 = w21 - w20;
        w23 = w23 < w21;
        w27 = w27 * w6;
        w27 = w27 / w4;
        w27 = fmax(w26, w27);
        w25 = fmin(w25, w27);
        w25 = w23 ? w25 : 0;
        w23 = !w23;
        w23 = w23 ? w26 : 0;
        w25 = w25 + w23;
        w17 = w17 * w25;
        w16 = w16 + w17;
        w15 = w12 * w15;
        w15 = w15 * w36;
        w16 = w16 - w15;
        w12 = w12 * w35;
        w12 = w12 * w36;
        w16 = w16 - w12;
        out1[23 * QC_DP5_BLOCK + l] = w16;
        w12 = 0.0012326388888888888;
        w36 = w12 * w3;
        w35 = -0.0042527702905061394;
        w15 = w35 * w9;
        w36 = w36 + w15;
        w15 = 0.03697916666666667;
        w17 = w15 * w24;
        w36 = w36 + w17;
        w17 = -0.05086379716981132;
        w25 = w17 * w39;
        w36 = w36 + w25;
        w25 = 0.0419047619047619;
        w23 = w25 * w31;
        w36 = w36 + w23;
        w23 = -0.025;
        w26 = w23 * w6;
        w36 = w36 + w26;
        w36 = w1 * w36;
        out2[0 * QC_DP5_BLOCK + l] = w36;
        w36 = w12 * w13;
        w26 = w35 * w33;
        w36 = w36 + w26;
        w26 = w15 * w42;
        w36 = w36 + w26;
        w26 = w17 * w49;
        w36 = w36 + w26;
        w26 = w25 * w38;
        w36 = w36 + w26;
        w26 = w23 * w18;
        w36 = w36 + w26;
        w36 = w1 * w36;
        out2[1 * QC_DP5_BLOCK + l] = w36;
        w36 = w12 * w8;
        w26 = w35 * w32;
        w36 = w36 + w26;
        w26 = w15 * w41;
        w36 = w36 + w26;
        w26 = w17 * w48;
        w36 = w36 + w26;
        w26 = w25 * w40;
        w36 = w36 + w26;
        w26 = w23 * w34;
        w36 = w36 + w26;
        w36 = w1 * w36;
        out2[2 * QC_DP5_BLOCK + l] = w36;
        w12 = w12 * w19;
        w35 = w35 * w43;
        w12 = w12 + w35;
        w15 = w15 * w50;
        w12 = w12 + w15;
        w17 = w17 * w37;
        w12 = w12 + w17;
        w25 = w25 * w10;
        w12 = w12 + w25;
        w23 = w23 * w16;
        w12 = w12 + w23;
        w12 = w1 * w12;
        out2[3 * QC_DP5_BLOCK + l] = w12;
        w12 = -1.1270175653862835;
        w3 = w12 * w3;
        w23 = 2.675424484351598;
        w9 = w23 * w9;
        w3 = w3 + w9;
        w9 = -5.685526961588504;
        w24 = w9 * w24;
        w3 = w3 + w24;
        w24 = 3.5219323679207912;
        w39 = w24 * w39;
        w3 = w3 + w39;
        w39 = -1.7672812570757455;
        w31 = w39 * w31;
        w3 = w3 + w31;
        w31 = 2.382468931778144;
        w6 = w31 * w6;
        w3 = w3 + w6;
        w3 = w1 * w3;
        out3[0 * QC_DP5_BLOCK + l] = w3;
        w13 = w12 * w13;
        w33 = w23 * w33;
        w13 = w13 + w33;
        w42 = w9 * w42;
        w13 = w13 + w42;
        w49 = w24 * w49;
        w13 = w13 + w49;
        w38 = w39 * w38;
        w13 = w13 + w38;
        w18 = w31 * w18;
        w13 = w13 + w18;
        w13 = w1 * w13;
        out3[1 * QC_DP5_BLOCK + l] = w13;
        w8 = w12 * w8;
        w32 = w23 * w32;
        w8 = w8 + w32;
        w41 = w9 * w41;
        w8 = w8 + w41;
        w48 = w24 * w48;
        w8 = w8 + w48;
        w40 = w39 * w40;
        w8 = w8 + w40;
        w34 = w31 * w34;
        w8 = w8 + w34;
        w8 = w1 * w8;
        out3[2 * QC_DP5_BLOCK + l] = w8;
        w12 = w12 * w19;
        w23 = w23 * w43;
        w12 = w12 + w23;
        w9 = w9 * w50;
        w12 = w12 + w9;
        w24 = w24 * w37;
        w12 = w12 + w24;
        w39 = w39 * w10;
        w12 = w12 + w39;
        w31 = w31 * w16;
        w12 = w12 + w31;
        w1 = w1 * w12;
        out3[3 * QC_DP5_BLOCK + l] = w1;
    }
}

/* One attempt of the QC_DP5_BLOCK lanes rows[] of model skyhook_clipped with the blocked
 * stages (their arrays lane-interleaved), then each lane's controller.
 * Returns the number of lanes with an event. */
QC_DP5_CLONES static int64_t skyhook_clipped_block_step(qc_dp5_lanes *s, const int64_t *rows) {
    enum { W = QC_DP5_BLOCK, N = 4, S = 7 };
    double y[N * W], k1[N * W], h[W], u[(S - 1) * W], p[7 * W], q[2 * W];
    double y_new[N * W], k[(S - 1) * N * W], err[N * W], d5[N * W], d5_l[N];
    double norm[W], fac11[W], facold[W], facold_beta[W], hnew;
    int64_t i, events = 0;
    int l, j;
    for (l = 0; l < W; ++l) {
        i = rows[l];
        h[l] = s->h[i];
        for (j = 0; j < N; ++j) {
            y[j * W + l] = s->y[i * N + j];
            k1[j * W + l] = s->k[i * S * N + j];
        }
        road_stages(s, i, h[l], u + l, W);
        for (j = 0; j < 7; ++j) p[j * W + l] = s->p[i * 7 + j];
        q[0 * W + l] = 1.0 / p[0 * W + l];
        q[1 * W + l] = 1.0 / p[1 * W + l];
    }
    skyhook_clipped_dp5_stages_block(y, k1, h, u, p, q, y_new, k, err, d5);
    /* the error estimates and the controller's powers over the block (as error_norm) */
    for (l = 0; l < W; ++l) norm[l] = 0.0;
    for (j = 0; j < N; ++j) {
        for (l = 0; l < W; ++l) {
            double sk = s->atol + s->rtol * max2(fabs(y[j * W + l]), fabs(y_new[j * W + l]));
            double ei = err[j * W + l] / sk;
            norm[l] += ei * ei;
        }
    }
    for (l = 0; l < W; ++l) norm[l] = sqrt(norm[l] / (double)N);
    for (l = 0; l < W; ++l) facold[l] = s->facold[rows[l]];
    for (l = 0; l < W; ++l) {  /* controller_pow: vectorised, then the rare others */
        fac11[l] = qc_pow(norm[l], EXPO1);
        facold_beta[l] = qc_pow(facold[l], BETA);
    }
    for (l = 0; l < W; ++l) {
        if (!pow_applies(norm[l])) fac11[l] = pow(norm[l], EXPO1);
        if (!pow_applies(facold[l])) facold_beta[l] = pow(facold[l], BETA);
    }
    for (l = 0; l < W; ++l) {
        i = rows[l];
        /* the state and the last stage (the controller, the dense output and
         * FSAL need no other) */
        for (j = 0; j < N; ++j) {
            s->y_new[i * N + j] = y_new[j * W + l];
            s->k[i * S * N + (S - 1) * N + j] = k[((S - 2) * N + j) * W + l];
            d5_l[j] = d5[j * W + l];
        }
        if (decide_step(s, i, N, norm[l], fac11[l], facold_beta[l], d5_l, &hnew))
            accept_step(s, i, N, hnew, 1.0, 0);
        events += pending(s, i);
    }
    return events;
}

/* One attempted step of every active lane of model skyhook_clipped: whole
 * blocks of lanes with the blocked stages, the rest lane by lane (the same
 * arithmetic). Returns the number of lanes with an event. */
int64_t skyhook_clipped_dp5_step(qc_dp5_lanes *s) {
    int64_t i, events = 0;
    int64_t rows[QC_DP5_BLOCK];
    int n_rows = 0, r;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        rows[n_rows++] = i;
        if (n_rows == QC_DP5_BLOCK) {
            events += skyhook_clipped_block_step(s, rows);
            n_rows = 0;
        }
    }
    for (r = 0; r < n_rows; ++r) events += skyhook_clipped_lane_step(s, rows[r]);
    return events;
}

/* One attempt of lane i of model groundhook (p has 7 columns): the road at the
 * stage times, then the stages, error terms and dense-output row in one
 * CasADi function. Returns 1 when the lane has an event. */
static int groundhook_lane_step(qc_dp5_lanes *s, int64_t i) {
    const casadi_real *arg[groundhook_dp5_stages_SZ_ARG + 1] = {0};
    casadi_real *res[groundhook_dp5_stages_SZ_RES + 1] = {0};
    casadi_int iw[groundhook_dp5_stages_SZ_IW + 1];
    casadi_real w[groundhook_dp5_stages_SZ_W + 1];
    double u[6], h = s->h[i], err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p = s->p + i * 7;
    road_stages(s, i, h, u, 1);
    q[0] = 1.0 / p[0];
    q[1] = 1.0 / p[1];
    arg[0] = s->y + i * 4;
    arg[1] = s->k + i * 28;
    arg[2] = &h;
    arg[3] = u;
    arg[4] = p;
    arg[5] = q;
    res[0] = s->y_new + i * 4;
    res[1] = s->k + i * 28 + 4;
    res[2] = err_terms;
    res[3] = d5_terms;
    groundhook_dp5_stages(arg, res, iw, w, 0);
    finish_step(s, i, 4, err_terms, d5_terms);
    return pending(s, i);
}

/* groundhook_dp5_stages over a block of QC_DP5_BLOCK lanes (derive/blocks.py). */
QC_DP5_CLONES static void groundhook_dp5_stages_block(const double *restrict in0, const double *restrict in1, const double *restrict in2, const double *restrict in3, const double *restrict in4, const double *restrict in5, double *restrict out0, double *restrict out1, double *restrict out2, double *restrict out3) {
    int l;
    for (l = 0; l < QC_DP5_BLOCK; ++l) {
        double w0, w1, w2, w3, w4, w5, w6, w7, w8, w9, w10, w11;
        double w12, w13, w14, w15, w16, w17, w18, w19, w20, w21, w22, w23;
        double w24, w25, w26, w27, w28, w29, w30, w31, w32, w33, w34, w35;
        double w36, w37, w38, w39, w40, w41, w42, w43, w44, w45, w46, w47;
        double w48, w49, w50, w51, w52, w53;
        w0 = in0[0 * QC_DP5_BLOCK + l];
        w1 = in2[0 * QC_DP5_BLOCK + l];
        w2 = 0.09114583333333333;
        w3 = in1[0 * QC_DP5_BLOCK + l];
        w4 = w2 * w3;
        w5 = 0.44923629829290207;
        w6 = in0[2 * QC_DP5_BLOCK + l];
        w7 = 0.075;
        w8 = in1[2 * QC_DP5_BLOCK + l];
        w9 = w7 * w8;
        w10 = 0.225;
        w11 = in0[1 * QC_DP5_BLOCK + l];
        w12 = 0.2;
        w13 = in1[1 * QC_DP5_BLOCK + l];
        w14 = w12 * w13;
        w14 = w1 * w14;
        w14 = w11 + w14;
        w15 = in4[2 * QC_DP5_BLOCK + l];
        w16 = w14 * w15;
        w17 = in5[0 * QC_DP5_BLOCK + l];
        w16 = w16 * w17;
        w18 = in0[3 * QC_DP5_BLOCK + l];
        w19 = in1[3 * QC_DP5_BLOCK + l];
        w20 = w12 * w19;
        w20 = w1 * w20;
        w20 = w18 + w20;
        w21 = w12 * w8;
        w21 = w1 * w21;
        w21 = w6 + w21;
        w22 = w20 - w21;
        w22 = w17 * w22;
        w23 = w21 * w20;
        w24 = w20 * w20;
        w23 = w23 - w24;
        w24 = 0.0;
        w23 = w23 < w24;
        w25 = in4[5 * QC_DP5_BLOCK + l];
        w26 = in4[4 * QC_DP5_BLOCK + l];
        w27 = in4[6 * QC_DP5_BLOCK + l];
        w28 = w27 * w20;
        w29 = w21 - w20;
        w28 = w28 / w29;
        w28 = -w28;
        w28 = fmax(w26, w28);
        w28 = fmin(w25, w28);
        w28 = w23 ? w28 : 0;
        w23 = !w23;
        w23 = w23 ? w26 : 0;
        w28 = w28 + w23;
        w22 = w22 * w28;
        w16 = w16 + w22;
        w12 = w12 * w3;
        w12 = w1 * w12;
        w12 = w0 + w12;
        w22 = w12 * w15;
        w22 = w22 * w17;
        w16 = w16 - w22;
        w22 = w10 * w16;
        w9 = w9 + w22;
        w9 = w1 * w9;
        w9 = w6 + w9;
        w22 = w5 * w9;
        w4 = w4 + w22;
        w22 = 0.6510416666666666;
        w28 = 0.9777777777777777;
        w23 = w28 * w8;
        w29 = -3.7333333333333334;
        w30 = w29 * w16;
        w23 = w23 + w30;
        w30 = 3.5555555555555554;
        w31 = w7 * w13;
        w32 = w10 * w20;
        w31 = w31 + w32;
        w31 = w1 * w31;
        w31 = w11 + w31;
        w32 = w31 * w15;
        w32 = w32 * w17;
        w33 = w7 * w19;
        w34 = in3[0 * QC_DP5_BLOCK + l];
        w35 = in4[3 * QC_DP5_BLOCK + l];
        w34 = w34 * w35;
        w36 = in5[1 * QC_DP5_BLOCK + l];
        w34 = w34 * w36;
        w12 = w12 * w15;
        w12 = w12 * w36;
        w34 = w34 + w12;
        w12 = w21 - w20;
        w37 = w36 * w12;
        w38 = w21 * w20;
        w39 = w20 * w20;
        w38 = w38 - w39;
        w38 = w38 < w24;
        w39 = w27 * w20;
        w39 = w39 / w12;
        w39 = -w39;
        w39 = fmax(w26, w39);
        w39 = fmin(w25, w39);
        w39 = w38 ? w39 : 0;
        w38 = !w38;
        w38 = w38 ? w26 : 0;
        w39 = w39 + w38;
        w37 = w37 * w39;
        w34 = w34 + w37;
        w37 = w14 * w15;
        w37 = w37 * w36;
        w34 = w34 - w37;
        w14 = w14 * w35;
        w14 = w14 * w36;
        w34 = w34 - w14;
        w14 = w10 * w34;
        w33 = w33 + w14;
        w33 = w1 * w33;
        w33 = w18 + w33;
        w14 = w33 - w9;
        w14 = w17 * w14;
        w37 = w9 * w33;
        w39 = w33 * w33;
        w37 = w37 - w39;
        w37 = w37 < w24;
        w39 = w27 * w33;
        w38 = w9 - w33;
        w39 = w39 / w38;
        w39 = -w39;
        w39 = fmax(w26, w39);
        w39 = fmin(w25, w39);
        w39 = w37 ? w39 : 0;
        w37 = !w37;
        w37 = w37 ? w26 : 0;
        w39 = w39 + w37;
        w14 = w14 * w39;
        w32 = w32 + w14;
        w7 = w7 * w3;
        w10 = w10 * w21;
        w7 = w7 + w10;
        w7 = w1 * w7;
        w7 = w0 + w7;
        w10 = w7 * w15;
        w10 = w10 * w17;
        w32 = w32 - w10;
        w10 = w30 * w32;
        w23 = w23 + w10;
        w23 = w1 * w23;
        w23 = w6 + w23;
        w10 = w22 * w23;
        w4 = w4 + w10;
        w10 = -0.322376179245283;
        w14 = 2.9525986892242035;
        w39 = w14 * w8;
        w37 = -11.595793324188385;
        w38 = w37 * w16;
        w39 = w39 + w38;
        w38 = 9.822892851699436;
        w12 = w38 * w32;
        w39 = w39 + w12;
        w12 = -0.2908093278463649;
        w40 = w28 * w13;
        w41 = w29 * w20;
        w40 = w40 + w41;
        w41 = w30 * w33;
        w40 = w40 + w41;
        w40 = w1 * w40;
        w40 = w11 + w40;
        w41 = w40 * w15;
        w41 = w41 * w17;
        w42 = w28 * w19;
        w43 = w29 * w34;
        w42 = w42 + w43;
        w43 = in3[1 * QC_DP5_BLOCK + l];
        w43 = w43 * w35;
        w43 = w43 * w36;
        w7 = w7 * w15;
        w7 = w7 * w36;
        w43 = w43 + w7;
        w7 = w9 - w33;
        w44 = w36 * w7;
        w45 = w9 * w33;
        w46 = w33 * w33;
        w45 = w45 - w46;
        w45 = w45 < w24;
        w46 = w27 * w33;
        w46 = w46 / w7;
        w46 = -w46;
        w46 = fmax(w26, w46);
        w46 = fmin(w25, w46);
        w46 = w45 ? w46 : 0;
        w45 = !w45;
        w45 = w45 ? w26 : 0;
        w46 = w46 + w45;
        w44 = w44 * w46;
        w43 = w43 + w44;
        w44 = w31 * w15;
        w44 = w44 * w36;
        w43 = w43 - w44;
        w31 = w31 * w35;
        w31 = w31 * w36;
        w43 = w43 - w31;
        w31 = w30 * w43;
        w42 = w42 + w31;
        w42 = w1 * w42;
        w42 = w18 + w42;
        w31 = w42 - w23;
        w31 = w17 * w31;
        w44 = w23 * w42;
        w46 = w42 * w42;
        w44 = w44 - w46;
        w44 = w44 < w24;
        w46 = w27 * w42;
        w45 = w23 - w42;
        w46 = w46 / w45;
        w46 = -w46;
        w46 = fmax(w26, w46);
        w46 = fmin(w25, w46);
        w46 = w44 ? w46 : 0;
        w44 = !w44;
        w44 = w44 ? w26 : 0;
        w46 = w46 + w44;
        w31 = w31 * w46;
        w41 = w41 + w31;
        w28 = w28 * w3;
        w29 = w29 * w21;
        w28 = w28 + w29;
        w30 = w30 * w9;
        w28 = w28 + w30;
        w28 = w1 * w28;
        w28 = w0 + w28;
        w30 = w28 * w15;
        w30 = w30 * w17;
        w41 = w41 - w30;
        w30 = w12 * w41;
        w39 = w39 + w30;
        w39 = w1 * w39;
        w39 = w6 + w39;
        w30 = w10 * w39;
        w4 = w4 + w30;
        w30 = 0.13095238095238096;
        w29 = 2.8462752525252526;
        w31 = w29 * w8;
        w46 = -10.757575757575758;
        w44 = w46 * w16;
        w31 = w31 + w44;
        w44 = 8.906422717743473;
        w45 = w44 * w32;
        w31 = w31 + w45;
        w45 = 0.2784090909090909;
        w7 = w45 * w41;
        w31 = w31 + w7;
        w7 = -0.2735313036020583;
        w47 = w14 * w13;
        w48 = w37 * w20;
        w47 = w47 + w48;
        w48 = w38 * w33;
        w47 = w47 + w48;
        w48 = w12 * w42;
        w47 = w47 + w48;
        w47 = w1 * w47;
        w47 = w11 + w47;
        w48 = w47 * w15;
        w48 = w48 * w17;
        w49 = w14 * w19;
        w50 = w37 * w34;
        w49 = w49 + w50;
        w50 = w38 * w43;
        w49 = w49 + w50;
        w50 = in3[2 * QC_DP5_BLOCK + l];
        w50 = w50 * w35;
        w50 = w50 * w36;
        w28 = w28 * w15;
        w28 = w28 * w36;
        w50 = w50 + w28;
        w28 = w23 - w42;
        w51 = w36 * w28;
        w52 = w23 * w42;
        w53 = w42 * w42;
        w52 = w52 - w53;
        w52 = w52 < w24;
        w53 = w27 * w42;
        w53 = w53 / w28;
        w53 = -w53;
        w53 = fmax(w26, w53);
        w53 = fmin(w25, w53);
        w53 = w52 ? w53 : 0;
        w52 = !w52;
        w52 = w52 ? w26 : 0;
        w53 = w53 + w52;
        w51 = w51 * w53;
        w50 = w50 + w51;
        w51 = w40 * w15;
        w51 = w51 * w36;
        w50 = w50 - w51;
        w40 = w40 * w35;
        w40 = w40 * w36;
        w50 = w50 - w40;
        w40 = w12 * w50;
        w49 = w49 + w40;
        w49 = w1 * w49;
        w49 = w18 + w49;
        w40 = w49 - w39;
        w40 = w17 * w40;
        w51 = w39 * w49;
        w53 = w49 * w49;
        w51 = w51 - w53;
        w51 = w51 < w24;
        w53 = w27 * w49;
        w52 = w39 - w49;
        w53 = w53 / w52;
        w53 = -w53;
        w53 = fmax(w26, w53);
        w53 = fmin(w25, w53);
        w53 = w51 ? w53 : 0;
        w51 = !w51;
        w51 = w51 ? w26 : 0;
        w53 = w53 + w51;
        w40 = w40 * w53;
        w48 = w48 + w40;
        w14 = w14 * w3;
        w37 = w37 * w21;
        w14 = w14 + w37;
        w38 = w38 * w9;
        w14 = w14 + w38;
        w12 = w12 * w23;
        w14 = w14 + w12;
        w14 = w1 * w14;
        w14 = w0 + w14;
        w12 = w14 * w15;
        w12 = w12 * w17;
        w48 = w48 - w12;
        w12 = w7 * w48;
        w31 = w31 + w12;
        w31 = w1 * w31;
        w31 = w6 + w31;
        w12 = w30 * w31;
        w4 = w4 + w12;
        w4 = w1 * w4;
        w4 = w0 + w4;
        out0[0 * QC_DP5_BLOCK + l] = w4;
        w12 = w2 * w13;
        w38 = w5 * w33;
        w12 = w12 + w38;
        w38 = w22 * w42;
        w12 = w12 + w38;
        w38 = w10 * w49;
        w12 = w12 + w38;
        w38 = w29 * w19;
        w37 = w46 * w34;
        w38 = w38 + w37;
        w37 = w44 * w43;
        w38 = w38 + w37;
        w37 = w45 * w50;
        w38 = w38 + w37;
        w37 = in3[3 * QC_DP5_BLOCK + l];
        w37 = w37 * w35;
        w37 = w37 * w36;
        w14 = w14 * w15;
        w14 = w14 * w36;
        w37 = w37 + w14;
        w14 = w39 - w49;
        w40 = w36 * w14;
        w53 = w39 * w49;
        w51 = w49 * w49;
        w53 = w53 - w51;
        w53 = w53 < w24;
        w51 = w27 * w49;
        w51 = w51 / w14;
        w51 = -w51;
        w51 = fmax(w26, w51);
        w51 = fmin(w25, w51);
        w51 = w53 ? w51 : 0;
        w53 = !w53;
        w53 = w53 ? w26 : 0;
        w51 = w51 + w53;
        w40 = w40 * w51;
        w37 = w37 + w40;
        w40 = w47 * w15;
        w40 = w40 * w36;
        w37 = w37 - w40;
        w47 = w47 * w35;
        w47 = w47 * w36;
        w37 = w37 - w47;
        w47 = w7 * w37;
        w38 = w38 + w47;
        w38 = w1 * w38;
        w38 = w18 + w38;
        w47 = w30 * w38;
        w12 = w12 + w47;
        w12 = w1 * w12;
        w12 = w11 + w12;
        out0[1 * QC_DP5_BLOCK + l] = w12;
        w47 = w2 * w8;
        w40 = w5 * w32;
        w47 = w47 + w40;
        w40 = w22 * w41;
        w47 = w47 + w40;
        w40 = w10 * w48;
        w47 = w47 + w40;
        w40 = w29 * w13;
        w51 = w46 * w20;
        w40 = w40 + w51;
        w51 = w44 * w33;
        w40 = w40 + w51;
        w51 = w45 * w42;
        w40 = w40 + w51;
        w51 = w7 * w49;
        w40 = w40 + w51;
        w40 = w1 * w40;
        w11 = w11 + w40;
        w40 = w11 * w15;
        w40 = w40 * w17;
        w51 = w38 - w31;
        w51 = w17 * w51;
        w53 = w31 * w38;
        w14 = w38 * w38;
        w53 = w53 - w14;
        w53 = w53 < w24;
        w14 = w27 * w38;
        w52 = w31 - w38;
        w14 = w14 / w52;
        w14 = -w14;
        w14 = fmax(w26, w14);
        w14 = fmin(w25, w14);
        w14 = w53 ? w14 : 0;
        w53 = !w53;
        w53 = w53 ? w26 : 0;
        w14 = w14 + w53;
        w51 = w51 * w14;
        w40 = w40 + w51;
        w29 = w29 * w3;
        w46 = w46 * w21;
        w29 = w29 + w46;
        w44 = w44 * w9;
        w29 = w29 + w44;
        w45 = w45 * w23;
        w29 = w29 + w45;
        w7 = w7 * w39;
        w29 = w29 + w7;
        w29 = w1 * w29;
        w0 = w0 + w29;
        w29 = w0 * w15;
        w29 = w29 * w17;
        w40 = w40 - w29;
        w29 = w30 * w40;
        w47 = w47 + w29;
        w47 = w1 * w47;
        w6 = w6 + w47;
        out0[2 * QC_DP5_BLOCK + l] = w6;
        w2 = w2 * w19;
        w5 = w5 * w43;
        w2 = w2 + w5;
        w22 = w22 * w50;
        w2 = w2 + w22;
        w10 = w10 * w37;
        w2 = w2 + w10;
        w10 = in3[4 * QC_DP5_BLOCK + l];
        w10 = w10 * w35;
        w10 = w10 * w36;
        w0 = w0 * w15;
        w0 = w0 * w36;
        w10 = w10 + w0;
        w0 = w31 - w38;
        w22 = w36 * w0;
        w5 = w31 * w38;
        w47 = w38 * w38;
        w5 = w5 - w47;
        w5 = w5 < w24;
        w47 = w27 * w38;
        w47 = w47 / w0;
        w47 = -w47;
        w47 = fmax(w26, w47);
        w47 = fmin(w25, w47);
        w47 = w5 ? w47 : 0;
        w5 = !w5;
        w5 = w5 ? w26 : 0;
        w47 = w47 + w5;
        w22 = w22 * w47;
        w10 = w10 + w22;
        w22 = w11 * w15;
        w22 = w22 * w36;
        w10 = w10 - w22;
        w11 = w11 * w35;
        w11 = w11 * w36;
        w10 = w10 - w11;
        w30 = w30 * w10;
        w2 = w2 + w30;
        w2 = w1 * w2;
        w18 = w18 + w2;
        out0[3 * QC_DP5_BLOCK + l] = w18;
        out1[0 * QC_DP5_BLOCK + l] = w21;
        out1[1 * QC_DP5_BLOCK + l] = w20;
        out1[2 * QC_DP5_BLOCK + l] = w16;
        out1[3 * QC_DP5_BLOCK + l] = w34;
        out1[4 * QC_DP5_BLOCK + l] = w9;
        out1[5 * QC_DP5_BLOCK + l] = w33;
        out1[6 * QC_DP5_BLOCK + l] = w32;
        out1[7 * QC_DP5_BLOCK + l] = w43;
        out1[8 * QC_DP5_BLOCK + l] = w23;
        out1[9 * QC_DP5_BLOCK + l] = w42;
        out1[10 * QC_DP5_BLOCK + l] = w41;
        out1[11 * QC_DP5_BLOCK + l] = w50;
        out1[12 * QC_DP5_BLOCK + l] = w39;
        out1[13 * QC_DP5_BLOCK + l] = w49;
        out1[14 * QC_DP5_BLOCK + l] = w48;
        out1[15 * QC_DP5_BLOCK + l] = w37;
        out1[16 * QC_DP5_BLOCK + l] = w31;
        out1[17 * QC_DP5_BLOCK + l] = w38;
        out1[18 * QC_DP5_BLOCK + l] = w40;
        out1[19 * QC_DP5_BLOCK + l] = w10;
        out1[20 * QC_DP5_BLOCK + l] = w6;
        out1[21 * QC_DP5_BLOCK + l] = w18;
        w34 = w12 * w15;
        w34 = w34 * w17;
        w16 = w18 - w6;
        w16 = w17 * w16;
        w20 = w6 * w18;
        w21 = w18 * w18;
        w20 = w20 - w21;
        w20 = w20 < w24;
        w21 = w27 * w18;
        w2 = w6 - w18;
        w21 = w21 / w2;
        w21 = -w21;
        w21 = fmax(w26, w21);
        w21 = fmin(w25, w21);
        w21 = w20 ? w21 : 0;
        w20 = !w20;
        w20 = w20 ? w26 : 0;
        w21 = w21 + w20;
        w16 = w16 * w21;
        w34 = w34 + w16;
        w16 = w4 * w15;
        w16 = w16 * w17;
        w34 = w34 - w16;
        out1[22 * QC_DP5_BLOCK + l] = w34;
        w16 = in3[5 * QC_DP5_BLOCK + l];
        w16 = w16 * w35;
        w16 = w16 * w36;
        w4 = w4 * w15;
        w4 = w4 * w36;
        w16 = w16 + w4;
        w4 = w6 - w18;
        w17 = w36 * w4;
        w21 = w6 * w18;
        w20 = w18 * w18;
        w21 = w21 - w20;
        w21 = w21 < w24;
        w27 = w27 * w18;
        w27 = w27 / w4;
        w27 = -w27;
        w27 = fmax(w26, w27);
        w25 = fmin(w25, w27);
        w25 = w21 ? w25 : 0;
        w21 = !w21;
        w21 = w21 ? w26 : 0;
        w25 = w25 + w21;
        w17 = w17 * w25;
        w16 = w16 + w17;
        w15 = w12 * w15;
        w15 = w15 * w36;
        w16 = w16 - w15;
        w12 = w12 * w35;
        w12 = w12 * w36;
        w16 = w16 - w12;
        out1[23 * QC_DP5_BLOCK + l] = w16;
        w12 = 0.0012326388888888888;
        w36 = w12 * w3;
        w35 = -0.0042527702905061394;
        w15 = w35 * w9;
        w36 = w36 + w15;
        w15 = 0.03697916666666667;
        w17 = w15 * w23;
        w36 = w36 + w17;
        w17 = -0.05086379716981132;
        w25 = w17 * w39;
        w36 = w36 + w25;
        w25 = 0.0419047619047619;
        w21 = w25 * w31;
        w36 = w36 + w21;
        w21 = -0.025;
        w26 = w21 * w6;
        w36 = w36 + w26;
        w36 = w1 * w36;
        out2[0 * QC_DP5_BLOCK + l] = w36;
        w36 = w12 * w13;
        w26 = w35 * w33;
        w36 = w36 + w26;
        w26 = w15 * w42;
        w36 = w36 + w26;
        w26 = w17 * w49;
        w36 = w36 + w26;
        w26 = w25 * w38;
        w36 = w36 + w26;
        w26 = w21 * w18;
        w36 = w36 + w26;
        w36 = w1 * w36;
        out2[1 * QC_DP5_BLOCK + l] = w36;
        w36 = w12 * w8;
        w26 = w35 * w32;
        w36 = w36 + w26;
        w26 = w15 * w41;
        w36 = w36 + w26;
        w26 = w17 * w48;
        w36 = w36 + w26;
        w26 = w25 * w40;
        w36 = w36 + w26;
        w26 = w21 * w34;
        w36 = w36 + w26;
        w36 = w1 * w36;
        out2[2 * QC_DP5_BLOCK + l] = w36;
        w12 = w12 * w19;
        w35 = w35 * w43;
        w12 = w12 + w35;
        w15 = w15 * w50;
        w12 = w12 + w15;
        w17 = w17 * w37;
        w12 = w12 + w17;
        w25 = w25 * w10;
        w12 = w12 + w25;
        w21 = w21 * w16;
        w12 = w12 + w21;
        w12 = w1 * w12;
        out2[3 * QC_DP5_BLOCK + l] = w12;
        w12 = -1.1270175653862835;
        w3 = w12 * w3;
        w21 = 2.675424484351598;
        w9 = w21 * w9;
        w3 = w3 + w9;
        w9 = -5.685526961588504;
        w23 = w9 * w23;
        w3 = w3 + w23;
        w23 = 3.5219323679207912;
        w39 = w23 * w39;
        w3 = w3 + w39;
        w39 = -1.7672812570757455;
        w31 = w39 * w31;
        w3 = w3 + w31;
        w31 = 2.382468931778144;
        w6 = w31 * w6;
        w3 = w3 + w6;
        w3 = w1 * w3;
        out3[0 * QC_DP5_BLOCK + l] = w3;
        w13 = w12 * w13;
        w33 = w21 * w33;
        w13 = w13 + w33;
        w42 = w9 * w42;
        w13 = w13 + w42;
        w49 = w23 * w49;
        w13 = w13 + w49;
        w38 = w39 * w38;
        w13 = w13 + w38;
        w18 = w31 * w18;
        w13 = w13 + w18;
        w13 = w1 * w13;
        out3[1 * QC_DP5_BLOCK + l] = w13;
        w8 = w12 * w8;
        w32 = w21 * w32;
        w8 = w8 + w32;
        w41 = w9 * w41;
        w8 = w8 + w41;
        w48 = w23 * w48;
        w8 = w8 + w48;
        w40 = w39 * w40;
        w8 = w8 + w40;
        w34 = w31 * w34;
        w8 = w8 + w34;
        w8 = w1 * w8;
        out3[2 * QC_DP5_BLOCK + l] = w8;
        w12 = w12 * w19;
        w21 = w21 * w43;
        w12 = w12 + w21;
        w9 = w9 * w50;
        w12 = w12 + w9;
        w23 = w23 * w37;
        w12 = w12 + w23;
        w39 = w39 * w10;
        w12 = w12 + w39;
        w31 = w31 * w16;
        w12 = w12 + w31;
        w1 = w1 * w12;
        out3[3 * QC_DP5_BLOCK + l] = w1;
    }
}

/* One attempt of the QC_DP5_BLOCK lanes rows[] of model groundhook with the blocked
 * stages (their arrays lane-interleaved), then each lane's controller.
 * Returns the number of lanes with an event. */
QC_DP5_CLONES static int64_t groundhook_block_step(qc_dp5_lanes *s, const int64_t *rows) {
    enum { W = QC_DP5_BLOCK, N = 4, S = 7 };
    double y[N * W], k1[N * W], h[W], u[(S - 1) * W], p[7 * W], q[2 * W];
    double y_new[N * W], k[(S - 1) * N * W], err[N * W], d5[N * W], d5_l[N];
    double norm[W], fac11[W], facold[W], facold_beta[W], hnew;
    int64_t i, events = 0;
    int l, j;
    for (l = 0; l < W; ++l) {
        i = rows[l];
        h[l] = s->h[i];
        for (j = 0; j < N; ++j) {
            y[j * W + l] = s->y[i * N + j];
            k1[j * W + l] = s->k[i * S * N + j];
        }
        road_stages(s, i, h[l], u + l, W);
        for (j = 0; j < 7; ++j) p[j * W + l] = s->p[i * 7 + j];
        q[0 * W + l] = 1.0 / p[0 * W + l];
        q[1 * W + l] = 1.0 / p[1 * W + l];
    }
    groundhook_dp5_stages_block(y, k1, h, u, p, q, y_new, k, err, d5);
    /* the error estimates and the controller's powers over the block (as error_norm) */
    for (l = 0; l < W; ++l) norm[l] = 0.0;
    for (j = 0; j < N; ++j) {
        for (l = 0; l < W; ++l) {
            double sk = s->atol + s->rtol * max2(fabs(y[j * W + l]), fabs(y_new[j * W + l]));
            double ei = err[j * W + l] / sk;
            norm[l] += ei * ei;
        }
    }
    for (l = 0; l < W; ++l) norm[l] = sqrt(norm[l] / (double)N);
    for (l = 0; l < W; ++l) facold[l] = s->facold[rows[l]];
    for (l = 0; l < W; ++l) {  /* controller_pow: vectorised, then the rare others */
        fac11[l] = qc_pow(norm[l], EXPO1);
        facold_beta[l] = qc_pow(facold[l], BETA);
    }
    for (l = 0; l < W; ++l) {
        if (!pow_applies(norm[l])) fac11[l] = pow(norm[l], EXPO1);
        if (!pow_applies(facold[l])) facold_beta[l] = pow(facold[l], BETA);
    }
    for (l = 0; l < W; ++l) {
        i = rows[l];
        /* the state and the last stage (the controller, the dense output and
         * FSAL need no other) */
        for (j = 0; j < N; ++j) {
            s->y_new[i * N + j] = y_new[j * W + l];
            s->k[i * S * N + (S - 1) * N + j] = k[((S - 2) * N + j) * W + l];
            d5_l[j] = d5[j * W + l];
        }
        if (decide_step(s, i, N, norm[l], fac11[l], facold_beta[l], d5_l, &hnew))
            accept_step(s, i, N, hnew, 1.0, 0);
        events += pending(s, i);
    }
    return events;
}

/* One attempted step of every active lane of model groundhook: whole
 * blocks of lanes with the blocked stages, the rest lane by lane (the same
 * arithmetic). Returns the number of lanes with an event. */
int64_t groundhook_dp5_step(qc_dp5_lanes *s) {
    int64_t i, events = 0;
    int64_t rows[QC_DP5_BLOCK];
    int n_rows = 0, r;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        rows[n_rows++] = i;
        if (n_rows == QC_DP5_BLOCK) {
            events += groundhook_block_step(s, rows);
            n_rows = 0;
        }
    }
    for (r = 0; r < n_rows; ++r) events += groundhook_lane_step(s, rows[r]);
    return events;
}

/* One attempt of lane i of model hybrid (p has 9 columns): the road at the
 * stage times, then the stages, error terms and dense-output row in one
 * CasADi function. Returns 1 when the lane has an event. */
static int hybrid_lane_step(qc_dp5_lanes *s, int64_t i) {
    const casadi_real *arg[hybrid_dp5_stages_SZ_ARG + 1] = {0};
    casadi_real *res[hybrid_dp5_stages_SZ_RES + 1] = {0};
    casadi_int iw[hybrid_dp5_stages_SZ_IW + 1];
    casadi_real w[hybrid_dp5_stages_SZ_W + 1];
    double u[6], h = s->h[i], err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p = s->p + i * 9;
    road_stages(s, i, h, u, 1);
    q[0] = 1.0 / p[0];
    q[1] = 1.0 / p[1];
    arg[0] = s->y + i * 4;
    arg[1] = s->k + i * 28;
    arg[2] = &h;
    arg[3] = u;
    arg[4] = p;
    arg[5] = q;
    res[0] = s->y_new + i * 4;
    res[1] = s->k + i * 28 + 4;
    res[2] = err_terms;
    res[3] = d5_terms;
    hybrid_dp5_stages(arg, res, iw, w, 0);
    finish_step(s, i, 4, err_terms, d5_terms);
    return pending(s, i);
}

/* hybrid_dp5_stages over a block of QC_DP5_BLOCK lanes (derive/blocks.py). */
QC_DP5_CLONES static void hybrid_dp5_stages_block(const double *restrict in0, const double *restrict in1, const double *restrict in2, const double *restrict in3, const double *restrict in4, const double *restrict in5, double *restrict out0, double *restrict out1, double *restrict out2, double *restrict out3) {
    int l;
    for (l = 0; l < QC_DP5_BLOCK; ++l) {
        double w0, w1, w2, w3, w4, w5, w6, w7, w8, w9, w10, w11;
        double w12, w13, w14, w15, w16, w17, w18, w19, w20, w21, w22, w23;
        double w24, w25, w26, w27, w28, w29, w30, w31, w32, w33, w34, w35;
        double w36, w37, w38, w39, w40, w41, w42, w43, w44, w45, w46, w47;
        double w48, w49, w50, w51, w52, w53, w54, w55, w56, w57, w58;
        w0 = in0[0 * QC_DP5_BLOCK + l];
        w1 = in2[0 * QC_DP5_BLOCK + l];
        w2 = 0.09114583333333333;
        w3 = in1[0 * QC_DP5_BLOCK + l];
        w4 = w2 * w3;
        w5 = 0.44923629829290207;
        w6 = in0[2 * QC_DP5_BLOCK + l];
        w7 = 0.075;
        w8 = in1[2 * QC_DP5_BLOCK + l];
        w9 = w7 * w8;
        w10 = 0.225;
        w11 = in0[1 * QC_DP5_BLOCK + l];
        w12 = 0.2;
        w13 = in1[1 * QC_DP5_BLOCK + l];
        w14 = w12 * w13;
        w14 = w1 * w14;
        w14 = w11 + w14;
        w15 = in4[2 * QC_DP5_BLOCK + l];
        w16 = w14 * w15;
        w17 = in5[0 * QC_DP5_BLOCK + l];
        w16 = w16 * w17;
        w18 = in0[3 * QC_DP5_BLOCK + l];
        w19 = in1[3 * QC_DP5_BLOCK + l];
        w20 = w12 * w19;
        w20 = w1 * w20;
        w20 = w18 + w20;
        w21 = w12 * w8;
        w21 = w1 * w21;
        w21 = w6 + w21;
        w22 = w20 - w21;
        w22 = w17 * w22;
        w23 = w21 - w20;
        w24 = 0.0;
        w25 = w23 != w24;
        w26 = in4[5 * QC_DP5_BLOCK + l];
        w27 = in4[4 * QC_DP5_BLOCK + l];
        w28 = w21 * w20;
        w29 = w20 * w20;
        w28 = w28 - w29;
        w28 = w28 < w24;
        w29 = in4[7 * QC_DP5_BLOCK + l];
        w30 = in4[8 * QC_DP5_BLOCK + l];
        w31 = w29 * w30;
        w31 = w31 - w29;
        w32 = w31 * w20;
        w32 = -w32;
        w28 = w28 ? w32 : 0;
        w32 = w21 * w21;
        w33 = w21 * w20;
        w32 = w32 - w33;
        w32 = w24 < w32;
        w33 = in4[6 * QC_DP5_BLOCK + l];
        w34 = w33 * w30;
        w35 = w34 * w21;
        w35 = -w35;
        w32 = w32 ? w35 : 0;
        w28 = w28 + w32;
        w28 = w28 / w23;
        w28 = -w28;
        w28 = fmax(w27, w28);
        w28 = fmin(w26, w28);
        w28 = w25 ? w28 : 0;
        w25 = !w25;
        w25 = w25 ? w27 : 0;
        w28 = w28 + w25;
        w22 = w22 * w28;
        w16 = w16 + w22;
        w12 = w12 * w3;
        w12 = w1 * w12;
        w12 = w0 + w12;
        w22 = w12 * w15;
        w22 = w22 * w17;
        w16 = w16 - w22;
        w22 = w10 * w16;
        w9 = w9 + w22;
        w9 = w1 * w9;
        w9 = w6 + w9;
        w22 = w5 * w9;
        w4 = w4 + w22;
        w22 = 0.6510416666666666;
        w28 = 0.9777777777777777;
        w25 = w28 * w8;
        w23 = -3.7333333333333334;
        w32 = w23 * w16;
        w25 = w25 + w32;
        w32 = 3.5555555555555554;
        w35 = w7 * w13;
        w36 = w10 * w20;
        w35 = w35 + w36;
        w35 = w1 * w35;
        w35 = w11 + w35;
        w36 = w35 * w15;
        w36 = w36 * w17;
        w37 = w7 * w19;
        w38 = in3[0 * QC_DP5_BLOCK + l];
        w39 = in4[3 * QC_DP5_BLOCK + l];
        w38 = w38 * w39;
        w40 = in5[1 * QC_DP5_BLOCK + l];
        w38 = w38 * w40;
        w12 = w12 * w15;
        w12 = w12 * w40;
        w38 = w38 + w12;
        w12 = w21 - w20;
        w41 = w40 * w12;
        w42 = w12 != w24;
        w43 = w21 * w20;
        w44 = w20 * w20;
        w43 = w43 - w44;
        w43 = w43 < w24;
        w44 = w29 * w30;
        w44 = w44 - w29;
        w29 = w44 * w20;
        w29 = -w29;
        w43 = w43 ? w29 : 0;
        w29 = w21 * w21;
        w45 = w21 * w20;
        w29 = w29 - w45;
        w29 = w24 < w29;
        w33 = w33 * w30;
        w30 = w33 * w21;
        w30 = -w30;
        w29 = w29 ? w30 : 0;
        w43 = w43 + w29;
        w43 = w43 / w12;
        w43 = -w43;
        w43 = fmax(w27, w43);
        w43 = fmin(w26, w43);
        w43 = w42 ? w43 : 0;
        w42 = !w42;
        w42 = w42 ? w27 : 0;
        w43 = w43 + w42;
        w41 = w41 * w43;
        w38 = w38 + w41;
        w41 = w14 * w15;
        w41 = w41 * w40;
        w38 = w38 - w41;
        w14 = w14 * w39;
        w14 = w14 * w40;
        w38 = w38 - w14;
        w14 = w10 * w38;
        w37 = w37 + w14;
        w37 = w1 * w37;
        w37 = w18 + w37;
        w14 = w37 - w9;
        w14 = w17 * w14;
        w41 = w9 - w37;
        w43 = w41 != w24;
        w42 = w9 * w37;
        w12 = w37 * w37;
        w42 = w42 - w12;
        w42 = w42 < w24;
        w12 = w31 * w37;
        w12 = -w12;
        w42 = w42 ? w12 : 0;
        w12 = w9 * w9;
        w29 = w9 * w37;
        w12 = w12 - w29;
        w12 = w24 < w12;
        w29 = w34 * w9;
        w29 = -w29;
        w12 = w12 ? w29 : 0;
        w42 = w42 + w12;
        w42 = w42 / w41;
        w42 = -w42;
        w42 = fmax(w27, w42);
        w42 = fmin(w26, w42);
        w42 = w43 ? w42 : 0;
        w43 = !w43;
        w43 = w43 ? w27 : 0;
        w42 = w42 + w43;
        w14 = w14 * w42;
        w36 = w36 + w14;
        w7 = w7 * w3;
        w10 = w10 * w21;
        w7 = w7 + w10;
        w7 = w1 * w7;
        w7 = w0 + w7;
        w10 = w7 * w15;
        w10 = w10 * w17;
        w36 = w36 - w10;
        w10 = w32 * w36;
        w25 = w25 + w10;
        w25 = w1 * w25;
        w25 = w6 + w25;
        w10 = w22 * w25;
        w4 = w4 + w10;
        w10 = -0.322376179245283;
        w14 = 2.9525986892242035;
        w42 = w14 * w8;
        w43 = -11.595793324188385;
        w41 = w43 * w16;
        w42 = w42 + w41;
        w41 = 9.822892851699436;
        w12 = w41 * w36;
        w42 = w42 + w12;
        w12 = -0.2908093278463649;
        w29 = w28 * w13;
        w30 = w23 * w20;
        w29 = w29 + w30;
        w30 = w32 * w37;
        w29 = w29 + w30;
        w29 = w1 * w29;
        w29 = w11 + w29;
        w30 = w29 * w15;
        w30 = w30 * w17;
        w45 = w28 * w19;
        w46 = w23 * w38;
        w45 = w45 + w46;
        w46 = in3[1 * QC_DP5_BLOCK + l];
        w46 = w46 * w39;
        w46 = w46 * w40;
        w7 = w7 * w15;
        w7 = w7 * w40;
        w46 = w46 + w7;
        w7 = w9 - w37;
        w47 = w40 * w7;
        w48 = w7 != w24;
        w49 = w9 * w37;
        w50 = w37 * w37;
        w49 = w49 - w50;
        w49 = w49 < w24;
        w50 = w44 * w37;
        w50 = -w50;
        w49 = w49 ? w50 : 0;
        w50 = w9 * w9;
        w51 = w9 * w37;
        w50 = w50 - w51;
        w50 = w24 < w50;
        w51 = w33 * w9;
        w51 = -w51;
        w50 = w50 ? w51 : 0;
        w49 = w49 + w50;
        w49 = w49 / w7;
        w49 = -w49;
        w49 = fmax(w27, w49);
        w49 = fmin(w26, w49);
        w49 = w48 ? w49 : 0;
        w48 = !w48;
        w48 = w48 ? w27 : 0;
        w49 = w49 + w48;
        w47 = w47 * w49;
        w46 = w46 + w47;
        w47 = w35 * w15;
        w47 = w47 * w40;
        w46 = w46 - w47;
        w35 = w35 * w39;
        w35 = w35 * w40;
        w46 = w46 - w35;
        w35 = w32 * w46;
        w45 = w45 + w35;
        w45 = w1 * w45;
        w45 = w18 + w45;
        w35 = w45 - w25;
        w35 = w17 * w35;
        w47 = w25 - w45;
        w49 = w47 != w24;
        w48 = w25 * w45;
        w7 = w45 * w45;
        w48 = w48 - w7;
        w48 = w48 < w24;
        w7 = w31 * w45;
        w7 = -w7;
        w48 = w48 ? w7 : 0;
        w7 = w25 * w25;
        w50 = w25 * w45;
        w7 = w7 - w50;
        w7 = w24 < w7;
        w50 = w34 * w25;
        w50 = -w50;
        w7 = w7 ? w50 : 0;
        w48 = w48 + w7;
        w48 = w48 / w47;
        w48 = -w48;
        w48 = fmax(w27, w48);
        w48 = fmin(w26, w48);
        w48 = w49 ? w48 : 0;
        w49 = !w49;
        w49 = w49 ? w27 : 0;
        w48 = w48 + w49;
        w35 = w35 * w48;
        w30 = w30 + w35;
        w28 = w28 * w3;
        w23 = w23 * w21;
        w28 = w28 + w23;
        w32 = w32 * w9;
        w28 = w28 + w32;
        w28 = w1 * w28;
        w28 = w0 + w28;
        w32 = w28 * w15;
        w32 = w32 * w17;
        w30 = w30 - w32;
        w32 = w12 * w30;
        w42 = w42 + w32;
        w42 = w1 * w42;
        w42 = w6 + w42;
        w32 = w10 * w42;
        w4 = w4 + w32;
        w32 = 0.13095238095238096;
        w23 = 2.8462752525252526;
        w35 = w23 * w8;
        w48 = -10.757575757575758;
        w49 = w48 * w16;
        w35 = w35 + w49;
        w49 = 8.906422717743473;
        w47 = w49 * w36;
        w35 = w35 + w47;
        w47 = 0.2784090909090909;
        w7 = w47 * w30;
        w35 = w35 + w7;
        w7 = -0.2735313036020583;
        w50 = w14 * w13;
        w51 = w43 * w20;
        w50 = w50 + w51;
        w51 = w41 * w37;
        w50 = w50 + w51;
        w51 = w12 * w45;
        w50 = w50 + w51;
        w50 = w1 * w50;
        w50 = w11 + w50;
        w51 = w50 * w15;
        w51 = w51 * w17;
        w52 = w14 * w19;
        w53 = w43 * w38;
        w52 = w52 + w53;
        w53 = w41 * w46;
        w52 = w52 + w53;
        w53 = in3[2 * QC_DP5_BLOCK + l];
        w53 = w53 * w39;
        w53 = w53 * w40;
        w28 = w28 * w15;
        w28 = w28 * w40;
        w53 = w53 + w28;
        w28 = w25 - w45;
        w54 = w40 * w28;
        w55 = w28 != w24;
        w56 = w25 * w45;
        w57 = w45 * w45;
        w56 = w56 - w57;
        w56 = w56 < w24;
        w57 = w44 * w45;
        w57 = -w57;
        w56 = w56 ? w57 : 0;
        w57 = w25 * w25;
        w58 = w25 * w45;
        w57 = w57 - w58;
        w57 = w24 < w57;
        w58 = w33 * w25;
        w58 = -w58;
        w57 = w57 ? w58 : 0;
        w56 = w56 + w57;
        w56 = w56 / w28;
        w56 = -w56;
        w56 = fmax(w27, w56);
        w56 = fmin(w26, w56);
        w56 = w55 ? w56 : 0;
        w55 = !w55;
        w55 = w55 ? w27 : 0;
        w56 = w56 + w55;
        w54 = w54 * w56;
        w53 = w53 + w54;
        w54 = w29 * w15;
        w54 = w54 * w40;
        w53 = w53 - w54;
        w29 = w29 * w39;
        w29 = w29 * w40;
        w53 = w53 - w29;
        w29 = w12 * w53;
        w52 = w52 + w29;
        w52 = w1 * w52;
        w52 = w18 + w52;
        w29 = w52 - w42;
        w29 = w17 * w29;
        w54 = w42 - w52;
        w56 = w54 != w24;
        w55 = w42 * w52;
        w28 = w52 * w52;
        w55 = w55 - w28;
        w55 = w55 < w24;
        w28 = w31 * w52;
        w28 = -w28;
        w55 = w55 ? w28 : 0;
        w28 = w42 * w42;
        w57 = w42 * w52;
        w28 = w28 - w57;
        w28 = w24 < w28;
        w57 = w34 * w42;
        w57 = -w57;
        w28 = w28 ? w57 : 0;
        w55 = w55 + w28;
        w55 = w55 / w54;
        w55 = -w55;
        w55 = fmax(w27, w55);
        w55 = fmin(w26, w55);
        w55 = w56 ? w55 : 0;
        w56 = !w56;
        w56 = w56 ? w27 : 0;
        w55 = w55 + w56;
        w29 = w29 * w55;
        w51 = w51 + w29;
        w14 = w14 * w3;
        w43 = w43 * w21;
        w14 = w14 + w43;
        w41 = w41 * w9;
        w14 = w14 + w41;
        w12 = w12 * w25;
        w14 = w14 + w12;
        w14 = w1 * w14;
        w14 = w0 + w14;
        w12 = w14 * w15;
        w12 = w12 * w17;
        w51 = w51 - w12;
        w12 = w7 * w51;
        w35 = w35 + w12;
        w35 = w1 * w35;
        w35 = w6 + w35;
        w12 = w32 * w35;
        w4 = w4 + w12;
        w4 = w1 * w4;
        w4 = w0 + w4;
        out0[0 * QC_DP5_BLOCK + l] = w4;
        w12 = w2 * w13;
        w41 = w5 * w37;
        w12 = w12 + w41;
        w41 = w22 * w45;
        w12 = w12 + w41;
        w41 = w10 * w52;
        w12 = w12 + w41;
        w41 = w23 * w19;
        w43 = w48 * w38;
        w41 = w41 + w43;
        w43 = w49 * w46;
        w41 = w41 + w43;
        w43 = w47 * w53;
        w41 = w41 + w43;
        w43 = in3[3 * QC_DP5_BLOCK + l];
        w43 = w43 * w39;
        w43 = w43 * w40;
        w14 = w14 * w15;
        w14 = w14 * w40;
        w43 = w43 + w14;
        w14 = w42 - w52;
        w29 = w40 * w14;
        w55 = w14 != w24;
        w56 = w42 * w52;
        w54 = w52 * w52;
        w56 = w56 - w54;
        w56 = w56 < w24;
        w54 = w44 * w52;
        w54 = -w54;
        w56 = w56 ? w54 : 0;
        w54 = w42 * w42;
        w28 = w42 * w52;
        w54 = w54 - w28;
        w54 = w24 < w54;
        w28 = w33 * w42;
        w28 = -w28;
        w54 = w54 ? w28 : 0;
        w56 = w56 + w54;
        w56 = w56 / w14;
        w56 = -w56;
        w56 = fmax(w27, w56);
        w56 = fmin(w26, w56);
        w56 = w55 ? w56 : 0;
        w55 = !w55;
        w55 = w55 ? w27 : 0;
        w56 = w56 + w55;
        w29 = w29 * w56;
        w43 = w43 + w29;
        w29 = w50 * w15;
        w29 = w29 * w40;
        w43 = w43 - w29;
        w50 = w50 * w39;
        w50 = w50 * w40;
        w43 = w43 - w50;
        w50 = w7 * w43;
        w41 = w41 + w50;
        w41 = w1 * w41;
        w41 = w18 + w41;
        w50 = w32 * w41;
        w12 = w12 + w50;
        w12 = w1 * w12;
        w12 = w11 + w12;
        out0[1 * QC_DP5_BLOCK + l] = w12;
        w50 = w2 * w8;
        w29 = w5 * w36;
        w50 = w50 + w29;
        w29 = w22 * w30;
        w50 = w50 + w29;
        w29 = w10 * w51;
        w50 = w50 + w29;
        w29 = w23 * w13;
        w56 = w48 * w20;
        w29 = w29 + w56;
        w56 = w49 * w37;
        w29 = w29 + w56;
        w56 = w47 * w45;
        w29 = w29 + w56;
        w56 = w7 * w52;
        w29 = w29 + w56;
        w29 = w1 * w29;
        w11 = w11 + w29;
        w29 = w11 * w15;
        w29 = w29 * w17;
        w56 = w41 - w35;
        w56 = w17 * w56;
        w55 = w35 - w41;
        w14 = w55 != w24;
        w54 = w35 * w41;
        w28 = w41 * w41;
        w54 = w54 - w28;
        w54 = w54 < w24;
        w28 = w31 * w41;
        w28 = -w28;
        w54 = w54 ? w28 : 0;
        w28 = w35 * w35;
        w57 = w35 * w41;
        w28 = w28 - w57;
        w28 = w24 < w28;
        w57 = w34 * w35;
        w57 = -w57;
        w28 = w28 ? w57 : 0;
        w54 = w54 + w28;
        w54 = w54 / w55;
        w54 = -w54;
        w54 = fmax(w27, w54);
        w54 = fmin(w26, w54);
        w54 = w14 ? w54 : 0;
        w14 = !w14;
        w14 = w14 ? w27 : 0;
        w54 = w54 + w14;
        w56 = w56 * w54;
        w29 = w29 + w56;
        w23 = w23 * w3;
        w48 = w48 * w21;
        w23 = w23 + w48;
        w49 = w49 * w9;
        w23 = w23 + w49;
        w47 = w47 * w25;
        w23 = w23 + w47;
        w7 = w7 * w42;
        w23 = w23 + w7;
        w23 = w1 * w23;
        w0 = w0 + w23;
        w23 = w0 * w15;
        w23 = w23 * w17;
        w29 = w29 - w23;
        w23 = w32 * w29;
        w50 = w50 + w23;
        w50 = w1 * w50;
        w6 = w6 + w50;
        out0[2 * QC_DP5_BLOCK + l] = w6;
        w2 = w2 * w19;
        w5 = w5 * w46;
        w2 = w2 + w5;
        w22 = w22 * w53;
        w2 = w2 + w22;
        w10 = w10 * w43;
        w2 = w2 + w10;
        w10 = in3[4 * QC_DP5_BLOCK + l];
        w10 = w10 * w39;
        w10 = w10 * w40;
        w0 = w0 * w15;
        w0 = w0 * w40;
        w10 = w10 + w0;
        w0 = w35 - w41;
        w22 = w40 * w0;
        w5 = w0 != w24;
        w50 = w35 * w41;
        w23 = w41 * w41;
        w50 = w50 - w23;
        w50 = w50 < w24;
        w23 = w44 * w41;
        w23 = -w23;
        w50 = w50 ? w23 : 0;
        w23 = w35 * w35;
        w7 = w35 * w41;
        w23 = w23 - w7;
        w23 = w24 < w23;
        w7 = w33 * w35;
        w7 = -w7;
        w23 = w23 ? w7 : 0;
        w50 = w50 + w23;
        w50 = w50 / w0;
        w50 = -w50;
        w50 = fmax(w27, w50);
        w50 = fmin(w26, w50);
        w50 = w5 ? w50 : 0;
        w5 = !w5;
        w5 = w5 ? w27 : 0;
        w50 = w50 + w5;
        w22 = w22 * w50;
        w10 = w10 + w22;
        w22 = w11 * w15;
        w22 = w22 * w40;
        w10 = w10 - w22;
        w11 = w11 * w39;
        w11 = w11 * w40;
        w10 = w10 - w11;
        w32 = w32 * w10;
        w2 = w2 + w32;
        w2 = w1 * w2;
        w18 = w18 + w2;
        out0[3 * QC_DP5_BLOCK + l] = w18;
        out1[0 * QC_DP5_BLOCK + l] = w21;
        out1[1 * QC_DP5_BLOCK + l] = w20;
        out1[2 * QC_DP5_BLOCK + l] = w16;
        out1[3 * QC_DP5_BLOCK + l] = w38;
        out1[4 * QC_DP5_BLOCK + l] = w9;
        out1[5 * QC_DP5_BLOCK + l] = w37;
        out1[6 * QC_DP5_BLOCK + l] = w36;
        out1[7 * QC_DP5_BLOCK + l] = w46;
        out1[8 * QC_DP5_BLOCK + l] = w25;
        out1[9 * QC_DP5_BLOCK + l] = w45;
        out1[10 * QC_DP5_BLOCK + l] = w30;
        out1[11 * QC_DP5_BLOCK + l] = w53;
        out1[12 * QC_DP5_BLOCK + l] = w42;
        out1[13 * QC_DP5_BLOCK + l] = w52;
        out1[14 * QC_DP5_BLOCK + l] = w51;
        out1[15 * QC_DP5_BLOCK + l] = w43;
        out1[16 * QC_DP5_BLOCK + l] = w35;
        out1[17 * QC_DP5_BLOCK + l] = w41;
        out1[18 * QC_DP5_BLOCK + l] = w29;
        out1[19 * QC_DP5_BLOCK + l] = w10;
        out1[20 * QC_DP5_BLOCK + l] = w6;
        out1[21 * QC_DP5_BLOCK + l] = w18;
        w38 = w12 * w15;
        w38 = w38 * w17;
        w16 = w18 - w6;
        w16 = w17 * w16;
        w20 = w6 - w18;
        w21 = w20 != w24;
        w2 = w6 * w18;
        w32 = w18 * w18;
        w2 = w2 - w32;
        w2 = w2 < w24;
        w31 = w31 * w18;
        w31 = -w31;
        w2 = w2 ? w31 : 0;
        w31 = w6 * w6;
        w32 = w6 * w18;
        w31 = w31 - w32;
        w31 = w24 < w31;
        w34 = w34 * w6;
        w34 = -w34;
        w31 = w31 ? w34 : 0;
        w2 = w2 + w31;
        w2 = w2 / w20;
        w2 = -w2;
        w2 = fmax(w27, w2);
        w2 = fmin(w26, w2);
        w2 = w21 ? w2 : 0;
        w21 = !w21;
        w21 = w21 ? w27 : 0;
        w2 = w2 + w21;
        w16 = w16 * w2;
        w38 = w38 + w16;
        w16 = w4 * w15;
        w16 = w16 * w17;
        w38 = w38 - w16;
        out1[22 * QC_DP5_BLOCK + l] = w38;
        w16 = in3[5 * QC_DP5_BLOCK + l];
        w16 = w16 * w39;
        w16 = w16 * w40;
        w4 = w4 * w15;
        w4 = w4 * w40;
        w16 = w16 + w4;
        w4 = w6 - w18;
        w17 = w40 * w4;
        w2 = w4 != w24;
        w21 = w6 * w18;
        w20 = w18 * w18;
        w21 = w21 - w20;
        w21 = w21 < w24;
        w44 = w44 * w18;
        w44 = -w44;
        w21 = w21 ? w44 : 0;
        w44 = w6 * w6;
        w20 = w6 * w18;
        w44 = w44 - w20;
        w24 = w24 < w44;
        w33 = w33 * w6;
        w33 = -w33;
        w24 = w24 ? w33 : 0;
        w21 = w21 + w24;
        w21 = w21 / w4;
        w21 = -w21;
        w21 = fmax(w27, w21);
        w26 = fmin(w26, w21);
        w26 = w2 ? w26 : 0;
        w2 = !w2;
        w2 = w2 ? w27 : 0;
        w26 = w26 + w2;
        w17 = w17 * w26;
        w16 = w16 + w17;
        w15 = w12 * w15;
        w15 = w15 * w40;
        w16 = w16 - w15;
        w12 = w12 * w39;
        w12 = w12 * w40;
        w16 = w16 - w12;
        out1[23 * QC_DP5_BLOCK + l] = w16;
        w12 = 0.0012326388888888888;
        w40 = w12 * w3;
        w39 = -0.0042527702905061394;
        w15 = w39 * w9;
        w40 = w40 + w15;
        w15 = 0.03697916666666667;
        w17 = w15 * w25;
        w40 = w40 + w17;
        w17 = -0.05086379716981132;
        w26 = w17 * w42;
        w40 = w40 + w26;
        w26 = 0.0419047619047619;
        w2 = w26 * w35;
        w40 = w40 + w2;
        w2 = -0.025;
        w27 = w2 * w6;
        w40 = w40 + w27;
        w40 = w1 * w40;
        out2[0 * QC_DP5_BLOCK + l] = w40;
        w40 = w12 * w13;
        w27 = w39 * w37;
        w40 = w40 + w27;
        w27 = w15 * w45;
        w40 = w40 + w27;
        w27 = w17 * w52;
        w40 = w40 + w27;
        w27 = w26 * w41;
        w40 = w40 + w27;
        w27 = w2 * w18;
        w40 = w40 + w27;
        w40 = w1 * w40;
        out2[1 * QC_DP5_BLOCK + l] = w40;
        w40 = w12 * w8;
        w27 = w39 * w36;
        w40 = w40 + w27;
        w27 = w15 * w30;
        w40 = w40 + w27;
        w27 = w17 * w51;
        w40 = w40 + w27;
        w27 = w26 * w29;
        w40 = w40 + w27;
        w27 = w2 * w38;
        w40 = w40 + w27;
        w40 = w1 * w40;
        out2[2 * QC_DP5_BLOCK + l] = w40;
        w12 = w12 * w19;
        w39 = w39 * w46;
        w12 = w12 + w39;
        w15 = w15 * w53;
        w12 = w12 + w15;
        w17 = w17 * w43;
        w12 = w12 + w17;
        w26 = w26 * w10;
        w12 = w12 + w26;
        w2 = w2 * w16;
        w12 = w12 + w2;
        w12 = w1 * w12;
        out2[3 * QC_DP5_BLOCK + l] = w12;
        w12 = -1.1270175653862835;
        w3 = w12 * w3;
        w2 = 2.675424484351598;
        w9 = w2 * w9;
        w3 = w3 + w9;
        w9 = -5.685526961588504;
        w25 = w9 * w25;
        w3 = w3 + w25;
        w25 = 3.5219323679207912;
        w42 = w25 * w42;
        w3 = w3 + w42;
        w42 = -1.7672812570757455;
        w35 = w42 * w35;
        w3 = w3 + w35;
        w35 = 2.382468931778144;
        w6 = w35 * w6;
        w3 = w3 + w6;
        w3 = w1 * w3;
        out3[0 * QC_DP5_BLOCK + l] = w3;
        w13 = w12 * w13;
        w37 = w2 * w37;
        w13 = w13 + w37;
        w45 = w9 * w45;
        w13 = w13 + w45;
        w52 = w25 * w52;
        w13 = w13 + w52;
        w41 = w42 * w41;
        w13 = w13 + w41;
        w18 = w35 * w18;
        w13 = w13 + w18;
        w13 = w1 * w13;
        out3[1 * QC_DP5_BLOCK + l] = w13;
        w8 = w12 * w8;
        w36 = w2 * w36;
        w8 = w8 + w36;
        w30 = w9 * w30;
        w8 = w8 + w30;
        w51 = w25 * w51;
        w8 = w8 + w51;
        w29 = w42 * w29;
        w8 = w8 + w29;
        w38 = w35 * w38;
        w8 = w8 + w38;
        w8 = w1 * w8;
        out3[2 * QC_DP5_BLOCK + l] = w8;
        w12 = w12 * w19;
        w2 = w2 * w46;
        w12 = w12 + w2;
        w9 = w9 * w53;
        w12 = w12 + w9;
        w25 = w25 * w43;
        w12 = w12 + w25;
        w42 = w42 * w10;
        w12 = w12 + w42;
        w35 = w35 * w16;
        w12 = w12 + w35;
        w1 = w1 * w12;
        out3[3 * QC_DP5_BLOCK + l] = w1;
    }
}

/* One attempt of the QC_DP5_BLOCK lanes rows[] of model hybrid with the blocked
 * stages (their arrays lane-interleaved), then each lane's controller.
 * Returns the number of lanes with an event. */
QC_DP5_CLONES static int64_t hybrid_block_step(qc_dp5_lanes *s, const int64_t *rows) {
    enum { W = QC_DP5_BLOCK, N = 4, S = 7 };
    double y[N * W], k1[N * W], h[W], u[(S - 1) * W], p[9 * W], q[2 * W];
    double y_new[N * W], k[(S - 1) * N * W], err[N * W], d5[N * W], d5_l[N];
    double norm[W], fac11[W], facold[W], facold_beta[W], hnew;
    int64_t i, events = 0;
    int l, j;
    for (l = 0; l < W; ++l) {
        i = rows[l];
        h[l] = s->h[i];
        for (j = 0; j < N; ++j) {
            y[j * W + l] = s->y[i * N + j];
            k1[j * W + l] = s->k[i * S * N + j];
        }
        road_stages(s, i, h[l], u + l, W);
        for (j = 0; j < 9; ++j) p[j * W + l] = s->p[i * 9 + j];
        q[0 * W + l] = 1.0 / p[0 * W + l];
        q[1 * W + l] = 1.0 / p[1 * W + l];
    }
    hybrid_dp5_stages_block(y, k1, h, u, p, q, y_new, k, err, d5);
    /* the error estimates and the controller's powers over the block (as error_norm) */
    for (l = 0; l < W; ++l) norm[l] = 0.0;
    for (j = 0; j < N; ++j) {
        for (l = 0; l < W; ++l) {
            double sk = s->atol + s->rtol * max2(fabs(y[j * W + l]), fabs(y_new[j * W + l]));
            double ei = err[j * W + l] / sk;
            norm[l] += ei * ei;
        }
    }
    for (l = 0; l < W; ++l) norm[l] = sqrt(norm[l] / (double)N);
    for (l = 0; l < W; ++l) facold[l] = s->facold[rows[l]];
    for (l = 0; l < W; ++l) {  /* controller_pow: vectorised, then the rare others */
        fac11[l] = qc_pow(norm[l], EXPO1);
        facold_beta[l] = qc_pow(facold[l], BETA);
    }
    for (l = 0; l < W; ++l) {
        if (!pow_applies(norm[l])) fac11[l] = pow(norm[l], EXPO1);
        if (!pow_applies(facold[l])) facold_beta[l] = pow(facold[l], BETA);
    }
    for (l = 0; l < W; ++l) {
        i = rows[l];
        /* the state and the last stage (the controller, the dense output and
         * FSAL need no other) */
        for (j = 0; j < N; ++j) {
            s->y_new[i * N + j] = y_new[j * W + l];
            s->k[i * S * N + (S - 1) * N + j] = k[((S - 2) * N + j) * W + l];
            d5_l[j] = d5[j * W + l];
        }
        if (decide_step(s, i, N, norm[l], fac11[l], facold_beta[l], d5_l, &hnew))
            accept_step(s, i, N, hnew, 1.0, 0);
        events += pending(s, i);
    }
    return events;
}

/* One attempted step of every active lane of model hybrid: whole
 * blocks of lanes with the blocked stages, the rest lane by lane (the same
 * arithmetic). Returns the number of lanes with an event. */
int64_t hybrid_dp5_step(qc_dp5_lanes *s) {
    int64_t i, events = 0;
    int64_t rows[QC_DP5_BLOCK];
    int n_rows = 0, r;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        rows[n_rows++] = i;
        if (n_rows == QC_DP5_BLOCK) {
            events += hybrid_block_step(s, rows);
            n_rows = 0;
        }
    }
    for (r = 0; r < n_rows; ++r) events += hybrid_lane_step(s, rows[r]);
    return events;
}
