/* stokes_panel.c -- tuned assembly of the Stokes boundary-integral operators
 * X and Y of paper Eq. friction_droplet (contract: stokes_panel.h; the rule:
 * quadrature.h; design and accuracy study: docs/kernels.md).  The reference
 * twin stokes_panel_ref.c evaluates the same rule plainly.
 *
 * Work is split by blocks of STOKES_TARGET_BLOCK target vertices; a thread
 * owns the block's whole rows of X and Y, so there are no races and the
 * result does not depend on the thread count.  Per block, two passes:
 *
 *   far pass         the far rule (QUAD_FAR_POINTS per dual quadrilateral)
 *                    for every (target, cell) pair, cell by cell, vectorised
 *                    across the block's targets.  This is nearly all of the
 *                    work and it is branch-free; it writes every entry.
 *   correction pass  for the few (target, triangle) pairs that are not far
 *                    (incident, near, medium), add the proper rule minus the
 *                    far rule already counted.
 *
 * Every rule is reduced to a list of source points with weights: the far and
 * medium rules directly (precomputed per corner, structure of arrays), the
 * adaptive subdivision as the medium rule on its leaves, and the Duffy rule
 * of an incident panel as Oseen evaluations on the far edge of each piece
 * (see pieces_incident).  The prefactors 1/(8 pi eta A_j) and -6/(8 pi) are
 * folded into the weights.
 */
#include "stokes_panel.h"

#include "blocking.h"
#include "quadrature.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void stokes_quad_defaults(stokes_quad_opts *o)
{
    /* docs/kernels.md, "Accuracy study": with QUAD_MEDIUM_POINTS = 6 and
     * QUAD_FAR_POINTS = 4 these give ~1e-6 relative (infinity norm) against a
     * converged rule on the droplet meshes, well below the discretisation
     * error; the Duffy rule is converged at order 6. */
    o->near_ratio = 2.0;
    o->far_ratio = 3.0;
    o->duffy_order = 10;
    o->max_depth = 4;
}

/* Source points with folded weights: wo multiplies O(r_i - r) (it carries
 * w / (8 pi eta A_j)), wn = -6 w n / (8 pi) multiplies d_a d_b (d.n_) / r^5. */
typedef struct point_soa {
    double *x, *y, *z, *wo, *wnx, *wny, *wnz;
} point_soa;

static int soa_alloc(point_soa *p, size_t n)
{
    double *b = malloc(7 * (n ? n : 1) * sizeof *b);
    p->x = b, p->y = b + n, p->z = b + 2 * n, p->wo = b + 3 * n;
    p->wnx = b + 4 * n, p->wny = b + 5 * n, p->wnz = b + 6 * n;
    return b ? 0 : -1;
}

static void soa_free(point_soa *p) { free(p->x); }

static void soa_set(const point_soa *p, size_t q, const double *r, double wo, const double *wn)
{
    p->x[q] = r[0], p->y[q] = r[1], p->z[q] = r[2], p->wo[q] = wo;
    p->wnx[q] = wn[0], p->wny[q] = wn[1], p->wnz[q] = wn[2];
}

/* Everything the passes read, built once per call. */
typedef struct assembly {
    int nv, nt;
    const double *x;
    const int *tri;
    stokes_quad_opts op;
    double gx[QUAD_GL_MAX], gw[QUAD_GL_MAX];
    int order;
    double *cx, *cy, *cz;     /* triangle centroids (nt each) */
    double *h;                /* triangle sizes (longest edge) */
    double *nrm;              /* unit normals, 3 nt */
    double *wcell;            /* 1/(8 pi eta A_j), nv */
    int *vt_start, *vt_list;  /* vertex -> corners 3t+k at it, CSR in t order */
    point_soa far;            /* cell j: [QUAD_FAR_POINTS vt_start[j], .. vt_start[j+1]) */
    int *far_of_corner;       /* corner 3t+k -> its first far point */
    point_soa med;            /* corner c: [MED_PER_CORNER c, .. + MED_PER_CORNER): the
                                 medium rule, then the far rule with weights negated */
} assembly;

#define MED_PER_CORNER (2 * QUAD_MEDIUM_POINTS + QUAD_FAR_POINTS)
#define BUF_POINTS 1024

