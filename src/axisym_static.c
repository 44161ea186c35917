/* axisym_static.c -- the unknowns of each axisymmetric scene, its energy
 * F and constraints c_i (volume V = V0, the contact line on the substrate,
 * the sheet's continuity at the line, the rim, the cap's centroid gauge),
 * the initial state, and the way to the equilibrium: continuation and the
 * coarse start around ax_newton (src/axisym_newton.c); include/axisym.h,
 * docs/axisym.md "Energy and constraints", "Newton and the certificate". */
#include "axisym.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* Gauss points per segment: twice the nodes (no aliasing of the quadratic
 * parts of the integrands), at most the rule table's 64. */
static int gauss_points(int n)
{
    return 2 * n < 64 ? 2 * n : 64;
}

void ax_scene_defaults(ax_scene *sc)
{
    memset(sc, 0, sizeof *sc);
    sc->kind = AX_RIGID;
    sc->theta_eq = M_PI / 2;
    sc->V0 = 2.0 * M_PI / 3.0;
    sc->tension = 2.0;
    sc->R = 2.0;
    sc->n_cap = AX_N_CAP;
    sc->n_in = AX_N_IN;
    sc->n_out = AX_N_OUT;
}

void ax_model_free(ax_model *M)
{
    ax_basis_free(&M->cap);
    ax_basis_free(&M->in);
    ax_basis_free(&M->out);
    free(M->x);
    free(M->lambda);
    memset(M, 0, sizeof *M);
}

/* ---- building the functionals ---- */

static void refs(ax_term *t, int k, const ax_ref *r)
{
    t->k = k;
    for (int i = 0; i < k; i++)
        t->ref[i] = r[i];
}

static ax_functional *new_constraint(ax_model *M, const char *name)
{
    ax_functional *F = &M->cons[M->m];
    memset(F, 0, sizeof *F);
    M->cons_name[M->m++] = name;
    return F;
}

/* lhs - rhs = 0 for two locals (continuity and gauge), a third with -1 if given. */
static void linear_constraint(ax_model *M, const char *name, ax_ref a, ax_ref b, const ax_ref *c,
                              double target)
{
    ax_term *t = ax_add_point(new_constraint(M, name), ax_pt_linear, 1.0);
    ax_ref r[3] = {a, b, c ? *c : b};
    refs(t, c ? 3 : 2, r);
    t->par[0] = 1.0;
    t->par[1] = -1.0;
    t->par[2] = c ? -1.0 : 0.0;
    t->par[AX_PMAX - 1] = -target;
}

static void cap_terms(ax_model *M)
{
    const ax_basis *b = &M->cap;
    ax_ref r[3] = {ax_ref_field(b, M->o_rho, 0), ax_ref_field(b, M->o_rho, 1),
                   ax_ref_scalar(M->o_ac)};
    refs(ax_add_integral(&M->energy, b, ax_cap_area, 1.0), 3, r);
    refs(ax_add_integral(&M->volume, b, ax_cap_volume, 1.0), 3, r);
}

/* The contact line at (r_line, z_line) of the substrate; NULL refs: the plane z = 0. */
static void contact_line(ax_model *M, const ax_ref *r_line, const ax_ref *z_line)
{
    ax_ref rho1 = ax_ref_end(&M->cap, M->o_rho, 1, 0), ac = ax_ref_scalar(M->o_ac),
           z0 = ax_ref_scalar(M->o_z0);
    if (r_line) {
        ax_ref r[3] = {rho1, ac, *r_line};
        refs(ax_add_point(new_constraint(M, "contact line radius"), ax_pt_cl_r, 1.0), 3, r);
    }
    ax_ref rz[4] = {rho1, ac, z0, z_line ? *z_line : z0};
    ax_term *t = ax_add_point(new_constraint(M, "contact line height"), ax_pt_cl_z, 1.0);
    refs(t, 4, rz);
    t->par[0] = z_line ? 1.0 : 0.0;
}

