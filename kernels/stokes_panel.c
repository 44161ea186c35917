/* stokes_panel.c -- tuned assembly of the Stokes boundary-integral operators
 * X and Y of paper Eq. friction_droplet (contract: stokes_panel.h; the rule:
 * quadrature.h; design, accuracy study and timings: docs/kernels.md).  The
 * reference twin stokes_panel_ref.c evaluates the same rule plainly.
 *
 * Targets are taken in blocks of STOKES_TARGET_BLOCK vertices, consecutive
 * along a Z-curve so that a block is compact; a thread owns the block's whole
 * rows of X and Y, so there are no races and the result is bitwise the same
 * for any thread count.  Per block, two passes:
 *
 *   correction pass  for the few (target, triangle) pairs that are not far
 *                    (incident, near, medium): the proper rule minus the far
 *                    rule, summed per cell into a block-private buffer;
 *   far pass         the far rule (QUAD_FAR_POINTS per dual quadrilateral)
 *                    for every (target, cell) pair, cell by cell, vectorised
 *                    across the block's targets and branch-free -- nearly all
 *                    of the work -- plus the corrections; every entry of the
 *                    block's rows is written once, streamed past the cache.
 *
 * Every rule is reduced to a list of source points with weights: the far and
 * medium rules directly (precomputed per corner, structure of arrays), the
 * adaptive subdivision as the medium rule on its leaves, and the Duffy rule
 * of an incident panel as Oseen evaluations on the far edge of each piece
 * (incident_points).  The prefactors 1/(8 pi eta A_j) and -6/(8 pi) are
 * folded into the weights.
 */
#include "stokes_panel.h"

#include "blocking.h"
#include "quadrature.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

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

/* A view of source points stored as seven arrays (x, y, z, wo, wnx, wny, wnz)
 * `stride` apart.  The weights carry the prefactors of Eq. friction_droplet:
 * a point adds wo O(r_i - r) to X_ij, wo = w / (8 pi eta A_j), and
 * (d . wn) d_a d_b / r^5 to Y_ij, wn = -6 w n / (8 pi), d = r - r_i. */
typedef struct point_soa {
    const double *x, *y, *z, *wo, *wnx, *wny, *wnz;
} point_soa;

static point_soa soa_view(const double *base, size_t stride, size_t first)
{
    const double *p = base + first;
    return (point_soa){p, p + stride, p + 2 * stride, p + 3 * stride,
                       p + 4 * stride, p + 5 * stride, p + 6 * stride};
}

static void soa_put(double *base, size_t stride, size_t q, const double *r, double wo,
                    const double *wn)
{
    double *p = base + q;
    p[0] = r[0], p[stride] = r[1], p[2 * stride] = r[2], p[3 * stride] = wo;
    p[4 * stride] = wn[0], p[5 * stride] = wn[1], p[6 * stride] = wn[2];
}

/* Points of the medium set of one corner: the medium rule of sub-triangle 0,
 * the corner's far rule with the weights negated, the medium rule of
 * sub-triangle 1.  One sum over all of it replaces the far rule of the far
 * pass by the medium rule; in this order every partial use (a sub-triangle
 * that is subdivided, or both) is one contiguous range as well. */
#define MED_PER_CORNER (2 * QUAD_MEDIUM_POINTS + QUAD_FAR_POINTS)
#define MED_FAR_OFFSET QUAD_MEDIUM_POINTS
#define MED_SUB1_OFFSET (QUAD_MEDIUM_POINTS + QUAD_FAR_POINTS)
/* Capacity of the per-thread buffer of the rules built on the fly. */
#define BUF_POINTS 1024

