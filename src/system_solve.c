/* system_solve.c -- solution of the enhanced system K [u; lambda] = b
 * assembled by system.c (include/system.h): a fresh LU (own kernel,
 * double or mixed precision), or the reuse of an earlier factor as the
 * preconditioner of flexible GMRES when the cost model says it pays, the
 * backward-error test of every solution and the condition estimate. */
#include "system.h"

#include "dense_lu.h"
#include "lu_plan.h"
#include "output.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* GMRES restart length: the notes measured 8-27 iterations to 1e-13 */
#define GM_M 40

/* Backward-error test of a solution x of K x = b (row-major K): the
 * residual r = b - K x (left in s->res) must satisfy
 * |r|_inf <= REFINE_TOL (|K|_inf |x|_inf + |b|_inf), the accuracy of a
 * backward-stable LU of this order (n eps ~ 1e-12 for n ~ 4000). */
#define REFINE_TOL 1e-12
/* a fresh double LU in GMRES iterations, per unit of the order (see the cost model) */
#define ES_COST_LU_PER_N (1.0 / 100)
/* a fresh mixed solve (single LU, two corrections) against a double LU */
#define ES_COST_MIXED 0.6
static int residual_ok(enhanced_system *s, const double *x, double anorm, double bn,
                       double *rnorm, double *xnorm)
{
    int n = s->n;
    memcpy(s->res, s->b, sizeof(double) * (size_t)n);
    cblas_dgemv(CblasRowMajor, CblasNoTrans, n, n, -1.0, s->K, n, x, 1, 1.0, s->res, 1);
    double r = 0, xn = 0;
    for (int k = 0; k < n; k++) {
        r = fmax(r, fabs(s->res[k]));
        xn = fmax(xn, fabs(x[k]));
    }
    *rnorm = r;
    *xnorm = xn;
    return r <= REFINE_TOL * (anorm * xn + bn);
}

/* v <- M^-1 v with the kept factors M of an earlier K (K^T column-major,
 * hence trans 'T'); single factors solve in single precision on v scaled
 * to |v|_inf = 1. */
static int precondition(enhanced_system *s, double *v)
{
    int n = s->n;
    if (s->lu_kind == ES_LU_DOUBLE)
        return dense_lu_dgetrs('T', n, 1, s->LU, n, s->lu_ipiv, v, n);
    double vn = 0;
    for (int k = 0; k < n; k++)
        vn = fmax(vn, fabs(v[k]));
    if (vn == 0)
        return 0;
    for (int k = 0; k < n; k++)
        s->fwork[k] = (float)(v[k] / vn);
    int info = dense_lu_sgetrs('T', n, 1, s->LUs, n, s->lu_ipiv, s->fwork, n);
    for (int k = 0; k < n; k++)
        v[k] = vn * (double)s->fwork[k];
    return info;
}

/* Hessenberg column j at H + j (GM_M + 1); Givens cosines, sines and the
 * rotated right-hand side after the GM_M columns */
#define H_SIZE ((size_t)(GM_M + 1) * (GM_M + 3))

static int ensure_gmres(enhanced_system *s)
{
    if (s->V)
        return 0;
    size_t nc = (size_t)s->n_cap;
    s->V = malloc(sizeof(double) * nc * (GM_M + 1));
    s->Z = malloc(sizeof(double) * nc * GM_M);
    s->H = malloc(sizeof(double) * H_SIZE);
    if (!s->fwork)
        s->fwork = malloc(sizeof(float) * nc);
    return s->V && s->Z && s->H && s->fwork ? 0 : -1;
}

/* One Arnoldi step of column j: w = K z_j orthogonalised against V_0..V_j
 * (classical Gram-Schmidt twice, as matrix-vector products over V), its
 * coefficients into h[0..j+1]; returns |w| before normalisation. */
