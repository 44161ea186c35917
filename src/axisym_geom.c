/* axisym_geom.c -- the meridian's cubic splines as a fixed linear map from
 * the nodes, and the integrals of the energy, volume and mass over it
 * (include/axisym_bem.h). */
#include "axisym_bem.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "quadrature.h"

/* Slopes of a uniform cubic spline through v_0..v_n as a matrix:
 * m = Ms v, Ms (n+1) x (n+1) row-major.  odd: the value at an axis end is 0
 * and the curve continues as -v (r); otherwise it continues as +v (z). */
static int spline_slopes(int n, const int end[2], int odd, double *Ms)
{
    int N = n + 1;
    double *A = calloc((size_t)N * N, sizeof(double));
    lapack_int *piv = malloc(sizeof(lapack_int) * (size_t)N);
    if (!A || !piv) {
        free(A);
        free(piv);
        return -1;
    }
    memset(Ms, 0, sizeof(double) * (size_t)N * N);
#define AA(i, j) A[(i) * N + (j)]
#define RR(i, j) Ms[(i) * N + (j)]
    for (int i = 1; i < n; i++) { /* continuity of the second derivative */
        AA(i, i - 1) = 1, AA(i, i) = 4, AA(i, i + 1) = 1;
        RR(i, i + 1) = 3, RR(i, i - 1) = -3;
    }
    /* start */
    if (end[0] == AX_END_FREE) { /* not-a-knot: d_0 = d_1 */
        AA(0, 0) = 1, AA(0, 2) = -1;
        RR(0, 0) = -2, RR(0, 1) = 4, RR(0, 2) = -2;
    } else if (odd) { /* m_-1 = m_1, v_-1 = -v_1 */
        AA(0, 0) = 4, AA(0, 1) = 2;
        RR(0, 1) = 6;
    } else {
        AA(0, 0) = 1;
    }
    if (end[1] == AX_END_FREE) { /* d_(n-2) = d_(n-1) */
        AA(n, n - 2) = 1, AA(n, n) = -1;
        RR(n, n - 2) = -2, RR(n, n - 1) = 4, RR(n, n) = -2;
    } else if (odd) {
        AA(n, n - 1) = 2, AA(n, n) = 4;
        RR(n, n - 1) = -6;
    } else {
        AA(n, n) = 1;
    }
#undef AA
#undef RR
    lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, N, N, A, N, piv, Ms, N);
    free(A);
    free(piv);
    return info == 0 ? 0 : -1;
}

/* the cubic coefficients of each element of one piece into c (nel x 4 x nn) */
static int piece_coeffs(const ax_bem *b, int p, int odd, double *c)
{
    int n = b->piece_ne[p], N = n + 1, f = b->piece_first[p], nn = b->nn;
    double *Ms = malloc(sizeof(double) * (size_t)N * N);
    if (!Ms || spline_slopes(n, b->piece_end[p], odd, Ms)) {
        free(Ms);
        return -1;
    }
    int e0 = 0;
    for (int q = 0; q < p; q++)
        e0 += b->piece_ne[q];
    for (int e = 0; e < n; e++) {
        double *ce = c + (size_t)(e0 + e) * 4 * nn;
        for (int j = 0; j < N; j++) {
            double m0 = Ms[e * N + j], m1 = Ms[(e + 1) * N + j];
            double v0 = j == e, v1 = j == e + 1;
            ce[0 * nn + f + j] = v0;
            ce[1 * nn + f + j] = m0;
            ce[2 * nn + f + j] = 3 * (v1 - v0) - 2 * m0 - m1;
            ce[3 * nn + f + j] = 2 * (v0 - v1) + m0 + m1;
        }
    }
    free(Ms);
    /* r of an axis node is 0 by construction: no basis function */
    if (odd)
        for (int s = 0; s < 2; s++)
            if (b->piece_end[p][s] == AX_END_AXIS) {
                int node = f + (s ? n : 0);
                for (int e = 0; e < n; e++)
                    for (int m = 0; m < 4; m++)
                        c[((size_t)(e0 + e) * 4 + m) * nn + node] = 0.0;
            }
    return 0;
}

