/* dense_lu.c -- tuned dense LU with partial pivoting (kernels/dense_lu.h):
 * blocked right-looking with look-ahead, recursive panel, trailing updates by
 * OpenBLAS GEMM/TRSM on one thread per call.  The algorithm is written once
 * in dense_lu_tmpl.h and instantiated here for double and float. */
#include <cblas.h>
#include <lapacke.h>
#include <float.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "blocking.h"
#include "dense_lu.h"

#ifdef LIKWID_PERFMON
#include <likwid-marker.h>
#else
#define LIKWID_MARKER_START(region) ((void)0)
#define LIKWID_MARKER_STOP(region) ((void)0)
#endif

#define LU_T double
#define LU_S(f) f##_d
#define LU_GEMM cblas_dgemm
#define LU_TRSM cblas_dtrsm
#define LU_TRSV cblas_dtrsv
#define LU_TRTRI LAPACKE_dtrtri_work
#define LU_SFMIN DBL_MIN
#define LU_U uint64_t
#define LU_ABS_MASK 0x7fffffffffffffffULL
#define LU_NB DENSE_LU_NB
#define LU_COLS DENSE_LU_COLS
#include "dense_lu_tmpl.h"
#undef LU_T
#undef LU_S
#undef LU_GEMM
#undef LU_TRSM
#undef LU_TRSV
#undef LU_TRTRI
#undef LU_SFMIN
#undef LU_U
#undef LU_ABS_MASK
#undef LU_NB
#undef LU_COLS

#define LU_T float
#define LU_S(f) f##_s
#define LU_GEMM cblas_sgemm
#define LU_TRSM cblas_strsm
#define LU_TRSV cblas_strsv
#define LU_TRTRI LAPACKE_strtri_work
#define LU_SFMIN FLT_MIN
#define LU_U uint32_t
#define LU_ABS_MASK 0x7fffffffU
#define LU_NB DENSE_LU_NB_S
#define LU_COLS DENSE_LU_COLS_S
#include "dense_lu_tmpl.h"

static int check_args(int n, const void *A, int lda, const int *ipiv)
{
    if (n < 0)
        return -1;
    if (n > 0 && !A)
        return -2;
    if (lda < (n > 1 ? n : 1))
        return -3;
    if (n > 0 && !ipiv)
        return -4;
    return 0;
}

static int check_rs_args(char trans, int n, int nrhs, const void *LU, int lda, const int *ipiv,
                         const void *B, int ldb)
{
    if (trans != 'N' && trans != 'n' && trans != 'T' && trans != 't')
        return -1;
    if (n < 0)
        return -2;
    if (nrhs < 0)
        return -3;
    if (n > 0 && !LU)
        return -4;
    if (lda < (n > 1 ? n : 1))
        return -5;
    if (n > 0 && !ipiv)
        return -6;
    if (n > 0 && nrhs > 0 && !B)
        return -7;
    if (ldb < (n > 1 ? n : 1))
        return -8;
    return 0;
}

/* 1-based LAPACK pivots of the public face, 0-based ones inside. */
static void pivots_to_lapack(int n, int *ipiv)
{
    for (int k = 0; k < n; k++)
        ipiv[k] += 1;
}

int dense_lu_dgetrf(int n, double *A, int lda, int *ipiv)
{
    int rc = check_args(n, A, lda, ipiv);
    if (rc != 0 || n == 0)
        return rc;
    int info = getrf_d(n, A, lda, ipiv);
    pivots_to_lapack(n, ipiv);
    return info;
}

int dense_lu_sgetrf(int n, float *A, int lda, int *ipiv)
{
    int rc = check_args(n, A, lda, ipiv);
    if (rc != 0 || n == 0)
        return rc;
    int info = getrf_s(n, A, lda, ipiv);
    pivots_to_lapack(n, ipiv);
    return info;
}

int dense_lu_dgetrs(char trans, int n, int nrhs, const double *LU, int lda, const int *ipiv,
                    double *B, int ldb)
{
    int rc = check_rs_args(trans, n, nrhs, LU, lda, ipiv, B, ldb);
    if (rc != 0 || n == 0 || nrhs == 0)
        return rc;
    getrs_d(trans == 'T' || trans == 't', n, nrhs, LU, lda, ipiv, B, ldb);
    return 0;
}

int dense_lu_sgetrs(char trans, int n, int nrhs, const float *LU, int lda, const int *ipiv,
                    float *B, int ldb)
{
    int rc = check_rs_args(trans, n, nrhs, LU, lda, ipiv, B, ldb);
    if (rc != 0 || n == 0 || nrhs == 0)
        return rc;
    getrs_s(trans == 'T' || trans == 't', n, nrhs, LU, lda, ipiv, B, ldb);
    return 0;
}