/* The cap's centre (0, z0) at the droplet's centroid, int (z - z0) dV = 0:
 * inside any convex droplet, and an integral, which the energy controls
 * (a gauge on the value at the axis, the top's node, was not: at some
 * degrees Newton found a discrete stationary state with a needle on the
 * axis between the node and the first Gauss point).  base: the sheet's
 * Q (tension) or P, Q (Skalak) offsets, or -1 for the plane (no part). */
static void centroid_gauge(ax_model *M)
{
    ax_functional *F = new_constraint(M, "centroid gauge");
    const ax_basis *b = &M->cap, *bi = &M->in;
    ax_ref r[3] = {ax_ref_field(b, M->o_rho, 0), ax_ref_field(b, M->o_rho, 1),
                   ax_ref_scalar(M->o_ac)};
    refs(ax_add_integral(F, b, ax_cap_moment, 1.0), 3, r);
    ax_ref z0 = ax_ref_scalar(M->o_z0);
    if (M->sc.kind == AX_TENSION) {
        ax_ref q[4] = {ax_ref_field(bi, M->o_in1, 1), ax_ref_scalar(M->o_a),
                       ax_ref_field(bi, M->o_in1, 0), z0};
        refs(ax_add_integral(F, bi, ax_graph_in_moment, 1.0), 4, q);
    } else if (M->sc.kind == AX_SKALAK) {
        ax_ref q[4] = {ax_ref_field(bi, M->o_in1, 0), ax_ref_field(bi, M->o_in2, 1),
                       ax_ref_field(bi, M->o_in2, 0), z0};
        refs(ax_add_integral(F, bi, ax_sk_in_moment, 1.0), 4, q);
    }
}

static void rigid_scene(ax_model *M)
{
    ax_ref r[2] = {ax_ref_end(&M->cap, M->o_rho, 1, 0), ax_ref_scalar(M->o_ac)};
    M->wet = ax_add_point(&M->energy, ax_pt_disc_area, -cos(M->sc.theta_eq));
    refs(M->wet, 2, r);
    contact_line(M, NULL, NULL);
    centroid_gauge(M);
}

static void tension_scene(ax_model *M)
{
    const ax_scene *sc = &M->sc;
    const ax_basis *bi = &M->in, *bo = &M->out;
    ax_ref a = ax_ref_scalar(M->o_a);
    ax_ref ri[2] = {ax_ref_field(bi, M->o_in1, 1), a};
    M->wet = ax_add_integral(&M->energy, bi, ax_graph_in_area, sc->tension - cos(sc->theta_eq));
    M->wet_base = sc->tension;
    refs(M->wet, 2, ri);
    refs(ax_add_integral(&M->volume, bi, ax_graph_in_volume, 1.0), 2, ri);
    ax_ref ro[2] = {ax_ref_field(bo, M->o_out1, 1), a};
    ax_term *t = ax_add_integral(&M->energy, bo, ax_graph_out_area, sc->tension);
    refs(t, 2, ro);
    t->par[0] = sc->R;
    ax_ref q1 = ax_ref_end(bi, M->o_in1, 1, 0);
    contact_line(M, &a, &q1);
    linear_constraint(M, "sheet continuity z", q1, ax_ref_end(bo, M->o_out1, 0, 0), NULL, 0.0);
    ax_ref z_rim = ax_ref_end(bo, M->o_out1, 1, 0);
    linear_constraint(M, "rim z", z_rim, z_rim, NULL, 0.0); /* 1 - 1 = 0: replaced below */
    M->cons[M->m - 1].term[0].par[1] = 0.0;
    centroid_gauge(M);
}

