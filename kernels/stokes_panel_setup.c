/* stokes_panel_setup.c -- set-up of the tuned Stokes assembly (see
 * stokes_panel.c for the design): triangle centroids, sizes and normals,
 * the cell weights 1/(8 pi eta A_j), the vertex -> corner CSR, the far and
 * medium rules of every corner in structure-of-arrays form, the Z-curve
 * order of the targets. */
#include "stokes_panel_impl.h"

#include <math.h>
#include <stdint.h>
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

/* ---- set-up: per-triangle geometry, the cell CSR and the fixed rules ---- */

void stokes_assembly_free(assembly *as)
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

int stokes_assembly_init(assembly *as, int nv, const double *x, int nt, const int *tri,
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
        stokes_assembly_free(as);
        return -1;
    }
    as->cy = as->cx + nt, as->cz = as->cx + 2 * (size_t)nt;
    setup_geometry(as, eta, area_t);
    setup_rules(as, area_t);
    free(area_t);
    return 0;
}

