/* sheet.c -- the elastic sheet: set-up, the protocols' boundary conditions
 * and strain schedule (SPEC section 5), free energy and forces (SPEC section
 * 3), stress, displacement and friction (SPEC sections 4 and 6).  The
 * quasi-static solver (include/sheet_solver.h) is in sheet_relax.c and calls
 * this module, never the other way round.  See include/sheet.h. */
#include "sheet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vec3.h"

/* ---- set-up ---- */

void sheet_sim_free(sheet_sim *s)
{
    if (!s)
        return;
    mesh_free(&s->m);
    free(s->x_ref);
    free(s->x);
    free(s->fixed);
    free(s->friction);
    free(s->side);
    free(s->scratch);
    skalak_tris_free(&s->sk);
    bending_hinges_free(&s->bh);
    memset(s, 0, sizeof *s);
}

/* SIDE_* bits of the boundary vertices, from the bounding box of the
 * boundary loop; tolerance 1e-6 of the sheet's width. */
static void classify_sides(sheet_sim *s)
{
    const mesh *m = &s->m;
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int b = 0; b < m->nbnd; b++)
        for (int d = 0; d < 2; d++) {
            double c = s->x_ref[3 * m->bnd[b] + d];
            lo[d] = c < lo[d] ? c : lo[d];
            hi[d] = c > hi[d] ? c : hi[d];
        }
    double tol = 1e-6 * fmax(hi[0] - lo[0], hi[1] - lo[1]);
    for (int b = 0; b < m->nbnd; b++) {
        int v = m->bnd[b];
        const double *X = s->x_ref + 3 * v;
        int bits = 0;
        bits |= fabs(X[0] - lo[0]) < tol ? SIDE_XMIN : 0;
        bits |= fabs(X[0] - hi[0]) < tol ? SIDE_XMAX : 0;
        bits |= fabs(X[1] - lo[1]) < tol ? SIDE_YMIN : 0;
        bits |= fabs(X[1] - hi[1]) < tol ? SIDE_YMAX : 0;
        s->side[v] = bits;
    }
}

/* Uniaxial stretching needs two straight x-edges of at least two vertices. */
static int check_x_edges(const sheet_sim *s, ds_err *err)
{
    int nmin = 0, nmax = 0;
    for (int v = 0; v < s->nv; v++) {
        nmin += (s->side[v] & SIDE_XMIN) != 0;
        nmax += (s->side[v] & SIDE_XMAX) != 0;
    }
    if (nmin < 2 || nmax < 2)
        return ds_fail(err, DS_EINPUT,
                       "sheet mesh %s: uniaxial stretching needs straight edges at the "
                       "smallest and largest x (found %d and %d vertices)",
                       s->m.path, nmin, nmax);
    return DS_OK;
}

static int set_model(sheet_sim *s, const ds_params *p, ds_err *err)
{
    switch (p->protocol) {
    case PROTO_CLAMPED:
    case PROTO_ISOTROPIC:
    case PROTO_UNIAXIAL:
        s->model = SHEET_MODEL_SKALAK;
        s->kS = params_kS(p);
        s->kA = params_kA(p);
        s->kb = params_kb(p);
        return DS_OK;
    case PROTO_TENSION:
        s->model = SHEET_MODEL_TENSION;
        s->tension = p->tension;
        return DS_OK;
    default:
        return ds_fail(err, DS_EINPUT, "protocol %s has no elastic sheet",
                       params_protocol_name(p->protocol));
    }
}

static int alloc_state(sheet_sim *s)
{
    size_t n3 = (size_t)3 * s->nv;
    s->x_ref = malloc(n3 * sizeof *s->x_ref);
    s->x = malloc(n3 * sizeof *s->x);
    s->fixed = calloc(n3, 1);
    s->friction = malloc((size_t)s->nv * sizeof *s->friction);
    s->side = calloc((size_t)s->nv, sizeof *s->side);
    s->scratch = malloc(n3 * sizeof *s->scratch);
    return s->x_ref && s->x && s->fixed && s->friction && s->side && s->scratch;
}

/* The Skalak triangles also serve the tension model: the Newton matrix uses
 * their reference shape data (sheet_hessian.c). */
static int init_kernels(sheet_sim *s, ds_err *err)
{
    int rc = skalak_tris_init(&s->sk, s->nv, s->nt, s->m.tri, s->x_ref);
    if (rc == 0 && s->model == SHEET_MODEL_SKALAK)
        rc = bending_hinges_init(&s->bh, s->nv, s->nt, s->m.tri);
    if (rc == SHEET_ENOMEM)
        return ds_fail(err, DS_ENUMERIC, "sheet: out of memory");
    if (rc)
        return ds_fail(err, DS_EINPUT, "sheet mesh %s: degenerate or inconsistent triangles",
                       s->m.path);
    return DS_OK;
}

