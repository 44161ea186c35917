/* stokes_panel.c -- tuned Stokes panel assembly (provisional: forwards to the
 * reference twin until the blocked kernel lands). */
#include "stokes_panel.h"

void stokes_quad_defaults(stokes_quad_opts *o)
{
    o->near_ratio = 2.0;
    o->far_ratio = 3.0;
    o->duffy_order = 10;
    o->max_depth = 4;
}

int stokes_assemble(int nv, const double *x, int nt, const int *tri, double eta,
                    const stokes_quad_opts *o, double *X, double *Y, long long *n_eval)
{
    return stokes_assemble_ref(nv, x, nt, tri, eta, o, X, Y, n_eval);
}
