/* axisym_bem.c -- assembly of the axisymmetric single- and double-layer
 * operators X and CY on the spline meridian (include/axisym_bem.h,
 * docs/axisym_bem.md).
 *
 * Collocation at the nodes.  On the (at most two) elements that end at the
 * target node the kernels are log-singular at that end: there the points of
 * a geometrically graded Gauss rule are used, the differences x - x_i and
 * n . (x - x_i) are formed from the element's cubic in powers of (tau -
 * tau0) (no cancellation), and the single layer's -2 log singularity is
 * subtracted and integrated analytically (Eq. (ax_log_subtraction) of the
 * doc).  All other elements use AX_GAUSS Gauss points; their kernel rows are
 * multiplied into the spline basis by one dgemm per component. */
#include "axisym_bem.h"

#include <cblas.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ring_kernel.h"

static double cross2(const double a[2], const double b[2]) { return a[0] * b[1] - a[1] * b[0]; }

static int is_axis_node(const ax_bem *b, int i)
{
    for (int p = 0; p < b->npiece; p++) {
        if (b->piece_end[p][0] == AX_END_AXIS && i == b->piece_first[p])
            return 1;
        if (b->piece_end[p][1] == AX_END_AXIS && i == b->piece_first[p] + b->piece_ne[p])
            return 1;
    }
    return 0;
}

/* The graded points of self element e (target node i at tau0 = 0 or 1):
 * kernel times basis added straight into the rows of X and CY, the jump
 * coefficient's integral into c. */
static void self_element(const ax_bem *b, const double *k, int e, int tau0, int i, double r0,
                         double *X, double *CY, double c[2][2])
{
    int nn = b->nn, n2 = 2 * nn;
    const double *kr = k + (e * 2 + 0) * 4, *kz = k + (e * 2 + 1) * 4;
    const double *cb[2] = {b->cr + (size_t)e * 4 * nn, b->cz + (size_t)e * 4 * nn};
    const double sx = 1.0 / (8 * M_PI * b->eta), sy = 1.0 / (8 * M_PI);
    double J0 = tau0 == 0 ? hypot(kr[1], kz[1])
                          : hypot(kr[1] + 2 * kr[2] + 3 * kr[3], kz[1] + 2 * kz[2] + 3 * kz[3]);
    int subtract = b->subtract && r0 > 0;
    for (int g = 0; g < b->ngr; g++) {
        double s = b->grx[g], t = tau0 == 0 ? s : 1.0 - s;
        double D[2], E[2], tan[2], pos[2];
        for (int a = 0; a < 2; a++) {
            const double *kk = a ? kz : kr;
            pos[a] = kk[0] + t * (kk[1] + t * (kk[2] + t * kk[3]));
            tan[a] = kk[1] + t * (2 * kk[2] + 3 * t * kk[3]);
            if (tau0 == 0) {
                D[a] = kk[1] + t * (kk[2] + t * kk[3]);
                E[a] = kk[2] + 2 * t * kk[3];
            } else {
                D[a] = kk[1] + kk[2] * (t + 1) + kk[3] * (t * t + t + 1);
                E[a] = kk[2] + kk[3] * (2 * t + 1);
            }
        }
        double J = hypot(tan[0], tan[1]), ds = tau0 == 0 ? t : t - 1.0;
        ring_geom geo = {r0, pos[0], ds * D[0], ds * D[1], -tan[1] / J, tan[0] / J,
                         ds * ds * cross2(E, D) / J};
        ring_out o;
        ring_kernel_eval(&geo, &o);
        double om = b->grw[g] * J;
        for (int bb = 0; bb < 2; bb++) {
            const double *cc = cb[bb];
            for (int a = 0; a < 2; a++) {
                double wx = om * sx * o.M[a][bb], wy = om * sy * o.Q[a][bb];
                double *rx = X + (size_t)(2 * i + a) * n2 + bb, *ry = CY + (size_t)(2 * i + a) * n2 + bb;
                for (int j = 0; j < nn; j++) {
                    double phi = cc[j] + t * (cc[nn + j] + t * (cc[2 * nn + j] + t * cc[3 * nn + j]));
                    rx[2 * j] += wx * phi;
                    ry[2 * j] += wy * phi;
                }
            }
        }
        for (int a = 0; a < 2; a++) {
            c[a][0] -= om * sy * o.Q1[a];
            c[a][1] -= om * sy * o.Q[a][1];
        }
        if (subtract) /* Eq. (ax_log_subtraction): M_aa J phi_i + 2 J0 log(J0 |tau - tau0|) */
            for (int a = 0; a < 2; a++)
                X[(size_t)(2 * i + a) * n2 + 2 * i + a] += sx * b->grw[g] * 2 * J0 * log(J0 * s);
    }
    if (subtract)
        for (int a = 0; a < 2; a++)
            X[(size_t)(2 * i + a) * n2 + 2 * i + a] += sx * (-2 * J0 * (log(J0) - 1));
}

