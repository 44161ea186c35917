/* bench_lu.c -- `dropsheet bench-lu` (include/bench_lu.h): the tuned LU,
 * the mixed-precision solve and LAPACKE dgetrf on copies of one matrix in
 * one process, best of a few repetitions, interleaved so that the load of a
 * shared machine falls on all of them alike. */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_lu.h"
#include "blocking.h"
#include "dense_lu.h"
#include "lu_plan.h"
#include "output.h"
#include "params.h"
#include "step.h"

#ifdef LIKWID_PERFMON
#include <likwid-marker.h>
#else
#define LIKWID_MARKER_INIT ((void)0)
#define LIKWID_MARKER_CLOSE ((void)0)
#endif

void openblas_set_num_threads(int);
char *openblas_get_corename(void);

/* The acceptance of the enhanced-system solve (REFINE_TOL, src/system.c). */
#define BENCH_LU_TOL 1e-12
#define BENCH_LU_MAXIT 10

int bench_lu_enhanced(int fine, double **K, double **b, int *n, ds_err *err)
{
    ds_params p;
    params_defaults(&p);
    p.protocol = PROTO_CLAMPED;
    p.fine = fine;
    const char *level = fine ? "fine" : "coarse";
    snprintf(p.drop_mesh, sizeof p.drop_mesh, "meshes/drop_%s.msh", level);
    snprintf(p.sheet_mesh, sizeof p.sheet_mesh, "meshes/sheet_%s.msh", level);
    p.factor_fresh = 0; /* reuse keeps K intact after the solve */
    mesh m;
    DS_TRY(mesh_read_msh(p.drop_mesh, MESH_DROPLET, &m, err));
    droplet_sim s;
    int rc = droplet_sim_init(&s, &p, &m, SUBSTRATE_SHEET, err);
    if (rc != DS_OK) {
        mesh_free(&m);
        return rc;
    }
    rc = droplet_sim_velocities(&s, droplet_sim_auto_dt(&s), err);
    if (rc == DS_OK) {
        size_t nn = (size_t)s.es.n * (size_t)s.es.n;
        *n = s.es.n;
        *K = malloc(sizeof(double) * nn);
        *b = malloc(sizeof(double) * (size_t)s.es.n);
        if (!*K || !*b) {
            free(*K);
            free(*b);
            *K = *b = NULL;
            rc = DS_FAIL(err, DS_ENUMERIC, "out of memory for the enhanced matrix");
        } else {
            memcpy(*K, s.es.K, sizeof(double) * nn);
            memcpy(*b, s.es.b, sizeof(double) * (size_t)s.es.n);
        }
    }
    droplet_sim_free(&s);
    return rc;
}

/* |b - op(A) x|_inf / (|op(A)|_inf |x|_inf n eps) */
static double backward_error(int tr, int n, const double *A, const double *x, const double *b,
                             double anorm, double *r)
{
    memcpy(r, b, sizeof(double) * (size_t)n);
    cblas_dgemv(CblasColMajor, tr ? CblasTrans : CblasNoTrans, n, n, -1, A, n, x, 1, 1, r, 1);
    double rn = 0, xn = 0;
    for (int i = 0; i < n; i++) {
        rn = fmax(rn, fabs(r[i]));
        xn = fmax(xn, fabs(x[i]));
    }
    return rn / (anorm * xn * n * 2.220446049250313e-16);
}

static double op_norm_inf(int tr, int n, const double *A)
{
    return LAPACKE_dlange(LAPACK_COL_MAJOR, tr ? '1' : 'I', n, n, A, n);
}

typedef struct bench_lu_opts {
    int n, threads, enhanced, fine, reps;
} bench_lu_opts;

static int parse_int(const char *opt, const char *v, int lo, int hi, int *out)
{
    char *end;
    long x = strtol(v, &end, 10);
    if (!*v || *end || x < lo || x > hi) {
        fprintf(stderr, "dropsheet: error: option %s: '%s' is not an integer in %d..%d\n", opt,
                v, lo, hi);
        return -1;
    }
    *out = (int)x;
    return 0;
}

