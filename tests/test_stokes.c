/* test_stokes.c -- the Stokes boundary-integral kernels (kernels/stokes_panel*.c,
 * kernels/quadrature.c): the rules, the singular integral, the operators X and
 * Y against exact sphere solutions and identities, and the tuned kernel
 * against its reference twin.  Run from the repository root.  With
 * DS_VALIDATE=1 it also prints the accuracy study of docs/kernels.md. */
#include "mesh.h"
#include "quadrature.h"
#include "stokes_panel.h"
#include "testmesh.h"
#include "testutil.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* A triangle mesh as raw arrays, owned here. */
typedef struct tmesh {
    int nv, nt;
    double *x;
    int *tri;
} tmesh;

static int sphere(int level, double a, tmesh *m)
{
    return testmesh_icosphere(level, a, &m->nv, &m->x, &m->nt, &m->tri);
}

static int msh(const char *path, tmesh *m)
{
    mesh g;
    ds_err err = {0};
    if (mesh_read_msh(path, MESH_DROPLET, &g, &err) != DS_OK) {
        printf("  %s\n", err.msg);
        return -1;
    }
    m->nv = g.nv, m->nt = g.nt;
    m->x = malloc(3 * (size_t)g.nv * sizeof *m->x);
    m->tri = malloc(3 * (size_t)g.nt * sizeof *m->tri);
    if (m->x && m->tri) {
        memcpy(m->x, g.x0, 3 * (size_t)g.nv * sizeof *m->x);
        memcpy(m->tri, g.tri, 3 * (size_t)g.nt * sizeof *m->tri);
    }
    mesh_free(&g);
    return m->x && m->tri ? 0 : -1;
}

static void tmesh_free(tmesh *m) { free(m->x), free(m->tri); }

