/* stokes_panel_ref.c -- reference twin of stokes_panel.c: the same quadrature
 * (quadrature.h, docs/kernels.md), written plainly, one target and one panel
 * at a time.  It is the oracle of tests/test_stokes.c; keep it obviously right
 * rather than fast.
 *
 * For target vertex i and triangle t, each corner k of t (vertex j) owns the
 * dual quadrilateral made of two sub-triangles (dual_subtriangle); their
 * integrals go to the 3x3 blocks X_ij and Y_ij (SPEC section 4, paper
 * Eq. friction_droplet).  Symmetric 3x3 blocks are summed as six numbers in
 * the order xx xy xz yy yz zz.
 */
#include "stokes_panel.h"

#include "quadrature.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double delta6[6] = {1, 0, 0, 1, 0, 1};
static const int sym_a[6] = {0, 0, 0, 1, 1, 2}, sym_b[6] = {0, 1, 2, 1, 2, 2};

/* One quadrature point r with area weight w: adds w O(r_i - r) to o and, if t
 * is given, w T(r - r_i).n to t.  O is even in its argument, T odd. */
static void kernel_point(const double *ri, const double *r, const double *n, double w, double o[6],
                         double t[6])
{
    double d[3] = {r[0] - ri[0], r[1] - ri[1], r[2] - ri[2]};
    double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    double rinv = 1.0 / sqrt(r2);
    double r3 = rinv * rinv * rinv;
    double dn = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
    double s = -6.0 * dn * r3 * rinv * rinv;
    for (int m = 0; m < 6; m++) {
        double dd = d[sym_a[m]] * d[sym_b[m]];
        o[m] += w * (delta6[m] * rinv + dd * r3);
        if (t)
            t[m] += w * s * dd;
    }
}

/* A symmetric rule on the flat sub-triangle S; returns the kernel evaluations. */
static int rule_on(const double *ri, const double S[3][3], const double *n, tri_rule rule,
                    double o[6], double t[6])
{
    double area = quad_tri_area(S);
    for (int q = 0; q < rule.n; q++) {
        double r[3];
        for (int d = 0; d < 3; d++)
            r[d] = rule.bary[q][0] * S[0][d] + rule.bary[q][1] * S[1][d] + rule.bary[q][2] * S[2][d];
        kernel_point(ri, r, n, area * rule.w[q], o, t);
    }
    return rule.n;
}

/* The far rule on the dual quadrilateral of corner k of triangle v (area_t
 * its area); returns the kernel evaluations. */
static int quad_on(const double *ri, const double *const v[3], int k, double area_t,
                   const double *n, quad_rule rule, double o[6], double t[6])
{
    const double *a = v[k], *b = v[(k + 1) % 3], *c = v[(k + 2) % 3];
    for (int q = 0; q < rule.n; q++) {
        double r[3];
        for (int d = 0; d < 3; d++)
            r[d] = a[d] + rule.xi[q] * (b[d] - a[d]) + rule.eta[q] * (c[d] - a[d]);
        kernel_point(ri, r, n, area_t / 3.0 * rule.w[q], o, t);
    }
    return rule.n;
}

/* Near panels: split S into four at its edge midpoints while the target is
 * closer than near_ratio times the piece's size, then the medium rule. */
static int near_on(const double *ri, const double S[3][3], const double *n, int depth,
                    const stokes_quad_opts *op, double o[6], double t[6])
{
    double c[3], h = quad_tri_size(S);
    for (int d = 0; d < 3; d++)
        c[d] = (S[0][d] + S[1][d] + S[2][d]) / 3.0;
    double d2 = (c[0] - ri[0]) * (c[0] - ri[0]) + (c[1] - ri[1]) * (c[1] - ri[1]) +
                (c[2] - ri[2]) * (c[2] - ri[2]);
    double hn = op->near_ratio * h;
    if (depth >= op->max_depth || d2 >= hn * hn)
        return rule_on(ri, S, n, tri_rule_get(QUAD_MEDIUM_POINTS), o, t);
    double m[3][3];
    for (int e = 0; e < 3; e++)
        for (int d = 0; d < 3; d++)
            m[e][d] = 0.5 * (S[e][d] + S[(e + 1) % 3][d]); /* m[e] on edge e, e+1 */
    double C[4][3][3];
    for (int d = 0; d < 3; d++) {
        C[0][0][d] = S[0][d], C[0][1][d] = m[0][d], C[0][2][d] = m[2][d];
        C[1][0][d] = m[0][d], C[1][1][d] = S[1][d], C[1][2][d] = m[1][d];
        C[2][0][d] = m[2][d], C[2][1][d] = m[1][d], C[2][2][d] = S[2][d];
        C[3][0][d] = m[0][d], C[3][1][d] = m[1][d], C[3][2][d] = m[2][d];
    }
    int evals = 0;
    for (int q = 0; q < 4; q++)
        evals += near_on(ri, C[q], n, depth + 1, op, o, t);
    return evals;
}

