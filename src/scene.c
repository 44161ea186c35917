/* scene.c -- the measurements of a droplet scene at the end of a run
 * (SPEC section 6): scene_measure and the contact angles it is built on.
 * summary.json, the console report and the profiles: scene_report.c; the
 * dense-solver benchmark report: scene_bench.c. */
#include "scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "droplet.h"
#include "freedrop.h"
#include "metrics.h"
#include "vec3.h"
#include "wrinkles.h"

/* ripples count as wrinkles above this fraction of the smooth height span
 * of the annulus (docs/model.md) */
#define RIPPLE_REL 0.1

#define DEG (180.0 / M_PI)

double scene_mean_contact_angle(droplet_sim *s)
{
    const mesh *m = &s->drop;
    if (m->ncl == 0)
        return NAN;
    contact_line_angles(m, &s->ce, s->x, s->theta_cl);
    contact_line_lengths(m, s->x, s->l_cl);
    double a = 0, w = 0;
    for (int k = 0; k < m->ncl; k++) {
        a += s->theta_cl[k] * s->l_cl[k];
        w += s->l_cl[k];
    }
    return a / w * DEG;
}

double scene_micro_angle_substrate(droplet_sim *s, int own)
{
    const mesh *m = &s->drop;
    if (m->ncl == 0 || s->substrate == SUBSTRATE_NONE || (own && !s->sheet))
        return NAN;
    base_vertex_normals(m, s->x, s->nbase);
    if (s->sheet) {
        ds_err err = {0};
        if (sheet_contact_locate(&s->contact, m, s->x, &s->sheet->m, s->sheet->x, &err) != DS_OK)
            return NAN;
        if (own)
            sheet_contact_own_normals(&s->contact, &s->sheet->m, s->sheet->x, s->nbase);
        else
            sheet_contact_normals(&s->contact, &s->sheet->m, s->sheet->x, s->nbase);
    }
    double *uc = malloc(sizeof(double) * 6 * (size_t)m->ncl);
    if (!uc)
        return NAN;
    double *t = uc + 3 * m->ncl;
    contact_line_cap_tangents(m, &s->ce, s->x, uc, t);
    contact_line_lengths(m, s->x, s->l_cl);
    /* which way is into the drop: towards the line's centroid */
    double cen[3];
    contact_line_vertex_centroid(m, s->x, cen);
    double a = 0, wsum = 0;
    for (int k = 0; k < m->ncl; k++) {
        const double *nb = s->nbase + 3 * m->cl[k], *tk = t + 3 * k, *u = uc + 3 * k;
        /* the substrate's tangent perpendicular to the line, into the drop */
        double w[3];
        vcross(nb, tk, w);
        const double *xc = s->x + 3 * m->cl[k];
        if (w[0] * (cen[0] - xc[0]) + w[1] * (cen[1] - xc[1]) < 0)
            for (int q = 0; q < 3; q++)
                w[q] = -w[q];
        double c[3];
        vcross(u, w, c);
        double ang = atan2(vnorm(c), vdot(u, w));
        /* the cap below the substrate plane: beyond 180 degrees */
        if (vdot(u, nb) > 0)
            ang = 2 * M_PI - ang;
        a += ang * s->l_cl[k];
        wsum += s->l_cl[k];
    }
    free(uc);
    return a / wsum * DEG;
}

