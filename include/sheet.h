/* sheet.h -- the thin elastic sheet as a simulation module (SPEC sections 3,
 * 5, 6; paper Sect. "Sheet free energy", "Elastic-sheet friction" and the
 * protocols of Sect. "Simulation details" and "Results").
 *
 * A sheet_sim owns the sheet mesh, its reference (material) and current
 * positions, the free-energy model (Skalak + bending, or a constant tension)
 * and the protocol's boundary conditions.  The quasi-static solver, with
 * its own work space, is sheet_solver.h; it calls this module, never the
 * other way round.  It knows
 * nothing of the droplet: the coupling hands it external forces (the
 * droplet's pressure and tension on the wetted sheet) and, if it wants,
 * vertices to hold, and asks for the mechanical equilibrium of the rest.
 *
 * Why quasi-static (docs/model.md, "Sheet model and protocols"): a sheet
 * vertex has friction xi_sh A_k ~ 1e-5 but in-plane stiffness ~ kS ~ 30, a
 * relaxation rate ~ 1e6..1e7 / tau0, while the droplet steps at 1e-4..1e-3;
 * the paper states that the sheet relaxes much faster than the droplet.  So
 * instead of stepping the stiff sheet explicitly, sheet_relax() (sheet_solver.h) minimises the
 * sheet energy (Newton, sparse Cholesky, energy line search) every droplet
 * step, warm-started from the previous state.
 *
 * Conventions: positions double x[3*nv] (vertex v at x[3v..3v+2]); forces
 * are -dE/dx; component masks are unsigned char[3*nv], non-zero = the
 * component is prescribed (protocol) or held (caller).
 */
#ifndef DS_SHEET_H
#define DS_SHEET_H

#include "common.h"
#include "mesh.h"
#include "params.h"
#include "sheet_elastic.h"

enum sheet_model {
    SHEET_MODEL_SKALAK = 1, /* F_sh = F_d (Skalak, Eq. eq.Skalak) + F_b (bending) */
    SHEET_MODEL_TENSION     /* F_sh = T x current area (protocol tension) */
};

/* How the x-edges (x = +-2) of a uniaxially stretched sheet hold the sheet in
 * y.  CLAMPED (the default, the paper's grips): y follows the lateral rule
 * (fixed for lateral clamped and free, contracted for controlled).  SLIDING
 * (--grips sliding): the x-edges are free in y, one vertex per x-edge (the
 * one nearest y = 0) is held at its reference y against rigid translation,
 * corners of held lateral edges follow the lateral rule; then an unloaded
 * sheet with free lateral edges is exactly homogeneous. */
enum sheet_grips { SHEET_GRIPS_CLAMPED = 1, SHEET_GRIPS_SLIDING };

/* Boundary sides of the rectangular reference sheet (bit flags; a corner
 * carries two). */
enum sheet_side { SIDE_XMIN = 1, SIDE_XMAX = 2, SIDE_YMIN = 4, SIDE_YMAX = 8 };

typedef struct sheet_sim {
    mesh m;                /* owned; m.x0 is the reference shape */
    int nv, nt;
    int model;             /* SHEET_MODEL_* */
    int protocol;          /* PROTO_* of the run */
    int lateral;           /* LATERAL_* (uniaxial) */
    int grips;             /* SHEET_GRIPS_* (uniaxial), from --grips */
    double kS, kA, kb;     /* Skalak and bending moduli (SPEC section 1) */
    double tension;        /* T of the tension model */
    double nu_lateral;     /* Poisson ratio of the controlled lateral edges */
    double xi_sh;          /* sheet friction per unit area */
    double strain;         /* strain e applied by the last sheet_set_strain */
    double *x_ref;         /* 3 nv reference positions (copy of m.x0) */
    double *x;             /* 3 nv current positions */
    unsigned char *fixed;  /* 3 nv prescribed components (sheet_set_strain) */
    double *friction;      /* nv: xi_sh A_k with A_k the reference dual area */
    int *side;             /* nv: SIDE_* bits, 0 for interior vertices */
    skalak_tris sk;        /* kernel state (both models: reference shapes) */
    bending_hinges bh;     /* kernel state (Skalak model) */
    double *scratch;       /* 3 nv: the bending forces */
} sheet_sim;