/* Barycentric dual-cell areas A_j. */
static void cell_areas(const tmesh *m, double *A)
{
    memset(A, 0, (size_t)m->nv * sizeof *A);
    for (int t = 0; t < m->nt; t++) {
        const double *p = m->x + 3 * m->tri[3 * t], *q = m->x + 3 * m->tri[3 * t + 1];
        const double *r = m->x + 3 * m->tri[3 * t + 2];
        double e[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, f[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
        double c[3] = {e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0]};
        double area = 0.5 * sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        for (int k = 0; k < 3; k++)
            A[m->tri[3 * t + k]] += area / 3.0;
    }
}

/* y = M v for the (3nv)^2 row-major M. */
static void matvec(int n, const double *M, const double *v, double *y)
{
    for (int i = 0; i < n; i++) {
        double s = 0.0;
        for (int j = 0; j < n; j++)
            s += M[(size_t)i * n + j] * v[j];
        y[i] = s;
    }
}

static double max_abs(int n, const double *v)
{
    double m = 0.0;
    for (int i = 0; i < n; i++)
        m = fabs(v[i]) > m ? fabs(v[i]) : m;
    return m;
}

static double inf_norm(int n, const double *M)
{
    double m = 0.0;
    for (int i = 0; i < n; i++) {
        double s = 0.0;
        for (int j = 0; j < n; j++)
            s += fabs(M[(size_t)i * n + j]);
        m = s > m ? s : m;
    }
    return m;
}

/* Assembled operators of one mesh. */
typedef struct ops {
    int n; /* 3 nv */
    double *X, *Y, *A;
} ops;

static int assemble(const tmesh *m, double eta, const stokes_quad_opts *o, int ref, ops *op)
{
    op->n = 3 * m->nv;
    size_t nn = (size_t)op->n * op->n;
    op->X = malloc(nn * sizeof *op->X);
    op->Y = malloc(nn * sizeof *op->Y);
    op->A = malloc((size_t)m->nv * sizeof *op->A);
    long long ne;
    if (!op->X || !op->Y || !op->A ||
        (ref ? stokes_assemble_ref : stokes_assemble)(m->nv, m->x, m->nt, m->tri, eta, o, op->X,
                                                      op->Y, &ne)) {
        free(op->X), free(op->Y), free(op->A);
        op->X = op->Y = op->A = NULL;
        return -1;
    }
    cell_areas(m, op->A);
    return 0;
}

static void ops_free(ops *op) { free(op->X), free(op->Y), free(op->A); }

/* ---- the rules ---- */

static double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

static void rules_exact(void)
{
    /* Gauss-Legendre with n points is exact for x^k, k <= 2n - 1, on [0,1] */
    double worst = 0.0;
    for (int n = 1; n <= 24; n++) {
        double x[QUAD_GL_MAX], w[QUAD_GL_MAX];
        gauss_legendre01(n, x, w);
        for (int k = 0; k <= 2 * n - 1; k++) {
            double s = 0.0;
            for (int q = 0; q < n; q++)
                s += w[q] * pow(x[q], k);
            worst = fmax(worst, fabs(s - 1.0 / (k + 1)) * (k + 1));
        }
    }
    check(worst < 1e-14, "gauss_legendre_exact", "max rel. error on x^k, k <= 2n-1, n <= 24: %.1e", worst);

    /* triangle rules on (0,0),(1,0),(0,1): mean of x^p y^q = 2 p! q!/(p+q+2)! */
    const int sizes[] = {1, 3, 6, 7, 12};
    worst = 0.0;
    for (int r = 0; r < 5; r++) {
        tri_rule R = tri_rule_get(sizes[r]);
        for (int p = 0; p <= R.degree; p++)
            for (int q = 0; p + q <= R.degree; q++) {
                double s = 0.0, ex = 2.0 * factorial(p) * factorial(q) / factorial(p + q + 2);
                for (int k = 0; k < R.n; k++)
                    s += R.w[k] * pow(R.bary[k][1], p) * pow(R.bary[k][2], q);
                worst = fmax(worst, fabs(s - ex) / ex);
            }
    }
    check(worst < 1e-13, "triangle_rules_exact", "rules 1,3,6,7,12 points up to their degree: max rel. error %.1e", worst);

    /* quadrilateral rules against the 12-point (degree 6) rule on the two
     * sub-triangles of the reference quadrilateral */
    const double v0[3] = {0, 0, 0}, v1[3] = {1, 0, 0}, v2[3] = {0, 1, 0};
    tri_rule R12 = tri_rule_get(12);
    worst = 0.0;
    for (int n = 1; n <= 4; n++) {
        quad_rule Q = quad_rule_get(n);
        for (int p = 0; p <= Q.degree; p++)
            for (int q = 0; p + q <= Q.degree; q++) {
                double ex = 0.0, s = 0.0;
                for (int sub = 0; sub < 2; sub++) {
                    double S[3][3];
                    dual_subtriangle(v0, v1, v2, 0, sub, S);
                    for (int k = 0; k < R12.n; k++) {
                        double xx = 0, yy = 0;
                        for (int c = 0; c < 3; c++)
                            xx += R12.bary[k][c] * S[c][0], yy += R12.bary[k][c] * S[c][1];
                        ex += 0.5 * R12.w[k] * pow(xx, p) * pow(yy, q); /* each sub-triangle: 1/2 of the quad */
                    }
                }
                for (int k = 0; k < Q.n; k++)
                    s += Q.w[k] * pow(Q.xi[k], p) * pow(Q.eta[k], q);
                worst = fmax(worst, fabs(s - ex) / ex);
            }
    }
    check(worst < 1e-13, "quadrilateral_rules_exact", "dual-cell rules 1..4 points up to their degree: max rel. error %.1e", worst);
}

/* ---- the singular integral ---- */

static void singular_integral_accuracy(void)
{
    /* int over the equilateral triangle of side 1 of O(-r), source at the vertex */
    const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0.5, 0.5 * sqrt(3.0), 0};
    const double exact[4] = {1.62229539051265, 1.23198306217639, 0.338020391749459, 0.951426150896346};
    stokes_quad_opts o;
    stokes_quad_defaults(&o);
    printf("  order  err(xx)   err(yy)   err(xy)   err(zz)\n");
    double err_default = 0.0, err_prev = 1.0;
    int monotone = 1;
    for (int order = 1; order <= 16; order++) {
        double out[9], e[4];
        stokes_oseen_vertex_singular(a, b, c, order, out);
        e[0] = fabs(out[0] - exact[0]), e[1] = fabs(out[4] - exact[1]);
        e[2] = fabs(out[1] - exact[2]), e[3] = fabs(out[8] - exact[3]);
        double em = fmax(fmax(e[0], e[1]), fmax(e[2], e[3]));
        if (order <= 12 || order == 16)
            printf("  %5d  %.2e  %.2e  %.2e  %.2e\n", order, e[0], e[1], e[2], e[3]);
        if (order == o.duffy_order)
            err_default = em;
        if (em > 1e-13 && em > err_prev)
            monotone = 0;
        err_prev = em;
    }
    check(err_default < 1e-8, "singular_integral_accuracy",
          "Duffy rule at the default order %d: max error %.1e (< 1e-8)", o.duffy_order, err_default);
    check(monotone && err_prev < 1e-13, "singular_integral_converges",
          "error falls with the order, %.1e at order 16", err_prev);
}

