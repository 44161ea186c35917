/* coupling.c -- base vertices on the sheet: location, interpolation W and
 * the transposed force transfer W^T. */
#include "coupling.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int sheet_contact_init(sheet_contact *c, const mesh *drop, ds_err *err)
{
    memset(c, 0, sizeof *c);
    for (int i = 0; i < drop->nv; i++)
        if (drop->vclass[i] == VTX_BASE || drop->vclass[i] == VTX_CONTACT)
            c->nbase++;
    c->vtx = malloc(sizeof(int) * (size_t)(c->nbase + 1));
    c->tri = malloc(sizeof(int) * (size_t)(c->nbase + 1));
    c->w = malloc(sizeof(double) * 3 * (size_t)(c->nbase + 1));
    if (!c->vtx || !c->tri || !c->w) {
        sheet_contact_free(c);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    int k = 0;
    for (int i = 0; i < drop->nv; i++)
        if (drop->vclass[i] == VTX_BASE || drop->vclass[i] == VTX_CONTACT)
            c->vtx[k++] = i;
    return DS_OK;
}

void sheet_contact_free(sheet_contact *c)
{
    free(c->vtx);
    free(c->tri);
    free(c->w);
    free(c->cell_start);
    free(c->cell_tri);
    free(c->cell_fill);
    memset(c, 0, sizeof *c);
}

/* Bucket the sheet triangles by their xy bounding boxes. */
static int build_grid(sheet_contact *c, const mesh *sh, const double *xs)
{
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    for (int i = 0; i < sh->nv; i++) {
        xmin = fmin(xmin, xs[3 * i]);
        xmax = fmax(xmax, xs[3 * i]);
        ymin = fmin(ymin, xs[3 * i + 1]);
        ymax = fmax(ymax, xs[3 * i + 1]);
    }
    /* the grid size depends on the triangle count only: allocate once */
    int g = (int)sqrt((double)sh->nt / 2.0) + 1;
    if (!c->cell_start) {
        c->cell_start = malloc(sizeof(int) * (size_t)(g * g + 1));
        c->cell_fill = malloc(sizeof(int) * (size_t)(g * g));
        if (!c->cell_start || !c->cell_fill)
            return -1;
    }
    c->gx = c->gy = g;
    c->x0 = xmin;
    c->y0 = ymin;
    c->hx = (xmax - xmin) / g * (1 + 1e-12) + 1e-300;
    c->hy = (ymax - ymin) / g * (1 + 1e-12) + 1e-300;
    memset(c->cell_start, 0, sizeof(int) * (size_t)(g * g + 1));
    memset(c->cell_fill, 0, sizeof(int) * (size_t)(g * g));
    for (int pass = 0; pass < 2; pass++) {
        for (int t = 0; t < sh->nt; t++) {
            double bx0 = INFINITY, bx1 = -INFINITY, by0 = INFINITY, by1 = -INFINITY;
            for (int k = 0; k < 3; k++) {
                const double *p = xs + 3 * sh->tri[3 * t + k];
                bx0 = fmin(bx0, p[0]);
                bx1 = fmax(bx1, p[0]);
                by0 = fmin(by0, p[1]);
                by1 = fmax(by1, p[1]);
            }
            int i0 = (int)((bx0 - c->x0) / c->hx), i1 = (int)((bx1 - c->x0) / c->hx);
            int j0 = (int)((by0 - c->y0) / c->hy), j1 = (int)((by1 - c->y0) / c->hy);
            i1 = i1 < g ? i1 : g - 1;
            j1 = j1 < g ? j1 : g - 1;
            for (int j = j0; j <= j1; j++)
                for (int i = i0; i <= i1; i++) {
                    int cell = j * g + i;
                    if (!pass)
                        c->cell_start[cell + 1]++;
                    else
                        c->cell_tri[c->cell_start[cell] + c->cell_fill[cell]++] = t;
                }
        }
        if (!pass) {
            for (int q = 0; q < g * g; q++)
                c->cell_start[q + 1] += c->cell_start[q];
            int need = c->cell_start[g * g] + 1;
            if (need > c->cell_cap) {
                free(c->cell_tri);
                c->cell_cap = 2 * need;
                c->cell_tri = malloc(sizeof(int) * (size_t)c->cell_cap);
                if (!c->cell_tri)
                    return -1;
            }
        }
    }
    return 0;
}

/* xy barycentric coordinates of point p in triangle t; 1 if inside. */
static int bary_xy(const mesh *sh, const double *xs, int t, const double *p, double w[3])
{
    const double *a = xs + 3 * sh->tri[3 * t], *b = xs + 3 * sh->tri[3 * t + 1],
                 *d = xs + 3 * sh->tri[3 * t + 2];
    double det = (b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]);
    w[1] = ((p[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (p[1] - a[1])) / det;
    w[2] = ((b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1])) / det;
    w[0] = 1 - w[1] - w[2];
    const double tol = -1e-10;
    return w[0] >= tol && w[1] >= tol && w[2] >= tol;
}

int sheet_contact_locate(sheet_contact *c, const mesh *drop, const double *xd, const mesh *sheet,
                         const double *xs, ds_err *err)
{
    if (build_grid(c, sheet, xs))
        return DS_FAIL(err, DS_ENUMERIC, "out of memory locating the droplet on the sheet");
    for (int k = 0; k < c->nbase; k++) {
        const double *p = xd + 3 * c->vtx[k];
        int i = (int)((p[0] - c->x0) / c->hx), j = (int)((p[1] - c->y0) / c->hy);
        int found = -1;
        if (i >= 0 && j >= 0 && i < c->gx && j < c->gy) {
            int cell = j * c->gx + i;
            for (int q = c->cell_start[cell]; q < c->cell_start[cell + 1] && found < 0; q++) {
                double w[3];
                if (bary_xy(sheet, xs, c->cell_tri[q], p, w)) {
                    found = c->cell_tri[q];
                    memcpy(c->w + 3 * k, w, sizeof w);
                }
            }
        }
        if (found < 0)
            return DS_FAIL(err, DS_ENUMERIC,
                           "droplet base vertex %d at (%.4g, %.4g) is not above the sheet",
                           c->vtx[k], p[0], p[1]);
        c->tri[k] = found;
    }
    return DS_OK;
}

void sheet_contact_follow(const sheet_contact *c, const mesh *sheet, const double *xs, double *xd)
{
    for (int k = 0; k < c->nbase; k++) {
        double *p = xd + 3 * c->vtx[k];
        const int *v = sheet->tri + 3 * c->tri[k];
        for (int a = 0; a < 3; a++)
            p[a] = c->w[3 * k] * xs[3 * v[0] + a] + c->w[3 * k + 1] * xs[3 * v[1] + a] +
                   c->w[3 * k + 2] * xs[3 * v[2] + a];
    }
}

void sheet_contact_transfer(const sheet_contact *c, const mesh *sheet, const double *fd,
                            double *fs)
{
    memset(fs, 0, sizeof(double) * 3 * (size_t)sheet->nv);
    for (int k = 0; k < c->nbase; k++) {
        const double *f = fd + 3 * c->vtx[k];
        const int *v = sheet->tri + 3 * c->tri[k];
        for (int q = 0; q < 3; q++)
            for (int a = 0; a < 3; a++)
                fs[3 * v[q] + a] += c->w[3 * k + q] * f[a];
    }
}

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
