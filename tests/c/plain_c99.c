/* plain_c99.c: the generated C used from a plain C99 program alone (tests/test_generated.py). */
#include <stdio.h>
#include "quartercar.h"

int main(void) {
    const double x[4] = {0.01, -0.02, 0.3, -0.4}, u[1] = {0.1};
    const double pp[PASSIVE_N_PARAMS] = {315, 37.5, 29500, 1500, 210000};
    const double ps[SKYHOOK_N_PARAMS] = {315, 37.5, 29500, 210000, 1500, 0.5};
    double a[4], b[4], c[4], y[5];
    const casadi_real *arg[skyhook_rhs_SZ_ARG];
    casadi_real *res[skyhook_rhs_SZ_RES];
    casadi_int iw[skyhook_rhs_SZ_IW + 1];
    casadi_real w[skyhook_rhs_SZ_W + 1];
    double bad[4] = {0, 0, 0, 0};
    if (passive_rhs_eval(x, u, pp, a)) return 1;
    if (skyhook_rhs_eval(x, u, ps, b)) return 2;
    arg[0] = x; arg[1] = u; arg[2] = ps; res[0] = c;
    if (skyhook_rhs_n_in() != 3 || skyhook_rhs(arg, res, iw, w, 0)) return 3;
    if (passive_outputs_eval(x, u, pp, y)) return 4;
    bad[0] = 1.0 / 0.0;
    if (passive_rhs_eval(bad, u, pp, a + 0) != QUARTERCAR_NONFINITE_X) return 5;
    if (passive_rhs_eval(x, u, pp, a)) return 1;
    printf("%.17g %.17g %.17g %.17g\n", a[0], a[1], a[2], a[3]);
    printf("%.17g %.17g %.17g %.17g\n", b[0], b[1], b[2], b[3]);
    printf("%.17g %.17g %.17g %.17g\n", c[0], c[1], c[2], c[3]);
    printf("%.17g %.17g %.17g %.17g %.17g\n", y[0], y[1], y[2], y[3], y[4]);
    return 0;
}