/* d = r - r_i summed over points [p0, p1) with sign s into acc (6 Oseen then
 * 6 stresslet components, xx xy xz yy yz zz).  The inner loop of the
 * correction pass: vectorised over the points. */
static void sum_points(const double *ri, const point_soa *p, int p0, int p1, double s,
                       double acc[12])
{
    double o0 = 0, o1 = 0, o2 = 0, o3 = 0, o4 = 0, o5 = 0;
    double t0 = 0, t1 = 0, t2 = 0, t3 = 0, t4 = 0, t5 = 0;
    const double xi = ri[0], yi = ri[1], zi = ri[2];
#pragma omp simd reduction(+ : o0, o1, o2, o3, o4, o5, t0, t1, t2, t3, t4, t5)
    for (int q = p0; q < p1; q++) {
        double dx = p->x[q] - xi, dy = p->y[q] - yi, dz = p->z[q] - zi;
        double r2 = dx * dx + dy * dy + dz * dz;
        double rinv = 1.0 / sqrt(r2), rinv2 = rinv * rinv;
        double wo = s * p->wo[q] * rinv, wo3 = wo * rinv2;
        double st = s * (dx * p->wnx[q] + dy * p->wny[q] + dz * p->wnz[q]) * rinv2 * rinv2 * rinv;
        double xx = dx * dx, xy = dx * dy, xz = dx * dz, yy = dy * dy, yz = dy * dz, zz = dz * dz;
        o0 += wo + wo3 * xx, o1 += wo3 * xy, o2 += wo3 * xz;
        o3 += wo + wo3 * yy, o4 += wo3 * yz, o5 += wo + wo3 * zz;
        t0 += st * xx, t1 += st * xy, t2 += st * xz, t3 += st * yy, t4 += st * yz, t5 += st * zz;
    }
    acc[0] += o0, acc[1] += o1, acc[2] += o2, acc[3] += o3, acc[4] += o4, acc[5] += o5;
    acc[6] += t0, acc[7] += t1, acc[8] += t2, acc[9] += t3, acc[10] += t4, acc[11] += t5;
}

/* The far pass for one cell: far points [p0, p1) against the block's targets
 * (tx, ty, tz), vectorised across the targets; acc[m][b] as in sum_points. */
static void far_cell(const point_soa *p, int p0, int p1, const double *tx, const double *ty,
                     const double *tz, double acc[12][STOKES_TARGET_BLOCK])
{
    for (int m = 0; m < 12; m++)
        for (int b = 0; b < STOKES_TARGET_BLOCK; b++)
            acc[m][b] = 0.0;
    for (int q = p0; q < p1; q++) {
        const double x0 = p->x[q], y0 = p->y[q], z0 = p->z[q], w = p->wo[q];
        const double nx = p->wnx[q], ny = p->wny[q], nz = p->wnz[q];
#pragma omp simd
        for (int b = 0; b < STOKES_TARGET_BLOCK; b++) {
            double dx = x0 - tx[b], dy = y0 - ty[b], dz = z0 - tz[b];
            double r2 = dx * dx + dy * dy + dz * dz;
            double rinv = 1.0 / sqrt(r2), rinv2 = rinv * rinv;
            double wo = w * rinv, wo3 = wo * rinv2;
            double st = (dx * nx + dy * ny + dz * nz) * rinv2 * rinv2 * rinv;
            double xx = dx * dx, xy = dx * dy, xz = dx * dz, yy = dy * dy, yz = dy * dz, zz = dz * dz;
            acc[0][b] += wo + wo3 * xx, acc[1][b] += wo3 * xy, acc[2][b] += wo3 * xz;
            acc[3][b] += wo + wo3 * yy, acc[4][b] += wo3 * yz, acc[5][b] += wo + wo3 * zz;
            acc[6][b] += st * xx, acc[7][b] += st * xy, acc[8][b] += st * xz;
            acc[9][b] += st * yy, acc[10][b] += st * yz, acc[11][b] += st * zz;
        }
    }
}

static const int sym_a[6] = {0, 0, 0, 1, 1, 2}, sym_b[6] = {0, 1, 2, 1, 2, 2};

