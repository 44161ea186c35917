/* coupling_own.c -- the sheet's own normal under the contact line, a
 * diagnostic of the droplet-sheet contact for the measurements
 * (theta_micro_sheet of summary.json; include/coupling.h).  Moved whole out
 * of coupling.c (issue 13: no file over ~600 lines). */
#include "coupling.h"

#include <math.h>

void sheet_contact_own_normals(const sheet_contact *c, const mesh *sheet, const double *xs,
                               double *n)
{
    for (int k = 0; k < c->nbase; k++) {
        if (c->cl_prev[k] < 0)
            continue;
        const int *v = sheet->tri + 3 * c->tri[k];
        double N[3] = {0, 0, 0};
        for (int a = 0; a < 3; a++) {
            double va[3] = {0, 0, 0};
            /* vertex normal of v[a]: its triangles, area weighted (the
             * sheet mesh has no vertex-to-triangle map; scan the star) */
            for (int t = 0; t < sheet->nt; t++) {
                const int *u = sheet->tri + 3 * t;
                if (u[0] != v[a] && u[1] != v[a] && u[2] != v[a])
                    continue;
                const double *p0 = xs + 3 * u[0], *p1 = xs + 3 * u[1], *p2 = xs + 3 * u[2];
                double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
                double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
                double tn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                e1[0] * e2[1] - e1[1] * e2[0]};
                for (int q = 0; q < 3; q++)
                    va[q] += tn[q];
            }
            double la = sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2]);
            for (int q = 0; q < 3; q++)
                N[q] += c->w[3 * k + a] * va[q] / la;
        }
        double *p = n + 3 * c->vtx[k];
        double l = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
        if (N[0] * p[0] + N[1] * p[1] + N[2] * p[2] < 0)
            l = -l;
        for (int q = 0; q < 3; q++)
            p[q] = N[q] / l;
    }
}