static double arnoldi(int n, int j, const double *V, double *w, double *h)
{
    double h2[GM_M + 1];
    cblas_dgemv(CblasColMajor, CblasTrans, n, j + 1, 1.0, V, n, w, 1, 0.0, h, 1);
    cblas_dgemv(CblasColMajor, CblasNoTrans, n, j + 1, -1.0, V, n, h, 1, 1.0, w, 1);
    cblas_dgemv(CblasColMajor, CblasTrans, n, j + 1, 1.0, V, n, w, 1, 0.0, h2, 1);
    cblas_dgemv(CblasColMajor, CblasNoTrans, n, j + 1, -1.0, V, n, h2, 1, 1.0, w, 1);
    for (int q = 0; q <= j; q++)
        h[q] += h2[q];
    double hn = cblas_dnrm2(n, w, 1);
    h[j + 1] = hn;
    if (hn > 0)
        cblas_dscal(n, 1.0 / hn, w, 1);
    return hn;
}

/* Flexible GMRES(GM_M) on K x = b, right-preconditioned by the kept
 * factors, from x = 0 (or the last solution) into s->sol.  Returns 1 when
 * the true residual passes the backward-error test, 0 when its iterations
 * pass maxit (the break-even against a fresh factorisation: the caller
 * factors), or it breaks down.  The Arnoldi residual estimate (2-norm,
 * >= the inf-norm) is tested against the backward-error bound with |x| of the last
 * solution, then confirmed with the true residual; a miss restarts from x. */
static int gmres_solve(enhanced_system *s, double anorm, double bn, int maxit, int *iters)
{
    int n = s->n;
    size_t nn = (size_t)n;
    double *x = s->sol, *V = s->V, *Z = s->Z, *H = s->H;
    double *cs = H + (size_t)(GM_M + 1) * GM_M, *sn = cs + GM_M + 1, *gv = sn + GM_M + 1;
    *iters = 0;
    double rinf = bn, xn = 0;
    if (s->x0_prev && s->xnorm > 0) {
        /* from the last solution (s->sol still holds it) */
        residual_ok(s, x, anorm, bn, &rinf, &xn);
    } else {
        memset(x, 0, sizeof(double) * nn);
        memcpy(s->res, s->b, sizeof(double) * nn);
    }
    for (;;) {
        if (*iters > 0 && rinf <= REFINE_TOL * (anorm * xn + bn))
            return 1;
        if (*iters >= maxit)
            return 0;
        double beta = cblas_dnrm2(n, s->res, 1);
        if (!(beta < INFINITY) || beta == 0)
            return beta == 0;
        for (size_t k = 0; k < nn; k++)
            V[k] = s->res[k] / beta;
        gv[0] = beta;
        double target = REFINE_TOL * (anorm * fmax(xn, s->xnorm) + bn);
        int j = 0;
        while (j < GM_M) {
            double *zj = Z + (size_t)j * nn, *w = V + (size_t)(j + 1) * nn;
            double *h = H + (size_t)j * (GM_M + 1);
            memcpy(zj, V + (size_t)j * nn, sizeof(double) * nn);
            if (precondition(s, zj) != 0)
                return 0;
            cblas_dgemv(CblasRowMajor, CblasNoTrans, n, n, 1.0, s->K, n, zj, 1, 0.0, w, 1);
            double hn = arnoldi(n, j, V, w, h);
            /* Givens rotations: H -> R, gv[j+1] = the residual estimate */
            for (int q = 0; q < j; q++) {
                double a = h[q], c = h[q + 1];
                h[q] = cs[q] * a + sn[q] * c;
                h[q + 1] = -sn[q] * a + cs[q] * c;
            }
            double rr = hypot(h[j], h[j + 1]);
            cs[j] = rr > 0 ? h[j] / rr : 1;
            sn[j] = rr > 0 ? h[j + 1] / rr : 0;
            h[j] = rr;
            h[j + 1] = 0;
            gv[j + 1] = -sn[j] * gv[j];
            gv[j] = cs[j] * gv[j];
            (*iters)++;
            j++;
            if (fabs(gv[j]) <= target || hn == 0 || *iters >= maxit)
                break;
        }
        /* y = R^-1 gv, x += Z y */
        double y[GM_M];
        for (int q = j - 1; q >= 0; q--) {
            double acc = gv[q];
            for (int p = q + 1; p < j; p++)
                acc -= H[(size_t)p * (GM_M + 1) + q] * y[p];
            if (H[(size_t)q * (GM_M + 1) + q] == 0)
                return 0;
            y[q] = acc / H[(size_t)q * (GM_M + 1) + q];
        }
        cblas_dgemv(CblasColMajor, CblasNoTrans, n, j, 1.0, Z, n, y, 1, 1.0, x, 1);
        residual_ok(s, x, anorm, bn, &rinf, &xn);
        if (!(rinf < INFINITY))
            return 0;
    }
}

