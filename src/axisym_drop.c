/* axisym_drop.c -- state, forces, the enhanced friction system and the time
 * step of the axisymmetric droplet (include/axisym_dynamics.h). */
#include "axisym_dynamics.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "quadrature.h"

static int alloc_work(ax_drop *d, ds_err *err)
{
    size_t n2 = (size_t)d->n2, nt = n2 + (size_t)d->nc;
    d->x = calloc(n2, sizeof(double));
    d->u = calloc(n2, sizeof(double));
    d->X = malloc(sizeof(double) * n2 * n2);
    d->CY = malloc(sizeof(double) * n2 * n2);
    d->Mass = malloc(sizeof(double) * n2 * n2);
    d->Mb = malloc(sizeof(double) * n2 * n2);
    d->K = malloc(sizeof(double) * nt * nt);
    d->F = malloc(sizeof(double) * nt);
    d->G = malloc(sizeof(double) * n2 * (size_t)d->nc);
    d->piv = malloc(sizeof(int) * nt);
    if (!d->x || !d->u || !d->X || !d->CY || !d->Mass || !d->Mb || !d->K || !d->F || !d->G ||
        !d->piv) {
        ax_drop_free(d);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory (%d nodes)", d->nn);
    }
    return DS_OK;
}

static void set_physics(ax_drop *d, const ds_params *p)
{
    d->eta = p->eta;
    d->slip = p->slip_length;
    d->log_zeta_ls = p->log_zeta_ls;
    d->cl = -1;
}

/* scale the drop about the origin to the volume V0 (the base stays on z = 0) */
static void scale_to_volume(ax_drop *d)
{
    double s = cbrt(d->V0 / ax_drop_volume(d, d->x));
    for (int k = 0; k < d->n2; k++)
        d->x[k] *= s;
}

int ax_drop_init_free(ax_drop *d, const ds_params *p, int n, int l, double A, ds_err *err)
{
    memset(d, 0, sizeof *d);
    set_physics(d, p);
    d->scene = AX_SCENE_FREE_DROP;
    int ends[1][2] = {{AX_END_AXIS, AX_END_AXIS}};
    DS_TRY(ax_bem_init(&d->b, 1, &n, (const int(*)[2])ends, p->eta, err));
    d->nn = d->b.nn, d->n2 = 2 * d->nn, d->ncap_el = n, d->nc = 2;
    d->redist_ratio = AX_REDIST_RATIO;
    DS_TRY(alloc_work(d, err));
    for (int i = 0; i <= n; i++) {
        double th = M_PI * i / n, c = cos(th);
        double Pl = l == 2 ? 0.5 * (3 * c * c - 1) : 0.5 * (5 * c * c * c - 3 * c);
        double R = 1 + A * Pl;
        d->x[2 * i] = (i == 0 || i == n) ? 0.0 : R * sin(th);
        d->x[2 * i + 1] = R * c;
    }
    d->V0 = 4 * M_PI / 3;
    scale_to_volume(d);
    return DS_OK;
}

int ax_drop_init_rigid(ax_drop *d, const ds_params *p, int ncap, int nbase, double theta_eq_deg,
                       ds_err *err)
{
    memset(d, 0, sizeof *d);
    set_physics(d, p);
    d->scene = AX_SCENE_RIGID;
    d->cos_theta_eq = cos(theta_eq_deg * M_PI / 180);
    int ne[2] = {ncap, nbase}, ends[2][2] = {{AX_END_AXIS, AX_END_FREE}, {AX_END_FREE, AX_END_AXIS}};
    DS_TRY(ax_bem_init(&d->b, 2, ne, (const int(*)[2])ends, p->eta, err));
    d->nn = d->b.nn, d->n2 = 2 * d->nn, d->ncap_el = ncap, d->cl = ncap;
    d->nc = 1 + nbase + 1;
    d->mass = AX_MASS_LUMPED_LINE;
    d->redist_ratio = 0.0;
    DS_TRY(alloc_work(d, err));
    for (int i = 0; i <= ncap; i++) {
        double th = 0.5 * M_PI * i / ncap;
        d->x[2 * i] = i == 0 ? 0.0 : sin(th);
        d->x[2 * i + 1] = i == ncap ? 0.0 : cos(th);
    }
    for (int k = 1; k <= nbase; k++) {
        d->x[2 * (ncap + k)] = 1.0 - (double)k / nbase;
        d->x[2 * (ncap + k) + 1] = 0.0;
    }
    d->V0 = 2 * M_PI / 3;
    scale_to_volume(d);
    return DS_OK;
}

void ax_drop_free(ax_drop *d)
{
    ax_bem_free(&d->b);
    free(d->x), free(d->u), free(d->X), free(d->CY), free(d->Mass), free(d->Mb);
    free(d->K), free(d->F), free(d->G), free(d->piv);
    memset(d, 0, sizeof *d);
}

