/* bench_ring_kernel.c -- time the ring kernels (kernels/ring_kernel.c) and
 * the axisymmetric operator assembly (src/axisym_bem.c) on the unit sphere.
 *
 *   bench_ring_kernel [reps]
 *
 * Prints one JSON object: ns per evaluation of the tuned kernel (both
 * branches) and of its reference twin, and for 32, 64 and 128 elements the
 * best and median seconds of ax_bem_assemble and of one enhanced solve of
 * the free drop (ax_drop_velocity: assembly, mass, forces, LAPACKE solves).
 * Time ratios within one run are what to compare: the machine is shared. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "axisym_bem.h"
#include "axisym_dynamics.h"
#include "params.h"
#include "ring_kernel.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* ns per evaluation over a sweep of geometries (k^2 spread over (0, 1)) */
static double kernel_ns(int ref, double *sink)
{
    int n = ref ? 200 : 200000;
    double t0 = now(), s = 0;
    for (int q = 0; q < n; q++) {
        double ang = 0.1 + 6.0 * q / n, dd = 0.01 + 1.5 * (q % 97) / 97.0;
        ring_geom g = {1.0, 1.0 + dd * cos(ang), dd * cos(ang), dd * sin(ang), -sin(ang), cos(ang), 0};
        if (g.r <= 0)
            g.r = 1e-3, g.dr = g.r - g.r0;
        g.ndx = g.nr * g.dr + g.nz * g.dz;
        ring_out o;
        if (ref)
            ring_kernel_eval_ref(&g, 1e-13, &o);
        else
            ring_kernel_eval(&g, &o);
        s += o.M[0][0] + o.Q[1][1];
    }
    *sink += s;
    return 1e9 * (now() - t0) / n;
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 5;
    if (reps < 1 || reps > 100)
        reps = 5;
    double sink = 0;
    double ns_tuned = kernel_ns(0, &sink), ns_ref = kernel_ns(1, &sink);
    printf("{\"kernel_ns\": %.1f, \"twin_ns\": %.1f, \"sizes\": [", ns_tuned, ns_ref);
    ds_params p;
    params_defaults(&p);
    int Ns[3] = {32, 64, 128};
    for (int k = 0; k < 3; k++) {
        ax_drop d;
        ds_err err = {0};
        if (ax_drop_init_free(&d, &p, Ns[k], 2, 0.01, &err) != DS_OK) {
            fprintf(stderr, "bench_ring_kernel: %s\n", err.msg);
            return 1;
        }
        double ta[100], tv[100];
        for (int r = 0; r < reps; r++) {
            double t0 = now();
            ax_bem_assemble(&d.b, d.x, d.X, d.CY, &err);
            ta[r] = now() - t0;
            t0 = now();
            ax_drop_velocity(&d, NULL, &err);
            tv[r] = now() - t0;
        }
        qsort(ta, (size_t)reps, sizeof(double), cmp);
        qsort(tv, (size_t)reps, sizeof(double), cmp);
        long evals = (long)d.nn * (d.b.nq + 2 * d.b.ngr);
        printf("%s{\"elements\": %d, \"nodes\": %d, \"kernel_evals\": %ld, \"assembly_best_s\": %.3e, "
               "\"assembly_median_s\": %.3e, \"solve_best_s\": %.3e, \"solve_median_s\": %.3e}",
               k ? ", " : "", Ns[k], d.nn, evals, ta[0], ta[reps / 2], tv[0], tv[reps / 2]);
        ax_drop_free(&d);
    }
    printf("], \"reps\": %d, \"sink\": %.3g}\n", reps, sink);
    return 0;
}
