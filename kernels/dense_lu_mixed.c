/* dense_lu_mixed.c -- mixed-precision solve (kernels/dense_lu.h): factors in
 * single precision (twice the GEMM rate of double), residuals in double,
 * classic iterative refinement, GMRES-IR where classic refinement stalls
 * (Carson & Higham, SIAM J. Sci. Comput. 40 (2018) A817). */
#include <cblas.h>
#include <float.h>
#include <math.h>
#include <omp.h>
#include <stddef.h>

#include "dense_lu.h"

/* Classic refinement counts as stalled when a correction reduces the
 * residual by less than this factor (its rate is ~ kappa(A) u_single). */
#define DENSE_LU_IR_STALL 0.5
/* GMRES-IR: at most this many inner iterations per correction, stopped when
 * the preconditioned residual has fallen by DENSE_LU_GMRES_TOL. */
#define DENSE_LU_GMRES_M 30
#define DENSE_LU_GMRES_TOL 1e-10
/* Below this order the rounding to float runs on the calling thread: the
 * region's barrier costs more than the pass (n = 1037: 13 MB, ~1-2 ms). */
#define DENSE_LU_CONVERT_PAR 2048

size_t dense_lu_mixed_work(int n)
{
    size_t m = DENSE_LU_GMRES_M;
    size_t nn = n > 0 ? (size_t)n : 1;
    /* r, d, w, float scratch (n floats in n doubles), V (m+1 vectors),
     * Hessenberg (m+1) x m, Givens c, s and the rhs g */
    return nn * (4 + m + 1) + (m + 1) * m + 3 * (m + 1);
}

static double norm_inf(int n, const double *v)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s = fmax(s, fabs(v[i]));
    return s;
}

/* A -> LUs (float, leading dimension n) and |op(A)|_inf in one pass. */
static double convert_and_norm(int trans, int n, const double *A, int lda, float *LUs)
{
    double anorm = 0;
    if (trans) { /* |A^T|_inf: largest column sum */
#pragma omp parallel for schedule(static) reduction(max : anorm) if (n >= DENSE_LU_CONVERT_PAR)
        for (int j = 0; j < n; j++) {
            const double *a = A + (size_t)j * lda;
            float *s = LUs + (size_t)j * n;
            double sum = 0;
            for (int i = 0; i < n; i++) {
                s[i] = (float)a[i];
                sum += fabs(a[i]);
            }
            anorm = fmax(anorm, sum);
        }
    } else { /* |A|_inf: largest row sum, by blocks of rows */
        enum { RB = 256 };
#pragma omp parallel for schedule(static) reduction(max : anorm) if (n >= DENSE_LU_CONVERT_PAR)
        for (int i0 = 0; i0 < n; i0 += RB) {
            int i1 = i0 + RB < n ? i0 + RB : n;
            double sum[RB] = {0};
            for (int j = 0; j < n; j++) {
                const double *a = A + (size_t)j * lda;
                float *s = LUs + (size_t)j * n;
                for (int i = i0; i < i1; i++) {
                    s[i] = (float)a[i];
                    sum[i - i0] += fabs(a[i]);
                }
            }
            for (int i = 0; i < i1 - i0; i++)
                anorm = fmax(anorm, sum[i]);
        }
    }
    return anorm;
}

/* v <- M^-1 v with the single factors, v scaled by |v|_inf on the way so
 * that neither the rounding to float nor the solve under- or overflows. */
static void precond(char trans, int n, const float *LUs, const int *ipiv, double *v,
                    float *vs)
{
    double s = norm_inf(n, v);
    if (s == 0 || !isfinite(s))
        return;
    for (int i = 0; i < n; i++)
        vs[i] = (float)(v[i] / s);
    dense_lu_sgetrs(trans, n, 1, LUs, n, ipiv, vs, n);
    for (int i = 0; i < n; i++)
        v[i] = s * (double)vs[i];
}

/* r <- b - op(A) x; returns |r|_inf. */
static double residual(int tr, int n, const double *A, int lda, const double *b,
                       const double *x, double *r)
{
    for (int i = 0; i < n; i++)
        r[i] = b[i];
    cblas_dgemv(CblasColMajor, tr ? CblasTrans : CblasNoTrans, n, n, -1, A, lda, x, 1, 1, r, 1);
    return norm_inf(n, r);
}

/* d ~ op(A)^-1 r by GMRES on M^-1 op(A) d = M^-1 r from d = 0, modified
 * Gram-Schmidt, Givens rotations; everything in double but M^-1. */