/* Oseen integral over the triangle (P, A, B), P in its plane, by the Duffy
 * map r = P + u (A - P) + u v (B - A).  The Jacobian twice_area * u cancels
 * the 1/r of O exactly, so the integrand does not depend on u and one radial
 * point is exact; Gauss-Legendre in v converges exponentially.  twice_area may
 * be negative (signed pieces of a decomposition about P). */
static void oseen_apex(const double *P, const double *A, const double *B, double twice_area,
                       int order, const double *gx, const double *gw, double o[6])
{
    for (int q = 0; q < order; q++) {
        double w[3];
        for (int d = 0; d < 3; d++)
            w[d] = (A[d] - P[d]) + gx[q] * (B[d] - A[d]);
        double l2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
        double f = twice_area * gw[q] / sqrt(l2);
        for (int m = 0; m < 6; m++)
            o[m] += f * (delta6[m] + w[sym_a[m]] * w[sym_b[m]] / l2);
    }
}

/* Oseen integral over sub-triangle S of a panel incident to the target P:
 * sum of the signed triangles (P, S_e, S_e+1).  Pieces with (numerically)
 * zero area are P collinear with an edge; they contribute nothing. */
static int incident_on(const double *P, const double S[3][3], const double *n, double h,
                        int order, const double *gx, const double *gw, double o[6])
{
    int evals = 0;
    for (int e = 0; e < 3; e++) {
        const double *A = S[e], *B = S[(e + 1) % 3];
        double a[3] = {A[0] - P[0], A[1] - P[1], A[2] - P[2]};
        double b[3] = {B[0] - P[0], B[1] - P[1], B[2] - P[2]};
        double twice_area = (a[1] * b[2] - a[2] * b[1]) * n[0] + (a[2] * b[0] - a[0] * b[2]) * n[1] +
                            (a[0] * b[1] - a[1] * b[0]) * n[2];
        if (fabs(twice_area) <= 1e-12 * h * h)
            continue;
        oseen_apex(P, A, B, twice_area, order, gx, gw, o);
        evals += order;
    }
    return evals;
}

void stokes_oseen_vertex_singular(const double *a, const double *b, const double *c, int order,
                                  double out[9])
{
    double gx[QUAD_GL_MAX], gw[QUAD_GL_MAX], o[6] = {0};
    if (order > QUAD_GL_MAX)
        order = QUAD_GL_MAX;
    gauss_legendre01(order, gx, gw);
    double S[3][3] = {{a[0], a[1], a[2]}, {b[0], b[1], b[2]}, {c[0], c[1], c[2]}};
    oseen_apex(a, b, c, 2.0 * quad_tri_area(S), order, gx, gw, o);
    for (int m = 0; m < 6; m++)
        out[3 * sym_a[m] + sym_b[m]] = out[3 * sym_b[m] + sym_a[m]] = o[m];
}