/* Add the 3x3 blocks X_ij, Y_ij from acc. */
static void add_blocks(double *X, double *Y, size_t N, int i, int j, const double acc[12])
{
    for (int m = 0; m < 6; m++) {
        int a = sym_a[m], b = sym_b[m];
        size_t ab = (3 * (size_t)i + a) * N + 3 * (size_t)j + b;
        size_t ba = (3 * (size_t)i + b) * N + 3 * (size_t)j + a;
        X[ab] += acc[m];
        Y[ab] += acc[6 + m];
        if (a != b) {
            X[ba] += acc[m];
            Y[ba] += acc[6 + m];
        }
    }
}


/* ---- geometry, written exactly as in the reference twin so that both take
 * the same subdivision decisions ---- */

static double tri_area(const double S[3][3])
{
    double e1[3], e2[3];
    for (int d = 0; d < 3; d++) {
        e1[d] = S[1][d] - S[0][d];
        e2[d] = S[2][d] - S[0][d];
    }
    double cx = e1[1] * e2[2] - e1[2] * e2[1];
    double cy = e1[2] * e2[0] - e1[0] * e2[2];
    double cz = e1[0] * e2[1] - e1[1] * e2[0];
    return 0.5 * sqrt(cx * cx + cy * cy + cz * cz);
}

static double tri_size(const double S[3][3])
{
    double h2 = 0.0;
    for (int e = 0; e < 3; e++) {
        const double *p = S[e], *q = S[(e + 1) % 3];
        double l2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                    (p[2] - q[2]) * (p[2] - q[2]);
        if (l2 > h2)
            h2 = l2;
    }
    return sqrt(h2);
}

static void tri_vertices(const assembly *as, int t, double T[3][3])
{
    for (int k = 0; k < 3; k++)
        memcpy(T[k], as->x + 3 * as->tri[3 * t + k], sizeof T[k]);
}

/* ---- per-thread point buffer for the rules built on the fly ---- */

typedef struct scratch {
    point_soa buf;
    int nbuf;
    long long evals;
    double acc[12];
    int *cand; /* candidate triangles of the current block */
} scratch;

static void buf_flush(scratch *s, const double *ri)
{
    sum_points(ri, &s->buf, 0, s->nbuf, 1.0, s->acc);
    s->evals += s->nbuf;
    s->nbuf = 0;
}

static void buf_push(scratch *s, const double *ri, const double *r, double wo, const double *wn)
{
    if (s->nbuf == BUF_POINTS)
        buf_flush(s, ri);
    soa_set(&s->buf, (size_t)s->nbuf++, r, wo, wn);
}

/* Near panels (as near_on of the twin): split while the target is within
 * near_ratio times the piece's size, the medium rule on the leaves. */
static void near_points(scratch *s, const assembly *as, const double *ri, const double S[3][3],
                        int depth, double wcell, const double *wn_unit)
{
    double c[3], h = tri_size(S);
    for (int d = 0; d < 3; d++)
        c[d] = (S[0][d] + S[1][d] + S[2][d]) / 3.0;
    double d2 = (c[0] - ri[0]) * (c[0] - ri[0]) + (c[1] - ri[1]) * (c[1] - ri[1]) +
                (c[2] - ri[2]) * (c[2] - ri[2]);
    double hn = as->op.near_ratio * h;
    if (depth >= as->op.max_depth || d2 >= hn * hn) {
        tri_rule rule = tri_rule_get(QUAD_MEDIUM_POINTS);
        double area = tri_area(S);
        for (int q = 0; q < rule.n; q++) {
            double r[3], aw = area * rule.w[q];
            for (int d = 0; d < 3; d++)
                r[d] = rule.bary[q][0] * S[0][d] + rule.bary[q][1] * S[1][d] + rule.bary[q][2] * S[2][d];
            double wn[3] = {aw * wn_unit[0], aw * wn_unit[1], aw * wn_unit[2]};
            buf_push(s, ri, r, aw * wcell, wn);
        }
        return;
    }
    double m[3][3], C[4][3][3];
    for (int e = 0; e < 3; e++)
        for (int d = 0; d < 3; d++)
            m[e][d] = 0.5 * (S[e][d] + S[(e + 1) % 3][d]);
    for (int d = 0; d < 3; d++) {
        C[0][0][d] = S[0][d], C[0][1][d] = m[0][d], C[0][2][d] = m[2][d];
        C[1][0][d] = m[0][d], C[1][1][d] = S[1][d], C[1][2][d] = m[1][d];
        C[2][0][d] = m[2][d], C[2][1][d] = m[1][d], C[2][2][d] = S[2][d];
        C[3][0][d] = m[0][d], C[3][1][d] = m[1][d], C[3][2][d] = m[2][d];
    }
    for (int q = 0; q < 4; q++)
        near_points(s, as, ri, C[q], depth + 1, wcell, wn_unit);
}