static void gmres_correction(char trans, int n, const double *A, int lda, const float *LUs,
                             const int *ipiv, const double *r, double *d, double *work)
{
    const int m = DENSE_LU_GMRES_M;
    int tr = trans == 'T' || trans == 't';
    double *w = work;
    float *vs = (float *)(work + n);
    double *V = work + 2 * (size_t)n;
    double *H = V + (size_t)(m + 1) * n, *cs = H + (size_t)(m + 1) * m, *sn = cs + m + 1,
           *g = sn + m + 1;
    for (int i = 0; i < n; i++)
        V[i] = r[i];
    precond(trans, n, LUs, ipiv, V, vs);
    double beta = cblas_dnrm2(n, V, 1);
    for (int i = 0; i < n; i++)
        d[i] = 0;
    if (beta == 0 || !isfinite(beta))
        return;
    cblas_dscal(n, 1 / beta, V, 1);
    for (int k = 0; k <= m; k++)
        g[k] = 0;
    g[0] = beta;
    int k = 0;
    while (k < m) {
        double *vk = V + (size_t)k * n, *vn = vk + n, *h = H + (size_t)k * (m + 1);
        cblas_dgemv(CblasColMajor, tr ? CblasTrans : CblasNoTrans, n, n, 1, A, lda, vk, 1, 0, w,
                    1);
        precond(trans, n, LUs, ipiv, w, vs);
        for (int i = 0; i <= k; i++) {
            h[i] = cblas_ddot(n, w, 1, V + (size_t)i * n, 1);
            cblas_daxpy(n, -h[i], V + (size_t)i * n, 1, w, 1);
        }
        h[k + 1] = cblas_dnrm2(n, w, 1);
        for (int i = 0; i < k; i++) {
            double t = cs[i] * h[i] + sn[i] * h[i + 1];
            h[i + 1] = -sn[i] * h[i] + cs[i] * h[i + 1];
            h[i] = t;
        }
        double rr = hypot(h[k], h[k + 1]);
        int breakdown = !(rr > 0);
        cs[k] = breakdown ? 1 : h[k] / rr;
        sn[k] = breakdown ? 0 : h[k + 1] / rr;
        double hk1 = h[k + 1];
        h[k] = breakdown ? h[k] : rr;
        h[k + 1] = 0;
        g[k + 1] = -sn[k] * g[k];
        g[k] = cs[k] * g[k];
        k++;
        if (breakdown || hk1 == 0 || fabs(g[k]) <= DENSE_LU_GMRES_TOL * beta)
            break;
        for (int i = 0; i < n; i++)
            vn[i] = w[i] / hk1;
    }
    /* y = H^-1 g (upper triangular k x k), d = V y */
    for (int i = k - 1; i >= 0; i--) {
        double s = g[i];
        for (int j = i + 1; j < k; j++)
            s -= H[(size_t)j * (m + 1) + i] * g[j];
        double hii = H[(size_t)i * (m + 1) + i];
        g[i] = hii != 0 ? s / hii : 0;
    }
    cblas_dgemv(CblasColMajor, CblasNoTrans, n, k, 1, V, n, g, 1, 0, d, 1);
}

static int refine(char trans, int n, const double *A, int lda, const float *LUs,
                  const int *ipiv, const double *b, double *x, double *work, double anorm,
                  double tol, int maxit);

int dense_lu_mixed_solve(char trans, int n, const double *A, int lda, float *LUs, int *ipiv,
                         const double *b, double *x, double *work, double anorm_inf,
                         double tol, int maxit)
{
    int tr = trans == 'T' || trans == 't';
    if ((!tr && trans != 'N' && trans != 'n') || n < 0 || lda < (n > 1 ? n : 1) || maxit < 0)
        return -3;
    if (n == 0)
        return 0;
    if (!A || !LUs || !ipiv || !b || !x || !work)
        return -3;
    double anorm = convert_and_norm(tr, n, A, lda, LUs);
    if (anorm_inf >= 0)
        anorm = anorm_inf;
    for (int i = 0; i < n; i++)
        x[i] = 0;
    if (dense_lu_sgetrf(n, LUs, n, ipiv) != 0)
        return -2;
    /* The refinement's BLAS-2 calls (DGEMV, STRSV: memory-bound, ~1 ms at
     * n = 1037) on this thread only: an OpenBLAS call from serial code opens
     * a parallel region of omp_get_max_threads() threads whose barrier spins,
     * which costs more than the second core gives whenever that core is
     * shared (docs/kernels.md, "The schedule"). */
    int nthr = omp_get_max_threads();
    omp_set_num_threads(1);
    int rc = refine(trans, n, A, lda, LUs, ipiv, b, x, work, anorm, tol, maxit);
    omp_set_num_threads(nthr);
    return rc;
}

/* Refinement from the single factors (dense_lu_mixed_solve). */
static int refine(char trans, int n, const double *A, int lda, const float *LUs,
                  const int *ipiv, const double *b, double *x, double *work, double anorm,
                  double tol, int maxit)
{
    int tr = trans == 'T' || trans == 't';
    double *r = work, *d = work + n, *gw = work + 2 * (size_t)n;
    float *vs = (float *)(work + 2 * (size_t)n);
    double bn = norm_inf(n, b);
    for (int i = 0; i < n; i++)
        x[i] = b[i];
    precond(trans, n, LUs, ipiv, x, vs);
    int gmres = 0;
    double rprev = INFINITY;
    for (int it = 0;; it++) {
        double rn = residual(tr, n, A, lda, b, x, r);
        double xn = norm_inf(n, x);
        if (!isfinite(rn) || !isfinite(xn))
            return -1;
        if (rn <= tol * (anorm * xn + bn))
            return it;
        if (it == maxit)
            return -1;
        if (rn > DENSE_LU_IR_STALL * rprev) {
            if (gmres)
                return -1; /* GMRES-IR stalls too: the caller factors in double */
            gmres = 1;
        }
        rprev = rn;
        if (gmres) {
            gmres_correction(trans, n, A, lda, LUs, ipiv, r, d, gw);
        } else {
            for (int i = 0; i < n; i++)
                d[i] = r[i];
            precond(trans, n, LUs, ipiv, d, vs);
        }
        for (int i = 0; i < n; i++)
            x[i] += d[i];
    }
}
