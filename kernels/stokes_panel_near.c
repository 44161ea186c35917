/* stokes_panel_near.c -- the correction pass of the tuned Stokes assembly
 * (see stokes_panel.c): for the few (target, triangle) pairs that are not
 * far (incident, near, medium), the proper rule minus the far rule, summed
 * per cell into the block-private buffer of struct scratch. */
#include "stokes_panel_impl.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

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


int stokes_scratch_init(scratch *s, int nv, int nt)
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

void stokes_scratch_free(scratch *s)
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

void stokes_corr_reset(scratch *s)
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

void stokes_correction_pass(const assembly *as, const int *tg, int nb, scratch *s)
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

