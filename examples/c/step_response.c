/* Step response of the passive quarter-car with the generated right-hand side.
 *
 * The way to reuse the generated C in an embedded or simulator project:
 * include generated/quartercar.h, compile the .c files of generated/ with your code,
 * call passive_rhs_eval(x, u, p, xdot). Here a fixed-step classical
 * Runge-Kutta (RK4) integrates the paper's passive model (eqs. 1-2) from rest
 * over a road step and prints t, xs, xu, vs, vu every 0.01 s.
 *
 *   usage: step_response [height_m [t_end_s]]     (defaults 0.1 m, 3 s)
 */
#include <stdio.h>
#include <stdlib.h>

#include "quartercar.h"

int main(int argc, char **argv) {
    /* Ms, Mu, Ks, Cs, Kt: the paper's values */
    const double p[PASSIVE_N_PARAMS] = {315.0, 37.5, 29500.0, 1500.0, 210000.0};
    const double height = argc > 1 ? atof(argv[1]) : 0.1;
    const double t_end = argc > 2 ? atof(argv[2]) : 3.0;
    const double h = 1e-4;           /* RK4 step [s] */
    const long per_print = 100;      /* print every 100 steps = 0.01 s */
    const long steps = (long)(t_end / h + 0.5);
    double x[4] = {0.0, 0.0, 0.0, 0.0}, u[1], k[4][4], tmp[4];
    long n;
    int i, j;
    u[0] = height;                   /* the road steps up at t = 0 */
    printf("t,xs,xu,vs,vu\n");
    for (n = 0; n <= steps; ++n) {
        if (n % per_print == 0)
            printf("%.4f,%.17g,%.17g,%.17g,%.17g\n", n * h, x[0], x[1], x[2], x[3]);
        if (n == steps) break;
        if (passive_rhs_eval(x, u, p, k[0])) return 1;
        for (j = 1; j < 4; ++j) {
            const double c = j == 3 ? 1.0 : 0.5;
            for (i = 0; i < 4; ++i) tmp[i] = x[i] + c * h * k[j - 1][i];
            if (passive_rhs_eval(tmp, u, p, k[j])) return 1;
        }
        for (i = 0; i < 4; ++i) x[i] += h / 6.0 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
    }
    return 0;
}
