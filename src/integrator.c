/* integrator.c -- one time step of the droplet (include/step.h,
 * droplet_sim_step): velocities (src/step.c), explicit Euler or Heun update,
 * tangential redistribution, the sheet's own step (src/sheet_step.c), the
 * volume target and its projection, the checks of the new state, and the
 * roll-back to the last good state when any of it fails. */
#include "step.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "droplet.h"
#include "remesh.h"
#include "sheet_step.h"
#include "vec3.h"

/* Restore V = V0 by moving the non-base vertices along the volume gradient
 * (Newton on s: V(x + s g) = V0); base vertices stay on the plane. */
static void project_volume(droplet_sim *s)
{
    const mesh *m = &s->drop;
    int nv = m->nv;
    double V0 = s->V0;
    for (int it = 0; it < 3; it++) {
        double V = mesh_volume(m, s->x);
        mesh_volume_gradient(m, s->x, s->work);
        double gg = 0;
        for (int i = 0; i < nv; i++) {
            if (s->substrate != SUBSTRATE_NONE && vtx_is_base(m, i))
                for (int a = 0; a < 3; a++)
                    s->work[3 * i + a] = 0;
            for (int a = 0; a < 3; a++)
                gg += s->work[3 * i + a] * s->work[3 * i + a];
        }
        double step = (V0 - V) / gg;
        for (int k = 0; k < 3 * nv; k++)
            s->x[k] += step * s->work[k];
        if (fabs(V0 - V) < 1e-15 * V0)
            break;
    }
}

/* The polyhedron's target volume follows the sag of the smooth surface
 * (docs/model.md section 7): the smooth volume, polyhedron + sag, is held at
 * 2 pi/3.  The target is moved only in redistribution steps and when the
 * smooth volume has drifted by more than DS_VOLUME_RETARGET_TOL, so that the
 * dynamics steps in between keep descending; re-targeted steps are reported
 * with the redistribution steps, less the work of the moved constraint
 * p0 dV0 (retarget_dV; dF/dV0 = p0 at fixed shape of the multiplier). */
static void retarget_volume(droplet_sim *s)
{
    s->retargeted_last = 0;
    s->retarget_dV = 0;
    if (s->substrate == SUBSTRATE_NONE)
        return;
    /* droplet_volume_smooth's sum, with X (free scratch until the next
     * assembly) for its vertex normals instead of an allocation per step */
    double Vexact = 2 * M_PI / 3, Vp = mesh_volume(&s->drop, s->x);
    double Vs = Vp + droplet_volume_sag(&s->drop, s->x, s->X);
    if (!isfinite(Vs) || (!s->remeshed_last && fabs(Vs - Vexact) <= DS_VOLUME_RETARGET_TOL * Vexact))
        return;
    double V0 = Vp + (Vexact - Vs);
    s->retarget_dV = V0 - s->V0;
    s->V0 = V0;
    s->retargeted_last = 1;
    s->n_retarget++;
}

static int check_state(droplet_sim *s, const double *xold, ds_err *err)
{
    const mesh *m = &s->drop;
    /* the sheet first: a sheet gone wrong takes the base with it */
    for (int k = 0; s->sheet && k < 3 * s->sheet->nv; k++)
        if (!isfinite(s->sheet->x[k]))
            return DS_FAIL(err, DS_ENUMERIC, "non-finite sheet position (vertex %d) at t=%.6g "
                           "(step %ld)", k / 3, s->t, s->steps);
    for (int k = 0; k < 3 * m->nv; k++)
        if (!isfinite(s->x[k]))
            return DS_FAIL(err, DS_ENUMERIC, "non-finite vertex position at t=%.6g (step %ld)",
                           s->t, s->steps);
    for (int t = 0; t < m->nt; t++) {
        const int *v = m->tri + 3 * t;
        double n0[3], n1[3];
        for (int pass = 0; pass < 2; pass++) {
            const double *x = pass ? s->x : xold;
            tri_cross_at(v, x, pass ? n1 : n0);
        }
        if (vdot(n0, n1) <= 0)
            return DS_FAIL(err, DS_ENUMERIC,
                           "triangle %d inverted at t=%.6g (step %ld, dt=%.3g): time step too large "
                           "or mesh tangled",
                           t, s->t, s->steps, s->dt_last);
    }
    return DS_OK;
}

/* What a failed step must put back besides the droplet's positions, so that
 * every output of a failed run (summary, series, droplet and sheet VTU)
 * describes the last good state: the velocities and diagnostics of the last
 * good step and the sheet (positions, strain, energy). */
typedef struct step_good {
    double max_speed, pressure, rcond, dt_last, max_shape_speed;
    double sheet_energy, sheet_strain;
    double V0;
    eq_residual eqr;
    int sheet_iterations, sheet_substeps, remeshed_last, n_remesh, retargeted_last, n_retarget;
} step_good;

