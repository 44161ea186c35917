/* system.c -- the enhanced friction system, paper Eq. (dynamic_enhanced):
 * constraints, work space and assembly of K; its solution (LU, reuse of a
 * factor with GMRES, condition estimate) is in system_solve.c. */
#include "system.h"

#include "dense_lu.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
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

void enhanced_system_init(enhanced_system *s)
{
    memset(s, 0, sizeof *s);
    s->mixed_maxit = 10;
    s->lu_mode = LU_MODE_DOUBLE;
    s->plan_last = -1;
    const char *e = getenv("DROPSHEET_MIXED_MAXIT");
    if (e && *e)
        s->mixed_maxit = atoi(e);
    e = getenv("DROPSHEET_GMRES_X0");
    s->x0_prev = !(e && *e == '0');
    e = getenv("DROPSHEET_SOLVER_TRACE");
    s->trace = e && *e && *e != '0';
    s->rcond = NAN;
}

static void free_arrays(enhanced_system *s)
{
    free(s->K);
    free(s->b);
    free(s->sol);
    free(s->ipiv);
    free(s->g);
    free(s->dlist);
    free(s->LU);
    free(s->LUs);
    free(s->lu_ipiv);
    free(s->res);
    free(s->V);
    free(s->Z);
    free(s->H);
    free(s->fwork);
    free(s->mwork);
}

void enhanced_system_free(enhanced_system *s)
{
    free_arrays(s);
    memset(s, 0, sizeof *s);
}

static int ensure_size(enhanced_system *s, int n)
{
    if (n <= s->n_cap)
        return 0;
    free_arrays(s);
    s->LU = NULL;
    s->LUs = NULL;
    s->lu_ipiv = NULL;
    s->V = s->Z = s->H = s->mwork = NULL;
    s->fwork = NULL;
    s->lu_n = 0;
    s->lu_kind = ES_LU_NONE;
    s->k_factored = 0;
    size_t nn = (size_t)n;
    s->res = malloc(sizeof(double) * nn);
    s->g = malloc(sizeof(double) * nn);
    s->dlist = malloc(sizeof(int) * nn);
    s->K = malloc(sizeof(double) * nn * nn);
    s->b = malloc(sizeof(double) * nn);
    s->sol = malloc(sizeof(double) * nn);
    s->ipiv = malloc(sizeof(int) * nn);
    if (!s->K || !s->b || !s->sol || !s->ipiv || !s->g || !s->res || !s->dlist) {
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
    s->k_factored = 0;
    double *K = s->K;

    /* The rank-one part beta ghat ghat^T of Xd contributes beta ghat[r] g[q]
     * to every entry (r, q) of the droplet rows, with the one row vector
     * g = ghat^T (D + L (x) I3 | G_cons), and beta ghat[r] (ghat . F) to b:
     * gathered once here, so the row loop below only touches X. */
    double gF = 0;
    for (int k = 0; k < nu; k++)
        gF += ghat[k] * F[k];
    double *g = s->g;
    memset(g, 0, sizeof(double) * (size_t)n);
    for (int k = 0; k < m; k++)
        for (int p = c->start[k]; p < c->start[k + 1]; p++)
            g[nu + k] += ghat[c->idx[p]] * c->val[p];
    /* the vertices with a friction block (the wetted base and the contact
     * line): D is block diagonal and zero elsewhere */
    int nd = 0;
    if (D)
        for (int j = 0; j < nv; j++) {
            const double *Dj = D + 9 * j;
            int nz = 0;
            for (int q = 0; q < 9; q++)
                nz |= Dj[q] != 0;
            if (!nz)
                continue;
            s->dlist[nd++] = j;
            for (int bcol = 0; bcol < 3; bcol++) {
                double acc = 0;
                for (int a = 0; a < 3; a++)
                    acc += ghat[3 * j + a] * Dj[3 * a + bcol];
                g[3 * j + bcol] += acc;
            }
        }
    if (L)
        for (int k = 0; k < nv; k++)
            for (int p = L->start[k]; p < L->start[k + 1]; p++) {
                double w = L->scale * L->val[p];
                int j = L->col[p];
                for (int a = 0; a < 3; a++)
                    g[3 * j + a] += ghat[3 * k + a] * w;
            }
    const int *dl = s->dlist;

#pragma omp parallel for schedule(static)
    for (int r = 0; r < nu; r++) {
        const double *Xr = X + (size_t)r * nu;
        double *Kr = K + (size_t)r * n;
        double gr = beta * ghat[r];
        /* (C_d + Y) + beta ghat[r] g */
        const double *Yr = Y + (size_t)r * nu;
        for (int q = 0; q < nu; q++)
            Kr[q] = Yr[q] + gr * g[q];
        int i = r / 3, a = r % 3;
        for (int bcol = 0; bcol < 3; bcol++)
            Kr[3 * i + bcol] += Cd[9 * i + 3 * a + bcol];
        /* + X D over the vertices with friction */
        for (int t = 0; t < nd; t++) {
            int j = dl[t];
            const double *Dj = D + 9 * j, *xj = Xr + 3 * j;
            double *kj = Kr + 3 * j;
            for (int bcol = 0; bcol < 3; bcol++)
                kj[bcol] += xj[0] * Dj[bcol] + xj[1] * Dj[3 + bcol] + xj[2] * Dj[6 + bcol];
        }
        /* + X (L (x) I3): column 3j+a gets sum_k X[r][3k+a] L_kj */
        if (L)
            for (int k = 0; k < nv; k++) {
                const double *xk = Xr + 3 * k;
                for (int p = L->start[k]; p < L->start[k + 1]; p++) {
                    double w = L->scale * L->val[p];
                    double *Kj = Kr + 3 * L->col[p];
                    Kj[0] += xk[0] * w;
                    Kj[1] += xk[1] * w;
                    Kj[2] += xk[2] * w;
                }
            }
        /* constraint columns X c_k (+ the rank-one part) */
        for (int k = 0; k < m; k++) {
            double acc = 0;
            for (int p = c->start[k]; p < c->start[k + 1]; p++)
                acc += Xr[c->idx[p]] * c->val[p];
            Kr[nu + k] = acc + gr * g[nu + k];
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
    s->t_assemble_sum += s->t_assemble;
    return DS_OK;
}