/* ---- set-up (src/sheet.c) ---- */

/* Read p->sheet_mesh and set up the sheet for p->protocol (clamped,
 * isotropic, uniaxial: Skalak; tension: constant tension; other protocols
 * have no sheet and give DS_EINPUT).  The current shape is the reference and
 * the strain is 0 (sheet_set_strain(s, 0) has been applied). */
int sheet_sim_init(sheet_sim *s, const ds_params *p, ds_err *err);

/* As sheet_sim_init, but from a mesh already read (MESH_SHEET); s takes
 * ownership of *m (zeroed on return, also on failure). */
int sheet_sim_init_mesh(sheet_sim *s, const ds_params *p, mesh *m, ds_err *err);

void sheet_sim_free(sheet_sim *s);

/* The reference positions x_ref were moved in the plane (the ring of
 * --contact-transfer ring, tension model only): rebuild what depends on
 * them (the triangles' reference shapes, the vertices' friction).
 * DS_ENUMERIC if a moved triangle degenerated. */
int sheet_reference_moved(sheet_sim *s, ds_err *err);

/* ---- protocols (SPEC section 5) ---- */

/* Strain of the stretching protocols at time t: 0 for t < t_relax, then
 * rising at p->strain_rate until p->strain, then constant.  0 for protocols
 * that do not stretch. */
double sheet_strain_at(const ds_params *p, double t);

/* Time at which the ramp reaches p->strain (t_relax if there is no ramp). */
double sheet_strain_end(const ds_params *p);

/* Prescribed positions xb (3 nv; only the masked components are written)
 * and the mask (3 nv) of the protocol's boundary conditions at strain e:
 *   clamped     boundary fixed at the reference
 *   isotropic   boundary (x, y) -> (1 + e)(x, y), z = 0
 *   uniaxial    x-edges x -> (1 + e) x, z = 0, y per grips and lateral;
 *               lateral edges (y = +-2): clamped: y fixed, x -> (1 + e) x;
 *               controlled: y -> (1 - nu e) y, x -> (1 + e) x; free: none
 *   tension     boundary fixed; interior in-plane components fixed too
 *               (Monge form: only heights move, the tangential motion of an
 *               isotropic-tension surface is a pure gauge)
 * Corners belong to the x-edges. */
void sheet_prescribed(const sheet_sim *s, double e, double *xb, unsigned char *mask);

/* Apply strain e: s->fixed and the prescribed components of s->x. */
void sheet_set_strain(sheet_sim *s, double e);

/* ---- free energy, forces, measurements (src/sheet.c) ---- */

/* Sheet free energy F_sh at x (*E, may be NULL) and forces f = -dF_sh/dx
 * (3 nv) with the prescribed components (s->fixed) zeroed. */
void sheet_energy_forces(sheet_sim *s, const double *x, double *f, double *E);

/* The same with every component kept: on prescribed components f is minus
 * the reaction force of the boundary conditions. */
void sheet_energy_forces_all(sheet_sim *s, const double *x, double *f, double *E);

/* Cauchy stress per triangle (SPEC section 6), T[9t..9t+8] row-major 3x3:
 * Skalak T = (2/Delta) F (dw/dC) F^T; tension model T (1 - n n^T). */
void sheet_stress(const sheet_sim *s, const double *x, double *T);

/* Vertical displacement z - z_ref of every vertex (nv). */
void sheet_vertical_displacement(const sheet_sim *s, const double *x, double *dz);

/* Per-vertex friction xi_sh A_k (Eq. eq.sheet_friction) with A_k the dual
 * area on positions x (nv).  s->friction holds it on the reference. */
void sheet_friction(const sheet_sim *s, const double *x, double *xi);

#endif
