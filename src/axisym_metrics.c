/* axisym_metrics.c -- SPEC section 6's measurements of an axisymmetric
 * equilibrium (include/axisym.h; docs/axisym.md, "Measurements").
 *
 * Heights from the contact line's plane z_c (the line is one circle: its
 * mean plane is z = z_c); opening angles from circle fits to the meridians
 * of the cap and of the wetted base, as the 3D code fits vertical sections
 * (on a sphere the fit is exact); the micro angle from the tangents at the
 * line, against the dry sheet (theta_micro: on the plane theta_eq) and
 * against the wetted base (theta_micro_base: on the Neumann lens theta_u +
 * theta_l); the focal length from the lens maker's equation of the 3D code
 * (lens_focal_length). */
#include "axisym.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "metrics.h"

#define NSAMPLE 400 /* meridian samples of the fits and extrema */

/* Circle (centre on the axis) fitted to the points (r_k, z_k - zc):
 * a (r^2 + z^2) + b z + c = 0 with (a, b, c) the unit vector of least
 * residual (Pratt-like algebraic fit: exact on a circle, a straight line
 * when a = 0).  Returns the opening angle of the arc on the side sign
 * (+1 above the plane, -1 below) and its curvature (0 if flat). */
static double circle_angle(const double *r, const double *z, int n, double zc, double sign,
                           double *kappa)
{
    double A[9] = {0}, w[3];
    for (int k = 0; k < n; k++) {
        double zz = z[k] - zc, v[3] = {r[k] * r[k] + zz * zz, zz, 1.0};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                A[3 * i + j] += v[i] * v[j];
    }
    if (LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', 3, A, 3, w) != 0) {
        *kappa = NAN;
        return NAN;
    }
    double a = A[0], b = A[3], c = A[6]; /* eigenvector of the smallest eigenvalue */
    if (fabs(a) < 1e-12 * (fabs(b) + fabs(c))) {
        *kappa = 0.0;
        return 0.0;
    }
    double z0 = -b / (2.0 * a), R = sqrt(z0 * z0 - c / a);
    *kappa = 1.0 / R;
    double cth = -sign * z0 / R;
    return acos(fmax(-1.0, fmin(1.0, cth)));
}

/* Angle between unit vectors. */
static double angle(const double *a, const double *b)
{
    return atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1]);
}

/* Value of term i of F alone, with its factor taken out. */
static double term_value(const ax_model *M, const ax_functional *F, int i)
{
    ax_functional one;
    memset(&one, 0, sizeof one);
    one.nterm = 1;
    one.term[0] = F->term[i];
    one.term[0].scale = 1.0;
    return ax_functional_eval(&one, M->x, M->n, NULL, NULL, 0.0);
}

void ax_measure(const ax_model *M, double n_lens, ax_metrics *out)
{
    memset(out, 0, sizeof *out);
    const ax_scene *sc = &M->sc;
    double rc, zc;
    ax_cap_point(M, 1.0, &rc, &zc);
    out->contact_radius = rc;
    out->contact_line_z = zc;
    double r[NSAMPLE + 1], z[NSAMPLE + 1], zmax = -INFINITY, zmin = INFINITY;
    for (int k = 0; k <= NSAMPLE; k++) {
        double s = (double)k / NSAMPLE;
        ax_cap_point(M, s * s, &r[k], &z[k]);
        zmax = fmax(zmax, z[k]);
    }
    out->theta_u = circle_angle(r, z, NSAMPLE + 1, zc, 1.0, &out->kappa_upper);
    /* the cap's tangent at the line, pointing into the cap (decreasing alpha) */
    double rho, rho_v;
    ax_basis_eval(&M->cap, M->x + M->o_rho, 1.0, &rho, &rho_v, NULL);
    double ac = M->x[M->o_ac], rho_a = 2.0 * rho_v / ac;
    double ra = rho_a * sin(ac) + rho * cos(ac), za = rho_a * cos(ac) - rho * sin(ac);
    double L = sqrt(ra * ra + za * za), tc[2] = {-ra / L, -za / L};
    double t_in[2] = {1.0, 0.0}, t_out[2] = {1.0, 0.0};
    if (sc->kind == AX_RIGID) {
        zmin = 0.0;
        out->theta_l = 0.0;
        out->kappa_lower = 0.0;
    } else {
        double ls, lp, rr;
        for (int k = 0; k <= NSAMPLE; k++) {
            double s = (double)k / NSAMPLE, tg[2];
            ax_sheet_point(M, 0, s * s, &r[k], &z[k], &ls, &lp, &rr, tg);
            zmin = fmin(zmin, z[k]);
        }
        out->theta_l = circle_angle(r, z, NSAMPLE + 1, zc, -1.0, &out->kappa_lower);
        double x0, z0;
        ax_sheet_point(M, 0, 1.0, &x0, &z0, &ls, &lp, &rr, t_in);
        ax_sheet_point(M, 1, 0.0, &x0, &z0, &ls, &lp, &rr, t_out);
    }
    double base_in[2] = {-t_in[0], -t_in[1]}, dry_back[2] = {-t_out[0], -t_out[1]};
    out->theta_micro = fabs(angle(dry_back, tc));
    out->theta_micro_base = fabs(angle(base_in, tc));
    out->h_u = zmax - zc;
    out->h_l = zc - zmin;
    out->h = out->h_u + out->h_l;
    out->theta_macro = out->theta_u + out->theta_l;
    out->focal_length = lens_focal_length(out->kappa_upper, out->kappa_lower, out->h, n_lens);
    out->energy = ax_energy(M);
    double A_lg = term_value(M, &M->energy, 0);
    double A_sl = 0.0;
    for (int i = 0; i < M->energy.nterm; i++)
        if (&M->energy.term[i] == M->wet)
            A_sl = term_value(M, &M->energy, i);
    out->energy_sheet = out->energy - A_lg + cos(sc->theta_eq) * A_sl;
    out->volume_rel_error = ax_volume(M) / sc->V0 - 1.0;
    out->pressure = -M->lambda[0];
}