/* A fresh factorisation of K and the solve into s->sol.  The factors are
 * kept in s->LUs (mixed) or s->LU (reuse: K stays for the residuals of the
 * next solve), or overwrite K (fresh double solves). */
static int solve_fresh(enhanced_system *s, double anorm, ds_err *err)
{
    int n = s->n;
    size_t nn = (size_t)n, cap2 = (size_t)s->n_cap * (size_t)s->n_cap;
    s->lu_n = 0;
    s->lu_kind = ES_LU_NONE;
    if (!s->lu_ipiv && !(s->lu_ipiv = malloc(sizeof(int) * (size_t)s->n_cap)))
        return DS_FAIL(err, DS_ENUMERIC, "out of memory for the factorisation");
    if (s->lu_mixed) {
        if (!s->LUs)
            s->LUs = malloc(sizeof(float) * cap2);
        if (!s->mwork)
            s->mwork = malloc(sizeof(double) * dense_lu_mixed_work(s->n_cap));
        if (!s->LUs || !s->mwork)
            return DS_FAIL(err, DS_ENUMERIC, "out of memory for the single-precision factors");
        int it = dense_lu_mixed_solve('T', n, s->K, n, s->LUs, s->lu_ipiv, s->b, s->sol,
                                      s->mwork, anorm, REFINE_TOL, s->mixed_maxit);
        s->mixed_solves++;
        if (it >= 0) {
            s->mixed_corrections += it;
            s->last_corrections = it;
            s->lu_n = n;
            s->lu_kind = ES_LU_SINGLE;
            s->lu_anorm = anorm;
            return DS_OK;
        }
        s->mixed_fallbacks++; /* not reached, or singular in single: the double LU */
        s->last_corrections = it;
    }
    double *Fm = s->K;
    if (s->reuse) {
        if (!s->LU && !(s->LU = malloc(sizeof(double) * cap2)))
            return DS_FAIL(err, DS_ENUMERIC, "out of memory for the kept factorisation");
        memcpy(s->LU, s->K, sizeof(double) * nn * nn);
        Fm = s->LU;
    }
    int info = s->lu_dgetrf ? dense_lu_dgetrf_ref(n, Fm, n, s->lu_ipiv)
                            : dense_lu_dgetrf(n, Fm, n, s->lu_ipiv);
    if (info > 0) {
        s->rcond = 0;
        return DS_FAIL(err, DS_ENUMERIC, "enhanced system is singular (LU pivot %d of %d)", info,
                       n);
    }
    if (info < 0)
        return DS_FAIL(err, DS_ENUMERIC, "dense LU argument %d invalid", -info);
    s->lu_anorm = anorm;
    if (Fm == s->K) {
        s->k_factored = 1;
    } else {
        s->lu_n = n;
        s->lu_kind = ES_LU_DOUBLE;
    }
    memcpy(s->sol, s->b, sizeof(double) * nn);
    info = dense_lu_dgetrs('T', n, 1, Fm, n, s->lu_ipiv, s->sol, n);
    if (info != 0)
        return DS_FAIL(err, DS_ENUMERIC, "LU solve failed (%d)", info);
    return DS_OK;
}

/* dgecon / sgecon with work arrays at a fixed 64-byte alignment: OpenBLAS's
 * vector kernels round by alignment, and the estimate must not depend on
 * where the heap happens to put them (a resumed run repeats an uninterrupted
 * one bitwise, checkpoint.h). */
