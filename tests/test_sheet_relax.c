/* test_sheet_relax.c -- the sheet's quasi-static solver (sheet_relax and
 * its Newton matrix, include/sheet_solver.h): the matrix against force
 * differences, the solve against the matrix, a point load under refinement
 * and tolerance, monotone descent, and the warm-started timing of a droplet
 * run. */
#include "sheet_solver.h"
#include "testsheet.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- the Newton matrix ---- */

/* H v against (f(x - h v) - f(x + h v)) / 2h at a state where H is exact. */
static double hessian_fd_error(sheet_sim *s, const double *x, const double *v)
{
    const int n3 = 3 * s->nv;
    double *Hv = malloc(sizeof(double) * n3), *fp = malloc(sizeof(double) * n3),
           *fm = malloc(sizeof(double) * n3), *xp = malloc(sizeof(double) * n3);
    const double h = 1e-6;
    testsheet_hessian_times(s, x, v, Hv);
    for (int i = 0; i < n3; i++)
        xp[i] = x[i] + h * v[i];
    sheet_energy_forces_all(s, xp, fp, NULL);
    for (int i = 0; i < n3; i++)
        xp[i] = x[i] - h * v[i];
    sheet_energy_forces_all(s, xp, fm, NULL);
    double num = 0.0, den = 0.0;
    for (int i = 0; i < n3; i++) {
        double fd = (fm[i] - fp[i]) / (2.0 * h);
        num = fmax(num, fabs(Hv[i] - fd));
        den = fmax(den, fabs(fd));
    }
    free(Hv), free(fp), free(fm), free(xp);
    return num / den;
}

static void newton_matrix_matches_force_differences(void)
{
    sheet_sim s;
    if (!testsheet_open(&s, PROTO_ISOTROPIC, LATERAL_CLAMPED, 0))
        return;
    const int n3 = 3 * s.nv;
    double *x = malloc(sizeof(double) * n3), *v = malloc(sizeof(double) * n3);
    srand(7);
    for (int i = 0; i < n3; i++) { /* stretched, flat, slightly disordered */
        double r = (double)rand() / RAND_MAX - 0.5;
        x[i] = i % 3 == 2 ? 0.0 : 1.05 * s.x_ref[i] + 2e-3 * r;
        v[i] = (double)rand() / RAND_MAX - 0.5;
    }
    double e_sk = hessian_fd_error(&s, x, v);
    testsheet_close(&s);
    if (!testsheet_open(&s, PROTO_TENSION, LATERAL_CLAMPED, 0))
        return;
    for (int i = 0; i < n3; i++) /* heights only, on the flat sheet */
        v[i] = i % 3 == 2 ? v[i] : 0.0;
    double e_t = hessian_fd_error(&s, s.x_ref, v);
    check(e_sk < 1e-6 && e_t < 1e-6, "newton_matrix_matches_force_differences",
          "max |Hv - df| / max |df|: Skalak+bending %.2e, tension (heights) %.2e", e_sk, e_t);
    testsheet_close(&s);
    free(x), free(v);
}

/* The Newton matrix at the relaxed state, assembled densely from the
 * element matrices and solved by dposv (testsheet_newton_solve), inverts
 * the element-wise product testsheet_hessian_times on the free components:
 * positive definite there, and the two assemblies agree. */
