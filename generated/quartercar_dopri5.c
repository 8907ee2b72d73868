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

int64_t quartercar_dp5_lanes_size(void) { return (int64_t)sizeof(qc_dp5_lanes); }

/* min and max without libm calls (the operands are finite where they are used) */
static double min2(double a, double b) { return a < b ? a : b; }
static double max2(double a, double b) { return a > b ? a : b; }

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

/* max |p(theta)| over theta in (0, end]: the end point and the interior
 * critical points, bracketed on 8 sub-intervals and bisected to 2^-40 end. */
static double abs_max(const double q[5], double end) {
    double best = fabs(poly(q, end)), lo, hi, flo, mid, fmid;
    int j, it;
    /* |p'| >= |q1| - (2 |q2| + 3 |q3| end + 4 |q4| end^2) end > 0: p is monotonic */
    if (fabs(q[1]) > (2.0 * fabs(q[2]) + (3.0 * fabs(q[3]) + 4.0 * fabs(q[4]) * end) * end) * end)
        return max2(best, fabs(q[0]));
    for (j = 0; j < 8; ++j) {
        lo = j / 8.0 * end;
        hi = (j + 1) / 8.0 * end;
        flo = dpoly(q, lo);
        if (flo * dpoly(q, hi) > 0.0) continue;
        for (it = 0; it < 40; ++it) {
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

/* Error estimate and controller of lane i, once its seven stages k[i] and
 * y_new[i] are computed; n is the state dimension (a constant in the model
 * kernels, so that the compiler specialises the inlined copy). A rejected step
 * is done here (returns 0). An accepted one (returns 1) has its dense-output
 * coefficients and the next step *hnew; accept_step ends it. */
static inline int control_step(qc_dp5_lanes *s, int64_t i, const int64_t n,
                               const double *err_terms, const double *d5_terms, double *hnew) {
    double *y = s->y + i * n, *y_new = s->y_new + i * n, *k = s->k + i * 7 * n;
    double *dense = s->dense + i * 5 * n;
    const double h = s->h[i];
    double err = 0.0, sk, ei, fac11, fac;
    int64_t m, j;
    s->nstep[i] += 1;
    s->nfev[i] += 6;
    for (m = 0; m < n; ++m) {
        if (err_terms) {
            ei = err_terms[m];
        } else {
            ei = 0.0;
            for (j = 0; j < 7; ++j) ei += E[j] * k[j * n + m];
            ei = h * ei;
        }
        sk = s->atol + s->rtol * max2(fabs(y[m]), fabs(y_new[m]));
        ei = ei / sk;
        err += ei * ei;
    }
    err = sqrt(err / (double)n);
    if (!isfinite(err)) {
        s->event[i] = QC_DP5_NONFINITE;
        s->accepted[i] = 0;
        return 0;
    }
    fac11 = pow(err, EXPO1);
    fac = fac11 / pow(s->facold[i], BETA);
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

/* The end of the step lane i's control_step accepted: outputs over (t, t_new]
 * (theta in (0, end]: a step cut short at an event ends before 1), the state
 * y_new[i] at t_new becomes y[i], and k[i, 0] the last stage (FSAL) unless the
 * caller restarts the derivative (cut). */
static inline void accept_step(qc_dp5_lanes *s, int64_t i, const int64_t n, double hnew,
                               double end, int cut) {
    double *y = s->y + i * n, *y_new = s->y_new + i * n, *k = s->k + i * 7 * n;
    const double *dense = s->dense + i * 5 * n;
    const double h = s->h[i];
    const int last = (s->flags[i] & FLAG_LAST) && !cut;
    const double t_new = last ? s->t_stop[i] : (cut ? s->t[i] + end * h : s->t[i] + h);
    int64_t m, j, e;
    s->t_old[i] = s->t[i];
    s->h_old[i] = h;
    /* peaks of |w . y(t)| over the step; the search is skipped when the bound
     * sum |q_j| >= max |p| on [0, 1] shows the step cannot raise the peak */
    for (e = 0; e < s->n_peaks; ++e) {
        double r[5] = {0, 0, 0, 0, 0}, q[5], *peak = s->peaks + i * s->n_peaks + e;
        const double *w = s->peak_weights + e * n;
        for (j = 0; j < 5; ++j)
            for (m = 0; m < n; ++m) r[j] += w[m] * dense[j * n + m];
        power_basis(r, q);
        if (fabs(q[0]) + fabs(q[1]) + fabs(q[2]) + fabs(q[3]) + fabs(q[4]) > *peak)
            *peak = max2(*peak, abs_max(q, end));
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
/* Road displacement of lane i at time t: its current segment's constant plus cosines. */
static double road(const qc_dp5_lanes *s, int64_t i, double t) {
    const int64_t K = s->n_road_terms;
    double xr = s->road_offset[i];
    int64_t j;
    for (j = 0; j < K; ++j)
        xr += s->road_amp[i * K + j] * cos(s->road_omega[i * K + j] * t + s->road_phase[i * K + j]);
    return xr;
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
static double lowest_indicator(const qc_dp5_lanes *s, int64_t i, qc_indicators_fn indicators,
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
static double locate_event(const qc_dp5_lanes *s, int64_t i, qc_indicators_fn indicators,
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

/* One attempted step of every active lane of model passive (p has 5
 * columns): the road at the stage times, then the stages, error terms and
 * dense-output row in one CasADi function.
 * Returns the number of lanes with an event. */
int64_t passive_dp5_step(qc_dp5_lanes *s) {
    const casadi_real *arg[passive_dp5_stages_SZ_ARG + 1] = {0};
    casadi_real *res[passive_dp5_stages_SZ_RES + 1] = {0};
    casadi_int iw[passive_dp5_stages_SZ_IW + 1];
    casadi_real w[passive_dp5_stages_SZ_W + 1];
    double u[6], h, err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p;
    int64_t i, events = 0;
    int j;
    arg[2] = &h;
    arg[3] = u;
    arg[5] = q;
    res[2] = err_terms;
    res[3] = d5_terms;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        h = s->h[i];
        for (j = 1; j < 7; ++j) u[j - 1] = road(s, i, s->t[i] + C[j] * h);
        arg[0] = s->y + i * 4;
        arg[1] = s->k + i * 28;
        arg[4] = p = s->p + i * 5;
        q[0] = 1.0 / p[0];
        q[1] = 1.0 / p[1];
        res[0] = s->y_new + i * 4;
        res[1] = s->k + i * 28 + 4;
        passive_dp5_stages(arg, res, iw, w, 0);
        finish_step(s, i, 4, err_terms, d5_terms);
        events += pending(s, i);
    }
    return events;
}

/* One attempted step of every active lane of model skyhook (p has 6
 * columns): the road at the stage times, then the stages, error terms and
 * dense-output row in one CasADi function.
 * Returns the number of lanes with an event. */
int64_t skyhook_dp5_step(qc_dp5_lanes *s) {
    const casadi_real *arg[skyhook_dp5_stages_SZ_ARG + 1] = {0};
    casadi_real *res[skyhook_dp5_stages_SZ_RES + 1] = {0};
    casadi_int iw[skyhook_dp5_stages_SZ_IW + 1];
    casadi_real w[skyhook_dp5_stages_SZ_W + 1];
    double u[6], h, err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p;
    int64_t i, events = 0;
    int j;
    arg[2] = &h;
    arg[3] = u;
    arg[5] = q;
    res[2] = err_terms;
    res[3] = d5_terms;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        h = s->h[i];
        for (j = 1; j < 7; ++j) u[j - 1] = road(s, i, s->t[i] + C[j] * h);
        arg[0] = s->y + i * 4;
        arg[1] = s->k + i * 28;
        arg[4] = p = s->p + i * 6;
        q[0] = 1.0 / p[0];
        q[1] = 1.0 / p[1];
        res[0] = s->y_new + i * 4;
        res[1] = s->k + i * 28 + 4;
        skyhook_dp5_stages(arg, res, iw, w, 0);
        finish_step(s, i, 4, err_terms, d5_terms);
        events += pending(s, i);
    }
    return events;
}

/* One attempted step of every active lane of model skyhook_onoff (p has 6
 * columns): the road at the stage times, then the stages, error terms and
 * dense-output row in one CasADi function (of the lane's mode).
 * Returns the number of lanes with an event. */
int64_t skyhook_onoff_dp5_step(qc_dp5_lanes *s) {
    const casadi_real *arg[skyhook_onoff_dp5_stages_damper_SZ_ARG + skyhook_onoff_dp5_stages_sliding_SZ_ARG + 1] = {0};
    casadi_real *res[skyhook_onoff_dp5_stages_damper_SZ_RES + skyhook_onoff_dp5_stages_sliding_SZ_RES + 1] = {0};
    casadi_int iw[skyhook_onoff_dp5_stages_damper_SZ_IW + skyhook_onoff_dp5_stages_sliding_SZ_IW + 1];
    casadi_real w[skyhook_onoff_dp5_stages_damper_SZ_W + skyhook_onoff_dp5_stages_sliding_SZ_W + 1];
    double u[6], h, err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p;
    int64_t i, events = 0;
    int j;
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
        for (j = 1; j < 7; ++j) u[j - 1] = road(s, i, s->t[i] + C[j] * h);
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

/* One attempted step of every active lane of model skyhook_clipped (p has 7
 * columns): the road at the stage times, then the stages, error terms and
 * dense-output row in one CasADi function.
 * Returns the number of lanes with an event. */
int64_t skyhook_clipped_dp5_step(qc_dp5_lanes *s) {
    const casadi_real *arg[skyhook_clipped_dp5_stages_SZ_ARG + 1] = {0};
    casadi_real *res[skyhook_clipped_dp5_stages_SZ_RES + 1] = {0};
    casadi_int iw[skyhook_clipped_dp5_stages_SZ_IW + 1];
    casadi_real w[skyhook_clipped_dp5_stages_SZ_W + 1];
    double u[6], h, err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p;
    int64_t i, events = 0;
    int j;
    arg[2] = &h;
    arg[3] = u;
    arg[5] = q;
    res[2] = err_terms;
    res[3] = d5_terms;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        h = s->h[i];
        for (j = 1; j < 7; ++j) u[j - 1] = road(s, i, s->t[i] + C[j] * h);
        arg[0] = s->y + i * 4;
        arg[1] = s->k + i * 28;
        arg[4] = p = s->p + i * 7;
        q[0] = 1.0 / p[0];
        q[1] = 1.0 / p[1];
        res[0] = s->y_new + i * 4;
        res[1] = s->k + i * 28 + 4;
        skyhook_clipped_dp5_stages(arg, res, iw, w, 0);
        finish_step(s, i, 4, err_terms, d5_terms);
        events += pending(s, i);
    }
    return events;
}

/* One attempted step of every active lane of model groundhook (p has 7
 * columns): the road at the stage times, then the stages, error terms and
 * dense-output row in one CasADi function.
 * Returns the number of lanes with an event. */
int64_t groundhook_dp5_step(qc_dp5_lanes *s) {
    const casadi_real *arg[groundhook_dp5_stages_SZ_ARG + 1] = {0};
    casadi_real *res[groundhook_dp5_stages_SZ_RES + 1] = {0};
    casadi_int iw[groundhook_dp5_stages_SZ_IW + 1];
    casadi_real w[groundhook_dp5_stages_SZ_W + 1];
    double u[6], h, err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p;
    int64_t i, events = 0;
    int j;
    arg[2] = &h;
    arg[3] = u;
    arg[5] = q;
    res[2] = err_terms;
    res[3] = d5_terms;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        h = s->h[i];
        for (j = 1; j < 7; ++j) u[j - 1] = road(s, i, s->t[i] + C[j] * h);
        arg[0] = s->y + i * 4;
        arg[1] = s->k + i * 28;
        arg[4] = p = s->p + i * 7;
        q[0] = 1.0 / p[0];
        q[1] = 1.0 / p[1];
        res[0] = s->y_new + i * 4;
        res[1] = s->k + i * 28 + 4;
        groundhook_dp5_stages(arg, res, iw, w, 0);
        finish_step(s, i, 4, err_terms, d5_terms);
        events += pending(s, i);
    }
    return events;
}

/* One attempted step of every active lane of model hybrid (p has 9
 * columns): the road at the stage times, then the stages, error terms and
 * dense-output row in one CasADi function.
 * Returns the number of lanes with an event. */
int64_t hybrid_dp5_step(qc_dp5_lanes *s) {
    const casadi_real *arg[hybrid_dp5_stages_SZ_ARG + 1] = {0};
    casadi_real *res[hybrid_dp5_stages_SZ_RES + 1] = {0};
    casadi_int iw[hybrid_dp5_stages_SZ_IW + 1];
    casadi_real w[hybrid_dp5_stages_SZ_W + 1];
    double u[6], h, err_terms[4], d5_terms[4];
    double q[2];  /* 1 / Ms, 1 / Mu */
    const double *p;
    int64_t i, events = 0;
    int j;
    arg[2] = &h;
    arg[3] = u;
    arg[5] = q;
    res[2] = err_terms;
    res[3] = d5_terms;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        h = s->h[i];
        for (j = 1; j < 7; ++j) u[j - 1] = road(s, i, s->t[i] + C[j] * h);
        arg[0] = s->y + i * 4;
        arg[1] = s->k + i * 28;
        arg[4] = p = s->p + i * 9;
        q[0] = 1.0 / p[0];
        q[1] = 1.0 / p[1];
        res[0] = s->y_new + i * 4;
        res[1] = s->k + i * 28 + 4;
        hybrid_dp5_stages(arg, res, iw, w, 0);
        finish_step(s, i, 4, err_terms, d5_terms);
        events += pending(s, i);
    }
    return events;
}