static double gecon_aligned(int n, const void *LU, int single, double anorm)
{
    size_t esz = single ? sizeof(float) : sizeof(double);
    size_t wn = ((4 * (size_t)n * esz + 63) / 64) * 64;
    size_t in = (((size_t)n * sizeof(lapack_int) + 63) / 64) * 64;
    void *w = aligned_alloc(64, wn + in);
    double rc = NAN;
    if (!w)
        return rc;
    lapack_int *iw = (lapack_int *)((char *)w + wn);
    if (single) {
        float rcs = NAN;
        LAPACKE_sgecon_work(LAPACK_COL_MAJOR, '1', n, LU, n, (float)anorm, &rcs, w, iw);
        rc = rcs;
    } else {
        LAPACKE_dgecon_work(LAPACK_COL_MAJOR, '1', n, LU, n, anorm, &rc, w, iw);
    }
    free(w);
    return rc;
}

double enhanced_system_rcond(enhanced_system *s)
{
    int n = s->n;
    double rc = NAN;
    if (n <= 0 || !s->K)
        return s->rcond = rc;
    if (s->lu_kind == ES_LU_DOUBLE && s->lu_n == n)
        return s->rcond = gecon_aligned(n, s->LU, 0, s->lu_anorm);
    if (s->lu_kind == ES_LU_SINGLE && s->lu_n == n)
        return s->rcond = gecon_aligned(n, s->LUs, 1, s->lu_anorm);
    if (s->k_factored)
        return s->rcond = gecon_aligned(n, s->K, 0, s->lu_anorm);
    /* no factors of this K: factor a copy, once */
    size_t nn = (size_t)n;
    double *A = malloc(sizeof(double) * nn * nn);
    int *ip = malloc(sizeof(int) * nn);
    if (A && ip) {
        memcpy(A, s->K, sizeof(double) * nn * nn);
        double anorm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', n, n, A, n);
        int info = dense_lu_dgetrf(n, A, n, ip);
        if (info > 0)
            rc = 0;
        else if (info == 0)
            rc = gecon_aligned(n, A, 0, anorm);
    }
    free(A);
    free(ip);
    return s->rcond = rc;
}

/* The path of a fresh solve at order n (lu_mode; include/system.h): with
 * auto the plan of n's bucket this run used before (so also after a resume:
 * plans[] is in the checkpoint), else the planner's (cache or measured). */
static void apply_plan(enhanced_system *s, int n)
{
    s->plan_last = -1;
    if (s->lu_mode != LU_MODE_AUTO) {
        s->lu_mixed = s->lu_mode == LU_MODE_MIXED;
        s->lu_dgetrf = s->lu_mode == LU_MODE_DGETRF;
        return;
    }
    int bucket = lu_plan_bucket(n), k = 0;
    while (k < s->n_plans && s->plans[k].bucket != bucket)
        k++;
    if (k == s->n_plans) {
        int measured = 0;
        if (k == ES_PLANS)
            k = ES_PLANS - 1; /* full: the last slot is reused */
        else
            s->n_plans++;
        lu_plan_get(n, &s->plans[k], &measured);
        if (s->trace)
            fprintf(stderr,
                    "LU plan for n %d (bucket %d, %d threads): %s (double: %s), %s; own %.4f s, "
                    "mixed %.4f s, dgetrf %.4f s at n %d\n",
                    n, bucket, s->plans[k].threads, lu_path_name(s->plans[k].path),
                    lu_path_name(s->plans[k].dpath), measured ? "measured" : "from the cache",
                    s->plans[k].t[LU_PATH_OWN], s->plans[k].t[LU_PATH_MIXED],
                    s->plans[k].t[LU_PATH_DGETRF], s->plans[k].n);
    }
    s->plan_last = k;
    s->lu_mixed = s->plans[k].path == LU_PATH_MIXED;
    s->lu_dgetrf = s->plans[k].dpath == LU_PATH_DGETRF;
}

