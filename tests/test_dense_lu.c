/* test_dense_lu.c -- the dense LU kernels (kernels/dense_lu.h): the tuned LU
 * against its LAPACKE twin on matrices that pivot and on the enhanced system
 * of the coarse clamped scene, singular matrices, the mixed-precision solve,
 * and the factors' independence of the thread count.
 *
 * Agreement bound.  A computed solution x_i is the exact solution of
 * (A + E_i) x_i = b with |E_i|_inf = eta_i |A|_inf, eta_i = |r_i|/(|A||x_i|)
 * (Rigal & Gaches), so x_1 - x_2 = A^-1 (E_2 x_2 - E_1 x_1) and
 *     |x_1 - x_2| / |x_2| <= kappa_inf(A) (eta_1 |x_1| + eta_2 |x_2|) / |x_2|.
 * eta_i is measured from a residual that is itself computed with an error
 * up to n eps |A||x|, so each eta_i is taken as measured + n eps; kappa comes
 * from LAPACK's estimator (dgecon), which is a lower bound, rarely short of
 * the true value by more than a factor 3 (Higham, ASNA section 15.3): the
 * bound used is 3 kappa_est (eta_1 + n eps) |x_1| + (eta_2 + n eps) |x_2|) / |x_2|. */
#include "bench_lu.h"
#include "dense_lu.h"
#include "lu_plan.h"
#include "testutil.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define EPS 2.220446049250313e-16

static double urand(unsigned long long *st)
{
    *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*st >> 11) / 9007199254740992.0 - 0.5;
}

static double vnorm(int n, const double *v)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s = fmax(s, fabs(v[i]));
    return s;
}

/* eta = |b - op(A) x|_inf / (|op(A)|_inf |x|_inf) */
static double eta(int tr, int n, const double *A, const double *x, const double *b)
{
    double *r = malloc(sizeof(double) * (size_t)n);
    memcpy(r, b, sizeof(double) * (size_t)n);
    cblas_dgemv(CblasColMajor, tr ? CblasTrans : CblasNoTrans, n, n, -1, A, n, x, 1, 1, r, 1);
    double an = LAPACKE_dlange(LAPACK_COL_MAJOR, tr ? '1' : 'I', n, n, A, n);
    double e = vnorm(n, r) / (an * vnorm(n, x));
    free(r);
    return e;
}

static int all_finite(size_t m, const double *v)
{
    for (size_t k = 0; k < m; k++)
        if (!isfinite(v[k]))
            return 0;
    return 1;
}

/* Factor A (column-major n x n) by the tuned LU and the twin, solve with
 * trans N and T, compare; name says which matrix. */
static void compare_with_twin(const char *name, int n, const double *A0, const double *b)
{
    size_t nn = (size_t)n * (size_t)n;
    double *F = malloc(sizeof(double) * nn), *G = malloc(sizeof(double) * nn);
    double *x = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
    int *pf = malloc(sizeof(int) * (size_t)n), *pg = malloc(sizeof(int) * (size_t)n);
    memcpy(F, A0, sizeof(double) * nn);
    memcpy(G, A0, sizeof(double) * nn);
    int inf = dense_lu_dgetrf(n, F, n, pf), ing = dense_lu_dgetrf_ref(n, G, n, pg);
    for (int tr = 0; tr < 2; tr++) {
        char t = tr ? 'T' : 'N';
        /* kappa_inf(op(A)): the inf-norm of A, the 1-norm of A^T */
        double anorm = LAPACKE_dlange(LAPACK_COL_MAJOR, tr ? '1' : 'I', n, n, A0, n), rc = 0;
        LAPACKE_dgecon(LAPACK_COL_MAJOR, tr ? '1' : 'I', n, G, n, anorm, &rc);
        double kappa = rc > 0 ? 1 / rc : INFINITY;
        memcpy(x, b, sizeof(double) * (size_t)n);
        memcpy(y, b, sizeof(double) * (size_t)n);
        int sf = dense_lu_dgetrs(t, n, 1, F, n, pf, x, n);
        int sg = dense_lu_dgetrs_ref(t, n, 1, G, n, pg, y, n);
        double ef = eta(tr, n, A0, x, b), eg = eta(tr, n, A0, y, b);
        double diff = 0;
        for (int i = 0; i < n; i++)
            diff = fmax(diff, fabs(x[i] - y[i]));
        double xn = vnorm(n, x), yn = vnorm(n, y);
        double bound = 3 * kappa * ((ef + n * EPS) * xn + (eg + n * EPS) * yn) / yn;
        int ok = inf == 0 && ing == 0 && sf == 0 && sg == 0 && ef <= 10 * n * EPS &&
                 diff / yn <= bound;
        check(ok, "lu_matches_twin",
              "%s n=%d trans %c: backward error/(n eps) %.3g (twin %.3g, limit 10), "
              "|x-x_twin|/|x_twin| %.3g <= bound %.3g (kappa_est %.3g)",
              name, n, t, ef / (n * EPS), eg / (n * EPS), diff / yn, bound, kappa);
    }
    free(F);
    free(G);
    free(x);
    free(y);
    free(pf);
    free(pg);
}

