/* metrics_extremum.c -- the droplet's lowest and highest point between
 * vertices: a local quadratic fit around the extremal vertex.  h_l and h_u
 * taken at vertices miss the extremum by ~d^2/(2R) when no vertex sits on
 * it (the coarse droplet's base has none at its centre: its nearest vertex
 * is 0.092 off, 0.7 % of the Neumann lens's h_l; docs/model.md section 8). */
#include "metrics.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

#include "vec3.h"

#define EXT_NFIT 12 /* vertices in the fit (6 coefficients) */
#define EXT_NMAX 48 /* and those tied with the 12th (symmetric meshes) */

/* In-plane coordinates (s, t) of p from (s0, t0) and its height z. */
static void plane_coords(const double *p, const double c[3], const double n[3], const double e1[3],
                         const double e2[3], double s0, double t0, double *s, double *t, double *z)
{
    double r[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    *s = vdot(r, e1) - s0;
    *t = vdot(r, e2) - t0;
    *z = vdot(r, n);
}

double surface_extremum(const mesh *m, const double *x, const double c[3], const double n[3],
                        const double e1[3], const double e2[3], int vtx, double sign)
{
    double zv = NAN, best = -INFINITY;
    for (int v = 0; v < m->nv; v++) {
        if (m->vclass[v] != vtx)
            continue;
        const double *p = x + 3 * v;
        double z = (p[0] - c[0]) * n[0] + (p[1] - c[1]) * n[1] + (p[2] - c[2]) * n[2];
        if (sign * z > best)
            best = sign * z, zv = z;
    }
    if (!isfinite(zv))
        return zv;
    /* the extremal vertex and its EXT_NFIT - 1 nearest of the same class in
     * the plane (insertion into a short sorted list) */
    int v0 = -1;
    for (int v = 0; v < m->nv && v0 < 0; v++) {
        const double *p = x + 3 * v;
        if (m->vclass[v] == vtx &&
            (p[0] - c[0]) * n[0] + (p[1] - c[1]) * n[1] + (p[2] - c[2]) * n[2] == zv)
            v0 = v;
    }
    double u0[3];
    for (int q = 0; q < 3; q++)
        u0[q] = x[3 * v0 + q] - c[q];
    double s0 = vdot(u0, e1);
    double t0 = vdot(u0, e2);
    /* the 12th smallest distance from the extremal vertex, then every vertex
     * within it (ties included, so that the set does not depend on the
     * order).  Distances in space, not in the plane: a cap beyond 90 deg
     * overhangs its footprint, and in the plane the vertices next to the
     * contact line lie as near the apex as its second ring (150 deg,
     * coarse: two of the 12 at z = 0.04 put h_u 2.8 % high) */
    double dn[EXT_NFIT];
    int nn = 0;
    for (int v = 0; v < m->nv; v++) {
        if (m->vclass[v] != vtx)
            continue;
        double s, t, z;
        plane_coords(x + 3 * v, c, n, e1, e2, s0, t0, &s, &t, &z);
        double d = s * s + t * t + (z - zv) * (z - zv);
        if (nn == EXT_NFIT && d >= dn[EXT_NFIT - 1])
            continue;
        int pos = nn < EXT_NFIT ? nn : EXT_NFIT - 1; /* the slot filled (the last if full) */
        for (; pos > 0 && dn[pos - 1] > d; pos--)
            dn[pos] = dn[pos - 1];
        dn[pos] = d;
        if (nn < EXT_NFIT)
            nn++;
    }
    if (nn < EXT_NFIT)
        return zv;
    double sx[EXT_NMAX], tx[EXT_NMAX], zx[EXT_NMAX];
    nn = 0;
    for (int v = 0; v < m->nv && nn < EXT_NMAX; v++) {
        if (m->vclass[v] != vtx)
            continue;
        plane_coords(x + 3 * v, c, n, e1, e2, s0, t0, sx + nn, tx + nn, zx + nn);
        double dz = zx[nn] - zv;
        if (sx[nn] * sx[nn] + tx[nn] * tx[nn] + dz * dz <= dn[EXT_NFIT - 1] * (1 + 1e-9))
            nn++;
    }
    double L = sqrt(dn[EXT_NFIT - 1]); /* scale: the fit's radius */
    if (!(L > 0))
        return zv;
    double A[EXT_NMAX * 6], b[EXT_NMAX];
    for (int k = 0; k < nn; k++) {
        double s = sx[k] / L, t = tx[k] / L;
        double row[6] = {1, s, t, s * s, s * t, t * t};
        for (int q = 0; q < 6; q++)
            A[6 * k + q] = row[q];
        b[k] = zx[k] - zv;
    }
    if (LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', nn, 6, 1, A, 6, b, 1) != 0)
        return zv;
    /* z = zv + b0 + b1 s + b2 t + b3 s^2 + b4 s t + b5 t^2: stationary point */
    double h11 = 2 * b[3], h12 = b[4], h22 = 2 * b[5], det = h11 * h22 - h12 * h12;
    if (!(det > 0) || sign * h11 >= 0)
        return zv; /* not an extremum of the right kind (a flat base, a saddle) */
    double ss = (-b[1] * h22 + b[2] * h12) / det, ts = (-b[2] * h11 + b[1] * h12) / det;
    if (ss * ss + ts * ts > 1)
        return zv; /* outside the fit */
    if (ss * ss + ts * ts < 1e-6)
        return zv; /* the vertex is on the extremum (to 1e-3 of the fit's reach) */
    /* the fit's rise from the vertex to its extremum, not its value there:
     * the constant b0 carries the fit's O(L^4) bias, the rise only O(d^2 L^2) */
    double ze = zv + b[1] * ss + b[2] * ts + b[3] * ss * ss + b[4] * ss * ts + b[5] * ts * ts;
    return sign * ze > sign * zv ? ze : zv;
}
