/* wrinkles.c -- mesh-scale ripples of the sheet (include/wrinkles.h). */
#include "wrinkles.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Least-squares fit of z over the basis functions phi (n x nb, row-major)
 * by LAPACK's QR (dgels), and replacement of z by its residual.  0, or 1
 * on failure. */
static int remove_fit(int n, int nb, const double *phi, double *z)
{
    double *A = malloc(sizeof(double) * (size_t)n * nb), *c = malloc(sizeof(double) * (size_t)n);
    if (!A || !c) {
        free(A), free(c);
        return 1;
    }
    memcpy(A, phi, sizeof(double) * (size_t)n * nb);
    memcpy(c, z, sizeof(double) * (size_t)n);
    int bad = LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', n, nb, 1, A, nb, c, 1) != 0;
    if (!bad)
        for (int i = 0; i < n; i++)
            for (int a = 0; a < nb; a++)
                z[i] -= c[a] * phi[(size_t)i * nb + a];
    free(A), free(c);
    return bad;
}

/* Basis of the smooth part at (s, angle): (1, s, s^2) times (1, cos m a,
 * sin m a) for m = 1 .. mmax; nb = 3 (2 mmax + 1) values into phi. */
static void smooth_basis(double s, double ang, int mmax, double *phi)
{
    int nm = 2 * mmax + 1;
    double rb[3] = {1, s, s * s};
    for (int p = 0; p < 3; p++) {
        phi[p * nm] = rb[p];
        for (int m = 1; m <= mmax; m++) {
            phi[p * nm + 2 * m - 1] = rb[p] * cos(m * ang);
            phi[p * nm + 2 * m] = rb[p] * sin(m * ang);
        }
    }
}

/* Residual of z (n values at (s, ang)) after the least-squares smooth part
 * with modes up to mmax -> res.  0, or 1 on failure. */
static int residual_after(int n, const double *s, const double *ang, const double *z, int mmax,
                          double *res)
{
    int nb = 3 * (2 * mmax + 1);
    double *phi = malloc(sizeof(double) * (size_t)n * nb);
    if (!phi)
        return 1;
    for (int i = 0; i < n; i++) {
        smooth_basis(s[i], ang[i], mmax, phi + (size_t)i * nb);
        res[i] = z[i];
    }
    int bad = remove_fit(n, nb, phi, res);
    free(phi);
    return bad;
}

int sheet_ripples(const mesh *sheet, const double *xs, const double centre[2], double r_in,
                  double r_out, double h, ripple_report *out)
{
    memset(out, 0, sizeof *out);
    out->r_in = r_in;
    out->r_out = r_out;
    int n = 0;
    for (int v = 0; v < sheet->nv; v++) {
        double r = hypot(xs[3 * v] - centre[0], xs[3 * v + 1] - centre[1]);
        n += r > r_in && r < r_out;
    }
    out->nvert = n;
    double rm = 0.5 * (r_in + r_out);
    /* short waves: lambda = 2 pi rm / m <= 4 h */
    int m_cut = (int)ceil(2 * M_PI * rm / (4 * h));
    if (m_cut < 6)
        m_cut = 6;
    out->m_cut = m_cut;
    /* the smooth fit needs clearly more points than its 3 (2 m_cut - 1) terms */
    if (n < 24 || n < 6 * (2 * m_cut - 1))
        return 1;
    double *s = malloc(sizeof(double) * (size_t)n), *ang = malloc(sizeof(double) * (size_t)n);
    double *z = malloc(sizeof(double) * (size_t)n), *r4 = malloc(sizeof(double) * (size_t)n);
    double *rc = malloc(sizeof(double) * (size_t)n);
    if (!s || !ang || !z || !r4 || !rc) {
        free(s), free(ang), free(z), free(r4), free(rc);
        return 1;
    }
    int i = 0;
    double zmin = INFINITY, zmax = -INFINITY;
    for (int v = 0; v < sheet->nv; v++) {
        double dx = xs[3 * v] - centre[0], dy = xs[3 * v + 1] - centre[1];
        double r = hypot(dx, dy);
        if (!(r > r_in && r < r_out))
            continue;
        ang[i] = atan2(dy, dx);
        s[i] = (r - rm) / (r_out - r_in);
        z[i] = xs[3 * v + 2];
        zmin = fmin(zmin, z[i]);
        zmax = fmax(zmax, z[i]);
        i++;
    }
    out->z_span = zmax - zmin;
    /* smooth up to m = 4 (the square sheet, a uniaxial stretch), and up to
     * m_cut - 1 (every wave longer than 4 edges): what the second leaves is
     * mesh-scale, what the two differ by is the long-wave part */
    int bad = residual_after(n, s, ang, z, 4, r4) || residual_after(n, s, ang, z, m_cut - 1, rc);
    if (!bad) {
        double hi = 0, mid = 0;
        for (int k = 0; k < n; k++) {
            hi += rc[k] * rc[k];
            mid += (r4[k] - rc[k]) * (r4[k] - rc[k]);
        }
        out->amplitude = sqrt(hi / n);
        out->smooth_rms = sqrt(mid / n);
    }
    free(s), free(ang), free(z), free(r4), free(rc);
    return bad;
}
