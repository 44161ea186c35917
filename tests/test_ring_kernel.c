/* test_ring_kernel.c -- the ring Stokeslet and stresslet (kernels/
 * ring_kernel.c) against their reference twin, the elliptic integrals
 * against Legendre's relation and their k -> 1 expansions, the self-element
 * quadrature against a much finer rule, and two classic validations of the
 * assembled operators (src/axisym_bem.c) on the unit sphere: the Stokes drag
 * 6 pi eta a U of a translating sphere (single layer), and the interior
 * boundary-integral identity CY u = X f for the exact flow of an exterior
 * Stokeslet (single + double layer), each with its observed order. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "axisym_bem.h"
#include "ring_kernel.h"
#include "testutil.h"

#define ETA (1.0 / 396)
#define TWIN_TOL 1e-13

static void elliptic_checks(void)
{
    /* Legendre's relation E K' + E' K - K K' = pi/2 over k^2 in (0, 1) */
    double worst = 0;
    for (int j = 1; j < 200; j++) {
        double k2 = j / 200.0, K, E, Kp, Ep;
        ring_elliptic_KE(1 - k2, &K, &E);
        ring_elliptic_KE(k2, &Kp, &Ep);
        worst = fmax(worst, fabs(E * Kp + Ep * K - K * Kp - M_PI / 2) / (M_PI / 2));
    }
    double K, E;
    ring_elliptic_KE(0.5, &K, &E); /* K, E at k^2 = 1/2 (Gamma(1/4)^2 / (4 sqrt(pi)) ...) */
    double e_half = fmax(fabs(K / 1.8540746773013719 - 1), fabs(E / 1.3506438810476755 - 1));
    /* k' -> 0: K = L + (k'^2/4)(L - 1) + O(k'^4 L), E = 1 + (k'^2/2)(L - 1/2) + ..., L = log(4/k') */
    double kp2 = 1e-12, L = log(4 / sqrt(kp2));
    ring_elliptic_KE(kp2, &K, &E);
    double e_lim = fmax(fabs(K / (L + 0.25 * kp2 * (L - 1)) - 1), fabs(E / (1 + 0.5 * kp2 * (L - 0.5)) - 1));
    check(worst < 1e-14 && e_half < 1e-15 && e_lim < 1e-15, "elliptic_integrals_to_1e-15",
          "Legendre's relation worst %.1e over 199 k^2; K, E at k^2 = 1/2 %.1e; at k'^2 = 1e-12 "
          "against the expansion %.1e",
          worst, e_half, e_lim);
}

/* tuned kernel against the twin over targets on and off the axis, sources
 * from far to 1e-5 away, in several directions, with meridian-like normals */
static void kernel_vs_twin(void)
{
    double r0s[] = {0.0, 0.05, 0.6, 1.0}, dists[] = {3.0, 1.0, 0.3, 0.05, 1e-2, 1e-3, 1e-5};
    double worst = 0, worst_split = 0;
    int n = 0;
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 7; b++)
            for (int c = 0; c < 6; c++) {
                double ang = 0.3 + c * M_PI / 3, r0 = r0s[a], dd = dists[b];
                ring_geom g;
                g.r0 = r0;
                g.dr = dd * cos(ang);
                g.r = r0 + g.dr;
                g.dz = dd * sin(ang);
                if (g.r <= 0)
                    continue;
                /* a normal perpendicular to the chord, tilted a little: n . dx small */
                double t = ang + M_PI / 2 + 0.2;
                g.nr = cos(t), g.nz = sin(t);
                g.ndx = g.nr * g.dr + g.nz * g.dz;
                ring_out o, p;
                ring_kernel_eval(&g, &o);
                ring_kernel_eval_ref(&g, TWIN_TOL, &p);
                const double *x = &o.M[0][0], *y = &p.M[0][0];
                double sc = 0, e = 0;
                for (int v = 0; v < 10; v++)
                    sc = fmax(sc, fabs(y[v]));
                for (int v = 0; v < 10; v++)
                    e = fmax(e, fabs(x[v] - y[v]) / sc);
                worst = fmax(worst, e);
                n++;
            }
    /* both sides of the K/E / trapezoid switch at k^2 = RING_KSPLIT */
    for (int s = -1; s <= 1; s += 2) {
        double k2 = RING_KSPLIT * (1 + s * 1e-9), r0 = 1.0, dz = 0.4;
        /* 4 r r0 / ((r + r0)^2 + dz^2) = k2: solve for r */
        double A = k2, B = 2 * k2 * r0 - 4 * r0, C = k2 * (r0 * r0 + dz * dz);
        double r = (-B - sqrt(B * B - 4 * A * C)) / (2 * A);
        ring_geom g = {r0, r, r - r0, dz, 0.6, 0.8, 0};
        g.ndx = g.nr * g.dr + g.nz * g.dz;
        ring_out o, p;
        ring_kernel_eval(&g, &o);
        ring_kernel_eval_ref(&g, TWIN_TOL, &p);
        const double *x = &o.M[0][0], *y = &p.M[0][0];
        double sc = 0;
        for (int v = 0; v < 10; v++)
            sc = fmax(sc, fabs(y[v]));
        for (int v = 0; v < 10; v++)
            worst_split = fmax(worst_split, fabs(x[v] - y[v]) / sc);
    }
    /* the twin accepts ~tens of Gauss-Kronrod intervals, each within TWIN_TOL of the scale */
    check(worst < 100 * TWIN_TOL && worst_split < 100 * TWIN_TOL, "ring_kernel_matches_twin",
          "%d geometries: largest difference %.1e of the largest component (at the K/E switch "
          "%.1e; twin tolerance %.0e)",
          n, worst, worst_split, TWIN_TOL);
}

