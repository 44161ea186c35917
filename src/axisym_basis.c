/* axisym_basis.c -- the Chebyshev-Lobatto interpolation of a meridian
 * field on s in [0, 1] and its derivatives at the Gauss-Legendre points of
 * the energy integrals (include/axisym_functional.h; docs/axisym.md,
 * "Discretisation").
 *
 * With x = 2s - 1 and N = n - 1, node j sits at x_j = -cos(pi j/N), where
 * T_k(x_j) = (-1)^k cos(pi j k/N).  The coefficients of the interpolant are
 * the DCT-I of the values, c_k = (2/N) sum''_j f_j T_k(x_j), f = sum''_k c_k
 * T_k (first and last terms halved); the derivatives of T_k follow from
 * T_{k+1} = 2x T_k - T_{k-1} differentiated once and twice. */
#include "axisym_functional.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "quadrature.h"

#define AX_NMAX 129

void ax_basis_free(ax_basis *b)
{
    free(b->node);
    free(b->cheb);
    free(b->sq);
    free(b->wq);
    for (int d = 0; d < 3; d++) {
        free(b->D[d]);
        free(b->end[0][d]);
        free(b->end[1][d]);
    }
    memset(b, 0, sizeof *b);
}

/* T_k and its first two x-derivatives at x, k = 0 .. N. */
static void chebyshev_t(int N, double x, double *t, double *t1, double *t2)
{
    t[0] = 1.0;
    t1[0] = t2[0] = 0.0;
    if (N == 0)
        return;
    t[1] = x;
    t1[1] = 1.0;
    t2[1] = 0.0;
    for (int k = 1; k < N; k++) {
        t[k + 1] = 2.0 * x * t[k] - t[k - 1];
        t1[k + 1] = 2.0 * t[k] + 2.0 * x * t1[k] - t1[k - 1];
        t2[k + 1] = 4.0 * t1[k] + 2.0 * x * t2[k] - t2[k - 1];
    }
}

void ax_basis_rows(const ax_basis *b, double s, double *r0, double *r1, double *r2)
{
    const int n = b->n, N = n - 1;
    double t[AX_NMAX], t1[AX_NMAX], t2[AX_NMAX];
    chebyshev_t(N, 2.0 * s - 1.0, t, t1, t2);
    for (int j = 0; j < n; j++) {
        double a0 = 0.0, a1 = 0.0, a2 = 0.0;
        for (int k = 0; k < n; k++) {
            double c = b->cheb[k * n + j];
            a0 += t[k] * c;
            a1 += t1[k] * c;
            a2 += t2[k] * c;
        }
        if (r0)
            r0[j] = a0;
        if (r1)
            r1[j] = 2.0 * a1; /* d/ds = 2 d/dx */
        if (r2)
            r2[j] = 4.0 * a2;
    }
}

void ax_basis_eval(const ax_basis *b, const double *v, double s, double *f, double *df,
                   double *d2f)
{
    double r0[AX_NMAX], r1[AX_NMAX], r2[AX_NMAX];
    ax_basis_rows(b, s, r0, r1, r2);
    double a0 = 0.0, a1 = 0.0, a2 = 0.0;
    for (int j = 0; j < b->n; j++) {
        a0 += r0[j] * v[j];
        a1 += r1[j] * v[j];
        a2 += r2[j] * v[j];
    }
    if (f)
        *f = a0;
    if (df)
        *df = a1;
    if (d2f)
        *d2f = a2;
}

int ax_basis_init(ax_basis *b, int n, int nq, ds_err *err)
{
    memset(b, 0, sizeof *b);
    if (n < 3 || n > AX_NMAX || nq < 1 || nq > QUAD_GL_MAX)
        return DS_FAIL(err, DS_EINPUT, "axisymmetric basis: %d nodes / %d Gauss points out of "
                       "range (3..%d / 1..%d)", n, nq, AX_NMAX, QUAD_GL_MAX);
    const int N = n - 1;
    b->n = n;
    b->nq = nq;
    b->node = malloc(sizeof(double) * n);
    b->cheb = malloc(sizeof(double) * n * n);
    b->sq = malloc(sizeof(double) * nq);
    b->wq = malloc(sizeof(double) * nq);
    int ok = b->node && b->cheb && b->sq && b->wq;
    for (int d = 0; d < 3; d++) {
        b->D[d] = malloc(sizeof(double) * nq * n);
        b->end[0][d] = malloc(sizeof(double) * n);
        b->end[1][d] = malloc(sizeof(double) * n);
        ok = ok && b->D[d] && b->end[0][d] && b->end[1][d];
    }
    if (!ok) {
        ax_basis_free(b);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    for (int j = 0; j < n; j++)
        b->node[j] = 0.5 * (1.0 - cos(M_PI * j / N));
    for (int k = 0; k < n; k++)
        for (int j = 0; j < n; j++) {
            double tk = cos(M_PI * (double)j * k / N) * ((k % 2) ? -1.0 : 1.0);
            double gj = (j == 0 || j == N) ? 0.5 : 1.0, dk = (k == 0 || k == N) ? 0.5 : 1.0;
            b->cheb[k * n + j] = (2.0 / N) * gj * dk * tk;
        }
    gauss_legendre01(nq, b->sq, b->wq);
    for (int q = 0; q < nq; q++)
        ax_basis_rows(b, b->sq[q], b->D[0] + q * n, b->D[1] + q * n, b->D[2] + q * n);
    for (int e = 0; e < 2; e++)
        ax_basis_rows(b, (double)e, b->end[e][0], b->end[e][1], b->end[e][2]);
    return DS_OK;
}