/* Hoop stress and mesh-scale ripples of the sheet just outside the line. */
static void measure_ripples(const droplet_sim *s, double a, scene_summary *out)
{
    const sheet_sim *sh = s->sheet;
    double centre[3] = {0, 0, 0};
    for (int k = 0; k < s->drop.ncl; k++)
        for (int q = 0; q < 3; q++)
            centre[q] += s->x[3 * s->drop.cl[k] + q] / s->drop.ncl;
    double *T = malloc(sizeof(double) * 9 * (size_t)sh->nt);
    if (!T)
        return;
    enum { NB = 40 };
    double r[NB], trr[NB], tpp[NB], area[NB];
    sheet_stress(sh, sh->x, T);
    stress_profile(&sh->m, sh->x, T, centre, NB, 2.0, r, trr, tpp, area, NULL);
    free(T);
    double hmin = INFINITY;
    for (int b = 0; b < NB; b++)
        if (isfinite(tpp[b]) && r[b] > a && r[b] < a + 5 * s->sheet_h)
            hmin = fmin(hmin, tpp[b]);
    out->hoop_min = hmin;
    ripple_report rr;
    if (sheet_ripples(&sh->m, sh->x, centre, a + s->sheet_h, a + 5 * s->sheet_h, s->sheet_h, &rr))
        return;
    out->ripple_amplitude = rr.amplitude;
    out->ripple_smooth = rr.smooth_rms;
    out->ripple_rel = rr.z_span > 0 ? rr.amplitude / rr.z_span : NAN;
    /* wrinkled: compressed, and mesh-scale ripples above RIPPLE_REL of the
     * smooth deflection scale there (docs/model.md) */
    out->wrinkled = hmin < 0 && out->ripple_rel > RIPPLE_REL;
}

/* Decay rate of the observable column: fit log|a| over the samples between
 * 0.3 and 2.5 e-folds of the theoretical rate (skips the start-up transient
 * of modes the mesh excites and the round-off floor). */
static void fit_decay(const droplet_sim *s, const csv_table *series, scene_summary *out)
{
    double st = freedrop_rate_theory(s->p->mode_l, s->p->eta, 1.0);
    size_t n = series->nrow, k = 0;
    double *t = malloc(sizeof(double) * (n + 1)), *a = malloc(sizeof(double) * (n + 1));
    if (t && a)
        for (size_t r = 0; r < n; r++) {
            double tr = csv_table_get(series, r, 0);
            if (tr >= 0.3 / st && tr <= 2.5 / st) {
                t[k] = tr;
                a[k] = csv_table_get(series, r, 6);
                k++;
            }
        }
    out->decay_rate_theory = st;
    out->decay_rate_series = k >= 3 ? fit_exponential_rate((int)k, t, a, NULL) : NAN;
    free(t);
    free(a);
}

/* Rate k of theta(t) - theta_final ~ exp(-k t): fit over the samples whose
 * deviation lies between 30 % and 3 % of the largest one (past the start-up,
 * above the noise of the final approach). */
static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* smallest, largest and median step of the series (column "dt") */
static void series_dt_stats(const csv_table *series, scene_summary *out)
{
    size_t n = series->nrow;
    out->dt_min = out->dt_max = out->dt_median = NAN;
    double *d = n ? malloc(sizeof(double) * n) : NULL;
    if (!d)
        return;
    for (size_t r = 0; r < n; r++)
        d[r] = csv_table_get(series, r, 5);
    qsort(d, n, sizeof(double), cmp_double);
    out->dt_min = d[0];
    out->dt_max = d[n - 1];
    out->dt_median = n % 2 ? d[n / 2] : 0.5 * (d[n / 2 - 1] + d[n / 2]);
    free(d);
}

static double fit_relaxation(const csv_table *series)
{
    size_t n = series->nrow;
    if (n < 5)
        return NAN;
    double fin = csv_table_get(series, n - 1, 6), dmax = 0;
    for (size_t r = 0; r < n; r++)
        dmax = fmax(dmax, fabs(csv_table_get(series, r, 6) - fin));
    double *t = malloc(sizeof(double) * n), *a = malloc(sizeof(double) * n);
    size_t k = 0;
    if (t && a)
        for (size_t r = 0; r < n; r++) {
            double d = fabs(csv_table_get(series, r, 6) - fin);
            if (d < 0.3 * dmax && d > 0.03 * dmax) {
                t[k] = csv_table_get(series, r, 0);
                a[k] = d;
                k++;
            }
        }
    double rate = k >= 3 ? fit_exponential_rate((int)k, t, a, NULL) : NAN;
    free(t);
    free(a);
    return rate;
}