static void newton_solve_inverts_newton_matrix(void)
{
    sheet_sim s;
    if (!testsheet_open(&s, PROTO_ISOTROPIC, LATERAL_CLAMPED, 0))
        return;
    sheet_set_strain(&s, 0.05);
    sheet_relax_stats st;
    const int n3 = 3 * s.nv;
    double *b = malloc(sizeof(double) * n3), *v = malloc(sizeof(double) * n3),
           *Hv = malloc(sizeof(double) * n3);
    if (testsheet_relax(&s, NULL, NULL, NULL, &st, "newton_solve_relax")) {
        srand(3);
        for (int i = 0; i < n3; i++)
            v[i] = b[i] = s.fixed[i] ? 0.0 : (double)rand() / RAND_MAX - 0.5;
        if (!testsheet_newton_solve(&s, v)) {
            check(0, "newton_solve_inverts_newton_matrix", "Newton matrix not positive definite");
        } else {
            testsheet_hessian_times(&s, s.x, v, Hv);
            double dev = 0.0, bmax = 0.0, vfix = 0.0;
            for (int i = 0; i < n3; i++) {
                if (s.fixed[i]) {
                    vfix = fmax(vfix, fabs(v[i]));
                    continue;
                }
                dev = fmax(dev, fabs(Hv[i] - b[i]));
                bmax = fmax(bmax, fabs(b[i]));
            }
            check(dev < 1e-9 * bmax && vfix == 0.0, "newton_solve_inverts_newton_matrix",
                  "max |H H^-1 b - b| / max |b| = %.1e on free components, prescribed %.1e",
                  dev / bmax, vfix);
        }
    }
    free(b), free(v), free(Hv);
    testsheet_close(&s);
}

/* ---- (d) point load on the clamped sheet ---- */

/* Centre deflection under a vertical force Fz on the centre vertex, at
 * relative tolerance rtol; *steps and *wall get the solver's effort. */
static double point_load_deflection(sheet_sim *s, double Fz, double rtol, int *steps,
                                    double *wall)
{
    double *f = calloc((size_t)3 * s->nv, sizeof *f);
    int c = testsheet_nearest_vertex(s, 0.0, 0.0);
    f[3 * c + 2] = Fz;
    sheet_relax_opts o = sheet_relax_opts_default();
    o.rtol = rtol;
    sheet_relax_stats st;
    double w = NAN;
    if (testsheet_relax(s, NULL, f, &o, &st, "point_load_relax"))
        w = s->x[3 * c + 2];
    *steps = st.iterations;
    *wall = st.wall_s;
    free(f);
    return w;
}

static void point_load_deflection_converges(void)
{
    const double Fz = -1.0;
    double w[3], wl[2], wall[3];
    int steps[3], n_steps_loose, nv[3];
    double wall_loose;
    mesh finest = {0};
    const int nlev = test_quick() ? 2 : 3; /* sanitizer runs: no 7.7k-vertex sheet */
    w[2] = NAN, wall[2] = 0.0, steps[2] = nv[2] = 0;
    for (int level = 0; level < nlev; level++) {
        sheet_sim s;
        if (level < 2 && !testsheet_open(&s, PROTO_CLAMPED, LATERAL_CLAMPED, level))
            return;
        if (level == 2) { /* the fine sheet split once more: 7.8k vertices */
            ds_params p = testsheet_params(PROTO_CLAMPED, LATERAL_CLAMPED, 1);
            ds_err err = {0};
            mesh r = {0};
            if (!testsheet_refine(&finest, &r) || sheet_sim_init_mesh(&s, &p, &r, &err) != DS_OK) {
                check(0, "point_load_refined_sheet", "%s", err.msg);
                mesh_free(&finest);
                return;
            }
            mesh_free(&finest);
        }
        nv[level] = s.nv;
        w[level] = point_load_deflection(&s, Fz, 1e-10, &steps[level], &wall[level]);
        if (level < 2) {
            memcpy(s.x, s.x_ref, sizeof(double) * 3 * s.nv);
            wl[level] = point_load_deflection(&s, Fz, 1e-6, &n_steps_loose, &wall_loose);
        }
        if (level == 1 && nlev > 2) { /* keep its mesh for the next level */
            finest = s.m;
            memset(&s.m, 0, sizeof s.m);
        }
        testsheet_close(&s);
    }
    check(fabs(wl[0] - w[0]) < 1e-5 * fabs(w[0]) && fabs(wl[1] - w[1]) < 1e-5 * fabs(w[1]),
          "point_load_independent_of_tolerance",
          "w(rtol 1e-10) - w(rtol 1e-6): coarse %.1e, fine %.1e", w[0] - wl[0], w[1] - wl[1]);
    /* Foppl membrane near the load: w ~ w0 - c r^(2/3), so the vertex value
     * converges like h^(2/3): successive changes shrink by ~0.63 */
    double d1 = w[1] - w[0], d2 = w[2] - w[1];
    int ok = nlev > 2 ? isfinite(w[2]) && fabs(d2) < fabs(d1) : fabs(d1) < 0.05 * fabs(w[1]);
    check(ok, "point_load_deflection_converges",
          "Fz = %g, d = 0.02, centre deflection: nv %d: %.6f (%d steps, %.3f s); nv %d: %.6f "
          "(%d steps, %.3f s); nv %d: %.6f (%d steps, %.3f s); changes %.2e, %.2e (ratio %.2f)",
          Fz, nv[0], w[0], steps[0], wall[0], nv[1], w[1], steps[1], wall[1], nv[2], w[2],
          steps[2], wall[2], d1, d2, d2 / d1);
}

