/* equilibrium.c -- the residual of the discrete equilibrium conditions
 * (include/equilibrium.h): the unbalanced normal force on the cap and the
 * unbalanced in-substrate force on the contact line, after the
 * least-squares pressure. */
#include "equilibrium.h"

#include <math.h>

#include "vec3.h"

void equilibrium_residual(const mesh *m, const double *x, const double *F, const double *gV,
                          const double *nu, const double *l, double *work, eq_residual *r)
{
    double *nrm = work, *A = work + 3 * (size_t)m->nv;
    mesh_vertex_normals(m, x, nrm);
    mesh_vertex_areas(m, x, A);
    /* p minimises sum_i A_i f_i^2 = sum_i (n.F + p n.gV)^2 / A_i: the
     * pressure pushes out along grad V, the capillary force pulls in */
    double num = 0, den = 0;
    for (int i = 0; i < m->nv; i++)
        if (m->vclass[i] == VTX_CAP) {
            double fn = vdot(nrm + 3 * i, F + 3 * i), gn = vdot(nrm + 3 * i, gV + 3 * i);
            num += fn * gn / A[i];
            den += gn * gn / A[i];
        }
    double p = den > 0 ? -num / den : 0;
    double sa = 0, area = 0, fmx = 0;
    for (int i = 0; i < m->nv; i++)
        if (m->vclass[i] == VTX_CAP) {
            double f = (vdot(nrm + 3 * i, F + 3 * i) + p * vdot(nrm + 3 * i, gV + 3 * i)) / A[i];
            sa += A[i] * f * f;
            area += A[i];
            fmx = fmax(fmx, fabs(f));
        }
    double sl = 0, len = 0, gmx = 0;
    for (int k = 0; nu && k < m->ncl; k++) {
        int i = m->cl[k];
        double g = (vdot(nu + 3 * k, F + 3 * i) + p * vdot(nu + 3 * k, gV + 3 * i)) / l[k];
        sl += l[k] * g * g;
        len += l[k];
        gmx = fmax(gmx, fabs(g));
    }
    r->pressure = p;
    r->cap_rms = area > 0 ? sqrt(sa / area) : 0;
    r->cap_max = fmx;
    r->line_rms = len > 0 ? sqrt(sl / len) : 0;
    r->line_max = gmx;
    r->residual = fmax(p != 0 ? r->cap_rms / fabs(p) : r->cap_rms, r->line_rms);
}
