/* friction.c -- the friction of the paper between a droplet and its
 * substrate (include/friction.h). */
#include "friction.h"

#include <math.h>
#include <string.h>

#include "vec3.h"

/* Friction of a droplet on its substrate, per vertex 3x3 blocks D:
 * contact-line friction P_cl^T M P_cl (paper Eq. cl_friction_matrix) on the
 * in-plane normal to the line, and Navier slip P^T Q P (Q_ii = eta/l_s A_i)
 * on the tangential velocity of the wetted base (also along the contact
 * line).  The sheet takes its own step after the droplet's, so G_slip
 * does not enter the solve. */
void friction_substrate(const mesh *m, const double *x, const double *nbase, const ds_params *p,
                        const contact_line_edges *ce, double *theta_cl, double *l_cl,
                        double *nu_cl, double *work, double *D)
{
    memset(D, 0, sizeof(double) * 9 * (size_t)m->nv);
    mesh_vertex_areas(m, x, work);
    for (int i = 0; i < m->nv; i++)
        if (m->vclass[i] == VTX_BASE) {
            /* Q (1 - n n^T): the tangential velocity of the wetted base */
            double q = p->eta / p->slip_length * work[i];
            const double *nb = nbase + 3 * i;
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++)
                    D[9 * i + 3 * a + b] = q * ((a == b) - nb[a] * nb[b]);
        }
    contact_line_angles(m, ce, x, theta_cl);
    contact_line_lengths(m, x, l_cl);
    contact_line_normals(m, ce, x, nu_cl);
    for (int k = 0; k < m->ncl; k++) {
        /* the line moves in the constraint plane: nu within it */
        double *nu = nu_cl + 3 * k;
        const double *nb = nbase + 3 * m->cl[k];
        double d = vdot(nu, nb);
        double l = 0;
        for (int a = 0; a < 3; a++) {
            nu[a] -= d * nb[a];
            l += nu[a] * nu[a];
        }
        l = 1.0 / sqrt(l);
        for (int a = 0; a < 3; a++)
            nu[a] *= l;
    }
    /* wetted (base) share of the contact-line vertices' dual areas */
    for (int k = 0; k < m->ncl; k++)
        work[m->cl[k]] = 0;
    for (int t = 0; t < m->nt; t++)
        if (m->tri_tag[t] == MESH_TAG_BASE) {
            const int *v = m->tri + 3 * t;
            double N[3];
            tri_cross_at(v, x, N);
            double a3 = vnorm(N) / 6.0;
            for (int q = 0; q < 3; q++)
                if (m->vclass[v[q]] == VTX_CONTACT)
                    work[v[q]] += a3;
        }
    for (int k = 0; k < m->ncl; k++) {
        double th = theta_cl[k];
        double mk = 2.0 * p->eta * p->log_zeta_ls * l_cl[k] * sin(th) * sin(th) /
                    (th - sin(th) * cos(th));
        /* along the line the liquid slips on the substrate like the rest
         * of the wetted base: Navier slip on t = nb x nu (docs/model.md) */
        double q = p->eta / p->slip_length * work[m->cl[k]];
        const double *nu = nu_cl + 3 * k, *nb = nbase + 3 * m->cl[k];
        double t[3];
        vcross(nb, nu, t);
        double *Dk = D + 9 * m->cl[k];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                Dk[3 * a + b] = mk * nu[a] * nu[b] + q * t[a] * t[b];
    }
}

