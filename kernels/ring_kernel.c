/* ring_kernel.c -- the ring Stokeslet and stresslet from complete elliptic
 * integrals (kernels/ring_kernel.h; the formulation in docs/axisym_bem.md).
 *
 * With w = 1 - cos phi every factor of the integrands is a polynomial in w
 * whose constant term is a small difference the caller supplies accurately
 * (dr, dz, ndx), and rho^2 = d^2 + 2 r r0 w, d^2 = dr^2 + dz^2.  The phi
 * integrals are the moments W_mn = int_0^2pi w^n rho^-m dphi (m = 1, 3, 5;
 * n <= 3).  Substituting phi = pi - 2 psi: rho^2 = S Delta^2, S = (r + r0)^2
 * + dz^2, Delta^2 = 1 - k^2 sin^2 psi, w = 2 cos^2 psi, so
 *   W_mn = 4 S^(-m/2) 2^n C_mn,  C_mn = int_0^pi/2 cos^2n psi Delta^-m dpsi,
 * and cos^2 psi = (Delta^2 - k'^2)/k^2 turns C_mn into the integrals
 * L_j = int Delta^j: L_1 = E, L_-1 = K, L_-3 = E/k'^2,
 * L_-5 = (2 (1 + k'^2) E - k'^2 K)/(3 k'^4).  That expansion divides by k^2n;
 * for k^2 < RING_KSPLIT the C_mn are summed directly by the trapezoidal rule
 * (periodic, analytic integrand: geometric convergence). */
#include "ring_kernel.h"

#include <math.h>

#define RK_PI 3.14159265358979323846

void ring_elliptic_KE(double kp2, double *K, double *E)
{
    /* AGM(1, k'); E/K = 1 - sum_n 2^(n-1) c_n^2 with c_0 = k, whose first two
     * terms combine exactly to a_1^2 (keeps the digits of E as k -> 1). */
    double a = 1.0, b = sqrt(kp2);
    double an = 0.5 * (a + b);
    b = sqrt(a * b);
    a = an;
    double s = a * a, wgt = 2.0;
    for (int it = 0; it < 40; it++) {
        double c = 0.5 * (a - b);
        s -= wgt * c * c;
        wgt *= 2.0;
        an = 0.5 * (a + b);
        b = sqrt(a * b);
        a = an;
        if (fabs(c) < 1e-17 * a)
            break;
    }
    *K = RK_PI / (2.0 * a);
    *E = *K * s;
}

/* C[m][n], m index 0,1,2 for powers -1,-3,-5 of Delta, n = 0..3 */
static void moments_trapezoid(double k2, double C[3][4])
{
    for (int m = 0; m < 3; m++)
        for (int n = 0; n < 4; n++)
            C[m][n] = 0.0;
    /* sin^2(j pi / (2 RING_NTRAP)), j = 0..RING_NTRAP */
    static const double s2[RING_NTRAP + 1] = {
        0, 0.024471741852423214, 0.095491502812526274, 0.2061073738537634,
        0.34549150281252627, 0.49999999999999989, 0.65450849718747373, 0.79389262614623646,
        0.90450849718747361, 0.97552825814757682, 1};
    const double h = 0.5 * RK_PI / RING_NTRAP;
    for (int j = 0; j <= RING_NTRAP; j++) {
        double wj = (j == 0 || j == RING_NTRAP) ? 0.5 * h : h;
        double c2 = 1.0 - s2[j];
        double d1 = 1.0 / sqrt(1.0 - k2 * s2[j]), d2 = d1 * d1;
        double dm[3] = {d1, d1 * d2, d1 * d2 * d2};
        for (int m = 0; m < 3; m++) {
            double t = wj * dm[m];
            for (int n = 0; n < 4; n++) {
                C[m][n] += t;
                t *= c2;
            }
        }
    }
}

