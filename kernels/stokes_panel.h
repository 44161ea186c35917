/* stokes_panel.h -- dense boundary-integral operators of Stokes flow on a
 * triangle mesh with piecewise-constant data on barycentric dual cells
 * (SPEC section 4, paper Eq. friction_droplet).
 *
 * Contract (both the tuned kernel and its reference twin):
 *   inputs   nv vertices x[3*nv], nt triangles tri[3*nt] (outward orientation),
 *            viscosity eta > 0, quadrature options (NULL = defaults).
 *   outputs  X and Y, dense row-major (3nv) x (3nv), fully overwritten:
 *              X[(3i+a)*3nv + 3j+b] = (1/8 pi eta) int_{C_j} O_ab(r_i - r) dS / A_j
 *              Y[(3i+a)*3nv + 3j+b] = (1/8 pi)     int_{C_j} T_abk(r - r_i) n_k dS
 *            with O_ab = delta_ab/r + r_a r_b/r^3 and T_abk = -6 r_a r_b r_k/r^5,
 *            C_j the barycentric dual cell of vertex j (the three quadrilaterals
 *            vertex-edge midpoint-centroid-edge midpoint of its triangles),
 *            A_j its area and n the outward normal of each flat triangle.
 *            Sign of Y: with this choice sum_j Y_ij -> -1/2 I at a smooth
 *            vertex, so (C_d + Y) annihilates rigid translations with c = 1/2.
 *   meaning  u_i = sum_j X_ij F_j is the velocity at vertex i due to forces F_j
 *            (force per dual cell, traction f_j = F_j/A_j) and
 *            (Y u)_i the double-layer potential of piecewise-constant u.
 *   assumes  no coincident vertices; any triangle incident to vertex i
 *            contributes exactly zero to row i of Y (r . n = 0 in its plane).
 *   returns  0, or -1 if the output could not be allocated.
 *   threads  OpenMP over target vertices; results independent of the thread
 *            count up to rounding.
 */
#ifndef DS_STOKES_PANEL_H
#define DS_STOKES_PANEL_H

typedef struct stokes_quad_opts {
    double far_ratio;   /* distance/size beyond which one point per sub-triangle suffices */
    double near_ratio;  /* distance/size below which a panel is subdivided */
    int duffy_order;    /* Gauss-Legendre points per direction of the singular (Duffy) rule */
    int max_depth;      /* subdivision depth limit for near panels */
} stokes_quad_opts;

/* Defaults chosen by the accuracy study in docs/kernels.md. */
void stokes_quad_defaults(stokes_quad_opts *o);

/* Tuned: blocked over targets, OpenMP, vectorisable inner loops. */
int stokes_assemble(int nv, const double *x, int nt, const int *tri, double eta,
                    const stokes_quad_opts *o, double *X, double *Y, long long *n_eval);

/* Reference twin: the same quadrature, written plainly, one target and one
 * panel at a time.  Used by tests as the oracle for stokes_assemble. */
int stokes_assemble_ref(int nv, const double *x, int nt, const int *tri, double eta,
                        const stokes_quad_opts *o, double *X, double *Y, long long *n_eval);

/* Integral of O(x0 - r) over triangle (a,b,c) with x0 == a (singular vertex),
 * without the 1/(8 pi eta): out[9] row-major.  Exposed for the accuracy test. */
void stokes_oseen_vertex_singular(const double *a, const double *b, const double *c, int order,
                                  double out[9]);

#endif
