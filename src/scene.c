/* scene.c -- measurements, summary.json and the benchmark report. */
#include "scene.h"
#include "provenance.h"

#include <cblas.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "dense_lu.h"
#include "droplet.h"
#include "freedrop.h"
#include "metrics.h"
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
    double a = 0, wsum = 0;
    for (int k = 0; k < m->ncl; k++) {
        const double *nb = s->nbase + 3 * m->cl[k], *tk = t + 3 * k, *u = uc + 3 * k;
        /* the substrate's tangent perpendicular to the line, into the drop */
        double w[3] = {nb[1] * tk[2] - nb[2] * tk[1], nb[2] * tk[0] - nb[0] * tk[2],
                       nb[0] * tk[1] - nb[1] * tk[0]};
        const double *xc = s->x + 3 * m->cl[k];
        double cx = 0, cy = 0;
        for (int j = 0; j < m->ncl; j++) {
            cx += s->x[3 * m->cl[j]] / m->ncl;
            cy += s->x[3 * m->cl[j] + 1] / m->ncl;
        }
        if (w[0] * (cx - xc[0]) + w[1] * (cy - xc[1]) < 0)
            for (int q = 0; q < 3; q++)
                w[q] = -w[q];
        double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                       u[0] * w[1] - u[1] * w[0]};
        double ang = atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                           u[0] * w[0] + u[1] * w[1] + u[2] * w[2]);
        /* the cap below the substrate plane: beyond 180 degrees */
        if (u[0] * nb[0] + u[1] * nb[1] + u[2] * nb[2] > 0)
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
    out->energy = droplet_free_energy(m, s->x, s->cos_theta_eq, NULL, NULL);
    out->volume_rel_error = (mesh_volume(m, s->x) - s->V0) / s->V0;
    /* the smooth volume against SPEC's 2 pi/3 (exact at the start, step.c) */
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

int scene_write_summary(const ds_params *p, const droplet_sim *s, const scene_summary *sum,
                        const char *failure, ds_err *err)
{
    out_json j;
    out_json_begin(&j);
    out_json_str(&j, "protocol", params_protocol_name(p->protocol));
    out_json_inputs(&j, p, "inputs");
    out_json_str(&j, "drop_mesh", p->drop_mesh);
    provenance_json(&j);
    out_json_int(&j, "drop_vertices", s->drop.nv);
    out_json_bool(&j, "converged", sum->converged);
    out_json_str(&j, "status", failure ? "numerical failure" : "ok");
    if (failure)
        out_json_str(&j, "error", failure);
    out_json_int(&j, "steps", sum->steps);
    out_json_num(&j, "t_final", sum->t_final);
    out_json_num(&j, "wall_s", sum->wall_s);
    out_json_num(&j, "time_per_step_s", sum->steps ? sum->wall_s / sum->steps : NAN);
    out_json_int(&j, "dense_n", sum->dense_n);
    out_json_int(&j, "factorisations_fresh", s->es.n_fresh);
    out_json_int(&j, "solves_reusing_factors", s->es.n_reused);
    out_json_int(&j, "gmres_iterations", s->es.gmres_iters);
    out_json_int(&j, "gmres_iterations_max", s->es.gmres_iters_max);
    out_json_int(&j, "gmres_abandoned", s->es.gmres_abandoned);
    out_json_int(&j, "mixed_solves", s->es.mixed_solves);
    out_json_int(&j, "mixed_corrections", s->es.mixed_corrections);
    out_json_int(&j, "mixed_fallbacks", s->es.mixed_fallbacks);
    out_json_num(&j, "rcond", sum->rcond);
    out_json_num(&j, "h_l", sum->h_l);
    out_json_num(&j, "h_u", sum->h_u);
    out_json_num(&j, "h", sum->h);
    out_json_num(&j, "theta_l_deg", sum->theta_l_deg);
    out_json_num(&j, "theta_u_deg", sum->theta_u_deg);
    out_json_num(&j, "theta_macro_deg", sum->theta_macro_deg);
    out_json_num(&j, "theta_micro_deg", sum->theta_micro_deg);
    out_json_num(&j, "theta_micro_base_deg", sum->theta_micro_base_deg);
    out_json_num(&j, "theta_micro_sheet_deg", sum->theta_micro_sheet_deg);
    if (s->sheet) {
        out_json_num(&j, "hoop_stress_min", sum->hoop_min);
        out_json_num(&j, "ripple_amplitude", sum->ripple_amplitude);
        out_json_num(&j, "ripple_smooth_rms", sum->ripple_smooth);
        out_json_num(&j, "ripple_rel", sum->ripple_rel);
        out_json_bool(&j, "wrinkled", sum->wrinkled);
    }
    out_json_num(&j, "contact_radius", sum->contact_radius);
    out_json_num(&j, "contact_line_z", sum->contact_line_z);
    out_json_num(&j, "aspect_ratio", sum->aspect_ratio);
    out_json_num(&j, "footprint_dx", sum->footprint_dx);
    out_json_num(&j, "footprint_dy", sum->footprint_dy);
    out_json_num(&j, "theta_x_deg", sum->theta_x_deg);
    out_json_num(&j, "theta_y_deg", sum->theta_y_deg);
    out_json_num(&j, "dtheta_rel", sum->dtheta_rel);
    out_json_num(&j, "focal_length", sum->focal_length);
    out_json_num(&j, "volume_rel_error", sum->volume_rel_error);
    out_json_num(&j, "volume_smooth_rel_error", sum->volume_smooth_rel_error);
    out_json_num(&j, "energy", sum->energy);
    out_json_num(&j, "max_energy_increase", sum->max_energy_increase);
    out_json_num(&j, "max_energy_increase_remesh", sum->max_energy_increase_remesh);
    out_json_num(&j, "min_angle_deg", sum->min_angle_deg);
    if (p->protocol != PROTO_FREE_DROP)
        out_json_num(&j, "relax_rate", sum->relax_rate);
    if (p->protocol == PROTO_FREE_DROP) {
        out_json_num(&j, "decay_rate", sum->decay_rate);
        out_json_num(&j, "decay_rate_theory", sum->decay_rate_theory);
        out_json_num(&j, "decay_rel_error", sum->decay_rel_error);
        out_json_num(&j, "decay_rate_series", sum->decay_rate_series);
    }
    int rc = out_json_end(&j, err);
    if (rc == DS_OK)
        rc = out_json_write(&j, p->out_dir, "summary.json", err);
    out_json_free(&j);
    return rc;
}

