/* system.c -- the enhanced friction system, paper Eq. (dynamic_enhanced). */
#include "system.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

void constraints_init(constraints *c) { memset(c, 0, sizeof *c); }

void constraints_clear(constraints *c)
{
    c->m = 0;
    c->nnz = 0;
    if (c->start)
        c->start[0] = 0;
}

int constraints_begin(constraints *c, double rate)
{
    if (c->m + 2 > c->m_cap) {
        int nc = c->m_cap ? 2 * c->m_cap : 16;
        int *st = realloc(c->start, sizeof(int) * (size_t)nc);
        if (!st)
            return -1;
        c->start = st;
        double *rt = realloc(c->rate, sizeof(double) * (size_t)nc);
        if (!rt)
            return -1;
        c->rate = rt;
        c->m_cap = nc;
    }
    c->start[c->m] = c->nnz;
    c->rate[c->m] = rate;
    c->m++;
    c->start[c->m] = c->nnz;
    return c->m - 1;
}

int constraints_push(constraints *c, int idx, double val)
{
    if (c->nnz + 1 > c->nnz_cap) {
        int nc = c->nnz_cap ? 2 * c->nnz_cap : 64;
        int *ix = realloc(c->idx, sizeof(int) * (size_t)nc);
        if (!ix)
            return -1;
        c->idx = ix;
        double *vl = realloc(c->val, sizeof(double) * (size_t)nc);
        if (!vl)
            return -1;
        c->val = vl;
        c->nnz_cap = nc;
    }
    c->idx[c->nnz] = idx;
    c->val[c->nnz] = val;
    c->nnz++;
    c->start[c->m] = c->nnz;
    return 0;
}

void constraints_free(constraints *c)
{
    free(c->start);
    free(c->idx);
    free(c->val);
    free(c->rate);
    memset(c, 0, sizeof *c);
}

void enhanced_system_init(enhanced_system *s) { memset(s, 0, sizeof *s); }

void enhanced_system_free(enhanced_system *s)
{
    free(s->K);
    free(s->b);
    free(s->sol);
    free(s->ipiv);
    free(s->gc);
    free(s->gD);
    free(s->LU);
    free(s->lu_ipiv);
    free(s->res);
    memset(s, 0, sizeof *s);
}

static int ensure_size(enhanced_system *s, int n)
{
    if (n <= s->n_cap)
        return 0;
    free(s->K);
    free(s->b);
    free(s->sol);
    free(s->ipiv);
    free(s->gc);
    free(s->gD);
    free(s->LU);
    free(s->lu_ipiv);
    free(s->res);
    s->LU = NULL;
    s->lu_ipiv = NULL;
    s->lu_n = 0;
    s->res = malloc(sizeof(double) * (size_t)n);
    s->gc = malloc(sizeof(double) * (size_t)n);
    s->gD = malloc(sizeof(double) * (size_t)n);
    s->K = malloc(sizeof(double) * (size_t)n * (size_t)n);
    s->b = malloc(sizeof(double) * (size_t)n);
    s->sol = malloc(sizeof(double) * (size_t)n);
    s->ipiv = malloc(sizeof(int) * (size_t)n);
    if (!s->K || !s->b || !s->sol || !s->ipiv || !s->gc || !s->gD || !s->res) {
        s->n_cap = 0;
        return -1;
    }
    s->n_cap = n;
    return 0;
}

void jump_coefficients_from_identity(int nv, const double *Y, double *Cd)
{
    size_t n = 3 * (size_t)nv;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < nv; i++)
        for (int a = 0; a < 3; a++) {
            const double *row = Y + (3 * (size_t)i + a) * n;
            double s[3] = {0, 0, 0};
            for (size_t j = 0; j < n; j += 3) {
                s[0] += row[j];
                s[1] += row[j + 1];
                s[2] += row[j + 2];
            }
            for (int b = 0; b < 3; b++)
                Cd[9 * i + 3 * a + b] = -s[b];
        }
}