/* Incident panels: the Oseen integral over sub-triangle S about P = r_i is a
 * sum of signed triangles (P, A, B); with the Duffy map the integrand of each
 * is constant along rays, so it is exactly sum_q 2 sigma gw_q O(P - r_q) with
 * r_q = A + gx_q (B - A) on the far edge (stokes_panel_ref.c, oseen_apex).
 * Those are ordinary Oseen evaluations: no stresslet (r.n = 0). */
static void incident_points(scratch *s, const assembly *as, const double *P, const double S[3][3],
                            const double *n, double h, double wcell)
{
    static const double zero[3] = {0, 0, 0};
    for (int e = 0; e < 3; e++) {
        const double *A = S[e], *B = S[(e + 1) % 3];
        double a[3] = {A[0] - P[0], A[1] - P[1], A[2] - P[2]};
        double b[3] = {B[0] - P[0], B[1] - P[1], B[2] - P[2]};
        double twice_area = (a[1] * b[2] - a[2] * b[1]) * n[0] + (a[2] * b[0] - a[0] * b[2]) * n[1] +
                            (a[0] * b[1] - a[1] * b[0]) * n[2];
        if (fabs(twice_area) <= 1e-12 * h * h)
            continue;
        for (int q = 0; q < as->order; q++) {
            double r[3];
            for (int d = 0; d < 3; d++)
                r[d] = A[d] + as->gx[q] * (B[d] - A[d]);
            buf_push(s, P, r, twice_area * as->gw[q] * wcell, zero);
        }
    }
}

/* ---- set-up: per-triangle geometry, the cell CSR and the fixed rules ---- */

static void assembly_free(assembly *as)
{
    free(as->cx), free(as->h), free(as->nrm), free(as->wcell);
    free(as->vt_start), free(as->vt_list), free(as->far_of_corner);
    soa_free(&as->far), soa_free(&as->med);
}

