/* bench_sheet_chol.c -- the sheet's Newton matrix factored and solved by the
 * own block sparse Cholesky and by SuiteSparse CHOLMOD (supernodal, its own
 * ordering) on the same matrix (include/sheet_solver.h, sheet_chol_pair).
 *
 *   bench_sheet_chol [reps] MESH ...    (MESH: sheet_g2i, meshes/sheet_g2i.msh)
 *
 * One JSON line per mesh: the one-off analysis of each (the own ordering and
 * symbolic factorisation; CHOLMOD's analysis includes the own block storage
 * it reads the matrix from), then factor + one solve, best and worst of reps
 * (default 7), own and CHOLMOD interleaved so that the machine's load hits
 * both alike, the ratio of the best times, and the factors' sizes. */
#include "sheet_solver.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int bench_mesh(const char *arg, int reps)
{
    char path[512];
    if (strchr(arg, '/'))
        snprintf(path, sizeof path, "%s", arg);
    else
        snprintf(path, sizeof path, "meshes/%s.msh", arg);
    sheet_chol_pair q;
    ds_err err = {0};
    if (sheet_chol_pair_open(&q, path, &err) != DS_OK) {
        fprintf(stderr, "bench_sheet_chol: %s\n", err.msg);
        return 1;
    }
    const int n = 3 * q.sh.nv;
    double *b = malloc(sizeof *b * n), best[2] = {INFINITY, INFINITY}, worst[2] = {0, 0};
    double fbest[2] = {INFINITY, INFINITY}, sbest[2] = {INFINITY, INFINITY};
    int rc = b ? 0 : 1;
    for (int rep = 0; rep < reps && rc == 0; rep++)
        for (int k = 0; k < 2; k++) {
            sheet_chol_pair_assemble(&q, k);
            for (int i = 0; i < n; i++)
                b[i] = q.sh.fixed[i] ? 0.0 : 1.0;
            double t0 = omp_get_wtime();
            rc |= sparse_chol_factor(&q.w[k].chol) != 0;
            double t1 = omp_get_wtime();
            sparse_chol_solve(&q.w[k].chol, b);
            double t = omp_get_wtime() - t0;
            sbest[k] = fmin(sbest[k], t - (t1 - t0));
            best[k] = fmin(best[k], t);
            worst[k] = fmax(worst[k], t);
            fbest[k] = fmin(fbest[k], t1 - t0);
        }
    if (rc == 0) {
        const sparse_chol *own = &q.w[0].chol;
        printf("{\"mesh\": \"%s\", \"n\": %d, \"threads\": %d, \"reps\": %d, "
               "\"own_analyse_s\": %.6f, \"cholmod_analyse_s\": %.6f, "
               "\"own_s\": %.6f, \"own_s_worst\": %.6f, \"own_factor_s\": %.6f, "
               "\"cholmod_s\": %.6f, \"cholmod_s_worst\": %.6f, \"cholmod_factor_s\": %.6f, "
               "\"own_solve_s\": %.6f, \"cholmod_solve_s\": %.6f, "
               "\"own_over_cholmod\": %.3f, \"own_factor_entries\": %.0f, "
               "\"cholmod_factor_entries\": %.0f, \"factor_over_solve_own\": %.1f, "
               "\"factor_over_solve_cholmod\": %.1f}\n",
               arg, n, omp_get_max_threads(), reps, q.w[0].prof.t_symbolic,
               q.w[1].prof.t_symbolic, best[0], worst[0], fbest[0], best[1], worst[1],
               fbest[1], sbest[0], sbest[1], best[0] / best[1], 9.0 * own->nnz + 6.0 * own->nb,
               sparse_chol_cm_entries(&q.w[1].chol), sparse_chol_factor_over_solve(own),
               sparse_chol_factor_over_solve(&q.w[1].chol));
    } else {
        fprintf(stderr, "bench_sheet_chol: %s: a factorisation failed\n", arg);
    }
    free(b);
    sheet_chol_pair_close(&q);
    return rc;
}

int main(int argc, char **argv)
{
    int reps = 7, first = 1, rc = 0;
    if (argc > 1 && atoi(argv[1]) > 0) {
        reps = atoi(argv[1]);
        first = 2;
    }
    for (int a = first; a < argc; a++)
        rc |= bench_mesh(argv[a], reps);
    return rc;
}