static void skalak_scene(ax_model *M)
{
    const ax_scene *sc = &M->sc;
    const ax_basis *bi = &M->in, *bo = &M->out;
    double par[AX_PMAX] = {sc->kS, sc->kA, sc->kb, 8.0 / 3.0, sc->R, 0.0};
    ax_ref rc = ax_ref_scalar(M->o_a);
    ax_ref ri[6] = {ax_ref_field(bi, M->o_in1, 0), ax_ref_field(bi, M->o_in1, 1),
                    ax_ref_field(bi, M->o_in1, 2), ax_ref_field(bi, M->o_in2, 1),
                    ax_ref_field(bi, M->o_in2, 2), rc};
    ax_ref ro[6] = {ax_ref_field(bo, M->o_out1, 0), ax_ref_field(bo, M->o_out1, 1),
                    ax_ref_field(bo, M->o_out1, 2), ax_ref_field(bo, M->o_out2, 1),
                    ax_ref_field(bo, M->o_out2, 2), rc};
    ax_term *t[4] = {ax_add_integral(&M->energy, bi, ax_sk_in_energy, 1.0),
                     ax_add_integral(&M->energy, bi, ax_sk_in_area, -cos(sc->theta_eq)),
                     ax_add_integral(&M->energy, bo, ax_sk_out_energy, 1.0),
                     ax_add_integral(&M->volume, bi, ax_sk_in_volume, 1.0)};
    for (int i = 0; i < 4; i++) {
        refs(t[i], 6, i == 2 ? ro : ri);
        memcpy(t[i]->par, par, sizeof par);
    }
    M->wet = t[1];
    ax_ref p1 = ax_ref_end(bi, M->o_in1, 1, 0), q1 = ax_ref_end(bi, M->o_in2, 1, 0);
    contact_line(M, &p1, &q1);
    linear_constraint(M, "sheet continuity r", p1, ax_ref_end(bo, M->o_out1, 0, 0), NULL, 0.0);
    linear_constraint(M, "sheet continuity z", q1, ax_ref_end(bo, M->o_out2, 0, 0), NULL, 0.0);
    ax_ref r_rim = ax_ref_end(bo, M->o_out1, 1, 0), z_rim = ax_ref_end(bo, M->o_out2, 1, 0);
    linear_constraint(M, "rim r", r_rim, r_rim, NULL, sc->R * (1.0 + sc->strain));
    M->rim = &M->cons[M->m - 1].term[0];
    M->rim->par[1] = 0.0;
    linear_constraint(M, "rim z", z_rim, z_rim, NULL, 0.0);
    M->cons[M->m - 1].term[0].par[1] = 0.0;
    centroid_gauge(M);
    if (sc->kb > 0.0) {
        ax_ref r[5] = {p1, ax_ref_end(bi, M->o_in1, 1, 1), ax_ref_end(bi, M->o_in2, 1, 1),
                       ax_ref_end(bo, M->o_out1, 0, 1), ax_ref_end(bo, M->o_out2, 0, 1)};
        refs(ax_add_point(new_constraint(M, "sheet tangent at the line"), ax_pt_tangent, 1.0), 5,
             r);
    }
}

/* ---- the initial state: a hemisphere of contact radius 1 ---- */

static void initial_state(ax_model *M, double strain)
{
    const ax_scene *sc = &M->sc;
    double z0 = 0.375, ac = atan2(1.0, -z0); /* the hemisphere's centroid */
    memset(M->x, 0, sizeof(double) * M->n);
    M->x[M->o_z0] = z0;
    M->x[M->o_ac] = ac;
    for (int j = 0; j < M->cap.n; j++) {
        double al = ac * sqrt(M->cap.node[j]);
        M->x[M->o_rho + j] = -z0 * cos(al) + sqrt(1.0 - z0 * z0 * sin(al) * sin(al));
    }
    if (sc->kind == AX_TENSION) {
        M->x[M->o_a] = 1.0; /* heights zero */
    } else if (sc->kind == AX_SKALAK) {
        double s = 1.0 + strain, rc = 1.0 / s;
        M->x[M->o_a] = rc;
        for (int j = 0; j < M->in.n; j++)
            M->x[M->o_in1 + j] = s * rc;
        for (int j = 0; j < M->out.n; j++)
            M->x[M->o_out1 + j] = s * (rc + (sc->R - rc) * M->out.node[j]);
    }
}

