/* sheet_elastic.h -- the elastic sheet's per-triangle (Skalak) and per-edge
 * (bending) loops: free energies, their exact gradients and the Cauchy stress
 * (SPEC section 3 and 6; paper Sect. "Sheet free energy", Eq. eq.Skalak,
 * the bending free energy and the Cauchy stress of Sect. "isotropic").
 *
 * Raw-array kernels: nothing from src/ is included; the sheet driver passes
 * plain arrays and owns the structs below.  Every tuned kernel has a plain
 * serial reference twin (suffix _ref), written from an independent
 * formulation, that the tests use as the oracle.  docs/kernels.md
 * ("Sheet kernels") states the derivations and the choice of bending scheme.
 *
 * Common contract
 *   positions   double x[3*nv], vertex v at x[3v..3v+2] (current positions);
 *               x_ref the same layout for the reference (material) shape.
 *   triangles   int tri[3*nt], vertex indices in [0, nv).  The reference
 *               triangles must be flat-nondegenerate; they may lie anywhere in
 *               3D (the reference sheet is the plane z = 0 in dropsheet, but
 *               nothing here assumes it).
 *   forces      double force[3*nv], OVERWRITTEN with -dE/dx (exact gradient of
 *               the discrete energy, not an approximation of it).  Vertices
 *               that touch no triangle get zero.
 *   energy      *energy = E (may be NULL when not wanted).
 *   aliasing    x, force and energy must not overlap.
 *   threads     tuned kernels run an OpenMP parallel region themselves (call
 *               them from serial code; meshes below 16384 triangles run on
 *               the calling thread); forces do not depend on the thread
 *               count at all (per-element buffers, then a fixed-order vertex
 *               gather), the energy up to rounding (OpenMP reduction).
 *   reentrancy  the structs carry the tuned kernels' scratch buffers, so one
 *               struct serves one call at a time; _ref twins and the stress
 *               kernels only read their struct.
 *   returns     init: 0, SHEET_ENOMEM, or SHEET_EMESH (degenerate reference
 *               triangle, index out of range, edge shared by more than two
 *               triangles, or inconsistent orientation).  On failure the
 *               struct is left freed; _free is always safe after init.
 */
#ifndef DS_SHEET_ELASTIC_H
#define DS_SHEET_ELASTIC_H

enum { SHEET_ENOMEM = -1, SHEET_EMESH = -2 };

/* Layout shared by the tuned kernels: triangle data are structure-of-arrays
 * (component-major, stride nt) so the triangle loops vectorise across
 * triangles, and the per-corner force buffer work[9*nt] holds force component
 * i of corner k of triangle t at work[(3k+i)*nt + t].  vc_list gives, for each
 * vertex, the offsets 3k*nt + t of its corners in ascending order. */
typedef struct sheet_corners {
    int nv, nt;
    int *corner;       /* 3*nt: corner[k*nt + t] = tri[3t+k] */
    int *vc_start;     /* nv+1: CSR vertex -> its corners ... */
    int *vc_list;      /* 3*nt: ... as offsets 3k*nt + t into work */
} sheet_corners;

/* ---------------------------------------------------------------------------
 * Skalak in-plane energy (Eq. eq.Skalak)
 *   F_d = sum_t A_t^ref w(C_t),
 *   w = (kS/12)(I1^2 + 2 I1 - 2 I2) + (kA/12) I2^2,
 *   I1 = tr C - 2, I2 = det C - 1, C = F^T F,
 * F the constant 3x2 deformation gradient mapping the reference triangle onto
 * the current one.
 *
 * Per-triangle reference data (built once): in the local orthonormal frame
 * (e1 along X1-X0, e2 in the triangle's plane) the reference shape matrix is
 * upper triangular, D_ref = [[a, b], [0, c]], so F = [x1-x0, x2-x0] D_ref^{-1}
 * needs three numbers; shape[q*nt + t] for q = 0..3 holds
 * 1/a, -b/(ac), 1/c and A_ref = ac/2.
 * --------------------------------------------------------------------------- */
typedef struct skalak_tris {
    int nv, nt;
    int *tri;          /* 3*nt, copy (reference twins) */
    double *x_ref;     /* 3*nv, copy: the reference twins work from it directly */
    double *shape;     /* 4*nt, see above (tuned kernels) */
    sheet_corners cn;  /* tuned kernels */
    double *work;      /* 9*nt scratch: per-corner forces of the tuned kernel */
} skalak_tris;

