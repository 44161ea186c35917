/* scene_bench.c -- the per-step benchmark report of `dropsheet bench`
 * (SPEC section 7) with the dense solvers timed on the step's own K. */
#include "scene.h"

#include <cblas.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "dense_lu.h"
#include "params_json.h"
#include "provenance.h"

/* The dense solvers timed on copies of the step's own K (SPEC section 7):
 * REPS rounds, each LAPACKE dgetrf, the project's dense_lu_dgetrf and the
 * mixed path to double accuracy (its fallback included), interleaved so
 * the machine's load hits all alike; the best and the worst of each. */
#define BENCH_REPS 3
typedef struct lu_bench {
    double dgetrf[2], lu[2], mixed[2], dgemm_gflops[2]; /* best, worst */
    int mixed_corrections;
} lu_bench;

static void bench_minmax(double *mm, double t)
{
    mm[0] = fmin(mm[0], t);
    mm[1] = fmax(mm[1], t);
}

static int bench_dense(const enhanced_system *es, lu_bench *o)
{
    int n = es->n;
    size_t nn = (size_t)n;
    for (int q = 0; q < 2; q++) {
        o->dgetrf[q] = o->lu[q] = o->mixed[q] = o->dgemm_gflops[q] = q ? -INFINITY : INFINITY;
    }
    o->mixed_corrections = -3;
    if (es->k_factored || n <= 0)
        return -1; /* K holds its factors (--factor fresh): no copy of the matrix left */
    double *A = malloc(sizeof(double) * nn * nn), *C = malloc(sizeof(double) * nn * nn);
    float *As = malloc(sizeof(float) * nn * nn);
    double *x = malloc(sizeof(double) * nn), *w = malloc(sizeof(double) * dense_lu_mixed_work(n));
    int *ip = malloc(sizeof(int) * nn);
    int rc = A && C && As && x && w && ip ? 0 : -1;
    for (int rep = 0; rep < BENCH_REPS && rc == 0; rep++) {
        memcpy(A, es->K, sizeof(double) * nn * nn);
        double t0 = omp_get_wtime();
        dense_lu_dgetrf_ref(n, A, n, ip);
        bench_minmax(o->dgetrf, omp_get_wtime() - t0);
        memcpy(A, es->K, sizeof(double) * nn * nn);
        t0 = omp_get_wtime();
        dense_lu_dgetrf(n, A, n, ip);
        bench_minmax(o->lu, omp_get_wtime() - t0);
        t0 = omp_get_wtime();
        int it = dense_lu_mixed_solve('T', n, es->K, n, As, ip, es->b, x, w, -1.0, 1e-12,
                                      es->mixed_maxit);
        if (it < 0) { /* the fallback, as in a run */
            memcpy(A, es->K, sizeof(double) * nn * nn);
            dense_lu_dgetrf(n, A, n, ip);
            memcpy(x, es->b, sizeof(double) * nn);
            dense_lu_dgetrs('T', n, 1, A, n, ip, x, n);
        }
        bench_minmax(o->mixed, omp_get_wtime() - t0);
        o->mixed_corrections = it;
        t0 = omp_get_wtime();
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, es->K, n, A, n,
                    0.0, C, n);
        bench_minmax(o->dgemm_gflops, 2.0 * n * (double)n * n / (omp_get_wtime() - t0) * 1e-9);
    }
    free(A);
    free(C);
    free(As);
    free(x);
    free(w);
    free(ip);
    return rc;
}