int enhanced_system_assemble(enhanced_system *s, int nv, const double *X, const double *Y,
                             const double *Cd, const double *D, const vertex_csr *L,
                             double beta, const double *ghat, const double *F,
                             const constraints *c, ds_err *err)
{
    double t0 = omp_get_wtime();
    int nu = 3 * nv, m = c ? c->m : 0, n = nu + m;
    if (ensure_size(s, n))
        return DS_FAIL(err, DS_ENUMERIC, "out of memory for the enhanced system (order %d)", n);
    s->nu = nu;
    s->m = m;
    s->n = n;
    double *K = s->K;

    /* ghat . F and ghat . c_k for the rank-one part of the deflated X */
    double gF = 0;
    for (int k = 0; k < nu; k++)
        gF += ghat[k] * F[k];
    double *gc = s->gc, *gD = s->gD; /* ghat . c_k and (ghat^T D)_col */
    memset(gc, 0, sizeof(double) * (size_t)n);
    memset(gD, 0, sizeof(double) * (size_t)n);
    for (int k = 0; k < m; k++)
        for (int p = c->start[k]; p < c->start[k + 1]; p++)
            gc[k] += ghat[c->idx[p]] * c->val[p];
    if (D)
        for (int j = 0; j < nv; j++)
            for (int bcol = 0; bcol < 3; bcol++) {
                double acc = 0;
                for (int a = 0; a < 3; a++)
                    acc += ghat[3 * j + a] * D[9 * j + 3 * a + bcol];
                gD[3 * j + bcol] = acc;
            }

#pragma omp parallel for schedule(static)
    for (int r = 0; r < nu; r++) {
        const double *Xr = X + (size_t)r * nu;
        const double *Yr = Y + (size_t)r * nu;
        double *Kr = K + (size_t)r * n;
        double gr = beta * ghat[r];
        /* (C_d + Y) */
        memcpy(Kr, Yr, sizeof(double) * (size_t)nu);
        int i = r / 3, a = r % 3;
        for (int bcol = 0; bcol < 3; bcol++)
            Kr[3 * i + bcol] += Cd[9 * i + 3 * a + bcol];
        /* + Xd D, D block-diagonal over vertices */
        if (D)
            for (int j = 0; j < nv; j++) {
                const double *Dj = D + 9 * j;
                if (Dj[0] == 0 && Dj[4] == 0 && Dj[8] == 0 && Dj[1] == 0 && Dj[2] == 0 &&
                    Dj[3] == 0 && Dj[5] == 0 && Dj[6] == 0 && Dj[7] == 0)
                    continue;
                for (int bcol = 0; bcol < 3; bcol++) {
                    double acc = 0;
                    for (int q = 0; q < 3; q++)
                        acc += Xr[3 * j + q] * Dj[3 * q + bcol];
                    Kr[3 * j + bcol] += acc + gr * gD[3 * j + bcol];
                }
            }
        /* + Xd (L (x) I3): column 3j+a gets sum_k Xd[r][3k+a] L_kj */
        if (L)
            for (int k = 0; k < nv; k++) {
                double xk[3];
                for (int q = 0; q < 3; q++)
                    xk[q] = Xr[3 * k + q] + gr * ghat[3 * k + q];
                for (int p = L->start[k]; p < L->start[k + 1]; p++) {
                    double w = L->scale * L->val[p];
                    double *Kj = Kr + 3 * L->col[p];
                    Kj[0] += xk[0] * w;
                    Kj[1] += xk[1] * w;
                    Kj[2] += xk[2] * w;
                }
            }
        /* constraint columns Xd c_k */
        for (int k = 0; k < m; k++) {
            double acc = 0;
            for (int p = c->start[k]; p < c->start[k + 1]; p++)
                acc += Xr[c->idx[p]] * c->val[p];
            Kr[nu + k] = acc + gr * gc[k];
        }
        /* right-hand side Xd F */
        double acc = 0;
        for (int q = 0; q < nu; q++)
            acc += Xr[q] * F[q];
        s->b[r] = acc + gr * gF;
    }
    /* constraint rows c_k^T u = rate_k */
    for (int k = 0; k < m; k++) {
        double *Kr = K + (size_t)(nu + k) * n;
        memset(Kr, 0, sizeof(double) * (size_t)n);
        for (int p = c->start[k]; p < c->start[k + 1]; p++)
            Kr[c->idx[p]] += c->val[p];
        s->b[nu + k] = c->rate[k];
    }
    s->t_assemble = omp_get_wtime() - t0;
    return DS_OK;
}

/* Backward-error test of a solution x of K x = b (row-major K): the
 * residual r = b - K x (left in s->res) must satisfy
 * |r|_inf <= REFINE_TOL (|K|_inf |x|_inf + |b|_inf), the accuracy of a
 * backward-stable LU of this order (n eps ~ 1e-12 for n ~ 4000). */
#define REFINE_TOL 1e-12
#define REFINE_MAX 8
static int residual_ok(enhanced_system *s, const double *x, double anorm, double *rnorm)
{
    int n = s->n;
    memcpy(s->res, s->b, sizeof(double) * (size_t)n);
    cblas_dgemv(CblasRowMajor, CblasNoTrans, n, n, -1.0, s->K, n, x, 1, 1.0, s->res, 1);
    double r = 0, xn = 0, bn = 0;
    for (int k = 0; k < n; k++) {
        r = fmax(r, fabs(s->res[k]));
        xn = fmax(xn, fabs(x[k]));
        bn = fmax(bn, fabs(s->b[k]));
    }
    *rnorm = r;
    return r <= REFINE_TOL * (anorm * xn + bn);
}

/* Solve with the kept factors of an earlier K, refined against the current
 * K; 1 if the backward-error test is met within REFINE_MAX corrections. */
static int solve_reused(enhanced_system *s, double anorm)
{
    int n = s->n;
    memcpy(s->sol, s->b, sizeof(double) * (size_t)n);
    if (LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'T', n, 1, s->LU, n, s->lu_ipiv, s->sol, n) != 0)
        return 0;
    double rprev = INFINITY;
    for (int it = 0; it <= REFINE_MAX; it++) {
        double r;
        if (residual_ok(s, s->sol, anorm, &r)) {
            s->last_iters = it;
            return 1;
        }
        if (!(r < 0.5 * rprev) || it == REFINE_MAX)
            return 0; /* not contracting: the kept factors are too old */
        rprev = r;
        if (LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'T', n, 1, s->LU, n, s->lu_ipiv, s->res, n) != 0)
            return 0;
        for (int k = 0; k < n; k++)
            s->sol[k] += s->res[k];
    }
    return 0;
}