/* ---- (f) monotone descent, tolerance, timing, warm start, holding ---- */

/* One Newton step per call from the same start: the energy sequence the
 * caller sees must never rise. */
static void relax_energy_decreases_monotonically(void)
{
    sheet_sim s;
    if (!testsheet_open(&s, PROTO_CLAMPED, LATERAL_CLAMPED, 0))
        return;
    double *f = calloc((size_t)3 * s.nv, sizeof *f), *g = malloc(sizeof(double) * 3 * s.nv);
    f[3 * testsheet_nearest_vertex(&s, 0.0, 0.0) + 2] = -1.0;
    sheet_relax_opts o = sheet_relax_opts_default();
    o.max_iter = 1;
    double E_prev = INFINITY, worst_rise = -INFINITY;
    int calls = 0, converged = 0;
    for (; calls < 200 && !converged; calls++) {
        sheet_relax_stats st;
        converged = sheet_relax(testsheet_solver(&s), NULL, f, &o, &st, NULL) == DS_OK;
        double E;
        sheet_energy_forces(&s, s.x, g, &E);
        for (int i = 0; i < 3 * s.nv; i++)
            E -= f[i] * s.x[i];
        if (calls > 0)
            worst_rise = fmax(worst_rise, (E - E_prev) / fabs(E_prev));
        E_prev = E;
    }
    check(converged && worst_rise <= 1e-13, "relax_energy_decreases_monotonically",
          "point load, coarse, one step per call: %d calls to converge, largest relative "
          "energy rise %.1e",
          calls, worst_rise);
    free(f);
    free(g);
    testsheet_close(&s);
}

