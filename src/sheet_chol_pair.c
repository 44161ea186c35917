/* sheet_chol_pair.c -- the sheet's Newton matrix in both sparse Cholesky
 * back ends (include/sheet_solver.h, sheet_chol_pair): the shared set-up of
 * the agreement test (tests/test_cholmod.c) and the benchmark
 * (bench/bench_sheet_chol.c). */
#include "sheet_solver.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "step.h"

void sheet_chol_pair_close(sheet_chol_pair *q)
{
    sheet_solver_free(&q->w[0]);
    sheet_solver_free(&q->w[1]);
    sheet_sim_free(&q->sh);
    free(q->prox);
    memset(q, 0, sizeof *q);
}

int sheet_chol_pair_open(sheet_chol_pair *q, const char *path, ds_err *err)
{
    memset(q, 0, sizeof *q);
    ds_params p;
    params_defaults(&p);
    p.protocol = PROTO_CLAMPED;
    snprintf(p.sheet_mesh, sizeof p.sheet_mesh, "%s", path);
    DS_TRY(sheet_sim_init(&q->sh, &p, err));
    sheet_sim *s = &q->sh;
    int rc = sheet_solver_init(&q->w[0], s, SPARSE_CHOL_OWN, err);
    if (rc == DS_OK)
        rc = sheet_solver_init(&q->w[1], s, SPARSE_CHOL_CHOLMOD, err);
    q->prox = malloc(sizeof *q->prox * (size_t)s->nv);
    if (rc == DS_OK && !q->prox)
        rc = ds_fail(err, DS_ENUMERIC, "sheet_chol_pair: out of memory");
    if (rc != DS_OK) {
        sheet_chol_pair_close(q);
        return rc;
    }
    /* the default coarse step, DT_IMPLICIT eta h_min with h_min ~ 0.13 */
    const double dt = DT_IMPLICIT * p.eta * 0.13;
    for (int v = 0; v < s->nv; v++) {
        q->prox[v] = s->friction[v] / dt;
        const double *X = s->x_ref + 3 * v;
        double r = hypot(X[0], X[1]), bump = exp(-r * r), ridge = exp(-pow((r - 1) / 0.15, 2));
        double u[3] = {2e-3 * X[0] * bump, 2e-3 * X[1] * bump, 0.02 * ridge - 0.01 * bump};
        for (int c = 0; c < 3; c++)
            if (!s->fixed[3 * v + c])
                s->x[3 * v + c] = X[c] + u[c];
    }
    return DS_OK;
}

void sheet_chol_pair_assemble(sheet_chol_pair *q, int k)
{
    sheet_solver_assemble(&q->w[k], q->sh.x, q->prox);
}
