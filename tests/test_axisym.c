/* test_axisym.c -- the axisymmetric equilibrium model (include/axisym.h,
 * docs/axisym.md) against exact answers: the spherical cap on the rigid
 * plane and the Neumann lens on the tension sheet, at the default degrees
 * to the 1e-5 (lengths) and 1e-3 deg (angles); their exponential
 * convergence in the degree; the exactness of the discrete gradient that
 * certifies an equilibrium; and, on the clamped disc, Young's law at the
 * line (the sheet has bending, so no kink: the micro angle against the
 * sheet is theta_eq, a consequence of the contact line's free sliding). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "axisym.h"
#include "testutil.h"

#define DEG (180.0 / M_PI)
/* Richardson-extrapolated central differences at h and h/2: the measured
 * mismatch falls as h^4 (8.3e-6, 6.6e-8, 8.2e-10 at h = 1e-3, 3e-4, 1e-4)
 * down to rounding, 1.7e-11 at h = 3e-5 and 5e-11 at 1e-5. */
#define HSTEP 3e-5

/* Moduli of SPEC section 1 at thickness d (params_kS etc.). */
static void skalak_moduli(ax_scene *sc, double d)
{
    const double E = 1531.39, nu = 0.49;
    sc->kS = 1.5 * E * d / (1.0 + nu);
    sc->kA = 1.5 * nu * E * d / (1.0 - nu * nu);
    sc->kb = E * d * d * d / (12.0 * (1.0 - nu * nu));
}

/* Solve sc; returns the status and fills mt. */
static int solve(const ax_scene *sc, ax_model *M, ax_metrics *mt, ds_err *err)
{
    int rc = ax_model_init(M, sc, err);
    if (rc != DS_OK)
        return rc;
    rc = ax_solve(M, err);
    ax_measure(M, 1.46, mt);
    return rc;
}

static void rigid_caps_match_the_exact_cap(void)
{
    double worst = 0.0, wall = 0.0, res = 0.0;
    int ok = 1;
    for (int th = 30; th <= 150; th += 15) {
        ax_scene sc;
        ax_scene_defaults(&sc);
        sc.theta_eq = th / DEG;
        ax_model M;
        ax_metrics mt;
        ds_err err = {0};
        int rc = solve(&sc, &M, &mt, &err);
        double a, h;
        ax_exact_cap(sc.V0, sc.theta_eq, &a, &h);
        double ea = rel_err(mt.contact_radius, a), eh = rel_err(mt.h, h);
        double et = fabs(mt.theta_micro - sc.theta_eq) * DEG;
        /* the volume to the stopping test's constraint tolerance */
        int pass = rc == DS_OK && M.converged && ea < 1e-5 && eh < 1e-5 && et < 1e-3 &&
                   fabs(mt.volume_rel_error) < AX_TOL;
        char name[64];
        snprintf(name, sizeof name, "rigid_cap_%d_deg_is_exact", th);
        check(pass, name,
              "a %.10f (exact %.10f, %.1e), h %.10f (%.1e), theta_micro %+.1e deg, V %.1e, "
              "%d Newton iterations, residual %.1e, %.2g s (tol 1e-5)",
              mt.contact_radius, a, ea, mt.h, eh, et, mt.volume_rel_error, M.iterations,
              M.residual, M.wall_s);
        ok = ok && pass;
        worst = fmax(worst, fmax(ea, eh));
        wall = fmax(wall, M.wall_s);
        res = fmax(res, M.residual);
        ax_model_free(&M);
    }
    check(ok && worst < 1e-5, "rigid_caps_within_1e-5",
          "30..150 deg: largest relative error of a, h %.1e, largest residual %.1e, slowest "
          "solve %.3f s", worst, res, wall);
}