/* ---- sphere solutions and identities ---- */

static int max_level(void) { return test_quick() ? 2 : 3; }

static void print_orders(const char *what, int n, const double *err)
{
    printf("  %-28s", what);
    for (int l = 0; l < n; l++)
        printf(" %.3e", err[l]);
    printf("\n  %-28s", "  observed order (h/2 each)");
    for (int l = 1; l < n; l++)
        printf("   %5.2f   ", log2(err[l - 1] / err[l]));
    printf("\n");
}

static int decreasing(int n, const double *e)
{
    for (int l = 1; l < n; l++)
        if (!(e[l] < e[l - 1]))
            return 0;
    return 1;
}

static void sphere_solutions(void)
{
    const double a = 1.7, eta = 0.6;
    const double f[3] = {0.3, -0.5, 0.8}, Om[3] = {-0.4, 0.9, 0.2};
    int nl = max_level() + 1;
    double e_null[4], e_trans[4], e_rot[4], e_rig[4], e_rig_cd[4], e_sum[4];
    printf("  icosphere a = %.1f, eta = %.1f, levels 0..%d (nv = 12, 42, 162, 642)\n", a, eta, nl - 1);
    for (int l = 0; l < nl; l++) {
        tmesh m;
        ops op;
        if (sphere(l, a, &m) || assemble(&m, eta, NULL, 0, &op)) {
            check(0, "sphere_assembly", "level %d could not be assembled", l);
            return;
        }
        int n = op.n;
        double *F = malloc(n * sizeof *F), *u = malloc(n * sizeof *u), *v = malloc(n * sizeof *v);
        double *nrm = malloc(n * sizeof *nrm);
        for (int j = 0; j < m.nv; j++)
            for (int d = 0; d < 3; d++)
                nrm[3 * j + d] = m.x[3 * j + d] / a;
        /* uniform pressure: F_j = A_j n_j, int O.n dS = 0 */
        for (int k = 0; k < n; k++)
            F[k] = op.A[k / 3] * nrm[k];
        matvec(n, op.X, F, u);
        e_null[l] = max_abs(n, u) / (inf_norm(n, op.X) * max_abs(n, F));
        /* translation: u = (2a / 3 eta) f */
        for (int k = 0; k < n; k++)
            F[k] = op.A[k / 3] * f[k % 3];
        matvec(n, op.X, F, u);
        for (int k = 0; k < n; k++)
            v[k] = u[k] - 2.0 * a / (3.0 * eta) * f[k % 3];
        e_trans[l] = max_abs(n, v) / (2.0 * a / (3.0 * eta) * max_abs(3, f));
        /* rotation: F_j = A_j (Om x n_j) gives u = (a / 3 eta) Om x n_j */
        for (int j = 0; j < m.nv; j++) {
            const double *nj = nrm + 3 * j;
            double w[3] = {Om[1] * nj[2] - Om[2] * nj[1], Om[2] * nj[0] - Om[0] * nj[2], Om[0] * nj[1] - Om[1] * nj[0]};
            for (int d = 0; d < 3; d++) {
                F[3 * j + d] = op.A[j] * w[d];
                v[3 * j + d] = a / (3.0 * eta) * w[d];
            }
        }
        matvec(n, op.X, F, u);
        for (int k = 0; k < n; k++)
            u[k] -= v[k];
        e_rot[l] = max_abs(n, u) / max_abs(n, v);
        /* rigid modes: (C_d + Y) u with c = 1/2, and with the discrete
         * C_d = -sum_j Y_ij of docs/model.md */
        e_sum[l] = 0.0;
        double *Cd = calloc(9 * (size_t)m.nv, sizeof *Cd);
        for (int i = 0; i < m.nv; i++)
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++) {
                    double s = 0.0;
                    for (int j = 0; j < m.nv; j++)
                        s += op.Y[(size_t)(3 * i + r) * n + 3 * j + c];
                    Cd[9 * i + 3 * r + c] = -s;
                    e_sum[l] = fmax(e_sum[l], fabs(s + (r == c ? 0.5 : 0.0)));
                }
        e_rig[l] = e_rig_cd[l] = 0.0;
        for (int mode = 0; mode < 6; mode++) {
            for (int j = 0; j < m.nv; j++)
                for (int d = 0; d < 3; d++) {
                    const double *x = m.x + 3 * j;
                    /* modes 0-2 translations, 3-5 rotations about the axes */
                    double ax[3] = {mode == 3, mode == 4, mode == 5};
                    double rot[3] = {ax[1] * x[2] - ax[2] * x[1], ax[2] * x[0] - ax[0] * x[2], ax[0] * x[1] - ax[1] * x[0]};
                    F[3 * j + d] = mode < 3 ? (d == mode) : rot[d] / a;
                }
            matvec(n, op.Y, F, u);
            double r1 = 0.0, r2 = 0.0;
            for (int i = 0; i < m.nv; i++)
                for (int r = 0; r < 3; r++) {
                    double cu = 0.0;
                    for (int c = 0; c < 3; c++)
                        cu += Cd[9 * i + 3 * r + c] * F[3 * i + c];
                    r1 = fmax(r1, fabs(0.5 * F[3 * i + r] + u[3 * i + r]));
                    r2 = fmax(r2, fabs(cu + u[3 * i + r]));
                }
            e_rig[l] = fmax(e_rig[l], r1 / max_abs(n, F));
            if (mode >= 3)
                e_rig_cd[l] = fmax(e_rig_cd[l], r2 / max_abs(n, F));
        }
        free(Cd), free(F), free(u), free(v), free(nrm);
        ops_free(&op);
        tmesh_free(&m);
    }
    print_orders("null mode |X An|/|X||An|", nl, e_null);
    print_orders("translation rel. error", nl, e_trans);
    print_orders("rotation rel. error", nl, e_rot);
    print_orders("rigid (1/2 + Y) u, 6 modes", nl, e_rig);
    print_orders("|sum_j Y_ij + I/2|", nl, e_sum);
    print_orders("rotations, C_d = -sum_j Y_ij", nl, e_rig_cd);
    /* Expected orders: the flat-panel geometry error is O(h^2) for X (the
     * load is represented exactly); the polyhedral solid angle at a vertex is
     * 2 pi - O(h), so sum_j Y_ij = -1/2 I + O(h).  Each check asks for a
     * monotone decrease, the observed order on the last refinement within
     * 0.5 of the expected one, and a loose absolute bound. */
    double o_null = log2(e_null[nl - 2] / e_null[nl - 1]);
    double o_trans = log2(e_trans[nl - 2] / e_trans[nl - 1]);
    double o_rot = log2(e_rot[nl - 2] / e_rot[nl - 1]);
    double o_rig = log2(e_rig[nl - 2] / e_rig[nl - 1]);
    check(decreasing(nl, e_null) && o_null > 1.5 && e_null[nl - 1] < 2e-3, "single_layer_null_mode",
          "relative |X (A n)| shrinks under refinement: %.2e on the finest, order %.2f (> 1.5)",
          e_null[nl - 1], o_null);
    check(decreasing(nl, e_trans) && o_trans > 1.5 && e_trans[nl - 1] < 0.05, "translating_sphere",
          "u = 2a/(3 eta) f: error %.2e on the finest, order %.2f (> 1.5)", e_trans[nl - 1], o_trans);
    check(decreasing(nl, e_rot) && o_rot > 1.5 && e_rot[nl - 1] < 0.05, "rotating_sphere",
          "u = a/(3 eta) Om x n: error %.2e on the finest, order %.2f (> 1.5)", e_rot[nl - 1], o_rot);
    check(decreasing(nl, e_rig) && o_rig > 0.5 && e_rig[nl - 1] < 0.2, "rigid_modes_annihilated",
          "(1/2 + Y) on rigid modes: residual %.2e on the finest, order %.2f (> 0.5); "
          "|sum Y + I/2| = %.2e", e_rig[nl - 1], o_rig, e_sum[nl - 1]);
}

