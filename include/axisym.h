/* axisym.h -- the axisymmetric model: a droplet of volume V0 on a rigid
 * plane, on a sheet of constant tension, or on a Skalak + bending disc
 * clamped (or stretched) at its rim, at equilibrium (docs/axisym.md).
 *
 * The same free energy as the 3D model (SPEC section 3, docs/model.md "Free
 * energy"): F = A_lg - cos(theta_eq) A_sl + F_sh, F_sh = T x area (tension)
 * or the Skalak energy on the reference area plus the bending energy whose
 * continuum limit the 3D hinges have, (kb/2) int [(k1 + k2)^2 - (8/3) k1 k2]
 * dA (kernels/sheet_elastic.h).  The equilibrium is a stationary point of
 * the discrete energy under the volume and the contact constraints, found by
 * Newton on the bordered (KKT) system and certified by the norm of the
 * gradient of the Lagrangian.
 *
 * Unknowns (docs/axisym.md, "Unknowns"): the liquid-gas meridian in polar
 * form about the droplet's centroid (0, z0) on the axis, rho(alpha), alpha = alpha_c sqrt(v),
 * rho a polynomial in v (even in alpha: smooth at the axis); the sheet in
 * two segments meeting at the contact line (a node of both), under the
 * droplet r = u P(v), z = Q(v) (v = u^2: odd and even at the axis) and
 * outside r(t), z(t); for the tension sheet the Monge form (heights over
 * fixed radii, as the 3D tension model).
 *
 * Files: axisym_basis.c (interpolation), axisym_functional.c (derivatives),
 * axisym_geometry.c (liquid-gas and tension-sheet integrands, contact
 * conditions), axisym_sheet.c (Skalak and bending integrands, stress),
 * axisym_static.c (the scenes' unknowns, continuation, coarse start),
 * axisym_newton.c (Newton on the bordered system), axisym_metrics.c
 * (SPEC section 6 measurements), axisym_run.c (the command line's model
 * choice and outputs).
 */
#ifndef DS_AXISYM_H
#define DS_AXISYM_H

#include <complex.h>

#include "axisym_functional.h"
#include "common.h"

enum ax_kind { AX_RIGID = 1, AX_TENSION, AX_SKALAK };

/* Default polynomial degrees of the three segments (docs/axisym.md,
 * "Convergence"): cap, sheet under the droplet, sheet outside. */
#define AX_N_CAP 24
#define AX_N_IN 32
#define AX_N_OUT 48

typedef struct ax_scene {
    int kind;           /* ax_kind */
    double theta_eq;    /* Young angle, radians */
    double V0;          /* droplet volume (2 pi/3) */
    double tension;     /* AX_TENSION: sheet tension T */
    double kS, kA, kb;  /* AX_SKALAK: moduli (params_kS etc.) */
    double R;           /* sheet radius (reference) */
    double strain;      /* AX_SKALAK: rim held at R (1 + strain) */
    int n_cap, n_in, n_out; /* polynomial degrees */
} ax_scene;

/* Fill the defaults: rigid plane, 90 deg, V0 = 2 pi/3, R = 2, degrees above. */
void ax_scene_defaults(ax_scene *sc);

/* Equality constraints of one scene (volume, contact line, continuity). */
#define AX_CMAX 12

typedef struct ax_model {
    ax_scene sc;
    ax_basis cap, in, out;
    int n, m;                   /* unknowns, constraints */
    /* offsets of the unknowns in x */
    int o_rho, o_ac, o_z0;      /* cap: rho (n_cap+1), alpha_c, z0 */
    int o_a;                    /* tension: contact radius a; Skalak: rho_c (reference) */
    int o_in1, o_in2;           /* sheet under the droplet: tension Q; Skalak P, Q */
    int o_out1, o_out2;         /* outside: tension Z; Skalak r, z */
    double *x, *lambda;         /* unknowns, multipliers (lambda[0]: volume, = -pressure) */
    ax_functional energy, volume, cons[AX_CMAX];
    const char *cons_name[AX_CMAX];
    ax_term *wet;               /* the wetted area's term: scale wet_base - cos(theta_eq) */
    double wet_base;
    ax_term *rim;               /* Skalak: the rim's radial condition (its target moves) */
    /* result of ax_solve */
    int iterations, converged;
    double residual;            /* max |grad_x L|: the unbalanced generalised force */
    double force_scale;         /* max(1, max |grad F|): residual <= AX_TOL force_scale */
    double cons_residual;       /* max |c| */
    double wall_s;
} ax_model;