int scene_print_bench(const ds_params *p, const droplet_sim *s, double wall, FILE *fp,
                      ds_err *err)
{
    int steps = p->steps;
    const enhanced_system *es = &s->es;
    lu_bench lb;
    int have = bench_dense(es, &lb) == 0;
    double nan = NAN;
    out_json j;
    out_json_begin(&j);
    out_json_str(&j, "mesh", p->fine ? "fine" : "coarse");
    out_json_str(&j, "protocol", params_protocol_name(p->protocol));
    out_json_str(&j, "factor", p->factor_fresh ? "fresh" : "reuse");
    out_json_str(&j, "lu", lu_mode_name(p->lu_mode));
    out_json_int(&j, "threads", omp_get_max_threads());
    out_json_int(&j, "steps", steps);
    out_json_int(&j, "dense_n", es->n);
    /* solver counts over all solves, the untimed first step's included */
    out_json_int(&j, "factorisations_fresh", es->n_fresh);
    out_json_int(&j, "solves_reusing_factors", es->n_reused);
    out_json_int(&j, "gmres_iterations", es->gmres_iters);
    out_json_int(&j, "gmres_iterations_max", es->gmres_iters_max);
    out_json_int(&j, "gmres_abandoned", es->gmres_abandoned);
    out_json_int(&j, "mixed_corrections", es->mixed_corrections);
    out_json_int(&j, "mixed_fallbacks", es->mixed_fallbacks);
    lu_plan_json(&j, es);
    out_json_num(&j, "time_per_step_s", wall / steps);
    out_json_num(&j, "assembly_s", s->t_assembly / steps);
    out_json_num(&j, "sheet_s", s->t_sheet / steps);
    out_json_num(&j, "factor_s", s->t_factor / steps);
    out_json_num(&j, "other_s", (wall - s->t_assembly - s->t_factor - s->t_sheet) / steps);
    /* the build of K and b (part of other_s), per solve */
    out_json_num(&j, "system_assembly_s", es->n_solves ? es->t_assemble_sum / es->n_solves : nan);
    out_json_num(&j, "dgetrf_s", have ? lb.dgetrf[0] : nan);
    out_json_num(&j, "dgetrf_s_worst", have ? lb.dgetrf[1] : nan);
    out_json_num(&j, "lu_s", have ? lb.lu[0] : nan);
    out_json_num(&j, "lu_s_worst", have ? lb.lu[1] : nan);
    out_json_num(&j, "lu_mixed_s", have ? lb.mixed[0] : nan);
    out_json_num(&j, "lu_mixed_s_worst", have ? lb.mixed[1] : nan);
    out_json_int(&j, "lu_mixed_corrections", have ? lb.mixed_corrections : -3);
    out_json_num(&j, "dgemm_gflops", have ? lb.dgemm_gflops[1] : nan); /* best rate */
    out_json_num(&j, "dgemm_gflops_worst", have ? lb.dgemm_gflops[0] : nan);
    out_json_num(&j, "step_per_dgetrf", have ? wall / steps / lb.dgetrf[0] : nan);
    out_json_num(&j, "kernel_evals_per_step", (double)s->n_eval / (steps + 1));
    if (s->sheet) { /* the sheet step's account (sheet_solver_prof), per timed step */
        const sheet_solver_prof *q = &s->solver.prof;
        out_json_num(&j, "sheet_relax_calls_per_step", (double)q->calls / steps);
        out_json_num(&j, "sheet_newton_per_step", (double)q->iterations / steps);
        out_json_num(&j, "sheet_factorizations_per_step", (double)q->factorizations / steps);
        out_json_num(&j, "sheet_quasi_newton_per_step", (double)q->chord_steps / steps);
        out_json_num(&j, "sheet_backtracks_per_step", (double)q->backtracks / steps);
        out_json_num(&j, "sheet_warm_starts_per_step", (double)q->guesses_taken / steps);
        out_json_num(&j, "sheet_energy_evals_per_step", (double)q->energy_evals / steps);
        out_json_num(&j, "sheet_relax_s", q->t_total / steps);
        out_json_num(&j, "sheet_hessian_s", q->t_assemble / steps);
        out_json_num(&j, "sheet_factor_s", q->t_factor / steps);
        out_json_num(&j, "sheet_solve_s", q->t_solve / steps);
        out_json_num(&j, "sheet_energy_s", q->t_energy / steps);
        out_json_num(&j, "sheet_coupling_s", (s->t_sheet - q->t_total) / steps);
        out_json_num(&j, "sheet_symbolic_s", q->t_symbolic); /* once per run */
    }
    int rc = out_json_end(&j, err);
    if (rc == DS_OK)
        rc = out_json_print(&j, fp, err);
    out_json_free(&j);
    return rc;
}

