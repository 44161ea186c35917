/* axisym_dynamics.h -- the axisymmetric droplet's overdamped dynamics: the
 * 3D model's enhanced friction system (docs/model.md section 5) on the spline
 * meridian of axisym_bem.h (docs/axisym_bem.md).
 *
 * Velocities u (2 per node) and multipliers Lambda solve
 *   (CY + Xd D) u + Xd G Lambda = Xd F,   G^T u = 0,
 * with F = -grad E the exact gradient of the discrete energy (free drop: the
 * area; on the plane: A_lg - cos(theta_eq) A_sl), Xd = X Mass^-1 + beta g g^T
 * (X maps nodal forces to velocities through the traction f = Mass^-1 F;
 * the deflation of docs/model.md section 4), D the contact-line friction
 * M = 2 eta ln(zeta/l_s) sin^2 theta/(theta - sin theta cos theta) per unit
 * line length on the line's radial velocity and the Navier slip eta/l_s on the
 * base's radial velocity (not on the line node, as 3D), G the volume
 * gradient and either the z-translation (free drop) or u_z = 0 on every
 * base node (plane).  Dense solves by LAPACKE.
 */
#ifndef DS_AXISYM_DYNAMICS_H
#define DS_AXISYM_DYNAMICS_H

#include "axisym_bem.h"
#include "common.h"
#include "params.h"

enum { AX_SCENE_FREE_DROP = 1, AX_SCENE_RIGID = 2 };

/* the free drop's nodes are redistributed when the longest element exceeds
 * the shortest by this factor */
#define AX_REDIST_RATIO 1.2

/* Nodal forces F to tractions f = Mass^-1 F: the consistent spline mass
 * (O(h^4) on smooth drops), the row-sum (lumped) mass f_i = F_i / A_i of the
 * 3D code's dual cells, or consistent except the contact-line node's row and
 * column, lumped: its concentrated force (the unbalanced Young force) would
 * otherwise ring through the consistent mass along the whole cap (default on
 * the plane; docs/axisym_bem.md section 6). */
enum { AX_MASS_CONSISTENT = 0, AX_MASS_LUMPED = 1, AX_MASS_LUMPED_LINE = 2 };

typedef struct ax_drop {
    int scene;
    ax_bem b;
    int nn, n2, ncap_el;   /* nodes, 2 nn, cap elements (plane; = all for the free drop) */
    int cl;                /* contact-line node (plane), -1 otherwise */
    int nc;                /* constraints */
    double eta, slip, log_zeta_ls, cos_theta_eq;
    double V0;
    double *x, *u;         /* nodes, velocities (2 nn) */
    double pressure;       /* volume multiplier of the last solve */
    double theta;          /* contact angle of the last solve (plane) */
    int n_redist;          /* steps that redistributed the nodes */
    double redist_ratio;   /* redistribute when the longest element exceeds the shortest
                              by this factor (free drop AX_REDIST_RATIO; plane 0: always) */
    int mass;              /* AX_MASS_*: how nodal forces become tractions */
    /* work */
    double *X, *CY, *Mass, *Mb, *K, *F, *G;
    int *piv;
} ax_drop;

/* A free drop of n elements, radius 1 (volume 4 pi/3), perturbed by
 * r = (1 + A P_l(cos theta)) and rescaled to the volume. */
int ax_drop_init_free(ax_drop *d, const ds_params *p, int n, int l, double A, ds_err *err);

/* The hemisphere of contact radius 1 (volume 2 pi/3) on the plane z = 0:
 * ncap cap elements, nbase base elements, Young angle theta_eq_deg. */
int ax_drop_init_rigid(ax_drop *d, const ds_params *p, int ncap, int nbase,
                       double theta_eq_deg, ds_err *err);
void ax_drop_free(ax_drop *d);

/* Energy and enclosed volume of the nodes x. */
double ax_drop_energy(const ax_drop *d, const double *x);
double ax_drop_volume(const ax_drop *d, const double *x);

/* Velocities d->u at the nodes x (d->x if NULL): one enhanced solve. */
int ax_drop_velocity(ax_drop *d, const double *x, ds_err *err);

/* One Heun step of length dt, then the nodes redistributed to equal arc
 * length (the base's to equal spacing) if their spacing has degraded past
 * d->redist_ratio, and the volume restored exactly by Newton along the
 * volume gradient of the cap's free nodes (the base stays on z = 0: u_z = 0
 * there is a constraint). */
int ax_drop_step(ax_drop *d, double dt, ds_err *err);

/* The explicit step 0.5 eta h_min (h_min the shortest element's arc length):
 * below the capillary limit ~1.27 eta h of docs/model.md section 7. */
double ax_drop_auto_dt(const ax_drop *d);

/* Contact angle (rad) from the cap's end tangent, contact radius. */
double ax_drop_contact_angle(const ax_drop *d, const double *x);

/* Amplitude of P_l in R(theta) = c0 (1 + a P_l) + c1 P_1 (least squares at
 * the nodes, polar coordinates about the origin). */
double ax_drop_amplitude(const ax_drop *d, const double *x, int l);

/* Free drop: the linear-response decay rate of P_l (the 3D code's
 * freedrop_linear_rate: velocities of the +A and -A drops less that of the
 * sphere, projected on the mode), no time-stepping error. */
int ax_freedrop_linear_rate(const ds_params *p, int n, int l, double A, double *rate,
                            ds_err *err);

typedef struct ax_run_result {
    double rate;         /* free drop: decay_rate_series; plane: relax_rate */
    double rate_theory;  /* free drop: Lamb's rate; plane: NAN */
    double t_final, energy, volume_rel_error, theta_deg, contact_radius;
    int steps;
} ax_run_result;

/* The entry point for --model axisym: run the scene (AX_SCENE_FREE_DROP:
 * p->mode_l, p->amplitude; AX_SCENE_RIGID: p->theta_eq_deg) with n elements
 * on the cap or the whole meridian (0: 16 on the cap, half as many on the base; 32
 * on the free drop), until p->t_end (0: scene default),
 * step p->dt (0: ax_drop_auto_dt); write out_dir/series.csv (t, energy,
 * volume, max_speed, pressure, dt, observable, line_radius; observable the
 * P_l amplitude or the contact angle in degrees) if out_dir is non-NULL;
 * fill res.  Returns DS_OK or the failing status. */
int axisym_dynamics_run(const ds_params *p, int scene, int n, const char *out_dir,
                        ax_run_result *res, ds_err *err);

#endif