void scene_print_metrics(const ds_params *p, const scene_summary *sum, FILE *fp)
{
    fprintf(fp, "%s: %s after %ld steps, t = %.4g, wall %.2f s (%.3g s/step)\n",
            params_protocol_name(p->protocol), sum->converged ? "converged" : "stopped at t_end",
            sum->steps, sum->t_final, sum->wall_s, sum->steps ? sum->wall_s / sum->steps : 0.0);
    if (p->protocol == PROTO_FREE_DROP) {
        fprintf(fp, "  decay rate %.5g (theory %.5g, rel. error %+.4f); fit of the series %.5g\n",
                sum->decay_rate, sum->decay_rate_theory, sum->decay_rel_error,
                sum->decay_rate_series);
    } else {
        fprintf(fp, "  h_l %.5f  h_u %.5f  h %.5f  contact radius %.5f\n", sum->h_l, sum->h_u,
                sum->h, sum->contact_radius);
        fprintf(fp, "  theta_l %.3f  theta_u %.3f  theta_macro %.3f  theta_micro %.3f deg\n",
                sum->theta_l_deg, sum->theta_u_deg, sum->theta_macro_deg, sum->theta_micro_deg);
        fprintf(fp, "  aspect ratio %.5f  dtheta_rel %.5f  focal length %.5g\n", sum->aspect_ratio,
                sum->dtheta_rel, sum->focal_length);
        fprintf(fp, "  contact-angle relaxation rate %.4g per tau0\n", sum->relax_rate);
        if (isfinite(sum->hoop_min))
            fprintf(fp, "  sheet next to the line: hoop stress min %.4g, mesh-scale ripples %.3g "
                        "(%.1f %% of the height span)%s\n",
                    sum->hoop_min, sum->ripple_amplitude, 100 * sum->ripple_rel,
                    sum->wrinkled ? "  WRINKLED: compressed and rippling at the mesh scale" : "");
    }
    fprintf(fp, "  volume rel. error %.3g  energy %.8g  min angle %.2f deg\n",
            sum->volume_rel_error, sum->energy, sum->min_angle_deg);
    fprintf(fp, "  written to %s/\n", p->out_dir);
}