static void keep_good(const droplet_sim *s, step_good *g)
{
    *g = (step_good){s->max_speed, s->pressure, s->rcond, s->dt_last, s->max_shape_speed,
                     s->sheet_energy, s->sheet ? s->sheet->strain : 0.0, s->V0, s->eqr,
                     s->sheet_iterations, s->sheet_substeps, s->remeshed_last, s->n_remesh,
                     s->retargeted_last, s->n_retarget};
    memcpy(s->u_good, s->u, sizeof(double) * 3 * (size_t)s->drop.nv);
}

/* Back to the last good state; sheet_moved: the sheet took its step. */
static int roll_back(droplet_sim *s, const step_good *g, int sheet_moved, int rc)
{
    size_t n = 3 * (size_t)s->drop.nv;
    memcpy(s->x, s->xold, sizeof(double) * n);
    memcpy(s->u, s->u_good, sizeof(double) * n);
    s->max_speed = g->max_speed;
    s->pressure = g->pressure;
    s->rcond = g->rcond;
    s->dt_last = g->dt_last;
    s->max_shape_speed = g->max_shape_speed;
    s->sheet_energy = g->sheet_energy;
    s->sheet_iterations = g->sheet_iterations;
    s->sheet_substeps = g->sheet_substeps;
    s->remeshed_last = g->remeshed_last;
    s->n_remesh = g->n_remesh;
    s->V0 = g->V0;
    s->eqr = g->eqr;
    s->retargeted_last = g->retargeted_last;
    s->n_retarget = g->n_retarget;
    if (s->sheet && sheet_moved) {
        memcpy(s->sheet->x, s->xsheet_old, sizeof(double) * 3 * (size_t)s->sheet->nv);
        s->sheet->strain = g->sheet_strain;
    }
    return rc;
}

int droplet_sim_step(droplet_sim *s, double dt, ds_err *err)
{
    const mesh *m = &s->drop;
    int n = 3 * m->nv;
    double *xold = s->xold;
    step_good good;
    keep_good(s, &good);
    memcpy(xold, s->x, sizeof(double) * (size_t)n);
    int rc = droplet_sim_velocities(s, dt, err);
    if (rc == DS_OK && s->heun) {
        /* Heun: predictor x + dt u1, corrector with the mean velocity */
        memcpy(s->u1, s->u, sizeof(double) * (size_t)n);
        for (int k = 0; k < n; k++)
            s->x[k] = xold[k] + dt * s->u1[k];
        rc = droplet_sim_velocities(s, 0.0, err);
        memcpy(s->x, xold, sizeof(double) * (size_t)n);
        for (int k = 0; k < n; k++)
            s->u[k] = 0.5 * (s->u[k] + s->u1[k]);
    }
    if (rc != DS_OK)
        return roll_back(s, &good, 0, rc);
    double t0 = omp_get_wtime();
    s->dt_last = dt;
    for (int k = 0; k < n; k++)
        s->x[k] += dt * s->u[k];
    if (s->substrate == SUBSTRATE_RIGID)
        for (int i = 0; i < m->nv; i++)
            if (vtx_is_base(m, i))
                s->x[3 * i + 2] = 0.0;
    s->remeshed_last = 0;
    if (s->remesh && mesh_min_angle_deg(m, s->x) < s->remesh_angle) {
        remesh_opts ro;
        remesh_defaults(&ro);
        ro.base_planar = s->substrate == SUBSTRATE_RIGID;
        remesh_droplet(m, s->x, &ro, s->X); /* X is free scratch until the next assembly */
        s->remeshed_last = 1;
        s->n_remesh++;
    }
    if (s->sheet) {
        double ts = omp_get_wtime();
        /* the sheet's last good state, whatever part of its step fails */
        memcpy(s->xsheet_old, s->sheet->x, sizeof(double) * 3 * (size_t)s->sheet->nv);
        rc = droplet_sim_sheet_step(s, err);
        s->t_sheet += omp_get_wtime() - ts;
        if (rc != DS_OK)
            return roll_back(s, &good, 1, rc);
    }
    retarget_volume(s);
    project_volume(s);
    s->dt_last = dt;
    rc = check_state(s, xold, err);
    if (rc != DS_OK)
        return roll_back(s, &good, 1, rc);
    s->t += dt;
    s->steps++;
    s->volume = mesh_volume(m, s->x);
    s->energy = droplet_free_energy(m, s->x, s->cos_theta_eq, NULL, NULL) + s->sheet_energy;
    s->t_other += omp_get_wtime() - t0;
    return DS_OK;
}
