/* test_sparse_chol.c -- the block sparse Cholesky (include/sparse_chol.h)
 * against LAPACK's dense dpotrf/dpotrs on the same matrix: a symmetric
 * positive definite matrix in 3x3 blocks on the vertex graph of a jittered
 * planar grid (triangulated, so the pattern is that of a sheet mesh), and
 * the refusal of a matrix that is not positive definite. */
#include "sparse_chol.h"
#include "testutil.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The grid's vertex graph (right, up and one diagonal neighbour), CSR. */
static void grid_graph(int m, int **start, int **adj)
{
    int nv = m * m;
    *start = calloc((size_t)nv + 1, sizeof **start);
    *adj = malloc(sizeof **adj * (size_t)nv * 6);
    int n = 0;
    for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++) {
            (*start)[j * m + i] = n;
            static const int di[6] = {1, -1, 0, 0, 1, -1}, dj[6] = {0, 0, 1, -1, 1, -1};
            for (int k = 0; k < 6; k++) {
                int ii = i + di[k], jj = j + dj[k];
                if (ii >= 0 && ii < m && jj >= 0 && jj < m)
                    (*adj)[n++] = jj * m + ii;
            }
        }
    (*start)[nv] = n;
}

static double urand(void) { return (double)rand() / RAND_MAX - 0.5; }

/* Random blocks on the graph's edges, diagonal blocks made dominant by
 * shift (shift < 0: one negative diagonal entry, not positive definite);
 * into the factor's storage and the dense row-major A (3nv)^2. */
static void fill(sparse_chol *ch, int nv, const int *start, const int *adj, double shift,
                 double *A)
{
    const int n = 3 * nv;
    memset(A, 0, sizeof *A * (size_t)n * n);
    sparse_chol_zero(ch);
    for (int a = 0; a < nv; a++)
        for (int p = start[a]; p < start[a + 1]; p++) {
            int b = adj[p];
            if (b < a)
                continue;
            double blk[9], blt[9];
            for (int k = 0; k < 9; k++)
                blk[k] = urand();
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++)
                    blt[3 * c + r] = blk[3 * r + c];
            sparse_chol_add(ch, a, b, blk);
            sparse_chol_add(ch, b, a, blt);
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++) {
                    A[(size_t)(3 * a + r) * n + 3 * b + c] += blk[3 * r + c];
                    A[(size_t)(3 * b + c) * n + 3 * a + r] += blk[3 * r + c];
                }
        }
    for (int v = 0; v < nv; v++) {
        double d[9] = {0};
        for (int r = 0; r < 3; r++) {
            double rowsum = 0;
            for (int c = 0; c < n; c++)
                rowsum += fabs(A[(size_t)(3 * v + r) * n + c]);
            d[4 * r] = shift < 0 && v == nv / 2 && r == 1 ? -1.0 : rowsum + fabs(shift);
        }
        d[1] = d[3] = 0.1; /* a small symmetric coupling inside the block */
        sparse_chol_add(ch, v, v, d);
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                A[(size_t)(3 * v + r) * n + 3 * v + c] += d[3 * r + c];
    }
}

static void factor_matches_dpotrf(int m)
{
    const int nv = m * m, n = 3 * nv;
    int *start, *adj;
    grid_graph(m, &start, &adj);
    double *x = malloc(sizeof *x * 3 * (size_t)nv);
    srand(11);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++) {
            x[3 * (j * m + i)] = i + 0.3 * urand();
            x[3 * (j * m + i) + 1] = j + 0.3 * urand();
            x[3 * (j * m + i) + 2] = 0;
        }
    sparse_chol ch;
    double *A = malloc(sizeof *A * (size_t)n * n), *b = malloc(sizeof *b * n),
           *y = malloc(sizeof *y * n);
    if (sparse_chol_init(&ch, nv, start, adj, x, SPARSE_CHOL_OWN) != 0) {
        check(0, "sparse_chol_matches_dpotrf", "sparse_chol_init failed");
        goto done;
    }
    fill(&ch, nv, start, adj, 1.0, A);
    for (int i = 0; i < n; i++)
        b[i] = y[i] = urand();
    int rc = sparse_chol_factor(&ch);
    sparse_chol_solve(&ch, y);
    int info = LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', n, A, n);
    if (info == 0)
        info = LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'L', n, 1, A, n, b, 1);
    double dev = 0, ref = 0;
    for (int i = 0; i < n; i++) {
        dev = fmax(dev, fabs(y[i] - b[i]));
        ref = fmax(ref, fabs(b[i]));
    }
    /* diagonally dominant: condition number O(10), both backward stable,
     * so the solutions agree to a small multiple of n eps */
    check(rc == 0 && info == 0 && dev <= 1e3 * n * 2.2e-16 * ref, "sparse_chol_matches_dpotrf",
          "%dx%d grid (n %d, %d off-diagonal blocks of L): max |x - x_dpotrf| / max |x| = %.1e "
          "(<= 1e3 n eps = %.1e)",
          m, m, n, ch.nnz, dev / ref, 1e3 * n * 2.2e-16);
    /* not positive definite: both refuse */
    fill(&ch, nv, start, adj, -1.0, A);
    rc = sparse_chol_factor(&ch);
    info = LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', n, A, n);
    check(rc != 0 && info > 0, "sparse_chol_refuses_indefinite",
          "one negative diagonal entry: sparse_chol_factor %d, dpotrf info %d", rc, info);
    sparse_chol_free(&ch);
done:
    free(start), free(adj), free(x), free(A), free(b), free(y);
}

int main(void)
{
    factor_matches_dpotrf(4);
    factor_matches_dpotrf(17);
    return test_summary();
}