/* Uniform [-1/2, 1/2) entries: no dominant diagonal, every column pivots. */
static void random_matrices(unsigned long long *st)
{
    const int sizes[] = {1, 2, 7, 100, 192, 193, 500, 1037};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        int n = sizes[s];
        double *A = malloc(sizeof(double) * (size_t)n * (size_t)n);
        double *b = malloc(sizeof(double) * (size_t)n);
        for (size_t k = 0; k < (size_t)n * (size_t)n; k++)
            A[k] = urand(st);
        for (int i = 0; i < n; i++)
            b[i] = urand(st);
        compare_with_twin("random", n, A, b);
        free(A);
        free(b);
    }
}

/* Q1 diag(sigma) Q2 with Householder Q1, Q2 and sigma from 1 down to 1/kappa
 * geometrically: condition number kappa in the 2-norm. */
static void conditioned_matrix(int n, double kappa, unsigned long long *st, double *A)
{
    double *u = malloc(sizeof(double) * (size_t)n), *v = malloc(sizeof(double) * (size_t)n);
    double nu = 0, nv = 0;
    for (int i = 0; i < n; i++) {
        u[i] = urand(st);
        v[i] = urand(st);
        nu += u[i] * u[i];
        nv += v[i] * v[i];
    }
    for (int i = 0; i < n; i++) {
        u[i] /= sqrt(nu);
        v[i] /= sqrt(nv);
    }
    double *s = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++)
        s[i] = pow(kappa, -(double)i / (n - 1));
    /* (I - 2uu^T) S (I - 2vv^T) = S - 2u(S u)^T - 2(S v)v^T + 4 (u^T S v) u v^T */
    double usv = 0;
    for (int i = 0; i < n; i++)
        usv += u[i] * s[i] * v[i];
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            A[i + (size_t)j * n] = (i == j ? s[i] : 0) - 2 * u[i] * s[j] * u[j] -
                                   2 * s[i] * v[i] * v[j] + 4 * usv * u[i] * v[j];
    free(u);
    free(v);
    free(s);
}

/* The enhanced system of the coarse (n = 1037) or fine (n = 4092) clamped
 * scene's first step: K row-major is the column-major K^T; the physical
 * solve K x = b is 'T'. */
static void enhanced_matrix(int fine, double **K, double **b, int *n)
{
    ds_err err;
    memset(&err, 0, sizeof err);
    *K = *b = NULL;
    if (bench_lu_enhanced(fine, K, b, n, &err) != DS_OK)
        check(0, "enhanced_matrix", "%s clamped scene: %s", fine ? "fine" : "coarse", err.msg);
}

/* An exactly zero column j, a zero row, an exact rank-one matrix: info as
 * LAPACK (the first exactly zero U(k,k)), factors finite. */
static void singular_matrices(unsigned long long *st)
{
    const int n = 300;
    size_t nn = (size_t)n * n;
    double *A = malloc(sizeof(double) * nn), *G = malloc(sizeof(double) * nn);
    int *p = malloc(sizeof(int) * n);
    for (int c = 0; c < 3; c++) {
        for (size_t k = 0; k < nn; k++)
            A[k] = urand(st);
        const char *what;
        int expect;
        if (c == 0) {
            what = "zero column 250";
            for (int i = 0; i < n; i++)
                A[i + 250 * (size_t)n] = 0;
            expect = 251;
        } else if (c == 1) {
            what = "zero row 17";
            for (int j = 0; j < n; j++)
                A[17 + (size_t)j * n] = 0;
            expect = n;
        } else {
            what = "exact rank one (small integers)";
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++)
                    A[i + (size_t)j * n] = (double)((i % 5) - 2) * (double)((j % 3) + 1);
            expect = 2;
        }
        memcpy(G, A, sizeof(double) * nn);
        int info = dense_lu_dgetrf(n, A, n, p), info_twin = dense_lu_dgetrf_ref(n, G, n, p);
        check(info == expect && info == info_twin && all_finite(nn, A), "singular_reports_info",
              "%s: info %d (expected %d, twin %d), factors finite %d", what, info, expect,
              info_twin, all_finite(nn, A));
    }
    free(A);
    free(G);
    free(p);
}

