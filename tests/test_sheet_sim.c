/* test_sheet_sim.c -- the sheet as a simulation module (include/sheet.h)
 * without a droplet: protocol boundary conditions and schedule, the Newton
 * matrix against force differences, relaxed homogeneous stretches against
 * the Skalak continuum, a point load under refinement, a membrane under
 * pressure against the series solution, and the solver's monotone descent
 * and timing. */
#include "sheet.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *mesh_path[2] = {"meshes/sheet_coarse.msh", "meshes/sheet_fine.msh"};
static const char *mesh_name[2] = {"coarse", "fine"};

static ds_params params_for(int protocol, int lateral, int fine)
{
    ds_params p;
    params_defaults(&p);
    p.protocol = protocol;
    p.lateral = lateral;
    snprintf(p.sheet_mesh, sizeof p.sheet_mesh, "%s", mesh_path[fine]);
    return p;
}

static int open_sheet(sheet_sim *s, int protocol, int lateral, int fine)
{
    ds_params p = params_for(protocol, lateral, fine);
    ds_err err = {0};
    if (sheet_sim_init(s, &p, &err) != DS_OK) {
        check(0, "sheet_sim_init", "%s", err.msg);
        return 0;
    }
    return 1;
}

static int relax(sheet_sim *s, const unsigned char *hold, const double *f_ext,
                 const sheet_relax_opts *o, sheet_relax_stats *st, const char *what)
{
    ds_err err = {0};
    int rc = sheet_relax(s, hold, f_ext, o, st, &err);
    if (rc != DS_OK)
        check(0, what, "sheet_relax: %s", err.msg);
    return rc == DS_OK;
}

/* In-plane deformation gradient of triangle t, row-major 2x2 (dx/dX). */
static void plane_gradient(const sheet_sim *s, int t, double *Fp)
{
    const int *v = s->m.tri + 3 * t;
    double R[4], D[4];
    for (int d = 0; d < 2; d++) {
        R[2 * d] = s->x_ref[3 * v[1] + d] - s->x_ref[3 * v[0] + d];
        R[2 * d + 1] = s->x_ref[3 * v[2] + d] - s->x_ref[3 * v[0] + d];
        D[2 * d] = s->x[3 * v[1] + d] - s->x[3 * v[0] + d];
        D[2 * d + 1] = s->x[3 * v[2] + d] - s->x[3 * v[0] + d];
    }
    double det = R[0] * R[3] - R[1] * R[2];
    double Ri[4] = {R[3] / det, -R[1] / det, -R[2] / det, R[0] / det};
    Fp[0] = D[0] * Ri[0] + D[1] * Ri[2];
    Fp[1] = D[0] * Ri[1] + D[1] * Ri[3];
    Fp[2] = D[2] * Ri[0] + D[3] * Ri[2];
    Fp[3] = D[2] * Ri[1] + D[3] * Ri[3];
}

static void centroid_ref(const sheet_sim *s, int t, double *c)
{
    const int *v = s->m.tri + 3 * t;
    for (int d = 0; d < 2; d++)
        c[d] = (s->x_ref[3 * v[0] + d] + s->x_ref[3 * v[1] + d] + s->x_ref[3 * v[2] + d]) / 3.0;
}

static double max_abs_z(const sheet_sim *s)
{
    double z = 0.0;
    for (int v = 0; v < s->nv; v++)
        z = fmax(z, fabs(s->x[3 * v + 2]));
    return z;
}

static int nearest_vertex(const sheet_sim *s, double X, double Y)
{
    int best = 0;
    for (int v = 1; v < s->nv; v++) {
        double d = hypot(s->x_ref[3 * v] - X, s->x_ref[3 * v + 1] - Y);
        if (d < hypot(s->x_ref[3 * best] - X, s->x_ref[3 * best + 1] - Y))
            best = v;
    }
    return best;
}

/* ---- protocols ---- */

