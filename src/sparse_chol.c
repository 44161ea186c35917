/* sparse_chol.c -- sparse Cholesky factorisation in 3x3 blocks (one block
 * per pair of vertices of a planar mesh; include/sparse_chol.h), used for
 * the Newton matrix of the sheet's solver (sheet_relax.c).
 *
 * Why not a band: on the fine sheet the reverse Cuthill-McKee band of the
 * Skalak + bending Hessian is ~400 unknowns wide and LAPACK's dpbtrf takes
 * seconds; a nested-dissection ordering makes the factor of a planar mesh
 * O(N log N) in size and O(N^1.5) in work, a few 1e7 flops here.
 *
 * Ordering: nested dissection by recursive coordinate bisection of the
 * reference positions (the sheet is planar): split at the median of the
 * longer side, the vertices of the lower half that touch the upper half (in
 * the matrix graph) form the separator, numbered after both halves.
 * Symbolic: column patterns of L from the elimination tree (the pattern of
 * column j is its matrix pattern below the diagonal joined with its
 * children's patterns).  Numeric: left-looking, with the classic per-row
 * linked lists of the columns that still have to update it. */
#include "sparse_chol.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { ND_LEAF = 24 };

/* ---- 3x3 block helpers (row-major) ---- */

/* C -= A B^T */
static void blk_sub_abt(double *C, const double *A, const double *B)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            C[3 * i + j] -= A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] +
                            A[3 * i + 2] * B[3 * j + 2];
}

/* Lower Cholesky factor of the symmetric positive definite D, in place
 * (upper part zeroed).  Returns 0 or -1. */
static int blk_chol(double *D)
{
    for (int j = 0; j < 3; j++) {
        double d = D[4 * j];
        for (int k = 0; k < j; k++)
            d -= D[3 * j + k] * D[3 * j + k];
        if (!(d > 0.0))
            return -1;
        d = sqrt(d);
        D[4 * j] = d;
        for (int i = j + 1; i < 3; i++) {
            double s = D[3 * i + j];
            for (int k = 0; k < j; k++)
                s -= D[3 * i + k] * D[3 * j + k];
            D[3 * i + j] = s / d;
        }
        for (int i = 0; i < j; i++)
            D[3 * i + j] = 0.0;
    }
    return 0;
}

/* X <- X Ld^-T (each row of X solved against the lower factor Ld) */
static void blk_solve_right_lt(double *X, const double *Ld)
{
    for (int r = 0; r < 3; r++) {
        double *x = X + 3 * r;
        x[0] = x[0] / Ld[0];
        x[1] = (x[1] - Ld[3] * x[0]) / Ld[4];
        x[2] = (x[2] - Ld[6] * x[0] - Ld[7] * x[1]) / Ld[8];
    }
}

/* ---- ordering ---- */

typedef struct nd_key {
    double key;
    int v;
} nd_key;

typedef struct nd_ctx {
    const int *adj_start, *adj;
    const double *x;
    int *mark, stamp;
    nd_key *keys;
    int *perm, npos; /* perm[position] = vertex */
} nd_ctx;

static int key_cmp(const void *a, const void *b)
{
    double ka = ((const nd_key *)a)->key, kb = ((const nd_key *)b)->key;
    return (ka > kb) - (ka < kb);
}

/* Sort v[0..n) along the longer side of its bounding box. */
static void sort_along_longer_side(nd_ctx *c, int *v, int n)
{
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int i = 0; i < n; i++)
        for (int d = 0; d < 2; d++) {
            lo[d] = fmin(lo[d], c->x[3 * v[i] + d]);
            hi[d] = fmax(hi[d], c->x[3 * v[i] + d]);
        }
    int axis = hi[1] - lo[1] > hi[0] - lo[0];
    for (int i = 0; i < n; i++)
        c->keys[i] = (nd_key){c->x[3 * v[i] + axis], v[i]};
    qsort(c->keys, (size_t)n, sizeof *c->keys, key_cmp);
    for (int i = 0; i < n; i++)
        v[i] = c->keys[i].v;
}

/* Number v[0..n): both halves recursively, then the separator.  Returns 0
 * or -1 (out of memory). */