static void bad_arguments(void)
{
    double a[4] = {1, 2, 3, 4};
    int p[2];
    int r1 = dense_lu_dgetrf(-1, a, 2, p), r2 = dense_lu_dgetrf(2, a, 1, p);
    int r3 = dense_lu_dgetrs('X', 2, 1, a, 2, p, a, 2), r4 = dense_lu_dgetrf(0, NULL, 1, NULL);
    check(r1 < 0 && r2 < 0 && r3 < 0 && r4 == 0, "bad_arguments_are_refused",
          "n=-1 -> %d, lda<n -> %d, trans 'X' -> %d, n=0 -> %d", r1, r2, r3, r4);
}

/* The planner (lu_plan.h): a plan is measured once, appended to the cache
 * file as one line, and read back (same path, same times) by the next call;
 * another bucket is measured anew. */
static void plan_is_remembered(void)
{
    char file[] = "/tmp/ds_lu_plan_XXXXXX";
    int fd = mkstemp(file);
    if (fd >= 0)
        close(fd);
    setenv("DROPSHEET_LU_PLAN", file, 1);
    lu_plan a, b, c;
    int m1 = 0, m2 = 1, m3 = 0;
    int ok_path = !strcmp(lu_plan_cache(), file);
    lu_plan_get(300, &a, &m1);
    lu_plan_get(290, &b, &m2); /* same bucket (16) */
    lu_plan_get(700, &c, &m3);
    int lines = 0, ch;
    FILE *f = fopen(file, "r");
    while (f && (ch = fgetc(f)) != EOF)
        lines += ch == '\n';
    if (f)
        fclose(f);
    int same = a.path == b.path && a.dpath == b.dpath && a.n == b.n &&
               !memcmp(a.t, b.t, sizeof a.t);
    check(ok_path && m1 == 1 && m2 == 0 && same && m3 == 1 && lines == 2 &&
              a.bucket == lu_plan_bucket(290) && c.bucket != a.bucket,
          "plan_is_remembered",
          "cache %s: n 300 measured %d (%s; own %.2g s, mixed %.2g s, dgetrf %.2g s), n 290 "
          "from the cache %d, same plan %d, n 700 (bucket %d) measured %d, %d lines",
          ok_path ? "used" : "NOT used", m1, lu_path_name(a.path), a.t[0], a.t[1], a.t[2],
          !m2, same, c.bucket, m3, lines);
    unlink(file);
    unsetenv("DROPSHEET_LU_PLAN");
}

/* Factors bitwise the same on 1 and 2 threads (fixed column blocks). */
static void threads_give_same_factors(unsigned long long *st)
{
    const int n = 1037;
    size_t nn = (size_t)n * n;
    double *A = malloc(sizeof(double) * nn), *F1 = malloc(sizeof(double) * nn),
           *F2 = malloc(sizeof(double) * nn);
    int *p1 = malloc(sizeof(int) * n), *p2 = malloc(sizeof(int) * n);
    float *S1 = malloc(sizeof(float) * nn), *S2 = malloc(sizeof(float) * nn);
    int *q1 = malloc(sizeof(int) * n), *q2 = malloc(sizeof(int) * n);
    for (size_t k = 0; k < nn; k++)
        A[k] = urand(st);
    int saved = omp_get_max_threads();
    memcpy(F1, A, sizeof(double) * nn);
    memcpy(F2, A, sizeof(double) * nn);
    for (size_t k = 0; k < nn; k++)
        S1[k] = S2[k] = (float)A[k];
    omp_set_num_threads(1);
    dense_lu_dgetrf(n, F1, n, p1);
    dense_lu_sgetrf(n, S1, n, q1);
    omp_set_num_threads(2);
    dense_lu_dgetrf(n, F2, n, p2);
    dense_lu_sgetrf(n, S2, n, q2);
    omp_set_num_threads(saved);
    int same = !memcmp(F1, F2, sizeof(double) * nn) && !memcmp(p1, p2, sizeof(int) * n);
    int same_s = !memcmp(S1, S2, sizeof(float) * nn) && !memcmp(q1, q2, sizeof(int) * n);
    check(same && same_s, "threads_give_same_factors",
          "n=%d: double factors 1 vs 2 threads bitwise equal %d, single %d", n, same, same_s);
    free(A);
    free(F1);
    free(F2);
    free(p1);
    free(p2);
    free(S1);
    free(S2);
    free(q1);
    free(q2);
}

