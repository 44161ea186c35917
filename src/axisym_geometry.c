/* axisym_geometry.c -- the integrands of the liquid-gas surface and of the
 * tension sheet, and the point conditions of the contact line
 * (include/axisym.h; docs/axisym.md, "Energy and constraints").
 *
 * Areas A = 2 pi int r |x'| ds, the volume V = -int pi r^2 dz along the
 * closed meridian (axis top -> contact line along the cap, then back to the
 * axis along the base).  Every integrand is per unit of its segment's
 * parameter (v = u^2 on segments that touch the axis, t outside) and is
 * smooth in it: the 1/u of dalpha/dv cancels against r ~ u. */
#include "axisym.h"

#include <math.h>

/* Cap: locals rho, rho_v, alpha_c; r = rho sin(alpha), z = z0 + rho cos(alpha),
 * alpha = alpha_c u, u = sqrt(v). */
typedef struct cap_local {
    double complex r, ra, za, J, rho;
} cap_local;

static cap_local cap_geometry(const double complex *y, double v)
{
    double u = sqrt(v);
    double complex rho = y[0], rv = y[1], ac = y[2], al = ac * u;
    cap_local c;
    c.rho = rho;
    c.J = ac / (2.0 * u);          /* dalpha/dv */
    double complex rho_a = rv / c.J; /* drho/dalpha */
    c.r = rho * csin(al);
    c.ra = rho_a * csin(al) + rho * ccos(al);
    c.za = rho_a * ccos(al) - rho * csin(al);
    return c;
}

double complex ax_cap_area(const double complex *y, double v, const double *par)
{
    (void)par;
    cap_local c = cap_geometry(y, v);
    return 2.0 * M_PI * c.r * csqrt(c.ra * c.ra + c.za * c.za) * c.J;
}

double complex ax_cap_volume(const double complex *y, double v, const double *par)
{
    (void)par;
    cap_local c = cap_geometry(y, v);
    return -M_PI * c.r * c.r * c.za * c.J;
}

/* The cap's part of int (z - z0) dV = -int pi r^2 (z - z0) dz (the centroid
 * gauge, axisym_static.c): locals as ax_cap_volume. */
double complex ax_cap_moment(const double complex *y, double v, const double *par)
{
    (void)par;
    cap_local c = cap_geometry(y, v);
    double complex al = y[2] * sqrt(v);
    return -M_PI * c.r * c.r * c.rho * ccos(al) * c.za * c.J;
}

/* Tension sheet under the droplet, Monge form r = a u, z = Q(v): locals
 * Q_v, a.  r dr = a^2 dv/2, dz/dr = 2 u Q_v / a, dz = Q_v dv. */
double complex ax_graph_in_area(const double complex *y, double v, const double *par)
{
    (void)par;
    double complex a = y[1], zr = 2.0 * sqrt(v) * y[0] / a;
    return M_PI * a * a * csqrt(1.0 + zr * zr);
}

/* The base's part of V: traversed from the line to the axis, +int pi r^2 dz
 * from the axis out. */
double complex ax_graph_in_volume(const double complex *y, double v, const double *par)
{
    (void)par;
    double complex a = y[1];
    return M_PI * a * a * v * y[0];
}

/* The base's part of int (z - z0) dV: locals Q_v, a, Q, z0. */
double complex ax_graph_in_moment(const double complex *y, double v, const double *par)
{
    (void)par;
    double complex a = y[1];
    return M_PI * a * a * v * y[0] * (y[2] - y[3]);
}

/* Outside: r = a + (R - a) t, z = Z(t); locals Z_t, a; par[0] = R. */
double complex ax_graph_out_area(const double complex *y, double t, const double *par)
{
    double complex a = y[1], L = par[0] - a, r = a + L * t;
    return 2.0 * M_PI * r * csqrt(L * L + y[0] * y[0]);
}

/* ---- point conditions ---- */

/* The cap's end at radius y[2]: locals rho(1), alpha_c, r_line. */
double complex ax_pt_cl_r(const double complex *y, double s, const double *par)
{
    (void)s, (void)par;
    return y[0] * csin(y[1]) - y[2];
}

/* The cap's end at height y[3] (times par[0]: 0 for the plane z = 0):
 * locals rho(1), alpha_c, z0, z_line. */
double complex ax_pt_cl_z(const double complex *y, double s, const double *par)
{
    (void)s;
    return y[2] + y[0] * ccos(y[1]) - par[0] * y[3];
}

/* Area of the flat wetted disc of the rigid plane: locals rho(1), alpha_c. */
double complex ax_pt_disc_area(const double complex *y, double s, const double *par)
{
    (void)s, (void)par;
    double complex a = y[0] * csin(y[1]);
    return M_PI * a * a;
}

/* sum_k par[k] y_k + par[AX_PMAX - 1] over the term's locals (k < 5). */
double complex ax_pt_linear(const double complex *y, double s, const double *par)
{
    (void)s;
    return par[0] * y[0] + par[1] * y[1] + par[2] * y[2] + par[3] * y[3] + par[4] * y[4] +
           par[AX_PMAX - 1];
}

/* The sheet's tangents on both sides of the contact line parallel (no kink
 * where bending is present): the sine of their angle.  Locals P(1), P_v(1),
 * Q_v(1) of the inner segment and r_t(0), z_t(0) of the outer one. */
double complex ax_pt_tangent(const double complex *y, double s, const double *par)
{
    (void)s, (void)par;
    double complex ru = y[0] + 2.0 * y[1], zu = 2.0 * y[2], rt = y[3], zt = y[4];
    return (ru * zt - zu * rt) / csqrt((ru * ru + zu * zu) * (rt * rt + zt * zt));
}

/* ---- exact answers ---- */

static double cap_volume_unit(double theta) /* volume of the cap of contact radius 1 */
{
    double c = cos(theta), s = sin(theta);
    return M_PI * (2.0 - 3.0 * c + c * c * c) / (3.0 * s * s * s);
}

void ax_exact_cap(double V, double theta, double *a, double *h)
{
    *a = cbrt(V / cap_volume_unit(theta));
    *h = *a * (1.0 - cos(theta)) / sin(theta);
}

/* Neumann's triangle at the line: 1 (liquid-gas), T - cos theta_eq (the
 * wetted sheet) and T (the dry, flat sheet) in balance. */
void ax_exact_lens(double V, double T, double theta_eq, double *a, double *h_u, double *h_l,
                   double *theta_u, double *theta_l)
{
    double Tin = T - cos(theta_eq);
    double tu = acos((T * T - Tin * Tin + 1.0) / (2.0 * T));
    double tl = asin(sin(tu) / Tin);
    double A = cbrt(V / (cap_volume_unit(tu) + cap_volume_unit(tl)));
    *a = A;
    *h_u = A * (1.0 - cos(tu)) / sin(tu);
    *h_l = A * (1.0 - cos(tl)) / sin(tl);
    *theta_u = tu;
    *theta_l = tl;
}