static int assembly_init(assembly *as, int nv, const double *x, int nt, const int *tri,
                         double eta, const stokes_quad_opts *o)
{
    memset(as, 0, sizeof *as);
    as->nv = nv, as->nt = nt, as->x = x, as->tri = tri;
    if (o)
        as->op = *o;
    else
        stokes_quad_defaults(&as->op);
    int order = as->op.duffy_order;
    as->order = order < 1 ? 1 : order > QUAD_GL_MAX ? QUAD_GL_MAX : order;
    gauss_legendre01(as->order, as->gx, as->gw);

    size_t ncorner = 3 * (size_t)nt;
    as->cx = malloc(3 * (size_t)nt * sizeof *as->cx);
    as->h = malloc((size_t)nt * sizeof *as->h);
    as->nrm = malloc(3 * (size_t)nt * sizeof *as->nrm);
    as->wcell = calloc((size_t)nv, sizeof *as->wcell);
    as->vt_start = calloc((size_t)nv + 1, sizeof *as->vt_start);
    as->vt_list = malloc(ncorner * sizeof *as->vt_list);
    as->far_of_corner = malloc(ncorner * sizeof *as->far_of_corner);
    int bad = soa_alloc(&as->far, QUAD_FAR_POINTS * ncorner);
    bad |= soa_alloc(&as->med, MED_PER_CORNER * ncorner);
    if (bad || !as->cx || !as->h || !as->nrm || !as->wcell || !as->vt_start || !as->vt_list ||
        !as->far_of_corner) {
        assembly_free(as);
        return -1;
    }
    as->cy = as->cx + nt, as->cz = as->cx + 2 * (size_t)nt;

    double *area_t = malloc((size_t)nt * sizeof *area_t);
    if (!area_t) {
        assembly_free(as);
        return -1;
    }
    for (int t = 0; t < nt; t++) {
        double T[3][3], e1[3], e2[3], n[3];
        tri_vertices(as, t, T);
        for (int d = 0; d < 3; d++) {
            e1[d] = T[1][d] - T[0][d];
            e2[d] = T[2][d] - T[0][d];
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double nl = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int d = 0; d < 3; d++)
            as->nrm[3 * t + d] = n[d] / nl;
        as->cx[t] = (T[0][0] + T[1][0] + T[2][0]) / 3.0;
        as->cy[t] = (T[0][1] + T[1][1] + T[2][1]) / 3.0;
        as->cz[t] = (T[0][2] + T[1][2] + T[2][2]) / 3.0;
        as->h[t] = tri_size(T);
        area_t[t] = 0.5 * nl;
        for (int k = 0; k < 3; k++) {
            as->wcell[tri[3 * t + k]] += tri_area(T) / 3.0; /* barycentric dual cell A_j */
            as->vt_start[tri[3 * t + k] + 1]++;
        }
    }
    for (int j = 0; j < nv; j++) {
        as->wcell[j] = 1.0 / (8.0 * QUAD_PI * eta * as->wcell[j]); /* Eq. friction_droplet */
        as->vt_start[j + 1] += as->vt_start[j];
    }
    for (int c = 0; c < 3 * nt; c++) {
        int j = tri[c];
        as->vt_list[as->vt_start[j]++] = c; /* corners at j in t order */
    }
    for (int j = nv; j > 0; j--)
        as->vt_start[j] = as->vt_start[j - 1];
    as->vt_start[0] = 0;

    /* medium rule per corner: its two sub-triangles */
    const tri_rule med = tri_rule_get(QUAD_MEDIUM_POINTS);
    const double cy = -6.0 / (8.0 * QUAD_PI);
    for (int c = 0; c < 3 * nt; c++) {
        int t = c / 3, k = c % 3;
        double T[3][3], wn[3];
        tri_vertices(as, t, T);
        for (int d = 0; d < 3; d++)
            wn[d] = cy * as->nrm[3 * t + d];
        for (int s = 0; s < 2; s++) {
            double S[3][3];
            dual_subtriangle(T[0], T[1], T[2], k, s, S);
            double area = tri_area(S);
            for (int q = 0; q < med.n; q++) {
                double r[3], aw = area * med.w[q];
                for (int d = 0; d < 3; d++)
                    r[d] = med.bary[q][0] * S[0][d] + med.bary[q][1] * S[1][d] + med.bary[q][2] * S[2][d];
                double w3[3] = {aw * wn[0], aw * wn[1], aw * wn[2]};
                soa_set(&as->med, MED_PER_CORNER * (size_t)c + s * med.n + q, r, aw * as->wcell[tri[c]], w3);
            }
        }
    }
    /* far rule per corner, stored cell by cell */
    const quad_rule far = quad_rule_get(QUAD_FAR_POINTS);
    for (int p = 0; p < 3 * nt; p++) {
        int c = as->vt_list[p], t = c / 3, k = c % 3, j = tri[c];
        const double *a = x + 3 * tri[3 * t + k], *b = x + 3 * tri[3 * t + (k + 1) % 3];
        const double *e = x + 3 * tri[3 * t + (k + 2) % 3];
        as->far_of_corner[c] = QUAD_FAR_POINTS * p;
        for (int q = 0; q < far.n; q++) {
            double r[3], aw = area_t[t] / 3.0 * far.w[q], w3[3];
            for (int d = 0; d < 3; d++) {
                r[d] = a[d] + far.xi[q] * (b[d] - a[d]) + far.eta[q] * (e[d] - a[d]);
                w3[d] = aw * cy * as->nrm[3 * t + d];
            }
            soa_set(&as->far, QUAD_FAR_POINTS * (size_t)p + q, r, aw * as->wcell[j], w3);
        }
    }
    /* ... and appended, negated, to the medium sets: a medium corner's
     * correction is one loop */
    for (int c = 0; c < 3 * nt; c++)
        for (int q = 0; q < QUAD_FAR_POINTS; q++) {
            size_t f = (size_t)as->far_of_corner[c] + q;
            double r[3] = {as->far.x[f], as->far.y[f], as->far.z[f]};
            double w3[3] = {-as->far.wnx[f], -as->far.wny[f], -as->far.wnz[f]};
            soa_set(&as->med, MED_PER_CORNER * (size_t)c + 2 * QUAD_MEDIUM_POINTS + q, r,
                    -as->far.wo[f], w3);
        }
    free(area_t);
    return 0;
}