/* Graded Gauss rule on [0,1] toward 0: levels [s^(l+1), s^l], l < levels,
 * and [0, s^levels].  Level l has max(AX_GRADE_MIN, points - l) points: every
 * level sees the singularity at the same relative distance, so the same
 * relative Gauss error, while its share of the integral falls like s^l. */
static int graded_rule(int levels, int points, double *x, double *w)
{
    double gx[AX_GRADE_MAX], gw[AX_GRADE_MAX];
    double hi = 1.0;
    int k = 0;
    for (int l = 0; l <= levels; l++) {
        double lo = l == levels ? 0.0 : hi * AX_GRADE_RATIO;
        int np = points - l > AX_GRADE_MIN ? points - l : AX_GRADE_MIN;
        gauss_legendre01(np, gx, gw);
        for (int q = 0; q < np; q++, k++) {
            x[k] = lo + (hi - lo) * gx[q];
            w[k] = (hi - lo) * gw[q];
        }
        hi = lo;
    }
    return k;
}

int ax_bem_set_grading(ax_bem *b, int levels, int points, ds_err *err)
{
    if (levels < 1 || levels > AX_GRADE_MAX_LEVELS || points < AX_GRADE_MIN || points > AX_GRADE_MAX)
        return DS_FAIL(err, DS_EINPUT, "graded rule of %d levels x %d points (levels 1..%d, points %d..%d)",
                       levels, points, AX_GRADE_MAX_LEVELS, AX_GRADE_MIN, AX_GRADE_MAX);
    b->ngr = graded_rule(levels, points, b->grx, b->grw);
    return DS_OK;
}

int ax_bem_init(ax_bem *b, int npiece, const int *ne, const int (*ends)[2], double eta,
                ds_err *err)
{
    memset(b, 0, sizeof *b);
    if (npiece < 1 || npiece > 2)
        return DS_FAIL(err, DS_EINPUT, "meridian of %d pieces (1 or 2)", npiece);
    b->npiece = npiece;
    b->eta = eta;
    b->subtract = 1;
    int first = 0;
    for (int p = 0; p < npiece; p++) {
        if (ne[p] < 3)
            return DS_FAIL(err, DS_EINPUT, "piece %d has %d elements (at least 3)", p, ne[p]);
        b->piece_first[p] = first;
        b->piece_ne[p] = ne[p];
        b->piece_end[p][0] = ends[p][0];
        b->piece_end[p][1] = ends[p][1];
        first += ne[p];
        b->nel += ne[p];
    }
    b->nn = first + 1;
    int nn = b->nn, nel = b->nel;
    b->nq = nel * AX_GAUSS;
    size_t cs = (size_t)nel * 4 * nn, qs = (size_t)b->nq * nn;
    b->el_node0 = malloc(sizeof(int) * (size_t)nel);
    b->el_piece = malloc(sizeof(int) * (size_t)nel);
    b->cr = calloc(cs, sizeof(double));
    b->cz = calloc(cs, sizeof(double));
    b->qt = malloc(sizeof(double) * (size_t)b->nq);
    b->qw = malloc(sizeof(double) * (size_t)b->nq);
    b->Sr = malloc(sizeof(double) * qs);
    b->Sz = malloc(sizeof(double) * qs);
    b->Tr = malloc(sizeof(double) * qs);
    b->Tz = malloc(sizeof(double) * qs);
    b->grx = malloc(sizeof(double) * (AX_GRADE_MAX_LEVELS + 1) * AX_GRADE_MAX);
    b->grw = malloc(sizeof(double) * (AX_GRADE_MAX_LEVELS + 1) * AX_GRADE_MAX);
    if (!b->el_node0 || !b->el_piece || !b->cr || !b->cz || !b->qt || !b->qw || !b->Sr ||
        !b->Sz || !b->Tr || !b->Tz || !b->grx || !b->grw) {
        ax_bem_free(b);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory (meridian of %d nodes)", nn);
    }
    int e = 0;
    for (int p = 0; p < npiece; p++)
        for (int k = 0; k < ne[p]; k++, e++) {
            b->el_node0[e] = b->piece_first[p] + k;
            b->el_piece[e] = p;
        }
    for (int p = 0; p < npiece; p++)
        if (piece_coeffs(b, p, 1, b->cr) || piece_coeffs(b, p, 0, b->cz)) {
            ax_bem_free(b);
            return DS_FAIL(err, DS_ENUMERIC, "spline system of piece %d is singular", p);
        }
    double gx[AX_GAUSS], gw[AX_GAUSS];
    gauss_legendre01(AX_GAUSS, gx, gw);
    for (e = 0; e < nel; e++)
        for (int g = 0; g < AX_GAUSS; g++) {
            int q = e * AX_GAUSS + g;
            double t = gx[g];
            b->qt[q] = t;
            b->qw[q] = gw[g];
            const double *cr = b->cr + (size_t)e * 4 * nn, *cz = b->cz + (size_t)e * 4 * nn;
            for (int j = 0; j < nn; j++) {
                b->Sr[(size_t)q * nn + j] =
                    cr[j] + t * (cr[nn + j] + t * (cr[2 * nn + j] + t * cr[3 * nn + j]));
                b->Sz[(size_t)q * nn + j] =
                    cz[j] + t * (cz[nn + j] + t * (cz[2 * nn + j] + t * cz[3 * nn + j]));
                b->Tr[(size_t)q * nn + j] = cr[nn + j] + t * (2 * cr[2 * nn + j] + 3 * t * cr[3 * nn + j]);
                b->Tz[(size_t)q * nn + j] = cz[nn + j] + t * (2 * cz[2 * nn + j] + 3 * t * cz[3 * nn + j]);
            }
        }
    b->ngr = graded_rule(AX_GRADE_LEVELS, AX_GRADE_POINTS, b->grx, b->grw);
    return DS_OK;
}