/* Unknowns, energy, constraints and the initial state (a hemisphere of
 * contact radius 1 on the flat, unstretched-or-stretched sheet). */
int ax_model_init(ax_model *M, const ax_scene *sc, ds_err *err);
void ax_model_free(ax_model *M);

/* Newton to a stationary point; DS_ENUMERIC if it fails.  Convergence:
 * residual below AX_TOL force_scale and cons_residual below AX_TOL. */
#define AX_TOL 1e-10
#define AX_MAXIT 200
int ax_solve(ax_model *M, ds_err *err);

/* One Newton solve (axisym_newton.c) from the current state and scene
 * factors, to the tolerance above; ax_solve's building block. */
int ax_newton(ax_model *M, ds_err *err);

/* Total free energy of the state x. */
double ax_energy(const ax_model *M);
double ax_volume(const ax_model *M);

/* Points of the meridians at parameter s in [0, 1] (s = v for the cap and
 * under the droplet, t outside); for the sheet also the principal stretches
 * and the reference radius. */
void ax_cap_point(const ax_model *M, double v, double *r, double *z);
void ax_sheet_point(const ax_model *M, int outside, double s, double *r, double *z,
                    double *ls, double *lp, double *rho, double *tangent);

/* ---- integrands (axisym_geometry.c, axisym_sheet.c) ---- */
double complex ax_cap_area(const double complex *y, double v, const double *par);
double complex ax_cap_volume(const double complex *y, double v, const double *par);
double complex ax_cap_moment(const double complex *y, double v, const double *par);
double complex ax_graph_in_moment(const double complex *y, double v, const double *par);
double complex ax_sk_in_moment(const double complex *y, double v, const double *par);
double complex ax_graph_in_area(const double complex *y, double v, const double *par);
double complex ax_graph_in_volume(const double complex *y, double v, const double *par);
double complex ax_graph_out_area(const double complex *y, double t, const double *par);
double complex ax_pt_cl_r(const double complex *y, double s, const double *par);
double complex ax_pt_cl_z(const double complex *y, double s, const double *par);
double complex ax_pt_disc_area(const double complex *y, double s, const double *par);
double complex ax_pt_linear(const double complex *y, double s, const double *par);
double complex ax_pt_tangent(const double complex *y, double s, const double *par);
double complex ax_sk_in_energy(const double complex *y, double v, const double *par);
double complex ax_sk_in_area(const double complex *y, double v, const double *par);
double complex ax_sk_in_volume(const double complex *y, double v, const double *par);
double complex ax_sk_out_energy(const double complex *y, double t, const double *par);

/* Skalak Cauchy stresses along the meridian and the hoop (SPEC section 6,
 * T = (2/J) F (dw/dC) F^T) at principal stretches ls, lp. */
void ax_skalak_stress(double ls, double lp, double kS, double kA, double *T_ss, double *T_pp);

/* ---- measurements (axisym_metrics.c) ---- */

typedef struct ax_metrics {
    double h_l, h_u, h, theta_l, theta_u, theta_macro; /* angles in radians */
    double theta_micro;       /* liquid-gas against the dry sheet's tangent (rigid: the plane) */
    double theta_micro_base;  /* liquid-gas against the wetted base's tangent */
    double contact_radius, contact_line_z;
    double kappa_upper, kappa_lower, focal_length;
    double energy, energy_sheet, volume_rel_error, pressure;
} ax_metrics;

void ax_measure(const ax_model *M, double n_lens, ax_metrics *out);

/* Exact answers: the spherical cap of volume V and angle theta (contact
 * radius a, height h); the Neumann lens of volume V on tension T
 * (tension T - cos theta under the droplet). */
void ax_exact_cap(double V, double theta, double *a, double *h);
void ax_exact_lens(double V, double T, double theta_eq, double *a, double *h_u, double *h_l,
                   double *theta_u, double *theta_l);

#endif
