/* freedrop.c -- spherical-harmonic perturbation and its decay measurement. */
#include "freedrop.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

#include "vec3.h"

double legendre_p(int l, double x)
{
    double p0 = 1.0, p1 = x;
    if (l == 0)
        return p0;
    for (int k = 2; k <= l; k++) {
        double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    return p1;
}

double freedrop_rate_theory(int l, double eta, double a)
{
    /* Stokes drop with a passive outer phase (Lamb; Chandrasekhar):
     * s_l = gamma/(eta a) l(l+2)(2l+1)/(2(2l^2+4l+3)) -- l=2: 20/19, l=3: 35/22 */
    double L = l;
    return L * (L + 2) * (2 * L + 1) / (2 * (2 * L * L + 4 * L + 3)) / (eta * a);
}

/* Centre of the enclosed volume: sum over the tetrahedra (0, a, b, c) of
 * their centroids weighted by their signed volumes.  The vertex mean would
 * not do: gmsh spheres are not uniformly sampled, and its offset (~0.03)
 * shows up as a spurious P_2 of order offset^2. */
static void centroid(const mesh *m, const double *x, double c[3])
{
    double V = 0;
    c[0] = c[1] = c[2] = 0;
    for (int t = 0; t < m->nt; t++) {
        const double *a = x + 3 * m->tri[3 * t], *b = x + 3 * m->tri[3 * t + 1],
                     *d = x + 3 * m->tri[3 * t + 2];
        double v = (a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) +
                    a[2] * (b[0] * d[1] - b[1] * d[0])) / 6.0;
        V += v;
        for (int k = 0; k < 3; k++)
            c[k] += v * (a[k] + b[k] + d[k]) / 4.0;
    }
    for (int k = 0; k < 3; k++)
        c[k] /= V;
}

void freedrop_perturb(const mesh *m, double *x, int l, double A, double a)
{
    for (int i = 0; i < m->nv; i++) {
        double *r = x + 3 * i;
        double len = vnorm(r);
        double rad = a * (1.0 + A * legendre_p(l, r[2] / len));
        for (int k = 0; k < 3; k++)
            r[k] *= rad / len;
    }
    double c[3];
    centroid(m, x, c);
    double s = cbrt(4.0 * M_PI * a * a * a / 3.0 / mesh_volume(m, x));
    for (int i = 0; i < m->nv; i++)
        for (int k = 0; k < 3; k++)
            x[3 * i + k] = c[k] + s * (x[3 * i + k] - c[k]);
}

double freedrop_amplitude(const mesh *m, const double *x, int l)
{
    /* Least squares r_i = r0 + b.n_i + a r0 P_l(cos theta_i) over the vertices
     * (n_i the unit direction from the centroid; b absorbs an offset of the
     * vertex centroid from the drop's centre).  A quadrature-weighted
     * projection onto P_l would mix in the mesh's own non-uniformity
     * (several percent on gmsh spheres); the fit only asks for the shape
     * that the vertices sample. */
    double c[3];
    centroid(m, x, c);
    /* the design matrix (nv x 5) and the radii, solved by QR (dgels) */
    double *Phi = malloc(sizeof(double) * 6 * (size_t)m->nv);
    if (!Phi)
        return NAN;
    double *rad = Phi + 5 * (size_t)m->nv;
    for (int i = 0; i < m->nv; i++) {
        const double *q = x + 3 * i;
        double d[3] = {q[0] - c[0], q[1] - c[1], q[2] - c[2]};
        double r = vnorm(d);
        double phi[5] = {1.0, d[0] / r, d[1] / r, d[2] / r, legendre_p(l, d[2] / r)};
        for (int a = 0; a < 5; a++)
            Phi[5 * (size_t)i + a] = phi[a];
        rad[i] = r;
    }
    int bad = m->nv < 5 || LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', m->nv, 5, 1, Phi, 5, rad, 1) != 0;
    double amp = bad ? NAN : rad[4] / rad[0];
    free(Phi);
    return amp;
}

double fit_exponential_rate(int n, const double *t, const double *a, double *rms)
{
    double st = 0, sy = 0, stt = 0, sty = 0;
    for (int k = 0; k < n; k++) {
        double y = log(fabs(a[k]));
        st += t[k];
        sy += y;
        stt += t[k] * t[k];
        sty += t[k] * y;
    }
    double slope = (n * sty - st * sy) / (n * stt - st * st);
    double icpt = (sy - slope * st) / n;
    if (rms) {
        double e = 0;
        for (int k = 0; k < n; k++) {
            double d = log(fabs(a[k])) - (icpt + slope * t[k]);
            e += d * d;
        }
        *rms = sqrt(e / n);
    }
    return -slope;
}