int sheet_sim_init_mesh(sheet_sim *s, const ds_params *p, mesh *m, ds_err *err)
{
    memset(s, 0, sizeof *s);
    s->m = *m;
    memset(m, 0, sizeof *m);
    s->nv = s->m.nv;
    s->nt = s->m.nt;
    s->protocol = p->protocol;
    s->lateral = p->lateral;
    s->grips = p->grips_sliding ? SHEET_GRIPS_SLIDING : SHEET_GRIPS_CLAMPED;
    s->nu_lateral = p->poisson;
    s->xi_sh = p->xi_sh;
    int rc = set_model(s, p, err);
    if (rc == DS_OK && s->m.kind != MESH_SHEET)
        rc = ds_fail(err, DS_EINPUT, "mesh %s is not a sheet mesh", s->m.path);
    if (rc == DS_OK && !alloc_state(s))
        rc = ds_fail(err, DS_ENUMERIC, "sheet: out of memory");
    if (rc == DS_OK) {
        memcpy(s->x_ref, s->m.x0, (size_t)3 * s->nv * sizeof *s->x_ref);
        memcpy(s->x, s->m.x0, (size_t)3 * s->nv * sizeof *s->x);
        classify_sides(s);
        sheet_friction(s, s->x_ref, s->friction);
        if (s->protocol == PROTO_UNIAXIAL)
            rc = check_x_edges(s, err);
    }
    if (rc == DS_OK)
        rc = init_kernels(s, err);
    if (rc != DS_OK) {
        sheet_sim_free(s);
        return rc;
    }
    sheet_set_strain(s, 0.0);
    return DS_OK;
}

int sheet_reference_moved(sheet_sim *s, ds_err *err)
{
    if (skalak_tris_set_reference(&s->sk, s->x_ref))
        return ds_fail(err, DS_ENUMERIC,
                       "sheet: a triangle degenerated when the ring moved its reference");
    sheet_friction(s, s->x_ref, s->friction);
    return DS_OK;
}

int sheet_sim_init(sheet_sim *s, const ds_params *p, ds_err *err)
{
    mesh m = {0};
    memset(s, 0, sizeof *s);
    DS_TRY(mesh_read_msh(p->sheet_mesh, MESH_SHEET, &m, err));
    return sheet_sim_init_mesh(s, p, &m, err);
}

/* ---- protocols ---- */

double sheet_strain_at(const ds_params *p, double t)
{
    if (p->protocol != PROTO_ISOTROPIC && p->protocol != PROTO_UNIAXIAL)
        return 0.0;
    if (t < p->t_relax || p->strain <= 0.0)
        return 0.0;
    double e = p->strain_rate * (t - p->t_relax);
    return e < p->strain ? e : p->strain;
}

double sheet_strain_end(const ds_params *p)
{
    if ((p->protocol != PROTO_ISOTROPIC && p->protocol != PROTO_UNIAXIAL) || p->strain <= 0.0)
        return p->t_relax;
    return p->t_relax + p->strain / p->strain_rate;
}

/* Prescribe component d of vertex v at value c. */
static void prescribe(double *xb, unsigned char *mask, int v, int d, double c)
{
    xb[3 * v + d] = c;
    mask[3 * v + d] = 1;
}

/* The x-edge vertex nearest y = 0 on the given side (sliding grips). */
static int grip_anchor(const sheet_sim *s, int side)
{
    int best = -1;
    for (int v = 0; v < s->nv; v++)
        if ((s->side[v] & side) &&
            (best < 0 || fabs(s->x_ref[3 * v + 1]) < fabs(s->x_ref[3 * best + 1])))
            best = v;
    return best;
}

/* Uniaxial stretch along x (SPEC section 5): the x-edges are grips, the
 * lateral edges follow --lateral. */