static int nd_split(nd_ctx *c, int *v, int n)
{
    if (n <= ND_LEAF) {
        for (int i = 0; i < n; i++)
            c->perm[c->npos++] = v[i];
        return 0;
    }
    sort_along_longer_side(c, v, n);
    int half = n / 2, stamp = ++c->stamp;
    for (int i = half; i < n; i++)
        c->mark[v[i]] = stamp;
    int *sep = malloc((size_t)half * sizeof *sep), na = 0, ns = 0;
    if (!sep)
        return -1;
    for (int i = 0; i < half; i++) {
        int a = v[i], touches = 0;
        for (int p = c->adj_start[a]; p < c->adj_start[a + 1] && !touches; p++)
            touches = c->mark[c->adj[p]] == stamp;
        if (touches)
            sep[ns++] = a;
        else
            v[na++] = a;
    }
    memmove(v + na, v + half, (size_t)(n - half) * sizeof *v);
    memcpy(v + na + (n - half), sep, (size_t)ns * sizeof *v);
    free(sep);
    if (nd_split(c, v, na) || nd_split(c, v + na, n - half))
        return -1;
    for (int i = 0; i < ns; i++)
        c->perm[c->npos++] = v[na + (n - half) + i];
    return 0;
}

static int nested_dissection(sparse_chol *ch, const int *adj_start, const int *adj,
                             const double *x)
{
    const int nv = ch->nb;
    nd_ctx c = {adj_start, adj, x, calloc((size_t)nv, sizeof(int)), 0,
                malloc((size_t)nv * sizeof(nd_key)), malloc((size_t)nv * sizeof(int)), 0};
    int *v = malloc((size_t)nv * sizeof *v), rc = -1;
    if (c.mark && c.keys && c.perm && v) {
        for (int i = 0; i < nv; i++)
            v[i] = i;
        rc = nd_split(&c, v, nv);
        for (int i = 0; i < nv && rc == 0; i++)
            ch->order[c.perm[i]] = i;
    }
    free(c.mark), free(c.keys), free(c.perm), free(v);
    return rc;
}

/* ---- symbolic factorisation ---- */

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* Column patterns of L (new numbering) from the elimination tree. */
static int symbolic(sparse_chol *ch, const int *adj_start, const int *adj)
{
    const int n = ch->nb;
    int *perm = malloc((size_t)n * sizeof *perm), *flag = malloc((size_t)n * sizeof *flag),
        *head = malloc((size_t)n * sizeof *head), *next = malloc((size_t)n * sizeof *next),
        *tmp = malloc((size_t)n * sizeof *tmp);
    int cap = 16 * n, nnz = 0, rc = -1;
    ch->rowidx = malloc((size_t)cap * sizeof *ch->rowidx);
    if (!perm || !flag || !head || !next || !tmp || !ch->rowidx)
        goto out;
    for (int v = 0; v < n; v++) {
        perm[ch->order[v]] = v;
        flag[v] = -1;
        head[v] = -1;
    }
    for (int j = 0; j < n; j++) {
        int cnt = 0, v = perm[j];
        for (int p = adj_start[v]; p < adj_start[v + 1]; p++) {
            int i = ch->order[adj[p]];
            if (i > j && flag[i] != j) {
                flag[i] = j;
                tmp[cnt++] = i;
            }
        }
        for (int c = head[j]; c >= 0; c = next[c])
            for (int p = ch->colptr[c]; p < ch->colptr[c + 1]; p++) {
                int i = ch->rowidx[p];
                if (i > j && flag[i] != j) {
                    flag[i] = j;
                    tmp[cnt++] = i;
                }
            }
        qsort(tmp, (size_t)cnt, sizeof *tmp, cmp_int);
        if (nnz + cnt > cap) {
            cap = 2 * (nnz + cnt);
            int *grown = realloc(ch->rowidx, (size_t)cap * sizeof *grown);
            if (!grown)
                goto out;
            ch->rowidx = grown;
        }
        memcpy(ch->rowidx + nnz, tmp, (size_t)cnt * sizeof *tmp);
        nnz += cnt;
        ch->colptr[j + 1] = nnz;
        if (cnt > 0) { /* parent in the elimination tree: the first row */
            next[j] = head[tmp[0]];
            head[tmp[0]] = j;
        }
    }
    ch->nnz = nnz;
    /* right-looking count: column c of L (3 cnt + 2 below the diagonal at
     * most) updates the trailing matrix with c^2 multiply-adds */
    ch->factor_flops = 0.0;
    for (int j = 0; j < n; j++)
        for (int c = 0; c < 3; c++) {
            double below = 3.0 * (ch->colptr[j + 1] - ch->colptr[j]) + 2 - c;
            ch->factor_flops += below * below + 2 * below;
        }
    rc = 0;
out:
    free(perm), free(flag), free(head), free(next), free(tmp);
    return rc;
}