double ax_drop_volume(const ax_drop *d, const double *x) { return ax_bem_volume(&d->b, x, NULL); }

/* E = A_lg - cos(theta_eq) A_sl; the gradient (times -1: the force) into F */
static double energy_force(const ax_drop *d, const double *x, double *F)
{
    int nel = d->b.nel;
    if (F)
        memset(F, 0, sizeof(double) * (size_t)d->n2);
    double E = ax_bem_area(&d->b, x, 0, d->ncap_el, -1.0, F);
    if (d->ncap_el < nel)
        E -= d->cos_theta_eq * ax_bem_area(&d->b, x, d->ncap_el, nel, d->cos_theta_eq, F);
    return E;
}

double ax_drop_energy(const ax_drop *d, const double *x) { return energy_force(d, x, NULL); }

double ax_drop_contact_angle(const ax_drop *d, const double *x)
{
    double pos[2], tan[2];
    ax_bem_element_point(&d->b, x, d->ncap_el - 1, 1.0, pos, tan);
    return atan2(-tan[1], tan[0]);
}

/* Moffatt's wedge friction per unit line length (docs/model.md section 6) */
static double line_friction(const ax_drop *d, double th)
{
    double s = sin(th);
    return 2 * d->eta * d->log_zeta_ls * s * s / (th - s * cos(th));
}

static int is_axis_r(const ax_drop *d, int k)
{
    int i = k / 2;
    return k % 2 == 0 && (i == 0 || i == d->nn - 1);
}

/* constraint columns G (n2 x nc, column k at G + k n2); needs d->Mass unfactored */
static void constraints(ax_drop *d, const double *x)
{
    int n2 = d->n2;
    memset(d->G, 0, sizeof(double) * (size_t)n2 * d->nc);
    ax_bem_volume(&d->b, x, d->G);
    if (d->scene == AX_SCENE_FREE_DROP) { /* z-translation: a uniform f_z */
        for (int i = 0; i < d->nn; i++) {
            double s = 0;
            for (int j = 0; j < d->nn; j++)
                s += d->Mass[(size_t)(2 * i + 1) * n2 + 2 * j + 1];
            d->G[n2 + 2 * i + 1] = s;
        }
    } else {
        for (int k = 0; k + 1 < d->nc; k++)
            d->G[(size_t)(k + 1) * n2 + 2 * (d->cl + k) + 1] = 1.0;
    }
}

/* friction D (n2 x n2 into Mb): line friction on the line node's u_r, slip
 * eta/l_s with the base's mass on the other base nodes' u_r */
static void friction(ax_drop *d, const double *x)
{
    int n2 = d->n2;
    ax_bem_mass(&d->b, x, d->ncap_el, d->b.nel, d->Mb);
    double q = d->eta / d->slip;
    for (int a = 0; a < n2; a++)
        for (int c = 0; c < n2; c++) {
            double *m = d->Mb + (size_t)a * n2 + c;
            int base_r = a % 2 == 0 && c % 2 == 0 && a / 2 > d->cl && c / 2 > d->cl;
            *m = base_r ? q * *m : 0.0;
        }
    double a_cl = x[2 * d->cl];
    d->theta = ax_drop_contact_angle(d, x);
    d->Mb[(size_t)(2 * d->cl) * n2 + 2 * d->cl] = 2 * M_PI * a_cl * line_friction(d, d->theta);
}

/* AX_MASS_LUMPED / AX_MASS_LUMPED_LINE (include/axisym_dynamics.h): each
 * lumped coupling M_ij moves onto both diagonals, so that row sums (the
 * nodal areas int phi_i dA) and a uniform traction are kept exactly */
static void lump_mass(ax_drop *d)
{
    int n2 = d->n2;
    if (d->mass == AX_MASS_CONSISTENT)
        return;
    for (int a = 0; a < n2; a++)
        for (int c = a + 1; c < n2; c++) {
            int lump = d->mass == AX_MASS_LUMPED || a / 2 == d->cl || c / 2 == d->cl;
            double *mac = d->Mass + (size_t)a * n2 + c, m = *mac;
            if (!lump || m == 0.0)
                continue;
            d->Mass[(size_t)a * n2 + a] += m;
            d->Mass[(size_t)c * n2 + c] += m;
            *mac = d->Mass[(size_t)c * n2 + a] = 0.0;
        }
}

