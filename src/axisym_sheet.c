/* axisym_sheet.c -- the Skalak + bending shell of revolution
 * (include/axisym.h; docs/axisym.md, "Sheet"): the same energy as the 3D
 * sheet (SPEC section 3, docs/model.md "Free energy").
 *
 * A material point at reference radius rho sits at (r, z); its principal
 * stretches are l_s = |dx/drho| along the meridian and l_p = r/rho along the
 * hoop, so C = diag(l_s^2, l_p^2) and
 *   w = (kS/12)(I1^2 + 2 I1 - 2 I2) + (kA/12) I2^2,
 *   I1 = l_s^2 + l_p^2 - 2,  I2 = l_s^2 l_p^2 - 1,
 * integrated over the reference area 2 pi rho drho (Eq. eq.Skalak).
 * Bending on the current area, (kb/2) [(k_s + k_p)^2 - (8/3) k_s k_p], the
 * continuum limit of the 3D hinge energy (kernels/sheet_elastic.h), with
 * k_s = (r' z'' - z' r'')/|x'|^3 and k_p = z'/(|x'| r).
 * par: kS, kA, kb, the Gauss-curvature factor (8/3), R. */
#include "axisym.h"

#include <math.h>

static double complex skalak_w(double complex ls2, double complex lp2, const double *par)
{
    double complex I1 = ls2 + lp2 - 2.0, I2 = ls2 * lp2 - 1.0;
    return par[0] / 12.0 * (I1 * I1 + 2.0 * I1 - 2.0 * I2) + par[1] / 12.0 * I2 * I2;
}

static double complex bending_w(double complex ks, double complex kp, const double *par)
{
    double complex H = ks + kp;
    return 0.5 * par[2] * (H * H - par[3] * ks * kp);
}

/* Under the droplet: r = u P(v), z = Q(v), rho = rho_c u; locals P, P_v,
 * P_vv, Q_v, Q_vv, rho_c.  Reference area per dv pi rho_c^2, current pi P |x_u|. */
typedef struct in_local {
    double complex ru, L, ks, kp, P, rc;
} in_local;

static in_local in_geometry(const double complex *y, double v)
{
    double u = sqrt(v);
    in_local g;
    double complex P = y[0], Pv = y[1], Pvv = y[2], Qv = y[3], Qvv = y[4];
    g.P = P;
    g.rc = y[5];
    g.ru = P + 2.0 * v * Pv;
    double complex zu = 2.0 * u * Qv, zuu = 2.0 * Qv + 4.0 * v * Qvv;
    double complex zu_ruu = 2.0 * v * Qv * (6.0 * Pv + 4.0 * v * Pvv); /* z_u r_uu */
    g.L = csqrt(g.ru * g.ru + zu * zu);
    g.ks = (g.ru * zuu - zu_ruu) / (g.L * g.L * g.L);
    g.kp = 2.0 * Qv / (g.L * P);
    return g;
}

double complex ax_sk_in_energy(const double complex *y, double v, const double *par)
{
    in_local g = in_geometry(y, v);
    double complex ls2 = g.L * g.L / (g.rc * g.rc), lp2 = g.P * g.P / (g.rc * g.rc);
    double complex e = skalak_w(ls2, lp2, par) * M_PI * g.rc * g.rc;
    if (par[2] > 0.0)
        e += bending_w(g.ks, g.kp, par) * M_PI * g.P * g.L;
    return e;
}

double complex ax_sk_in_area(const double complex *y, double v, const double *par)
{
    (void)par;
    in_local g = in_geometry(y, v);
    return M_PI * g.P * g.L;
}

/* Locals P, P_v, P_vv, Q_v, Q_vv, rho_c as above (only P and Q_v enter). */
double complex ax_sk_in_volume(const double complex *y, double v, const double *par)
{
    (void)par;
    return M_PI * v * y[0] * y[0] * y[3];
}

/* The base's part of int (z - z0) dV: locals P, Q_v, Q, z0. */
double complex ax_sk_in_moment(const double complex *y, double v, const double *par)
{
    (void)par;
    return M_PI * v * y[0] * y[0] * y[1] * (y[2] - y[3]);
}

/* Outside: rho = rho_c + (R - rho_c) t; locals r, r_t, r_tt, z_t, z_tt, rho_c. */
double complex ax_sk_out_energy(const double complex *y, double t, const double *par)
{
    double complex r = y[0], rt = y[1], rtt = y[2], zt = y[3], ztt = y[4], rc = y[5];
    double complex Lr = par[4] - rc, rho = rc + Lr * t;
    double complex L = csqrt(rt * rt + zt * zt);
    double complex ls2 = L * L / (Lr * Lr), lp2 = r * r / (rho * rho);
    double complex e = skalak_w(ls2, lp2, par) * 2.0 * M_PI * rho * Lr;
    if (par[2] > 0.0) {
        double complex ks = (rt * ztt - zt * rtt) / (L * L * L), kp = zt / (L * r);
        e += bending_w(ks, kp, par) * 2.0 * M_PI * r * L;
    }
    return e;
}

/* S = dw/dC = diag(w1 + w2 lp^2, w1 + w2 ls^2), w1 = dw/dI1, w2 = dw/dI2;
 * T = (2/J) F S F^T, J = ls lp. */
void ax_skalak_stress(double ls, double lp, double kS, double kA, double *T_ss, double *T_pp)
{
    double ls2 = ls * ls, lp2 = lp * lp;
    double I1 = ls2 + lp2 - 2.0, I2 = ls2 * lp2 - 1.0;
    double w1 = kS / 12.0 * (2.0 * I1 + 2.0), w2 = -kS / 6.0 + kA / 6.0 * I2;
    double J = ls * lp;
    *T_ss = 2.0 / J * ls2 * (w1 + w2 * lp2);
    *T_pp = 2.0 / J * lp2 * (w1 + w2 * ls2);
}