/* nodes of the unit sphere (uniform in the polar angle), optionally a P_2 spheroid */
static double *sphere_nodes(int N, double eps)
{
    double *x = malloc(sizeof(double) * 2 * (N + 1));
    for (int i = 0; i <= N; i++) {
        double th = M_PI * i / N, R = 1 + eps * 0.5 * (3 * cos(th) * cos(th) - 1);
        x[2 * i] = (i == 0 || i == N) ? 0.0 : R * sin(th);
        x[2 * i + 1] = R * cos(th);
    }
    return x;
}

static int sphere_bem(ax_bem *b, int N)
{
    ds_err err = {0};
    int ends[1][2] = {{AX_END_AXIS, AX_END_AXIS}};
    return ax_bem_init(b, 1, &N, (const int(*)[2])ends, ETA, &err);
}

static double max_diff(int n, const double *a, const double *b, double *scale)
{
    double e = 0, s = 0;
    for (int k = 0; k < n; k++)
        e = fmax(e, fabs(a[k] - b[k])), s = fmax(s, fabs(b[k]));
    *scale = s;
    return e;
}

static void self_quadrature(void)
{
    int N = 32, n2 = 2 * (N + 1);
    size_t sz = sizeof(double) * n2 * n2;
    double *X[3], *C[3];
    for (int k = 0; k < 3; k++)
        X[k] = malloc(sz), C[k] = malloc(sz);
    double *x = sphere_nodes(N, 0.2);
    ds_err err = {0};
    for (int k = 0; k < 3; k++) {
        ax_bem b;
        sphere_bem(&b, N);
        if (k == 0)
            ax_bem_set_grading(&b, AX_GRADE_MAX_LEVELS, 30, &err); /* reference */
        if (k == 2)
            b.subtract = 0;
        ax_bem_assemble(&b, x, X[k], C[k], &err);
        ax_bem_free(&b);
    }
    double sx, sc;
    double ex = max_diff(n2 * n2, X[1], X[0], &sx), ec = max_diff(n2 * n2, C[1], C[0], &sc);
    double ex0 = max_diff(n2 * n2, X[2], X[0], &sx);
    check(ex / sx < 1e-12 && ec / sc < 1e-12 && ex < ex0, "self_element_quadrature_converged",
          "default graded rule against %d levels x 30 points, P_2 spheroid, 32 elements: X %.1e, "
          "CY %.1e of the largest entry; without the log subtraction X %.1e",
          AX_GRADE_MAX_LEVELS, ex / sx, ec / sc, ex0 / sx);
    for (int k = 0; k < 3; k++)
        free(X[k]), free(C[k]);
    free(x);
}

/* Translating sphere: the exterior single layer -U = X f has the uniform
 * traction f = -(3 eta / 2a) U; drag int f dA = -6 pi eta a U. */