/* Errors of the cap (theta) or the lens (T = 2, theta) at degree N. */
static double error_at(int kind, double theta, int N)
{
    ax_scene sc;
    ax_scene_defaults(&sc);
    sc.kind = kind;
    sc.theta_eq = theta;
    sc.n_cap = sc.n_in = N;
    sc.n_out = 3 * N / 2;
    ax_model M;
    ax_metrics mt;
    ds_err err = {0};
    int rc = solve(&sc, &M, &mt, &err);
    double e;
    if (kind == AX_RIGID) {
        double a, h;
        ax_exact_cap(sc.V0, theta, &a, &h);
        e = fmax(rel_err(mt.contact_radius, a), rel_err(mt.h, h));
    } else {
        double a, hu, hl, tu, tl;
        ax_exact_lens(sc.V0, sc.tension, theta, &a, &hu, &hl, &tu, &tl);
        e = fmax(fmax(rel_err(mt.contact_radius, a), rel_err(mt.h_u, hu)), rel_err(mt.h_l, hl));
    }
    ax_model_free(&M);
    return rc == DS_OK ? e : INFINITY;
}

/* Spectral convergence: the error falls geometrically in the degree, at
 * least tenfold per two degrees until the rounding floor (1e-12); printed
 * with the rate per degree and the local algebraic order log(e1/e2)/log(N2/N1)
 * (which grows with N: no finite order). */
static void convergence_is_exponential(const char *name, int kind, double theta)
{
    int Ns[] = {4, 6, 8, 10, 12, 14, 16};
    double e[7];
    char line[400];
    int len = 0, ok = 1;
    for (int i = 0; i < 7; i++) {
        e[i] = error_at(kind, theta, Ns[i]);
        len += snprintf(line + len, sizeof line - len, " N%d %.1e", Ns[i], e[i]);
        if (i > 0 && e[i - 1] > 1e-12 && !(e[i] < 0.1 * e[i - 1] || e[i] < 1e-12))
            ok = 0;
    }
    double rate = log(e[0] / e[3]) / (Ns[3] - Ns[0]);
    double p1 = log(e[0] / e[1]) / log(6.0 / 4.0), p2 = log(e[2] / e[3]) / log(10.0 / 8.0);
    check(ok && e[6] < 1e-10, name,
          "max rel. error of a, h (h_u, h_l):%s; e ~ exp(-%.2f N); local order %.1f (N 4-6) -> "
          "%.1f (N 8-10)", line, rate, p1, p2);
}

/* The exact lens against the project's lens (tests/tension_lens.sh,
 * scripts/convergence_tables.py: T = 2, 90 deg), then the equilibria. */
