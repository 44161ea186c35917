/* testmesh.c -- icosphere generator (see testmesh.h). */
#include "testmesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The 12 vertices of the icosahedron (0, +-1, +-phi) and cyclic shifts;
 * the 20 faces are the vertex triples at mutual distance 2 (the edge). */
static int icosahedron(double *x, int *tri)
{
    const double phi = 0.5 * (1.0 + sqrt(5.0));
    int nv = 0;
    for (int c = 0; c < 3; c++)
        for (int s1 = -1; s1 <= 1; s1 += 2)
            for (int s2 = -1; s2 <= 1; s2 += 2) {
                double p[3];
                p[c] = 0.0;
                p[(c + 1) % 3] = s1;
                p[(c + 2) % 3] = s2 * phi;
                memcpy(x + 3 * nv++, p, sizeof p);
            }
    int nt = 0;
    for (int a = 0; a < 12; a++)
        for (int b = a + 1; b < 12; b++)
            for (int c = b + 1; c < 12; c++) {
                const int v[3] = {a, b, c};
                int ok = 1;
                for (int e = 0; e < 3 && ok; e++) {
                    const double *p = x + 3 * v[e], *q = x + 3 * v[(e + 1) % 3];
                    double d2 = 0.0;
                    for (int d = 0; d < 3; d++)
                        d2 += (p[d] - q[d]) * (p[d] - q[d]);
                    ok = fabs(d2 - 4.0) < 1e-9;
                }
                if (!ok)
                    continue;
                /* outward: (b - a) x (c - a) along the centroid */
                const double *pa = x + 3 * a, *pb = x + 3 * b, *pc = x + 3 * c;
                double e1[3], e2[3], cr[3], dot = 0.0;
                for (int d = 0; d < 3; d++) {
                    e1[d] = pb[d] - pa[d];
                    e2[d] = pc[d] - pa[d];
                }
                cr[0] = e1[1] * e2[2] - e1[2] * e2[1];
                cr[1] = e1[2] * e2[0] - e1[0] * e2[2];
                cr[2] = e1[0] * e2[1] - e1[1] * e2[0];
                for (int d = 0; d < 3; d++)
                    dot += cr[d] * (pa[d] + pb[d] + pc[d]);
                tri[3 * nt] = a;
                tri[3 * nt + 1] = dot > 0 ? b : c;
                tri[3 * nt + 2] = dot > 0 ? c : b;
                nt++;
            }
    return nt;
}

static void to_unit_sphere(double *p)
{
    double s = 1.0 / sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (int d = 0; d < 3; d++)
        p[d] *= s;
}

/* Index of the midpoint vertex of edge (a, b), created on first request and
 * pushed onto the unit sphere (so every level is as uniform as it can be).
 * nbr[6 lo + s], mid[6 lo + s]: the higher-numbered neighbours of vertex lo
 * seen so far and the midpoints of those edges (valence <= 6). */
static int edge_midpoint(int a, int b, int *nbr, int *mid, int *nv, double *x)
{
    int lo = a < b ? a : b, hi = a < b ? b : a;
    for (int s = 0; s < 6; s++) {
        if (nbr[6 * lo + s] == hi)
            return mid[6 * lo + s];
        if (nbr[6 * lo + s] < 0) {
            int m = (*nv)++;
            for (int d = 0; d < 3; d++)
                x[3 * m + d] = 0.5 * (x[3 * a + d] + x[3 * b + d]);
            to_unit_sphere(x + 3 * m);
            nbr[6 * lo + s] = hi;
            mid[6 * lo + s] = m;
            return m;
        }
    }
    return -1; /* not reached: icosphere valences are 5 and 6 */
}

int testmesh_icosphere(int level, double radius, int *nv_out, double **x_out, int *nt_out,
                       int **tri_out)
{
    if (level < 0 || level > 5)
        return -1;
    int nv_max = 10 * (1 << (2 * level)) + 2, nt_max = 20 * (1 << (2 * level));
    double *x = malloc(3 * (size_t)nv_max * sizeof *x);
    int *tri = malloc(3 * (size_t)nt_max * sizeof *tri);
    int *next = malloc(3 * (size_t)nt_max * sizeof *next);
    int *nbr = malloc(6 * (size_t)nv_max * sizeof *nbr);
    int *mid = malloc(6 * (size_t)nv_max * sizeof *mid);
    if (!x || !tri || !next || !nbr || !mid) {
        free(x), free(tri), free(next), free(nbr), free(mid);
        return -1;
    }
    int nv = 12, nt = icosahedron(x, tri);
    for (int i = 0; i < nv; i++)
        to_unit_sphere(x + 3 * i);
    for (int l = 0; l < level; l++) {
        for (int k = 0; k < 6 * nv; k++)
            nbr[k] = -1;
        int nv_new = nv;
        for (int t = 0; t < nt; t++) {
            int a = tri[3 * t], b = tri[3 * t + 1], c = tri[3 * t + 2];
            int ab = edge_midpoint(a, b, nbr, mid, &nv_new, x);
            int bc = edge_midpoint(b, c, nbr, mid, &nv_new, x);
            int ca = edge_midpoint(c, a, nbr, mid, &nv_new, x);
            const int child[4][3] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
            memcpy(next + 12 * t, child, sizeof child);
        }
        nv = nv_new;
        nt *= 4;
        int *swap = tri;
        tri = next;
        next = swap;
    }
    for (int k = 0; k < 3 * nv; k++)
        x[k] *= radius;
    free(next), free(nbr), free(mid);
    *nv_out = nv;
    *nt_out = nt;
    *x_out = x;
    *tri_out = tri;
    return 0;
}