int skalak_tris_init(skalak_tris *s, int nv, int nt, const int *tri, const double *x_ref);
/* New reference positions on the same triangles (no allocation): 0, or
 * SHEET_EMESH if a triangle degenerated (its data then partly updated). */
int skalak_tris_set_reference(skalak_tris *s, const double *x_ref);
void skalak_tris_free(skalak_tris *s);

/* Tuned: OpenMP (and SIMD) over triangles into s->work, then a gather over
 * vertices. */
void skalak_energy_forces(skalak_tris *s, const double *x, double kS, double kA,
                          double *force, double *energy);

/* Reference twin: one serial loop over triangles, written in the metric
 * (Gram-matrix) form tr C = tr(G_ref^{-1} G), det C = det G / det G_ref with
 * G = D^T D, from x_ref; forces scattered directly. */
void skalak_energy_forces_ref(const skalak_tris *s, const double *x, double kS, double kA,
                              double *force, double *energy);

/* Cauchy stress per triangle, T = (2/Delta) F (dw/dC) F^T, Delta = |F_1 x F_2|
 * (SPEC section 6): T[9t..9t+8] row-major 3x3 in the embedding frame,
 * symmetric and tangent to the current triangle.  Force per unit current
 * length across a line with unit in-plane normal m is T m. */
void skalak_stress(const skalak_tris *s, const double *x, double kS, double kA, double *T);
void skalak_stress_ref(const skalak_tris *s, const double *x, double kS, double kA, double *T);

/* ---------------------------------------------------------------------------
 * Bending energy over neighbouring triangle pairs ("hinges")
 *   F_b = k sum_e (1 - n_1 . n_2),   k = BENDING_K_OVER_KB * kb,
 * n_1, n_2 the unit normals of the two triangles sharing interior edge e.
 * k = (2/sqrt 3) kb makes a flat equilateral triangulation bent into a
 * cylinder of curvature kappa store exactly (kb/2) kappa^2 per area, i.e. the
 * plate energy (kb/2) int (kappa_1 + kappa_2)^2 dA; its general continuum
 * limit is (kb/2) int [(kappa_1 + kappa_2)^2 - (8/3) kappa_1 kappa_2] dA
 * (docs/kernels.md derives both and the mesh dependence).
 * Hinge e is the quadruple
 *   hinge[4e..4e+3] = {i, j, k, l}:  edge i-j, triangle (i, j, k) and
 *   triangle (j, i, l), both in the mesh's own (consistent) orientation,
 * so a flat sheet has n_1 = n_2 and zero energy.  Boundary edges carry no
 * hinge.  The energy is smooth at n_1 = n_2 (unlike the dihedral angle).
 * Assumes no triangle degenerates (|N| > 0) in the current shape.
 * --------------------------------------------------------------------------- */
#define BENDING_K_OVER_KB 1.1547005383792515290 /* 2/sqrt(3) */

typedef struct bending_hinges {
    int nv, nt, nh;
    int *hinge;        /* 4*nh quadruples, see above (reference twin) */
    /* tuned kernel: the same hinges seen from the triangles */
    int *nb;           /* 3*nt: nb[k*nt + t] = triangle across side tri[3t+k] ->
                          tri[3t+(k+1)%3], or -1 on the boundary */
    sheet_corners cn;
    double *normal;    /* 4*nt scratch: n_x, n_y, n_z, 1/|N| at q*nt + t */
    double *work;      /* 9*nt scratch: per-corner forces */
} bending_hinges;

/* Find the interior edges of (nt, tri).  No reference shape is needed: the
 * reference sheet is flat (no spontaneous curvature), so E = 0 there. */
int bending_hinges_init(bending_hinges *b, int nv, int nt, const int *tri);
void bending_hinges_free(bending_hinges *b);

/* Tuned: triangle normals once, then per triangle the gradient of the
 * normals' products with its neighbours, then the vertex gather. */
void bending_energy_forces(bending_hinges *b, const double *x, double kb, double *force,
                           double *energy);

/* Reference twin: one serial loop over the hinge quadruples, forces scattered. */
void bending_energy_forces_ref(const bending_hinges *b, const double *x, double kb,
                               double *force, double *energy);

#endif
