/* dense_lu.h -- dense LU with partial pivoting of the enhanced system
 * (paper Eq. dynamic_enhanced; include/system.h), tuned for a few cores, its
 * LAPACKE reference twin, and a mixed-precision solve.
 *
 * Contract (tuned kernel and twin alike):
 *   layout   column-major, A(i,j) = A[i + j*lda], lda >= max(1,n).  A row-major
 *            matrix K is the column-major K^T: factor it and solve with 'T'.
 *   getrf    P A = L U in place (L unit lower, U upper), LAPACK semantics:
 *            ipiv[k] is 1-based, row k was swapped with row ipiv[k]-1 (in
 *            order k = 0..n-1).  Returns 0; k > 0 if U(k,k) (1-based) is exactly
 *            zero -- the factorisation is still completed, nothing is divided
 *            by it and no NaN is produced; < 0: argument -k is invalid.
 *   getrs    solves op(A) X = B with the factors, trans 'N' (A) or 'T' (A^T),
 *            B column-major n x nrhs, ldb >= max(1,n); 0 or < 0 (bad argument).
 *   any n    n = 0 (no-op), 1, below or not a multiple of the block size.
 *   threads  the tuned getrf opens one OpenMP region of omp_get_max_threads()
 *            threads, at most omp_get_num_procs(), one below n = 256, with
 *            fewer than 3 panels or inside an active region; inside it
 *            OpenBLAS runs one thread per call and threads wait by spinning
 *            briefly, then asleep (a futex), never at an OpenMP barrier.  Its
 *            factors are bitwise the same for any thread count (a fixed task
 *            sequence; see docs/kernels.md, "The schedule").
 *   accuracy backward stable as LAPACK's dgetrf: same pivot rule (first
 *            largest |a| of the column), so the factors agree with the twin's
 *            to rounding unless two pivot candidates tie to rounding.
 */
#ifndef DS_DENSE_LU_H
#define DS_DENSE_LU_H

#include <stddef.h>

/* Tuned: blocked right-looking LU with look-ahead (kernels/dense_lu.c). */
int dense_lu_dgetrf(int n, double *A, int lda, int *ipiv);
/* Twin: LAPACKE_dgetrf (kernels/dense_lu_ref.c). */
int dense_lu_dgetrf_ref(int n, double *A, int lda, int *ipiv);

int dense_lu_dgetrs(char trans, int n, int nrhs, const double *LU, int lda, const int *ipiv,
                    double *B, int ldb);
int dense_lu_dgetrs_ref(char trans, int n, int nrhs, const double *LU, int lda,
                        const int *ipiv, double *B, int ldb);

/* The same kernel in single precision (and LAPACKE twins for the tests). */
int dense_lu_sgetrf(int n, float *A, int lda, int *ipiv);
int dense_lu_sgetrs(char trans, int n, int nrhs, const float *LU, int lda, const int *ipiv,
                    float *B, int ldb);
int dense_lu_sgetrf_ref(int n, float *A, int lda, int *ipiv);
int dense_lu_sgetrs_ref(char trans, int n, int nrhs, const float *LU, int lda, const int *ipiv,
                        float *B, int ldb);

/* Mixed precision (kernels/dense_lu_mixed.c): x solves op(A) x = b to the
 * normwise backward error
 *     |b - op(A) x|_inf <= tol (|A|_inf |x|_inf + |b|_inf)
 * from single-precision factors of A, computed here into LUs (n*n floats,
 * leading dimension n) and ipiv (n), and iterative refinement with residuals
 * in double: classic refinement (x += U^-1 L^-1 P r in single), and where it
 * stalls (the residual falls by less than DENSE_LU_IR_STALL per correction)
 * GMRES-IR: each correction solves op(A) d = r by GMRES in double (at most
 * 30 steps, no restart), left-preconditioned by the single factors.
 *   work       at least dense_lu_mixed_work(n) doubles.
 *   anorm_inf  |op(A)|_inf, or < 0 to compute it here.
 *   maxit      corrections allowed (each GMRES-IR correction counts one).
 *   returns    the number of corrections (>= 0) on success; -1 if tol was not
 *              reached in maxit corrections or the iteration diverged (the
 *              caller then factors in double); -2 if the single factors are
 *              singular; -3 on a bad argument.  x holds the last iterate
 *              (zero if the factors are singular).
 *   threads    sgetrf as above; the rounding to float uses the OpenMP threads
 *              from n = 2048; the refinement (DGEMV, STRSV) runs on the calling
 *              thread (omp_set_num_threads(1) around it, restored after). */
size_t dense_lu_mixed_work(int n);
int dense_lu_mixed_solve(char trans, int n, const double *A, int lda, float *LUs, int *ipiv,
                         const double *b, double *x, double *work, double anorm_inf,
                         double tol, int maxit);

#endif
