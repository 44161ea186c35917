/* step.c -- the droplet simulation's state (set-up, free) and the velocities
 * of paper Eq. (dynamic_enhanced) at the current state: assembly of X, Y,
 * jump coefficients, capillary force, friction (src/friction.c), constraints,
 * and the solve of the enhanced system (src/system.c).  The time step that
 * moves the state is in src/integrator.c, the sheet's own step in
 * src/sheet_step.c. */
#include "step.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "droplet.h"
#include "friction.h"
#include "sheet_step.h"
#include "vec3.h"

int droplet_sim_init(droplet_sim *s, const ds_params *p, mesh *m, int substrate, ds_err *err)
{
    memset(s, 0, sizeof *s);
    s->p = p;
    s->drop = *m;
    memset(m, 0, sizeof *m);
    s->substrate = substrate;
    s->cos_theta_eq = cos(p->theta_eq_deg * M_PI / 180.0);
    int nv = s->drop.nv;
    size_t n = 3 * (size_t)nv;
    s->x = malloc(sizeof(double) * n);
    s->X = malloc(sizeof(double) * n * n);
    s->Y = malloc(sizeof(double) * n * n);
    s->Cd = malloc(sizeof(double) * 9 * (size_t)nv);
    s->D = calloc(9 * (size_t)nv, sizeof(double));
    s->F = malloc(sizeof(double) * n);
    s->work = malloc(sizeof(double) * n);
    s->u = calloc(n, sizeof(double));
    s->ghat = malloc(sizeof(double) * n);
    s->lambda = malloc(sizeof(double) * (n + 8));
    s->R = malloc(sizeof(double) * 6 * n);
    s->xold = malloc(sizeof(double) * n);
    s->u1 = malloc(sizeof(double) * n);
    s->u_good = calloc(n, sizeof(double));
    s->eq_work = malloc(sizeof(double) * 4 * (size_t)nv);
    if (!s->eq_work || !s->x || !s->X || !s->Y || !s->Cd || !s->D || !s->F || !s->work || !s->u || !s->ghat ||
        !s->lambda || !s->R || !s->xold || !s->u1 || !s->u_good) {
        droplet_sim_free(s);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory for a droplet of %d vertices", nv);
    }
    memcpy(s->x, s->drop.x0, sizeof(double) * n);
    if (s->drop.ncl > 0) {
        int rc = contact_line_edges_init(&s->drop, &s->ce, err);
        s->theta_cl = malloc(sizeof(double) * 5 * (size_t)s->drop.ncl);
        if (rc != DS_OK || !s->theta_cl) {
            droplet_sim_free(s);
            return rc != DS_OK ? rc : DS_FAIL(err, DS_ENUMERIC, "out of memory");
        }
        s->l_cl = s->theta_cl + s->drop.ncl;
        s->nu_cl = s->l_cl + s->drop.ncl;
    }
    s->V0 = mesh_volume(&s->drop, s->x);
    if (substrate != SUBSTRATE_NONE) {
        /* SPEC: V0 = 2 pi/3 exactly, for the smooth surface through the
         * vertices (the polyhedron is 1.4 % short on the coarse droplet;
         * docs/model.md section 7): scale about the origin, the base stays
         * on z = 0 */
        double sc = cbrt(2 * M_PI / 3 / droplet_volume_smooth(&s->drop, s->x));
        for (size_t k = 0; k < n; k++)
            s->x[k] *= sc;
        /* the polyhedron's target: fixed, so that the dynamics steps keep
         * descending (a target moving with the sag raised F0 by ~1e-6 per
         * step); the smooth volume then drifts with the sag,
         * volume_smooth_rel_error in summary.json */
        s->V0 = mesh_volume(&s->drop, s->x);
    }
    s->implicit = 1;
    s->remesh = substrate != SUBSTRATE_NONE;
    /* redistribute when the worst triangle has lost 30 % of its smallest angle */
    s->remesh_angle = 0.7 * mesh_min_angle_deg(&s->drop, s->x);
    s->nbase = calloc(n, sizeof(double));
    if (!s->nbase) {
        droplet_sim_free(s);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    if (substrate == SUBSTRATE_SHEET) {
        int rc = droplet_sim_sheet_init(s, err);
        if (rc != DS_OK) {
            droplet_sim_free(s);
            return rc;
        }
    }
    if (capillary_stiffness_init(&s->Lcap, &s->drop)) {
        droplet_sim_free(s);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    constraints_init(&s->cons);
    enhanced_system_init(&s->es);
    s->es.reuse = !p->factor_fresh;
    s->es.lu_mode = p->lu_mode;
    stokes_quad_defaults(&s->qo);
    return DS_OK;
}

void droplet_sim_free(droplet_sim *s)
{
    if (s->theta_cl)
        contact_line_edges_free(&s->ce);
    free(s->theta_cl);
    mesh_free(&s->drop);
    free(s->x);
    free(s->X);
    free(s->Y);
    free(s->Cd);
    free(s->D);
    free(s->F);
    free(s->work);
    free(s->u);
    free(s->ghat);
    free(s->lambda);
    free(s->R);
    free(s->xold);
    free(s->u1);
    free(s->u_good);
    free(s->eq_work);
    capillary_stiffness_free(&s->Lcap);
    sheet_solver_free(&s->solver);
    if (s->sheet) {
        sheet_sim_free(s->sheet);
        free(s->sheet);
        sheet_contact_free(&s->contact);
    }
    free(s->fsheet);
    free(s->xsheet_old);
    free(s->sheet_prox);
    free(s->xsheet_sub);
    free(s->xsheet_inc);
    free(s->xsheet_pred);
    free(s->nbase);
    constraints_free(&s->cons);
    enhanced_system_free(&s->es);
    memset(s, 0, sizeof *s);
}

double droplet_sim_auto_dt(const droplet_sim *s)
{
    /* Stokes relaxation of a mesh-scale capillary ripple (wavenumber pi/h):
     * rate gamma k / (2 eta), so explicit Euler is stable for
     * dt < 4 eta h / (pi gamma) ~ 1.27 eta h.  gamma = 1 in our units. */
    double c = s->implicit ? DT_IMPLICIT : DT_CAPILLARY;
    return c * s->p->eta * mesh_min_edge(&s->drop, s->x);
}

/* Constraints of this substrate: volume (multiplier = pressure p0), base on
 * the plane (one multiplier per base vertex), or the six rigid motions of a
 * free drop that no force resists. */
static int build_constraints(droplet_sim *s, ds_err *err)
{
    const mesh *m = &s->drop;
    int nv = m->nv, n = 3 * nv;
    constraints *c = &s->cons;
    constraints_clear(c);
    /* s->ghat holds grad V here (normalised after the constraints are built) */
    int fail = constraints_begin(c, 0.0) < 0;
    for (int k = 0; k < n && !fail; k++)
        fail = constraints_push(c, k, s->ghat[k]);
    if (s->substrate != SUBSTRATE_NONE) {
        /* the base stays on the substrate: no velocity along its normal
         * (the sheet takes its own step after the droplet's, docs/model.md) */
        for (int i = 0; i < nv && !fail; i++)
            if (vtx_is_base(m, i)) {
                fail = constraints_begin(c, 0.0) < 0;
                for (int a = 0; a < 3 && !fail; a++)
                    if (s->nbase[3 * i + a] != 0)
                        fail = constraints_push(c, 3 * i + a, s->nbase[3 * i + a]);
            }
    } else {
        droplet_rigid_modes(nv, s->x, s->R);
        for (int k = 0; k < 6 && !fail; k++) {
            fail = constraints_begin(c, 0.0) < 0;
            for (int j = 0; j < n && !fail; j++)
                if (s->R[k * n + j] != 0)
                    fail = constraints_push(c, j, s->R[k * n + j]);
        }
    }
    if (fail)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory building constraints");
    return DS_OK;
}

/* The paper's jump coefficients: c_i = 1/2 on smooth parts, theta_i/2pi on
 * the contact line (isotropic). */
static void jump_coefficients_geometric(droplet_sim *s)
{
    const mesh *m = &s->drop;
    memset(s->Cd, 0, sizeof(double) * 9 * (size_t)m->nv);
    for (int i = 0; i < m->nv; i++)
        s->Cd[9 * i] = s->Cd[9 * i + 4] = s->Cd[9 * i + 8] = 0.5;
    if (m->ncl > 0) {
        contact_line_angles(m, &s->ce, s->x, s->theta_cl);
        for (int k = 0; k < m->ncl; k++) {
            double c = s->theta_cl[k] / (2 * M_PI);
            double *C = s->Cd + 9 * m->cl[k];
            C[0] = C[4] = C[8] = c;
        }
    }
}

int droplet_sim_velocities(droplet_sim *s, double dt, ds_err *err)
{
    const mesh *m = &s->drop;
    int nv = m->nv, n = 3 * nv;
    double t0 = omp_get_wtime();
    long long nev = 0;
    if (stokes_assemble(nv, s->x, m->nt, m->tri, s->p->eta, &s->qo, s->X, s->Y, &nev))
        return DS_FAIL(err, DS_ENUMERIC, "out of memory in the Stokes assembly");
    s->n_eval += nev;
    double t1 = omp_get_wtime();
    s->t_assembly += t1 - t0;

    jump_coefficients_from_identity(nv, s->Y, s->Cd);
    if (s->jump_geometric)
        jump_coefficients_geometric(s);
    droplet_capillary_force(m, s->x, s->cos_theta_eq, s->F, s->work);
    if (s->substrate != SUBSTRATE_NONE) {
        base_vertex_normals(m, s->x, s->nbase);
        if (s->sheet) {
            /* the base vertices may not move off the (interpolated) sheet */
            DS_TRY(sheet_contact_locate(&s->contact, m, s->x, &s->sheet->m, s->sheet->x, err));
            sheet_contact_normals(&s->contact, &s->sheet->m, s->sheet->x, s->nbase);
        }
        friction_substrate(m, s->x, s->nbase, s->p, &s->ce, s->theta_cl, s->l_cl, s->nu_cl,
                           s->work, s->D);
    }
    mesh_volume_gradient(m, s->x, s->ghat);
    if (s->substrate != SUBSTRATE_NONE)
        equilibrium_residual(m, s->x, s->F, s->ghat, s->nu_cl, s->l_cl, s->eq_work, &s->eqr);
    DS_TRY(build_constraints(s, err));
    /* deflation direction: the volume gradient (first constraint), unit */
    double g2 = 0;
    for (int k = 0; k < n; k++)
        g2 += s->ghat[k] * s->ghat[k];
    g2 = 1.0 / sqrt(g2);
    double beta = 0;
    for (int k = 0; k < n; k++) {
        s->ghat[k] *= g2;
        beta += s->X[(size_t)k * n + k];
    }
    beta /= n;
    vertex_csr L = {nv, s->Lcap.start, s->Lcap.col, s->Lcap.val, dt};
    int use_L = s->implicit && dt > 0;
    if (use_L)
        capillary_stiffness_eval(&s->Lcap, m, s->x, MESH_TAG_CAP);
    DS_TRY(enhanced_system_assemble(&s->es, nv, s->X, s->Y, s->Cd,
                                    s->substrate == SUBSTRATE_NONE ? NULL : s->D,
                                    use_L ? &L : NULL, beta, s->ghat, s->F, &s->cons, err));
    DS_TRY(enhanced_system_solve(&s->es, s->u, s->lambda, err));
    s->t_factor += s->es.t_factor;
    s->t_other += omp_get_wtime() - t1 - s->es.t_factor;
    /* the multiplier enters as G0 u = F - lambda grad V: pressure p0 = -lambda */
    s->pressure = -s->lambda[0];
    s->rcond = s->es.rcond;
    double vmax = 0;
    for (int i = 0; i < nv; i++) {
        const double *v = s->u + 3 * i;
        double sp = vnorm(v);
        if (sp > vmax)
            vmax = sp;
    }
    s->max_speed = vmax;
    /* shape changes only through the normal velocity; tangential vertex
     * motion (parasitic BEM currents, redistribution) changes nothing */
    mesh_vertex_normals(m, s->x, s->work);
    double vn = 0;
    for (int i = 0; i < nv; i++) {
        const double *v = s->u + 3 * i, *nn = s->work + 3 * i;
        vn = fmax(vn, fabs(vdot(v, nn)));
    }
    for (int k = 0; k < m->ncl && s->substrate != SUBSTRATE_NONE; k++) {
        const double *v = s->u + 3 * m->cl[k], *nu = s->nu_cl + 3 * k;
        vn = fmax(vn, fabs(vdot(v, nu)));
    }
    s->max_shape_speed = vn;
    return DS_OK;
}

