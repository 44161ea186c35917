/* sheet_elastic_ref.c -- reference twins of the sheet kernels: plain serial
 * loops, direct scatter, and where possible a formulation independent of the
 * tuned one, so that agreement tests the algebra and not only the loops.
 * Contract: sheet_elastic.h. */
#include "sheet_elastic.h"

#include <math.h>
#include <string.h>

static void edge_vectors(const double *x, const int *t, double e1[3], double e2[3])
{
    for (int i = 0; i < 3; i++) {
        e1[i] = x[3 * t[1] + i] - x[3 * t[0] + i];
        e2[i] = x[3 * t[2] + i] - x[3 * t[0] + i];
    }
}

static double dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Metric form of one Skalak triangle.  With D = [e1 e2] (3x2) and the Gram
 * matrices G = D^T D (current) and Gr (reference), C is similar to
 * Gr^{-1} G, so tr C = tr(Gr^{-1} G) and det C = det G / det Gr, in no
 * particular frame.  Derivatives with respect to D:
 *   d tr(Gr^{-1} G)/dD = 2 D Gr^{-1},  d det G/dD = 2 D adj G.
 * Outputs: M = dw/dD D-coefficients, i.e. dw/dD = D M with
 *   M = 2 w1 Gr^{-1} + 2 w2 adj(G)/det Gr,  w1 = dw/dI1, w2 = dw/dI2,
 * and returns w; *Ar = reference area, *delta = current/reference area. */
static double skalak_metric(const double *e1, const double *e2, const double *E1,
                            const double *E2, double kS, double kA, double M[2][2], double *Ar,
                            double *delta)
{
    double Gr11 = dot(E1, E1), Gr12 = dot(E1, E2), Gr22 = dot(E2, E2);
    double G11 = dot(e1, e1), G12 = dot(e1, e2), G22 = dot(e2, e2);
    double detGr = Gr11 * Gr22 - Gr12 * Gr12;
    double detG = G11 * G22 - G12 * G12;
    double trC = (Gr22 * G11 - 2.0 * Gr12 * G12 + Gr11 * G22) / detGr;
    double detC = detG / detGr;
    double I1 = trC - 2.0, I2 = detC - 1.0;
    double w1 = kS / 6.0 * (I1 + 1.0);   /* dw/dI1 */
    double w2 = (kA * I2 - kS) / 6.0;    /* dw/dI2 */
    M[0][0] = 2.0 * (w1 * Gr22 + w2 * G22) / detGr;
    M[1][1] = 2.0 * (w1 * Gr11 + w2 * G11) / detGr;
    M[0][1] = M[1][0] = -2.0 * (w1 * Gr12 + w2 * G12) / detGr;
    *Ar = 0.5 * sqrt(detGr);
    *delta = sqrt(detC);
    return kS / 12.0 * (I1 * I1 + 2.0 * I1 - 2.0 * I2) + kA / 12.0 * I2 * I2;
}

void skalak_energy_forces_ref(const skalak_tris *s, const double *x, double kS, double kA,
                              double *force, double *energy)
{
    memset(force, 0, (size_t)3 * s->nv * sizeof *force);
    double E = 0.0;
    for (int t = 0; t < s->nt; t++) {
        const int *v = s->tri + 3 * t;
        double e1[3], e2[3], E1[3], E2[3], M[2][2], Ar, delta;
        edge_vectors(x, v, e1, e2);
        edge_vectors(s->x_ref, v, E1, E2);
        double w = skalak_metric(e1, e2, E1, E2, kS, kA, M, &Ar, &delta);
        E += Ar * w;
        for (int i = 0; i < 3; i++) {
            /* dW/dD = Ar D M: columns are dW/dx1 and dW/dx2 */
            double g1 = Ar * (e1[i] * M[0][0] + e2[i] * M[1][0]);
            double g2 = Ar * (e1[i] * M[0][1] + e2[i] * M[1][1]);
            force[3 * v[1] + i] -= g1;
            force[3 * v[2] + i] -= g2;
            force[3 * v[0] + i] += g1 + g2;
        }
    }
    if (energy)
        *energy = E;
}