void ax_bem_free(ax_bem *b)
{
    free(b->el_node0), free(b->el_piece), free(b->cr), free(b->cz), free(b->qt), free(b->qw);
    free(b->Sr), free(b->Sz), free(b->Tr), free(b->Tz), free(b->grx), free(b->grw);
    memset(b, 0, sizeof *b);
}

int ax_points_alloc(const ax_bem *b, ax_points *p)
{
    double *m = malloc(sizeof(double) * 7 * (size_t)b->nq);
    if (!m)
        return -1;
    p->r = m, p->z = m + b->nq, p->rp = m + 2 * b->nq, p->zp = m + 3 * b->nq;
    p->J = m + 4 * b->nq, p->nr = m + 5 * b->nq, p->nz = m + 6 * b->nq;
    return 0;
}

void ax_points_free(ax_points *p)
{
    free(p->r);
    memset(p, 0, sizeof *p);
}

static double dotx(const double *row, const double *x, int nn, int comp)
{
    double s = 0;
    for (int j = 0; j < nn; j++)
        s += row[j] * x[2 * j + comp];
    return s;
}

void ax_points_eval(const ax_bem *b, const double *x, ax_points *p)
{
    int nn = b->nn;
    for (int q = 0; q < b->nq; q++) {
        size_t o = (size_t)q * nn;
        p->r[q] = dotx(b->Sr + o, x, nn, 0);
        p->z[q] = dotx(b->Sz + o, x, nn, 1);
        p->rp[q] = dotx(b->Tr + o, x, nn, 0);
        p->zp[q] = dotx(b->Tz + o, x, nn, 1);
        p->J[q] = hypot(p->rp[q], p->zp[q]);
        p->nr[q] = -p->zp[q] / p->J[q];
        p->nz[q] = p->rp[q] / p->J[q];
    }
}