static void lens_matches_neumann(void)
{
    double a, hu, hl, tu, tl;
    ax_exact_lens(2.0 * M_PI / 3.0, 2.0, M_PI / 2, &a, &hu, &hl, &tu, &tl);
    check(fabs(a - 1.03763) < 5e-6 && fabs(hu - 0.80375) < 5e-6 && fabs(hl - 0.26792) < 5e-6 &&
              fabs(tu * DEG - 75.522) < 5e-4 && fabs(tl * DEG - 28.955) < 5e-4,
          "exact_lens_as_tension_lens_sh", "a %.6f h_u %.6f h_l %.6f theta_u %.4f theta_l %.4f "
          "(tests/tension_lens.sh: 1.03763 0.80375 0.26792 75.522 28.955)", a, hu, hl, tu * DEG,
          tl * DEG);
    const double cases[4][2] = {{2.0, 90.0}, {4.0, 90.0}, {2.0, 60.0}, {2.0, 120.0}};
    for (int c = 0; c < 4; c++) {
        ax_scene sc;
        ax_scene_defaults(&sc);
        sc.kind = AX_TENSION;
        sc.tension = cases[c][0];
        sc.theta_eq = cases[c][1] / DEG;
        ax_model M;
        ax_metrics mt;
        ds_err err = {0};
        int rc = solve(&sc, &M, &mt, &err);
        ax_exact_lens(sc.V0, sc.tension, sc.theta_eq, &a, &hu, &hl, &tu, &tl);
        double ea = rel_err(mt.contact_radius, a), eu = rel_err(mt.h_u, hu),
               el = rel_err(mt.h_l, hl);
        double du = (mt.theta_u - tu) * DEG, dl = (mt.theta_l - tl) * DEG;
        /* Neumann: the micro angle against the flat dry sheet is theta_u,
         * against the wetted base theta_u + theta_l */
        double dm = (mt.theta_micro - tu) * DEG, db = (mt.theta_micro_base - tu - tl) * DEG;
        int pass = rc == DS_OK && M.converged && ea < 1e-5 && eu < 1e-5 && el < 1e-5 &&
                   fabs(du) < 1e-3 && fabs(dl) < 1e-3 && fabs(dm) < 1e-3 && fabs(db) < 1e-3 &&
                   fabs(mt.contact_line_z) < 1e-8;
        char name[64];
        snprintf(name, sizeof name, "lens_T%g_%g_deg_is_neumann", cases[c][0], cases[c][1]);
        check(pass, name,
              "a %.1e h_u %.1e h_l %.1e (rel.), theta_u %+.1e theta_l %+.1e micro %+.1e / %+.1e "
              "deg, line at z %.1e, %d iterations, residual %.1e, %.3f s (tol 1e-5, 1e-3 deg)",
              ea, eu, el, du, dl, dm, db, mt.contact_line_z, M.iterations, M.residual, M.wall_s);
        ax_model_free(&M);
    }
}

/* The certificate is only as good as the gradient: the energy and every
 * constraint of the clamped disc against central differences of their
 * values at a perturbed state (all three segments, bending included). */
static void gradient_is_the_energys(void)
{
    ax_scene sc;
    ax_scene_defaults(&sc);
    sc.kind = AX_SKALAK;
    skalak_moduli(&sc, 0.02);
    sc.n_cap = sc.n_in = sc.n_out = 8;
    ax_model M;
    ds_err err = {0};
    if (ax_model_init(&M, &sc, &err) != DS_OK) {
        check(0, "gradient_is_the_energys", "%s", err.msg);
        return;
    }
    for (int j = 0; j < M.n; j++)
        M.x[j] += 0.01 * sin(3.0 * j);
    double worst = 0.0;
    for (int f = -1; f < M.m; f++) {
        const ax_functional *F = f < 0 ? &M.energy : &M.cons[f];
        double *g = calloc((size_t)M.n, sizeof(double));
        ax_functional_eval(F, M.x, M.n, g, NULL, 0.0);
        double scale = 1e-300, e = 0.0;
        for (int j = 0; j < M.n; j++) {
            double xj = M.x[j], D[2];
            for (int r = 0; r < 2; r++) {
                double h = (r ? 0.5 : 1.0) * HSTEP;
                M.x[j] = xj + h;
                double fp = ax_functional_eval(F, M.x, M.n, NULL, NULL, 0.0);
                M.x[j] = xj - h;
                double fm = ax_functional_eval(F, M.x, M.n, NULL, NULL, 0.0);
                D[r] = (fp - fm) / (2 * h);
            }
            M.x[j] = xj;
            e = fmax(e, fabs((4.0 * D[1] - D[0]) / 3.0 - g[j]));
            scale = fmax(scale, fabs(g[j]));
        }
        worst = fmax(worst, e / scale);
        free(g);
    }
    check(worst < 1e-9, "gradient_is_the_energys",
          "energy and %d constraints of the clamped disc: max |grad - Richardson-extrapolated "
          "central difference| / max |grad| = %.1e (tol 1e-9)", M.m, worst);
    ax_model_free(&M);
}

/* Clamped disc, R = 2: the scenes converge, certified; with bending
 * there is no kink, and the line slides freely over the sheet, so the
 * micro angle against the sheet is theta_eq (Young); the degree doubled
 * changes h_l, h_u, a by less than 1e-5. */
