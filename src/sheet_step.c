/* sheet_step.c -- the elastic sheet under the droplet (docs/model.md
 * section 8): its set-up with the contact of the wetted base, and after
 * every droplet step one backward-Euler step of the sheet's friction
 * dynamics (or a static relaxation) under the droplet's forces
 * (include/sheet_step.h). */
#include "sheet_step.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "droplet.h"

/* --contact-transfer ring: move the sheet's ring onto the droplet's
 * contact line and the band with it (in the plane: the tension model's
 * reference and current positions alike; heights are kept, the sheet step
 * that follows settles them). */
int sheet_ring_move(droplet_sim *s, ds_err *err)
{
    sheet_sim *sh = s->sheet;
    DS_TRY(sheet_ring_follow(&s->contact.ring, &s->drop, s->x, sh->x, sh->x_ref, err));
    return sheet_reference_moved(sh, err);
}

/* The sheet of the run, its contact with the base (flat at the start: the
 * base is already on it) and the force buffer. */
int droplet_sim_sheet_init(droplet_sim *s, ds_err *err)
{
    s->sheet = calloc(1, sizeof *s->sheet);
    if (!s->sheet)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    int rc = sheet_sim_init(s->sheet, s->p, err);
    if (rc != DS_OK) {
        free(s->sheet);
        s->sheet = NULL;
        return rc;
    }
    DS_TRY(sheet_solver_init(&s->solver, s->sheet, s->p->sheet_solver, err));
    s->fsheet = calloc(3 * (size_t)s->sheet->nv, sizeof(double));
    if (!s->fsheet)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    s->xsheet_old = malloc(sizeof(double) * 3 * (size_t)s->sheet->nv);
    s->sheet_prox = malloc(sizeof(double) * (size_t)s->sheet->nv);
    s->xsheet_sub = malloc(sizeof(double) * 3 * (size_t)s->sheet->nv);
    s->xsheet_inc = calloc(6 * (size_t)s->sheet->nv, sizeof(double));
    s->xsheet_pred = calloc(3 * (size_t)s->sheet->nv, sizeof(double));
    s->sheet_inc_dt[0] = s->sheet_inc_dt[1] = 0.0;
    if (!s->xsheet_old || !s->sheet_prox || !s->xsheet_sub || !s->xsheet_inc || !s->xsheet_pred)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    DS_TRY(sheet_contact_init(&s->contact, &s->drop, err));
    /* transfer radii in local spacings of the sheet and the droplet
     * (docs/model.md section 8) */
    DS_TRY(sheet_contact_set_radii(&s->contact, &s->sheet->m, s->sheet->x, s->p->coupling_radius,
                                   s->p->coupling_across, s->p->coupling_line, err));
    s->contact.quad = !s->p->coupling_linear;
    if (s->p->contact_ring > 0) {
        DS_TRY(sheet_contact_use_ring(&s->contact, &s->sheet->m, err));
        DS_TRY(sheet_ring_move(s, err));
    }
    DS_TRY(sheet_contact_locate(&s->contact, &s->drop, s->x, &s->sheet->m, s->sheet->x, err));
    s->sheet_h = sheet_spacing_at_line(&s->contact, &s->sheet->m);
    return DS_OK;
}

/* The warm start of the sheet's Newton over the next step h: the
 * displacement of a quadratic in time through the last two steps'
 * displacements D1 (over h1, the last) and D0 (over h0), i.e. with the mean
 * velocities v1 = D1/h1, v0 = D0/h0 and a = (v1 - v0) / ((h0 + h1)/2):
 * v1 h + a h (h1 + h)/2; after one step, v1 h.  NULL before any step.
 * Measured on the coarse clamped scene's first 60 steps: 6.1 Newton
 * iterations per step from the last state, 5.4 from the linear
 * extrapolation, 5.0 from this one. */
static const double *sheet_prediction(droplet_sim *s, double h)
{
    const int n3 = 3 * s->sheet->nv;
    const double h1 = s->sheet_inc_dt[0], h0 = s->sheet_inc_dt[1];
    if (!(h1 > 0.0))
        return NULL;
    const double *D1 = s->xsheet_inc, *D0 = s->xsheet_inc + n3;
    for (int k = 0; k < n3; k++) {
        double v1 = D1[k] / h1;
        s->xsheet_pred[k] = v1 * h;
        if (h0 > 0.0)
            s->xsheet_pred[k] += (v1 - D0[k] / h0) / (0.5 * (h0 + h1)) * h * 0.5 * (h1 + h);
    }
    return s->xsheet_pred;
}

/* Move the sheet over the step [t, t + dt] under the droplet's forces
 * s->fsheet (constant over the step), from s->xsheet_old.  Static: relax
 * to equilibrium at the strain of t + dt.  Implicit (default): backward
 * Euler of xi_sh A dx/dt = f_sheet + f_drop; when Newton does not converge
 * within SHEET_SUB_ITER iterations (a slack sheet far from equilibrium),
 * the step is redone in 4, 16, ... sub-steps, each better conditioned by
 * its larger friction term xi_sh A / (dt / n). */
