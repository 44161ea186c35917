/* test_axisym_dynamics.c -- the axisymmetric droplet's dynamics
 * (src/axisym_drop.c, src/axisym_dynamics.c):
 *   - the free drop's P_2 decay rate as linear response against Lamb's rate
 *     s_2 = (20/19) gamma/(eta a), with its order in the element count;
 *   - the same rate fitted from a time series (Heun steps);
 *   - on the rigid plane, steps that descend in energy, keep the volume and
 *     the base, and move the contact angle toward theta_eq;
 *   - (DS_VALIDATE) the contact-angle relaxation rate relax_rate at 75 deg. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "axisym_dynamics.h"
#include "freedrop.h"
#include "params.h"
#include "testutil.h"

static void free_drop_linear_rate(void)
{
    ds_params p;
    params_defaults(&p);
    double th = freedrop_rate_theory(2, p.eta, 1.0), e[4];
    int Ns[4] = {8, 16, 32, 64}, ok = 1;
    for (int k = 0; k < 4; k++) {
        ds_err err = {0};
        double rate = NAN;
        ok = ok && ax_freedrop_linear_rate(&p, Ns[k], 2, 1e-4, &rate, &err) == DS_OK;
        e[k] = rate / th - 1;
    }
    double o = log2(fabs(e[2] / e[3]));
    /* the 3D model: 1.2 % on sphere_3 (README, tests/test_freedrop.c) */
    check(ok && fabs(e[2]) < 0.01 && o > 3.5, "free_drop_l2_rate_lamb_order_4",
          "linear response, A = 1e-4: rel. error %+.2e, %+.2e, %+.2e, %+.2e at 8, 16, 32, 64 "
          "elements (order %.2f, %.2f, %.2f); theory %.6g; the 3D model 1.2 %% on sphere_3",
          e[0], e[1], e[2], e[3], log2(fabs(e[0] / e[1])), log2(fabs(e[1] / e[2])), o, th);
}

static void free_drop_series_rate(void)
{
    ds_params p;
    params_defaults(&p);
    p.mode_l = 2;
    p.amplitude = 1e-3;
    ax_run_result r;
    ds_err err = {0};
    int rc = axisym_dynamics_run(&p, AX_SCENE_FREE_DROP, 32, NULL, &r, &err);
    /* Heun's error (k dt)^2/6 = 4.4e-4 at the automatic step and the mode's
     * own nonlinearity ~1.5e-4 at A = 1e-3 (docs/axisym_bem.md): well inside 1 % */
    check(rc == DS_OK && fabs(r.rate / r.rate_theory - 1) < 0.01 && fabs(r.volume_rel_error) < 1e-12,
          "free_drop_l2_series_within_1pct",
          "32 elements, A = 1e-3, %d Heun steps: fitted rate %.6g against %.6g (%+.2e); volume "
          "error %.1e %s",
          r.steps, r.rate, r.rate_theory, r.rate / r.rate_theory - 1, r.volume_rel_error, err.msg);
}

static void rigid_plane_steps(void)
{
    ds_params p;
    params_defaults(&p);
    ax_drop d;
    ds_err err = {0};
    int rc = ax_drop_init_rigid(&d, &p, 12, 6, 75.0, &err);
    if (rc != DS_OK) {
        check(0, "rigid_plane_steps_descend", "init: %s", err.msg);
        return;
    }
    double dt = ax_drop_auto_dt(&d), E0 = ax_drop_energy(&d, d.x), E = E0, worst_rise = 0;
    double th0 = ax_drop_contact_angle(&d, d.x), dv = 0, zb = 0;
    for (int k = 0; k < 20 && rc == DS_OK; k++) {
        rc = ax_drop_step(&d, dt, &err);
        double En = ax_drop_energy(&d, d.x);
        worst_rise = fmax(worst_rise, En - E);
        E = En;
        dv = fmax(dv, fabs(ax_drop_volume(&d, d.x) / d.V0 - 1));
        for (int i = d.cl; i < d.nn; i++)
            zb = fmax(zb, fabs(d.x[2 * i + 1]));
    }
    double th = ax_drop_contact_angle(&d, d.x);
    check(rc == DS_OK && worst_rise <= 0 && dv < 1e-12 && zb == 0 && th < th0,
          "rigid_plane_steps_descend",
          "75 deg, 12 + 6 elements, 20 steps of %.2e: energy %.8f -> %.8f (largest rise %.1e), "
          "volume error %.1e, base |z| %.1e, contact angle %.3f -> %.3f deg %s",
          dt, E0, E, worst_rise, dv, zb, th0 * 180 / M_PI, th * 180 / M_PI, err.msg);
    ax_drop_free(&d);
}

static void rigid_relax_rate(void)
{
    ds_params p;
    params_defaults(&p);
    p.theta_eq_deg = 75;
    p.t_end = 1.0;
    p.dt = 2.5e-4;
    ax_run_result r;
    ds_err err = {0};
    int rc = axisym_dynamics_run(&p, AX_SCENE_RIGID, 16, NULL, &r, &err);
    /* the 3D coarse model's dt -> 0 limit ~9.7 (docs/axisym_bem.md: the
     * models differ in the contact line's bulk dissipation; no tolerance
     * from theory yet, so this checks only that the rate is measured) */
    check(rc == DS_OK && isfinite(r.rate) && r.rate > 0, "rigid_plane_relax_rate_75",
          "16 + 8 elements, dt 2.5e-4, t = %.2f: relax_rate %.4f (3D coarse dt -> 0: ~9.7), "
          "theta %.4f deg, contact radius %.6f %s",
          r.t_final, r.rate, r.theta_deg, r.contact_radius, err.msg);
}

int main(void)
{
    free_drop_linear_rate();
    free_drop_series_rate();
    rigid_plane_steps();
    if (test_validate())
        rigid_relax_rate();
    return test_summary();
}
