/* droplet.c -- droplet free energy and capillary forces (paper Sect. 2.1.1). */
#include "droplet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vec3.h"

double droplet_free_energy(const mesh *m, const double *x, double cos_theta_eq, double *A_lg,
                           double *A_sl)
{
    double a_lg = mesh_area(m, x, MESH_TAG_CAP);
    double a_sl = mesh_area(m, x, MESH_TAG_BASE);
    if (A_lg)
        *A_lg = a_lg;
    if (A_sl)
        *A_sl = a_sl;
    /* Eq. (F0): gamma_lg A_lg - gamma_lg cos(theta_eq) A_sl, gamma_lg = 1 */
    return a_lg - cos_theta_eq * a_sl;
}

void droplet_capillary_force(const mesh *m, const double *x, double cos_theta_eq, double *F,
                             double *work)
{
    int n = 3 * m->nv;
    mesh_area_gradient(m, x, MESH_TAG_CAP, F);
    mesh_area_gradient(m, x, MESH_TAG_BASE, work);
    for (int k = 0; k < n; k++)
        F[k] = -(F[k] - cos_theta_eq * work[k]);
}

void droplet_rigid_modes(int nv, const double *x, double *R)
{
    int n = 3 * nv;
    double c[3] = {0, 0, 0};
    for (int i = 0; i < nv; i++)
        for (int a = 0; a < 3; a++)
            c[a] += x[3 * i + a] / nv;
    memset(R, 0, sizeof(double) * 6 * n);
    for (int i = 0; i < nv; i++) {
        double r[3] = {x[3 * i] - c[0], x[3 * i + 1] - c[1], x[3 * i + 2] - c[2]};
        for (int a = 0; a < 3; a++) {
            R[a * n + 3 * i + a] = 1.0;
            /* e_a x r */
            double e[3] = {0, 0, 0};
            e[a] = 1.0;
            double *w = R + (3 + a) * n + 3 * i;
            w[0] = e[1] * r[2] - e[2] * r[1];
            w[1] = e[2] * r[0] - e[0] * r[2];
            w[2] = e[0] * r[1] - e[1] * r[0];
        }
    }
    for (int k = 0; k < 6; k++) {
        double s = 0;
        for (int j = 0; j < n; j++)
            s += R[k * n + j] * R[k * n + j];
        s = s > 0 ? 1.0 / sqrt(s) : 0;
        for (int j = 0; j < n; j++)
            R[k * n + j] *= s;
    }
}

int capillary_stiffness_init(capillary_stiffness *L, const mesh *m)
{
    int nv = m->nv;
    L->nv = nv;
    L->start = malloc(sizeof(int) * (size_t)(nv + 1));
    int nnz = nv + m->vv_start[nv];
    L->col = malloc(sizeof(int) * (size_t)nnz);
    L->val = calloc((size_t)nnz, sizeof(double));
    if (!L->start || !L->col || !L->val) {
        capillary_stiffness_free(L);
        return -1;
    }
    int p = 0;
    for (int i = 0; i < nv; i++) {
        L->start[i] = p;
        L->col[p++] = i;
        for (int q = m->vv_start[i]; q < m->vv_start[i + 1]; q++)
            L->col[p++] = m->vv_list[q];
    }
    L->start[nv] = p;
    return 0;
}

/* Position of column j in row i of the pattern (rows are short). */
static int find_col(const capillary_stiffness *L, int i, int j)
{
    for (int p = L->start[i]; p < L->start[i + 1]; p++)
        if (L->col[p] == j)
            return p;
    return -1;
}

