/* equilibrium.h -- the residual of the discrete equilibrium conditions of a
 * droplet on a substrate (docs/model.md section 7, "Certified equilibrium").
 *
 * At a constrained stationary point of F = F0 (+ F_sh) with V = V0, the
 * capillary force F = -grad F0 is balanced by the pressure, F = p grad V,
 * in every direction that changes the shape: along the vertex normal n_i of
 * every cap vertex and along the in-substrate normal nu_k of every
 * contact-line vertex (the base vertices' normal motion is the substrate's
 * constraint; tangential vertex motion changes no shape).  The residual is
 * the unbalance, per unit area on the cap (a stress, in gamma/R0) and per
 * unit length on the line (a force per length, in gamma):
 *
 *   f_i = n_i . (F_i + p grad_i V) / A_i,      i on the cap,
 *   g_k = nu_k . (F_k + p grad_k V) / l_k,     k on the contact line,
 *
 * with p the least-squares pressure of the cap (min sum A_i f_i^2).  The
 * residual is the larger of the cap's rms relative to p (a relative error
 * of the curvature) and the line's rms (in gamma; an angle error
 * g / sin(theta) rad).  On the
 * rigid plane g_k -> cos(theta_k) - cos(theta_eq) (Young's unbalanced force).
 * The sheet's own balance is its Newton's (src/sheet_relax.c), converged in
 * every step to its tolerance. */
#ifndef DS_EQUILIBRIUM_H
#define DS_EQUILIBRIUM_H

#include "mesh.h"

typedef struct eq_residual {
    double cap_rms;   /* area-weighted rms of f_i over the cap */
    double cap_max;   /* largest |f_i| */
    double line_rms;  /* length-weighted rms of g_k over the contact line */
    double line_max;  /* largest |g_k| */
    double pressure;  /* least-squares p of the cap */
    double residual;  /* max(cap_rms / |p|, line_rms): equilibrium_residual */
} eq_residual;

/* The residual at positions x.  F: the capillary force there (3 nv), gV the
 * volume gradient (3 nv, any scale: p absorbs it), nu, l: contact-line
 * normals and lengths (3 ncl, ncl; NULL without a line).  work: 4 nv. */
void equilibrium_residual(const mesh *m, const double *x, const double *F, const double *gV,
                          const double *nu, const double *l, double *work, eq_residual *r);

#endif