int stokes_assemble_ref(int nv, const double *x, int nt, const int *tri, double eta,
                        const stokes_quad_opts *o, double *X, double *Y, long long *n_eval)
{
    stokes_quad_opts op;
    if (o)
        op = *o;
    else
        stokes_quad_defaults(&op);
    double gx[QUAD_GL_MAX], gw[QUAD_GL_MAX];
    int order = op.duffy_order < 1 ? 1 : op.duffy_order > QUAD_GL_MAX ? QUAD_GL_MAX : op.duffy_order;
    gauss_legendre01(order, gx, gw);

    size_t N = 3 * (size_t)nv;
    double *A = calloc((size_t)nv, sizeof *A);
    if (!A)
        return -1;
    for (int t = 0; t < nt; t++) {
        double S[3][3];
        for (int k = 0; k < 3; k++)
            memcpy(S[k], x + 3 * tri[3 * t + k], sizeof S[k]);
        for (int k = 0; k < 3; k++)
            A[tri[3 * t + k]] += quad_tri_area(S) / 3.0; /* barycentric dual cell */
    }
    memset(X, 0, N * N * sizeof *X);
    memset(Y, 0, N * N * sizeof *Y);
    long long evals = 0;
    const quad_rule far = quad_rule_get(QUAD_FAR_POINTS);
    const tri_rule medium = tri_rule_get(QUAD_MEDIUM_POINTS);

    for (int i = 0; i < nv; i++) {
        const double *ri = x + 3 * i;
        for (int t = 0; t < nt; t++) {
            const double *v[3] = {x + 3 * tri[3 * t], x + 3 * tri[3 * t + 1], x + 3 * tri[3 * t + 2]};
            double T[3][3], n[3], c[3];
            for (int k = 0; k < 3; k++)
                memcpy(T[k], v[k], sizeof T[k]);
            double e1[3], e2[3];
            for (int d = 0; d < 3; d++) {
                e1[d] = v[1][d] - v[0][d];
                e2[d] = v[2][d] - v[0][d];
                c[d] = (v[0][d] + v[1][d] + v[2][d]) / 3.0;
            }
            n[0] = e1[1] * e2[2] - e1[2] * e2[1];
            n[1] = e1[2] * e2[0] - e1[0] * e2[2];
            n[2] = e1[0] * e2[1] - e1[1] * e2[0];
            double nl = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            for (int d = 0; d < 3; d++)
                n[d] /= nl;
            double h = quad_tri_size(T), area_t = 0.5 * nl;
            double d2 = (c[0] - ri[0]) * (c[0] - ri[0]) + (c[1] - ri[1]) * (c[1] - ri[1]) +
                        (c[2] - ri[2]) * (c[2] - ri[2]);
            int incident = tri[3 * t] == i || tri[3 * t + 1] == i || tri[3 * t + 2] == i;
            int tier = incident ? QUAD_INCIDENT : quad_tier(d2, h, op.near_ratio, op.far_ratio);

            for (int k = 0; k < 3; k++) {
                int j = tri[3 * t + k];
                double so[6] = {0}, st[6] = {0};
                if (tier == QUAD_FAR)
                    evals += quad_on(ri, v, k, area_t, n, far, so, st);
                for (int s = 0; s < 2 && tier != QUAD_FAR; s++) {
                    double S[3][3];
                    dual_subtriangle(v[0], v[1], v[2], k, s, S);
                    switch (tier) {
                    case QUAD_INCIDENT: evals += incident_on(ri, S, n, h, order, gx, gw, so); break;
                    case QUAD_NEAR: evals += near_on(ri, S, n, 0, &op, so, st); break;
                    default: evals += rule_on(ri, S, n, medium, so, st); break;
                    }
                }
                /* Eq. friction_droplet: X with 1/(8 pi eta A_j), Y with 1/(8 pi);
                 * an incident flat panel has r.n = 0: no stresslet. */
                double cx = 1.0 / (8.0 * QUAD_PI * eta * A[j]), cy = 1.0 / (8.0 * QUAD_PI);
                for (int m = 0; m < 6; m++) {
                    int a = sym_a[m], b = sym_b[m];
                    X[(3 * i + a) * N + 3 * j + b] += cx * so[m];
                    Y[(3 * i + a) * N + 3 * j + b] += cy * st[m];
                    if (a != b) {
                        X[(3 * i + b) * N + 3 * j + a] += cx * so[m];
                        Y[(3 * i + b) * N + 3 * j + a] += cy * st[m];
                    }
                }
            }
        }
    }
    free(A);
    if (n_eval)
        *n_eval = evals;
    return 0;
}