void ax_bem_element_point(const ax_bem *b, const double *x, int e, double t, double pos[2],
                          double tan[2])
{
    int nn = b->nn;
    const double *c[2] = {b->cr + (size_t)e * 4 * nn, b->cz + (size_t)e * 4 * nn};
    for (int a = 0; a < 2; a++) {
        double k[4];
        for (int m = 0; m < 4; m++)
            k[m] = dotx(c[a] + m * nn, x, nn, a);
        pos[a] = k[0] + t * (k[1] + t * (k[2] + t * k[3]));
        tan[a] = k[1] + t * (2 * k[2] + 3 * t * k[3]);
    }
}

void ax_bem_mass(const ax_bem *b, const double *x, int e0, int e1, double *Mass)
{
    int nn = b->nn, n2 = 2 * nn;
    ax_points p;
    memset(Mass, 0, sizeof(double) * (size_t)n2 * n2);
    if (ax_points_alloc(b, &p))
        return;
    ax_points_eval(b, x, &p);
    for (int q = e0 * AX_GAUSS; q < e1 * AX_GAUSS; q++) {
        double w = 2 * M_PI * p.r[q] * p.J[q] * b->qw[q];
        const double *S[2] = {b->Sr + (size_t)q * nn, b->Sz + (size_t)q * nn};
        for (int a = 0; a < 2; a++)
            for (int i = 0; i < nn; i++) {
                double wi = w * S[a][i];
                if (wi == 0.0)
                    continue;
                double *row = Mass + (size_t)(2 * i + a) * n2 + a;
                for (int j = 0; j < nn; j++)
                    row[2 * j] += wi * S[a][j];
            }
    }
    ax_points_free(&p);
}

double ax_bem_area(const ax_bem *b, const double *x, int e0, int e1, double scale, double *grad)
{
    int nn = b->nn;
    double A = 0;
    ax_points p;
    if (ax_points_alloc(b, &p))
        return NAN;
    ax_points_eval(b, x, &p);
    for (int q = e0 * AX_GAUSS; q < e1 * AX_GAUSS; q++) {
        double w = 2 * M_PI * b->qw[q];
        A += w * p.r[q] * p.J[q];
        if (!grad)
            continue;
        /* d(r J) = J dr + r (r' dr' + z' dz')/J */
        double gr = w * p.J[q] * scale, grp = w * p.r[q] * p.rp[q] / p.J[q] * scale,
               gzp = w * p.r[q] * p.zp[q] / p.J[q] * scale;
        size_t o = (size_t)q * nn;
        for (int j = 0; j < nn; j++) {
            grad[2 * j] += gr * b->Sr[o + j] + grp * b->Tr[o + j];
            grad[2 * j + 1] += gzp * b->Tz[o + j];
        }
    }
    ax_points_free(&p);
    return A;
}

double ax_bem_volume(const ax_bem *b, const double *x, double *grad)
{
    int nn = b->nn;
    double V = 0;
    ax_points p;
    if (ax_points_alloc(b, &p))
        return NAN;
    ax_points_eval(b, x, &p);
    if (grad)
        memset(grad, 0, sizeof(double) * 2 * (size_t)nn);
    for (int q = 0; q < b->nq; q++) {
        double w = -M_PI * b->qw[q];
        V += w * p.r[q] * p.r[q] * p.zp[q];
        if (!grad)
            continue;
        double gr = 2 * w * p.r[q] * p.zp[q], gzp = w * p.r[q] * p.r[q];
        size_t o = (size_t)q * nn;
        for (int j = 0; j < nn; j++) {
            grad[2 * j] += gr * b->Sr[o + j];
            grad[2 * j + 1] += gzp * b->Tz[o + j];
        }
    }
    ax_points_free(&p);
    return V;
}

void ax_bem_element_coeffs(const ax_bem *b, const double *x, double *k)
{
    int nn = b->nn;
    for (int e = 0; e < b->nel; e++)
        for (int a = 0; a < 2; a++) {
            const double *c = (a ? b->cz : b->cr) + (size_t)e * 4 * nn;
            for (int m = 0; m < 4; m++)
                k[(e * 2 + a) * 4 + m] = dotx(c + m * nn, x, nn, a);
        }
}
