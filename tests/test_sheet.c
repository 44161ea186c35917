/* test_sheet.c -- the elastic sheet kernels (kernels/sheet_elastic.h) against
 * finite differences, rigid motions, the Skalak continuum for homogeneous
 * deformations, linear elasticity, the plate bending energy, and the tuned
 * kernels against their reference twins. */
#include "sheet_elastic.h"
#include "testutil.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* ---- meshes of the square [-2,2]^2 -------------------------------------- */

typedef struct tmesh {
    int nv, nt;
    double *x; /* 3*nv */
    int *tri;  /* 3*nt, counter-clockwise seen from +z */
} tmesh;

enum grid_pattern { GRID_ALTERNATING, GRID_CROSSED };

static void tmesh_free(tmesh *m)
{
    free(m->x);
    free(m->tri);
}

static void put_tri(tmesh *m, int a, int b, int c)
{
    m->tri[3 * m->nt] = a;
    m->tri[3 * m->nt + 1] = b;
    m->tri[3 * m->nt + 2] = c;
    m->nt++;
}

/* n x n cells; ALTERNATING: two right triangles per cell, diagonals in a
 * checkerboard ("union jack"); CROSSED: a centre vertex, four per cell. */
static tmesh grid_mesh(int n, enum grid_pattern p)
{
    tmesh m = {0};
    int nc = p == GRID_CROSSED ? n * n : 0;
    m.x = malloc(sizeof(double) * 3 * ((n + 1) * (n + 1) + nc));
    m.tri = malloc(sizeof(int) * 3 * 4 * n * n);
    double h = 4.0 / n;
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++) {
            double *v = m.x + 3 * m.nv++;
            v[0] = -2.0 + h * i;
            v[1] = -2.0 + h * j;
            v[2] = 0.0;
        }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            if (p == GRID_CROSSED) {
                int o = m.nv++;
                m.x[3 * o] = -2.0 + h * (i + 0.5);
                m.x[3 * o + 1] = -2.0 + h * (j + 0.5);
                m.x[3 * o + 2] = 0.0;
                put_tri(&m, a, b, o);
                put_tri(&m, b, c, o);
                put_tri(&m, c, d, o);
                put_tri(&m, d, a, o);
            } else if ((i + j) % 2 == 0) {
                put_tri(&m, a, b, c);
                put_tri(&m, a, c, d);
            } else {
                put_tri(&m, a, b, d);
                put_tri(&m, b, c, d);
            }
        }
    return m;
}

/* Equilateral triangulation with edge 4/n, rows alternately shifted by half
 * an edge, covering about [-2,2] x [-2,2]. */
static tmesh hex_mesh(int n)
{
    tmesh m = {0};
    double a = 4.0 / n, hy = a * sqrt(3.0) / 2.0;
    int rows = (int)floor(4.0 / hy) + 1;
    m.x = malloc(sizeof(double) * 3 * rows * (n + 1));
    m.tri = malloc(sizeof(int) * 3 * 2 * rows * n);
    for (int j = 0; j < rows; j++)
        for (int i = 0; i <= n; i++) {
            double *v = m.x + 3 * m.nv++;
            v[0] = -2.0 + a * (i + 0.5 * (j % 2));
            v[1] = -2.0 + hy * j;
            v[2] = 0.0;
        }
    for (int j = 0; j + 1 < rows; j++)
        for (int i = 0; i < n; i++) {
            int a0 = j * (n + 1) + i, a1 = a0 + 1, b0 = a0 + n + 1, b1 = b0 + 1;
            if (j % 2 == 0) { /* upper row shifted right */
                put_tri(&m, a0, a1, b0);
                put_tri(&m, a1, b1, b0);
            } else {
                put_tri(&m, a0, a1, b1);
                put_tri(&m, a0, b1, b0);
            }
        }
    return m;
}

