/* test_freedrop.c -- a free drop perturbed by P_l relaxes at the Stokes rate
 * s_l = (gamma/(eta a)) l(l+2)(2l+1)/(2(2l^2+4l+3)) (issue: free-drop decay),
 * with the volume conserved step by step. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "freedrop.h"
#include "params.h"
#include "step.h"
#include "testutil.h"

typedef struct { double rate, err, vol_step, rcond, p_err; int steps; } decay_result;

static int run_decay(const char *path, int l, double A, decay_result *res)
{
    ds_params p;
    params_defaults(&p);
    ds_err err = {0};
    mesh m;
    if (mesh_read_msh(path, MESH_DROPLET, &m, &err) != DS_OK) {
        printf("cannot read %s: %s\n", path, err.msg);
        return -1;
    }
    droplet_sim s;
    if (droplet_sim_init(&s, &p, &m, SUBSTRATE_NONE, &err) != DS_OK)
        return -1;
    /* explicit Heun: second order in time, so the fitted rate measures the
     * BEM, not the integrator (s_l dt ~ 0.03 gives a time error ~ 1e-4) */
    s.implicit = 0;
    s.heun = 1;
    freedrop_perturb(&s.drop, s.x, l, A, 1.0);
    s.V0 = mesh_volume(&s.drop, s.x);
    double s_th = freedrop_rate_theory(l, p.eta, 1.0);
    double dt = droplet_sim_auto_dt(&s);
    int nmax = (int)(2.5 / s_th / dt) + 2;
    double *t = malloc(sizeof(double) * (size_t)nmax), *a = malloc(sizeof(double) * (size_t)nmax);
    int k = 0;
    double vmax_rel = 0;
    double t_fit0 = 0.3 / s_th;
    while (s.t < 2.5 / s_th && k < nmax) {
        double V = mesh_volume(&s.drop, s.x);
        if (droplet_sim_step(&s, dt, &err) != DS_OK) {
            printf("step failed: %s\n", err.msg);
            break;
        }
        double rel = fabs(mesh_volume(&s.drop, s.x) - V) / V;
        if (rel > vmax_rel)
            vmax_rel = rel;
        if (s.t >= t_fit0) {
            t[k] = s.t;
            a[k] = freedrop_amplitude(&s.drop, s.x, l);
            k++;
        }
    }
    res->rate = fit_exponential_rate(k, t, a, NULL);
    res->err = res->rate / s_th - 1.0;
    res->vol_step = vmax_rel;
    res->rcond = s.rcond;
    res->steps = (int)s.steps;
    res->p_err = s.pressure / 2.0 - 1.0; /* Laplace pressure of the unit sphere: 2 gamma/a */
    printf("  %s l=%d: nv=%d steps=%d dt=%.3g  rate=%.5g theory=%.5g  rel.err=%+.4f  "
           "max |dV/V| per step=%.2e  pressure/2-1=%+.2e  rcond=%.2e\n",
           path, l, s.drop.nv, res->steps, dt, res->rate, s_th, res->err, vmax_rel, res->p_err,
           s.rcond);
    free(t);
    free(a);
    droplet_sim_free(&s);
    return 0;
}

int main(void)
{
    const char *meshes[] = {"meshes/sphere_1.msh", "meshes/sphere_2.msh", "meshes/sphere_3.msh"};
    int nlev = test_quick() ? 2 : 3;
    for (int l = 2; l <= 3; l++) {
        decay_result r[3];
        int ok = 1;
        for (int k = 0; k < nlev; k++)
            ok = ok && run_decay(meshes[k], l, 0.01, &r[k]) == 0;
        if (!ok) {
            check(0, "free_drop_decay", "could not run l=%d", l);
            continue;
        }
        char name[64];
        snprintf(name, sizeof name, "free_drop_decay_l%d_finest_within_2pct", l);
        check(fabs(r[nlev - 1].err) < 0.02, name, "rel. error %.4f on the finest sphere",
              r[nlev - 1].err);
        snprintf(name, sizeof name, "free_drop_decay_l%d_error_shrinks", l);
        int shrink = 1;
        for (int k = 1; k < nlev; k++)
            shrink = shrink && fabs(r[k].err) < fabs(r[k - 1].err);
        check(shrink, name, "errors %.4f -> %.4f -> %.4f", r[0].err, r[1].err,
              nlev > 2 ? r[2].err : NAN);
        snprintf(name, sizeof name, "free_drop_volume_l%d_per_step_1e-8", l);
        double vm = 0;
        for (int k = 0; k < nlev; k++)
            vm = fmax(vm, r[k].vol_step);
        check(vm < 1e-8, name, "largest relative volume change in one step %.2e", vm);
    }
    return test_summary();
}