/* ---- the two passes over one block of targets ---- */

static void far_pass(const assembly *as, int i0, int nb, double *X, double *Y)
{
    enum { TB = STOKES_TARGET_BLOCK, CB = STOKES_CELL_BLOCK };
    double tx[TB], ty[TB], tz[TB], acc[12][TB];
    double sx[3 * TB][3 * CB], sy[3 * TB][3 * CB]; /* the chunk's part of the rows */
    size_t N = 3 * (size_t)as->nv;
    for (int b = 0; b < TB; b++) {
        const double *r = as->x + 3 * (i0 + (b < nb ? b : nb - 1)); /* pad with a real target */
        tx[b] = r[0], ty[b] = r[1], tz[b] = r[2];
    }
    for (int j0 = 0; j0 < as->nv; j0 += CB) {
        int nc = as->nv - j0 < CB ? as->nv - j0 : CB;
        for (int jj = 0; jj < nc; jj++) {
            int j = j0 + jj;
            far_cell(&as->far, QUAD_FAR_POINTS * as->vt_start[j], QUAD_FAR_POINTS * as->vt_start[j + 1],
                     tx, ty, tz, acc);
            for (int b = 0; b < nb; b++)
                for (int m = 0; m < 6; m++) {
                    int ra = 3 * b + sym_a[m], rb = 3 * b + sym_b[m];
                    int ca = 3 * jj + sym_a[m], cb = 3 * jj + sym_b[m];
                    sx[ra][cb] = sx[rb][ca] = acc[m][b];
                    sy[ra][cb] = sy[rb][ca] = acc[6 + m][b];
                }
        }
        for (int r = 0; r < 3 * nb; r++) {
            memcpy(X + (3 * (size_t)i0 + r) * N + 3 * (size_t)j0, sx[r], 3 * nc * sizeof(double));
            memcpy(Y + (3 * (size_t)i0 + r) * N + 3 * (size_t)j0, sy[r], 3 * nc * sizeof(double));
        }
    }
}

/* Triangles that may be closer than far_ratio sizes to some target of the
 * block: centroid within the block's bounding sphere plus far_ratio h (with a
 * margin, so the per-target test below is the one that decides). */
static int block_candidates(const assembly *as, int i0, int nb, int *cand)
{
    double c[3] = {0, 0, 0}, R2 = 0.0;
    for (int b = 0; b < nb; b++)
        for (int d = 0; d < 3; d++)
            c[d] += as->x[3 * (i0 + b) + d] / nb;
    for (int b = 0; b < nb; b++) {
        const double *r = as->x + 3 * (i0 + b);
        double d2 = (r[0] - c[0]) * (r[0] - c[0]) + (r[1] - c[1]) * (r[1] - c[1]) +
                    (r[2] - c[2]) * (r[2] - c[2]);
        R2 = d2 > R2 ? d2 : R2;
    }
    double R = sqrt(R2);
    int n = 0;
    for (int t = 0; t < as->nt; t++) {
        double dx = as->cx[t] - c[0], dy = as->cy[t] - c[1], dz = as->cz[t] - c[2];
        double lim = (R + as->op.far_ratio * as->h[t]) * (1.0 + 1e-9) + 1e-300;
        if (dx * dx + dy * dy + dz * dz < lim * lim)
            cand[n++] = t;
    }
    return n;
}

