/* droplet.h -- the droplet's free energy F0 = A_lg - cos(theta_eq) A_sl
 * (paper Eq. F0 with line tension tau = 0, SPEC section 3), its exact
 * discrete gradient, and the rigid-body modes of the droplet mesh. */
#ifndef DS_DROPLET_H
#define DS_DROPLET_H

#include "mesh.h"

/* F0 in units of gamma_lg R0^2; A_lg (cap area) and A_sl (base area) are
 * returned when the pointers are non-NULL. */
double droplet_free_energy(const mesh *m, const double *x, double cos_theta_eq, double *A_lg,
                           double *A_sl);

/* Capillary force F = -grad F0 (3*nv, overwritten); work is scratch of 3*nv. */
void droplet_capillary_force(const mesh *m, const double *x, double cos_theta_eq, double *F,
                             double *work);

/* The six rigid motions of the vertices as dense 3*nv vectors R[k*3nv + ...]:
 * k = 0..2 translations e_k, k = 3..5 rotations e_{k-3} x (x_i - centre),
 * each normalised to unit Euclidean length. */
void droplet_rigid_modes(int nv, const double *x, double *R);

/* Volume between the triangles and the smooth surface through their
 * vertices (positive where the surface bulges out): per triangle its area
 * times the mean of quadratic minus linear interpolant, (1/24) sum over its
 * edges e of e^T H e, with e^T H e = (n_j - n_i) . (x_j - x_i) from the vertex
 * normals of its own surface (cap or base).  mesh_volume + this is the
 * smooth volume to higher order (measured h^2.6-2.8 on the committed meshes;
 * docs/model.md section 7); n is scratch of 6*nv. */
double droplet_volume_sag(const mesh *m, const double *x, double *n);

/* mesh_volume + droplet_volume_sag: the droplet's volume on a substrate
 * (NaN if out of memory). */
double droplet_volume_smooth(const mesh *m, const double *x);



/* The cotangent Laplacian L of the area of the triangles carrying tag:
 * grad A = L x exactly (L (x) I_3), with L_ij = -(cot a_ij + cot b_ij)/2 over
 * the triangles sharing edge ij and L_ii = -sum_j L_ij.  Freezing L at the
 * start of a step gives the semi-implicit capillary step F(x + dt u) ~
 * F(x) - dt L u (Dziuk's scheme), which removes the capillary time-step
 * limit of explicit Euler (docs/model.md).  Pattern: the vertex graph plus
 * the diagonal, built once. */
typedef struct capillary_stiffness {
    int nv;
    int *start;   /* nv+1 */
    int *col;     /* diagonal first in each row, then the neighbours */
    double *val;
} capillary_stiffness;

int capillary_stiffness_init(capillary_stiffness *L, const mesh *m);
void capillary_stiffness_eval(capillary_stiffness *L, const mesh *m, const double *x, int tag);
void capillary_stiffness_free(capillary_stiffness *L);

/* Unit normal of the wetted base at every base vertex, pointing out of the
 * droplet (into the substrate), from the base triangles only (3*nv, entries
 * of non-base vertices untouched). */
void base_vertex_normals(const mesh *drop, const double *xd, double *n);

#endif