/* The droplet's use: relaxed sheet, then a small change each step. */
static void warm_started_relax_is_fast(int fine)
{
    sheet_sim s;
    if (!testsheet_open(&s, PROTO_ISOTROPIC, LATERAL_CLAMPED, fine))
        return;
    double *f = calloc((size_t)3 * s.nv, sizeof *f);
    unsigned char *hold = calloc((size_t)3 * s.nv, 1);
    sheet_set_strain(&s, 0.05);
    sheet_relax_stats st0, st;
    if (!testsheet_relax(&s, NULL, NULL, NULL, &st0, "warm_relax"))
        goto done;
    /* a droplet-like load: downward pressure 1 on the disc r < 1 */
    for (int v = 0; v < s.nv; v++)
        if (hypot(s.x_ref[3 * v], s.x_ref[3 * v + 1]) < 1.0)
            f[3 * v + 2] = -s.friction[v] / s.xi_sh;
    sheet_relax_stats sl;
    if (!testsheet_relax(&s, NULL, f, NULL, &sl, "warm_relax_loaded"))
        goto done;
    double t_sum = 0.0, worst = 0.0;
    int it_max = 0, n_fact = 0;
    const int nstep = 5;
    for (int k = 1; k <= nstep; k++) { /* ramp: strain +1e-4, load +0.1 % per step */
        sheet_set_strain(&s, 0.05 + 1e-4 * k);
        for (int v = 0; v < s.nv; v++)
            f[3 * v + 2] *= 1.001;
        if (!testsheet_relax(&s, NULL, f, NULL, &st, "warm_relax_step"))
            goto done;
        t_sum += st.wall_s;
        it_max = st.iterations > it_max ? st.iterations : it_max;
        n_fact += st.factorizations;
        worst = fmax(worst, st.residual / st.f_scale);
    }
    /* timing is printed, not tested (shared machine): the check is that a
     * warm start needs few iterations and reaches the tolerance.  Since the
     * quasi-Newton steps with the kept factor (one solve each) the solver
     * trades a factorisation for a few more of them where that is cheaper:
     * coarse, 4 iterations with 1 factorisation before, 11 with none after
     * (0.010 -> 0.004 s per step); so at most 12 iterations and at most one
     * factorisation in all. */
    check(it_max <= 12 && n_fact <= 1 && worst <= 1e-8, "warm_started_relax_is_fast",
          "%s (nv %d, L blocks %d): cold stretch %d steps %.3f s; load on %d steps %.3f s "
          "(dz_c %.4f); %d warm steps: <= %d iterations, %d factorisations in all, %.4f s each, "
          "rel |f| <= %.1e",
          testsheet_name(fine), s.nv, testsheet_solver(&s)->chol.nnz, st0.iterations, st0.wall_s, sl.iterations,
          sl.wall_s, s.x[3 * testsheet_nearest_vertex(&s, 0, 0) + 2], nstep, it_max, n_fact, t_sum / nstep,
          worst);
    /* hold the loaded disc where it is and relax the rest against it */
    for (int v = 0; v < s.nv; v++)
        if (f[3 * v + 2] != 0.0)
            hold[3 * v] = hold[3 * v + 1] = hold[3 * v + 2] = 1;
    double *x_before = malloc(sizeof(double) * 3 * s.nv);
    memcpy(x_before, s.x, sizeof(double) * 3 * s.nv);
    for (int v = 0; v < s.nv; v++)
        if (hold[3 * v])
            s.x[3 * v + 2] -= 0.01; /* the droplet pushes the wetted sheet down */
    memcpy(x_before, s.x, sizeof(double) * 3 * s.nv);
    if (testsheet_relax(&s, hold, NULL, NULL, &st, "hold_relax")) {
        double moved = 0.0;
        for (int i = 0; i < 3 * s.nv; i++)
            if (hold[i])
                moved = fmax(moved, fabs(s.x[i] - x_before[i]));
        check(moved == 0.0 && st.converged, "held_vertices_stay_rest_relaxes",
              "%s: held moved %.1e, free |f| = %.1e (of %.2g), %d steps, %.3f s",
              testsheet_name(fine), moved, st.residual, st.f_scale, st.iterations, st.wall_s);
    }
    free(x_before);
done:
    free(f);
    free(hold);
    testsheet_close(&s);
}

/* ---- (g) Levenberg-Marquardt steps on a slack sheet ---- */

/* The droplet's sheet step where the projected Newton matrix stalls:
 * uniaxial e = 0.15 with free lateral edges (slack, compressed near the
 * grips), a droplet-like load (Laplace pressure 2 down on r < 1, the line's
 * pull 1 per length up along r = 1, balanced) and the implicit-Euler
 * friction term of a step dt = 5e-3.  From the same start both solvers
 * must reach the same state: each stops at |f| <= rtol f_scale, so the two
 * differ by at most 2 rtol f_scale / c_min in the metric of the step
 * matrix, c_min the smallest friction term (the step's energy is convex
 * about its minimum with at least that curvature).  Iteration counts are
 * deterministic and compared; wall times only printed. */