/* Everything the passes read, built once per call. */
typedef struct assembly {
    int nv, nt;
    const double *x;
    const int *tri;
    stokes_quad_opts op;
    double gx[QUAD_GL_MAX], gw[QUAD_GL_MAX];
    int order;
    double *cx, *cy, *cz;    /* triangle centroids (nt each) */
    double *h;               /* triangle sizes (longest edge) */
    double *nrm;             /* unit normals, 3 nt */
    double *wcell;           /* 1/(8 pi eta A_j), nv */
    int *vt_start, *vt_list; /* vertex -> corners 3t+k at it, CSR in t order */
    double *far;             /* far rule, cell j at [QUAD_FAR_POINTS vt_start[j], ..), stride nfar */
    size_t nfar;
    double *med;             /* corner c: a block of 7 MED_PER_CORNER at 7 MED_PER_CORNER c */
    double *subc;            /* corner c, sub-triangle s: centroid at 3 (2c + s) */
    double *subh;            /* ... and size at 2c + s (the first split decision) */
    int *zorder;             /* targets in Z-curve order; blocks are runs of it */
} assembly;

static point_soa med_view(const assembly *as, int c, int first)
{
    return soa_view(as->med + 7 * MED_PER_CORNER * (size_t)c, MED_PER_CORNER, (size_t)first);
}

/* Sum over n points of v of w O and wn-stresslet terms for target ri into
 * acc (6 Oseen then 6 stresslet components, xx xy xz yy yz zz).  The inner
 * loop of the correction pass, vectorised over the points. */
static void sum_points(const double *ri, point_soa v, int n, double acc[12])
{
    double o0 = 0, o1 = 0, o2 = 0, o3 = 0, o4 = 0, o5 = 0;
    double t0 = 0, t1 = 0, t2 = 0, t3 = 0, t4 = 0, t5 = 0;
    const double xi = ri[0], yi = ri[1], zi = ri[2];
    /* local restrict pointers: read through v, gcc would gather lane by lane */
    const double *restrict px = v.x, *restrict py = v.y, *restrict pz = v.z;
    const double *restrict pw = v.wo, *restrict nx = v.wnx, *restrict ny = v.wny;
    const double *restrict nz = v.wnz;
#pragma omp simd reduction(+ : o0, o1, o2, o3, o4, o5, t0, t1, t2, t3, t4, t5)
    for (int q = 0; q < n; q++) {
        double dx = px[q] - xi, dy = py[q] - yi, dz = pz[q] - zi;
        double r2 = dx * dx + dy * dy + dz * dz;
        double rinv = 1.0 / sqrt(r2), rinv2 = rinv * rinv;
        double wo = pw[q] * rinv, wo3 = wo * rinv2;
        double st = (dx * nx[q] + dy * ny[q] + dz * nz[q]) * rinv2 * rinv2 * rinv;
        double xx = dx * dx, xy = dx * dy, xz = dx * dz, yy = dy * dy, yz = dy * dz, zz = dz * dz;
        o0 += wo + wo3 * xx, o1 += wo3 * xy, o2 += wo3 * xz;
        o3 += wo + wo3 * yy, o4 += wo3 * yz, o5 += wo + wo3 * zz;
        t0 += st * xx, t1 += st * xy, t2 += st * xz, t3 += st * yy, t4 += st * yz, t5 += st * zz;
    }
    acc[0] += o0, acc[1] += o1, acc[2] += o2, acc[3] += o3, acc[4] += o4, acc[5] += o5;
    acc[6] += t0, acc[7] += t1, acc[8] += t2, acc[9] += t3, acc[10] += t4, acc[11] += t5;
}

/* The far pass for one cell: its n far points against the block's targets
 * (tx, ty, tz), vectorised across the targets; acc[m][b] as in sum_points. */