static int parse_opts(int argc, char **argv, bench_lu_opts *o)
{
    int have_mesh = 0;
    for (int k = 2; k < argc; k++) {
        const char *a = argv[k], *eq = strchr(a, '=');
        char opt[64];
        size_t len = eq ? (size_t)(eq - a) : strlen(a);
        snprintf(opt, sizeof opt, "%.*s", (int)(len < sizeof opt ? len : sizeof opt - 1), a);
        const char *v = eq ? eq + 1 : (k + 1 < argc ? argv[k + 1] : NULL);
        int known = !strcmp(opt, "--n") || !strcmp(opt, "--threads") ||
                    !strcmp(opt, "--matrix") || !strcmp(opt, "--mesh") || !strcmp(opt, "--reps");
        if (!known) {
            fprintf(stderr, "dropsheet: error: bench-lu: unknown option '%s'\n", a);
            return -1;
        }
        if (!v) {
            fprintf(stderr, "dropsheet: error: option %s needs a value\n", opt);
            return -1;
        }
        if (!eq)
            k++;
        if (!strcmp(opt, "--n") && parse_int(opt, v, 1, 20000, &o->n))
            return -1;
        if (!strcmp(opt, "--threads") && parse_int(opt, v, 0, 4096, &o->threads))
            return -1;
        if (!strcmp(opt, "--reps") && parse_int(opt, v, 1, 100, &o->reps))
            return -1;
        if (!strcmp(opt, "--matrix")) {
            if (strcmp(v, "random") && strcmp(v, "enhanced")) {
                fprintf(stderr, "dropsheet: error: option --matrix: unknown '%s' (random, "
                                "enhanced)\n", v);
                return -1;
            }
            o->enhanced = !strcmp(v, "enhanced");
        }
        if (!strcmp(opt, "--mesh")) {
            if (strcmp(v, "coarse") && strcmp(v, "fine")) {
                fprintf(stderr, "dropsheet: error: option --mesh: unknown '%s' (coarse, fine)\n",
                        v);
                return -1;
            }
            o->fine = !strcmp(v, "fine");
            have_mesh = 1;
        }
    }
    if (o->enhanced && !have_mesh)
        o->fine = o->n > 2000; /* by n: coarse 1037, fine 4092 */
    if (!o->enhanced && o->n <= 0) {
        fprintf(stderr, "dropsheet: error: bench-lu --matrix random needs --n N\n");
        return -1;
    }
    return 0;
}

typedef struct bench_lu_result {
    double t_ref, t_lu, t_mixed, t_gemm, t_sgemm, be_ref, be_lu, be_mixed;
    double c_ref, c_lu, c_mixed; /* process CPU seconds of the best call */
    int info_ref, info_lu, corrections;
} bench_lu_result;

static double cpu_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Keep the best wall time and the CPU time of that call. */
static void keep_best(double w0, double c0, double *best, double *cpu)
{
    double w = omp_get_wtime() - w0, c = cpu_seconds() - c0;
    if (w < *best) {
        *best = w;
        *cpu = c;
    }
}

