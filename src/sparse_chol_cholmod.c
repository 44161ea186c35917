/* sparse_chol_cholmod.c -- the SuiteSparse CHOLMOD back end of sparse_chol
 * (include/sparse_chol.h, SPARSE_CHOL_CHOLMOD): the same block matrix,
 * assembled into the own block storage by sparse_chol_add, is copied into a
 * scalar CHOLMOD matrix (lower triangle, vertex numbering) of the fixed
 * pattern of the vertex graph, and factored supernodally with CHOLMOD's own
 * fill-reducing ordering; cholmod_analyze runs once, at set-up (the pattern
 * is fixed for the run), cholmod_factorize per factorisation. */
#include "sparse_chol.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <suitesparse/cholmod.h>

/* OpenBLAS (cblas.h of the openblas package has them; declared here as in
 * src/main.c) */
int openblas_get_num_threads(void);
void openblas_set_num_threads(int);

/* CHOLMOD's supernodes are small (tens of columns): OpenBLAS's threads in
 * their dgemm/dsyrk/dpotrf only synchronise, and where the other core is
 * busy each barrier waits for a time slice (the g2i factorisation took 4 s
 * at two threads beside a busy loop, 0.09 s at one).  So one BLAS thread
 * inside CHOLMOD; the caller's setting is restored. */
static int blas_single(void)
{
    int t = openblas_get_num_threads();
    if (t != 1)
        openblas_set_num_threads(1);
    return t;
}

static void blas_restore(int t)
{
    if (t != 1)
        openblas_set_num_threads(t);
}

struct sparse_chol_cm {
    cholmod_common c;
    cholmod_sparse *A;   /* 3 nb x 3 nb, lower triangle (stype -1), sorted */
    cholmod_factor *L;
    cholmod_dense *B, *X, *Y, *E; /* solve: right-hand side, solution, work */
    const double **src;  /* per entry of A: where the own storage holds it */
};

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* Where the own storage holds entry (i, j) of block (a, b) of the symmetric
 * matrix: the stored block is the lower one in elimination order. */
static const double *entry_source(const sparse_chol *ch, int a, int b, int i, int j)
{
    int r = ch->order[a], c = ch->order[b];
    if (r == c)
        return ch->D + 9 * r + 3 * i + j;
    if (r > c)
        return sparse_chol_block(ch, r, c) + 3 * i + j;
    return sparse_chol_block(ch, c, r) + 3 * j + i;
}

void sparse_chol_cm_free(sparse_chol *ch)
{
    struct sparse_chol_cm *cm = ch->cm;
    if (!cm)
        return;
    cholmod_free_sparse(&cm->A, &cm->c);
    cholmod_free_factor(&cm->L, &cm->c);
    cholmod_free_dense(&cm->B, &cm->c);
    cholmod_free_dense(&cm->X, &cm->c);
    cholmod_free_dense(&cm->Y, &cm->c);
    cholmod_free_dense(&cm->E, &cm->c);
    cholmod_finish(&cm->c);
    free(cm->src);
    free(cm);
    ch->cm = NULL;
}

/* The scalar pattern of the vertex graph (every block (a, b) of a graph
 * edge or a == b), lower triangle, and its symbolic analysis.  0 or -1. */
int sparse_chol_cm_init(sparse_chol *ch, const int *adj_start, const int *adj)
{
    const int nb = ch->nb, n = 3 * nb;
    struct sparse_chol_cm *cm = calloc(1, sizeof *cm);
    int *nbr = malloc(sizeof *nbr * ((size_t)adj_start[nb] + 1)), rc = -1;
    if (!cm || !nbr) {
        free(cm), free(nbr);
        return -1;
    }
    ch->cm = cm;
    cholmod_start(&cm->c);
    cm->c.supernodal = CHOLMOD_SUPERNODAL;
    cm->c.print = 0;
    /* an upper bound of the entries: 9 per graph pair and diagonal block */
    size_t cap = 9 * ((size_t)adj_start[nb] + nb);
    cm->A = cholmod_allocate_sparse(n, n, cap, 1, 1, -1, CHOLMOD_REAL, &cm->c);
    cm->src = malloc(sizeof *cm->src * cap);
    if (!cm->A || !cm->src)
        goto out;
    int *Ap = cm->A->p, *Ai = cm->A->i, nnz = 0;
    for (int b = 0; b < nb; b++) {
        int cnt = 0;
        nbr[cnt++] = b;
        for (int p = adj_start[b]; p < adj_start[b + 1]; p++)
            if (adj[p] > b)
                nbr[cnt++] = adj[p];
        qsort(nbr, (size_t)cnt, sizeof *nbr, cmp_int);
        for (int j = 0; j < 3; j++) {
            Ap[3 * b + j] = nnz;
            for (int q = 0; q < cnt; q++) {
                if (q > 0 && nbr[q] == nbr[q - 1])
                    continue; /* the graph may list a pair twice */
                for (int i = 0; i < 3; i++)
                    if (3 * nbr[q] + i >= 3 * b + j) {
                        Ai[nnz] = 3 * nbr[q] + i;
                        cm->src[nnz++] = entry_source(ch, nbr[q], b, i, j);
                    }
            }
        }
    }
    Ap[n] = nnz;
    cm->L = cholmod_analyze(cm->A, &cm->c);
    cm->B = cholmod_zeros(n, 1, CHOLMOD_REAL, &cm->c);
    if (cm->L && cm->B && cm->c.status == CHOLMOD_OK)
        rc = 0;
out:
    free(nbr);
    if (rc)
        sparse_chol_cm_free(ch);
    return rc;
}

double sparse_chol_cm_entries(const sparse_chol *ch)
{
    return ch->cm && ch->cm->L ? ch->cm->c.lnz : 0.0;
}

double sparse_chol_cm_flops(const sparse_chol *ch)
{
    return ch->cm && ch->cm->L ? ch->cm->c.fl : 0.0;
}

int sparse_chol_cm_factor(sparse_chol *ch)
{
    struct sparse_chol_cm *cm = ch->cm;
    double *Ax = cm->A->x;
    const int nnz = ((int *)cm->A->p)[cm->A->ncol];
    for (int k = 0; k < nnz; k++)
        Ax[k] = *cm->src[k];
    cm->c.status = CHOLMOD_OK;
    int t = blas_single();
    int ok = cholmod_factorize(cm->A, cm->L, &cm->c);
    blas_restore(t);
    return ok && cm->c.status == CHOLMOD_OK && cm->L->minor == cm->L->n ? 0 : -1;
}

void sparse_chol_cm_solve(sparse_chol *ch, double *b)
{
    struct sparse_chol_cm *cm = ch->cm;
    const size_t n = 3 * (size_t)ch->nb;
    memcpy(cm->B->x, b, n * sizeof *b);
    int t = blas_single();
    int ok = cholmod_solve2(CHOLMOD_A, cm->L, cm->B, NULL, &cm->X, NULL, &cm->Y, &cm->E, &cm->c);
    blas_restore(t);
    if (ok)
        memcpy(b, cm->X->x, n * sizeof *b);
    else /* out of memory: a result the caller's finiteness checks refuse */
        for (size_t i = 0; i < n; i++)
            b[i] = NAN;
}
