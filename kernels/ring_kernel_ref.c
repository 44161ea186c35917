/* ring_kernel_ref.c -- reference twin of ring_kernel.c: the Cartesian Oseen
 * tensor and stresslet contracted with the meridian basis vectors and
 * integrated over the azimuth by adaptive Gauss-Kronrod (7-15), with no
 * elliptic integrals and no moment algebra.  Slow and obviously right; the
 * tests compare the tuned kernel with it (tests/test_ring_kernel.c). */
#include "ring_kernel.h"

#include <math.h>

#define RK_PI 3.14159265358979323846
#define NV 10

/* the ten integrands at azimuth phi (both halves: the integrand is even) */
static void integrand(const ring_geom *g, double phi, double *f)
{
    double c = cos(phi), s = sin(phi), hs = sin(0.5 * phi);
    double w = 2.0 * hs * hs; /* 1 - cos phi without cancellation */
    double xh[3] = {g->dr - g->r * w, g->r * s, g->dz};
    double rho2 = g->dr * g->dr + g->dz * g->dz + 2.0 * g->r * g->r0 * w;
    double rho = sqrt(rho2), ir3 = 1.0 / (rho2 * rho), ir5 = ir3 / rho2;
    double e_t[2][3] = {{1, 0, 0}, {0, 0, 1}};   /* e_r, e_z at the target */
    double e_s[2][3] = {{c, s, 0}, {0, 0, 1}};   /* e_r(phi), e_z on the ring */
    double ex[3] = {1, 0, 0};
    double xn = g->ndx + g->nr * g->r0 * w;      /* n(phi) . xh */
    double O[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            O[i][j] = (i == j ? 1.0 / rho : 0.0) + xh[i] * xh[j] * ir3;
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            double m = 0, t = 0, xa = 0, xb = 0;
            for (int i = 0; i < 3; i++) {
                xa += e_t[a][i] * xh[i];
                xb += e_s[b][i] * xh[i];
                for (int j = 0; j < 3; j++)
                    m += e_t[a][i] * O[i][j] * e_s[b][j];
            }
            t = -6.0 * xb * xa * xn * ir5;
            f[2 * a + b] = g->r * m;
            f[4 + 2 * a + b] = g->r * t;
        }
    for (int a = 0; a < 2; a++) {
        double xa = 0, xe = 0;
        for (int i = 0; i < 3; i++) {
            xa += e_t[a][i] * xh[i];
            xe += ex[i] * xh[i];
        }
        f[8 + a] = g->r * (-6.0 * xe * xa * xn * ir5);
    }
}

static const double xgk[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                              0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                              0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                              0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
static const double wgk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                              0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                              0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                              0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double wg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                             0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

static void gk15(const ring_geom *g, double a, double b, double *res, double *err)
{
    double hl = 0.5 * (b - a), cen = 0.5 * (a + b), f[NV], k[NV] = {0}, gs[NV] = {0};
    for (int j = 0; j < 8; j++) {
        int np = j == 7 ? 1 : 2;
        for (int sgn = 0; sgn < np; sgn++) {
            integrand(g, cen + (sgn ? -1 : 1) * hl * xgk[j], f);
            for (int v = 0; v < NV; v++) {
                k[v] += wgk[j] * f[v];
                if (j % 2 == 1)
                    gs[v] += wg[j / 2] * f[v];
            }
        }
    }
    *err = 0;
    for (int v = 0; v < NV; v++) {
        res[v] = hl * k[v];
        *err = fmax(*err, fabs(hl * (k[v] - gs[v])));
    }
}

static void adapt(const ring_geom *g, double a, double b, double tol, int depth, double *acc)
{
    double res[NV], err;
    gk15(g, a, b, res, &err);
    if (err > tol && depth < 30) {
        double m = 0.5 * (a + b);
        adapt(g, a, m, tol, depth + 1, acc);
        adapt(g, m, b, tol, depth + 1, acc);
        return;
    }
    for (int v = 0; v < NV; v++)
        acc[v] += res[v];
}

void ring_kernel_eval_ref(const ring_geom *g, double tol, ring_out *o)
{
    /* absolute tolerance from a first coarse pass; the integrand is even in
     * phi and peaks at phi = 0, so split [0, pi] geometrically toward 0 */
    double coarse[NV] = {0}, acc[NV] = {0}, e;
    gk15(g, 0.0, RK_PI, coarse, &e);
    double scale = 0;
    for (int v = 0; v < NV; v++)
        scale = fmax(scale, fabs(coarse[v]));
    double hi = RK_PI;
    for (int lev = 0; lev < 40 && hi > 1e-14; lev++) {
        double lo = lev == 39 ? 0.0 : 0.25 * hi;
        adapt(g, lo, hi, tol * scale, 0, acc);
        hi = lo;
    }
    if (hi > 0)
        adapt(g, 0.0, hi, tol * scale, 0, acc);
    for (int a = 0; a < 2; a++) {
        for (int b = 0; b < 2; b++) {
            o->M[a][b] = 2.0 * acc[2 * a + b];
            o->Q[a][b] = 2.0 * acc[4 + 2 * a + b];
        }
        o->Q1[a] = 2.0 * acc[8 + a];
    }
}