void capillary_stiffness_eval(capillary_stiffness *L, const mesh *m, const double *x, int tag)
{
    memset(L->val, 0, sizeof(double) * (size_t)L->start[L->nv]);
    for (int t = 0; t < m->nt; t++) {
        if (tag >= 0 && m->tri_tag[t] != tag)
            continue;
        const int *v = m->tri + 3 * t;
        for (int k = 0; k < 3; k++) {
            /* angle at vertex v[k], opposite the edge (v[k+1], v[k+2]) */
            int a = v[k], b = v[(k + 1) % 3], c = v[(k + 2) % 3];
            double e1[3], e2[3];
            for (int q = 0; q < 3; q++) {
                e1[q] = x[3 * b + q] - x[3 * a + q];
                e2[q] = x[3 * c + q] - x[3 * a + q];
            }
            double dot = vdot(e1, e2);
            double cr[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                            e1[0] * e2[1] - e1[1] * e2[0]};
            double w = 0.5 * dot / vnorm(cr);
            L->val[find_col(L, b, c)] -= w;
            L->val[find_col(L, c, b)] -= w;
            L->val[L->start[b]] += w;
            L->val[L->start[c]] += w;
        }
    }
}

void capillary_stiffness_free(capillary_stiffness *L)
{
    free(L->start);
    free(L->col);
    free(L->val);
    L->start = L->col = NULL;
    L->val = NULL;
}

double droplet_volume_sag(const mesh *m, const double *x, double *n)
{
    /* vertex normals per surface (cap, base: the contact line has one of
     * each), area weighted, unnormalised then normalised */
    size_t nv3 = 3 * (size_t)m->nv;
    memset(n, 0, sizeof(double) * 2 * nv3);
    for (int t = 0; t < m->nt; t++) {
        const int *v = m->tri + 3 * t;
        const double *a = x + 3 * v[0], *b = x + 3 * v[1], *c = x + 3 * v[2];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double N[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        double *nn = n + (m->tri_tag[t] == MESH_TAG_BASE ? nv3 : 0);
        for (int k = 0; k < 3; k++)
            for (int q = 0; q < 3; q++)
                nn[3 * v[k] + q] += N[q];
    }
    for (size_t i = 0; i < 2 * nv3; i += 3) {
        double l = sqrt(n[i] * n[i] + n[i + 1] * n[i + 1] + n[i + 2] * n[i + 2]);
        if (l > 0)
            n[i] /= l, n[i + 1] /= l, n[i + 2] /= l;
    }
    double sag = 0;
    for (int t = 0; t < m->nt; t++) {
        const int *v = m->tri + 3 * t;
        const double *nn = n + (m->tri_tag[t] == MESH_TAG_BASE ? nv3 : 0);
        const double *a = x + 3 * v[0], *b = x + 3 * v[1], *c = x + 3 * v[2];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double N[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        double area = 0.5 * vnorm(N), s = 0;
        for (int k = 0; k < 3; k++) {
            int i = v[k], j = v[(k + 1) % 3];
            for (int q = 0; q < 3; q++)
                s += (nn[3 * j + q] - nn[3 * i + q]) * (x[3 * j + q] - x[3 * i + q]);
        }
        sag += area * s / 24;
    }
    return sag;
}

double droplet_volume_smooth(const mesh *m, const double *x)
{
    double *n = malloc(sizeof(double) * 6 * (size_t)m->nv);
    double v = mesh_volume(m, x);
    if (!n)
        return NAN;
    v += droplet_volume_sag(m, x, n);
    free(n);
    return v;
}

/* Moved whole from coupling.c (issue 13): droplet geometry, no sheet. */
void base_vertex_normals(const mesh *drop, const double *xd, double *n)
{
    for (int i = 0; i < drop->nv; i++)
        if (drop->vclass[i] == VTX_BASE || drop->vclass[i] == VTX_CONTACT)
            n[3 * i] = n[3 * i + 1] = n[3 * i + 2] = 0;
    for (int t = 0; t < drop->nt; t++) {
        if (drop->tri_tag[t] != MESH_TAG_BASE)
            continue;
        const int *v = drop->tri + 3 * t;
        const double *a = xd + 3 * v[0], *b = xd + 3 * v[1], *d = xd + 3 * v[2];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        double e2[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
        double N[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        for (int k = 0; k < 3; k++)
            for (int q = 0; q < 3; q++)
                n[3 * v[k] + q] += N[q]; /* area weighted */
    }
    for (int i = 0; i < drop->nv; i++)
        if (drop->vclass[i] == VTX_BASE || drop->vclass[i] == VTX_CONTACT) {
            double *p = n + 3 * i;
            double l = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
            p[0] /= l;
            p[1] /= l;
            p[2] /= l;
        }
}