int ax_bem_assemble(const ax_bem *b, const double *x, double *X, double *CY, ds_err *err)
{
    int nn = b->nn, n2 = 2 * nn, nq = b->nq;
    size_t an = (size_t)n2 * nq;
    double *AX = calloc(4 * an, sizeof(double));
    double *k = malloc(sizeof(double) * 8 * (size_t)b->nel);
    double *T = malloc(sizeof(double) * (size_t)n2 * nn);
    ax_points p = {0};
    if (!AX || !k || !T || ax_points_alloc(b, &p)) {
        free(AX), free(k), free(T), ax_points_free(&p);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory assembling %d nodes", nn);
    }
    double *AY = AX + 2 * an; /* AX[bb*an + row*nq + q], AY likewise */
    ax_points_eval(b, x, &p);
    ax_bem_element_coeffs(b, x, k);
    memset(X, 0, sizeof(double) * (size_t)n2 * n2);
    memset(CY, 0, sizeof(double) * (size_t)n2 * n2);
    const double sx = 1.0 / (8 * M_PI * b->eta), sy = 1.0 / (8 * M_PI);
    int fail = 0;
#pragma omp parallel
    {
        double *kb = malloc(sizeof(double) * 10 * (size_t)nq);
        if (!kb) {
#pragma omp atomic write
            fail = 1;
        }
#pragma omp for schedule(dynamic, 4)
        for (int i = 0; i < nn; i++) {
            if (!kb)
                continue;
            double r0 = x[2 * i], z0 = x[2 * i + 1], c[2][2] = {{0, 0}, {0, 0}};
            ring_kernel_points(r0, z0, nq, p.r, p.z, p.nr, p.nz, kb);
            for (int q = 0; q < nq; q++) {
                int e = q / AX_GAUSS, n0 = b->el_node0[e];
                if (n0 == i || n0 + 1 == i)
                    continue; /* self element: graded rule below */
                const double *o = kb + 10 * (size_t)q;
                double om = b->qw[q] * p.J[q];
                for (int a = 0; a < 2; a++)
                    for (int bb = 0; bb < 2; bb++) {
                        AX[bb * an + (size_t)(2 * i + a) * nq + q] = om * sx * o[2 * a + bb];
                        AY[bb * an + (size_t)(2 * i + a) * nq + q] = om * sy * o[4 + 2 * a + bb];
                    }
                for (int a = 0; a < 2; a++) {
                    c[a][0] -= om * sy * o[8 + a];
                    c[a][1] -= om * sy * o[4 + 2 * a + 1];
                }
            }
            for (int e = 0; e < b->nel; e++) {
                if (b->el_node0[e] == i)
                    self_element(b, k, e, 0, i, r0, X, CY, c);
                else if (b->el_node0[e] + 1 == i)
                    self_element(b, k, e, 1, i, r0, X, CY, c);
            }
            for (int a = 0; a < 2; a++)
                for (int bb = 0; bb < 2; bb++)
                    CY[(size_t)(2 * i + a) * n2 + 2 * i + bb] += c[a][bb];
        }
        free(kb);
    }
    if (fail) {
        free(AX), free(k), free(T), ax_points_free(&p);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory assembling %d nodes", nn);
    }
    for (int m = 0; m < 2; m++) {
        double *dst = m ? CY : X;
        for (int bb = 0; bb < 2; bb++) {
            cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n2, nn, nq, 1.0,
                        AX + (size_t)(2 * m + bb) * an, nq, bb ? b->Sz : b->Sr, nn, 0.0, T, nn);
            for (int r = 0; r < n2; r++)
                for (int j = 0; j < nn; j++)
                    dst[(size_t)r * n2 + 2 * j + bb] += T[(size_t)r * nn + j];
        }
    }
    for (int i = 0; i < nn; i++)
        if (is_axis_node(b, i)) { /* u_r = 0 on the axis */
            memset(X + (size_t)(2 * i) * n2, 0, sizeof(double) * (size_t)n2);
            memset(CY + (size_t)(2 * i) * n2, 0, sizeof(double) * (size_t)n2);
            CY[(size_t)(2 * i) * n2 + 2 * i] = 1.0;
        }
    free(AX), free(k), free(T), ax_points_free(&p);
    return DS_OK;
}
