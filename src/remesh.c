/* remesh.c -- tangential vertex redistribution of the droplet mesh. */
#include "remesh.h"

#include <math.h>
#include <string.h>

#include "vec3.h"

void remesh_defaults(remesh_opts *o)
{
    o->relax = 0.3;
    o->sweeps = 3;
    o->base_planar = 1;
}

/* Contact-line vertices to equal arc length along the closed polyline,
 * keeping the mean arc-length offset (no artificial rotation of the line). */
static void redistribute_contact_line(const mesh *m, double *x, double *work)
{
    int n = m->ncl;
    if (n < 3)
        return;
    double *s = work;           /* n+1 cumulative arc lengths */
    double *old = work + n + 1; /* 3n old positions */
    s[0] = 0;
    for (int k = 0; k < n; k++) {
        const double *a = x + 3 * m->cl[k], *b = x + 3 * m->cl[(k + 1) % n];
        s[k + 1] = s[k] + sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                               (b[2] - a[2]) * (b[2] - a[2]));
        memcpy(old + 3 * k, a, 3 * sizeof(double));
    }
    double L = s[n], off = 0;
    for (int k = 0; k < n; k++)
        off += s[k] - k * L / n;
    off /= n;
    int seg = 0;
    for (int k = 0; k < n; k++) {
        double target = fmod(off + k * L / n + 2 * L, L);
        seg = 0;
        while (seg < n - 1 && s[seg + 1] < target)
            seg++;
        double w = (target - s[seg]) / (s[seg + 1] - s[seg]);
        const double *a = old + 3 * seg, *b = old + 3 * ((seg + 1) % n);
        double *p = x + 3 * m->cl[k];
        for (int c = 0; c < 3; c++)
            p[c] = (1 - w) * a[c] + w * b[c];
    }
}

/* One Jacobi sweep of projected Laplacian smoothing over vertices of class
 * cls: move towards the neighbour mean, minus the normal component. */
static void smooth_class(const mesh *m, double *x, int cls, double relax, const double *nrm,
                         double *xn)
{
    memcpy(xn, x, sizeof(double) * 3 * (size_t)m->nv);
    for (int i = 0; i < m->nv; i++) {
        if (m->vclass[i] != cls)
            continue;
        double mean[3] = {0, 0, 0};
        int deg = m->vv_start[i + 1] - m->vv_start[i];
        for (int q = m->vv_start[i]; q < m->vv_start[i + 1]; q++)
            for (int c = 0; c < 3; c++)
                mean[c] += x[3 * m->vv_list[q] + c] / deg;
        double d[3] = {mean[0] - x[3 * i], mean[1] - x[3 * i + 1], mean[2] - x[3 * i + 2]};
        const double *n = nrm + 3 * i;
        double dn = vdot(d, n);
        for (int c = 0; c < 3; c++)
            xn[3 * i + c] = x[3 * i + c] + relax * (d[c] - dn * n[c]);
    }
    memcpy(x, xn, sizeof(double) * 3 * (size_t)m->nv);
}

void remesh_droplet(const mesh *m, double *x, const remesh_opts *o, double *work)
{
    double *nrm = work, *xn = work + 3 * m->nv;
    redistribute_contact_line(m, x, work);
    for (int sweep = 0; sweep < o->sweeps; sweep++) {
        mesh_vertex_normals(m, x, nrm);
        /* the base is planar: its tangent plane is the substrate's, normal -z */
        if (o->base_planar)
            for (int i = 0; i < m->nv; i++)
                if (m->vclass[i] == VTX_BASE) {
                    nrm[3 * i] = nrm[3 * i + 1] = 0;
                    nrm[3 * i + 2] = -1;
                }
        smooth_class(m, x, VTX_BASE, o->relax, nrm, xn);
        smooth_class(m, x, VTX_CAP, o->relax, nrm, xn);
    }
}
