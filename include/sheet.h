/* sheet.h -- the thin elastic sheet as a simulation module (SPEC sections 3,
 * 5, 6; paper Sect. "Sheet free energy", "Elastic-sheet friction" and the
 * protocols of Sect. "Simulation details" and "Results").
 *
 * A sheet_sim owns the sheet mesh, its reference (material) and current
 * positions, the free-energy model (Skalak + bending, or a constant tension),
 * the protocol's boundary conditions and the quasi-static solver.  It knows
 * nothing of the droplet: the coupling hands it external forces (the
 * droplet's pressure and tension on the wetted sheet) and, if it wants,
 * vertices to hold, and asks for the mechanical equilibrium of the rest.
 *
 * Why quasi-static (docs/model.md, "Sheet model and protocols"): a sheet
 * vertex has friction xi_sh A_k ~ 1e-5 but in-plane stiffness ~ kS ~ 30, a
 * relaxation rate ~ 1e6..1e7 / tau0, while the droplet steps at 1e-4..1e-3;
 * the paper states that the sheet relaxes much faster than the droplet.  So
 * instead of stepping the stiff sheet explicitly, sheet_relax() minimises the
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

/* Sparse Cholesky factor in 3x3 blocks, one block per pair of vertices
 * (src/sheet_chol.c): nested-dissection order, left-looking factorisation. */
typedef struct sheet_chol {
    int nb;            /* block rows (vertices) */
    int nnz;           /* off-diagonal blocks of L */
    int *order;        /* nb: elimination position of each vertex */
    int *colptr;       /* nb+1: off-diagonal blocks of column j of L ... */
    int *rowidx;       /* ... and their rows, ascending */
    double *L;         /* 9 nnz: blocks L(row, col), row-major */
    double *D;         /* 9 nb: diagonal blocks (matrix, then factor) */
    int *link, *next, *ptr, *map; /* factorisation work */
    double *y;         /* 3 nb: solve work */
} sheet_chol;

/* Order and analyse the symmetric block pattern given by the vertex graph
 * (CSR adj_start/adj, must include every pair an element couples) using
 * the planar positions x (3 nv) for the bisection.  Returns 0 or -1 (out of
 * memory). */
int sheet_chol_init(sheet_chol *ch, int nv, const int *adj_start, const int *adj,
                    const double *x);
void sheet_chol_free(sheet_chol *ch);
void sheet_chol_zero(sheet_chol *ch);
/* Add the 3x3 block (rows: components of vertex a, columns: of b); pass
 * every ordered pair (a, b), the upper triangle is dropped. */
void sheet_chol_add(sheet_chol *ch, int a, int b, const double *blk);
/* The diagonal block of vertex v (before factorisation: the matrix). */
double *sheet_chol_diag(sheet_chol *ch, int v);
/* In place; 0, or -1 if the matrix is not positive definite. */
int sheet_chol_factor(sheet_chol *ch);
/* b (3 nv, vertex numbering) <- A^-1 b with the factor. */
void sheet_chol_solve(sheet_chol *ch, double *b);

/* Work space of the Newton solver (src/sheet_relax.c). */
typedef struct sheet_relax_work {
    sheet_chol chol;   /* factor of the Newton matrix */
    int *adj_start;    /* nv+1: vertex graph of the matrix (edges and the */
    int *adj;          /*       opposite vertices of every bending hinge) */
    double *step;      /* 3 nv: Newton step */
    double *x_try;     /* 3 nv: trial positions of the line search */
    double *f_try;     /* 3 nv: forces there */
    double *f;         /* 3 nv: forces at the current point */
    unsigned char *frozen; /* 3 nv: prescribed or held */
    int factor_valid;  /* chol holds a factor that may be reused ... */
    unsigned char *frozen_factored; /* ... for this mask (3 nv) */
    double *n_ref;     /* 3 nt: reference triangle normals (fold check) */
    const double *prox_c, *prox_x; /* implicit-Euler term of the running relaxation */
    int newton_exact;  /* assemble the exact element Hessians (no projection) */
    double lm_mu;      /* Levenberg-Marquardt shift of the exact Newton matrix,
                          kept from call to call (0: plain Newton) */
} sheet_relax_work;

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
    sheet_relax_work rw;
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