static void moments_elliptic(double k2, double kp2, double C[3][4])
{
    double K, E;
    ring_elliptic_KE(kp2, &K, &E);
    /* L[i] = L_j for j = 1, -1, -3, -5 */
    double L[4] = {E, K, E / kp2, (2.0 * (1.0 + kp2) * E - kp2 * K) / (3.0 * kp2 * kp2)};
    static const double binom[4][4] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 1, 0}, {1, 3, 3, 1}};
    for (int m = 0; m < 3; m++) {
        /* Delta^-(2m+1) (Delta^2 - k'^2)^n = sum_j binom(n,j) (-k'^2)^(n-j) Delta^(2j-2m-1);
         * the index of Delta^(2j-2m-1) in L is m + 1 - j (needs j <= m + 1). */
        double kinv = 1.0;
        for (int n = 0; n < 4; n++) {
            double sum = 0.0;
            if (n <= m + 1) {
                double pw = 1.0;
                for (int j = n; j >= 0; j--) { /* pw = (-k'^2)^(n-j) */
                    sum += binom[n][j] * pw * L[m + 1 - j];
                    pw *= -kp2;
                }
            }
            C[m][n] = sum * kinv;
            kinv /= k2;
        }
    }
}

void ring_kernel_eval(const ring_geom *g, ring_out *o)
{
    const double r = g->r, r0 = g->r0, dr = g->dr, dz = g->dz;
    const double rs = 2.0 * r0 + dr; /* r + r0 */
    const double S = rs * rs + dz * dz;
    const double k2 = 4.0 * r * r0 / S, kp2 = (dr * dr + dz * dz) / S;
    double C[3][4];
    if (k2 < RING_KSPLIT)
        moments_trapezoid(k2, C);
    else
        moments_elliptic(k2, kp2, C);
    /* W[m][n] = 4 S^-(m+1/2) 2^n C[m][n] */
    double W[3][4];
    double sm = 4.0 / sqrt(S);
    for (int m = 0; m < 3; m++) {
        double f = sm;
        for (int n = 0; n < 4; n++) {
            W[m][n] = f * C[m][n];
            f *= 2.0;
        }
        sm /= S;
    }
    const double rr0 = r * r0, dr2 = dr * dr;
    /* single layer */
    o->M[0][0] = r * (W[0][0] - W[0][1] + dr2 * (W[1][0] - W[1][1]) - rr0 * W[1][2]);
    o->M[0][1] = r * dz * (dr * W[1][0] - r * W[1][1]);
    o->M[1][0] = r * dz * (dr * W[1][0] + r0 * W[1][1]);
    o->M[1][1] = r * (W[0][0] + dz * dz * W[1][0]);
    /* double layer: n . xh = e0 + e1 w */
    const double e0 = g->ndx, e1 = g->nr * r0, c = -6.0 * r;
    const double *W5 = W[2];
    o->Q[0][0] = c * (dr2 * e0 * W5[0] + dr2 * (e1 - e0) * W5[1] - (dr2 * e1 + rr0 * e0) * W5[2] -
                      rr0 * e1 * W5[3]);
    o->Q[0][1] = c * dz * (dr * e0 * W5[0] + (dr * e1 - r * e0) * W5[1] - r * e1 * W5[2]);
    o->Q[1][0] = c * dz * (dr * e0 * W5[0] + (dr * e1 + r0 * e0) * W5[1] + r0 * e1 * W5[2]);
    o->Q[1][1] = c * dz * dz * (e0 * W5[0] + e1 * W5[1]);
    o->Q1[0] = c * (dr2 * e0 * W5[0] + (dr2 * e1 - 2.0 * dr * r * e0) * W5[1] +
                    (r * r * e0 - 2.0 * dr * r * e1) * W5[2] + r * r * e1 * W5[3]);
    o->Q1[1] = o->Q[0][1];
}

void ring_kernel_points(double r0, double z0, int n, const double *r, const double *z,
                        const double *nr, const double *nz, double *out)
{
    for (int q = 0; q < n; q++) {
        ring_geom g = {r0, r[q], r[q] - r0, z[q] - z0, nr[q], nz[q], 0.0};
        g.ndx = g.nr * g.dr + g.nz * g.dz;
        ring_out o;
        ring_kernel_eval(&g, &o);
        double *d = out + 10 * (long)q;
        d[0] = o.M[0][0], d[1] = o.M[0][1], d[2] = o.M[1][0], d[3] = o.M[1][1];
        d[4] = o.Q[0][0], d[5] = o.Q[0][1], d[6] = o.Q[1][0], d[7] = o.Q[1][1];
        d[8] = o.Q1[0], d[9] = o.Q1[1];
    }
}
