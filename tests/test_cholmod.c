/* test_cholmod.c -- the two sparse Cholesky back ends of the sheet's Newton
 * matrix (include/sparse_chol.h: the own block factorisation and SuiteSparse
 * CHOLMOD, supernodal) on the same matrices, the sheets of the runs: coarse
 * sheet_g2i (the default) and sheet_r2 (the ring), fine sheet_r2f and
 * sheet_g4i (the paper's figures).  Both solve A x = b for the same b; they
 * must agree to rounding (relative difference bounded by the condition
 * number times eps, ~1e-12 here) with backward errors of a few eps. */
#include "sheet_solver.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* normwise backward error |A x - b| / (|A| |x| + |b|), max over rows */
static double backward_error(const sparse_chol *A, const double *x, const double *b, int n,
                             double *r, double *ax)
{
    double *absx = malloc(sizeof *absx * (size_t)n), be = 0.0;
    sparse_chol_times(A, x, r, 0);
    for (int i = 0; i < n; i++)
        absx[i] = fabs(x[i]);
    sparse_chol_times(A, absx, ax, 1);
    for (int i = 0; i < n; i++)
        be = fmax(be, fabs(r[i] - b[i]) / (ax[i] + fabs(b[i])));
    free(absx);
    return be;
}

static void agree(const char *name)
{
    char path[256];
    snprintf(path, sizeof path, "meshes/%s.msh", name);
    sheet_chol_pair q;
    ds_err err = {0};
    if (sheet_chol_pair_open(&q, path, &err) != DS_OK) {
        check(0, "cholmod_agrees", "%s: %s", name, err.msg);
        return;
    }
    const int n = 3 * q.sh.nv;
    double *b = malloc(sizeof *b * n), *x[2], *r = malloc(sizeof *r * n),
           *ax = malloc(sizeof *ax * n);
    srand(5);
    for (int i = 0; i < n; i++) /* zero on the prescribed rows, as in the solver */
        b[i] = q.sh.fixed[i] ? 0.0 : (double)rand() / RAND_MAX - 0.5;
    int rc[2];
    for (int k = 0; k < 2; k++) {
        sheet_chol_pair_assemble(&q, k);
        x[k] = malloc(sizeof *x[k] * n);
        memcpy(x[k], b, sizeof *b * n);
        rc[k] = sparse_chol_factor(&q.w[k].chol);
        sparse_chol_solve(&q.w[k].chol, x[k]);
    }
    /* CHOLMOD's storage still holds the matrix: both backward errors on it */
    double be[2], dev = 0.0, ref = 0.0;
    for (int k = 0; k < 2; k++)
        be[k] = backward_error(&q.w[1].chol, x[k], b, n, r, ax);
    for (int i = 0; i < n; i++) {
        dev = fmax(dev, fabs(x[0][i] - x[1][i]));
        ref = fmax(ref, fabs(x[1][i]));
    }
    check(rc[0] == 0 && rc[1] == 0 && dev <= 2e-11 * ref && be[0] < 1e-14 && be[1] < 1e-14,
          "cholmod_agrees",
          "%s (n %d): max |x_own - x_cholmod| / max |x| = %.1e (<= 2e-11), backward errors "
          "own %.1e, cholmod %.1e (< 1e-14)",
          name, n, dev / ref, be[0], be[1]);
    free(b), free(x[0]), free(x[1]), free(r), free(ax);
    sheet_chol_pair_close(&q);
}

/* Not positive definite: both back ends refuse (one diagonal entry < 0). */
static void both_refuse(void)
{
    sheet_chol_pair q;
    ds_err err = {0};
    if (sheet_chol_pair_open(&q, "meshes/sheet_g2i.msh", &err) != DS_OK) {
        check(0, "cholmod_refuses_indefinite", "%s", err.msg);
        return;
    }
    int v = q.sh.nv / 2, rc[2];
    for (int k = 0; k < 2; k++) {
        sheet_chol_pair_assemble(&q, k);
        sparse_chol_diag(&q.w[k].chol, v)[4] = -1.0;
        rc[k] = sparse_chol_factor(&q.w[k].chol);
    }
    check(rc[0] != 0 && rc[1] != 0, "cholmod_refuses_indefinite",
          "a negative diagonal entry: own %d, cholmod %d", rc[0], rc[1]);
    sheet_chol_pair_close(&q);
}

int main(void)
{
    agree("sheet_g2i");
    agree("sheet_r2");
    agree("sheet_r2f");
    agree("sheet_g4i");
    both_refuse();
    return test_summary();
}