/* Replace the far rule of corner c by the rule of its tier, for target i. */
static void correct_corner(const assembly *as, scratch *s, int i, int c, int tier, double *X,
                           double *Y)
{
    int t = c / 3, k = c % 3, j = as->tri[c];
    const double *ri = as->x + 3 * i, *n = as->nrm + 3 * t;
    memset(s->acc, 0, sizeof s->acc);
    if (tier == QUAD_MEDIUM) {
        sum_points(ri, &as->med, MED_PER_CORNER * c, MED_PER_CORNER * (c + 1), 1.0, s->acc);
        s->evals += MED_PER_CORNER;
    } else {
        /* the far rule is taken out first (as in the medium sets) */
        int f0 = as->far_of_corner[c];
        sum_points(ri, &as->far, f0, f0 + QUAD_FAR_POINTS, -1.0, s->acc);
        s->evals += QUAD_FAR_POINTS;
        double T[3][3], S[3][3];
        double wn[3] = {-6.0 / (8.0 * QUAD_PI) * n[0], -6.0 / (8.0 * QUAD_PI) * n[1],
                        -6.0 / (8.0 * QUAD_PI) * n[2]};
        tri_vertices(as, t, T);
        double h = as->h[t];
        for (int sub = 0; sub < 2; sub++) {
            dual_subtriangle(T[0], T[1], T[2], k, sub, S);
            if (tier == QUAD_INCIDENT)
                incident_points(s, as, ri, S, n, h, as->wcell[j]);
            else
                near_points(s, as, ri, S, 0, as->wcell[j], wn);
        }
        buf_flush(s, ri);
    }
    add_blocks(X, Y, 3 * (size_t)as->nv, i, j, s->acc);
}

static void correction_pass(const assembly *as, int i0, int nb, double *X, double *Y, scratch *s)
{
    int ncand = block_candidates(as, i0, nb, s->cand);
    size_t N = 3 * (size_t)as->nv;
    for (int i = i0; i < i0 + nb; i++) {
        const double *ri = as->x + 3 * i;
        for (int p = as->vt_start[i]; p < as->vt_start[i + 1]; p++) {
            int t = as->vt_list[p] / 3;
            for (int k = 0; k < 3; k++)
                correct_corner(as, s, i, 3 * t + k, QUAD_INCIDENT, X, Y);
        }
        for (int q = 0; q < ncand; q++) {
            int t = s->cand[q];
            const int *v = as->tri + 3 * t;
            if (v[0] == i || v[1] == i || v[2] == i)
                continue;
            double dx = as->cx[t] - ri[0], dy = as->cy[t] - ri[1], dz = as->cz[t] - ri[2];
            int tier = quad_tier(dx * dx + dy * dy + dz * dz, as->h[t], as->op.near_ratio,
                                 as->op.far_ratio);
            if (tier == QUAD_FAR)
                continue;
            for (int k = 0; k < 3; k++)
                correct_corner(as, s, i, 3 * t + k, tier, X, Y);
        }
        /* Cell i is made of triangles incident to i only: Y_ii is exactly 0. */
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                Y[(3 * (size_t)i + a) * N + 3 * (size_t)i + b] = 0.0;
    }
}

int stokes_assemble(int nv, const double *x, int nt, const int *tri, double eta,
                    const stokes_quad_opts *o, double *X, double *Y, long long *n_eval)
{
    assembly as;
    if (assembly_init(&as, nv, x, nt, tri, eta, o))
        return -1;
    int nblock = (nv + STOKES_TARGET_BLOCK - 1) / STOKES_TARGET_BLOCK, failed = 0;
    long long evals = 0;
#pragma omp parallel reduction(+ : evals) reduction(| : failed)
    {
        scratch s = {0};
        s.cand = malloc((size_t)(nt ? nt : 1) * sizeof *s.cand);
        failed = soa_alloc(&s.buf, BUF_POINTS) || !s.cand;
#pragma omp for schedule(dynamic, 1)
        for (int blk = 0; blk < nblock; blk++) {
            if (failed)
                continue;
            int i0 = blk * STOKES_TARGET_BLOCK;
            int nb = nv - i0 < STOKES_TARGET_BLOCK ? nv - i0 : STOKES_TARGET_BLOCK;
            far_pass(&as, i0, nb, X, Y);
            s.evals += (long long)nb * QUAD_FAR_POINTS * 3 * nt;
            correction_pass(&as, i0, nb, X, Y, &s);
        }
        evals = s.evals;
        free(s.cand);
        soa_free(&s.buf);
    }
    assembly_free(&as);
    if (n_eval)
        *n_eval = evals;
    return failed ? -1 : 0;
}