int ax_drop_velocity(ax_drop *d, const double *x, ds_err *err)
{
    if (!x)
        x = d->x;
    int n2 = d->n2, nc = d->nc, nt = n2 + nc;
    DS_TRY(ax_bem_assemble(&d->b, x, d->X, d->CY, err));
    ax_bem_mass(&d->b, x, 0, d->b.nel, d->Mass);
    for (int k = 0; k < n2; k++)
        if (is_axis_r(d, k))
            d->Mass[(size_t)k * n2 + k] = 1.0;
    constraints(d, x);
    lump_mass(d);
    int rigid = d->scene == AX_SCENE_RIGID;
    if (rigid)
        friction(d, x);
    /* X Mass^-1: the row-major X is the column-major X^T; Mass is symmetric */
    if (LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', n2, n2, d->Mass, n2, d->X, n2) != 0)
        return DS_FAIL(err, DS_ENUMERIC, "mass matrix not positive definite (%d nodes)", d->nn);
    /* deflation Xd = X + beta ghat ghat^T (docs/model.md section 4) */
    double gn = 0, beta = 0;
    int nd = 0;
    for (int k = 0; k < n2; k++) {
        gn += d->G[k] * d->G[k];
        if (!is_axis_r(d, k))
            beta += d->X[(size_t)k * n2 + k], nd++;
    }
    beta /= nd * gn;
    for (int a = 0; a < n2; a++)
        for (int c = 0; c < n2; c++)
            d->X[(size_t)a * n2 + c] += beta * d->G[a] * d->G[c];
    energy_force(d, x, d->u); /* the force, in u until the solve */
    memset(d->K, 0, sizeof(double) * (size_t)nt * nt);
    for (int a = 0; a < n2; a++) {
        const double *xr = d->X + (size_t)a * n2;
        double *kr = d->K + (size_t)a * nt;
        for (int c = 0; c < n2; c++)
            kr[c] = d->CY[(size_t)a * n2 + c];
        double rhs = 0;
        for (int c = 0; c < n2; c++)
            rhs += xr[c] * d->u[c];
        for (int k = 0; k < nc; k++) {
            double s = 0;
            for (int c = 0; c < n2; c++)
                s += xr[c] * d->G[(size_t)k * n2 + c];
            kr[n2 + k] = s;
        }
        if (rigid) /* + Xd D: D lives on the base's and the line's u_r */
            for (int c = 2 * d->cl; c < n2; c += 2) {
                double s = 0;
                for (int m = 2 * d->cl; m < n2; m += 2)
                    s += xr[m] * d->Mb[(size_t)m * n2 + c];
                kr[c] += s;
            }
        d->F[a] = rhs;
    }
    for (int k = 0; k < nc; k++) {
        for (int c = 0; c < n2; c++)
            d->K[(size_t)(n2 + k) * nt + c] = d->G[(size_t)k * n2 + c];
        d->F[n2 + k] = 0.0;
    }
    if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, nt, 1, d->K, nt, d->piv, d->F, 1) != 0)
        return DS_FAIL(err, DS_ENUMERIC, "enhanced system singular (%d unknowns)", nt);
    memcpy(d->u, d->F, sizeof(double) * (size_t)n2);
    d->pressure = -d->F[n2]; /* the force is F - G Lambda: Lambda_0 = -p */
    for (int k = 0; k < n2; k++)
        if (!isfinite(d->u[k]))
            return DS_FAIL(err, DS_ENUMERIC, "non-finite velocity at node %d", k / 2);
    return DS_OK;
}

/* arc length of element e from 0 to t, nodes' coefficients k (Gauss) */
static double arc(const double *k, int e, double t)
{
    double gx[AX_GAUSS], gw[AX_GAUSS], s = 0;
    gauss_legendre01(AX_GAUSS, gx, gw);
    const double *kr = k + (e * 2) * 4, *kz = kr + 4;
    for (int g = 0; g < AX_GAUSS; g++) {
        double tt = t * gx[g];
        s += t * gw[g] * hypot(kr[1] + tt * (2 * kr[2] + 3 * tt * kr[3]),
                               kz[1] + tt * (2 * kz[2] + 3 * tt * kz[3]));
    }
    return s;
}

/* nodes of the elements [e0, e1) to equal arc length along the present curve */
static int redistribute_piece(ax_drop *d, int e0, int e1, ds_err *err)
{
    int ne = e1 - e0;
    double *k = malloc(sizeof(double) * 8 * (size_t)d->b.nel), *S = malloc(sizeof(double) * (ne + 1));
    double *xn = malloc(sizeof(double) * 2 * (size_t)(ne + 1));
    if (!k || !S || !xn) {
        free(k), free(S), free(xn);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory redistributing");
    }
    ax_bem_element_coeffs(&d->b, d->x, k);
    S[0] = 0;
    for (int e = 0; e < ne; e++)
        S[e + 1] = S[e] + arc(k, e0 + e, 1.0);
    int e = 0;
    for (int i = 1; i < ne; i++) {
        double s = S[ne] * i / ne;
        while (e < ne - 1 && S[e + 1] <= s)
            e++;
        double t = (s - S[e]) / (S[e + 1] - S[e]);
        const double *kr = k + ((e0 + e) * 2) * 4, *kz = kr + 4;
        for (int it = 0; it < 20; it++) { /* Newton on the arc length */
            double J = hypot(kr[1] + t * (2 * kr[2] + 3 * t * kr[3]), kz[1] + t * (2 * kz[2] + 3 * t * kz[3]));
            double dt = (arc(k, e0 + e, t) - (s - S[e])) / J;
            t -= dt;
            if (fabs(dt) < 1e-15)
                break;
        }
        xn[2 * i] = kr[0] + t * (kr[1] + t * (kr[2] + t * kr[3]));
        xn[2 * i + 1] = kz[0] + t * (kz[1] + t * (kz[2] + t * kz[3]));
    }
    int n0 = d->b.el_node0[e0];
    for (int i = 1; i < ne; i++)
        d->x[2 * (n0 + i)] = xn[2 * i], d->x[2 * (n0 + i) + 1] = xn[2 * i + 1];
    free(k), free(S), free(xn);
    return DS_OK;
}

