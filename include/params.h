/* params.h -- everything a run needs, from the command line (SPEC section 7)
 * and the fixed physical parameters (SPEC section 1).  One struct, filled by
 * params_defaults() and params_parse(), read-only afterwards. */
#ifndef DS_PARAMS_H
#define DS_PARAMS_H

#include "common.h"
#include "lu_plan.h"

enum protocol_id {
    PROTO_CLAMPED = 1, PROTO_ISOTROPIC, PROTO_UNIAXIAL, PROTO_RIGID, PROTO_TENSION, PROTO_FREE_DROP
};
enum lateral_bc { LATERAL_CLAMPED = 1, LATERAL_CONTROLLED, LATERAL_FREE };
enum command_id { CMD_RUN = 1, CMD_BENCH, CMD_HELP, CMD_VERSION };
/* --model: auto (default, 0) picks the axisymmetric model where it answers
 * the question (include/model.h) */
enum model_id { MODEL_AUTO = 0, MODEL_3D, MODEL_AXISYM };

typedef struct ds_params {
    int command;            /* CMD_* */
    int protocol;           /* PROTO_* */
    /* scene */
    double theta_eq_deg;    /* Young angle, 10..170 */
    double thickness;       /* sheet thickness d (units of R0), > 0 */
    double strain;          /* final strain e for isotropic/uniaxial, 0 <= e < 1 */
    int lateral;            /* LATERAL_* for uniaxial */
    int grips_sliding;      /* uniaxial x-edges: 0 clamped in y (default), 1 sliding in y */
    double tension;         /* constant sheet tension T for protocol tension, > 0 */
    int mode_l;             /* free-drop spherical-harmonic degree l >= 2 */
    double amplitude;       /* free-drop relative amplitude, |A| < 0.5 */
    int fine;               /* 0 coarse, 1 fine mesh */
    char drop_mesh[256];    /* empty: meshes/drop_<coarse|fine>.msh */
    char sheet_mesh[256];   /* empty: meshes/sheet_<coarse|fine>.msh */
    int drop_mesh_given;    /* --drop-mesh / --sheet-mesh given: a user's 3D scene */
    int sheet_mesh_given;
    int sheet_disc;         /* 0: the square of SPEC (side 4); 1: a disc (--sheet-shape disc) */
    double sheet_radius;    /* disc radius (--sheet-radius, default 2) */
    int sheet_radius_given;
    int model;              /* MODEL_* (--model) */
    /* time integration */
    double dt;              /* fixed step (> 0) or 0 for adaptive (include/timestep.h) */
    int dt_control;         /* adaptive step: DT_CONTROL_END or _TRAJECTORY (include/timestep.h) */
    double dt_tol;          /* adaptive step, trajectory: local error per step, relative */
    double dt_max;          /* adaptive step: largest step */
    double t_end;           /* end time cap; the run stops earlier at equilibrium */
    int t_end_given;        /* --t-end given: the question is about the dynamics */
    double t_relax;         /* relaxation before stretching (0.05) */
    double strain_rate;     /* de/dt of the stretching stage */
    int explicit_step;      /* 1: explicit Euler (--scheme explicit), 0: semi-implicit */
    int factor_fresh;       /* 1: factor the enhanced system every solve (--factor fresh);
                               0: reuse an earlier factorisation as GMRES preconditioner */
    int lu_mode;            /* --lu (LU_MODE_*, include/lu_plan.h): auto (the planner's
                               fastest of own LU, mixed, LAPACKE dgetrf, default); mixed
                               (single-precision LU refined in double, falling back to the
                               double LU); double (own LU); dgetrf (LAPACKE) */
    int sheet_static;       /* 1: sheet relaxed to equilibrium every step
                               (--sheet static); 0: implicit Euler of its friction */
    int sheet_solver;       /* sparse Cholesky of the sheet's Newton matrix
                               (--sheet-solver own|cholmod): SPARSE_CHOL_* */
    double coupling_radius; /* droplet-sheet transfer radius in sheet edge lengths
                               (--coupling-radius, 0: barycentric in one triangle) */
    double coupling_line;   /* reach of the contact-line vertices' transfer along the line,
                               in sheet edge lengths (--coupling-line, 0: the disc; not
                               given: 2.5, or the radius if that is longer) */
    int coupling_line_given;
    double coupling_across; /* width of the contact-line vertices' transfer across the
                               line, in sheet spacings (--coupling-across; 0: the
                               radius) */
    int coupling_linear;    /* 1: the base's transfer keeps the linear MLS basis
                               everywhere (--coupling-basis linear); 0: quadratic
                               under the base where the sheet is finer (default) */
    int contact_ring;       /* 1: --contact-transfer ring, the sheet's ring of edges
                               follows the contact line (coupling_ring.h; tension
                               protocol only, its default); 0: smooth (the MLS
                               transfer; the default of the Skalak protocols);
                               -1 until the parser's finish() decides */
    /* output and execution */
    char out_dir[256];      /* default results/run */
    int threads;            /* 0 = OpenMP default */
    int quiet;
    int steps;              /* bench: number of steps */
    int checkpoint_every;   /* write DIR/checkpoint.bin every N steps (0: never) */
    int resume;             /* continue the run of out_dir from its checkpoint */
    /* physics (SPEC section 1), dimensionless */
    double eta;             /* 1/396 */
    double slip_length;     /* l_s = 1e-5 */
    double log_zeta_ls;     /* ln(zeta/l_s) = 44 */
    double xi_sh;           /* sheet friction per unit area 1e-3 */
    double young;           /* E R0/gamma = 1531.39 */
    double poisson;         /* nu = 0.49 */
    double n_lens;          /* 1.46 */
} ds_params;

/* Default --t-end: a run goes on until equilibrium, at most this long (tau0). */
#define T_END_CAP 50.0

/* Defaults of SPEC section 1 and 7 for protocol clamped, coarse mesh. */
void params_defaults(ds_params *p);

/* Parse argv.  On bad input returns DS_EINPUT with one line in err naming the
 * option and the value.  Fills the default mesh paths. */
int params_parse(ds_params *p, int argc, char **argv, ds_err *err);

/* Moduli of SPEC section 1 from thickness: kS = 1.5 E d/(1+nu),
 * kA = 1.5 nu E d/(1-nu^2), kb = E d^3/(12(1-nu^2)). */
double params_kS(const ds_params *p);
double params_kA(const ds_params *p);
double params_kb(const ds_params *p);

const char *params_protocol_name(int protocol);
const char *params_lateral_name(int lateral);
const char *params_model_name(int model);

#endif