/* The dense solvers timed on copies of the step's own K (SPEC section 7):
 * REPS rounds, each LAPACKE dgetrf, the project's dense_lu_dgetrf and the
 * mixed path to double accuracy (its fallback included), interleaved so
 * the machine's load hits all alike; the best and the worst of each. */
#define BENCH_REPS 3
typedef struct lu_bench {
    double dgetrf[2], lu[2], mixed[2], dgemm_gflops[2]; /* best, worst */
    int mixed_corrections;
} lu_bench;

static void bench_minmax(double *mm, double t)
{
    mm[0] = fmin(mm[0], t);
    mm[1] = fmax(mm[1], t);
}

static int bench_dense(const enhanced_system *es, lu_bench *o)
{
    int n = es->n;
    size_t nn = (size_t)n;
    for (int q = 0; q < 2; q++) {
        o->dgetrf[q] = o->lu[q] = o->mixed[q] = o->dgemm_gflops[q] = q ? -INFINITY : INFINITY;
    }
    o->mixed_corrections = -3;
    if (es->k_factored || n <= 0)
        return -1; /* K holds its factors (--factor fresh): no copy of the matrix left */
    double *A = malloc(sizeof(double) * nn * nn), *C = malloc(sizeof(double) * nn * nn);
    float *As = malloc(sizeof(float) * nn * nn);
    double *x = malloc(sizeof(double) * nn), *w = malloc(sizeof(double) * dense_lu_mixed_work(n));
    int *ip = malloc(sizeof(int) * nn);
    int rc = A && C && As && x && w && ip ? 0 : -1;
    for (int rep = 0; rep < BENCH_REPS && rc == 0; rep++) {
        memcpy(A, es->K, sizeof(double) * nn * nn);
        double t0 = omp_get_wtime();
        dense_lu_dgetrf_ref(n, A, n, ip);
        bench_minmax(o->dgetrf, omp_get_wtime() - t0);
        memcpy(A, es->K, sizeof(double) * nn * nn);
        t0 = omp_get_wtime();
        dense_lu_dgetrf(n, A, n, ip);
        bench_minmax(o->lu, omp_get_wtime() - t0);
        t0 = omp_get_wtime();
        int it = dense_lu_mixed_solve('T', n, es->K, n, As, ip, es->b, x, w, -1.0, 1e-12,
                                      es->mixed_maxit);
        if (it < 0) { /* the fallback, as in a run */
            memcpy(A, es->K, sizeof(double) * nn * nn);
            dense_lu_dgetrf(n, A, n, ip);
            memcpy(x, es->b, sizeof(double) * nn);
            dense_lu_dgetrs('T', n, 1, A, n, ip, x, n);
        }
        bench_minmax(o->mixed, omp_get_wtime() - t0);
        o->mixed_corrections = it;
        t0 = omp_get_wtime();
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, es->K, n, A, n,
                    0.0, C, n);
        bench_minmax(o->dgemm_gflops, 2.0 * n * (double)n * n / (omp_get_wtime() - t0) * 1e-9);
    }
    free(A);
    free(C);
    free(As);
    free(x);
    free(w);
    free(ip);
    return rc;
}