void scene_measure(droplet_sim *s, const csv_table *series, scene_summary *out)
{
    memset(out, 0, sizeof *out);
    const mesh *m = &s->drop;
    out->steps = s->steps;
    out->t_final = s->t;
    series_dt_stats(series, out);
    out->equilibrium_residual = s->eqr.residual;
    out->residual_cap = s->eqr.cap_rms;
    out->residual_line = s->eqr.line_rms;
    /* the free energy of the whole system, as series.csv and the dynamics
     * have it: droplet (surface energies) plus the sheet's elastic energy */
    out->energy_sheet = s->sheet ? s->sheet_energy : 0.0;
    out->energy = droplet_free_energy(m, s->x, s->cos_theta_eq, NULL, NULL) + s->sheet_energy;
    out->volume_rel_error = (mesh_volume(m, s->x) - s->V0) / s->V0;
    /* the smooth volume against SPEC's 2 pi/3 (exact at the start, src/step.c droplet_sim_init) */
    out->volume_smooth_rel_error =
        s->substrate != SUBSTRATE_NONE ? droplet_volume_smooth(m, s->x) / (2 * M_PI / 3) - 1 : NAN;
    out->min_angle_deg = mesh_min_angle_deg(m, s->x);
    out->rcond = enhanced_system_rcond(&s->es); /* once, here: not every step */
    out->dense_n = s->es.n;
    double nan = NAN;
    out->h_l = out->h_u = out->h = out->theta_l_deg = out->theta_u_deg = nan;
    out->theta_macro_deg = out->theta_micro_deg = out->contact_radius = nan;
    out->contact_line_z = nan;
    out->theta_micro_base_deg = out->theta_micro_sheet_deg = nan;
    out->hoop_min = out->ripple_amplitude = out->ripple_smooth = out->ripple_rel = nan;
    out->wrinkled = 0;
    out->aspect_ratio = out->dtheta_rel = out->focal_length = nan;
    out->footprint_dx = out->footprint_dy = out->theta_x_deg = out->theta_y_deg = nan;
    out->decay_rate = out->decay_rate_theory = out->decay_rel_error = nan;
    out->decay_rate_series = nan;
    out->relax_rate = nan;
    if (s->substrate == SUBSTRATE_NONE) {
        fit_decay(s, series, out);
        return;
    }
    out->relax_rate = fit_relaxation(series);
    metrics_opts o;
    metrics_opts_default(&o);
    o.n_lens = s->p->n_lens;
    metrics mt;
    ds_err err = {0};
    if (droplet_metrics(m, s->x, &o, &mt, &err) != DS_OK)
        return; /* the metrics stay NaN (null in JSON); the run itself is fine */
    out->h_l = mt.h_l;
    out->h_u = mt.h_u;
    out->h = mt.h;
    out->theta_l_deg = mt.theta_l * DEG;
    out->theta_u_deg = mt.theta_u * DEG;
    out->theta_macro_deg = mt.theta_macro * DEG;
    out->theta_micro_base_deg = mt.theta_micro * DEG;
    out->theta_micro_deg = scene_micro_angle_substrate(s, 0);
    out->theta_micro_sheet_deg = scene_micro_angle_substrate(s, 1);
    if (s->sheet)
        measure_ripples(s, mt.contact_radius, out);
    out->contact_radius = mt.contact_radius;
    out->contact_line_z = mt.centre[2];
    out->aspect_ratio = mt.aspect_ratio;
    out->footprint_dx = mt.dx;
    out->footprint_dy = mt.dy;
    out->theta_x_deg = (mt.theta_u_x + mt.theta_l_x) * DEG;
    out->theta_y_deg = (mt.theta_u_y + mt.theta_l_y) * DEG;
    out->dtheta_rel = mt.dtheta_rel;
    out->focal_length = mt.focal_length;
}