int enhanced_system_solve(enhanced_system *s, double *u, double *lambda, ds_err *err)
{
    double t0 = omp_get_wtime();
    int n = s->n;
    if (s->k_factored)
        return DS_FAIL(err, DS_ENUMERIC, "enhanced system solved twice without assembly");
    /* inf-norm of K = 1-norm of the column-major view K^T that LAPACK factors */
    double anorm = 0, bn = 0;
    for (int r = 0; r < n; r++) {
        double rs = 0;
        const double *Kr = s->K + (size_t)r * n;
        for (int q = 0; q < n; q++)
            rs += fabs(Kr[q]);
        if (!(rs < INFINITY) || !isfinite(s->b[r]))
            return DS_FAIL(err, DS_ENUMERIC,
                           "enhanced system row %d is not finite (positions blew up?)", r);
        anorm = fmax(anorm, rs);
        bn = fmax(bn, fabs(s->b[r]));
    }
    s->last_fresh = 0;
    s->last_iters = 0;
    apply_plan(s, n);
    /* Costs are counted, not timed, so that the solver's choices (and with
     * them every digit of a run) do not depend on the machine's load: a
     * resumed run repeats an uninterrupted one bitwise (checkpoint.h).  Unit:
     * one GMRES iteration (a K matvec, two triangular solves, the Arnoldi
     * step: memory-bound passes over ~2 n^2 numbers).  A fresh double LU
     * costs ES_COST_LU_PER_N * n of them (2n^3/3 flops at the GEMM rate
     * against ~4n^2 at the memory-bound matrix-vector rate, ~15x lower);
     * single-precision factors with their two corrections ES_COST_MIXED
     * of that.  Calibrated on the measurements in docs/model.md: a fresh
     * mixed solve of the coarse K (n = 1037) costs 5-9 iterations, a fresh
     * LU of the fine K (4092) 0.35-0.45 s against 0.01-0.02 s an iteration. */
    if (s->cost_n != n) {
        s->cost_n = n;
        s->t_iter = 1;
        s->t_fresh = fmax(2, ES_COST_LU_PER_N * n * (s->lu_mixed ? ES_COST_MIXED : 1));
        s->cost_first = 0;
    }
    /* The cost model (docs/model.md): a fresh solve costs t_fresh and a
     * reusing one (iterations + 1) t_iter.  A cycle is a fresh
     * solve and the reusing solves after it; its mean cost per solve falls
     * while the next solve costs less than that mean, so reuse while the
     * predicted next cost (the last, extrapolated linearly; after a fresh
     * solve the first reusing solve of the last cycle, decaying while
     * skipped) is below the mean, else factor (the renewal rule).  GMRES
     * stops at t_fresh / t_iter iterations: beyond them it costs more than
     * a fresh factorisation; after such a stop the solver waits 1, 2, 4,
     * ... 64 solves (doubling while the attempts keep failing) before it
     * tries again, so a scene where reuse does not pay wastes little. */
    int try_reuse = s->reuse && s->lu_n == n && s->lu_kind != ES_LU_NONE;
    if (try_reuse && s->reuse_skip > 0) {
        /* after an attempt that passed the break-even: wait 1, 2, 4, ... 64 solves */
        s->reuse_skip--;
        try_reuse = 0;
    }
    if (try_reuse) {
        double pred = s->cycle_solves == 1 ? s->cost_first
                                           : s->cost_last + fmax(0, s->cost_last - s->cost_prev);
        if (pred * s->cycle_solves >= s->cost_cycle) {
            try_reuse = 0;
            if (s->cycle_solves == 1)
                s->cost_first *= 0.7; /* try again some solves later */
        }
    }
    int reused = 0;
    if (try_reuse) {
        if (ensure_gmres(s))
            return DS_FAIL(err, DS_ENUMERIC, "out of memory for GMRES");
        int it = 0, maxit = (int)(s->t_fresh / s->t_iter) - 1;
        /* GMRES's BLAS-2 calls (memory-bound, ~1 ms each at n = 1037) on this
         * thread only: from serial code each would open an OpenBLAS region
         * whose barrier spins (docs/kernels.md, "The schedule") */
        int nthr = omp_get_max_threads();
        omp_set_num_threads(1);
        reused = gmres_solve(s, anorm, bn, maxit, &it);
        omp_set_num_threads(nthr);
        s->last_iters = it;
        s->gmres_iters += it;
        double c = (it + 1) * s->t_iter;
        if (s->cycle_solves == 1)
            s->cost_first = c;
        if (reused) {
            if (it > s->gmres_iters_max)
                s->gmres_iters_max = it;
            s->cost_prev = s->cycle_solves == 1 ? c : s->cost_last;
            s->cost_last = c;
            s->cost_cycle += c;
            s->cycle_solves++;
            s->n_reused++;
            s->reuse_backoff = 0;
        } else {
            s->gmres_abandoned++;
            s->reuse_backoff = s->reuse_backoff ? 2 * s->reuse_backoff : 1;
            if (s->reuse_backoff > 64)
                s->reuse_backoff = 64;
            s->reuse_skip = s->reuse_backoff;
        }
    }
    if (!reused) {
        DS_TRY(solve_fresh(s, anorm, err));
        s->cost_cycle = s->t_fresh;
        s->cycle_solves = 1;
        s->last_fresh = 1;
        s->n_fresh++;
    }
    double xn = 0;
    for (int k = 0; k < n; k++) {
        if (!isfinite(s->sol[k]))
            return DS_FAIL(err, DS_ENUMERIC, "enhanced system solution is not finite (rcond %.3g)",
                           enhanced_system_rcond(s));
        xn = fmax(xn, fabs(s->sol[k]));
    }
    s->xnorm = xn;
    memcpy(u, s->sol, sizeof(double) * (size_t)s->nu);
    if (lambda && s->m)
        memcpy(lambda, s->sol + s->nu, sizeof(double) * (size_t)s->m);
    s->t_factor = omp_get_wtime() - t0;
    s->t_solve_sum += s->t_factor;
    s->n_solves++;
    if (s->trace)
        fprintf(stderr,
                "enhanced solve %ld: n %d %s, GMRES iterations %d, corrections %d, %.4f s "
                "(fresh %.4f s, iteration %.5f s); K build %.5f s\n",
                s->n_solves, n, reused ? "reused" : "fresh", s->last_iters,
                reused ? 0 : s->last_corrections, s->t_factor, s->t_fresh, s->t_iter,
                s->t_assemble);
    return DS_OK;
}

