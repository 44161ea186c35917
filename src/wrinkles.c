/* wrinkles.c -- mesh-scale ripples of the sheet (include/wrinkles.h). */
#include "wrinkles.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Solve the n x n system A x = b in place (Gaussian elimination with
 * partial pivoting); 1 if singular. */
static int solve_dense(int n, double *A, double *b)
{
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(A[r * n + c]) > fabs(A[p * n + c]))
                p = r;
        if (fabs(A[p * n + c]) < 1e-300)
            return 1;
        if (p != c) {
            for (int k = 0; k < n; k++) {
                double t = A[c * n + k];
                A[c * n + k] = A[p * n + k];
                A[p * n + k] = t;
            }
            double t = b[c];
            b[c] = b[p];
            b[p] = t;
        }
        for (int r = c + 1; r < n; r++) {
            double f = A[r * n + c] / A[c * n + c];
            for (int k = c; k < n; k++)
                A[r * n + k] -= f * A[c * n + k];
            b[r] -= f * b[c];
        }
    }
    for (int c = n - 1; c >= 0; c--) {
        for (int k = c + 1; k < n; k++)
            b[c] -= A[c * n + k] * b[k];
        b[c] /= A[c * n + c];
    }
    return 0;
}

/* Least-squares fit of z over the basis functions phi (nb per point) and
 * replacement of z by its residual. */
static int remove_fit(int n, int nb, const double *phi, double *z)
{
    double *A = calloc((size_t)nb * nb, sizeof *A), *r = calloc((size_t)nb, sizeof *r);
    if (!A || !r) {
        free(A), free(r);
        return 1;
    }
    for (int i = 0; i < n; i++)
        for (int a = 0; a < nb; a++) {
            r[a] += phi[i * nb + a] * z[i];
            for (int b = 0; b < nb; b++)
                A[a * nb + b] += phi[i * nb + a] * phi[i * nb + b];
        }
    int bad = solve_dense(nb, A, r);
    if (!bad)
        for (int i = 0; i < n; i++)
            for (int a = 0; a < nb; a++)
                z[i] -= r[a] * phi[i * nb + a];
    free(A), free(r);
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
    if (n < 24)
        return 1;
    double rm = 0.5 * (r_in + r_out);
    /* short waves: lambda = 2 pi rm / m <= 4 h */
    int m_cut = (int)ceil(2 * M_PI * rm / (4 * h));
    int m_max = n / 2 - 1;
    if (m_cut < 6)
        m_cut = 6;
    out->m_cut = m_cut;
    /* smooth part: 1, r, r^2 times (1, cos m phi, sin m phi for m <= 4) */
    enum { NR = 3, NM = 9, NB = NR * NM };
    double *phi = malloc(sizeof(double) * (size_t)n * NB), *z = malloc(sizeof(double) * (size_t)n);
    double *ang = malloc(sizeof(double) * (size_t)n);
    if (!phi || !z || !ang) {
        free(phi), free(z), free(ang);
        return 1;
    }
    int i = 0;
    double zmin = INFINITY, zmax = -INFINITY;
    for (int v = 0; v < sheet->nv; v++) {
        double dx = xs[3 * v] - centre[0], dy = xs[3 * v + 1] - centre[1];
        double r = hypot(dx, dy);
        if (!(r > r_in && r < r_out))
            continue;
        double a = atan2(dy, dx), s = (r - rm) / (r_out - r_in);
        double rb[NR] = {1, s, s * s}, mb[NM] = {1};
        for (int m = 1; m <= 4; m++) {
            mb[2 * m - 1] = cos(m * a);
            mb[2 * m] = sin(m * a);
        }
        for (int p = 0; p < NR; p++)
            for (int q = 0; q < NM; q++)
                phi[i * NB + p * NM + q] = rb[p] * mb[q];
        z[i] = xs[3 * v + 2];
        ang[i] = a;
        zmin = fmin(zmin, z[i]);
        zmax = fmax(zmax, z[i]);
        i++;
    }
    out->z_span = zmax - zmin;
    int bad = remove_fit(n, NB, phi, z);
    if (!bad) {
        /* the residual's azimuthal content: projections on cos/sin m phi
         * (the vertices are roughly uniform in angle) */
        double hi = 0, mid = 0;
        for (int m = 5; m <= m_max; m++) {
            double c = 0, sn = 0;
            for (int k = 0; k < n; k++) {
                c += z[k] * cos(m * ang[k]);
                sn += z[k] * sin(m * ang[k]);
            }
            c *= 2.0 / n;
            sn *= 2.0 / n;
            double p2 = 0.5 * (c * c + sn * sn); /* mean square of that mode */
            if (m >= m_cut)
                hi += p2;
            else
                mid += p2;
        }
        out->amplitude = sqrt(hi);
        out->smooth_rms = sqrt(mid);
    }
    free(phi), free(z), free(ang);
    return bad;
}
