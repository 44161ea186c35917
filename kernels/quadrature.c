/* quadrature.c -- Gauss rules on [0,1] and on triangles, and the dual-cell
 * sub-triangles (see quadrature.h). */
#include "quadrature.h"

#include <math.h>

/* P_n(z) and P_n'(z) by the three-term recurrence (stable for all n we admit). */
static void legendre(int n, double z, double *p, double *dp)
{
    double p0 = 1.0, p1 = z;
    for (int k = 2; k <= n; k++) {
        double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    *p = p1;
    *dp = n * (z * p1 - p0) / (z * z - 1.0);
}

int gauss_legendre01(int n, double *x, double *w)
{
    if (n < 1 || n > QUAD_GL_MAX)
        return -1;
    for (int i = 0; i < (n + 1) / 2; i++) {
        /* Newton from the classical asymptotic guess for the i-th root */
        double z = cos(QUAD_PI * (i + 0.75) / (n + 0.5)), p, dp;
        for (int it = 0; it < 100; it++) {
            legendre(n, z, &p, &dp);
            double dz = p / dp;
            z -= dz;
            if (fabs(dz) <= 1e-16)
                break;
        }
        legendre(n, z, &p, &dp);
        double wi = 1.0 / ((1.0 - z * z) * dp * dp); /* 2/((1-z^2) P'^2), halved for [0,1] */
        x[i] = 0.5 * (1.0 - z);
        x[n - 1 - i] = 0.5 * (1.0 + z);
        w[i] = w[n - 1 - i] = wi;
    }
    if (n % 2 == 1)
        x[n / 2] = 0.5; /* the middle root is exactly 0 on [-1,1] */
    return 0;
}

/* Symmetric rules.  The orbit parameters solve the moment equations of the
 * triangle (Strang & Fix / Dunavant); the exactness is checked by
 * tests/test_stokes.c (triangle_rules_exact). */
static const double rule1_b[1][3] = {{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}};
static const double rule1_w[1] = {1.0};

static const double rule3_b[3][3] = {
    {2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0},
    {1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0},
    {1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0},
};
static const double rule3_w[3] = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};

#define R6A 0.4459484909159647
#define R6B 0.09157621350977131
static const double rule6_b[6][3] = {
    {R6A, R6A, 1.0 - 2.0 * R6A}, {R6A, 1.0 - 2.0 * R6A, R6A}, {1.0 - 2.0 * R6A, R6A, R6A},
    {R6B, R6B, 1.0 - 2.0 * R6B}, {R6B, 1.0 - 2.0 * R6B, R6B}, {1.0 - 2.0 * R6B, R6B, R6B},
};
#define R6WA 0.22338158967801072
#define R6WB 0.1099517436553226
static const double rule6_w[6] = {R6WA, R6WA, R6WA, R6WB, R6WB, R6WB};

/* degree 5: a = (6 -+ sqrt 15)/21, w = (155 -+ sqrt 15)/1200, centroid 9/40 */
#define R7A 0.10128650732345633
#define R7B 0.47014206410511505
static const double rule7_b[7][3] = {
    {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0},
    {R7A, R7A, 1.0 - 2.0 * R7A}, {R7A, 1.0 - 2.0 * R7A, R7A}, {1.0 - 2.0 * R7A, R7A, R7A},
    {R7B, R7B, 1.0 - 2.0 * R7B}, {R7B, 1.0 - 2.0 * R7B, R7B}, {1.0 - 2.0 * R7B, R7B, R7B},
};
#define R7WA 0.12593918054482717
#define R7WB 0.13239415278850616
static const double rule7_w[7] = {9.0 / 40.0, R7WA, R7WA, R7WA, R7WB, R7WB, R7WB};

#define R12A 0.24928674517093322
#define R12B 0.06308901449149742
#define R12C 0.05314504984483261
#define R12D 0.3103524510337664
#define R12E (1.0 - R12C - R12D)
static const double rule12_b[12][3] = {
    {R12A, R12A, 1.0 - 2.0 * R12A}, {R12A, 1.0 - 2.0 * R12A, R12A}, {1.0 - 2.0 * R12A, R12A, R12A},
    {R12B, R12B, 1.0 - 2.0 * R12B}, {R12B, 1.0 - 2.0 * R12B, R12B}, {1.0 - 2.0 * R12B, R12B, R12B},
    {R12C, R12D, R12E}, {R12C, R12E, R12D}, {R12D, R12C, R12E},
    {R12D, R12E, R12C}, {R12E, R12C, R12D}, {R12E, R12D, R12C},
};
#define R12WA 0.11678627572634216
#define R12WB 0.050844906370199915
#define R12WC 0.08285107561839566
static const double rule12_w[12] = {R12WA, R12WA, R12WA, R12WB, R12WB, R12WB,
                                    R12WC, R12WC, R12WC, R12WC, R12WC, R12WC};