/* largest over smallest element arc length of the elements [e0, e1) */
static double spacing_ratio(const ax_drop *d, const double *k, int e0, int e1)
{
    double lo = INFINITY, hi = 0;
    for (int e = e0; e < e1; e++) {
        double s = arc(k, e, 1.0);
        lo = fmin(lo, s), hi = fmax(hi, s);
    }
    return hi / lo;
}

/* Redistribution when the spacing has degraded past d->redist_ratio (free
 * drop), or every step (plane, ratio 0): there the line outruns the cap's
 * nodes, and a redistribution after many steps moved the end tangent, the
 * contact angle, by up to 0.3 deg at once (docs/axisym_bem.md section 6). */
static int restore_and_redistribute(ax_drop *d, ds_err *err)
{
    int n2 = d->n2;
    double *k = malloc(sizeof(double) * 8 * (size_t)d->b.nel);
    if (!k)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    ax_bem_element_coeffs(&d->b, d->x, k);
    int cap = spacing_ratio(d, k, 0, d->ncap_el) > d->redist_ratio;
    int base = d->scene == AX_SCENE_RIGID && spacing_ratio(d, k, d->ncap_el, d->b.nel) > d->redist_ratio;
    free(k);
    if (base) { /* the base: on z = 0, equally spaced */
        int nb = d->nn - 1 - d->cl;
        double a = d->x[2 * d->cl];
        for (int j = 0; j <= nb; j++) {
            d->x[2 * (d->cl + j)] = a * (1.0 - (double)j / nb);
            d->x[2 * (d->cl + j) + 1] = 0.0;
        }
    }
    if (cap)
        DS_TRY(redistribute_piece(d, 0, d->ncap_el, err));
    d->n_redist += cap || base;
    /* the volume, by Newton along its gradient on the cap's free nodes */
    int last = d->scene == AX_SCENE_RIGID ? 2 * d->cl : n2;
    for (int it = 0; it < 4; it++) {
        double V = ax_bem_volume(&d->b, d->x, d->G), gg = 0;
        for (int c = 0; c < last; c++)
            gg += d->G[c] * d->G[c];
        double lam = (d->V0 - V) / gg;
        for (int c = 0; c < last; c++)
            d->x[c] += lam * d->G[c];
        if (fabs(d->V0 - V) < 1e-15 * d->V0)
            break;
    }
    return DS_OK;
}

int ax_drop_step(ax_drop *d, double dt, ds_err *err)
{
    int n2 = d->n2;
    double *x0 = malloc(sizeof(double) * 2 * (size_t)n2);
    if (!x0)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    double *u1 = x0 + n2;
    memcpy(x0, d->x, sizeof(double) * (size_t)n2);
    int rc = ax_drop_velocity(d, x0, err);
    if (rc == DS_OK) { /* Heun */
        memcpy(u1, d->u, sizeof(double) * (size_t)n2);
        for (int c = 0; c < n2; c++)
            d->x[c] = x0[c] + dt * u1[c];
        rc = ax_drop_velocity(d, d->x, err);
    }
    if (rc == DS_OK) {
        for (int c = 0; c < n2; c++)
            d->x[c] = x0[c] + 0.5 * dt * (u1[c] + d->u[c]);
        memcpy(d->u, u1, sizeof(double) * (size_t)n2); /* the velocity at the step's start */
        rc = restore_and_redistribute(d, err);
    }
    free(x0);
    return rc;
}

double ax_drop_auto_dt(const ax_drop *d)
{
    double *k = malloc(sizeof(double) * 8 * (size_t)d->b.nel), h = INFINITY;
    if (!k)
        return NAN;
    ax_bem_element_coeffs(&d->b, d->x, k);
    for (int e = 0; e < d->b.nel; e++)
        h = fmin(h, arc(k, e, 1.0));
    free(k);
    return 0.5 * d->eta * h;
}