/* ---- quasi-static equilibrium (src/sheet_relax.c) ---- */

typedef struct sheet_relax_opts {
    double rtol;       /* |f|_max < rtol f_scale, f_scale = max(|f_ext|_max,
                          largest internal force component incl. reactions) */
    double atol;       /* or |f|_max < atol */
    int max_iter;      /* Newton iterations (chord steps included) */
    int reuse_factor;  /* try chord steps with the last factor first, also
                          the previous call's (same mask); 0: plain Newton */
    /* implicit Euler of the sheet's own friction dynamics (NULL: static):
     * adds sum_v (c_v / 2) |x_v - x_ref,v|^2, c_v = xi_sh A_v / dt, so the
     * result solves xi_sh A (x - x_ref) / dt = f_sheet(x) + f_ext */
    const double *prox_c; /* nv */
    const double *prox_x; /* 3 nv */
    int levenberg;     /* 1: Levenberg-Marquardt steps on the exact Newton
                          matrix first (the projected one if the shift
                          outgrows the matrix); 0: projected Newton only */
} sheet_relax_opts;

typedef struct sheet_relax_stats {
    int iterations;        /* steps taken (Newton and chord) */
    int factorizations;    /* of the Newton matrix (shifted retries included) */
    int chord_steps;       /* steps with a reused factor */
    int backtracks;        /* step halvings of the line search */
    int shifts;            /* Levenberg shifts needed for the factorisation */
    int converged;
    double residual;       /* |f|_max over free components at the end */
    double f_scale;
    double energy_start;   /* F_sh - f_ext . x at start and end */
    double energy;
    double max_energy_rise;/* largest increase of an accepted step (<= 0 up
                              to rounding: the line search only descends) */
    double wall_s;
} sheet_relax_stats;

/* rtol 1e-8, atol 0, max_iter 100, reuse_factor 1, static (no prox),
 * levenberg 1. */
sheet_relax_opts sheet_relax_opts_default(void);

/* Bring the free components of s->x (not prescribed by s->fixed, not held
 * by hold[3 nv] if non-NULL) to mechanical equilibrium under the sheet
 * forces plus the constant external forces f_ext[3 nv] (NULL: none), i.e.
 * minimise F_sh(x) - f_ext . x over them.  opts NULL: defaults; stats may
 * be NULL.  Returns DS_OK, or DS_ENUMERIC if the tolerance is not reached
 * (s->x is then the last accepted, lower-energy state). */
int sheet_relax(sheet_sim *s, const unsigned char *hold, const double *f_ext,
                const sheet_relax_opts *opts, sheet_relax_stats *stats, ds_err *err);

/* Hv = H v with H the Newton matrix of sheet_relax at x, all components
 * (no mask).  Skalak model: the exact Hessian of F_sh on a flat sheet whose
 * triangles are all stretched; tension model: exact for height variations
 * v of a flat sheet.  Elsewhere a positive semi-definite approximation
 * (element-wise projection, Gauss-Newton bending). */
void sheet_hessian_times(const sheet_sim *s, const double *x, const double *v, double *Hv);

/* v <- H^-1 v on the free components (0 on prescribed and held ones), H
 * the Newton matrix at s->x factored afresh (and kept for sheet_relax's
 * chord steps): the linear quasi-static response of the sheet to extra
 * forces v, for the coupling.  DS_OK or DS_ENUMERIC. */
int sheet_newton_solve(sheet_sim *s, const unsigned char *hold, double *v, ds_err *err);

/* ---- module internals ---- */

/* Every element matrix of the Newton matrix at x goes to sink: triangles
 * (nvert 3, their corners) and, for the Skalak model, bending hinges
 * (nvert 4, {i, j, k, l}); He is 3 nvert x 3 nvert row-major, components of
 * verts[a] at rows 3a..3a+2 (src/sheet_hessian.c). */
typedef void (*sheet_element_sink)(void *ctx, int nvert, const int *verts, const double *He);
void sheet_newton_elements(const sheet_sim *s, const double *x, sheet_element_sink sink,
                           void *ctx);

/* Set up / free the solver's work space (called by sheet_sim_init/_free). */
int sheet_relax_work_init(sheet_sim *s, ds_err *err);
void sheet_relax_work_free(sheet_relax_work *w);

#endif
