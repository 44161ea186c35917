/* sparse_chol.h -- a generic sparse Cholesky factorisation of a symmetric
 * positive definite matrix in 3x3 blocks, one block row per vertex of a
 * planar mesh (the vertex graph gives the pattern, the planar positions
 * the nested-dissection order).  No knowledge of what the matrix means:
 * the sheet's Newton solver (sheet_solver.h) is its user.  Tested against
 * LAPACK's dense dpotrf (tests/test_sparse_chol.c). */
#ifndef DS_SPARSE_CHOL_H
#define DS_SPARSE_CHOL_H

/* The factorisation behind the interface: the own left-looking block
 * Cholesky (src/sparse_chol.c) or SuiteSparse CHOLMOD, supernodal, with its
 * own ordering (src/sparse_chol_cholmod.c).  Either is the other's test
 * oracle (tests/test_sparse_chol.c). */
enum { SPARSE_CHOL_OWN = 0, SPARSE_CHOL_CHOLMOD = 1 };
/* The one of the runs (--sheet-solver): the faster on the default and fine
 * sheets (docs/model.md, "Why the sheet is quasi-static, and how"). */
#define SPARSE_CHOL_DEFAULT SPARSE_CHOL_CHOLMOD

/* Sparse Cholesky factor in 3x3 blocks, one block per pair of vertices
 * (src/sparse_chol.c): nested-dissection order, left-looking factorisation. */
typedef struct sparse_chol {
    int method;        /* SPARSE_CHOL_* */
    int nb;            /* block rows (vertices) */
    int nnz;           /* off-diagonal blocks of L */
    int *order;        /* nb: elimination position of each vertex */
    int *colptr;       /* nb+1: off-diagonal blocks of column j of L ... */
    int *rowidx;       /* ... and their rows, ascending */
    double *L;         /* 9 nnz: blocks L(row, col), row-major */
    double *D;         /* 9 nb: diagonal blocks (matrix, then factor) */
    int *link, *next, *ptr, *map; /* factorisation work */
    double *y;         /* 3 nb: solve work */
    double factor_flops; /* of a factorisation (own: from the symbolic pattern) */
    struct sparse_chol_cm *cm; /* CHOLMOD's matrix and factor (method CHOLMOD) */
} sparse_chol;

/* Order and analyse the symmetric block pattern given by the vertex graph
 * (CSR adj_start/adj, must include every pair an element couples) using
 * the planar positions x (3 nv) for the bisection; with method
 * SPARSE_CHOL_CHOLMOD also CHOLMOD's analysis of the same pattern.  Returns
 * 0 or -1 (out of memory). */
int sparse_chol_init(sparse_chol *ch, int nv, const int *adj_start, const int *adj,
                    const double *x, int method);
void sparse_chol_free(sparse_chol *ch);
void sparse_chol_zero(sparse_chol *ch);
/* Add the 3x3 block (rows: components of vertex a, columns: of b); pass
 * every ordered pair (a, b), the upper triangle is dropped. */
void sparse_chol_add(sparse_chol *ch, int a, int b, const double *blk);
/* The diagonal block of vertex v (before factorisation: the matrix). */
double *sparse_chol_diag(sparse_chol *ch, int v);
/* In place (own; CHOLMOD keeps the matrix and factors a copy); 0, or -1 if
 * the matrix is not positive definite. */
int sparse_chol_factor(sparse_chol *ch);
/* b (3 nv, vertex numbering) <- A^-1 b with the factor. */
void sparse_chol_solve(sparse_chol *ch, double *b);
/* y = A x (absval: |A| x) with the matrix in the block storage, i.e. before
 * an own factorisation or at any time with CHOLMOD (which factors a copy).
 * 0 or -1 (out of memory). */
int sparse_chol_times(const sparse_chol *ch, const double *x, double *y, int absval);
/* The block storage (L, D) was restored (a checkpoint) from one that held
 * a factor: the own one is that factor again; CHOLMOD's storage holds the
 * matrix it factored, which is factored again here.  0 or -1. */
int sparse_chol_restored(sparse_chol *ch);
/* A factorisation's flops over a solve's (4 per entry of L), from the
 * analysis: what a factorisation costs in solves. */
double sparse_chol_factor_over_solve(const sparse_chol *ch);
/* "own" or "cholmod" -> SPARSE_CHOL_*, -1 if neither; and back. */
int sparse_chol_method_parse(const char *name);
const char *sparse_chol_method_name(int method);

/* ---- module internals ---- */

/* The stored block of L (or of the matrix before factorisation) at
 * elimination row r > column c; the pattern must contain it.  Inline: the
 * CHOLMOD back end reads the storage too, and does not call back. */
static inline double *sparse_chol_block(const sparse_chol *ch, int r, int c)
{
    int lo = ch->colptr[c], hi = ch->colptr[c + 1] - 1;
    while (lo < hi) { /* the pattern contains r: plain bisection */
        int mid = (lo + hi) / 2;
        if (ch->rowidx[mid] < r)
            lo = mid + 1;
        else
            hi = mid;
    }
    return ch->L + 9 * lo;
}
/* The CHOLMOD back end (src/sparse_chol_cholmod.c). */
int sparse_chol_cm_init(sparse_chol *ch, const int *adj_start, const int *adj);
void sparse_chol_cm_free(sparse_chol *ch);
int sparse_chol_cm_factor(sparse_chol *ch);
void sparse_chol_cm_solve(sparse_chol *ch, double *b);
/* Entries of CHOLMOD's factor L (its analysis's count). */
double sparse_chol_cm_entries(const sparse_chol *ch);
/* Flops of one factorisation (its analysis's count). */
double sparse_chol_cm_flops(const sparse_chol *ch);

#endif
