/* mesh_geometry.c -- geometry of a triangle mesh on any vertex positions x
 * with its topology (see include/mesh.h).
 *
 * The area and volume gradients are the exact derivatives of the discrete
 * area and volume (surface-tension force and volume-constraint gradient),
 * so they agree with finite differences to rounding; each is one pass over
 * the triangles.  These loops are serial: they are O(nt) and cheap next to
 * the dense operators, and callers may already be inside a parallel region.
 */
#include "mesh.h"

#include <math.h>
#include <string.h>

#include "vec3.h"

void mesh_tri_cross(const mesh *m, const double *x, int t, double *c)
{
    tri_cross_at(m->tri + 3 * t, x, c);
}

void mesh_tri_normals(const mesh *m, const double *x, double *n, double *area)
{
    for (int t = 0; t < m->nt; t++) {
        double c[3];
        mesh_tri_cross(m, x, t, c);
        double len = vnorm(c), s = len > 0 ? 1.0 / len : 0.0;
        if (n)
            for (int d = 0; d < 3; d++)
                n[3 * t + d] = s * c[d];
        if (area)
            area[t] = 0.5 * len;
    }
}

void mesh_vertex_areas(const mesh *m, const double *x, double *A)
{
    memset(A, 0, (size_t)m->nv * sizeof(double));
    for (int t = 0; t < m->nt; t++) {
        double c[3];
        mesh_tri_cross(m, x, t, c);
        double third = vnorm(c) / 6.0;
        for (int k = 0; k < 3; k++)
            A[m->tri[3 * t + k]] += third;
    }
}

void mesh_vertex_normals(const mesh *m, const double *x, double *n)
{
    memset(n, 0, (size_t)3 * m->nv * sizeof(double));
    for (int t = 0; t < m->nt; t++) {
        double c[3]; /* 2 * area * unit normal: the area weight for free */
        mesh_tri_cross(m, x, t, c);
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++)
                n[3 * m->tri[3 * t + k] + d] += c[d];
    }
    for (int v = 0; v < m->nv; v++) {
        double len = vnorm(n + 3 * v), s = len > 0 ? 1.0 / len : 0.0;
        for (int d = 0; d < 3; d++)
            n[3 * v + d] *= s;
    }
}

/* (1/3) centroid.n area = x0.(x1 x x2)/6 on a flat triangle (x.n is
 * constant on it); the second form is what the gradient differentiates. */
double mesh_volume(const mesh *m, const double *x)
{
    double vol = 0.0;
    for (int t = 0; t < m->nt; t++) {
        const int *v = m->tri + 3 * t;
        double c[3];
        vcross(x + 3 * v[1], x + 3 * v[2], c);
        vol += vdot(x + 3 * v[0], c);
    }
    return vol / 6.0;
}

double mesh_area(const mesh *m, const double *x, int tag)
{
    double a = 0.0;
    for (int t = 0; t < m->nt; t++) {
        if (tag >= 0 && m->tri_tag[t] != tag)
            continue;
        double c[3];
        mesh_tri_cross(m, x, t, c);
        a += vnorm(c);
    }
    return 0.5 * a;
}

/* dA/dx_k = (1/2) n x (x_{k+2} - x_{k+1}) for each corner k of a triangle. */
void mesh_area_gradient(const mesh *m, const double *x, int tag, double *g)
{
    memset(g, 0, (size_t)3 * m->nv * sizeof(double));
    for (int t = 0; t < m->nt; t++) {
        if (tag >= 0 && m->tri_tag[t] != tag)
            continue;
        const int *v = m->tri + 3 * t;
        double c[3];
        mesh_tri_cross(m, x, t, c);
        double len = vnorm(c);
        if (len == 0.0)
            continue; /* no direction of steepest ascent; the area is at a kink */
        double hn[3] = {0.5 * c[0] / len, 0.5 * c[1] / len, 0.5 * c[2] / len};
        for (int k = 0; k < 3; k++) {
            double e[3], f[3];
            vsub(x + 3 * v[(k + 2) % 3], x + 3 * v[(k + 1) % 3], e);
            vcross(hn, e, f);
            for (int d = 0; d < 3; d++)
                g[3 * v[k] + d] += f[d];
        }
    }
}

/* dV/dx_k = x_{k+1} x x_{k+2} / 6. */
void mesh_volume_gradient(const mesh *m, const double *x, double *g)
{
    memset(g, 0, (size_t)3 * m->nv * sizeof(double));
    for (int t = 0; t < m->nt; t++) {
        const int *v = m->tri + 3 * t;
        for (int k = 0; k < 3; k++) {
            double c[3];
            vcross(x + 3 * v[(k + 1) % 3], x + 3 * v[(k + 2) % 3], c);
            for (int d = 0; d < 3; d++)
                g[3 * v[k] + d] += c[d] / 6.0;
        }
    }
}

double mesh_min_angle_deg(const mesh *m, const double *x)
{
    double amin = M_PI;
    for (int t = 0; t < m->nt; t++) {
        const int *v = m->tri + 3 * t;
        for (int k = 0; k < 3; k++) {
            double a[3], b[3], c[3];
            vsub(x + 3 * v[(k + 1) % 3], x + 3 * v[k], a);
            vsub(x + 3 * v[(k + 2) % 3], x + 3 * v[k], b);
            vcross(a, b, c);
            amin = fmin(amin, atan2(vnorm(c), vdot(a, b)));
        }
    }
    return amin * 180.0 / M_PI;
}

double mesh_min_edge(const mesh *m, const double *x)
{
    double h = INFINITY;
    for (int e = 0; e < m->ne; e++) {
        double d[3];
        vsub(x + 3 * m->edge[2 * e + 1], x + 3 * m->edge[2 * e], d);
        h = fmin(h, vnorm(d));
    }
    return h;
}

double mesh_mean_edge(const mesh *m, const double *x)
{
    double s = 0.0;
    for (int e = 0; e < m->ne; e++) {
        double d[3];
        vsub(x + 3 * m->edge[2 * e + 1], x + 3 * m->edge[2 * e], d);
        s += vnorm(d);
    }
    return m->ne > 0 ? s / m->ne : 0.0;
}

double mesh_mean_nearest_neighbour(const mesh *m, const double *x)
{
    double s = 0.0;
    for (int v = 0; v < m->nv; v++) {
        double dmin = INFINITY;
        for (int i = m->vv_start[v]; i < m->vv_start[v + 1]; i++) {
            double d[3];
            vsub(x + 3 * m->vv_list[i], x + 3 * v, d);
            dmin = fmin(dmin, vnorm(d));
        }
        s += dmin;
    }
    return m->nv > 0 ? s / m->nv : 0.0;
}
