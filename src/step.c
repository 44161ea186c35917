/* step.c -- time integration of the droplet (paper Eq. dynamic_enhanced). */
#include "step.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "droplet.h"
#include "remesh.h"

/* The sheet of the run, its contact with the base (flat at the start: the
 * base is already on it) and the force buffer. */
static int sheet_setup(droplet_sim *s, ds_err *err)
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
    s->fsheet = calloc(3 * (size_t)s->sheet->nv, sizeof(double));
    if (!s->fsheet)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    s->xsheet_old = malloc(sizeof(double) * 3 * (size_t)s->sheet->nv);
    s->sheet_prox = malloc(sizeof(double) * (size_t)s->sheet->nv);
    s->xsheet_sub = malloc(sizeof(double) * 3 * (size_t)s->sheet->nv);
    if (!s->xsheet_old || !s->sheet_prox || !s->xsheet_sub)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    DS_TRY(sheet_contact_init(&s->contact, &s->drop, err));
    /* transfer radii in local spacings of the sheet and the droplet
     * (docs/model.md section 8) */
    DS_TRY(sheet_contact_set_radii(&s->contact, &s->sheet->m, s->sheet->x, s->p->coupling_radius,
                                   s->p->coupling_line, err));
    DS_TRY(sheet_contact_locate(&s->contact, &s->drop, s->x, &s->sheet->m, s->sheet->x, err));
    s->sheet_h = sheet_spacing_at_line(&s->contact, &s->sheet->m);
    return DS_OK;
}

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
    if (!s->x || !s->X || !s->Y || !s->Cd || !s->D || !s->F || !s->work || !s->u || !s->ghat ||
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
        int rc = sheet_setup(s, err);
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
    s->es.lu_mixed = p->lu_mixed;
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
    capillary_stiffness_free(&s->Lcap);
    if (s->sheet) {
        sheet_sim_free(s->sheet);
        free(s->sheet);
        sheet_contact_free(&s->contact);
    }
    free(s->fsheet);
    free(s->xsheet_old);
    free(s->sheet_prox);
    free(s->xsheet_sub);
    free(s->nbase);
    constraints_free(&s->cons);
    enhanced_system_free(&s->es);
    memset(s, 0, sizeof *s);
}

static double min_edge(const mesh *m, const double *x)
{
    double h = INFINITY;
    for (int e = 0; e < m->ne; e++) {
        const double *a = x + 3 * m->edge[2 * e], *b = x + 3 * m->edge[2 * e + 1];
        double d = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                        (a[2] - b[2]) * (a[2] - b[2]));
        if (d < h)
            h = d;
    }
    return h;
}

double droplet_sim_auto_dt(const droplet_sim *s)
{
    /* Stokes relaxation of a mesh-scale capillary ripple (wavenumber pi/h):
     * rate gamma k / (2 eta), so explicit Euler is stable for
     * dt < 4 eta h / (pi gamma) ~ 1.27 eta h.  gamma = 1 in our units. */
    double c = s->implicit ? DT_IMPLICIT : DT_CAPILLARY;
    return c * s->p->eta * min_edge(&s->drop, s->x);
}

static int is_base(const mesh *m, int i)
{
    return m->vclass[i] == VTX_BASE || m->vclass[i] == VTX_CONTACT;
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
            if (is_base(m, i)) {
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

/* Friction of a droplet on its substrate, per vertex 3x3 blocks D:
 * contact-line friction P_cl^T M P_cl (paper Eq. cl_friction_matrix) on the
 * in-plane normal to the line, and Navier slip P^T Q P (Q_ii = eta/l_s A_i)
 * on the tangential velocity of the wetted base (also along the contact
 * line).  The sheet takes its own step after the droplet's, so G_slip
 * does not enter the solve. */
static void friction_substrate(droplet_sim *s)
{
    const mesh *m = &s->drop;
    const ds_params *p = s->p;
    memset(s->D, 0, sizeof(double) * 9 * (size_t)m->nv);
    mesh_vertex_areas(m, s->x, s->work);
    for (int i = 0; i < m->nv; i++)
        if (m->vclass[i] == VTX_BASE) {
            /* Q (1 - n n^T): the tangential velocity of the wetted base */
            double q = p->eta / p->slip_length * s->work[i];
            const double *nb = s->nbase + 3 * i;
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++)
                    s->D[9 * i + 3 * a + b] = q * ((a == b) - nb[a] * nb[b]);
        }
    contact_line_angles(m, &s->ce, s->x, s->theta_cl);
    contact_line_lengths(m, s->x, s->l_cl);
    contact_line_normals(m, &s->ce, s->x, s->nu_cl);
    for (int k = 0; k < m->ncl; k++) {
        /* the line moves in the constraint plane: nu within it */
        double *nu = s->nu_cl + 3 * k;
        const double *nb = s->nbase + 3 * m->cl[k];
        double d = nu[0] * nb[0] + nu[1] * nb[1] + nu[2] * nb[2];
        double l = 0;
        for (int a = 0; a < 3; a++) {
            nu[a] -= d * nb[a];
            l += nu[a] * nu[a];
        }
        l = 1.0 / sqrt(l);
        for (int a = 0; a < 3; a++)
            nu[a] *= l;
    }
    /* wetted (base) share of the contact-line vertices' dual areas */
    for (int k = 0; k < m->ncl; k++)
        s->work[m->cl[k]] = 0;
    for (int t = 0; t < m->nt; t++)
        if (m->tri_tag[t] == MESH_TAG_BASE) {
            const int *v = m->tri + 3 * t;
            const double *a = s->x + 3 * v[0], *b = s->x + 3 * v[1], *c = s->x + 3 * v[2];
            double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
            double N[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                           e1[0] * e2[1] - e1[1] * e2[0]};
            double a3 = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]) / 6.0;
            for (int q = 0; q < 3; q++)
                if (m->vclass[v[q]] == VTX_CONTACT)
                    s->work[v[q]] += a3;
        }
    for (int k = 0; k < m->ncl; k++) {
        double th = s->theta_cl[k];
        double mk = 2.0 * p->eta * p->log_zeta_ls * s->l_cl[k] * sin(th) * sin(th) /
                    (th - sin(th) * cos(th));
        /* along the line the liquid slips on the substrate like the rest
         * of the wetted base: Navier slip on t = nb x nu (docs/model.md) */
        double q = p->eta / p->slip_length * s->work[m->cl[k]];
        const double *nu = s->nu_cl + 3 * k, *nb = s->nbase + 3 * m->cl[k];
        double t[3] = {nb[1] * nu[2] - nb[2] * nu[1], nb[2] * nu[0] - nb[0] * nu[2],
                       nb[0] * nu[1] - nb[1] * nu[0]};
        double *Dk = s->D + 9 * m->cl[k];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                Dk[3 * a + b] = mk * nu[a] * nu[b] + q * t[a] * t[b];
    }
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
        friction_substrate(s);
    }
    mesh_volume_gradient(m, s->x, s->ghat);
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
        double sp = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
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
        vn = fmax(vn, fabs(v[0] * nn[0] + v[1] * nn[1] + v[2] * nn[2]));
    }
    for (int k = 0; k < m->ncl && s->substrate != SUBSTRATE_NONE; k++) {
        const double *v = s->u + 3 * m->cl[k], *nu = s->nu_cl + 3 * k;
        vn = fmax(vn, fabs(v[0] * nu[0] + v[1] * nu[1] + v[2] * nu[2]));
    }
    s->max_shape_speed = vn;
    return DS_OK;
}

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
            if (s->substrate != SUBSTRATE_NONE && is_base(m, i))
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
 * with the redistribution steps. */