static void strain_schedule_ramps_then_holds(void)
{
    ds_params p = params_for(PROTO_ISOTROPIC, LATERAL_CLAMPED, 0);
    p.strain = 0.05;
    p.t_relax = 0.05;
    p.strain_rate = 0.5;
    double e0 = sheet_strain_at(&p, 0.04), e1 = sheet_strain_at(&p, 0.1),
           e2 = sheet_strain_at(&p, 1.0), tend = sheet_strain_end(&p);
    check(e0 == 0.0 && fabs(e1 - 0.025) < 1e-15 && e2 == 0.05 && fabs(tend - 0.15) < 1e-15,
          "strain_schedule_ramps_then_holds", "e(0.04) = %g, e(0.1) = %g, e(1) = %g, end %g", e0,
          e1, e2, tend);
    p.protocol = PROTO_CLAMPED;
    check(sheet_strain_at(&p, 1.0) == 0.0, "strain_schedule_clamped_is_zero", "e = %g",
          sheet_strain_at(&p, 1.0));
}

/* Count prescribed components per direction. */
static void count_mask(const sheet_sim *s, int *n)
{
    n[0] = n[1] = n[2] = 0;
    for (int i = 0; i < 3 * s->nv; i++)
        n[i % 3] += s->fixed[i] != 0;
}

static void boundary_conditions_per_protocol(void)
{
    static const struct {
        int protocol, lateral;
        const char *name;
    } cases[] = {{PROTO_CLAMPED, LATERAL_CLAMPED, "clamped"},
                 {PROTO_ISOTROPIC, LATERAL_CLAMPED, "isotropic"},
                 {PROTO_UNIAXIAL, LATERAL_CLAMPED, "uniaxial/clamped"},
                 {PROTO_UNIAXIAL, LATERAL_CONTROLLED, "uniaxial/controlled"},
                 {PROTO_UNIAXIAL, LATERAL_FREE, "uniaxial/free"},
                 {PROTO_TENSION, LATERAL_CLAMPED, "tension"}};
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        sheet_sim s;
        if (!open_sheet(&s, cases[c].protocol, cases[c].lateral, 0))
            return;
        const double e = 0.1;
        sheet_set_strain(&s, e);
        int n[3];
        count_mask(&s, n);
        /* worst deviation of a prescribed component from its rule */
        double dev = 0.0;
        for (int b = 0; b < s.m.nbnd; b++) {
            int v = s.m.bnd[b];
            const double *X = s.x_ref + 3 * v, *x = s.x + 3 * v;
            int on_x = (s.side[v] & (SIDE_XMIN | SIDE_XMAX)) != 0;
            double sx = 1.0, sy = 1.0;
            if (cases[c].protocol == PROTO_ISOTROPIC)
                sx = sy = 1.0 + e;
            if (cases[c].protocol == PROTO_UNIAXIAL) {
                sx = 1.0 + e;
                sy = cases[c].lateral == LATERAL_CONTROLLED ? 1.0 - 0.49 * e : 1.0;
                if (cases[c].lateral == LATERAL_FREE && !on_x)
                    continue;
            }
            dev = fmax(dev, fabs(x[0] - sx * X[0]) + fabs(x[1] - sy * X[1]) + fabs(x[2]));
        }
        check(dev < 1e-14, "boundary_conditions_follow_protocol",
              "%-20s prescribed x/y/z components %d/%d/%d of %d boundary vertices, deviation %.1e",
              cases[c].name, n[0], n[1], n[2], s.m.nbnd, dev);
        sheet_sim_free(&s);
    }
}

static void friction_sums_to_sheet_area(void)
{
    sheet_sim s;
    if (!open_sheet(&s, PROTO_CLAMPED, LATERAL_CLAMPED, 0))
        return;
    double sum = 0.0;
    for (int v = 0; v < s.nv; v++)
        sum += s.friction[v];
    check(rel_err(sum, 1e-3 * 16.0) < 1e-12, "friction_is_xi_times_dual_area",
          "sum xi_sh A_k = %.15g, xi_sh x 16 = %.15g", sum, 16e-3);
    sheet_sim_free(&s);
}

/* ---- the Newton matrix ---- */

