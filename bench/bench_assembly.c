/* bench_assembly.c -- time the Stokes assembly (kernels/stokes_panel*.c).
 *
 *   bench_assembly MESH.msh|ico:LEVEL [reps] [--only tuned|ref|all]
 *
 * Prints one JSON object: seconds of stokes_assemble (best and median of
 * reps, after a first call that also pays the page faults of X and Y; and the
 * least CPU seconds of a call, all threads: tuned_cpu_s / threads well below
 * tuned_s means the cores were shared with other work) and of
 * stokes_assemble_ref (one call), kernel evaluations per second, achieved
 * GFLOP/s and, for scale, this machine's DGEMM GFLOP/s (OpenBLAS, same run,
 * same threads; only without --only, which times one kernel for hyperfine).  Flops are counted as FLOPS_PER_EVAL per kernel evaluation:
 * one evaluation of O and T.n at one source point for one target is
 *   d = r - r_i (3), r^2 (5), 1/sqrt (2: sqrt and divide), r^-2, wO/r, wO/r^3 (3),
 *   d.wn r^-5 (8), the six d_a d_b (6), six Oseen sums (15), six stresslet sums (12)
 * = 54 (sqrt and divide counted as one flop each). */
#include "mesh.h"
#include "stokes_panel.h"
/* The icosphere generator of the tests, compiled in: the Makefile links
 * benchmarks with the library only. */
#include "../tests/testmesh.c"

#include <cblas.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define FLOPS_PER_EVAL 54

/* CPU seconds of the whole process (all threads): compared with wall time it
 * shows whether the threads had their cores to themselves. */
static double cpu_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double p = *(const double *)a, q = *(const double *)b;
    return (p > q) - (p < q);
}

/* DGEMM GFLOP/s at order n: best of three. */
static double dgemm_gflops(int n)
{
    size_t nn = (size_t)n * n;
    double *A = malloc(nn * sizeof *A), *B = malloc(nn * sizeof *B), *C = calloc(nn, sizeof *C);
    if (!A || !B || !C) {
        free(A), free(B), free(C);
        return 0.0;
    }
    for (size_t k = 0; k < nn; k++) {
        A[k] = sin(0.37 * (double)k);
        B[k] = cos(0.11 * (double)k);
    }
    double best = 1e30;
    for (int r = 0; r < 3; r++) {
        double t0 = omp_get_wtime();
        cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, A, n, B, n, 0.0, C, n);
        double t = omp_get_wtime() - t0;
        best = t < best ? t : best;
    }
    free(A), free(B), free(C);
    return 2.0 * n * (double)nn / best * 1e-9;
}