static void levenberg_matches_projected_newton(void)
{
    sheet_sim s;
    if (!testsheet_open(&s, PROTO_UNIAXIAL, LATERAL_FREE, 0))
        return;
    const int n3 = 3 * s.nv;
    double *f = calloc((size_t)n3, sizeof *f), *x0 = malloc(sizeof(double) * n3),
           *x1 = malloc(sizeof(double) * n3), *c = malloc(sizeof(double) * s.nv);
    sheet_relax_opts o = sheet_relax_opts_default();
    o.max_iter = 400;
    sheet_relax_stats st1, stp;
    sheet_set_strain(&s, 0.0);
    double h = mesh_mean_edge(&s.m, s.x_ref), c_min = INFINITY, dt = 5e-3;
    double up = 0.0, down = 0.0; /* the ring's share of area / h: balance it */
    for (int v = 0; v < s.nv; v++) {
        double r = hypot(s.x[3 * v], s.x[3 * v + 1]), A = s.friction[v] / s.xi_sh;
        down += r < 1.0 ? 2.0 * A : 0.0;
        up += fabs(r - 1.0) < 0.5 * h ? A / h : 0.0;
    }
    for (int v = 0; v < s.nv; v++) {
        double r = hypot(s.x[3 * v], s.x[3 * v + 1]), A = s.friction[v] / s.xi_sh;
        f[3 * v + 2] = (r < 1.0 ? -2.0 * A : 0.0) + (fabs(r - 1.0) < 0.5 * h ? A / h * down / up : 0.0);
        c[v] = s.friction[v] / dt;
        if (!s.fixed[3 * v + 2])
            c_min = fmin(c_min, c[v]);
    }
    memcpy(x0, s.x, sizeof(double) * n3);
    o.prox_c = c;
    o.prox_x = x0;
    o.rtol = 1e-7;
    o.max_iter = 4000;
    o.levenberg = 1;
    testsheet_solver(&s)->factor_valid = 0;
    if (!testsheet_relax(&s, NULL, f, &o, &st1, "levenberg_step"))
        goto done;
    memcpy(x1, s.x, sizeof(double) * n3);
    memcpy(s.x, x0, sizeof(double) * n3);
    o.levenberg = 0;
    testsheet_solver(&s)->factor_valid = 0;
    if (!testsheet_relax(&s, NULL, f, &o, &stp, "projected_newton_step"))
        goto done;
    double dx = 0.0, zmin = 0.0;
    for (int i = 0; i < n3; i++) {
        dx = fmax(dx, fabs(x1[i] - s.x[i]));
        if (i % 3 == 2)
            zmin = fmin(zmin, x1[i]);
    }
    double bound = 2.0 * o.rtol * fmax(st1.f_scale, stp.f_scale) / c_min;
    check(dx <= bound && st1.iterations < stp.iterations, "levenberg_matches_projected_newton",
          "free lateral edges e = 0, droplet-like load, dt %.0e: max |dx| %.2e <= %.2e "
          "(2 rtol f_scale / c_min); Levenberg %d iterations (%d factorisations, %d shifts, "
          "%.3f s), projected Newton %d (%d, %.3f s); deepest z %.4f",
          dt, dx, bound, st1.iterations, st1.factorizations, st1.shifts, st1.wall_s,
          stp.iterations, stp.factorizations, stp.wall_s, zmin);
done:
    free(f);
    free(x0);
    free(x1);
    free(c);
    testsheet_close(&s);
}

int main(void)
{
    newton_matrix_matches_force_differences();
    newton_solve_inverts_newton_matrix();
    point_load_deflection_converges();
    relax_energy_decreases_monotonically();
    for (int fine = 0; fine < 2; fine++)
        warm_started_relax_is_fast(fine);
    levenberg_matches_projected_newton();
    return test_summary();
}