/* The mixed solve against the acceptance of the double LU (1e-12
 * normwise, REFINE_TOL in src/system.c); returns its code. */
static int mixed(const char *name, char t, int n, const double *A, const double *b, double tol,
                 int maxit, int expect_ok)
{
    size_t nn = (size_t)n * n;
    float *LUs = malloc(sizeof(float) * nn);
    int *p = malloc(sizeof(int) * n);
    double *x = malloc(sizeof(double) * n), *w = malloc(sizeof(double) * dense_lu_mixed_work(n));
    int rc = dense_lu_mixed_solve(t, n, A, n, LUs, p, b, x, w, -1, tol, maxit);
    int tr = t == 'T';
    double e = eta(tr, n, A, x, b);
    /* eta uses |A||x| only; the solver's test adds |b|: recompute it */
    double an = LAPACKE_dlange(LAPACK_COL_MAJOR, tr ? '1' : 'I', n, n, A, n);
    double be = e * an * vnorm(n, x) / (an * vnorm(n, x) + vnorm(n, b));
    if (expect_ok)
        check(rc >= 0 && be <= tol && all_finite((size_t)n, x), "mixed_reaches_double_tol",
              "%s n=%d trans %c: %d corrections, backward error %.3g <= tol %.0e "
              "(%.3g n eps)", name, n, t, rc, be, tol, e / (n * EPS));
    else
        check(rc == -1 && all_finite((size_t)n, x), "mixed_falls_back",
              "%s n=%d: returns %d (expected -1: the caller factors in double), x finite %d",
              name, n, rc, all_finite((size_t)n, x));
    free(LUs);
    free(p);
    free(x);
    free(w);
    return rc;
}

static void mixed_precision(unsigned long long *st, const double *K, const double *bK, int nK)
{
    const double tol = 1e-12;
    int n = 500;
    double *A = malloc(sizeof(double) * (size_t)n * n), *b = malloc(sizeof(double) * n);
    for (size_t k = 0; k < (size_t)n * n; k++)
        A[k] = urand(st);
    for (int i = 0; i < n; i++)
        b[i] = urand(st);
    mixed("random", 'N', n, A, b, tol, 10, 1);
    mixed("random", 'T', n, A, b, tol, 10, 1);
    if (K)
        mixed("enhanced coarse", 'T', nK, K, bK, tol, 10, 1);
    /* kappa 1e6: classic refinement converges slowly (rate ~ kappa u_single) */
    conditioned_matrix(n, 1e6, st, A);
    mixed("kappa 1e6", 'N', n, A, b, tol, 10, 1);
    /* kappa 1e9: kappa u_single ~ 60, classic refinement cannot converge,
     * GMRES-IR preconditioned by the same factors does */
    conditioned_matrix(n, 1e9, st, A);
    mixed("kappa 1e9 (GMRES-IR)", 'N', n, A, b, tol, 10, 1);
    /* no corrections allowed: single precision alone cannot reach 1e-12 */
    mixed("maxit 0", 'N', n, A, b, tol, 0, 0);
    /* kappa 1e13 ~ 1/u_single^2: neither classic nor GMRES-IR can converge */
    conditioned_matrix(n, 1e13, st, A);
    mixed("kappa 1e13", 'N', n, A, b, tol, 10, 0);
    free(A);
    free(b);
}

int main(void)
{
    unsigned long long st = 0x9E3779B97F4A7C15ULL;
    random_matrices(&st);
    double *K, *bK;
    int nK = 0;
    enhanced_matrix(0, &K, &bK, &nK);
    if (K)
        compare_with_twin("enhanced coarse", nK, K, bK);
    {
        int n = 600;
        double *A = malloc(sizeof(double) * (size_t)n * n), *b = malloc(sizeof(double) * n);
        conditioned_matrix(n, 1e7, &st, A);
        for (int i = 0; i < n; i++)
            b[i] = urand(&st);
        compare_with_twin("kappa 1e7", n, A, b);
        free(A);
        free(b);
    }
    singular_matrices(&st);
    bad_arguments();
    plan_is_remembered();
    threads_give_same_factors(&st);
    mixed_precision(&st, K, bK, nK);
    free(K);
    free(bK);
    /* the fine enhanced K (issue: the mixed path on the matrix the fine
     * step factors): the twin's solution and the double acceptance */
    enhanced_matrix(1, &K, &bK, &nK);
    if (K) {
        compare_with_twin("enhanced fine", nK, K, bK);
        mixed("enhanced fine", 'T', nK, K, bK, 1e-12, 10, 1);
    }
    free(K);
    free(bK);
    return test_summary();
}