static int load(const char *spec, int *nv, double **x, int *nt, int **tri)
{
    if (!strncmp(spec, "ico:", 4))
        return testmesh_icosphere(atoi(spec + 4), 1.0, nv, x, nt, tri);
    mesh m;
    ds_err err = {0};
    if (mesh_read_msh(spec, MESH_DROPLET, &m, &err) != DS_OK) {
        fprintf(stderr, "bench_assembly: %s\n", err.msg);
        return -1;
    }
    *nv = m.nv, *nt = m.nt;
    *x = malloc(3 * (size_t)m.nv * sizeof **x);
    *tri = malloc(3 * (size_t)m.nt * sizeof **tri);
    if (*x && *tri) {
        memcpy(*x, m.x0, 3 * (size_t)m.nv * sizeof **x);
        memcpy(*tri, m.tri, 3 * (size_t)m.nt * sizeof **tri);
    }
    mesh_free(&m);
    return *x && *tri ? 0 : -1;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_assembly MESH.msh|ico:LEVEL [reps] [--only tuned|ref|all]\n");
        return 2;
    }
    int reps = 5;
    const char *only = "all";
    for (int a = 2; a < argc; a++) {
        if (!strcmp(argv[a], "--only") && a + 1 < argc)
            only = argv[++a];
        else
            reps = atoi(argv[a]);
    }
    int do_tuned = strcmp(only, "ref") != 0, do_ref = strcmp(only, "tuned") != 0;
    if (reps < 1 || reps > 1000 || (!do_tuned && !do_ref) ||
        (strcmp(only, "tuned") && strcmp(only, "ref") && strcmp(only, "all"))) {
        fprintf(stderr, "bench_assembly: reps must be 1..1000 and --only tuned, ref or all\n");
        return 2;
    }
    int nv, nt;
    double *x;
    int *tri;
    if (load(argv[1], &nv, &x, &nt, &tri))
        return 2;
    size_t nn = 9 * (size_t)nv * nv;
    double *X = malloc(nn * sizeof *X), *Y = malloc(nn * sizeof *Y);
    double *Xr = do_ref && do_tuned ? malloc(nn * sizeof *Xr) : NULL;
    double *Yr = do_ref && do_tuned ? malloc(nn * sizeof *Yr) : NULL;
    double *times = malloc((size_t)reps * sizeof *times), cpu_best = 0.0;
    if (!X || !Y || !times || (do_ref && do_tuned && (!Xr || !Yr))) {
        fprintf(stderr, "bench_assembly: out of memory for nv = %d\n", nv);
        return 3;
    }
    const double eta = 1.0 / 396.0; /* SPEC section 1 */
    long long ev_tuned = 0, ev_ref = 0;
    double first = 0.0, t_ref = 0.0, diff = 0.0;
    if (do_tuned) {
        double t0 = omp_get_wtime();
        stokes_assemble(nv, x, nt, tri, eta, NULL, X, Y, &ev_tuned); /* pays the page faults */
        first = omp_get_wtime() - t0;
        for (int r = 0; r < reps; r++) {
            double c0 = cpu_seconds();
            t0 = omp_get_wtime();
            stokes_assemble(nv, x, nt, tri, eta, NULL, X, Y, &ev_tuned);
            times[r] = omp_get_wtime() - t0;
            double c = cpu_seconds() - c0;
            cpu_best = r == 0 || c < cpu_best ? c : cpu_best;
        }
        qsort(times, (size_t)reps, sizeof *times, cmp_double);
    }
    if (do_ref) {
        double *Xo = do_tuned ? Xr : X, *Yo = do_tuned ? Yr : Y;
        double t0 = omp_get_wtime();
        stokes_assemble_ref(nv, x, nt, tri, eta, NULL, Xo, Yo, &ev_ref);
        t_ref = omp_get_wtime() - t0;
        if (do_tuned) {
            double sx = 0.0, sy = 0.0, dx = 0.0, dy = 0.0;
            for (size_t k = 0; k < nn; k++) {
                sx = fmax(sx, fabs(Xr[k])), sy = fmax(sy, fabs(Yr[k]));
                dx = fmax(dx, fabs(X[k] - Xr[k])), dy = fmax(dy, fabs(Y[k] - Yr[k]));
            }
            diff = fmax(dx / sx, dy / sy);
        }
    }
    int threads = omp_get_max_threads();
    double gemm = do_tuned && do_ref ? dgemm_gflops(1500) : 0.0; /* not for --only runs */
    double best = do_tuned ? times[0] : 0.0, median = do_tuned ? times[reps / 2] : 0.0;

    printf("{\n  \"mesh\": \"%s\",\n  \"nv\": %d,\n  \"nt\": %d,\n  \"threads\": %d,\n", argv[1], nv, nt,
           threads);
    printf("  \"matrix_order\": %d,\n  \"reps\": %d,\n  \"flops_per_eval\": %d,\n", 3 * nv, reps,
           FLOPS_PER_EVAL);
    if (do_tuned) {
        printf("  \"tuned_s\": %.6f,\n  \"tuned_median_s\": %.6f,\n  \"tuned_first_call_s\": %.6f,\n",
               best, median, first);
        printf("  \"tuned_cpu_s\": %.6f,\n", cpu_best);
        printf("  \"tuned_evals\": %lld,\n  \"tuned_evals_per_s\": %.4g,\n  \"tuned_gflops\": %.3f,\n",
               ev_tuned, ev_tuned / best, FLOPS_PER_EVAL * ev_tuned / best * 1e-9);
    }
    if (do_ref) {
        printf("  \"ref_s\": %.6f,\n  \"ref_evals\": %lld,\n  \"ref_evals_per_s\": %.4g,\n", t_ref,
               ev_ref, ev_ref / t_ref);
        printf("  \"ref_gflops\": %.3f,\n", FLOPS_PER_EVAL * ev_ref / t_ref * 1e-9);
    }
    if (do_tuned && do_ref)
        printf("  \"speedup_vs_ref\": %.2f,\n  \"max_rel_diff_vs_ref\": %.3e,\n", t_ref / best, diff);
    printf("  \"dgemm_n\": %d,\n  \"dgemm_gflops\": %.2f\n}\n", gemm > 0 ? 1500 : 0, gemm);
    free(X), free(Y), free(Xr), free(Yr), free(times), free(x), free(tri);
    return 0;
}