/* ---- tuned against reference ---- */

/* A sphere with every vertex moved by up to 20% of an edge: skew triangles
 * and near-singular pairs of every kind. */
static int jittered_sphere(tmesh *m)
{
    if (sphere(2, 1.0, m))
        return -1;
    unsigned s = 12345u;
    for (int k = 0; k < 3 * m->nv; k++) {
        s = s * 1103515245u + 12345u;
        m->x[k] += 0.2 * 0.3 * ((s >> 8) / 16777216.0 - 0.5);
    }
    return 0;
}

static double rel_max_diff(size_t n, const double *A, const double *B)
{
    double d = 0.0, s = 0.0;
    for (size_t k = 0; k < n; k++) {
        d = fmax(d, fabs(A[k] - B[k]));
        s = fmax(s, fabs(B[k]));
    }
    return d / s;
}

static void tuned_matches_reference(void)
{
    const char *names[3] = {"icosphere level 2", "jittered icosphere", "meshes/drop_coarse.msh"};
    for (int c = 0; c < 3; c++) {
        tmesh m;
        int rc = c == 0 ? sphere(2, 1.3, &m) : c == 1 ? jittered_sphere(&m) : msh(names[2], &m);
        if (rc) {
            check(0, "tuned_matches_reference", "%s could not be made", names[c]);
            continue;
        }
        ops ref, tun[2];
        if (assemble(&m, 0.37, NULL, 1, &ref)) {
            check(0, "tuned_matches_reference", "%s: reference failed", names[c]);
            continue;
        }
        size_t nn = (size_t)ref.n * ref.n;
        double dX[2], dY[2];
        for (int th = 0; th < 2; th++) {
            omp_set_num_threads(th + 1);
            if (assemble(&m, 0.37, NULL, 0, &tun[th]))
                check(0, "tuned_matches_reference", "%s: tuned failed", names[c]);
            dX[th] = rel_max_diff(nn, tun[th].X, ref.X);
            dY[th] = rel_max_diff(nn, tun[th].Y, ref.Y);
        }
        int same = !memcmp(tun[0].X, tun[1].X, nn * sizeof(double)) &&
                   !memcmp(tun[0].Y, tun[1].Y, nn * sizeof(double));
        check(fmax(fmax(dX[0], dX[1]), fmax(dY[0], dY[1])) <= 1e-11, "tuned_matches_reference",
              "%s (nv %d): max|diff|/max|ref| X %.1e %.1e, Y %.1e %.1e (1, 2 threads)", names[c],
              m.nv, dX[0], dX[1], dY[0], dY[1]);
        check(same, "tuned_thread_independent", "%s: 1 and 2 threads give %s results", names[c],
              same ? "bitwise identical" : "different");
        ops_free(&ref), ops_free(&tun[0]), ops_free(&tun[1]);
        tmesh_free(&m);
    }
    omp_set_num_threads(omp_get_num_procs());
}