#define SHEET_SUB_ITER 60
#define SHEET_SUB_MAX 256
static int sheet_advance(droplet_sim *s, ds_err *err)
{
    sheet_sim *sh = s->sheet;
    const size_t n3 = 3 * (size_t)sh->nv;
    double t0 = s->t, dt = s->dt_last;
    sheet_relax_opts ro = sheet_relax_opts_default();
    sheet_relax_stats st;
    /* warm start: the predicted displacement (sub-steps: its share) */
    ro.dx_guess = sheet_prediction(s, dt);
    ro.dx_scale = 1.0;
    if (s->p->sheet_static) {
        sheet_set_strain(sh, sheet_strain_at(s->p, t0 + dt));
        DS_TRY(sheet_relax(&s->solver, NULL, s->fsheet, &ro, &st, err));
        s->sheet_iterations = st.iterations;
        s->sheet_substeps = 1;
        return DS_OK;
    }
    ro.max_iter = SHEET_SUB_ITER;
    /* 1e-7 of the force scale for a backward-Euler step (the static default
     * 1e-8 was missed narrowly, |f| 7e-9 after 60 iterations, by the slack
     * sheet of free lateral edges) */
    ro.rtol = 1e-7;
    ro.prox_c = s->sheet_prox;
    ro.prox_x = s->xsheet_sub;
    int rc = DS_OK;
    for (int nsub = 1; nsub <= SHEET_SUB_MAX; nsub *= 4) {
        memcpy(sh->x, s->xsheet_old, sizeof(double) * n3);
        for (int v = 0; v < sh->nv; v++)
            s->sheet_prox[v] = sh->friction[v] * nsub / dt;
        int iters = 0;
        rc = DS_OK;
        for (int j = 1; j <= nsub && rc == DS_OK; j++) {
            memcpy(s->xsheet_sub, sh->x, sizeof(double) * n3);
            sheet_set_strain(sh, sheet_strain_at(s->p, t0 + dt * j / nsub));
            ro.dx_scale = 1.0 / nsub;
            rc = sheet_relax(&s->solver, NULL, s->fsheet, &ro, &st, err);
            iters += st.iterations;
        }
        if (rc == DS_OK) {
            s->sheet_iterations = iters;
            s->sheet_substeps = nsub;
            return DS_OK;
        }
    }
    memcpy(sh->x, s->xsheet_old, sizeof(double) * n3); /* the last good state */
    char why[sizeof err->msg];
    memcpy(why, err->msg, sizeof why);
    return DS_FAIL(err, rc, "sheet step at t=%.6g failed even in %d sub-steps: %s", t0,
                   SHEET_SUB_MAX, why);
}

/* Test hook (tests/sheet_failure.sh): with DS_FAULT_SHEET_NAN_STEP=k in the
 * environment the sheet step of step k puts a NaN into the sheet under the
 * droplet's first base vertex, a failure found only after the sheet moved. */
static void inject_sheet_fault(droplet_sim *s)
{
    const char *v = getenv("DS_FAULT_SHEET_NAN_STEP");
    if (v && atol(v) == s->steps + 1 && s->contact.nbase > 0)
        s->sheet->x[3 * s->sheet->m.tri[3 * s->contact.tri[0]] + 2] = NAN;
}

/* The sheet under the droplet: locate the moved base vertices on the sheet,
 * hand the forces of the wetted interface (capillary forces plus pressure,
 * F_i + p0 grad_i V: at equilibrium exactly the reaction to the contact
 * multipliers) to the sheet through W^T, advance the sheet over the step
 * (sheet_advance) and put the base back on it through W. */
int droplet_sim_sheet_step(droplet_sim *s, ds_err *err)
{
    const mesh *m = &s->drop;
    sheet_sim *sh = s->sheet;
    if (s->contact.use_ring)
        DS_TRY(sheet_ring_move(s, err));
    DS_TRY(sheet_contact_locate(&s->contact, m, s->x, &sh->m, sh->x, err));
    droplet_capillary_force(m, s->x, s->cos_theta_eq, s->F, s->work);
    mesh_volume_gradient(m, s->x, s->work);
    for (int i = 0; i < m->nv; i++)
        for (int a = 0; a < 3; a++)
            s->u1[3 * i + a] =
                vtx_is_base(m, i) ? s->F[3 * i + a] + s->pressure * s->work[3 * i + a] : 0.0;
    sheet_contact_transfer(&s->contact, &sh->m, s->u1, s->fsheet);
    double ramp = (s->t + s->dt_last) / SHEET_LOAD_RAMP;
    if (ramp < 1)
        for (int k = 0; k < 3 * sh->nv; k++)
            s->fsheet[k] *= ramp;
    memcpy(s->xsheet_old, sh->x, sizeof(double) * 3 * (size_t)sh->nv);
    DS_TRY(sheet_advance(s, err));
    const size_t n3 = 3 * (size_t)sh->nv;
    memcpy(s->xsheet_inc + n3, s->xsheet_inc, n3 * sizeof(double));
    for (size_t k = 0; k < n3; k++)
        s->xsheet_inc[k] = sh->x[k] - s->xsheet_old[k];
    s->sheet_inc_dt[1] = s->sheet_inc_dt[0];
    s->sheet_inc_dt[0] = s->dt_last;
    inject_sheet_fault(s);
    sheet_contact_follow(&s->contact, &sh->m, s->xsheet_old, sh->x, s->x);
    sheet_energy_forces(sh, sh->x, s->fsheet, &s->sheet_energy);
    return DS_OK;
}

