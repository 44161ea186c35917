/* test_axisym_dynamics.c -- the axisymmetric droplet's dynamics
 * (src/axisym_drop.c, src/axisym_dynamics.c):
 *   - the free drop's P_2 decay rate as linear response against Lamb's rate
 *     s_2 = (20/19) gamma/(eta a), with its order in the element count;
 *   - the same rate fitted from a time series (Heun steps);
 *   - on the rigid plane, steps that descend in energy, keep the volume and
 *     the base, and move the contact angle toward theta_eq;
 *   - (DS_VALIDATE) the contact-angle relaxation rate relax_rate at 75 and 60
 *     deg against the bound of the contact-line friction alone. */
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

/* The quasi-static spherical cap with the contact-line friction as its only
 * dissipation: 2 pi a M(theta) da/dt = -dE/da = -2 pi a (cos theta - cos theta_eq),
 * theta(a) at the fixed volume 2 pi/3; fitted like the model (3 % .. 30 % of
 * the angle's deviation).  The Stokes flow inside only adds dissipation, so
 * the model's relax_rate must lie below this rate (the linear theory
 * 9 (2 + cos th)(th - sin th cos th)/(2 a) sits below both: the fit window
 * is not yet linear). */
static double cap_theta(double a)
{
    double lo = 1e-6, hi = M_PI - 1e-6, V = 2 * M_PI / 3;
    for (int it = 0; it < 100; it++) {
        double th = 0.5 * (lo + hi), c = cos(th), s = sin(th);
        if (M_PI * a * a * a * (2 - 3 * c + c * c * c) / (3 * s * s * s) > V)
            hi = th;
        else
            lo = th;
    }
    return 0.5 * (lo + hi);
}

static double cap_rate(double a, double ce, double eta_l)
{
    double th = cap_theta(a), s = sin(th);
    return -(cos(th) - ce) * (th - s * cos(th)) / (2 * eta_l * s * s);
}

static double line_only_rate(double theta_eq_deg, double t_end, double eta_l)
{
    int n = (int)(t_end / 1e-4);
    double *t = malloc(sizeof(double) * 2 * n), *o = t + n, ce = cos(theta_eq_deg * M_PI / 180);
    double a = 1, dt = 1e-4, dmax = 0;
    for (int k = 0; k < n; k++) { /* Heun */
        t[k] = k * dt, o[k] = cap_theta(a);
        double k1 = cap_rate(a, ce, eta_l), k2 = cap_rate(a + dt * k1, ce, eta_l);
        a += 0.5 * dt * (k1 + k2);
    }
    int m = 0;
    for (int k = 0; k < n; k++)
        dmax = fmax(dmax, fabs(o[k] - o[n - 1]));
    for (int k = 0; k < n; k++) {
        double d = fabs(o[k] - o[n - 1]);
        if (d > 0.03 * dmax && d < 0.3 * dmax)
            t[m] = t[k], o[m++] = d;
    }
    double r = fit_exponential_rate(m, t, o, NULL);
    free(t);
    return r;
}

static void rigid_relax_rate(double theta_eq, double t_end, double rate_3d)
{
    ds_params p;
    params_defaults(&p);
    p.theta_eq_deg = theta_eq;
    p.t_end = t_end;
    p.dt = 2.5e-4;
    ax_run_result r;
    ds_err err = {0};
    int rc = axisym_dynamics_run(&p, AX_SCENE_RIGID, 16, NULL, &r, &err);
    double bound = line_only_rate(theta_eq, t_end, p.eta * p.log_zeta_ls);
    char name[64];
    snprintf(name, sizeof name, "rigid_plane_relax_rate_%.0f_below_line_only", theta_eq);
    check(rc == DS_OK && r.rate > 0 && r.rate < bound, name,
          "16 + 8 elements, dt 2.5e-4, t = %.2f: relax_rate %.4f; line friction alone %.4f; "
          "3D coarse %.2f (docs/axisym_bem.md section 6); theta %.4f deg %s",
          r.t_final, r.rate, bound, rate_3d, r.theta_deg, err.msg);
}

/* the zigzag of the cap's velocity next to the line: sign changes of the
 * second difference of u_r over the last 8 cap nodes, and the apex speed */
static int zigzag(int mass, double *apex)
{
    ds_params p;
    params_defaults(&p);
    ax_drop d;
    ds_err err = {0};
    if (ax_drop_init_rigid(&d, &p, 16, 8, 75.0, &err) != DS_OK)
        return -1;
    d.mass = mass;
    int n = -1;
    if (ax_drop_velocity(&d, NULL, &err) == DS_OK) {
        n = 0;
        for (int i = d.cl - 8; i < d.cl - 2; i++) {
            double a = d.u[2 * (i + 2)] - 2 * d.u[2 * (i + 1)] + d.u[2 * i];
            double b = d.u[2 * (i + 3)] - 2 * d.u[2 * (i + 2)] + d.u[2 * (i + 1)];
            n += a * b < 0;
        }
        *apex = d.u[1];
    }
    ax_drop_free(&d);
    return n;
}

static void line_mass_lumping(void)
{
    double a0 = NAN, a1 = NAN, a2 = NAN;
    int z0 = zigzag(AX_MASS_CONSISTENT, &a0), z1 = zigzag(AX_MASS_LUMPED, &a1);
    int z2 = zigzag(AX_MASS_LUMPED_LINE, &a2);
    /* the line node's concentrated force rings through the consistent mass */
    check(z2 == 0 && z1 == 0 && z0 > 0 && fabs(a2 / a1 - 1) < 0.01, "plane_line_mass_lumped_no_ringing",
          "hemisphere at 75 deg, 16 + 8 elements: sign changes of u_r's second difference next to "
          "the line: consistent %d, lumped %d, line-lumped (default) %d; apex u_z %.5f, %.5f, %.5f",
          z0, z1, z2, a0, a1, a2);
}

static void bad_input(void)
{
    ds_params p;
    params_defaults(&p);
    ax_run_result r;
    ds_err e1 = {0}, e2 = {0};
    int rc1 = axisym_dynamics_run(&p, 99, 16, NULL, &r, &e1);
    ax_drop d;
    int rc2 = ax_drop_init_free(&d, &p, 2, 2, 0.01, &e2); /* too few elements */
    check(rc1 == DS_EINPUT && rc2 == DS_EINPUT, "axisym_bad_input_refused", "scene 99: %s; 2 elements: %s",
          e1.msg, e2.msg);
    ax_drop_free(&d);
}

int main(void)
{
    bad_input();
    free_drop_linear_rate();
    free_drop_series_rate();
    rigid_plane_steps();
    line_mass_lumping();
    if (test_validate()) {
        rigid_relax_rate(75, 1.0, 9.7);  /* 3D coarse, dt -> 0 */
        rigid_relax_rate(60, 2.0, 6.38); /* 3D coarse, dt 0.002 (results/rigid/rates.csv) */
    }
    return test_summary();
}
