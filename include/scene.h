/* scene.h -- measurements, summary and benchmark report of a droplet scene
 * (SPEC sections 6 and 7), shared by the protocols. */
#ifndef DS_SCENE_H
#define DS_SCENE_H

#include <stdio.h>

#include "output.h"
#include "step.h"

typedef struct scene_summary {
    int converged;
    /* the two equilibrium tests (docs/model.md section 7): the residual of
     * the equilibrium conditions (include/equilibrium.h) and the speed
     * window; converged: both hold.  When each first held (NAN: never) */
    double t_residual, t_window;
    int certified; /* converged with the residual test too */
    double equilibrium_residual, residual_cap, residual_line;
    long steps;
    double dt_min, dt_max, dt_median; /* over the accepted steps */
    int dt_retries;                   /* failed steps retried smaller */
    double t_final, wall_s, time_per_step_s;
    double h_l, h_u, h, theta_l_deg, theta_u_deg, theta_macro_deg, theta_micro_deg;
    double theta_micro_base_deg; /* against the droplet's wetted base (inner side) */
    double theta_micro_sheet_deg; /* against the sheet's own triangles (vertex normals) */
    /* sheet next to the line (include/wrinkles.h): most compressive azimuthal
     * mean hoop stress outside the line, ripple amplitude in the annulus
     * a + h < r < a + 5 h, and the verdict */
    double hoop_min, ripple_amplitude, ripple_smooth, ripple_rel;
    int wrinkled;
    double contact_radius, aspect_ratio, dtheta_rel, focal_length;
    double contact_line_z; /* height of the contact line's centre (sheet at rest: z = 0) */
    double footprint_dx, footprint_dy; /* extents of the projected contact line */
    double theta_x_deg, theta_y_deg;   /* theta_macro of the sections along x and y */
    double volume_rel_error, energy, max_energy_increase, min_angle_deg, rcond;
    double energy_sheet;       /* the sheet's elastic energy, part of energy (0 without sheet) */
    double volume_smooth_rel_error; /* smooth volume against 2 pi/3 (substrate) */
    double max_energy_increase_remesh; /* over the tangential-redistribution steps */
    int dense_n;
    /* substrate: rate of the exponential approach of the mean contact angle */
    double relax_rate;
    /* free drop */
    double decay_rate, decay_rate_theory, decay_rel_error; /* linear response */
    double decay_rate_series; /* fit of the amplitude time series */
} scene_summary;

/* Length-weighted mean contact angle (degrees) of a droplet on a substrate,
 * at the current positions (fills s->theta_cl and s->l_cl). */
double scene_mean_contact_angle(droplet_sim *s);

/* Length-weighted mean angle (degrees) between the cap and the substrate's
 * own surface at the contact line: the sheet's interpolated surface, the
 * constraint plane of the base vertices (on a rigid plane the same as
 * scene_mean_contact_angle), or with own != 0 the sheet's own triangles
 * (their vertex normals interpolated at the line; NaN without a sheet).
 * Recomputes the base normals in s. */
double scene_micro_angle_substrate(droplet_sim *s, int own);

/* Fill the summary from the final state and the series (free-drop decay fit).
 * Recomputes the base normals and contact-line buffers in s. */
void scene_measure(droplet_sim *s, const csv_table *series, scene_summary *out);

/* summary.json into p->out_dir; failure (non-NULL) is recorded as "status"
 * ("numerical failure", or "I/O failure" for DS_EIO) and "error". */
int scene_write_summary(const ds_params *p, const droplet_sim *s, const scene_summary *sum,
                        const ds_err *failure, ds_err *err);

/* The metrics a user reads after `make run`, a few lines. */
void scene_print_metrics(const ds_params *p, const scene_summary *sum, FILE *fp);

/* `dropsheet bench` JSON (SPEC section 7): the per-step breakdown, and
 * LAPACKE dgetrf, the own LU, the mixed solve and dgemm timed in this
 * process on copies of the last step's K (null with --factor fresh, which
 * factors K in place). */
int scene_print_bench(const ds_params *p, const droplet_sim *s, double wall, FILE *fp,
                      ds_err *err);

/* The projected contact line, its vertices in order -> DIR/footprint.csv. */
int scene_write_footprint(const droplet_sim *s, const char *dir, ds_err *err);

/* Azimuthal averages of T_rr and T_phiphi in 40 radial bins about the
 * contact line's centre -> DIR/stress_profile.csv. */
int scene_write_stress_profile(const droplet_sim *s, const char *dir, ds_err *err);

#endif