int scene_print_bench(const ds_params *p, const droplet_sim *s, double wall, FILE *fp,
                      ds_err *err)
{
    int steps = p->steps;
    const enhanced_system *es = &s->es;
    lu_bench lb;
    int have = bench_dense(es, &lb) == 0;
    double nan = NAN;
    out_json j;
    out_json_begin(&j);
    out_json_str(&j, "mesh", p->fine ? "fine" : "coarse");
    out_json_str(&j, "protocol", params_protocol_name(p->protocol));
    out_json_str(&j, "factor", p->factor_fresh ? "fresh" : "reuse");
    out_json_str(&j, "lu", p->lu_mixed ? "mixed" : "double");
    out_json_int(&j, "threads", omp_get_max_threads());
    out_json_int(&j, "steps", steps);
    out_json_int(&j, "dense_n", es->n);
    /* solver counts over all solves, the untimed first step's included */
    out_json_int(&j, "factorisations_fresh", es->n_fresh);
    out_json_int(&j, "solves_reusing_factors", es->n_reused);
    out_json_int(&j, "gmres_iterations", es->gmres_iters);
    out_json_int(&j, "gmres_iterations_max", es->gmres_iters_max);
    out_json_int(&j, "gmres_abandoned", es->gmres_abandoned);
    out_json_int(&j, "mixed_corrections", es->mixed_corrections);
    out_json_int(&j, "mixed_fallbacks", es->mixed_fallbacks);
    out_json_num(&j, "time_per_step_s", wall / steps);
    out_json_num(&j, "assembly_s", s->t_assembly / steps);
    out_json_num(&j, "sheet_s", s->t_sheet / steps);
    out_json_num(&j, "factor_s", s->t_factor / steps);
    out_json_num(&j, "other_s", (wall - s->t_assembly - s->t_factor - s->t_sheet) / steps);
    /* the build of K and b (part of other_s), per solve */
    out_json_num(&j, "system_assembly_s", es->n_solves ? es->t_assemble_sum / es->n_solves : nan);
    out_json_num(&j, "dgetrf_s", have ? lb.dgetrf[0] : nan);
    out_json_num(&j, "dgetrf_s_worst", have ? lb.dgetrf[1] : nan);
    out_json_num(&j, "lu_s", have ? lb.lu[0] : nan);
    out_json_num(&j, "lu_s_worst", have ? lb.lu[1] : nan);
    out_json_num(&j, "lu_mixed_s", have ? lb.mixed[0] : nan);
    out_json_num(&j, "lu_mixed_s_worst", have ? lb.mixed[1] : nan);
    out_json_int(&j, "lu_mixed_corrections", have ? lb.mixed_corrections : -3);
    out_json_num(&j, "dgemm_gflops", have ? lb.dgemm_gflops[1] : nan); /* best rate */
    out_json_num(&j, "dgemm_gflops_worst", have ? lb.dgemm_gflops[0] : nan);
    out_json_num(&j, "step_per_dgetrf", have ? wall / steps / lb.dgetrf[0] : nan);
    out_json_num(&j, "kernel_evals_per_step", (double)s->n_eval / (steps + 1));
    int rc = out_json_end(&j, err);
    if (rc == DS_OK)
        rc = out_json_print(&j, fp, err);
    out_json_free(&j);
    return rc;
}

int scene_write_footprint(const droplet_sim *s, const char *dir, ds_err *err)
{
    const mesh *m = &s->drop;
    if (m->ncl == 0)
        return DS_OK;
    double *data = malloc(sizeof(double) * 3 * (size_t)m->ncl);
    if (!data)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    for (int k = 0; k < m->ncl; k++)
        for (int a = 0; a < 3; a++)
            data[3 * k + a] = s->x[3 * m->cl[k] + a];
    const char *names[] = {"x", "y", "z"};
    int rc = out_table_write(dir, "footprint.csv", 3, names, (size_t)m->ncl, data, err);
    free(data);
    return rc;
}

int scene_write_stress_profile(const droplet_sim *s, const char *dir, ds_err *err)
{
    enum { NB = 40 };
    const sheet_sim *sh = s->sheet;
    double *T = malloc(sizeof(double) * 9 * (size_t)sh->nt);
    if (!T)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    sheet_stress(sh, sh->x, T);
    double r[NB], trr[NB], tpp[NB], area[NB], data[NB * 5];
    int count[NB];
    double centre[3] = {0, 0, 0};
    for (int k = 0; k < s->drop.ncl; k++)
        for (int a = 0; a < 3; a++)
            centre[a] += s->x[3 * s->drop.cl[k] + a] / s->drop.ncl;
    stress_profile(&sh->m, sh->x, T, centre, NB, 2.0, r, trr, tpp, area, count);
    for (int b = 0; b < NB; b++) {
        data[5 * b] = r[b];
        data[5 * b + 1] = trr[b];
        data[5 * b + 2] = tpp[b];
        data[5 * b + 3] = area[b];
        data[5 * b + 4] = count[b];
    }
    const char *names[] = {"r", "T_rr", "T_phiphi", "area", "triangles"};
    free(T);
    return out_table_write(dir, "stress_profile.csv", 5, names, NB, data, err);
}
