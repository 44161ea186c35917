/* step.h -- one time step of the overdamped dynamics G R_dot = -grad F
 * with constraints (paper Eq. dynamic_enhanced), for a droplet that is free
 * (no substrate), sits on a rigid plane z = 0, or on the elastic sheet.
 *
 * A step: assemble X, Y (kernels/stokes_panel), capillary force, friction
 * terms and constraints, solve the enhanced system by LU (or a checked
 * reuse of an earlier LU), move the vertices by dt u (semi-implicit in the
 * capillary force by default), then project back onto the constraints
 * (volume, base on the substrate) so they hold to rounding, not to O(dt^2)
 * per step.  On the sheet, the sheet then takes its own step under the
 * droplet's forces and the base follows it (docs/model.md section 8).
 */
#ifndef DS_STEP_H
#define DS_STEP_H

#include "mesh.h"
#include "droplet.h"
#include "coupling.h"
#include "contact_line.h"
#include "sheet_solver.h"
#include "params.h"
#include "stokes_panel.h"
#include "system.h"
#include "equilibrium.h"

enum substrate_kind { SUBSTRATE_NONE = 0, SUBSTRATE_RIGID = 1, SUBSTRATE_SHEET = 2 };

typedef struct droplet_sim {
    const ds_params *p;
    mesh drop;            /* owned */
    int substrate;        /* SUBSTRATE_* */
    double cos_theta_eq;
    double V0;            /* target volume */
    double *x;            /* 3nv current positions */
    double t;
    long steps;
    /* per-step work, allocated once */
    double *X, *Y;        /* (3nv)^2 */
    double *Cd, *D;       /* 9 per vertex */
    double *F, *work, *u, *ghat, *lambda, *R, *xold, *u1;
    double *u_good;       /* velocities of the last good step (restored on failure) */
    contact_line_edges ce; /* cap/base triangles along the contact line */
    double *theta_cl, *l_cl, *nu_cl; /* contact angle, length, in-plane normal per cl vertex */
    capillary_stiffness Lcap; /* cotan Laplacian of the cap, for the semi-implicit step */
    int implicit;         /* 1: semi-implicit capillary step (default), 0: explicit */
    int heun;             /* 1: explicit Heun (RK2, two solves per step) instead of Euler */
    int jump_geometric;   /* 1: c_i = 1/2 (theta_i/2pi on the contact line), the paper's
                             choice; 0: c_i = -sum_j Y_ij, the rigid-mode identity (default) */
    int remesh;           /* tangential redistribution when triangles degrade (0: never) */
    double remesh_angle;  /* ... i.e. when the smallest angle falls below this (degrees) */
    int n_remesh;         /* redistributions so far */
    int remeshed_last;    /* the last step redistributed */
    int n_retarget;       /* moves of the volume target V0 with the sag so far */
    int retargeted_last;  /* the last step moved V0 ... */
    double retarget_dV;   /* ... by this much */
    double *nbase;        /* 3nv: unit normal of the wetted base (into the substrate) */
    /* elastic sheet (SUBSTRATE_SHEET): after every droplet step, one
     * backward-Euler step of its friction dynamics (or a static relaxation)
     * under the forces of the wetted base (docs/model.md section 8) */
    sheet_sim *sheet;     /* owned when non-NULL */
    sheet_solver solver;  /* its quasi-static solver (work space, kept factor) */
    sheet_contact contact;
    double *fsheet;       /* 3 nv_sheet: forces of the droplet on the sheet */
    double *xsheet_old;   /* 3 nv_sheet: sheet positions before the last relaxation */
    double *sheet_prox;   /* nv_sheet: xi_sh A / dt of the implicit sheet step */
    double *xsheet_sub;   /* 3 nv_sheet: start of the current sheet sub-step */
    double *xsheet_inc;   /* 2 x 3 nv_sheet: the last two sheet steps'
                             displacements (the last first) ... */
    double sheet_inc_dt[2]; /* ... and their steps (0: none yet); the next
                             step's Newton starts from their extrapolation */
    double *xsheet_pred;  /* 3 nv_sheet: that extrapolated displacement */
    int sheet_substeps;   /* sub-steps the last sheet step needed */
    double sheet_h;       /* sheet spacing under the contact line at the start */
    double sheet_energy;
    double t_sheet;       /* accumulated seconds in the sheet relaxation */
    int sheet_iterations; /* Newton iterations of the last relaxation */
    constraints cons;
    enhanced_system es;
    stokes_quad_opts qo;
    /* diagnostics of the last step */
    double energy, volume, max_speed, pressure, rcond, dt_last;
    double max_shape_speed; /* largest normal (shape-changing) vertex speed */
    eq_residual eqr;      /* equilibrium residual at the positions of the last solve */
    double *eq_work;      /* 4 nv: its scratch */
    double t_assembly, t_factor, t_other; /* accumulated seconds */
    long long n_eval;
} droplet_sim;

/* Take ownership of *m (moved in), copy x0 as initial positions.  For
 * SUBSTRATE_SHEET the sheet of p (mesh, model, protocol) is set up too. */
int droplet_sim_init(droplet_sim *s, const ds_params *p, mesh *m, int substrate, ds_err *err);
void droplet_sim_free(droplet_sim *s);

/* The automatic step (docs/model.md): explicit, DT_CAPILLARY * eta * h_min
 * (gamma = 1); semi-implicit, DT_IMPLICIT * eta * h_min. */
double droplet_sim_auto_dt(const droplet_sim *s);

/* Solve for the velocities u at the current state (no motion).  dt > 0 with
 * s->implicit adds the semi-implicit capillary term dt L_cap u. */
int droplet_sim_velocities(droplet_sim *s, double dt, ds_err *err);

/* One step of size dt: velocities, Euler update, constraint projection,
 * checks (finite, no inverted triangles).  DS_ENUMERIC on failure, with the
 * state left at the last good positions. */
int droplet_sim_step(droplet_sim *s, double dt, ds_err *err);

/* Safety factor of the automatic step (stability bound ~1.27, docs/model.md). */
#define DT_CAPILLARY 0.5
#define DT_IMPLICIT 20.0
/* Start-up of the sheet scenes (docs/model.md section 8): the droplet's
 * load on the sheet grows linearly from 0 to full over this time (tau0),
 * equal to the default relaxation t_relax before stretching (a constant,
 * not --t-relax).  The sheet answers its load at once (quasi-static), the
 * viscous droplet does not: a load applied in one step lifts the contact
 * line of a slack sheet (free lateral edges) by ~0.1 while the cap above
 * it stays, and folds the cap's first row of triangles on the fine mesh. */
#define SHEET_LOAD_RAMP 0.05
/* relative drift of the smooth volume from 2 pi/3 that moves the polyhedron's
 * target (src/integrator.c retarget_volume): 1e-4, i.e. lengths within 3e-5, well
 * below the smooth volume's own error (8e-4 coarse, 1.3e-4 fine) */
#define DS_VOLUME_RETARGET_TOL 1e-4

#endif