int ax_model_init(ax_model *M, const ax_scene *sc, ds_err *err)
{
    memset(M, 0, sizeof *M);
    M->sc = *sc;
    int rc = ax_basis_init(&M->cap, sc->n_cap + 1, gauss_points(sc->n_cap + 1), err);
    if (rc == DS_OK && sc->kind != AX_RIGID)
        rc = ax_basis_init(&M->in, sc->n_in + 1, gauss_points(sc->n_in + 1), err);
    if (rc == DS_OK && sc->kind != AX_RIGID)
        rc = ax_basis_init(&M->out, sc->n_out + 1, gauss_points(sc->n_out + 1), err);
    if (rc != DS_OK) {
        ax_model_free(M);
        return rc;
    }
    int n = 0;
    M->o_rho = n;
    n += M->cap.n;
    M->o_ac = n++;
    M->o_z0 = n++;
    M->o_a = M->o_in1 = M->o_in2 = M->o_out1 = M->o_out2 = -1;
    if (sc->kind != AX_RIGID) {
        M->o_a = n++;
        M->o_in1 = n;
        n += M->in.n;
        if (sc->kind == AX_SKALAK) {
            M->o_in2 = n;
            n += M->in.n;
        }
        M->o_out1 = n;
        n += M->out.n;
        if (sc->kind == AX_SKALAK) {
            M->o_out2 = n;
            n += M->out.n;
        }
    }
    M->n = n;
    new_constraint(M, "volume"); /* cons[0]: the volume functional itself */
    cap_terms(M);
    if (sc->kind == AX_RIGID)
        rigid_scene(M);
    else if (sc->kind == AX_TENSION)
        tension_scene(M);
    else
        skalak_scene(M);
    M->cons[0] = M->volume;
    M->x = calloc((size_t)n, sizeof(double));
    M->lambda = calloc(AX_CMAX, sizeof(double));
    if (!M->x || !M->lambda) {
        ax_model_free(M);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    initial_state(M, sc->strain);
    return DS_OK;
}

double ax_energy(const ax_model *M)
{
    return ax_functional_eval(&M->energy, M->x, M->n, NULL, NULL, 0.0);
}

double ax_volume(const ax_model *M)
{
    return ax_functional_eval(&M->volume, M->x, M->n, NULL, NULL, 0.0);
}

/* ---- meridian points ---- */

void ax_cap_point(const ax_model *M, double v, double *r, double *z)
{
    double rho;
    ax_basis_eval(&M->cap, M->x + M->o_rho, v, &rho, NULL, NULL);
    double al = M->x[M->o_ac] * sqrt(v);
    *r = rho * sin(al);
    *z = M->x[M->o_z0] + rho * cos(al);
}

void ax_sheet_point(const ax_model *M, int outside, double s, double *r, double *z, double *ls,
                    double *lp, double *rho, double *tangent)
{
    const ax_scene *sc = &M->sc;
    double a = M->x[M->o_a], u = sqrt(s);
    double f1, f1s, f2, f2s;
    const ax_basis *b = outside ? &M->out : &M->in;
    int o1 = outside ? M->o_out1 : M->o_in1, o2 = outside ? M->o_out2 : M->o_in2;
    if (sc->kind == AX_TENSION) { /* Monge form over fixed radii */
        ax_basis_eval(b, M->x + o1, s, &f2, &f2s, NULL);
        double dr = outside ? sc->R - a : a;
        *r = outside ? a + dr * s : a * u;
        *z = f2;
        double dzdr = outside ? f2s / dr : (u > 0 ? f2s * 2.0 * u / a : 0.0);
        double L = sqrt(1.0 + dzdr * dzdr);
        *ls = *lp = 1.0;
        *rho = *r;
        tangent[0] = 1.0 / L;
        tangent[1] = dzdr / L;
        return;
    }
    ax_basis_eval(b, M->x + o1, s, &f1, &f1s, NULL);
    ax_basis_eval(b, M->x + o2, s, &f2, &f2s, NULL);
    double rt, zt, dref;
    if (outside) {
        dref = sc->R - a;
        *rho = a + dref * s;
        *r = f1;
        rt = f1s;
        zt = f2s;
    } else { /* r = u P(v), z = Q(v), per du */
        dref = a;
        *rho = a * u;
        *r = u * f1;
        rt = f1 + 2.0 * s * f1s;
        zt = 2.0 * u * f2s;
    }
    *z = f2;
    double L = sqrt(rt * rt + zt * zt);
    *ls = L / dref;
    *lp = outside ? f1 / *rho : f1 / a;
    tangent[0] = rt / L;
    tangent[1] = zt / L;
}

/* The continuation's scene at s in [0, 1]: the Young angle from 90 deg;
 * a tension sheet from T0 = max(T, AX_T0) down to T geometrically (at T0
 * the lens is nearly the hemisphere of the initial state); a Skalak sheet
 * from the pre-stretch AX_STRAIN0 down to its strain (a flat sheet without
 * tension has no out-of-plane stiffness but kb: Newton's first step under
 * the contact line's pull would be out of all proportion).  All enter only
 * through term factors and the rim's target. */
#define AX_T0 16.0
#define AX_STRAIN0 0.05

static double homotopy_strain(const ax_scene *sc, double s)
{
    return sc->strain + fmax(0.0, AX_STRAIN0 - sc->strain) * (1.0 - s);
}

static void set_homotopy(ax_model *M, double s)
{
    const ax_scene *sc = &M->sc;
    double th = M_PI / 2 + s * (sc->theta_eq - M_PI / 2);
    double T = sc->tension;
    if (sc->kind == AX_TENSION) {
        double T0 = fmax(T, AX_T0);
        T = T0 * pow(T / T0, s);
        M->wet_base = T;
        for (int i = 0; i < M->energy.nterm; i++)
            if (M->energy.term[i].f == ax_graph_out_area)
                M->energy.term[i].scale = T;
    }
    if (sc->kind == AX_SKALAK)
        M->rim->par[AX_PMAX - 1] = -sc->R * (1.0 + homotopy_strain(sc, s));
    M->wet->scale = M->wet_base - cos(th);
}

/* Newton from the hemisphere; where that fails (the hemisphere outside
 * Newton's basin: 150 deg on the plane, the lens), continuation from s = 0
 * (set_homotopy) to 1, each stage solved from the last, the stage halved
 * where Newton fails. */
static int solve_from_hemisphere(ax_model *M, int *iterations, ds_err *err)
{
    /* the lens and the sheet's response are far from the hemisphere on a
     * flat sheet: straight to the continuation */
    int rc = M->sc.kind == AX_TENSION ? DS_ENUMERIC : ax_newton(M, err);
    int its = M->sc.kind == AX_TENSION ? 0 : M->iterations;
    if (rc == DS_ENUMERIC) {
        double *x0 = malloc(sizeof(double) * M->n), l0[AX_CMAX];
        if (!x0)
            return DS_FAIL(err, DS_ENUMERIC, "out of memory");
        memset(M->lambda, 0, sizeof(double) * AX_CMAX);
        initial_state(M, M->sc.kind == AX_SKALAK ? homotopy_strain(&M->sc, 0.0) : 0.0);
        double s = 0.0, ds = 0.25;
        set_homotopy(M, s);
        rc = ax_newton(M, err);
        its += M->iterations;
        while (rc == DS_OK && s < 1.0) {
            memcpy(x0, M->x, sizeof(double) * M->n);
            memcpy(l0, M->lambda, sizeof l0);
            double s1 = fmin(1.0, s + ds);
            set_homotopy(M, s1);
            rc = ax_newton(M, err);
            its += M->iterations;
            if (rc == DS_OK) {
                s = s1;
                ds *= 1.5;
            } else if (ds > 1.0 / 1024) {
                memcpy(M->x, x0, sizeof(double) * M->n);
                memcpy(M->lambda, l0, sizeof l0);
                ds *= 0.5;
                rc = DS_OK;
            }
        }
        set_homotopy(M, 1.0);
        free(x0);
    }
    *iterations = its;
    return rc;
}

/* ---- the coarse start ---- */

/* The field vc on the coarse basis bc, at the nodes of b. */
static void prolong_field(const ax_basis *bc, const double *vc, const ax_basis *b, double *v)
{
    for (int j = 0; j < b->n; j++)
        ax_basis_eval(bc, vc, b->node[j], &v[j], NULL, NULL);
}

/* The state of C (same scene, lower degrees) as M's initial state: every
 * segment's interpolant at M's nodes, the scalars and multipliers as they
 * are (the parametrisations are the same). */
static void prolong(const ax_model *C, ax_model *M)
{
    prolong_field(&C->cap, C->x + C->o_rho, &M->cap, M->x + M->o_rho);
    M->x[M->o_ac] = C->x[C->o_ac];
    M->x[M->o_z0] = C->x[C->o_z0];
    if (M->o_a >= 0)
        M->x[M->o_a] = C->x[C->o_a];
    const int ci[4] = {C->o_in1, C->o_in2, C->o_out1, C->o_out2};
    const int mi[4] = {M->o_in1, M->o_in2, M->o_out1, M->o_out2};
    for (int k = 0; k < 4; k++)
        if (mi[k] >= 0)
            prolong_field(k < 2 ? &C->in : &C->out, C->x + ci[k], k < 2 ? &M->in : &M->out,
                          M->x + mi[k]);
    memcpy(M->lambda, C->lambda, sizeof(double) * AX_CMAX);
}

/* Below this cap degree the solve starts from the hemisphere. */
#define AX_COARSE_MIN 6

/* The equilibrium at half the degrees first (recursively, while the cap's
 * degree is at least 2 AX_COARSE_MIN), its state interpolated as the start
 * of Newton here: the far, nonlinear part of the way (LM, continuation) is
 * taken where an iteration is cheap, and the full degree needs two or three
 * quadratic steps (clamped disc, d = 0.02, 90 deg, one thread: 15
 * iterations, 0.117 s from the hemisphere; 18 iterations over three
 * levels, 2 of them at the full degree, 0.08 s).  If that fails, the solve
 * starts over from the hemisphere.  iterations counts every level's. */
int ax_solve(ax_model *M, ds_err *err)
{
    double w0 = omp_get_wtime();
    int rc = DS_ENUMERIC, its = 0;
    if (M->sc.n_cap >= 2 * AX_COARSE_MIN) {
        ax_scene cs = M->sc;
        cs.n_cap /= 2;
        cs.n_in /= 2;
        cs.n_out /= 2;
        ax_model C;
        rc = ax_model_init(&C, &cs, err);
        if (rc == DS_OK) {
            rc = ax_solve(&C, err);
            its = C.iterations;
            if (rc == DS_OK) {
                prolong(&C, M);
                rc = ax_newton(M, err);
                its += M->iterations;
            }
            ax_model_free(&C);
        }
        if (rc != DS_OK) {
            memset(M->lambda, 0, sizeof(double) * AX_CMAX);
            initial_state(M, M->sc.strain);
        }
    }
    if (rc != DS_OK) {
        int its2 = 0;
        rc = solve_from_hemisphere(M, &its2, err);
        its += its2;
    }
    if (rc == DS_OK)
        memset(err, 0, sizeof *err); /* a failed first attempt is not the answer's */
    M->iterations = its;
    M->wall_s = omp_get_wtime() - w0;
    return rc;
}