void lu_plan_json(struct out_json *j, const enhanced_system *s)
{
    out_json_object_begin(j, "lu_plan");
    out_json_str(j, "mode", lu_mode_name(s->lu_mode));
    if (s->lu_mode != LU_MODE_AUTO) {
        out_json_str(j, "path", s->lu_mode == LU_MODE_MIXED    ? "mixed"
                                : s->lu_mode == LU_MODE_DGETRF ? "dgetrf"
                                                               : "own");
    } else if (s->plan_last >= 0 && s->plan_last < s->n_plans) {
        const lu_plan *pl = &s->plans[s->plan_last];
        out_json_str(j, "path", lu_path_name(pl->path));
        out_json_str(j, "double_path", lu_path_name(pl->dpath));
        out_json_int(j, "n", pl->n);
        out_json_int(j, "n_bucket", pl->bucket);
        out_json_int(j, "threads", pl->threads);
        out_json_num(j, "own_s", pl->t[LU_PATH_OWN]);
        out_json_num(j, "mixed_s", pl->t[LU_PATH_MIXED]);
        out_json_num(j, "dgetrf_s", pl->t[LU_PATH_DGETRF]);
        out_json_int(j, "plans", s->n_plans);
        out_json_str(j, "cpu", lu_plan_cpu());
        out_json_str(j, "build", lu_plan_build());
        out_json_str(j, "cache", lu_plan_cache());
    }
    out_json_object_end(j);
}