/* ---- public face ---- */

void sparse_chol_free(sparse_chol *ch)
{
    if (!ch)
        return;
    free(ch->order);
    free(ch->colptr);
    free(ch->rowidx);
    free(ch->L);
    free(ch->D);
    free(ch->link);
    free(ch->next);
    free(ch->ptr);
    free(ch->map);
    free(ch->y);
    sparse_chol_cm_free(ch);
    memset(ch, 0, sizeof *ch);
}

int sparse_chol_init(sparse_chol *ch, int nv, const int *adj_start, const int *adj,
                    const double *x, int method)
{
    memset(ch, 0, sizeof *ch);
    ch->nb = nv;
    ch->method = method;
    ch->order = malloc((size_t)nv * sizeof *ch->order);
    ch->colptr = calloc((size_t)nv + 1, sizeof *ch->colptr);
    ch->D = malloc((size_t)9 * nv * sizeof *ch->D);
    ch->link = malloc((size_t)nv * sizeof *ch->link);
    ch->next = malloc((size_t)nv * sizeof *ch->next);
    ch->ptr = malloc((size_t)nv * sizeof *ch->ptr);
    ch->map = malloc((size_t)nv * sizeof *ch->map);
    ch->y = malloc((size_t)3 * nv * sizeof *ch->y);
    if (!ch->order || !ch->colptr || !ch->D || !ch->link || !ch->next || !ch->ptr ||
        !ch->map || !ch->y || nested_dissection(ch, adj_start, adj, x) ||
        symbolic(ch, adj_start, adj) ||
        !(ch->L = malloc((size_t)9 * (ch->nnz > 0 ? ch->nnz : 1) * sizeof *ch->L)) ||
        (method == SPARSE_CHOL_CHOLMOD && sparse_chol_cm_init(ch, adj_start, adj))) {
        sparse_chol_free(ch);
        return -1;
    }
    return 0;
}

void sparse_chol_zero(sparse_chol *ch)
{
    memset(ch->L, 0, (size_t)9 * ch->nnz * sizeof *ch->L);
    memset(ch->D, 0, (size_t)9 * ch->nb * sizeof *ch->D);
}

/* Block (row vertex a, column vertex b) of the symmetric matrix; only the
 * lower triangle in elimination order is stored, so the caller passes every
 * ordered pair and the upper ones are dropped here. */
void sparse_chol_add(sparse_chol *ch, int a, int b, const double *blk)
{
    int r = ch->order[a], c = ch->order[b];
    double *dst;
    if (r == c)
        dst = ch->D + 9 * r;
    else if (r > c)
        dst = sparse_chol_block(ch, r, c);
    else
        return;
    for (int k = 0; k < 9; k++)
        dst[k] += blk[k];
}

double *sparse_chol_diag(sparse_chol *ch, int v) { return ch->D + 9 * ch->order[v]; }

int sparse_chol_factor(sparse_chol *ch)
{
    if (ch->method == SPARSE_CHOL_CHOLMOD)
        return sparse_chol_cm_factor(ch);
    const int n = ch->nb;
    for (int j = 0; j < n; j++)
        ch->link[j] = -1;
    for (int j = 0; j < n; j++) {
        double *D = ch->D + 9 * j;
        for (int p = ch->colptr[j]; p < ch->colptr[j + 1]; p++)
            ch->map[ch->rowidx[p]] = p;
        for (int k = ch->link[j]; k >= 0;) { /* columns k with L(j, k) != 0 */
            int knext = ch->next[k], p0 = ch->ptr[k];
            const double *Ljk = ch->L + 9 * p0;
            blk_sub_abt(D, Ljk, Ljk);
            for (int p = p0 + 1; p < ch->colptr[k + 1]; p++)
                blk_sub_abt(ch->L + 9 * ch->map[ch->rowidx[p]], ch->L + 9 * p, Ljk);
            if (++ch->ptr[k] < ch->colptr[k + 1]) {
                int r = ch->rowidx[ch->ptr[k]];
                ch->next[k] = ch->link[r];
                ch->link[r] = k;
            }
            k = knext;
        }
        if (blk_chol(D))
            return -1;
        for (int p = ch->colptr[j]; p < ch->colptr[j + 1]; p++)
            blk_solve_right_lt(ch->L + 9 * p, D);
        if (ch->colptr[j] < ch->colptr[j + 1]) {
            int r = ch->rowidx[ch->colptr[j]];
            ch->ptr[j] = ch->colptr[j];
            ch->next[j] = ch->link[r];
            ch->link[r] = j;
        }
    }
    return 0;
}

