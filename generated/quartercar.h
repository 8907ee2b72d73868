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

/* The manifest (models, names, units, orders, tool versions) as JSON. */
const char *quartercar_manifest(void);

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

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* QUARTERCAR_H */