static void clamped_disc_equilibria(void)
{
    const double ds[3] = {0.01, 0.02, 0.045}, th[3] = {60.0, 90.0, 120.0};
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) {
            if (test_quick() && !(i == 1 && k == 1))
                continue;
            ax_scene sc;
            ax_scene_defaults(&sc);
            sc.kind = AX_SKALAK;
            sc.theta_eq = th[k] / DEG;
            skalak_moduli(&sc, ds[i]);
            ax_model M;
            ax_metrics mt;
            ds_err err = {0};
            int rc = solve(&sc, &M, &mt, &err);
            double wall = M.wall_s;
            int its = M.iterations;
            double res = M.residual, fs = M.force_scale;
            ax_model_free(&M);
            ax_scene fine = sc;
            fine.n_cap = 40;
            fine.n_in = 48;
            fine.n_out = 64;
            ax_metrics mf;
            int rcf = solve(&fine, &M, &mf, &err);
            ax_model_free(&M);
            double dl = rel_err(mt.h_l, mf.h_l), du = rel_err(mt.h_u, mf.h_u),
                   da = rel_err(mt.contact_radius, mf.contact_radius);
            double dm = (mt.theta_micro - sc.theta_eq) * DEG;
            char name[64];
            snprintf(name, sizeof name, "clamped_disc_d%g_%g_deg", ds[i], th[k]);
            check(rc == DS_OK && rcf == DS_OK && dl < 1e-5 && du < 1e-5 && da < 1e-5 &&
                      fabs(dm) < 1e-3 && fabs(mt.volume_rel_error) < AX_TOL,
                  name,
                  "h_l %.7f h_u %.7f a %.7f theta_l %.3f theta_u %.3f; against degrees 40/48/64 "
                  "%.1e %.1e %.1e; theta_micro - theta_eq %+.1e deg; %d iterations, residual "
                  "%.1e (force scale %.2g), %.3f s", mt.h_l, mt.h_u, mt.contact_radius,
                  mt.theta_l * DEG, mt.theta_u * DEG, dl, du, da, dm, its, res, fs, wall);
        }
}

/* Isotropic stretch of the disc: the equilibrium exists at every strain of
 * the protocol and the line still obeys Young's law. */
static void isotropic_disc_equilibria(void)
{
    for (int k = 0; k <= 3; k++) {
        if (test_quick() && k != 1)
            continue;
        ax_scene sc;
        ax_scene_defaults(&sc);
        sc.kind = AX_SKALAK;
        sc.strain = 0.1 * k;
        skalak_moduli(&sc, 0.02);
        ax_model M;
        ax_metrics mt;
        ds_err err = {0};
        int rc = solve(&sc, &M, &mt, &err);
        double dm = (mt.theta_micro - sc.theta_eq) * DEG;
        char name[64];
        snprintf(name, sizeof name, "isotropic_disc_e%.1f", sc.strain);
        check(rc == DS_OK && M.converged && fabs(dm) < 1e-3, name,
              "h_l %.6f h_u %.6f a %.6f focal length %.5f; theta_micro - theta_eq %+.1e deg; "
              "%d iterations, residual %.1e, %.3f s", mt.h_l, mt.h_u, mt.contact_radius,
              mt.focal_length, dm, M.iterations, M.residual, M.wall_s);
        ax_model_free(&M);
    }
}

int main(void)
{
    rigid_caps_match_the_exact_cap();
    convergence_is_exponential("rigid_cap_60_converges_exponentially", AX_RIGID, M_PI / 3);
    convergence_is_exponential("rigid_cap_150_converges_exponentially", AX_RIGID,
                               150.0 / DEG);
    lens_matches_neumann();
    convergence_is_exponential("lens_T2_90_converges_exponentially", AX_TENSION, M_PI / 2);
    gradient_is_the_energys();
    clamped_disc_equilibria();
    isotropic_disc_equilibria();
    return test_summary();
}