/* H v against (f(x - h v) - f(x + h v)) / 2h at a state where H is exact. */
static double hessian_fd_error(sheet_sim *s, const double *x, const double *v)
{
    const int n3 = 3 * s->nv;
    double *Hv = malloc(sizeof(double) * n3), *fp = malloc(sizeof(double) * n3),
           *fm = malloc(sizeof(double) * n3), *xp = malloc(sizeof(double) * n3);
    const double h = 1e-6;
    sheet_hessian_times(s, x, v, Hv);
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
    if (!open_sheet(&s, PROTO_ISOTROPIC, LATERAL_CLAMPED, 0))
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
    sheet_sim_free(&s);
    if (!open_sheet(&s, PROTO_TENSION, LATERAL_CLAMPED, 0))
        return;
    for (int i = 0; i < n3; i++) /* heights only, on the flat sheet */
        v[i] = i % 3 == 2 ? v[i] : 0.0;
    double e_t = hessian_fd_error(&s, s.x_ref, v);
    check(e_sk < 1e-6 && e_t < 1e-6, "newton_matrix_matches_force_differences",
          "max |Hv - df| / max |df|: Skalak+bending %.2e, tension (heights) %.2e", e_sk, e_t);
    sheet_sim_free(&s);
    free(x), free(v);
}

/* ---- (a) isotropic stretch ---- */

static void isotropic_stretch_gives_equibiaxial_tension(int fine)
{
    sheet_sim s;
    if (!open_sheet(&s, PROTO_ISOTROPIC, LATERAL_CLAMPED, fine))
        return;
    const double e = 0.05, lam = 1.0 + e, C = s.kA / s.kS;
    sheet_set_strain(&s, e); /* boundary jumps, interior still at reference */
    sheet_relax_stats st;
    if (!relax(&s, NULL, NULL, NULL, &st, "isotropic_relax"))
        goto done;
    double T0 = s.kS / 3.0 * (lam * lam - 1.0) * (1.0 + C * lam * lam * (1.0 + lam * lam));
    double *T = malloc(sizeof(double) * 9 * s.nt), err = 0.0;
    sheet_stress(&s, s.x, T);
    for (int t = 0; t < s.nt; t++) {
        const double *Tt = T + 9 * t;
        err = fmax(err, fmax(fabs(Tt[0] - T0), fabs(Tt[4] - T0)) / T0);
        err = fmax(err, fmax(fabs(Tt[1]), fabs(Tt[8])) / T0);
    }
    check(err < 1e-6 && max_abs_z(&s) == 0.0, "isotropic_stretch_gives_equibiaxial_tension",
          "%s: T0 = Gs(l^2-1)[1+C l^2(1+l^2)] = %.10g, max rel dev %.2e, max|z| = %.1e; "
          "%d Newton steps, |f| = %.1e of %.2g, %.3f s",
          mesh_name[fine], T0, err, max_abs_z(&s), st.iterations, st.residual, st.f_scale,
          st.wall_s);
    free(T);
done:
    sheet_sim_free(&s);
}

/* ---- (b) uniaxial stretch, free lateral edges ---- */

/* Mean in-plane stretches over triangles with centroid in |X|,|Y| < half,
 * and the worst relative deviation of lambda2 from the Skalak uniaxial law
 * with the local lambda1 over them. */
static void middle_stretches(const sheet_sim *s, double half, double *l1, double *l2,
                             double *dev)
{
    const double C = s->kA / s->kS;
    int n = 0;
    *l1 = *l2 = *dev = 0.0;
    for (int t = 0; t < s->nt; t++) {
        double c[2], Fp[4];
        centroid_ref(s, t, c);
        if (fabs(c[0]) >= half || fabs(c[1]) >= half)
            continue;
        plane_gradient(s, t, Fp);
        double a = Fp[0] * Fp[0], law = sqrt((1.0 + C * a) / (1.0 + C * a * a));
        *dev = fmax(*dev, fabs(Fp[3] - law) / law);
        *l1 += Fp[0];
        *l2 += Fp[3];
        n++;
    }
    *l1 /= n;
    *l2 /= n;
}

