/* quartercar.h: the public header of the generated quarter-car models.
 *
 * Written by `make derive` (sympy 1.14.0, casadi 3.8.2); do not edit.
 * Include this one header and compile quartercar_casadi.c and
 * quartercar_wrappers.c with any C99 compiler; nothing else is needed.
 *
 * State  x = (xs, xu, vs, vu)  [m, m, m/s, m/s], upward positive.
 * Input  u = (xr,)             [m], road displacement under the tyre.
 * Arrays of lanes are contiguous and row-major: lane i of x starts at x + 4*i.
 */
#ifndef QUARTERCAR_H
#define QUARTERCAR_H

#include <stdint.h>

#include "quartercar_casadi.h"

#ifdef __cplusplus
extern "C" {
#endif

#define QUARTERCAR_N_STATES 4
#define QUARTERCAR_N_INPUTS 1
#define QUARTERCAR_N_OUTPUTS 5

/* Status codes of the *_eval and *_batch functions. */
#define QUARTERCAR_OK 0
#define QUARTERCAR_EVAL_FAILED 1  /* the CasADi function reported a failure */
#define QUARTERCAR_NONFINITE_X 2  /* x holds a NaN or an infinity */
#define QUARTERCAR_NONFINITE_U 3  /* u holds a NaN or an infinity */
#define QUARTERCAR_NONFINITE_P 4  /* p holds a NaN or an infinity */

/* Modes of the hybrid form of a switching law (the models with *_mode_eval):
 * below the switching surface s(x) = 0 (s <= 0), sliding on it, above it (s > 0). */
#define QUARTERCAR_MODE_UNKNOWN (-1)
#define QUARTERCAR_MODE_BELOW (0)
#define QUARTERCAR_MODE_SLIDING (1)
#define QUARTERCAR_MODE_ABOVE (2)
#define QUARTERCAR_N_INDICATORS 3

/* The manifest (models, names, units, orders, tool versions) as JSON. */
const char *quartercar_manifest(void);
/* ---- Dormand-Prince 5(4) lane kernels (quartercar_dopri5.c) ---- */

/* Lane events. */
#define QC_DP5_NONE (0)
#define QC_DP5_REACHED_STOP (1)
#define QC_DP5_STEP_TOO_SMALL (-1)
#define QC_DP5_MAX_STEPS (-2)
#define QC_DP5_NONFINITE (-3)
#define QC_DP5_RETIRED (2)
#define QC_DP5_FINISHED (3)

/* The state of L lanes integrated together; arrays are row-major. */
typedef struct {
    int64_t n_lanes;  /* number of active lanes L */
    int64_t n_states;  /* state dimension n */
    double rtol;  /* relative tolerance */
    double atol;  /* absolute tolerance */
    double hmax;  /* largest step magnitude */
    double direction;  /* +1 forward, -1 backward */
    int64_t max_steps;  /* largest number of attempted steps per lane */
    double t_end;  /* end of the integration interval: a lane that lands on it finishes */
    int64_t n_finished;  /* lanes that finished (event 3) so far; the caller collects them */
    double *t;  /* (L,) current time */
    double *h;  /* (L,) next step to attempt, signed */
    double *t_stop;  /* (L,) end of the current segment (next stop) */
    double *y;  /* (L, n) current state */
    double *k;  /* (L, 7, n) stages; k[:, 0] is f(t, y) (FSAL); blocked kernels write k[:, 6] only */
    double *y_new;  /* (L, n) fifth-order solution of the attempted step */
    double *facold;  /* (L,) controller memory FACOLD */
    int32_t *flags;  /* (L,) bit 0: last step rejected, bit 1: step lands on t_stop */
    int32_t *event;  /* (L,) 0 none, 1 reached t_stop, <0 failure, 2 retired, 3 finished (both skipped) */
    int32_t *accepted;  /* (L,) out: 1 when the last attempt was accepted */
    double *t_old;  /* (L,) out: start of the last accepted step */
    double *h_old;  /* (L,) out: length of the last accepted step */
    double *dense;  /* (L, 5, n) out: CONTD5 coefficients of the last accepted step */
    int64_t *nstep;  /* (L,) attempted steps */
    int64_t *naccept;  /* (L,) accepted steps */
    int64_t *nreject;  /* (L,) rejected steps after the first accepted one */
    int64_t *nfev;  /* (L,) right-hand-side evaluations, Hairer's count */
    int32_t *mode;  /* (L,) mode of a switching model (MODES: 1 sliding); 0 for the others */
    int64_t *nslide;  /* (L,) times a lane entered a sliding motion */
    int64_t n_peaks;  /* number P of peak quantities */
    double *peak_weights;  /* (P, n) peak quantity k is |peak_weights[k] . y(t)| */
    double *peaks;  /* (L, P) running maxima over the dense output */
    int64_t n_eval;  /* number E of output times */
    double *t_eval;  /* (E,) output times, ordered in the direction of integration */
    int64_t *next_eval;  /* (L,) index of the next output time of each lane */
    int64_t *lane_id;  /* (L,) original index of each lane (row of y_eval) */
    double *y_eval;  /* (L_all, n, E) states at the output times */
    int32_t *mode_eval;  /* (L_all, E) the lane's mode at the output times */
    int64_t hist_capacity;  /* rows of hist (0: no history kept) */
    int64_t hist_count;  /* rows of hist written */
    double *hist;  /* (capacity, 4 + 6 n) accepted steps of lane 0: t, t_old, h, y, dense, mode */
    int64_t n_params;  /* model parameters per lane (generated models) */
    double *p;  /* (L, n_params) model parameters */
    double *road_knots;  /* (P,) road pieces (runner/roads/pieces.py): start of each piece in the road argument a */
    double *road_coef;  /* (P, 4) c0..c3 of each piece: c0 + c1 d + c2 d^2 + c3 d^3, d = a - knot */
    double *road_wave;  /* (P, 3) or NULL: amp, omega, phase of each piece's term amp cos(omega a + phase) */
    int64_t *road_lo;  /* (L,) first piece of the lane's current road segment */
    int64_t *road_hi;  /* (L,) last piece of the lane's current road segment */
    int64_t *road_piece;  /* (L,) the cursor: piece of the lane's last road evaluation */
    double *road_scale;  /* (L,) road argument a = scale t + shift (1 for time, a speed) */
    double *road_shift;  /* (L,) [s or m] */
    double *road_period;  /* (L,) the road repeats after this much of a (0: it does not) */
    double *road_level;  /* (L,) subtracted from the piece's value: xr [m] */
} qc_dp5_lanes;

/* sizeof(qc_dp5_lanes), for callers that mirror the struct (Python's ctypes). */
int64_t quartercar_dp5_lanes_size(void);
/* The checks before a step (max steps, step too small, landing on t_stop)
 * for every lane without an event; returns the number of lanes with an event
 * to handle (retired lanes are skipped by every function here). */
int64_t quartercar_dp5_prepare(qc_dp5_lanes *s);
/* Error, controller, acceptance and outputs of every lane whose stages k and
 * y_new the caller computed; returns the number of lanes with an event. */
int64_t quartercar_dp5_finish(qc_dp5_lanes *s);

/* Model passive: passive suspension: spring and damper between the masses (paper eqs. 1-2).
 * p = (Ms, Mu, Ks, Cs, Kt), 5 values. */
#define PASSIVE_N_PARAMS 5
/* xdot[4] = f(x[4], u[1], p). All return QUARTERCAR_OK (0) on success. */
int passive_rhs_eval(const double *x, const double *u, const double *p, double *xdot);
/* y[5] = (body_acc, deflection, tire_deflection, damper_force, tire_force). */
int passive_outputs_eval(const double *x, const double *u, const double *p, double *y);
/* jac[16] = d xdot / d x, row-major: jac[4*i + j] = d xdot_i / d x_j. */
int passive_jac_eval(const double *x, const double *u, const double *p, double *jac);
/* The same over n lanes (stopping at the first lane that fails): x (n, 4), u (n, 1), p (n, 5) -> (n, 4), (n, 5), (n, 16). */
int passive_rhs_batch(int64_t n, const double *x, const double *u, const double *p, double *xdot);
int passive_outputs_batch(int64_t n, const double *x, const double *u, const double *p, double *y);
int passive_jac_batch(int64_t n, const double *x, const double *u, const double *p, double *jac);
/* One Dormand-Prince attempt of every lane of the struct (its p and road). */
int64_t passive_dp5_step(qc_dp5_lanes *s);

/* Model skyhook: ideal sky-hook: (1-alpha) Csky to the sky, alpha Csky between the masses (paper eqs. 3-4).
 * p = (Ms, Mu, Ks, Kt, Csky, alpha), 6 values. */
#define SKYHOOK_N_PARAMS 6
/* xdot[4] = f(x[4], u[1], p). All return QUARTERCAR_OK (0) on success. */
int skyhook_rhs_eval(const double *x, const double *u, const double *p, double *xdot);
/* y[5] = (body_acc, deflection, tire_deflection, damper_force, tire_force). */
int skyhook_outputs_eval(const double *x, const double *u, const double *p, double *y);
/* jac[16] = d xdot / d x, row-major: jac[4*i + j] = d xdot_i / d x_j. */
int skyhook_jac_eval(const double *x, const double *u, const double *p, double *jac);
/* The same over n lanes (stopping at the first lane that fails): x (n, 4), u (n, 1), p (n, 6) -> (n, 4), (n, 5), (n, 16). */
int skyhook_rhs_batch(int64_t n, const double *x, const double *u, const double *p, double *xdot);
int skyhook_outputs_batch(int64_t n, const double *x, const double *u, const double *p, double *y);
int skyhook_jac_batch(int64_t n, const double *x, const double *u, const double *p, double *jac);
/* One Dormand-Prince attempt of every lane of the struct (its p and road). */
int64_t skyhook_dp5_step(qc_dp5_lanes *s);

/* Model skyhook_onoff: on-off sky-hook: c = cmax when vs (vs - vu) > 0, else cmin.
 * p = (Ms, Mu, Ks, Kt, cmin, cmax), 6 values. */
#define SKYHOOK_ONOFF_N_PARAMS 6
/* xdot[4] = f(x[4], u[1], p). All return QUARTERCAR_OK (0) on success. */
int skyhook_onoff_rhs_eval(const double *x, const double *u, const double *p, double *xdot);
/* y[5] = (body_acc, deflection, tire_deflection, damper_force, tire_force). */
int skyhook_onoff_outputs_eval(const double *x, const double *u, const double *p, double *y);
/* jac[16] = d xdot / d x, row-major: jac[4*i + j] = d xdot_i / d x_j. */
int skyhook_onoff_jac_eval(const double *x, const double *u, const double *p, double *jac);
/* The same over n lanes (stopping at the first lane that fails): x (n, 4), u (n, 1), p (n, 6) -> (n, 4), (n, 5), (n, 16). */
int skyhook_onoff_rhs_batch(int64_t n, const double *x, const double *u, const double *p, double *xdot);
int skyhook_onoff_outputs_batch(int64_t n, const double *x, const double *u, const double *p, double *y);
int skyhook_onoff_jac_batch(int64_t n, const double *x, const double *u, const double *p, double *jac);
/* The outputs while sliding on the switching surface (the Filippov coefficient). */
int skyhook_onoff_outputs_sliding_eval(const double *x, const double *u, const double *p, double *y);
int skyhook_onoff_outputs_sliding_batch(int64_t n, const double *x, const double *u, const double *p, double *y);
/* The hybrid form of the law, to integrate it mode by mode (QUARTERCAR_MODE_*):
 * a smooth right-hand side per mode, and a new mode where an event indicator
 * of the current one crosses zero.
 * mode: the mode at (x, u) given the current one (QUARTERCAR_MODE_UNKNOWN at the start). */
int skyhook_onoff_mode_eval(const double *x, const double *u, const double *p, int current, int *mode);
/* z[QUARTERCAR_N_INDICATORS]: the mode holds while every z >= 0 (NaN: it does not). */
int skyhook_onoff_indicators_eval(const double *x, const double *u, const double *p, int mode, double *z);
/* xdot[4] and y[5] of the model in a given mode. */
int skyhook_onoff_rhs_mode_eval(const double *x, const double *u, const double *p, int mode, double *xdot);
int skyhook_onoff_outputs_mode_eval(const double *x, const double *u, const double *p, int mode, double *y);
/* The outputs of n lanes, each in its mode: x (n, 4), u (n, 1), p (n, 6), mode (n,) -> y (n, 5). */
int skyhook_onoff_outputs_mode_batch(int64_t n, const double *x, const double *u, const double *p,
                                    const int32_t *mode, double *y);
/* One Dormand-Prince attempt of every lane of the struct (its p and road). */
int64_t skyhook_onoff_dp5_step(qc_dp5_lanes *s);
/* The mode and the derivative k[:, 0] of the lanes rows[0..n_rows) at their
 * current time and road segment (at the start, and after a stop). */
void skyhook_onoff_dp5_restart(qc_dp5_lanes *s, int64_t n_rows, const int64_t *rows);

/* Model skyhook_clipped: clipped sky-hook: c = clip(Csky vs / (vs - vu), cmin, cmax) when vs (vs - vu) > 0, else cmin.
 * p = (Ms, Mu, Ks, Kt, cmin, cmax, Csky), 7 values. */
#define SKYHOOK_CLIPPED_N_PARAMS 7
/* xdot[4] = f(x[4], u[1], p). All return QUARTERCAR_OK (0) on success. */
int skyhook_clipped_rhs_eval(const double *x, const double *u, const double *p, double *xdot);
/* y[5] = (body_acc, deflection, tire_deflection, damper_force, tire_force). */
int skyhook_clipped_outputs_eval(const double *x, const double *u, const double *p, double *y);
/* jac[16] = d xdot / d x, row-major: jac[4*i + j] = d xdot_i / d x_j. */
int skyhook_clipped_jac_eval(const double *x, const double *u, const double *p, double *jac);
/* The same over n lanes (stopping at the first lane that fails): x (n, 4), u (n, 1), p (n, 7) -> (n, 4), (n, 5), (n, 16). */
int skyhook_clipped_rhs_batch(int64_t n, const double *x, const double *u, const double *p, double *xdot);
int skyhook_clipped_outputs_batch(int64_t n, const double *x, const double *u, const double *p, double *y);
int skyhook_clipped_jac_batch(int64_t n, const double *x, const double *u, const double *p, double *jac);
/* One Dormand-Prince attempt of every lane of the struct (its p and road). */
int64_t skyhook_clipped_dp5_step(qc_dp5_lanes *s);

/* Model groundhook: ground-hook: c = clip(Cgnd (-vu) / (vs - vu), cmin, cmax) when -vu (vs - vu) > 0, else cmin.
 * p = (Ms, Mu, Ks, Kt, cmin, cmax, Cgnd), 7 values. */
#define GROUNDHOOK_N_PARAMS 7
/* xdot[4] = f(x[4], u[1], p). All return QUARTERCAR_OK (0) on success. */
int groundhook_rhs_eval(const double *x, const double *u, const double *p, double *xdot);
/* y[5] = (body_acc, deflection, tire_deflection, damper_force, tire_force). */
int groundhook_outputs_eval(const double *x, const double *u, const double *p, double *y);
/* jac[16] = d xdot / d x, row-major: jac[4*i + j] = d xdot_i / d x_j. */
int groundhook_jac_eval(const double *x, const double *u, const double *p, double *jac);
/* The same over n lanes (stopping at the first lane that fails): x (n, 4), u (n, 1), p (n, 7) -> (n, 4), (n, 5), (n, 16). */
int groundhook_rhs_batch(int64_t n, const double *x, const double *u, const double *p, double *xdot);
int groundhook_outputs_batch(int64_t n, const double *x, const double *u, const double *p, double *y);
int groundhook_jac_batch(int64_t n, const double *x, const double *u, const double *p, double *jac);
/* One Dormand-Prince attempt of every lane of the struct (its p and road). */
int64_t groundhook_dp5_step(qc_dp5_lanes *s);

/* Model hybrid: hybrid: alpha-weighted sky-hook and ground-hook demand, clipped to [cmin, cmax].
 * p = (Ms, Mu, Ks, Kt, cmin, cmax, Csky, Cgnd, alpha), 9 values. */
#define HYBRID_N_PARAMS 9
/* xdot[4] = f(x[4], u[1], p). All return QUARTERCAR_OK (0) on success. */
int hybrid_rhs_eval(const double *x, const double *u, const double *p, double *xdot);
/* y[5] = (body_acc, deflection, tire_deflection, damper_force, tire_force). */
int hybrid_outputs_eval(const double *x, const double *u, const double *p, double *y);
/* jac[16] = d xdot / d x, row-major: jac[4*i + j] = d xdot_i / d x_j. */
int hybrid_jac_eval(const double *x, const double *u, const double *p, double *jac);
/* The same over n lanes (stopping at the first lane that fails): x (n, 4), u (n, 1), p (n, 9) -> (n, 4), (n, 5), (n, 16). */
int hybrid_rhs_batch(int64_t n, const double *x, const double *u, const double *p, double *xdot);
int hybrid_outputs_batch(int64_t n, const double *x, const double *u, const double *p, double *y);
int hybrid_jac_batch(int64_t n, const double *x, const double *u, const double *p, double *jac);
/* One Dormand-Prince attempt of every lane of the struct (its p and road). */
int64_t hybrid_dp5_step(qc_dp5_lanes *s);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* QUARTERCAR_H */
