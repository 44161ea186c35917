/* test_freedrop.c -- a free drop perturbed by P_l relaxes at the Stokes rate
 * s_l = (gamma/(eta a)) l(l+2)(2l+1)/(2(2l^2+4l+3)) (issue: free-drop decay):
 * the discrete dynamics' linear-response rate on three sphere meshes, error
 * shrinking under refinement and within 2 % on the finest; and the volume
 * conserved step by step over a short run. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "freedrop_rate.h"
#include "params.h"
#include "step.h"
#include "testutil.h"

static int load(const char *path, ds_params *p, droplet_sim *s, int l, double A)
{
    ds_err err = {0};
    mesh m;
    if (mesh_read_msh(path, MESH_DROPLET, &m, &err) != DS_OK ||
        droplet_sim_init(s, p, &m, SUBSTRATE_NONE, &err) != DS_OK) {
        printf("cannot load %s: %s\n", path, err.msg);
        return -1;
    }
    s->implicit = 0;
    s->heun = 1;
    freedrop_perturb(&s->drop, s->x, l, A, 1.0);
    s->V0 = mesh_volume(&s->drop, s->x);
    return 0;
}

static int linear_rate(const char *path, int l, double *rel)
{
    ds_params p;
    params_defaults(&p);
    droplet_sim s;
    if (load(path, &p, &s, l, 0.01))
        return -1;
    ds_err err = {0};
    double rate;
    int rc = freedrop_linear_rate(&s, s.drop.x0, l, &rate, &err);
    double th = freedrop_rate_theory(l, p.eta, 1.0);
    *rel = rate / th - 1.0;
    printf("  %-20s nv=%4d l=%d  rate %.5g  theory %.5g  rel.err %+.4f  pressure %.5f (2/a = 2) "
           "rcond %.2e\n",
           path, s.drop.nv, l, rate, th, *rel, s.pressure, s.rcond);
    droplet_sim_free(&s);
    return rc == DS_OK ? 0 : -1;
}

int main(void)
{
    const char *meshes[] = {"meshes/sphere_1.msh", "meshes/sphere_2.msh", "meshes/sphere_3.msh"};
    int nlev = test_quick() ? 2 : 3;
    for (int l = 2; l <= 3; l++) {
        double e[3] = {NAN, NAN, NAN};
        int ok = 1;
        for (int k = 0; k < nlev; k++)
            ok = ok && linear_rate(meshes[k], l, &e[k]) == 0;
        char name[64];
        snprintf(name, sizeof name, "free_drop_decay_l%d_error_shrinks", l);
        int shrink = ok;
        for (int k = 1; k < nlev; k++)
            shrink = shrink && fabs(e[k]) < fabs(e[k - 1]);
        double order = log(fabs(e[nlev - 2] / e[nlev - 1])) / log(2.0);
        check(shrink, name, "rel. errors %+.4f -> %+.4f -> %+.4f (order %.2f in h)", e[0], e[1],
              e[2], order);
        if (nlev == 3) {
            snprintf(name, sizeof name, "free_drop_decay_l%d_finest_within_2pct", l);
            check(ok && fabs(e[2]) < 0.02, name, "rel. error %+.4f on sphere_3", e[2]);
        }
    }
    /* volume: 20 Heun steps of the l = 2 drop on sphere_2 */
    ds_params p;
    params_defaults(&p);
    droplet_sim s;
    if (load(meshes[1], &p, &s, 2, 0.05) == 0) {
        double dt = droplet_sim_auto_dt(&s), vmax = 0;
        ds_err err = {0};
        int rc = DS_OK;
        for (int k = 0; k < 20 && rc == DS_OK; k++) {
            double V = mesh_volume(&s.drop, s.x);
            rc = droplet_sim_step(&s, dt, &err);
            vmax = fmax(vmax, fabs(mesh_volume(&s.drop, s.x) - V) / V);
        }
        check(rc == DS_OK && vmax < 1e-8, "free_drop_volume_per_step_1e-8",
              "largest relative volume change in one of 20 steps %.2e (dt %.3g)", vmax, dt);
        droplet_sim_free(&s);
    }
    return test_summary();
}