static void uniaxial_free_edges_contract_laterally(int fine)
{
    const double e = 0.05, lam1 = 1.0 + e;
    for (int grips = SHEET_GRIPS_CLAMPED; grips <= SHEET_GRIPS_SLIDING; grips++) {
        sheet_sim s;
        if (!open_sheet(&s, PROTO_UNIAXIAL, LATERAL_FREE, fine))
            return;
        s.grips = grips;
        sheet_set_strain(&s, e);
        sheet_relax_stats st;
        if (!relax(&s, NULL, NULL, NULL, &st, "uniaxial_free_relax")) {
            sheet_sim_free(&s);
            return;
        }
        const double C = s.kA / s.kS;
        double law = sqrt((1.0 + C * lam1 * lam1) / (1.0 + C * pow(lam1, 4)));
        double l1, l2, dev;
        if (grips == SHEET_GRIPS_SLIDING) { /* exactly homogeneous: every triangle */
            middle_stretches(&s, 10.0, &l1, &l2, &dev);
            check(dev < 1e-6 && fabs(l1 - lam1) < 1e-6 && max_abs_z(&s) < 1e-12,
                  "uniaxial_free_sliding_grips_homogeneous",
                  "%s: lambda2 = %.10f, law sqrt((1+C l1^2)/(1+C l1^4)) = %.10f, worst "
                  "triangle rel dev %.1e, lambda1 = %.10f; %d steps, %.3f s",
                  mesh_name[fine], l2, law, dev, l1, st.iterations, st.wall_s);
        } else { /* clamped grips: only the middle is close to uniaxial */
            double l1m, l2m, devm;
            middle_stretches(&s, 0.5, &l1m, &l2m, &devm);
            middle_stretches(&s, 0.25, &l1, &l2, &dev);
            check(dev < 0.02, "uniaxial_free_clamped_grips_middle",
                  "%s: |X|,|Y| < 0.25: lambda1 %.5f lambda2 %.5f (law at l1 = 1.05: %.5f; worst "
                  "dev from the law at the local lambda1 %.2e); |X|,|Y| < 0.5: worst dev %.2e; "
                  "%d steps, %.3f s",
                  mesh_name[fine], l1, l2, law, dev, devm, st.iterations, st.wall_s);
        }
        sheet_sim_free(&s);
    }
}

/* ---- (c) uniaxial stretch, controlled (and clamped) lateral edges ---- */

static void uniaxial_held_lateral_edges_uniform_stress(int lateral)
{
    sheet_sim s;
    if (!open_sheet(&s, PROTO_UNIAXIAL, lateral, 0))
        return;
    const double e = 0.05;
    sheet_set_strain(&s, e);
    sheet_relax_stats st;
    if (relax(&s, NULL, NULL, NULL, &st, "uniaxial_relax")) {
        double *T = malloc(sizeof(double) * 9 * s.nt), dev = 0.0;
        sheet_stress(&s, s.x, T);
        for (int t = 1; t < s.nt; t++)
            for (int k = 0; k < 9; k++)
                dev = fmax(dev, fabs(T[9 * t + k] - T[k]));
        check(dev < 1e-6 * T[0], "uniaxial_held_lateral_uniform_stress",
              "lateral %s: Txx = %.6f Tyy = %.6f (Tyy/Txx = %.4f), max spread %.1e; %d steps",
              params_lateral_name(lateral), T[0], T[4], T[4] / T[0], dev, st.iterations);
        free(T);
    }
    sheet_sim_free(&s);
}

/* ---- (d) point load on the clamped sheet ---- */

/* Centre deflection under a vertical force Fz on the centre vertex, at
 * relative tolerance rtol; *steps and *wall get the solver's effort. */
static double point_load_deflection(sheet_sim *s, double Fz, double rtol, int *steps,
                                    double *wall)
{
    double *f = calloc((size_t)3 * s->nv, sizeof *f);
    int c = nearest_vertex(s, 0.0, 0.0);
    f[3 * c + 2] = Fz;
    sheet_relax_opts o = sheet_relax_opts_default();
    o.rtol = rtol;
    sheet_relax_stats st;
    double w = NAN;
    if (relax(s, NULL, f, &o, &st, "point_load_relax"))
        w = s->x[3 * c + 2];
    *steps = st.iterations;
    *wall = st.wall_s;
    free(f);
    return w;
}

