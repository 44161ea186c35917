/* test_sheet_sim.c -- the sheet as a simulation module (include/sheet.h)
 * without a droplet: protocol boundary conditions and strain schedule,
 * relaxed homogeneous stretches against the Skalak continuum, and a tension
 * membrane under pressure against the series solution.  The solver itself:
 * test_sheet_relax.c. */
#include "sheet.h"
#include "testsheet.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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

/* ---- protocols ---- */

static void strain_schedule_ramps_then_holds(void)
{
    ds_params p = testsheet_params(PROTO_ISOTROPIC, LATERAL_CLAMPED, 0);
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
        if (!testsheet_open(&s, cases[c].protocol, cases[c].lateral, 0))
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
        testsheet_close(&s);
    }
}

static void friction_sums_to_sheet_area(void)
{
    sheet_sim s;
    if (!testsheet_open(&s, PROTO_CLAMPED, LATERAL_CLAMPED, 0))
        return;
    double sum = 0.0;
    for (int v = 0; v < s.nv; v++)
        sum += s.friction[v];
    check(rel_err(sum, 1e-3 * 16.0) < 1e-12, "friction_is_xi_times_dual_area",
          "sum xi_sh A_k = %.15g, xi_sh x 16 = %.15g", sum, 16e-3);
    testsheet_close(&s);
}

/* ---- (a) isotropic stretch ---- */

static void isotropic_stretch_gives_equibiaxial_tension(int fine)
{
    sheet_sim s;
    if (!testsheet_open(&s, PROTO_ISOTROPIC, LATERAL_CLAMPED, fine))
        return;
    const double e = 0.05, lam = 1.0 + e, C = s.kA / s.kS;
    sheet_set_strain(&s, e); /* boundary jumps, interior still at reference */
    sheet_relax_stats st;
    if (!testsheet_relax(&s, NULL, NULL, NULL, &st, "isotropic_relax"))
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
          "%d steps (%d factorisations), |f| = %.1e of %.2g, %.3f s",
          testsheet_name(fine), T0, err, max_abs_z(&s), st.iterations, st.factorizations,
          st.residual, st.f_scale, st.wall_s);
    free(T);
done:
    testsheet_close(&s);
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
        if (!testsheet_open(&s, PROTO_UNIAXIAL, LATERAL_FREE, fine))
            return;
        s.grips = grips;
        sheet_set_strain(&s, e);
        sheet_relax_stats st;
        if (!testsheet_relax(&s, NULL, NULL, NULL, &st, "uniaxial_free_relax")) {
            testsheet_close(&s);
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
                  testsheet_name(fine), l2, law, dev, l1, st.iterations, st.wall_s);
        } else { /* clamped grips: only the middle is close to uniaxial */
            double l1m, l2m, devm;
            middle_stretches(&s, 0.5, &l1m, &l2m, &devm);
            middle_stretches(&s, 0.25, &l1, &l2, &dev);
            check(dev < 0.02, "uniaxial_free_clamped_grips_middle",
                  "%s: |X|,|Y| < 0.25: lambda1 %.5f lambda2 %.5f (law at l1 = 1.05: %.5f; worst "
                  "dev from the law at the local lambda1 %.2e); |X|,|Y| < 0.5: worst dev %.2e; "
                  "%d steps, %.3f s",
                  testsheet_name(fine), l1, l2, law, dev, devm, st.iterations, st.wall_s);
        }
        testsheet_close(&s);
    }
}

/* ---- (c) uniaxial stretch, controlled (and clamped) lateral edges ---- */

static void uniaxial_held_lateral_edges_uniform_stress(int lateral)
{
    sheet_sim s;
    if (!testsheet_open(&s, PROTO_UNIAXIAL, lateral, 0))
        return;
    const double e = 0.05;
    sheet_set_strain(&s, e);
    sheet_relax_stats st;
    if (testsheet_relax(&s, NULL, NULL, NULL, &st, "uniaxial_relax")) {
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
    testsheet_close(&s);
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
        if (!testsheet_open(&s, PROTO_TENSION, LATERAL_CLAMPED, fine))
            return;
        double *f = calloc((size_t)3 * s.nv, sizeof *f);
        for (int v = 0; v < s.nv; v++)
            f[3 * v + 2] = pr * s.friction[v] / s.xi_sh; /* p A_k */
        sheet_relax_stats st;
        zc[fine] = NAN;
        if (testsheet_relax(&s, NULL, f, NULL, &st, "tension_relax")) {
            zc[fine] = s.x[3 * testsheet_nearest_vertex(&s, 0.0, 0.0) + 2];
            /* vertical balance: the edges carry the load on the free vertices */
            double *g = malloc(sizeof(double) * 3 * s.nv), load = 0.0, edge = 0.0;
            sheet_energy_forces_all(&s, s.x, g, NULL);
            for (int v = 0; v < s.nv; v++)
                if (s.fixed[3 * v + 2])
                    edge += g[3 * v + 2];
                else
                    load += f[3 * v + 2];
            /* internal forces sum to zero, so the edges' share is +load and
               the clamps' reaction -load */
            check(fabs(edge - load) < 1e-8 * load, "tension_membrane_vertical_balance",
                  "%s: load on the free sheet %.10f, reaction of the clamped edges %.10f",
                  testsheet_name(fine), load, -edge);
            free(g);
        }
        double exact = square_membrane_centre(pr, s.tension, 4.0);
        check(fabs(zc[fine] - exact) < (fine ? 0.03 : 0.06) * exact,
              "tension_membrane_matches_series",
              "%s: p = %g, T = %g: centre deflection %.6f, series %.6f, rel err %.2e; "
              "%d steps, %.3f s",
              testsheet_name(fine), pr, s.tension, zc[fine], exact, rel_err(zc[fine], exact),
              st.iterations, st.wall_s);
        free(f);
        testsheet_close(&s);
    }
}

int main(void)
{
    strain_schedule_ramps_then_holds();
    boundary_conditions_per_protocol();
    friction_sums_to_sheet_area();
    for (int fine = 0; fine < 2; fine++)
        isotropic_stretch_gives_equibiaxial_tension(fine);
    for (int fine = 0; fine < 2; fine++)
        uniaxial_free_edges_contract_laterally(fine);
    uniaxial_held_lateral_edges_uniform_stress(LATERAL_CONTROLLED);
    uniaxial_held_lateral_edges_uniform_stress(LATERAL_CLAMPED);
    tension_membrane_matches_series();
    return test_summary();
}
