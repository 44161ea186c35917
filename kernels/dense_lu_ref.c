/* dense_lu_ref.c -- reference twins of kernels/dense_lu.c: LAPACKE's
 * getrf/getrs (OpenBLAS's own parallel recursive LU).  Same contract. */
#include <lapacke.h>

#include "dense_lu.h"

int dense_lu_dgetrf_ref(int n, double *A, int lda, int *ipiv)
{
    if (n == 0)
        return 0;
    return LAPACKE_dgetrf(LAPACK_COL_MAJOR, n, n, A, lda, ipiv);
}

int dense_lu_sgetrf_ref(int n, float *A, int lda, int *ipiv)
{
    if (n == 0)
        return 0;
    return LAPACKE_sgetrf(LAPACK_COL_MAJOR, n, n, A, lda, ipiv);
}

int dense_lu_dgetrs_ref(char trans, int n, int nrhs, const double *LU, int lda,
                        const int *ipiv, double *B, int ldb)
{
    if (n == 0 || nrhs == 0)
        return 0;
    return LAPACKE_dgetrs(LAPACK_COL_MAJOR, trans, n, nrhs, LU, lda, ipiv, B, ldb);
}

int dense_lu_sgetrs_ref(char trans, int n, int nrhs, const float *LU, int lda, const int *ipiv,
                        float *B, int ldb)
{
    if (n == 0 || nrhs == 0)
        return 0;
    return LAPACKE_sgetrs(LAPACK_COL_MAJOR, trans, n, nrhs, LU, lda, ipiv, B, ldb);
}