static void point_load_deflection_converges(void)
{
    const double Fz = -1.0;
    double w[2], wl[2], wall[2];
    int steps[2], n_steps_loose;
    double wall_loose;
    for (int fine = 0; fine < 2; fine++) {
        sheet_sim s;
        if (!open_sheet(&s, PROTO_CLAMPED, LATERAL_CLAMPED, fine))
            return;
        w[fine] = point_load_deflection(&s, Fz, 1e-10, &steps[fine], &wall[fine]);
        memcpy(s.x, s.x_ref, sizeof(double) * 3 * s.nv);
        wl[fine] = point_load_deflection(&s, Fz, 1e-6, &n_steps_loose, &wall_loose);
        sheet_sim_free(&s);
    }
    check(fabs(wl[0] - w[0]) < 1e-5 * fabs(w[0]) && fabs(wl[1] - w[1]) < 1e-5 * fabs(w[1]),
          "point_load_independent_of_tolerance",
          "w(rtol 1e-10) - w(rtol 1e-6): coarse %.1e, fine %.1e", w[0] - wl[0], w[1] - wl[1]);
    /* Foppl membrane scaling w ~ (F/kS)^(1/3): a finite deflection, the
     * mesh correction shrinks (w ~ w0 - c r^(2/3) near the load) */
    check(isfinite(w[0]) && isfinite(w[1]) && fabs(w[1] - w[0]) < 0.1 * fabs(w[1]),
          "point_load_deflection_converges",
          "Fz = %g, d = 0.02: centre deflection coarse %.6f (%d steps, %.3f s), fine %.6f "
          "(%d steps, %.3f s), change %.2f %%",
          Fz, w[0], steps[0], wall[0], w[1], steps[1], wall[1],
          100.0 * fabs(w[1] - w[0]) / fabs(w[1]));
}

/* ---- (e) tension membrane under uniform pressure ---- */

/* Centre deflection of T lap z = -p on the square of side a, z = 0 on the
 * edges: z_c = (16 p a^2 / (pi^4 T)) sum_{m,n odd} (-1)^((m+n)/2-1) / (m n (m^2+n^2)). */
static double square_membrane_centre(double p, double T, double a)
{
    double sum = 0.0;
    for (int m = 1; m < 2001; m += 2)
        for (int n = 1; n < 2001; n += 2)
            sum += (((m + n) / 2 - 1) % 2 ? -1.0 : 1.0) / ((double)m * n * (m * m + n * n));
    return 16.0 * p * a * a / (pow(M_PI, 4) * T) * sum;
}

static void tension_membrane_matches_series(void)
{
    const double pr = 0.01;
    double zc[2];
    for (int fine = 0; fine < 2; fine++) {
        sheet_sim s;
        if (!open_sheet(&s, PROTO_TENSION, LATERAL_CLAMPED, fine))
            return;
        double *f = calloc((size_t)3 * s.nv, sizeof *f);
        for (int v = 0; v < s.nv; v++)
            f[3 * v + 2] = pr * s.friction[v] / s.xi_sh; /* p A_k */
        sheet_relax_stats st;
        zc[fine] = NAN;
        if (relax(&s, NULL, f, NULL, &st, "tension_relax"))
            zc[fine] = s.x[3 * nearest_vertex(&s, 0.0, 0.0) + 2];
        double exact = square_membrane_centre(pr, s.tension, 4.0);
        check(fabs(zc[fine] - exact) < (fine ? 0.03 : 0.06) * exact,
              "tension_membrane_matches_series",
              "%s: p = %g, T = %g: centre deflection %.6f, series %.6f, rel err %.2e; "
              "%d steps, %.3f s",
              mesh_name[fine], pr, s.tension, zc[fine], exact, rel_err(zc[fine], exact),
              st.iterations, st.wall_s);
        free(f);
        sheet_sim_free(&s);
    }
}

/* ---- (f) monotone descent, tolerance, timing, warm start, holding ---- */

/* One Newton step per call from the same start: the energy sequence the
 * caller sees must never rise. */