void sparse_chol_solve(sparse_chol *ch, double *b)
{
    if (ch->method == SPARSE_CHOL_CHOLMOD) {
        sparse_chol_cm_solve(ch, b);
        return;
    }
    const int n = ch->nb;
    double *y = ch->y;
    for (int v = 0; v < n; v++)
        memcpy(y + 3 * ch->order[v], b + 3 * v, 3 * sizeof *y);
    for (int j = 0; j < n; j++) { /* L y = b */
        const double *Ld = ch->D + 9 * j;
        double *yj = y + 3 * j;
        yj[0] = yj[0] / Ld[0];
        yj[1] = (yj[1] - Ld[3] * yj[0]) / Ld[4];
        yj[2] = (yj[2] - Ld[6] * yj[0] - Ld[7] * yj[1]) / Ld[8];
        for (int p = ch->colptr[j]; p < ch->colptr[j + 1]; p++) {
            const double *B = ch->L + 9 * p;
            double *yi = y + 3 * ch->rowidx[p];
            for (int r = 0; r < 3; r++)
                yi[r] -= B[3 * r] * yj[0] + B[3 * r + 1] * yj[1] + B[3 * r + 2] * yj[2];
        }
    }
    for (int j = n - 1; j >= 0; j--) { /* L^T x = y */
        double *yj = y + 3 * j;
        for (int p = ch->colptr[j]; p < ch->colptr[j + 1]; p++) {
            const double *B = ch->L + 9 * p, *yi = y + 3 * ch->rowidx[p];
            for (int c = 0; c < 3; c++)
                yj[c] -= B[c] * yi[0] + B[3 + c] * yi[1] + B[6 + c] * yi[2];
        }
        const double *Ld = ch->D + 9 * j;
        yj[2] = yj[2] / Ld[8];
        yj[1] = (yj[1] - Ld[7] * yj[2]) / Ld[4];
        yj[0] = (yj[0] - Ld[3] * yj[1] - Ld[6] * yj[2]) / Ld[0];
    }
    for (int v = 0; v < n; v++)
        memcpy(b + 3 * v, y + 3 * ch->order[v], 3 * sizeof *y);
}

int sparse_chol_method_parse(const char *name)
{
    return strcmp(name, "own") == 0 ? SPARSE_CHOL_OWN
           : strcmp(name, "cholmod") == 0 ? SPARSE_CHOL_CHOLMOD
                                          : -1;
}

const char *sparse_chol_method_name(int method)
{
    return method == SPARSE_CHOL_CHOLMOD ? "cholmod" : "own";
}

int sparse_chol_times(const sparse_chol *ch, const double *x, double *y, int absval)
{
    const int n = ch->nb;
    int *vert = malloc(sizeof *vert * (size_t)(n > 0 ? n : 1)); /* position -> vertex */
    if (!vert)
        return -1;
    for (int v = 0; v < n; v++)
        vert[ch->order[v]] = v;
    memset(y, 0, sizeof *y * 3 * (size_t)n);
    for (int j = 0; j < n; j++) {
        const int b = vert[j];
        for (int p = -1; p < ch->colptr[j + 1] - ch->colptr[j]; p++) {
            /* p = -1: the diagonal block, else the p-th block below it */
            const int a = p < 0 ? b : vert[ch->rowidx[ch->colptr[j] + p]];
            const double *B = p < 0 ? ch->D + 9 * j : ch->L + 9 * (ch->colptr[j] + p);
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++) {
                    double e = absval ? fabs(B[3 * r + c]) : B[3 * r + c];
                    y[3 * a + r] += e * x[3 * b + c];
                    if (p >= 0) /* the upper block, by symmetry */
                        y[3 * b + c] += e * x[3 * a + r];
                }
        }
    }
    free(vert);
    return 0;
}

int sparse_chol_restored(sparse_chol *ch)
{
    return ch->method == SPARSE_CHOL_CHOLMOD ? sparse_chol_cm_factor(ch) : 0;
}

double sparse_chol_factor_over_solve(const sparse_chol *ch)
{
    double lnz = ch->method == SPARSE_CHOL_CHOLMOD ? sparse_chol_cm_entries(ch)
                                                    : 9.0 * ch->nnz + 6.0 * ch->nb;
    double fl = ch->method == SPARSE_CHOL_CHOLMOD ? sparse_chol_cm_flops(ch) : ch->factor_flops;
    return lnz > 0 ? fl / (4.0 * lnz) : 1.0;
}