static void prescribe_uniaxial(const sheet_sim *s, double e, double *xb, unsigned char *mask)
{
    double ey = s->lateral == LATERAL_CONTROLLED ? -s->nu_lateral * e : 0.0;
    int anchor[2] = {-1, -1};
    if (s->grips == SHEET_GRIPS_SLIDING) {
        anchor[0] = grip_anchor(s, SIDE_XMIN);
        anchor[1] = grip_anchor(s, SIDE_XMAX);
    }
    for (int b = 0; b < s->m.nbnd; b++) {
        int v = s->m.bnd[b];
        const double *X = s->x_ref + 3 * v;
        int on_x = (s->side[v] & (SIDE_XMIN | SIDE_XMAX)) != 0;
        int lateral_held = s->lateral != LATERAL_FREE;
        if (!on_x && !lateral_held)
            continue; /* free lateral edge: traction free */
        prescribe(xb, mask, v, 0, (1.0 + e) * X[0]);
        prescribe(xb, mask, v, 2, X[2]);
        int on_y = (s->side[v] & (SIDE_YMIN | SIDE_YMAX)) != 0;
        int y_held = !on_x || s->grips == SHEET_GRIPS_CLAMPED || v == anchor[0] ||
                     v == anchor[1] || (on_y && lateral_held); /* held corners */
        if (y_held)
            prescribe(xb, mask, v, 1, (1.0 + ey) * X[1]);
    }
}

void sheet_prescribed(const sheet_sim *s, double e, double *xb, unsigned char *mask)
{
    memset(mask, 0, (size_t)3 * s->nv);
    if (s->protocol == PROTO_UNIAXIAL) {
        prescribe_uniaxial(s, e, xb, mask);
        return;
    }
    double stretch = s->protocol == PROTO_ISOTROPIC ? 1.0 + e : 1.0;
    for (int b = 0; b < s->m.nbnd; b++) {
        int v = s->m.bnd[b];
        const double *X = s->x_ref + 3 * v;
        prescribe(xb, mask, v, 0, stretch * X[0]);
        prescribe(xb, mask, v, 1, stretch * X[1]);
        prescribe(xb, mask, v, 2, X[2]);
    }
    if (s->model == SHEET_MODEL_TENSION)
        for (int v = 0; v < s->nv; v++) {
            mask[3 * v] = mask[3 * v + 1] = 1; /* Monge form: heights only */
            xb[3 * v] = s->x_ref[3 * v];
            xb[3 * v + 1] = s->x_ref[3 * v + 1];
        }
}

void sheet_set_strain(sheet_sim *s, double e)
{
    /* xb = s->x keeps the free components and takes the prescribed ones */
    sheet_prescribed(s, e, s->x, s->fixed);
    s->strain = e;
}

/* ---- free energy and forces ---- */

void sheet_energy_forces_all(sheet_sim *s, const double *x, double *f, double *E)
{
    const int n3 = 3 * s->nv;
    if (s->model == SHEET_MODEL_TENSION) {
        /* F_sh = T A, f = -T grad A */
        mesh_area_gradient(&s->m, x, -1, f);
        for (int i = 0; i < n3; i++)
            f[i] *= -s->tension;
        if (E)
            *E = s->tension * mesh_area(&s->m, x, -1);
        return;
    }
    double Ed = 0.0, Eb = 0.0;
    skalak_energy_forces(&s->sk, x, s->kS, s->kA, f, &Ed);
    bending_energy_forces(&s->bh, x, s->kb, s->scratch, &Eb);
    for (int i = 0; i < n3; i++)
        f[i] += s->scratch[i];
    if (E)
        *E = Ed + Eb;
}

void sheet_energy_forces(sheet_sim *s, const double *x, double *f, double *E)
{
    sheet_energy_forces_all(s, x, f, E);
    for (int i = 0; i < 3 * s->nv; i++)
        if (s->fixed[i])
            f[i] = 0.0;
}

/* ---- measurements ---- */

/* Isotropic tension T (1 - n n^T) in the plane of each triangle. */
static void tension_stress(const sheet_sim *s, const double *x, double *T)
{
    for (int t = 0; t < s->nt; t++) {
        const int *v = s->m.tri + 3 * t;
        const double *a = x + 3 * v[0], *b = x + 3 * v[1], *c = x + 3 * v[2];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        double len = vnorm(n);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                T[9 * t + 3 * i + j] = s->tension * ((i == j) - n[i] * n[j] / (len * len));
    }
}

void sheet_stress(const sheet_sim *s, const double *x, double *T)
{
    if (s->model == SHEET_MODEL_TENSION)
        tension_stress(s, x, T);
    else
        skalak_stress(&s->sk, x, s->kS, s->kA, T);
}

void sheet_vertical_displacement(const sheet_sim *s, const double *x, double *dz)
{
    for (int v = 0; v < s->nv; v++)
        dz[v] = x[3 * v + 2] - s->x_ref[3 * v + 2];
}

void sheet_friction(const sheet_sim *s, const double *x, double *xi)
{
    mesh_vertex_areas(&s->m, x, xi);
    for (int v = 0; v < s->nv; v++)
        xi[v] *= s->xi_sh; /* Eq. eq.sheet_friction, per unit area */
}