/* One repetition of each, interleaved; keeps the best times. */
static void time_all(int n, int tr, const double *A0, const double *b, double *A, double *x,
                     float *LUs, int *ipiv, double *work, double anorm, bench_lu_result *res)
{
    size_t nn = (size_t)n * (size_t)n;
    char trans = tr ? 'T' : 'N';
    double *r = work; /* the mixed solve's work is free between calls */
    memcpy(A, A0, sizeof(double) * nn);
    double c0 = cpu_seconds(), t0 = omp_get_wtime();
    res->info_ref = dense_lu_dgetrf_ref(n, A, n, ipiv);
    keep_best(t0, c0, &res->t_ref, &res->c_ref);
    memcpy(x, b, sizeof(double) * (size_t)n);
    dense_lu_dgetrs_ref(trans, n, 1, A, n, ipiv, x, n);
    res->be_ref = backward_error(tr, n, A0, x, b, anorm, r);

    memcpy(A, A0, sizeof(double) * nn);
    c0 = cpu_seconds();
    t0 = omp_get_wtime();
    res->info_lu = dense_lu_dgetrf(n, A, n, ipiv);
    keep_best(t0, c0, &res->t_lu, &res->c_lu);
    memcpy(x, b, sizeof(double) * (size_t)n);
    dense_lu_dgetrs(trans, n, 1, A, n, ipiv, x, n);
    res->be_lu = backward_error(tr, n, A0, x, b, anorm, r);

    c0 = cpu_seconds();
    t0 = omp_get_wtime();
    res->corrections = dense_lu_mixed_solve(trans, n, A0, n, LUs, ipiv, b, x, work, -1,
                                            BENCH_LU_TOL, BENCH_LU_MAXIT);
    keep_best(t0, c0, &res->t_mixed, &res->c_mixed);
    res->be_mixed = backward_error(tr, n, A0, x, b, anorm, r);

    /* the trailing update's shape at full width: (n x k) (k x n), k = 512 */
    int k = n < 512 ? n : 512;
    t0 = omp_get_wtime();
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, k, -1, A0, n, A0, n, 1, A, n);
    res->t_gemm = fmin(res->t_gemm, (omp_get_wtime() - t0) / (2.0 * n * (double)n * k));
    /* and in single precision (the mixed path's bound): LUs holds A0 rounded,
     * A's storage serves as the float C */
    float *C = (float *)A;
    t0 = omp_get_wtime();
    cblas_sgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, k, -1, LUs, n, LUs, n, 1, C, n);
    res->t_sgemm = fmin(res->t_sgemm, (omp_get_wtime() - t0) / (2.0 * n * (double)n * k));
}

static int print_result(const bench_lu_opts *o, int n, const bench_lu_result *res)
{
    double flops = 2.0 * n * (double)n * n / 3.0;
    out_json j;
    ds_err err;
    memset(&err, 0, sizeof err);
    out_json_begin(&j);
    out_json_int(&j, "n", n);
    out_json_int(&j, "threads", omp_get_max_threads());
    out_json_int(&j, "lu_threads", lu_plan_threads());
    out_json_str(&j, "cpu", lu_plan_cpu());
    out_json_str(&j, "blas_core", openblas_get_corename());
    const char *wp = getenv("OMP_WAIT_POLICY"), *sc = getenv("GOMP_SPINCOUNT");
    out_json_str(&j, "wait_policy", wp && *wp ? wp : "default");
    out_json_str(&j, "gomp_spincount", sc && *sc ? sc : "default");
    /* what the planner (lu_plan.h) would choose from these times */
    lu_plan pl = {0, n, lu_plan_threads(), 0, 0, {res->t_lu, res->t_mixed, res->t_ref}};
    pl.dpath = pl.t[LU_PATH_DGETRF] < pl.t[LU_PATH_OWN] ? LU_PATH_DGETRF : LU_PATH_OWN;
    pl.path = pl.t[LU_PATH_MIXED] < pl.t[pl.dpath] ? LU_PATH_MIXED : pl.dpath;
    out_json_str(&j, "fastest", lu_path_name(pl.path));
    out_json_str(&j, "matrix", o->enhanced ? (o->fine ? "enhanced_fine" : "enhanced_coarse")
                                           : "random");
    out_json_int(&j, "reps", o->reps);
    out_json_int(&j, "nb_max", DENSE_LU_NB);
    out_json_num(&j, "dgetrf_s", res->t_ref);
    out_json_num(&j, "lu_s", res->t_lu);
    out_json_num(&j, "lu_mixed_s", res->t_mixed);
    /* CPU seconds of those calls: below threads x wall, the threads lacked cores */
    out_json_num(&j, "dgetrf_cpu_s", res->c_ref);
    out_json_num(&j, "lu_cpu_s", res->c_lu);
    out_json_num(&j, "lu_mixed_cpu_s", res->c_mixed);
    out_json_num(&j, "dgemm_gflops", 1e-9 / res->t_gemm);
    out_json_num(&j, "sgemm_gflops", 1e-9 / res->t_sgemm);
    /* each LU against its own bound: 2n^3/3 at the GEMM rate of its
     * precision, measured in this process (docs/kernels.md) */
    out_json_num(&j, "lu_bound_fraction", flops * res->t_gemm / res->t_lu);
    out_json_num(&j, "dgetrf_bound_fraction", flops * res->t_gemm / res->t_ref);
    out_json_num(&j, "mixed_bound_fraction", flops * res->t_sgemm / res->t_mixed);
    out_json_num(&j, "dgetrf_gflops", 1e-9 * flops / res->t_ref);
    out_json_num(&j, "lu_gflops", 1e-9 * flops / res->t_lu);
    out_json_num(&j, "lu_mixed_gflops", 1e-9 * flops / res->t_mixed);
    out_json_num(&j, "speedup_lu", res->t_ref / res->t_lu);
    out_json_num(&j, "speedup_mixed", res->t_ref / res->t_mixed);
    out_json_int(&j, "info_dgetrf", res->info_ref);
    out_json_int(&j, "info_lu", res->info_lu);
    out_json_int(&j, "mixed_corrections", res->corrections);
    out_json_num(&j, "backward_error_dgetrf", res->be_ref);
    out_json_num(&j, "backward_error_lu", res->be_lu);
    out_json_num(&j, "backward_error_mixed", res->be_mixed);
    int rc = out_json_end(&j, &err);
    if (rc == DS_OK)
        rc = out_json_print(&j, stdout, &err);
    out_json_free(&j);
    if (rc != DS_OK)
        fprintf(stderr, "dropsheet: error: %s\n", err.msg);
    return rc;
}