tri_rule tri_rule_get(int n)
{
    switch (n) {
    case 1: return (tri_rule){1, 1, rule1_b, rule1_w};
    case 3: return (tri_rule){3, 2, rule3_b, rule3_w};
    case 6: return (tri_rule){6, 4, rule6_b, rule6_w};
    case 7: return (tri_rule){7, 5, rule7_b, rule7_w};
    case 12: return (tri_rule){12, 6, rule12_b, rule12_w};
    default: return (tri_rule){0, 0, 0, 0};
    }
}

/* Rules on the dual quadrilateral (0,0), (1/2,0), (1/3,1/3), (0,1/2).  The
 * degree-2 and degree-3 rules solve its moment equations with symmetric
 * points inside it and positive weights: the degree-3 rule (two symmetric
 * pairs) is the unique such solution; the degree-2 rule (a diagonal point and
 * a pair) is one member of a one-parameter family.  Exactness is checked by
 * tests/test_stokes.c (quadrilateral_rules_exact). */
static const double quad1_xi[1] = {7.0 / 36.0}, quad1_eta[1] = {7.0 / 36.0}, quad1_w[1] = {1.0};
static const double quad2_xi[2] = {5.0 / 18.0, 1.0 / 9.0}, quad2_eta[2] = {1.0 / 9.0, 5.0 / 18.0};
static const double quad2_w[2] = {0.5, 0.5};
#define Q3D 0.058678827013843235
#define Q3A 0.11627311220239923
#define Q3B 0.34649946231594075
#define Q3WD 0.21389836178617044
#define Q3WP 0.3930508191069148
static const double quad3_xi[3] = {Q3D, Q3A, Q3B}, quad3_eta[3] = {Q3D, Q3B, Q3A};
static const double quad3_w[3] = {Q3WD, Q3WP, Q3WP};
#define Q4A 0.3661803126357629
#define Q4B 0.13755801801341863
#define Q4C 0.027195092146284128
#define Q4D 0.18701529515325002
#define Q4WA 0.30166086832317396
#define Q4WC 0.19833913167682607
static const double quad4_xi[4] = {Q4A, Q4B, Q4C, Q4D}, quad4_eta[4] = {Q4B, Q4A, Q4D, Q4C};
static const double quad4_w[4] = {Q4WA, Q4WA, Q4WC, Q4WC};

quad_rule quad_rule_get(int n)
{
    switch (n) {
    case 1: return (quad_rule){1, 1, quad1_xi, quad1_eta, quad1_w};
    case 2: return (quad_rule){2, 1, quad2_xi, quad2_eta, quad2_w};
    case 3: return (quad_rule){3, 2, quad3_xi, quad3_eta, quad3_w};
    case 4: return (quad_rule){4, 3, quad4_xi, quad4_eta, quad4_w};
    default: return (quad_rule){0, 0, 0, 0, 0};
    }
}

void dual_subtriangle(const double *v0, const double *v1, const double *v2, int k, int s,
                      double S[3][3])
{
    const double *v[3] = {v0, v1, v2};
    const double *a = v[k], *b = v[(k + 1) % 3], *c = v[(k + 2) % 3];
    for (int d = 0; d < 3; d++) {
        double cen = (a[d] + b[d] + c[d]) / 3.0;
        S[0][d] = a[d];
        if (s == 0) {
            S[1][d] = 0.5 * (a[d] + b[d]);
            S[2][d] = cen;
        } else {
            S[1][d] = cen;
            S[2][d] = 0.5 * (c[d] + a[d]);
        }
    }
}

double quad_tri_area(const double S[3][3])
{
    double e1[3], e2[3];
    for (int d = 0; d < 3; d++) {
        e1[d] = S[1][d] - S[0][d];
        e2[d] = S[2][d] - S[0][d];
    }
    double cx = e1[1] * e2[2] - e1[2] * e2[1];
    double cy = e1[2] * e2[0] - e1[0] * e2[2];
    double cz = e1[0] * e2[1] - e1[1] * e2[0];
    return 0.5 * sqrt(cx * cx + cy * cy + cz * cz);
}

double quad_tri_size(const double S[3][3])
{
    double h2 = 0.0;
    for (int e = 0; e < 3; e++) {
        const double *p = S[e], *q = S[(e + 1) % 3];
        double l2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                    (p[2] - q[2]) * (p[2] - q[2]);
        if (l2 > h2)
            h2 = l2;
    }
    return sqrt(h2);
}
