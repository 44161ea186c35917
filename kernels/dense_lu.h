/* dense_lu.h -- dense LU with partial pivoting (column-major, LAPACK
 * semantics), double and single precision, and a mixed-precision solve.
 *
 * TEMPORARY COPY of the API agreed with the kernel branch `lu`: the lead
 * takes that branch's kernels/dense_lu.h at the merge (this file and
 * kernels/dense_lu_shim.c, which implements it by LAPACKE, go). */
#ifndef DS_DENSE_LU_H
#define DS_DENSE_LU_H

#include <stddef.h>

/* A (n x n, leading dimension lda) <- its LU factors; ipiv 1-based.
 * 0 success, k > 0: U(k,k) = 0 (singular), < 0: argument -k invalid. */
int dense_lu_dgetrf(int n, double *A, int lda, int *ipiv);
int dense_lu_dgetrf_ref(int n, double *A, int lda, int *ipiv); /* LAPACKE_dgetrf */
/* B (n x nrhs) <- op(A)^-1 B from the factors, trans 'N' or 'T'. */
int dense_lu_dgetrs(char trans, int n, int nrhs, const double *LU, int lda, const int *ipiv,
                    double *B, int ldb);
int dense_lu_dgetrs_ref(char trans, int n, int nrhs, const double *LU, int lda,
                        const int *ipiv, double *B, int ldb);
int dense_lu_sgetrf(int n, float *A, int lda, int *ipiv);
int dense_lu_sgetrs(char trans, int n, int nrhs, const float *LU, int lda, const int *ipiv,
                    float *B, int ldb);
/* doubles of work dense_lu_mixed_solve needs */
size_t dense_lu_mixed_work(int n);
/* x solves op(A) x = b to |b - op(A) x|_inf <= tol (|A|_inf |x|_inf + |b|_inf)
 * from single-precision factors of A (into LUs, leading dimension n, and
 * ipiv) and refinement in double.  Returns the number of corrections >= 0,
 * -1 not reached within maxit or diverged (the caller falls back to
 * double), -2 the single factors are singular.  anorm_inf < 0: computed. */
int dense_lu_mixed_solve(char trans, int n, const double *A, int lda, float *LUs, int *ipiv,
                         const double *b, double *x, double *work, double anorm_inf, double tol,
                         int maxit);

#endif