int bench_lu_main(int argc, char **argv)
{
    bench_lu_opts o = {0, 0, 0, 0, 3};
    if (parse_opts(argc, argv, &o))
        return 2;
    if (o.threads > 0) {
        omp_set_num_threads(o.threads);
        openblas_set_num_threads(o.threads);
    }
    ds_err err;
    memset(&err, 0, sizeof err);
    double *A0 = NULL, *b = NULL;
    int n = o.n;
    if (o.enhanced) {
        int rc = bench_lu_enhanced(o.fine, &A0, &b, &n, &err);
        if (rc != DS_OK) {
            fprintf(stderr, "dropsheet: error: %s\n", err.msg);
            return rc == DS_EINPUT ? 2 : 3;
        }
    } else {
        A0 = malloc(sizeof(double) * (size_t)n * (size_t)n);
        b = malloc(sizeof(double) * (size_t)n);
        if (A0 && b)
            lu_plan_random_matrix(n, A0, b);
    }
    size_t nn = (size_t)n * (size_t)n;
    double *A = malloc(sizeof(double) * nn), *x = malloc(sizeof(double) * (size_t)n);
    double *work = malloc(sizeof(double) * dense_lu_mixed_work(n));
    float *LUs = malloc(sizeof(float) * nn);
    int *ipiv = malloc(sizeof(int) * (size_t)n);
    int rc = DS_OK;
    if (!A0 || !b || !A || !x || !work || !LUs || !ipiv) {
        fprintf(stderr, "dropsheet: error: out of memory for bench-lu at n = %d\n", n);
        rc = DS_ENUMERIC;
    } else {
        LIKWID_MARKER_INIT;
        int tr = o.enhanced; /* K is row-major: the column-major K^T, solved with 'T' */
        double anorm = op_norm_inf(tr, n, A0);
        bench_lu_result res = {INFINITY, INFINITY, INFINITY, INFINITY, INFINITY, 0, 0, 0,
                               0, 0, 0, 0, 0, 0};
        for (int rep = 0; rep < o.reps; rep++)
            time_all(n, tr, A0, b, A, x, LUs, ipiv, work, anorm, &res);
        LIKWID_MARKER_CLOSE;
        rc = print_result(&o, n, &res);
        if (rc == DS_OK && (res.info_ref != 0 || res.info_lu != 0)) {
            fprintf(stderr, "dropsheet: error: bench-lu matrix is singular (dgetrf %d, lu %d)\n",
                    res.info_ref, res.info_lu);
            rc = DS_ENUMERIC;
        }
    }
    free(A0);
    free(b);
    free(A);
    free(x);
    free(work);
    free(LUs);
    free(ipiv);
    return rc == DS_OK ? 0 : rc == DS_EINPUT ? 2 : 3;
}