static void far_cell(point_soa v, int n, const double *tx, const double *ty, const double *tz,
                     double acc[12][STOKES_TARGET_BLOCK])
{
    for (int m = 0; m < 12; m++)
        for (int b = 0; b < STOKES_TARGET_BLOCK; b++)
            acc[m][b] = 0.0;
    for (int q = 0; q < n; q++) {
        const double x0 = v.x[q], y0 = v.y[q], z0 = v.z[q], w = v.wo[q];
        const double nx = v.wnx[q], ny = v.wny[q], nz = v.wnz[q];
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

static void tri_vertices(const assembly *as, int t, double T[3][3])
{
    for (int k = 0; k < 3; k++)
        memcpy(T[k], as->x + 3 * as->tri[3 * t + k], sizeof T[k]);
}

/* ---- per-thread scratch ----
 * The correction pass does not touch X and Y: it adds the block's
 * corrections into corr, one slot of 12 x TARGET_BLOCK numbers per cell j it
 * touches, and the far pass adds them while the rows are staged.  (Adding
 * them into X and Y directly missed the cache on every 3x3 block.) */

typedef struct scratch {
    double *buf; /* 7 x BUF_POINTS: points of the near and incident rules */
    int nbuf;
    long long evals;
    double acc[12];
    int *cand;     /* candidate triangles of the current block */
    int *slot;     /* cell j -> its slot in corr, or -1 */
    int *touched;  /* cells with a slot */
    int *lane;     /* vertex -> its lane in the current block, or -1 */
    int ntouched;
    double *corr;  /* slot k: 12 x STOKES_TARGET_BLOCK at 12 TB k */
} scratch;

static int scratch_init(scratch *s, int nv, int nt)
{
    memset(s, 0, sizeof *s);
    s->buf = malloc(7 * BUF_POINTS * sizeof *s->buf);
    s->cand = malloc((size_t)(nt > 0 ? nt : 1) * sizeof *s->cand);
    s->slot = malloc((size_t)(nv > 0 ? nv : 1) * sizeof *s->slot);
    s->touched = malloc((size_t)(nv > 0 ? nv : 1) * sizeof *s->touched);
    s->lane = malloc((size_t)(nv > 0 ? nv : 1) * sizeof *s->lane);
    s->corr = malloc(12 * STOKES_TARGET_BLOCK * (size_t)(nv > 0 ? nv : 1) * sizeof *s->corr);
    if (!s->buf || !s->cand || !s->slot || !s->touched || !s->lane || !s->corr)
        return -1;
    for (int j = 0; j < nv; j++)
        s->slot[j] = s->lane[j] = -1;
    return 0;
}

static void scratch_free(scratch *s)
{
    free(s->buf), free(s->cand), free(s->slot), free(s->touched), free(s->lane), free(s->corr);
}

static void corr_add(scratch *s, int j, int b, const double acc[12])
{
    int k = s->slot[j];
    if (k < 0) {
        k = s->slot[j] = s->ntouched;
        s->touched[s->ntouched++] = j;
        memset(s->corr + 12 * STOKES_TARGET_BLOCK * (size_t)k, 0,
               12 * STOKES_TARGET_BLOCK * sizeof *s->corr);
    }
    double *c = s->corr + 12 * STOKES_TARGET_BLOCK * (size_t)k;
    for (int m = 0; m < 12; m++)
        c[m * STOKES_TARGET_BLOCK + b] += acc[m];
}

static void corr_reset(scratch *s)
{
    for (int k = 0; k < s->ntouched; k++)
        s->slot[s->touched[k]] = -1;
    s->ntouched = 0;
}

static void buf_flush(scratch *s, const double *ri)
{
    sum_points(ri, soa_view(s->buf, BUF_POINTS, 0), s->nbuf, s->acc);
    s->evals += s->nbuf;
    s->nbuf = 0;
}

static void buf_push(scratch *s, const double *ri, const double *r, double wo, const double *wn)
{
    if (s->nbuf == BUF_POINTS)
        buf_flush(s, ri);
    soa_put(s->buf, BUF_POINTS, (size_t)s->nbuf++, r, wo, wn);
}

/* Near panels (as near_on of the twin): split while the target is within
 * near_ratio times the piece's size, the medium rule on the leaves. */
static void near_points(scratch *s, const assembly *as, const double *ri, const double S[3][3],
                        int depth, double wcell, const double *wn_unit)
{
    double c[3], h = quad_tri_size(S);
    for (int d = 0; d < 3; d++)
        c[d] = (S[0][d] + S[1][d] + S[2][d]) / 3.0;
    double d2 = (c[0] - ri[0]) * (c[0] - ri[0]) + (c[1] - ri[1]) * (c[1] - ri[1]) +
                (c[2] - ri[2]) * (c[2] - ri[2]);
    double hn = as->op.near_ratio * h;
    if (depth >= as->op.max_depth || d2 >= hn * hn) {
        tri_rule rule = tri_rule_get(QUAD_MEDIUM_POINTS);
        double area = quad_tri_area(S);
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
    free(as->vt_start), free(as->vt_list), free(as->far), free(as->med), free(as->zorder);
    free(as->subc), free(as->subh);
}

static int cmp_u64(const void *a, const void *b)
{
    unsigned long long p = *(const unsigned long long *)a, q = *(const unsigned long long *)b;
    return (p > q) - (p < q);
}

/* Targets in Z-curve (Morton) order of their positions, 10 bits per axis:
 * a block of consecutive targets is then compact, so few triangles are
 * candidates for its correction pass.  Mesh files give no such order. */
static int z_order(int nv, const double *x, int *order)
{
    unsigned long long *key = malloc((size_t)nv * sizeof *key);
    if (!key)
        return -1;
    double lo[3] = {x[0], x[1], x[2]}, hi[3] = {x[0], x[1], x[2]};
    for (int i = 0; i < nv; i++)
        for (int d = 0; d < 3; d++) {
            lo[d] = x[3 * i + d] < lo[d] ? x[3 * i + d] : lo[d];
            hi[d] = x[3 * i + d] > hi[d] ? x[3 * i + d] : hi[d];
        }
    for (int i = 0; i < nv; i++) {
        unsigned long long z = 0;
        for (int d = 0; d < 3; d++) {
            double u = hi[d] > lo[d] ? (x[3 * i + d] - lo[d]) / (hi[d] - lo[d]) : 0.0;
            unsigned q = (unsigned)(u * 1023.0 + 0.5);
            for (int bit = 0; bit < 10; bit++)
                z |= (unsigned long long)((q >> bit) & 1u) << (3 * bit + d);
        }
        key[i] = z << 32 | (unsigned)i;
    }
    qsort(key, (size_t)nv, sizeof *key, cmp_u64);
    for (int i = 0; i < nv; i++)
        order[i] = (int)(key[i] & 0xffffffffu);
    free(key);
    return 0;
}

/* Centroid, size, unit normal and area of each triangle; the cells' 1/(8 pi
 * eta A_j) and the vertex -> corner CSR. */
static void setup_geometry(assembly *as, double eta, double *area_t)
{
    const int *tri = as->tri;
    for (int t = 0; t < as->nt; t++) {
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
        as->h[t] = quad_tri_size(T);
        area_t[t] = 0.5 * nl;
        for (int k = 0; k < 3; k++) {
            as->wcell[tri[3 * t + k]] += quad_tri_area(T) / 3.0; /* barycentric dual cell A_j */
            as->vt_start[tri[3 * t + k] + 1]++;
        }
    }
    for (int j = 0; j < as->nv; j++) {
        as->wcell[j] = 1.0 / (8.0 * QUAD_PI * eta * as->wcell[j]); /* Eq. friction_droplet */
        as->vt_start[j + 1] += as->vt_start[j];
    }
    for (int c = 0; c < 3 * as->nt; c++)
        as->vt_list[as->vt_start[tri[c]]++] = c; /* corners at each vertex in t order */
    for (int j = as->nv; j > 0; j--)
        as->vt_start[j] = as->vt_start[j - 1];
    as->vt_start[0] = 0;
}

/* The far rule of every corner, cell by cell, and the medium sets. */
static void setup_rules(assembly *as, const double *area_t)
{
    const int *tri = as->tri;
    const double cy = -6.0 / (8.0 * QUAD_PI);
    const quad_rule far = quad_rule_get(QUAD_FAR_POINTS);
    for (int p = 0; p < 3 * as->nt; p++) {
        int c = as->vt_list[p], t = c / 3, k = c % 3, j = tri[c];
        const double *a = as->x + 3 * tri[3 * t + k], *b = as->x + 3 * tri[3 * t + (k + 1) % 3];
        const double *e = as->x + 3 * tri[3 * t + (k + 2) % 3];
        for (int q = 0; q < far.n; q++) {
            double r[3], aw = area_t[t] / 3.0 * far.w[q], wn[3], wneg[3];
            for (int d = 0; d < 3; d++) {
                r[d] = a[d] + far.xi[q] * (b[d] - a[d]) + far.eta[q] * (e[d] - a[d]);
                wn[d] = aw * cy * as->nrm[3 * t + d];
                wneg[d] = -wn[d];
            }
            soa_put(as->far, as->nfar, QUAD_FAR_POINTS * (size_t)p + q, r, aw * as->wcell[j], wn);
            soa_put(as->med + 7 * MED_PER_CORNER * (size_t)c, MED_PER_CORNER,
                    MED_FAR_OFFSET + (size_t)q, r, -aw * as->wcell[j], wneg);
        }
    }
    const tri_rule med = tri_rule_get(QUAD_MEDIUM_POINTS);
    for (int c = 0; c < 3 * as->nt; c++) {
        int t = c / 3, k = c % 3;
        double T[3][3], wn[3];
        tri_vertices(as, t, T);
        for (int d = 0; d < 3; d++)
            wn[d] = cy * as->nrm[3 * t + d];
        for (int s = 0; s < 2; s++) {
            double S[3][3];
            dual_subtriangle(T[0], T[1], T[2], k, s, S);
            double area = quad_tri_area(S);
            for (int d = 0; d < 3; d++) /* as near_points computes them */
                as->subc[3 * (2 * c + s) + d] = (S[0][d] + S[1][d] + S[2][d]) / 3.0;
            as->subh[2 * c + s] = quad_tri_size(S);
            for (int q = 0; q < med.n; q++) {
                double r[3], aw = area * med.w[q];
                for (int d = 0; d < 3; d++)
                    r[d] = med.bary[q][0] * S[0][d] + med.bary[q][1] * S[1][d] + med.bary[q][2] * S[2][d];
                double w3[3] = {aw * wn[0], aw * wn[1], aw * wn[2]};
                soa_put(as->med + 7 * MED_PER_CORNER * (size_t)c, MED_PER_CORNER,
                        (size_t)(s ? MED_SUB1_OFFSET : 0) + q, r, aw * as->wcell[tri[c]], w3);
            }
        }
    }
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
    as->nfar = QUAD_FAR_POINTS * ncorner;
    as->cx = malloc(3 * (size_t)nt * sizeof *as->cx);
    as->h = malloc((size_t)nt * sizeof *as->h);
    as->nrm = malloc(3 * (size_t)nt * sizeof *as->nrm);
    as->wcell = calloc((size_t)nv, sizeof *as->wcell);
    as->vt_start = calloc((size_t)nv + 1, sizeof *as->vt_start);
    as->vt_list = malloc(ncorner * sizeof *as->vt_list);
    as->far = malloc(7 * as->nfar * sizeof *as->far);
    as->med = malloc(7 * MED_PER_CORNER * ncorner * sizeof *as->med);
    as->subc = malloc(6 * ncorner * sizeof *as->subc);
    as->subh = malloc(2 * ncorner * sizeof *as->subh);
    as->zorder = malloc((size_t)nv * sizeof *as->zorder);
    double *area_t = malloc((size_t)nt * sizeof *area_t);
    if (!as->zorder || z_order(nv, x, as->zorder) || !as->cx || !as->h || !as->nrm || !as->wcell || !as->vt_start || !as->vt_list ||
        !as->far || !as->med || !as->subc || !as->subh || !area_t) {
        free(area_t);
        assembly_free(as);
        return -1;
    }
    as->cy = as->cx + nt, as->cz = as->cx + 2 * (size_t)nt;
    setup_geometry(as, eta, area_t);
    setup_rules(as, area_t);
    free(area_t);
    return 0;
}

/* ---- the two passes over one block of targets ---- */

/* Triangles that may be closer than far_ratio sizes to some target of the
 * block: centroid within the block's bounding sphere plus far_ratio h (with a
 * margin, so that the per-target test is the one that decides). */
static int block_candidates(const assembly *as, const int *tg, int nb, int *cand)
{
    double c[3] = {0, 0, 0}, R2 = 0.0;
    for (int b = 0; b < nb; b++)
        for (int d = 0; d < 3; d++)
            c[d] += as->x[3 * tg[b] + d] / nb;
    for (int b = 0; b < nb; b++) {
        const double *r = as->x + 3 * tg[b];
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

/* Does near_points split sub-triangle s of corner c at depth 0?  The same
 * test on the same numbers as there (and in the reference twin). */
static int splits(const assembly *as, const double *ri, int c, int s)
{
    const double *cs = as->subc + 3 * (2 * c + s);
    double d2 = (cs[0] - ri[0]) * (cs[0] - ri[0]) + (cs[1] - ri[1]) * (cs[1] - ri[1]) +
                (cs[2] - ri[2]) * (cs[2] - ri[2]);
    double hn = as->op.near_ratio * as->subh[2 * c + s];
    return as->op.max_depth > 0 && d2 < hn * hn;
}

/* The rule of its tier minus the far rule, for corner c and target i (lane b).
 * A near sub-triangle that is not split gets the medium rule, which is in
 * the corner's medium set already; only split ones are built point by point. */
static void correct_corner(const assembly *as, scratch *s, int i, int b, int c, int tier)
{
    int t = c / 3, k = c % 3, j = as->tri[c];
    const double *ri = as->x + 3 * i, *n = as->nrm + 3 * t;
    int split[2] = {0, 0};
    if (tier == QUAD_NEAR)
        split[0] = splits(as, ri, c, 0), split[1] = splits(as, ri, c, 1);
    int lo = tier == QUAD_INCIDENT || split[0] ? MED_FAR_OFFSET : 0;
    int hi = tier == QUAD_INCIDENT || split[1] ? MED_SUB1_OFFSET : MED_PER_CORNER;
    memset(s->acc, 0, sizeof s->acc);
    sum_points(ri, med_view(as, c, lo), hi - lo, s->acc);
    s->evals += hi - lo;
    if (tier == QUAD_INCIDENT || split[0] || split[1]) {
        double T[3][3], S[3][3], wn[3];
        for (int d = 0; d < 3; d++)
            wn[d] = -6.0 / (8.0 * QUAD_PI) * n[d];
        tri_vertices(as, t, T);
        for (int sub = 0; sub < 2; sub++) {
            if (tier == QUAD_NEAR && !split[sub])
                continue;
            dual_subtriangle(T[0], T[1], T[2], k, sub, S);
            if (tier == QUAD_INCIDENT)
                incident_points(s, as, ri, S, n, as->h[t], as->wcell[j]);
            else
                near_points(s, as, ri, S, 0, as->wcell[j], wn);
        }
        buf_flush(s, ri);
    }
    corr_add(s, j, b, s->acc);
}

static void correction_pass(const assembly *as, const int *tg, int nb, scratch *s)
{
    int ncand = block_candidates(as, tg, nb, s->cand);
    for (int b = 0; b < nb; b++) {
        int i = tg[b];
        const double *ri = as->x + 3 * i;
        for (int p = as->vt_start[i]; p < as->vt_start[i + 1]; p++) {
            int t = as->vt_list[p] / 3;
            for (int k = 0; k < 3; k++)
                correct_corner(as, s, i, b, 3 * t + k, QUAD_INCIDENT);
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
                correct_corner(as, s, i, b, 3 * t + k, tier);
        }
    }
}

/* Copy n doubles into X or Y with non-temporal stores where the target has
 * them: the 2 x 9 nv^2 doubles of X and Y are written once and do not fit in
 * any cache, and bypassing it saves the read-for-ownership (twice the write
 * bandwidth on the test machine).  Plain memcpy elsewhere. */
static void copy_out(double *dst, const double *src, size_t n)
{
#ifdef __SSE2__
    size_t k = 0;
    if (n && ((uintptr_t)dst & 15u))
        dst[k] = src[k], k++;
    for (; k + 2 <= n; k += 2)
        _mm_stream_pd(dst + k, _mm_loadu_pd(src + k));
    if (k < n)
        dst[k] = src[k];
#else
    memcpy(dst, src, n * sizeof *dst);
#endif
}

/* Far rule for all cells plus the block's corrections, staged by chunks of
 * cells and copied into the block's rows. */
static void far_pass(const assembly *as, const int *tg, int nb, const scratch *s, double *X,
                     double *Y)
{
    enum { TB = STOKES_TARGET_BLOCK, CB = STOKES_CELL_BLOCK };
    double tx[TB], ty[TB], tz[TB], acc[12][TB];
    double sx[3 * TB][3 * CB], sy[3 * TB][3 * CB];
    size_t N = 3 * (size_t)as->nv;
    for (int b = 0; b < TB; b++) {
        const double *r = as->x + 3 * tg[b < nb ? b : nb - 1]; /* pad with a real target */
        tx[b] = r[0], ty[b] = r[1], tz[b] = r[2];
    }
    for (int j0 = 0; j0 < as->nv; j0 += CB) {
        int nc = as->nv - j0 < CB ? as->nv - j0 : CB;
        for (int jj = 0; jj < nc; jj++) {
            int j = j0 + jj, p0 = QUAD_FAR_POINTS * as->vt_start[j];
            far_cell(soa_view(as->far, as->nfar, (size_t)p0),
                     QUAD_FAR_POINTS * as->vt_start[j + 1] - p0, tx, ty, tz, acc);
            if (s->slot[j] >= 0) {
                const double *c = s->corr + 12 * TB * (size_t)s->slot[j];
                for (int m = 0; m < 12; m++)
#pragma omp simd
                    for (int b = 0; b < TB; b++)
                        acc[m][b] += c[m * TB + b];
            }
            if (s->lane[j] >= 0) /* cell j has only triangles incident to j: Y_jj = 0 */
                for (int m = 6; m < 12; m++)
                    acc[m][s->lane[j]] = 0.0;
            for (int b = 0; b < nb; b++)
                for (int m = 0; m < 6; m++) {
                    int ra = 3 * b + sym_a[m], rb = 3 * b + sym_b[m];
                    int ca = 3 * jj + sym_a[m], cb = 3 * jj + sym_b[m];
                    sx[ra][cb] = sx[rb][ca] = acc[m][b];
                    sy[ra][cb] = sy[rb][ca] = acc[6 + m][b];
                }
        }
        for (int r = 0; r < 3 * nb; r++) {
            size_t row = (3 * (size_t)tg[r / 3] + r % 3) * N + 3 * (size_t)j0;
            copy_out(X + row, sx[r], 3 * (size_t)nc);
            copy_out(Y + row, sy[r], 3 * (size_t)nc);
        }
    }
#ifdef __SSE2__
    _mm_sfence(); /* the streamed rows are complete before the block is done */
#endif
}

int stokes_assemble(int nv, const double *x, int nt, const int *tri, double eta,
                    const stokes_quad_opts *o, double *X, double *Y, long long *n_eval)
{
    assembly as;
    if (n_eval)
        *n_eval = 0;
    if (nv <= 0)
        return 0;
    if (nt <= 0) { /* no surface: both operators vanish */
        memset(X, 0, 9 * (size_t)nv * nv * sizeof *X);
        memset(Y, 0, 9 * (size_t)nv * nv * sizeof *Y);
        return 0;
    }
    if (assembly_init(&as, nv, x, nt, tri, eta, o))
        return -1;
    int nblock = (nv + STOKES_TARGET_BLOCK - 1) / STOKES_TARGET_BLOCK, failed = 0;
    long long evals = 0;
#pragma omp parallel reduction(+ : evals) reduction(| : failed)
    {
        scratch s;
        failed = scratch_init(&s, nv, nt) != 0;
#pragma omp for schedule(dynamic, 1)
        for (int blk = 0; blk < nblock; blk++) {
            if (failed)
                continue;
            int i0 = blk * STOKES_TARGET_BLOCK;
            int nb = nv - i0 < STOKES_TARGET_BLOCK ? nv - i0 : STOKES_TARGET_BLOCK;
            const int *tg = as.zorder + i0;
            corr_reset(&s);
            for (int b = 0; b < nb; b++)
                s.lane[tg[b]] = b;
            correction_pass(&as, tg, nb, &s);
            far_pass(&as, tg, nb, &s, X, Y);
            for (int b = 0; b < nb; b++)
                s.lane[tg[b]] = -1;
            s.evals += (long long)nb * (long long)as.nfar;
        }
        evals = s.evals;
        scratch_free(&s);
    }
    assembly_free(&as);
    if (n_eval)
        *n_eval = evals;
    return failed ? -1 : 0;
}