/* Kirchhoff stress tau = (dw/dF) F^T = (dw/dD) D^T = D M D^T (frame free),
 * Cauchy stress T = tau / Delta. */
void skalak_stress_ref(const skalak_tris *s, const double *x, double kS, double kA, double *T)
{
    for (int t = 0; t < s->nt; t++) {
        const int *v = s->tri + 3 * t;
        double e1[3], e2[3], E1[3], E2[3], M[2][2], Ar, delta;
        edge_vectors(x, v, e1, e2);
        edge_vectors(s->x_ref, v, E1, E2);
        (void)skalak_metric(e1, e2, E1, E2, kS, kA, M, &Ar, &delta);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double DMi0 = e1[i] * M[0][0] + e2[i] * M[1][0];
                double DMi1 = e1[i] * M[0][1] + e2[i] * M[1][1];
                T[9 * t + 3 * i + j] = (DMi0 * e1[j] + DMi1 * e2[j]) / delta;
            }
    }
}

/* Unnormalised normal N = (b - a) x (c - a) of triangle (a, b, c). */
static void tri_normal(const double *x, int a, int b, int c, double N[3], double e1[3],
                       double e2[3])
{
    for (int i = 0; i < 3; i++) {
        e1[i] = x[3 * b + i] - x[3 * a + i];
        e2[i] = x[3 * c + i] - x[3 * a + i];
    }
    N[0] = e1[1] * e2[2] - e1[2] * e2[1];
    N[1] = e1[2] * e2[0] - e1[0] * e2[2];
    N[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

/* Add s * (dN/dx)^T g to the force on triangle (a, b, c): for a vector g,
 * g . dN = (e2 x g) . db + (g x e1) . dc - (both) . da. */
static void add_normal_pullback(double *force, int a, int b, int c, const double *e1,
                                const double *e2, const double *g, double s)
{
    double fb[3] = {e2[1] * g[2] - e2[2] * g[1], e2[2] * g[0] - e2[0] * g[2],
                    e2[0] * g[1] - e2[1] * g[0]};
    double fc[3] = {g[1] * e1[2] - g[2] * e1[1], g[2] * e1[0] - g[0] * e1[2],
                    g[0] * e1[1] - g[1] * e1[0]};
    for (int i = 0; i < 3; i++) {
        force[3 * b + i] += s * fb[i];
        force[3 * c + i] += s * fc[i];
        force[3 * a + i] -= s * (fb[i] + fc[i]);
    }
}

/* One hinge: E = k (1 - n1 . n2); -dE/dx = k d(n1 . n2)/dx with
 * d(n1 . n2)/dN1 = (n2 - (n1 . n2) n1)/|N1| and likewise for N2. */
void bending_energy_forces_ref(const bending_hinges *b, const double *x, double kb,
                               double *force, double *energy)
{
    memset(force, 0, (size_t)3 * b->nv * sizeof *force);
    double E = 0.0;
    for (int e = 0; e < b->nh; e++) {
        const int *h = b->hinge + 4 * e;
        double N1[3], N2[3], a1[3], a2[3], c1[3], c2[3];
        tri_normal(x, h[0], h[1], h[2], N1, a1, a2);
        tri_normal(x, h[1], h[0], h[3], N2, c1, c2);
        double l1 = sqrt(dot(N1, N1)), l2 = sqrt(dot(N2, N2));
        double n1[3], n2[3];
        for (int i = 0; i < 3; i++) {
            n1[i] = N1[i] / l1;
            n2[i] = N2[i] / l2;
        }
        double c = dot(n1, n2);
        double k = BENDING_K_OVER_KB * kb;
        E += k * (1.0 - c);
        double g1[3], g2[3];
        for (int i = 0; i < 3; i++) {
            g1[i] = (n2[i] - c * n1[i]) / l1;
            g2[i] = (n1[i] - c * n2[i]) / l2;
        }
        add_normal_pullback(force, h[0], h[1], h[2], a1, a2, g1, k);
        add_normal_pullback(force, h[1], h[0], h[3], c1, c2, g2, k);
    }
    if (energy)
        *energy = E;
}