static void retarget_volume(droplet_sim *s)
{
    s->retargeted_last = 0;
    if (s->substrate == SUBSTRATE_NONE)
        return;
    double Vexact = 2 * M_PI / 3, Vs = droplet_volume_smooth(&s->drop, s->x);
    if (!isfinite(Vs) || (!s->remeshed_last && fabs(Vs - Vexact) <= DS_VOLUME_RETARGET_TOL * Vexact))
        return;
    s->V0 = mesh_volume(&s->drop, s->x) + (Vexact - Vs);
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
            const double *a = x + 3 * v[0], *b = x + 3 * v[1], *c = x + 3 * v[2];
            double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
            double *nn = pass ? n1 : n0;
            nn[0] = e1[1] * e2[2] - e1[2] * e2[1];
            nn[1] = e1[2] * e2[0] - e1[0] * e2[2];
            nn[2] = e1[0] * e2[1] - e1[1] * e2[0];
        }
        double dot = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2];
        if (dot <= 0)
            return DS_FAIL(err, DS_ENUMERIC,
                           "triangle %d inverted at t=%.6g (step %ld, dt=%.3g): time step too large "
                           "or mesh tangled",
                           t, s->t, s->steps, s->dt_last);
    }
    return DS_OK;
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
    if (s->p->sheet_static) {
        sheet_set_strain(sh, sheet_strain_at(s->p, t0 + dt));
        DS_TRY(sheet_relax(sh, NULL, s->fsheet, &ro, &st, err));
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
            rc = sheet_relax(sh, NULL, s->fsheet, &ro, &st, err);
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
static int sheet_follow_droplet(droplet_sim *s, ds_err *err)
{
    const mesh *m = &s->drop;
    sheet_sim *sh = s->sheet;
    DS_TRY(sheet_contact_locate(&s->contact, m, s->x, &sh->m, sh->x, err));
    droplet_capillary_force(m, s->x, s->cos_theta_eq, s->F, s->work);
    mesh_volume_gradient(m, s->x, s->work);
    for (int i = 0; i < m->nv; i++)
        for (int a = 0; a < 3; a++)
            s->u1[3 * i + a] =
                is_base(m, i) ? s->F[3 * i + a] + s->pressure * s->work[3 * i + a] : 0.0;
    sheet_contact_transfer(&s->contact, &sh->m, s->u1, s->fsheet);
    double ramp = (s->t + s->dt_last) / SHEET_LOAD_RAMP;
    if (ramp < 1)
        for (int k = 0; k < 3 * sh->nv; k++)
            s->fsheet[k] *= ramp;
    memcpy(s->xsheet_old, sh->x, sizeof(double) * 3 * (size_t)sh->nv);
    DS_TRY(sheet_advance(s, err));
    inject_sheet_fault(s);
    sheet_contact_follow(&s->contact, &sh->m, s->xsheet_old, sh->x, s->x);
    sheet_energy_forces(sh, sh->x, s->fsheet, &s->sheet_energy);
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
    int sheet_iterations, sheet_substeps, remeshed_last, n_remesh, retargeted_last, n_retarget;
} step_good;

static void keep_good(const droplet_sim *s, step_good *g)
{
    *g = (step_good){s->max_speed, s->pressure, s->rcond, s->dt_last, s->max_shape_speed,
                     s->sheet_energy, s->sheet ? s->sheet->strain : 0.0, s->V0,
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
            if (is_base(m, i))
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
        rc = sheet_follow_droplet(s, err);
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