/* xorshift64*, state owned by the caller */
static double urand(unsigned long long *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

static int on_boundary(const double *v)
{
    return fabs(fabs(v[0]) - 2.0) < 1e-12 || fabs(fabs(v[1]) - 2.0) < 1e-12;
}

/* Irregular flat mesh: interior vertices of a grid moved by up to amp*h in
 * x and y.  amp < 1/4 keeps every triangle positive: a vertex and the line
 * through the other two then move apart by less than 2 sqrt(2) amp h < h/sqrt(2),
 * the smallest height of the grid's right triangles. */
static tmesh perturbed_mesh(int n, double amp, unsigned long long *rng)
{
    tmesh m = grid_mesh(n, GRID_ALTERNATING);
    double h = 4.0 / n;
    for (int v = 0; v < m.nv; v++)
        if (!on_boundary(m.x + 3 * v)) {
            m.x[3 * v] += amp * h * (2.0 * urand(rng) - 1.0);
            m.x[3 * v + 1] += amp * h * (2.0 * urand(rng) - 1.0);
        }
    return m;
}

/* x = R x_ref + c with a random rotation (unit quaternion). */
static void rigid_motion(int nv, const double *xr, double *x, unsigned long long *rng)
{
    double q[4], s = 0.0;
    for (int i = 0; i < 4; i++) {
        q[i] = 2.0 * urand(rng) - 1.0;
        s += q[i] * q[i];
    }
    s = sqrt(s);
    double w = q[0] / s, a = q[1] / s, b = q[2] / s, c = q[3] / s;
    double R[3][3] = {{1 - 2 * (b * b + c * c), 2 * (a * b - c * w), 2 * (a * c + b * w)},
                      {2 * (a * b + c * w), 1 - 2 * (a * a + c * c), 2 * (b * c - a * w)},
                      {2 * (a * c - b * w), 2 * (b * c + a * w), 1 - 2 * (a * a + b * b)}};
    double t[3] = {urand(rng), urand(rng), urand(rng)};
    for (int v = 0; v < nv; v++)
        for (int i = 0; i < 3; i++)
            x[3 * v + i] = R[i][0] * xr[3 * v] + R[i][1] * xr[3 * v + 1] +
                           R[i][2] * xr[3 * v + 2] + t[i];
}

static double max_abs(int n, const double *a)
{
    double m = 0.0;
    for (int i = 0; i < n; i++)
        m = fmax(m, fabs(a[i]));
    return m;
}

static double max_diff(int n, const double *a, const double *b)
{
    double m = 0.0;
    for (int i = 0; i < n; i++)
        m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

/* Paper moduli for d = 0.02 (SPEC section 1). */
static const double PI = 3.14159265358979323846;
static const double KS = 1541.67 * 0.02, KA = 1481.21 * 0.02, KB = 167.94 * 0.02 * 0.02 * 0.02;

/* ---- finite differences ---------------------------------------------------- */

typedef double (*energy_fn)(void *ctx, const double *x, double *force);

static double skalak_e(void *ctx, const double *x, double *f)
{
    double E;
    skalak_energy_forces(ctx, x, KS, KA, f, &E);
    return E;
}

static double bending_e(void *ctx, const double *x, double *f)
{
    double E;
    bending_energy_forces(ctx, x, KB, f, &E);
    return E;
}

/* max |(-dE/dx)_fd - force| / max |force|, central differences, step h. */
static double fd_error(energy_fn fn, void *ctx, int nv, double *x, double h)
{
    double *f = malloc(sizeof(double) * 3 * nv), *g = malloc(sizeof(double) * 3 * nv);
    fn(ctx, x, f);
    double err = 0.0;
    for (int i = 0; i < 3 * nv; i++) {
        double xi = x[i];
        x[i] = xi + h;
        double Ep = fn(ctx, x, g);
        x[i] = xi - h;
        double Em = fn(ctx, x, g);
        x[i] = xi;
        err = fmax(err, fabs(-(Ep - Em) / (2.0 * h) - f[i]));
    }
    err /= max_abs(3 * nv, f);
    free(f);
    free(g);
    return err;
}

static void forces_are_gradients(unsigned long long *rng)
{
    tmesh m = perturbed_mesh(6, 0.24, rng);
    double *x = malloc(sizeof(double) * 3 * m.nv);
    for (int v = 0; v < m.nv; v++) {
        double *p = m.x + 3 * v;
        x[3 * v] = 1.1 * p[0] + 0.2 * p[1] + 0.05 * (2.0 * urand(rng) - 1.0);
        x[3 * v + 1] = 0.95 * p[1] + 0.05 * (2.0 * urand(rng) - 1.0);
        x[3 * v + 2] = 0.2 * sin(p[0]) * cos(p[1]) + 0.05 * (2.0 * urand(rng) - 1.0);
    }
    skalak_tris s;
    bending_hinges b;
    skalak_tris_init(&s, m.nv, m.nt, m.tri, m.x);
    bending_hinges_init(&b, m.nv, m.nt, m.tri);
    double es = fd_error(skalak_e, &s, m.nv, x, 1e-5);
    double eb = fd_error(bending_e, &b, m.nv, x, 1e-5);
    check(es < 1e-6, "skalak_forces_are_gradients", "max|F_fd - F|/max|F| = %.2e (%d vertices)",
          es, m.nv);
    check(eb < 1e-6, "bending_forces_are_gradients", "max|F_fd - F|/max|F| = %.2e (%d hinges)",
          eb, b.nh);
    skalak_tris_free(&s);
    bending_hinges_free(&b);
    free(x);
    tmesh_free(&m);
}

/* ---- rigid motions ------------------------------------------------------- */

static void rigid_motions_cost_nothing(unsigned long long *rng)
{
    tmesh m = perturbed_mesh(8, 0.24, rng);
    double *x = malloc(sizeof(double) * 3 * m.nv), *f = malloc(sizeof(double) * 3 * m.nv);
    skalak_tris s;
    bending_hinges b;
    skalak_tris_init(&s, m.nv, m.nt, m.tri, m.x);
    bending_hinges_init(&b, m.nv, m.nt, m.tri);
    double Es = 0.0, Fs = 0.0, Eb = 0.0, Fb = 0.0, E;
    for (int trial = 0; trial < 5; trial++) {
        rigid_motion(m.nv, m.x, x, rng);
        skalak_energy_forces(&s, x, KS, KA, f, &E);
        Es = fmax(Es, fabs(E));
        Fs = fmax(Fs, max_abs(3 * m.nv, f));
        bending_energy_forces(&b, x, KB, f, &E);
        Eb = fmax(Eb, fabs(E));
        Fb = fmax(Fb, max_abs(3 * m.nv, f));
    }
    /* scales: kS x area for the energy, kS x edge for a force */
    check(Es < 1e-12 * KS * 16.0 && Fs < 1e-11 * KS * 0.5, "skalak_rigid_motions_cost_nothing",
          "|E|/(kS A) = %.1e, max|F|/(kS h) = %.1e", Es / (KS * 16.0), Fs / (KS * 0.5));
    check(Eb < 1e-12 * KB * b.nh && Fb < 1e-11 * KB, "bending_rigid_motions_cost_nothing",
          "|E|/(kb nh) = %.1e, max|F|/kb = %.1e", Eb / (KB * b.nh), Fb / KB);
    skalak_tris_free(&s);
    bending_hinges_free(&b);
    free(x);
    free(f);
    tmesh_free(&m);
}

/* ---- homogeneous deformations vs the Skalak continuum --------------------- */

/* x = diag(l1, l2, 1) x_ref. */
static void stretch(int nv, const double *xr, double l1, double l2, double *x)
{
    for (int v = 0; v < nv; v++) {
        x[3 * v] = l1 * xr[3 * v];
        x[3 * v + 1] = l2 * xr[3 * v + 1];
        x[3 * v + 2] = xr[3 * v + 2];
    }
}

/* Largest deviation of every triangle's stress from diag(Txx, Tyy, 0), over max(|Txx|,|Tyy|). */
static double stress_dev(int nt, const double *T, double Txx, double Tyy)
{
    double d = 0.0;
    for (int t = 0; t < nt; t++) {
        const double *S = T + 9 * t;
        double want[9] = {Txx, 0, 0, 0, Tyy, 0, 0, 0, 0};
        d = fmax(d, max_diff(9, S, want));
    }
    return d / fmax(fabs(Txx), fabs(Tyy));
}

/* Elastic force on the edge x = +2 (sum of F_x) and y = +2 (sum of F_y),
 * divided by the current edge lengths: minus the tension across them. */
static void edge_tension(const tmesh *m, const double *f, double l1, double l2, double *Tx,
                         double *Ty)
{
    double sx = 0.0, sy = 0.0;
    for (int v = 0; v < m->nv; v++) {
        if (fabs(m->x[3 * v] - 2.0) < 1e-12)
            sx += f[3 * v];
        if (fabs(m->x[3 * v + 1] - 2.0) < 1e-12)
            sy += f[3 * v + 1];
    }
    *Tx = -sx / (4.0 * l2);
    *Ty = -sy / (4.0 * l1);
}

/* Newton on lambda2 for T_yy = 0 of the discrete model (stress of triangle 0
 * of the deformed mesh, exact for any triangle), derivative by differences. */
static double free_lateral_stretch(const skalak_tris *s, const double *xr, double l1, double kS,
                                   double kA, double *x, double *T)
{
    double l2 = 1.0;
    for (int it = 0; it < 40; it++) {
        double h = 1e-7;
        stretch(s->nv, xr, l1, l2, x);
        skalak_stress(s, x, kS, kA, T);
        double g = T[4];
        stretch(s->nv, xr, l1, l2 + h, x);
        skalak_stress(s, x, kS, kA, T);
        double step = g / ((T[4] - g) / h);
        l2 -= step;
        if (fabs(step) < 1e-15)
            break;
    }
    stretch(s->nv, xr, l1, l2, x);
    return l2;
}

static void homogeneous_deformations(unsigned long long *rng)
{
    tmesh meshes[2] = {grid_mesh(8, GRID_ALTERNATING), perturbed_mesh(8, 0.24, rng)};
    const char *mname[2] = {"grid", "random"};
    double moduli[2][2] = {{KS, KA}, {KS, 0.1 * KS}};
    for (int mi = 0; mi < 2; mi++)
        for (int ci = 0; ci < 2; ci++) {
            const tmesh *m = &meshes[mi];
            double kS = moduli[ci][0], kA = moduli[ci][1], C = kA / kS, Gs = kS / 3.0;
            skalak_tris s;
            skalak_tris_init(&s, m->nv, m->nt, m->tri, m->x);
            double *x = malloc(sizeof(double) * 3 * m->nv), *f = malloc(sizeof(double) * 3 * m->nv);
            double *T = malloc(sizeof(double) * 9 * m->nt), *T2 = malloc(sizeof(double) * 9 * m->nt);
            char name[96];

            /* equibiaxial: T = Gs (l^2 - 1)[1 + C l^2 (1 + l^2)] */
            double l = 1.3, Tiso = Gs * (l * l - 1.0) * (1.0 + C * l * l * (1.0 + l * l));
            stretch(m->nv, m->x, l, l, x);
            skalak_stress(&s, x, kS, kA, T);
            skalak_stress_ref(&s, x, kS, kA, T2);
            double dev = fmax(stress_dev(m->nt, T, Tiso, Tiso), stress_dev(m->nt, T2, Tiso, Tiso));
            skalak_energy_forces(&s, x, kS, kA, f, NULL);
            double Tx, Ty, fin = 0.0;
            edge_tension(m, f, l, l, &Tx, &Ty);
            for (int v = 0; v < m->nv; v++)
                if (!on_boundary(m->x + 3 * v))
                    fin = fmax(fin, max_abs(3, f + 3 * v));
            double eedge = fmax(rel_err(Tx, Tiso), rel_err(Ty, Tiso));
            snprintf(name, sizeof name, "equibiaxial_tension_%s_C%.3g", mname[mi], C);
            check(dev < 1e-6 && eedge < 1e-6 && fin < 1e-10 * fabs(Tiso), name,
                  "lambda %.2f: T = %.10g; stress dev %.1e, edge tension %.10g/%.10g (err %.1e), "
                  "interior |F| %.1e",
                  l, Tiso, dev, Tx, Ty, eedge, fin);

            /* stretch in x at fixed width, F = diag(l, 1):
             * T_x = (kS + kA) l (l^2 - 1)/3, T_y = kA l (l^2 - 1)/3, ratio (1 + C)/C */
            double Txx = (kS + kA) * l * (l * l - 1.0) / 3.0, Tyy = kA * l * (l * l - 1.0) / 3.0;
            stretch(m->nv, m->x, l, 1.0, x);
            skalak_stress(&s, x, kS, kA, T);
            dev = stress_dev(m->nt, T, Txx, Tyy);
            skalak_energy_forces(&s, x, kS, kA, f, NULL);
            edge_tension(m, f, l, 1.0, &Tx, &Ty);
            double ratio = Tx / Ty;
            snprintf(name, sizeof name, "fixed_width_stretch_%s_C%.3g", mname[mi], C);
            check(dev < 1e-6 && rel_err(ratio, (1.0 + C) / C) < 1e-6 && rel_err(Tx, Txx) < 1e-6,
                  name, "T_x/T_y = %.12g vs (1+C)/C = %.12g; stress dev %.1e, edge T_x err %.1e",
                  ratio, (1.0 + C) / C, dev, rel_err(Tx, Txx));

            /* free uniaxial stretch: lambda2^2 = (1 + C l1^2)/(1 + C l1^4) */
            double l2 = free_lateral_stretch(&s, m->x, l, kS, kA, x, T);
            double l2_want = sqrt((1.0 + C * l * l) / (1.0 + C * l * l * l * l));
            skalak_energy_forces(&s, x, kS, kA, f, NULL);
            edge_tension(m, f, l, l2, &Tx, &Ty);
            snprintf(name, sizeof name, "free_uniaxial_stretch_%s_C%.3g", mname[mi], C);
            check(rel_err(l2, l2_want) < 1e-6 && fabs(Ty) < 1e-9 * fabs(Tx), name,
                  "lambda1 %.2f: lambda2 = %.12f vs %.12f (err %.1e), edge T_y/T_x = %.1e", l, l2,
                  l2_want, rel_err(l2, l2_want), Ty / Tx);
            free(x);
            free(f);
            free(T);
            free(T2);
            skalak_tris_free(&s);
        }
    tmesh_free(&meshes[0]);
    tmesh_free(&meshes[1]);
}

/* Lame constants from the slope of the stress at zero strain (central
 * differences in the strain, error O(eps^2)). */
static void small_strain_limit(unsigned long long *rng)
{
    tmesh m = perturbed_mesh(4, 0.24, rng);
    skalak_tris s;
    skalak_tris_init(&s, m.nv, m.nt, m.tri, m.x);
    double *x = malloc(sizeof(double) * 3 * m.nv), *T = malloc(sizeof(double) * 9 * m.nt);
    double eps = 1e-4, Tp[2], Tm[2];
    for (int sg = 0; sg < 2; sg++) {
        double e = sg ? -eps : eps;
        /* pure shear F = 1 + e (ex ey^T + ey ex^T): T_xy = 2 mu e */
        for (int v = 0; v < m.nv; v++) {
            x[3 * v] = m.x[3 * v] + e * m.x[3 * v + 1];
            x[3 * v + 1] = m.x[3 * v + 1] + e * m.x[3 * v];
            x[3 * v + 2] = 0.0;
        }
        skalak_stress(&s, x, KS, KA, T);
        Tp[sg] = T[1];
        /* dilatation F = (1 + e) 1: T_xx = 2 (mu + lambda) e */
        stretch(m.nv, m.x, 1.0 + e, 1.0 + e, x);
        skalak_stress(&s, x, KS, KA, T);
        Tm[sg] = T[0];
    }
    double mu = (Tp[0] - Tp[1]) / (2.0 * eps) / 2.0;
    double lam = (Tm[0] - Tm[1]) / (2.0 * eps) / 2.0 - mu;
    check(rel_err(mu, KS / 3.0) < 1e-6 && rel_err(lam, 2.0 * KA / 3.0) < 1e-6,
          "small_strain_lame_constants", "mu2D = %.10g vs kS/3 = %.10g, lambda2D = %.10g vs "
          "2kA/3 = %.10g",
          mu, KS / 3.0, lam, 2.0 * KA / 3.0);
    free(x);
    free(T);
    skalak_tris_free(&s);
    tmesh_free(&m);
}

/* ---- bending vs the continuum plate --------------------------------------- */

/* E_b on z = kappa (x.m)^2/2 (cylinder, m = (cos phi, sin phi)) or
 * z = kappa (x^2 + y^2)/2 (paraboloid, phi < 0), over the continuum
 * (kb/2) int [(k1 + k2)^2 - g k1 k2] dA taken over the area the hinges
 * cover, sum (A1 + A2)/3 (the boundary strip has no hinges). */
static double bending_ratio(const tmesh *m, double phi, double g)
{
    bending_hinges b;
    bending_hinges_init(&b, m->nv, m->nt, m->tri);
    double *x = malloc(sizeof(double) * 3 * m->nv), *f = malloc(sizeof(double) * 3 * m->nv);
    double kappa = 1e-3, c = cos(phi), s = sin(phi);
    for (int v = 0; v < m->nv; v++) {
        const double *p = m->x + 3 * v;
        double u = c * p[0] + s * p[1];
        x[3 * v] = p[0];
        x[3 * v + 1] = p[1];
        x[3 * v + 2] = phi < 0 ? 0.5 * kappa * (p[0] * p[0] + p[1] * p[1]) : 0.5 * kappa * u * u;
    }
    double E;
    bending_energy_forces(&b, x, KB, f, &E);
    double area = 0.0;
    for (int e = 0; e < b.nh; e++) {
        const int *h = b.hinge + 4 * e;
        int q[2][3] = {{h[0], h[1], h[2]}, {h[1], h[0], h[3]}};
        for (int k = 0; k < 2; k++) {
            const double *a = m->x + 3 * q[k][0], *bb = m->x + 3 * q[k][1],
                         *cc = m->x + 3 * q[k][2];
            area += fabs((bb[0] - a[0]) * (cc[1] - a[1]) - (bb[1] - a[1]) * (cc[0] - a[0])) / 6.0;
        }
    }
    double density = phi < 0 ? (4.0 - g) * kappa * kappa : kappa * kappa;
    free(x);
    free(f);
    bending_hinges_free(&b);
    return E / (0.5 * KB * density * area);
}

/* Cylinders measure the bulk rigidity, (kb/2) kappa^2 per area for the plate
 * energy (kb/2) int (k1+k2)^2 dA; it alone gives forces in the interior.  The
 * paraboloid adds the Gaussian term, which only moves boundary vertices and
 * depends on the lattice: on the equilateral one the limit is
 * (kb/2) int [(k1+k2)^2 - (8/3) k1 k2] dA (docs/kernels.md). */
static void bending_matches_continuum(unsigned long long *rng)
{
    tmesh hex = hex_mesh(24), jit = hex_mesh(24), grid = grid_mesh(24, GRID_ALTERNATING),
          crossed = grid_mesh(16, GRID_CROSSED), rnd = perturbed_mesh(24, 0.24, rng);
    for (int v = 0; v < jit.nv; v++) /* a near-equilateral irregular mesh, like gmsh's */
        for (int i = 0; i < 2; i++)
            jit.x[3 * v + i] += 0.15 * (4.0 / 24) * (2.0 * urand(rng) - 1.0);
    struct {
        const char *name;
        const tmesh *m;
        int equilateral, checked;
    } ms[5] = {{"equilateral", &hex, 1, 1}, {"jittered_equilateral", &jit, 1, 1},
               {"alternating", &grid, 0, 1}, {"crossed", &crossed, 0, 1},
               {"random", &rnd, 0, 0}};
    for (int mi = 0; mi < 5; mi++) {
        const tmesh *m = ms[mi].m;
        double r0 = bending_ratio(m, 0.0, 0.0), r30 = bending_ratio(m, PI / 6, 0.0),
               r45 = bending_ratio(m, PI / 4, 0.0), rp = bending_ratio(m, -1.0, 8.0 / 3.0),
               rp0 = bending_ratio(m, -1.0, 0.0);
        int ok = fabs(r0 - 1.0) < 0.2 && fabs(r30 - 1.0) < 0.2 && fabs(r45 - 1.0) < 0.2;
        if (ms[mi].equilateral)
            ok = ok && fabs(rp - 1.0) < 0.2;
        char name[80];
        snprintf(name, sizeof name, "bending_matches_continuum_%s", ms[mi].name);
        const char *fmt = "cylinder 0/30/45 deg E_b/((kb/2)k^2 A) = %.4f %.4f %.4f; paraboloid "
                          "E_b/((kb/2)(4 - 8/3)k^2 A) = %.4f, E_b/((kb/2)(k1+k2)^2 A) = %.4f";
        if (ms[mi].checked) {
            check(ok, name, fmt, r0, r30, r45, rp, rp0);
        } else {
            printf("  info %s: ", name);
            printf(fmt, r0, r30, r45, rp, rp0);
            printf(" (grid moved by up to 0.24 h: not checked)\n");
        }
    }
    tmesh_free(&hex);
    tmesh_free(&jit);
    tmesh_free(&grid);
    tmesh_free(&crossed);
    tmesh_free(&rnd);
}

/* The bulk force: for z = eps r^4 the plate equation gives the force density
 * -kb lap^2 z = -64 kb eps, whatever the Gaussian modulus.  Mean (and spread)
 * of F_z / A_i over vertices with r < 1.2, on the equilateral lattice with
 * its vertices moved by up to jitter * edge. */
static double plate_force_ratio(double jitter, unsigned long long *rng, double *spread, int *n)
{
    tmesh m = hex_mesh(32);
    for (int v = 0; v < m.nv; v++)
        for (int i = 0; i < 2; i++)
            m.x[3 * v + i] += jitter * (4.0 / 32) * (2.0 * urand(rng) - 1.0);
    bending_hinges b;
    bending_hinges_init(&b, m.nv, m.nt, m.tri);
    double *x = malloc(sizeof(double) * 3 * m.nv), *f = malloc(sizeof(double) * 3 * m.nv);
    double *A = malloc(sizeof(double) * m.nv), eps = 1e-4;
    for (int v = 0; v < m.nv; v++) {
        const double *p = m.x + 3 * v;
        double r2 = p[0] * p[0] + p[1] * p[1];
        x[3 * v] = p[0];
        x[3 * v + 1] = p[1];
        x[3 * v + 2] = eps * r2 * r2;
        A[v] = 0.0;
    }
    for (int t = 0; t < m.nt; t++) {
        const int *q = m.tri + 3 * t;
        const double *a = m.x + 3 * q[0], *bb = m.x + 3 * q[1], *cc = m.x + 3 * q[2];
        double At = 0.5 * ((bb[0] - a[0]) * (cc[1] - a[1]) - (bb[1] - a[1]) * (cc[0] - a[0]));
        for (int k = 0; k < 3; k++)
            A[q[k]] += At / 3.0;
    }
    bending_energy_forces(&b, x, KB, f, NULL);
    double sum = 0.0, sum2 = 0.0, want = -64.0 * KB * eps;
    *n = 0;
    for (int v = 0; v < m.nv; v++) {
        const double *p = m.x + 3 * v;
        if (p[0] * p[0] + p[1] * p[1] < 1.44) {
            double fz = f[3 * v + 2] / A[v] / want;
            sum += fz;
            sum2 += fz * fz;
            (*n)++;
        }
    }
    double mean = sum / *n;
    *spread = sqrt(fmax(sum2 / *n - mean * mean, 0.0));
    free(x);
    free(f);
    free(A);
    bending_hinges_free(&b);
    tmesh_free(&m);
    return mean;
}

static void bending_force_matches_plate_equation(unsigned long long *rng)
{
    double sd0, sd1;
    int n0, n1;
    double r0 = plate_force_ratio(0.0, rng, &sd0, &n0), r1 = plate_force_ratio(0.1, rng, &sd1, &n1);
    check(fabs(r0 - 1.0) < 1e-2 && sd0 < 1e-2, "bending_force_matches_plate_equation",
          "equilateral: <F_z/A_i>/(-kb lap^2 z) = %.5f over %d vertices (spread %.1e)", r0, n0,
          sd0);
    printf("  info bending force, vertices jittered by 0.1 edge: mean %.4f, vertex-to-vertex "
           "spread %.2f (hinge energies are not pointwise consistent on irregular meshes)\n",
           r1, sd1);
}

/* ---- tuned vs reference -------------------------------------------------- */

static void tuned_matches_reference(unsigned long long *rng)
{
    tmesh m = perturbed_mesh(20, 0.24, rng);
    double *x = malloc(sizeof(double) * 3 * m.nv);
    for (int v = 0; v < m.nv; v++) {
        double *p = m.x + 3 * v;
        x[3 * v] = 1.05 * p[0] + 0.1 * p[1] * p[1] + 0.02 * urand(rng);
        x[3 * v + 1] = 0.9 * p[1] + 0.02 * urand(rng);
        x[3 * v + 2] = 0.3 * exp(-p[0] * p[0] - p[1] * p[1]) + 0.02 * urand(rng);
    }
    skalak_tris s;
    bending_hinges b;
    skalak_tris_init(&s, m.nv, m.nt, m.tri, m.x);
    bending_hinges_init(&b, m.nv, m.nt, m.tri);
    int n3 = 3 * m.nv;
    double *fr = malloc(sizeof(double) * n3), *ft = malloc(sizeof(double) * n3),
           *f1 = malloc(sizeof(double) * n3);
    double *Tr = malloc(sizeof(double) * 9 * m.nt), *Tt = malloc(sizeof(double) * 9 * m.nt);
    double Er, Et;
    int saved = omp_get_max_threads();
    for (int kernel = 0; kernel < 2; kernel++) {
        if (kernel == 0)
            skalak_energy_forces_ref(&s, x, KS, KA, fr, &Er);
        else
            bending_energy_forces_ref(&b, x, KB, fr, &Er);
        double ef = 0.0, ee = 0.0;
        int bitwise = 1;
        for (int th = 1; th <= 2; th++) {
            omp_set_num_threads(th);
            if (kernel == 0)
                skalak_energy_forces(&s, x, KS, KA, ft, &Et);
            else
                bending_energy_forces(&b, x, KB, ft, &Et);
            ef = fmax(ef, max_diff(n3, ft, fr) / max_abs(n3, fr));
            ee = fmax(ee, rel_err(Et, Er));
            if (th == 1)
                memcpy(f1, ft, sizeof(double) * n3);
            else
                bitwise = memcmp(f1, ft, sizeof(double) * n3) == 0;
        }
        check(ef <= 1e-12 && ee <= 1e-12,
              kernel == 0 ? "skalak_tuned_matches_reference" : "bending_tuned_matches_reference",
              "1 and 2 threads: force %.1e, energy %.1e (E = %.10g); forces bitwise equal "
              "across threads: %s",
              ef, ee, Er, bitwise ? "yes" : "no");
    }
    skalak_stress_ref(&s, x, KS, KA, Tr);
    double es = 0.0;
    for (int th = 1; th <= 2; th++) {
        omp_set_num_threads(th);
        skalak_stress(&s, x, KS, KA, Tt);
        es = fmax(es, max_diff(9 * m.nt, Tt, Tr) / max_abs(9 * m.nt, Tr));
    }
    check(es <= 1e-12, "skalak_stress_tuned_matches_reference", "1 and 2 threads: %.1e", es);
    omp_set_num_threads(saved);
    free(x);
    free(fr);
    free(ft);
    free(f1);
    free(Tr);
    free(Tt);
    skalak_tris_free(&s);
    bending_hinges_free(&b);
    tmesh_free(&m);
}

static void bad_meshes_are_refused(void)
{
    double x[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0};
    int flipped[6] = {0, 1, 2, 0, 1, 3}; /* shares edge 0-1 in the same direction */
    int degenerate[3] = {0, 1, 3};       /* collinear */
    skalak_tris s;
    bending_hinges b;
    int r1 = bending_hinges_init(&b, 4, 2, flipped);
    int r2 = skalak_tris_init(&s, 4, 1, degenerate, x);
    bending_hinges_free(&b);
    skalak_tris_free(&s);
    check(r1 == SHEET_EMESH && r2 == SHEET_EMESH, "bad_meshes_are_refused",
          "inconsistent orientation -> %d, degenerate triangle -> %d", r1, r2);
}

int main(void)
{
    unsigned long long rng = 0x9E3779B97F4A7C15ULL;
    forces_are_gradients(&rng);
    rigid_motions_cost_nothing(&rng);
    homogeneous_deformations(&rng);
    small_strain_limit(&rng);
    bending_matches_continuum(&rng);
    bending_force_matches_plate_equation(&rng);
    tuned_matches_reference(&rng);
    bad_meshes_are_refused();
    return test_summary();
}
