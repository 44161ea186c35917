/* friction.h -- the friction of a droplet on its substrate (paper Sect.
 * "Contact-line friction" and the Navier slip of the wetted base), as the
 * 3x3 block per vertex that enters the diagonal of the enhanced system
 * (paper Eq. dynamic_enhanced, src/system.c).
 *
 *   wetted base vertex i:    Q_i (1 - n n^T),  Q_i = eta / l_s A_i
 *   contact-line vertex k:   M_k nu nu^T + Q_k t t^T,
 *                            M_k = 2 eta ln(zeta/l_s) l_k sin^2 th / (th - sin th cos th)
 *
 * with n the unit normal of the base (into the substrate), nu the in-plane
 * normal of the contact line projected on the constraint plane, t = n x nu,
 * A_i the dual area and, on the line, only its wetted (base) share. */
#ifndef DS_FRICTION_H
#define DS_FRICTION_H

#include "contact_line.h"
#include "mesh.h"
#include "params.h"

/* D (9 nv, overwritten) from positions x and base normals nbase (3 nv).
 * Also fills, per contact-line vertex, the contact angle theta_cl (ncl), the
 * line length l_cl (ncl) and the projected in-plane normal nu_cl (3 ncl);
 * work (nv) is scratch. */
void friction_substrate(const mesh *m, const double *x, const double *nbase, const ds_params *p,
                        const contact_line_edges *ce, double *theta_cl, double *l_cl,
                        double *nu_cl, double *work, double *D);

#endif