int enhanced_system_solve(enhanced_system *s, double *u, double *lambda, ds_err *err)
{
    double t0 = omp_get_wtime();
    int n = s->n;
    /* inf-norm of K = 1-norm of the column-major view K^T that LAPACK factors */
    double anorm = 0;
    for (int r = 0; r < n; r++) {
        double rs = 0;
        const double *Kr = s->K + (size_t)r * n;
        for (int q = 0; q < n; q++)
            rs += fabs(Kr[q]);
        if (!(rs < INFINITY))
            return DS_FAIL(err, DS_ENUMERIC,
                           "enhanced system row %d is not finite (positions blew up?)", r);
        if (rs > anorm)
            anorm = rs;
    }
    s->last_fresh = 0;
    /* When even the factors of the previous solve fail, K changes too much
     * from one step to the next for reuse to pay (a sheet tilting the base
     * normals under the stiff slip Q): wait 1, 2, 4, ... 64 solves before
     * trying again.  Older factors failing just get refreshed. */
    int try_reuse = s->reuse && s->lu_n == n && s->reuse_wait == 0;
    if (s->reuse_wait > 0)
        s->reuse_wait--;
    int reused = try_reuse && solve_reused(s, anorm);
    if (try_reuse) {
        if (reused)
            s->reuse_backoff = 0;
        else if (s->lu_age == 0)
            s->reuse_backoff = s->reuse_backoff ? 2 * s->reuse_backoff : 1;
        if (s->reuse_backoff > 64)
            s->reuse_backoff = 64;
        s->reuse_wait = reused ? 0 : (s->lu_age == 0 ? s->reuse_backoff : 0);
    }
    s->lu_age++;
    if (!reused) {
        /* Row-major K seen column-major is K^T: factor it and solve with
         * trans='T', so no transposed copy is made.  With reuse the factors
         * go to s->LU and K stays for the residuals. */
        double *F = s->K;
        int *piv = s->ipiv;
        /* keep the factors only when the next solve may try them: while
         * backing off, factor K in place and skip the copy */
        if (s->reuse && s->reuse_wait == 0) {
            if (!s->LU) {
                s->LU = malloc(sizeof(double) * (size_t)s->n_cap * (size_t)s->n_cap);
                s->lu_ipiv = malloc(sizeof(int) * (size_t)s->n_cap);
                if (!s->LU || !s->lu_ipiv)
                    return DS_FAIL(err, DS_ENUMERIC, "out of memory for the kept factorisation");
            }
            memcpy(s->LU, s->K, sizeof(double) * (size_t)n * (size_t)n);
            F = s->LU;
            piv = s->lu_ipiv;
            s->lu_n = 0;
        }
        lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, n, n, F, n, piv);
        if (info > 0)
            return DS_FAIL(err, DS_ENUMERIC, "enhanced system is singular (dgetrf pivot %d of %d)",
                           (int)info, n);
        if (info < 0)
            return DS_FAIL(err, DS_ENUMERIC, "dgetrf argument %d invalid", (int)-info);
        double rcond = 0;
        /* work arrays at a fixed 64-byte alignment: OpenBLAS's vector
         * kernels round by alignment, and the estimate must not depend on
         * where the heap happens to put them (a resumed run, checkpoint.h) */
        size_t wn = ((4 * (size_t)n * sizeof(double) + 63) / 64) * 64;
        double *cw = aligned_alloc(64, wn + (((size_t)n * sizeof(lapack_int) + 63) / 64) * 64);
        if (cw)
            LAPACKE_dgecon_work(LAPACK_COL_MAJOR, '1', n, F, n, anorm, &rcond, cw,
                                (lapack_int *)((char *)cw + wn));
        else
            LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', n, F, n, anorm, &rcond);
        free(cw);
        s->rcond = rcond;
        memcpy(s->sol, s->b, sizeof(double) * (size_t)n);
        info = LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'T', n, 1, F, n, piv, s->sol, n);
        if (info != 0)
            return DS_FAIL(err, DS_ENUMERIC, "dgetrs failed (%d)", (int)info);
        s->lu_n = F == s->LU ? n : 0;
        s->lu_age = 0;
        s->last_fresh = 1;
        s->last_iters = 0;
        s->n_fresh++;
    } else {
        s->n_reused++;
    }
    for (int k = 0; k < n; k++)
        if (!isfinite(s->sol[k]))
            return DS_FAIL(err, DS_ENUMERIC, "enhanced system solution is not finite (rcond %.3g)",
                           s->rcond);
    memcpy(u, s->sol, sizeof(double) * (size_t)s->nu);
    if (lambda && s->m)
        memcpy(lambda, s->sol + s->nu, sizeof(double) * (size_t)s->m);
    s->t_factor = omp_get_wtime() - t0;
    return DS_OK;
}