static void relax_energy_decreases_monotonically(void)
{
    sheet_sim s;
    if (!open_sheet(&s, PROTO_CLAMPED, LATERAL_CLAMPED, 0))
        return;
    double *f = calloc((size_t)3 * s.nv, sizeof *f), *g = malloc(sizeof(double) * 3 * s.nv);
    f[3 * nearest_vertex(&s, 0.0, 0.0) + 2] = -1.0;
    sheet_relax_opts o = sheet_relax_opts_default();
    o.max_iter = 1;
    double E_prev = INFINITY, worst_rise = -INFINITY;
    int calls = 0, converged = 0;
    for (; calls < 200 && !converged; calls++) {
        sheet_relax_stats st;
        converged = sheet_relax(&s, NULL, f, &o, &st, NULL) == DS_OK;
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
    sheet_sim_free(&s);
}

/* The droplet's use: relaxed sheet, then a small change each step. */
static void warm_started_relax_is_fast(int fine)
{
    sheet_sim s;
    if (!open_sheet(&s, PROTO_ISOTROPIC, LATERAL_CLAMPED, fine))
        return;
    double *f = calloc((size_t)3 * s.nv, sizeof *f);
    unsigned char *hold = calloc((size_t)3 * s.nv, 1);
    sheet_set_strain(&s, 0.05);
    sheet_relax_stats st0, st;
    if (!relax(&s, NULL, NULL, NULL, &st0, "warm_relax"))
        goto done;
    /* a droplet-like load: downward pressure 1 on the disc r < 1 */
    for (int v = 0; v < s.nv; v++)
        if (hypot(s.x_ref[3 * v], s.x_ref[3 * v + 1]) < 1.0)
            f[3 * v + 2] = -s.friction[v] / s.xi_sh;
    sheet_relax_stats sl;
    if (!relax(&s, NULL, f, NULL, &sl, "warm_relax_loaded"))
        goto done;
    double t_sum = 0.0, worst = 0.0;
    int it_max = 0;
    const int nstep = 5;
    for (int k = 1; k <= nstep; k++) { /* ramp: strain +1e-4, load +0.1 % per step */
        sheet_set_strain(&s, 0.05 + 1e-4 * k);
        for (int v = 0; v < s.nv; v++)
            f[3 * v + 2] *= 1.001;
        if (!relax(&s, NULL, f, NULL, &st, "warm_relax_step"))
            goto done;
        t_sum += st.wall_s;
        it_max = st.iterations > it_max ? st.iterations : it_max;
        worst = fmax(worst, st.residual / st.f_scale);
    }
    check(t_sum / nstep < 1.0 && worst <= 1e-8, "warm_started_relax_is_fast",
          "%s (nv %d, L blocks %d): cold stretch %d steps %.3f s; load on %d steps %.3f s "
          "(dz_c %.4f); warm steps: <= %d Newton steps, %.4f s each, rel |f| <= %.1e",
          mesh_name[fine], s.nv, s.rw.chol.nnz, st0.iterations, st0.wall_s, sl.iterations,
          sl.wall_s, s.x[3 * nearest_vertex(&s, 0, 0) + 2], it_max, t_sum / nstep, worst);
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
    if (relax(&s, hold, NULL, NULL, &st, "hold_relax")) {
        double moved = 0.0;
        for (int i = 0; i < 3 * s.nv; i++)
            if (hold[i])
                moved = fmax(moved, fabs(s.x[i] - x_before[i]));
        check(moved == 0.0 && st.converged, "held_vertices_stay_rest_relaxes",
              "%s: held moved %.1e, free |f| = %.1e (of %.2g), %d steps, %.3f s",
              mesh_name[fine], moved, st.residual, st.f_scale, st.iterations, st.wall_s);
    }
    free(x_before);
done:
    free(f);
    free(hold);
    sheet_sim_free(&s);
}

int main(void)
{
    strain_schedule_ramps_then_holds();
    boundary_conditions_per_protocol();
    friction_sums_to_sheet_area();
    newton_matrix_matches_force_differences();
    for (int fine = 0; fine < 2; fine++)
        isotropic_stretch_gives_equibiaxial_tension(fine);
    for (int fine = 0; fine < 2; fine++)
        uniaxial_free_edges_contract_laterally(fine);
    uniaxial_held_lateral_edges_uniform_stress(LATERAL_CONTROLLED);
    uniaxial_held_lateral_edges_uniform_stress(LATERAL_CLAMPED);
    point_load_deflection_converges();
    tension_membrane_matches_series();
    relax_energy_decreases_monotonically();
    for (int fine = 0; fine < 2; fine++)
        warm_started_relax_is_fast(fine);
    return test_summary();
}