static double sphere_drag_error(int N)
{
    ax_bem b;
    sphere_bem(&b, N);
    int nn = b.nn, n2 = 2 * nn;
    double *x = sphere_nodes(N, 0);
    double *X = malloc(sizeof(double) * n2 * n2), *CY = malloc(sizeof(double) * n2 * n2);
    double *Mass = malloc(sizeof(double) * n2 * n2), *f = malloc(sizeof(double) * n2);
    lapack_int *piv = malloc(sizeof(lapack_int) * n2);
    ds_err err = {0};
    ax_bem_assemble(&b, x, X, CY, &err);
    /* X has the null mode f = n (int O.n dS = 0): deflate with beta n n^T */
    double beta = X[3 * n2 + 3];
    for (int i = 0; i < n2; i++) {
        for (int j = 0; j < n2; j++)
            X[i * n2 + j] += beta * x[i] * x[j];
        f[i] = i % 2 ? -1.0 : 0.0;
    }
    X[0] = X[(n2 - 2) * n2 + n2 - 2] = 1.0; /* u_r = 0 rows of the poles */
    LAPACKE_dgesv(LAPACK_ROW_MAJOR, n2, 1, X, n2, piv, f, 1);
    ax_bem_mass(&b, x, 0, b.nel, Mass);
    double D = 0;
    for (int i = 0; i < nn; i++)
        for (int j = 0; j < nn; j++)
            D += Mass[(2 * i + 1) * n2 + 2 * j + 1] * f[2 * j + 1];
    free(x), free(X), free(CY), free(Mass), free(f), free(piv);
    ax_bem_free(&b);
    return D / (-6 * M_PI * ETA) - 1;
}

/* the flow of a Stokeslet at (0, 0, zs), zs = 2.5, along z: regular inside */
static void stokeslet(double r, double z, double nr, double nz, double u[2], double f[2])
{
    double xr = r, xz = z - 2.5, rho = hypot(xr, xz), r3 = rho * rho * rho;
    u[0] = xr * xz / r3 / (8 * M_PI * ETA);
    u[1] = (1 / rho + xz * xz / r3) / (8 * M_PI * ETA);
    double s = -6.0 / (8 * M_PI) * xz * (xr * nr + xz * nz) / (r3 * rho * rho);
    f[0] = s * xr, f[1] = s * xz;
}

static double bie_residual(int N)
{
    ax_bem b;
    sphere_bem(&b, N);
    int nn = b.nn, n2 = 2 * nn;
    double *x = sphere_nodes(N, 0);
    double *X = malloc(sizeof(double) * n2 * n2), *CY = malloc(sizeof(double) * n2 * n2);
    double *u = malloc(sizeof(double) * n2), *f = malloc(sizeof(double) * n2);
    ds_err err = {0};
    ax_bem_assemble(&b, x, X, CY, &err);
    for (int i = 0; i < nn; i++) /* on the unit sphere the normal is the position */
        stokeslet(x[2 * i], x[2 * i + 1], x[2 * i], x[2 * i + 1], u + 2 * i, f + 2 * i);
    double e = 0, us = 0;
    for (int i = 0; i < n2; i++) {
        if (i % 2 == 0 && (i == 0 || i == n2 - 2))
            continue; /* the poles' u_r = 0 rows */
        double l = 0, r = 0;
        for (int j = 0; j < n2; j++)
            l += CY[i * n2 + j] * u[j], r += X[i * n2 + j] * f[j];
        e = fmax(e, fabs(l - r)), us = fmax(us, fabs(u[i]));
    }
    free(x), free(X), free(CY), free(u), free(f);
    ax_bem_free(&b);
    return e / us;
}

static void convergence(const char *name, const char *what, double (*fn)(int), double tol)
{
    int Ns[4] = {8, 16, 32, 64};
    double e[4];
    for (int k = 0; k < 4; k++)
        e[k] = fn(Ns[k]);
    double o1 = log2(fabs(e[1] / e[2])), o2 = log2(fabs(e[2] / e[3]));
    /* cubic splines: geometry and traction to O(h^4) */
    check(fabs(e[3]) < tol && o2 > 3.5, name,
          "%s: rel. error %.2e, %.2e, %.2e, %.2e at 8, 16, 32, 64 elements; order %.2f, %.2f", what,
          e[0], e[1], e[2], e[3], o1, o2);
}

int main(void)
{
    elliptic_checks();
    kernel_vs_twin();
    self_quadrature();
    convergence("sphere_drag_converges_order_4", "Stokes drag 6 pi eta a U", sphere_drag_error, 1e-7);
    convergence("interior_bie_identity_order_4", "|CY u - X f| / |u| for an exterior Stokeslet",
                bie_residual, 1e-6);
    return test_summary();
}