/* ---- the rule against a converged one (the accuracy study) ---- */

/* Everything subdivided until pieces are 6 sizes away, Duffy order 20: the
 * study of docs/kernels.md shows this converged to ~1e-9 and below. */
static void converged_opts(stokes_quad_opts *o)
{
    stokes_quad_defaults(o);
    o->near_ratio = 6.0, o->far_ratio = 1e9, o->max_depth = 6, o->duffy_order = 20;
}

static double rel_inf_diff(int n, const double *A, const double *B)
{
    double d = 0.0;
    for (int i = 0; i < n; i++) {
        double s = 0.0;
        for (int j = 0; j < n; j++)
            s += fabs(A[(size_t)i * n + j] - B[(size_t)i * n + j]);
        d = s > d ? s : d;
    }
    return d / inf_norm(n, B);
}

static void quadrature_converged(void)
{
    tmesh m;
    if (msh("meshes/drop_coarse.msh", &m)) {
        check(0, "default_rule_converged", "meshes/drop_coarse.msh could not be read");
        return;
    }
    stokes_quad_opts conv;
    converged_opts(&conv);
    ops ex, op;
    if (assemble(&m, 1.0, &conv, 1, &ex) || assemble(&m, 1.0, NULL, 0, &op)) {
        check(0, "default_rule_converged", "assembly failed");
        tmesh_free(&m);
        return;
    }
    double eX = rel_inf_diff(ex.n, op.X, ex.X), eY = rel_inf_diff(ex.n, op.Y, ex.Y);
    check(eX < 2e-6 && eY < 2e-5, "default_rule_converged",
          "drop_coarse: default rule vs converged rule, |dX|/|X| = %.1e (< 2e-6), |dY|/|Y| = %.1e (< 2e-5), infinity norms",
          eX, eY);

    if (test_validate()) {
        /* the run-time part of the accuracy study: thresholds and orders */
        const double set[][4] = {{2, 3, 4, 10}, {1.5, 3, 4, 10}, {3, 3, 4, 10}, {2, 2, 4, 10},
                                 {2, 4, 4, 10}, {2, 6, 4, 10}, {2, 3, 0, 10}, {2, 3, 1, 10},
                                 {2, 3, 4, 3},  {2, 3, 4, 4},  {2, 3, 4, 6}};
        printf("  near  far  depth duffy   |dX|/|X|   |dY|/|Y|   evals/target  tuned s\n");
        for (size_t k = 0; k < sizeof set / sizeof set[0]; k++) {
            stokes_quad_opts o;
            stokes_quad_defaults(&o);
            o.near_ratio = set[k][0], o.far_ratio = set[k][1];
            o.max_depth = (int)set[k][2], o.duffy_order = (int)set[k][3];
            long long ne, ne_ref;
            ops r;
            double t0 = omp_get_wtime();
            if (assemble(&m, 1.0, &o, 0, &r))
                break;
            double t = omp_get_wtime() - t0;
            /* the rule's own cost: the reference's evaluations (the tuned
             * kernel also evaluates the far rule it replaces) */
            stokes_assemble_ref(m.nv, m.x, m.nt, m.tri, 1.0, &o, op.X, op.Y, &ne_ref);
            stokes_assemble(m.nv, m.x, m.nt, m.tri, 1.0, &o, op.X, op.Y, &ne);
            printf("  %4.1f %4.1f %4d %5d   %.2e   %.2e   %8.0f    %.3f\n", o.near_ratio,
                   o.far_ratio, o.max_depth, o.duffy_order, rel_inf_diff(ex.n, r.X, ex.X),
                   rel_inf_diff(ex.n, r.Y, ex.Y), (double)ne_ref / m.nv, t);
            ops_free(&r);
        }
    }
    ops_free(&ex), ops_free(&op);
    tmesh_free(&m);
}

int main(void)
{
    rules_exact();
    singular_integral_accuracy();
    sphere_solutions();
    tuned_matches_reference();
    quadrature_converged();
    return test_summary();
}
