/* dense_lu_shim.c -- TEMPORARY: kernels/dense_lu.h by LAPACKE, so that the
 * branch `luint` builds before the tuned kernel of branch `lu` lands.  The
 * lead deletes this file at the merge. */
#include "dense_lu.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

int dense_lu_dgetrf_ref(int n, double *A, int lda, int *ipiv)
{
    return (int)LAPACKE_dgetrf(LAPACK_COL_MAJOR, n, n, A, lda, ipiv);
}

int dense_lu_dgetrf(int n, double *A, int lda, int *ipiv)
{
    return dense_lu_dgetrf_ref(n, A, lda, ipiv);
}

int dense_lu_dgetrs_ref(char trans, int n, int nrhs, const double *LU, int lda,
                        const int *ipiv, double *B, int ldb)
{
    return (int)LAPACKE_dgetrs(LAPACK_COL_MAJOR, trans, n, nrhs, LU, lda, ipiv, B, ldb);
}

int dense_lu_dgetrs(char trans, int n, int nrhs, const double *LU, int lda, const int *ipiv,
                    double *B, int ldb)
{
    return dense_lu_dgetrs_ref(trans, n, nrhs, LU, lda, ipiv, B, ldb);
}

int dense_lu_sgetrf(int n, float *A, int lda, int *ipiv)
{
    return (int)LAPACKE_sgetrf(LAPACK_COL_MAJOR, n, n, A, lda, ipiv);
}

int dense_lu_sgetrs(char trans, int n, int nrhs, const float *LU, int lda, const int *ipiv,
                    float *B, int ldb)
{
    return (int)LAPACKE_sgetrs(LAPACK_COL_MAJOR, trans, n, nrhs, LU, lda, ipiv, B, ldb);
}

size_t dense_lu_mixed_work(int n) { return 2 * (size_t)n; }

int dense_lu_mixed_solve(char trans, int n, const double *A, int lda, float *LUs, int *ipiv,
                         const double *b, double *x, double *work, double anorm_inf, double tol,
                         int maxit)
{
    int tr = trans == 'T' || trans == 't';
    if (anorm_inf < 0) {
        anorm_inf = 0;
        for (int i = 0; i < n; i++) {
            double s = 0;
            for (int j = 0; j < n; j++)
                s += fabs(tr ? A[(size_t)i * lda + j] : A[(size_t)j * lda + i]);
            anorm_inf = fmax(anorm_inf, s);
        }
    }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            LUs[(size_t)j * n + i] = (float)A[(size_t)j * lda + i];
    if (dense_lu_sgetrf(n, LUs, n, ipiv) != 0)
        return -2;
    double *r = work;
    float *rs = (float *)(work + n);
    double bn = 0;
    for (int i = 0; i < n; i++) {
        bn = fmax(bn, fabs(b[i]));
        rs[i] = (float)b[i];
    }
    dense_lu_sgetrs(trans, n, 1, LUs, n, ipiv, rs, n);
    for (int i = 0; i < n; i++)
        x[i] = rs[i];
    double rprev = INFINITY;
    for (int it = 0;; it++) {
        for (int i = 0; i < n; i++)
            r[i] = b[i];
        cblas_dgemv(CblasColMajor, tr ? CblasTrans : CblasNoTrans, n, n, -1.0, A, lda, x, 1, 1.0,
                    r, 1);
        double rn = 0, xn = 0;
        for (int i = 0; i < n; i++) {
            rn = fmax(rn, fabs(r[i]));
            xn = fmax(xn, fabs(x[i]));
        }
        if (!(rn == rn) || !(xn < INFINITY))
            return -1;
        if (rn <= tol * (anorm_inf * xn + bn))
            return it;
        if (it >= maxit || !(rn < 0.5 * rprev))
            return -1;
        rprev = rn;
        /* scaled to |r|_inf = 1: no underflow in single precision */
        for (int i = 0; i < n; i++)
            rs[i] = (float)(r[i] / rn);
        dense_lu_sgetrs(trans, n, 1, LUs, n, ipiv, rs, n);
        for (int i = 0; i < n; i++)
            x[i] += rn * rs[i];
    }
}
