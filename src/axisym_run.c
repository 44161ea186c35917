/* axisym_run.c -- the axisymmetric model behind `dropsheet run` and
 * `bench` (include/axisym_run.h): the scene, the solve, and its outputs in
 * the 3D run's files and key names (src/scene_report.c). */
#include "axisym_run.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output.h"
#include "params_json.h"
#include "provenance.h"

/* OpenBLAS's own thread pool (its header is not needed for two calls). */
int openblas_get_num_threads(void);
void openblas_set_num_threads(int);

#define DEG (180.0 / M_PI)
#define NPROFILE 200 /* points per meridian segment in profile.csv */
#define NBIN 40      /* radial bins of stress_profile.csv, as the 3D writer */
#define NSTRESS 800  /* samples per sheet segment behind the bins */

/* The bordered systems are of order 30..300: a second BLAS thread only
 * waits (on a loaded 2-core machine a 116 x 116 dgesv took 50 ms with two
 * threads against 0.3 ms with one), so the solve runs on one. */
static int blas_single(void)
{
    int t = openblas_get_num_threads();
    openblas_set_num_threads(1);
    return t;
}

void axisym_scene_from_params(const ds_params *p, ax_scene *sc)
{
    ax_scene_defaults(sc);
    sc->theta_eq = p->theta_eq_deg * M_PI / 180.0;
    sc->R = p->sheet_disc ? p->sheet_radius : 2.0;
    if (p->protocol == PROTO_RIGID) {
        sc->kind = AX_RIGID;
    } else if (p->protocol == PROTO_TENSION) {
        sc->kind = AX_TENSION;
        sc->tension = p->tension;
    } else {
        sc->kind = AX_SKALAK;
        sc->kS = params_kS(p);
        sc->kA = params_kA(p);
        sc->kb = params_kb(p);
        sc->strain = p->protocol == PROTO_ISOTROPIC ? p->strain : 0.0;
    }
}

/* ---- profile.csv: part 0 liquid-gas, 1 wetted base, 2 sheet outside ---- */

static int write_profile(const ax_model *M, const char *dir, ds_err *err)
{
    int nseg = M->sc.kind == AX_RIGID ? 2 : 3;
    double *d = malloc(sizeof(double) * 3 * (size_t)nseg * (NPROFILE + 1));
    if (!d)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    size_t row = 0;
    for (int part = 0; part < nseg; part++)
        for (int k = 0; k <= NPROFILE; k++) {
            double s = (double)k / NPROFILE, r, z, ls, lp, rho, tg[2];
            if (part == 0)
                ax_cap_point(M, s * s, &r, &z);
            else if (M->sc.kind == AX_RIGID) {
                double rc, zc;
                ax_cap_point(M, 1.0, &rc, &zc);
                r = s * rc;
                z = 0.0;
            } else
                ax_sheet_point(M, part == 2, part == 2 ? s : s * s, &r, &z, &ls, &lp, &rho, tg);
            d[3 * row] = part;
            d[3 * row + 1] = r;
            d[3 * row + 2] = z;
            row++;
        }
    const char *names[] = {"part", "r", "z"};
    int rc = out_table_write(dir, "profile.csv", 3, names, row, d, err);
    free(d);
    return rc;
}

/* ---- stress_profile.csv: area-weighted means in NBIN bins of r over [0, R] ---- */

static int write_stress_profile(const ax_model *M, const char *dir, ds_err *err)
{
    const ax_scene *sc = &M->sc;
    double sum_r[NBIN] = {0}, sum_rr[NBIN] = {0}, sum_pp[NBIN] = {0}, area[NBIN] = {0};
    int count[NBIN] = {0};
    for (int part = 0; part < 2; part++) {
        double rp = NAN, zp = NAN;
        for (int k = 0; k <= NSTRESS; k++) {
            double s = (double)k / NSTRESS, r, z, ls, lp, rho, tg[2];
            ax_sheet_point(M, part, part ? s : s * s, &r, &z, &ls, &lp, &rho, tg);
            if (k > 0) {
                double rm = 0.5 * (r + rp), dA = 2.0 * M_PI * rm * hypot(r - rp, z - zp);
                double Tss = sc->tension, Tpp = sc->tension;
                if (sc->kind == AX_SKALAK)
                    ax_skalak_stress(ls, lp, sc->kS, sc->kA, &Tss, &Tpp);
                int b = (int)(rm / sc->R * NBIN);
                if (b >= 0 && b < NBIN) {
                    sum_r[b] += rm * dA;
                    sum_rr[b] += Tss * dA;
                    sum_pp[b] += Tpp * dA;
                    area[b] += dA;
                    count[b]++;
                }
            }
            rp = r;
            zp = z;
        }
    }
    double d[NBIN * 5];
    for (int b = 0; b < NBIN; b++) {
        double A = area[b];
        d[5 * b] = A > 0 ? sum_r[b] / A : NAN;
        d[5 * b + 1] = A > 0 ? sum_rr[b] / A : NAN;
        d[5 * b + 2] = A > 0 ? sum_pp[b] / A : NAN;
        d[5 * b + 3] = A;
        d[5 * b + 4] = count[b];
    }
    /* the 3D writer's columns; "triangles" counts the meridian samples */
    const char *names[] = {"r", "T_rr", "T_phiphi", "area", "triangles"};
    return out_table_write(dir, "stress_profile.csv", 5, names, NBIN, d, err);
}

/* ---- summary.json ---- */

static int write_summary(const ds_params *p, const model_choice *mc, const ax_model *M,
                         const ax_metrics *mt, const ds_err *failure, ds_err *err)
{
    out_json j;
    out_json_begin(&j);
    out_json_str(&j, "protocol", params_protocol_name(p->protocol));
    out_json_str(&j, "model", "axisym");
    out_json_str(&j, "model_reason", mc->reason);
    out_json_inputs(&j, p, "inputs");
    provenance_json(&j);
    out_json_bool(&j, "converged", M->converged);
    out_json_str(&j, "status", failure ? "numerical failure" : "ok");
    if (failure)
        out_json_str(&j, "error", failure->msg);
    out_json_int(&j, "steps", M->iterations); /* Newton iterations */
    out_json_null(&j, "t_final");             /* an equilibrium, no time */
    out_json_num(&j, "wall_s", M->wall_s);
    out_json_num(&j, "time_per_step_s", M->iterations ? M->wall_s / M->iterations : NAN);
    out_json_int(&j, "dense_n", M->n + M->m);
    out_json_int(&j, "unknowns", M->n);
    out_json_int(&j, "constraints", M->m);
    out_json_int(&j, "degree_cap", M->sc.n_cap);
    if (M->sc.kind != AX_RIGID) {
        out_json_int(&j, "degree_sheet_in", M->sc.n_in);
        out_json_int(&j, "degree_sheet_out", M->sc.n_out);
    }
    out_json_num(&j, "equilibrium_residual", M->residual);
    out_json_num(&j, "force_scale", M->force_scale);
    out_json_num(&j, "constraint_residual", M->cons_residual);
    out_json_num(&j, "h_l", mt->h_l);
    out_json_num(&j, "h_u", mt->h_u);
    out_json_num(&j, "h", mt->h);
    out_json_num(&j, "theta_l_deg", mt->theta_l * DEG);
    out_json_num(&j, "theta_u_deg", mt->theta_u * DEG);
    out_json_num(&j, "theta_macro_deg", mt->theta_macro * DEG);
    out_json_num(&j, "theta_micro_deg", mt->theta_micro * DEG);
    out_json_num(&j, "theta_micro_base_deg", mt->theta_micro_base * DEG);
    out_json_num(&j, "contact_radius", mt->contact_radius);
    out_json_num(&j, "contact_line_z", mt->contact_line_z);
    out_json_num(&j, "aspect_ratio", 1.0); /* exact by symmetry */
    out_json_num(&j, "dtheta_rel", 0.0);
    out_json_num(&j, "focal_length", mt->focal_length);
    out_json_num(&j, "volume_rel_error", mt->volume_rel_error);
    out_json_num(&j, "energy", mt->energy);
    out_json_num(&j, "energy_sheet", mt->energy_sheet);
    out_json_num(&j, "pressure", mt->pressure);
    int rc = out_json_end(&j, err);
    if (rc == DS_OK)
        rc = out_json_write(&j, p->out_dir, "summary.json", err);
    out_json_free(&j);
    return rc;
}

static void print_metrics(const ds_params *p, const ax_model *M, const ax_metrics *mt, FILE *fp)
{
    fprintf(fp, "%s (axisymmetric): %s after %d Newton iterations, wall %.3g s, residual %.2g\n",
            params_protocol_name(p->protocol), M->converged ? "equilibrium" : "not converged",
            M->iterations, M->wall_s, M->residual);
    fprintf(fp, "  h_l %.7f  h_u %.7f  h %.7f  contact radius %.7f\n", mt->h_l, mt->h_u, mt->h,
            mt->contact_radius);
    fprintf(fp, "  theta_l %.4f  theta_u %.4f  theta_macro %.4f  theta_micro %.4f deg\n",
            mt->theta_l * DEG, mt->theta_u * DEG, mt->theta_macro * DEG, mt->theta_micro * DEG);
    fprintf(fp, "  focal length %.6g  energy %.10g  volume rel. error %.2g\n", mt->focal_length,
            mt->energy, mt->volume_rel_error);
    fprintf(fp, "  written to %s/\n", p->out_dir);
}

int axisym_run(const ds_params *p, const model_choice *mc, ds_err *err)
{
    DS_TRY(out_prepare_dir(p->out_dir, err));
    ax_scene sc;
    axisym_scene_from_params(p, &sc);
    ax_model M;
    DS_TRY(ax_model_init(&M, &sc, err));
    ds_err ferr = {0};
    int threads = blas_single();
    int failed = ax_solve(&M, &ferr);
    openblas_set_num_threads(threads);
    ax_metrics mt;
    ax_measure(&M, p->n_lens, &mt);
    ds_err e = {0};
    int rc = write_summary(p, mc, &M, &mt, failed ? &ferr : NULL, &e);
    if (rc == DS_OK)
        rc = write_profile(&M, p->out_dir, &e);
    if (rc == DS_OK && sc.kind != AX_RIGID)
        rc = write_stress_profile(&M, p->out_dir, &e);
    if (!failed && rc == DS_OK && !p->quiet)
        print_metrics(p, &M, &mt, stdout);
    ax_model_free(&M);
    if (failed) {
        *err = ferr;
        return failed;
    }
    if (rc != DS_OK)
        *err = e;
    return rc;
}

int axisym_bench(const ds_params *p, const model_choice *mc, ds_err *err)
{
    ax_scene sc;
    axisym_scene_from_params(p, &sc);
    double best = INFINITY, total = 0.0;
    int its = 0, n = 0, m = 0, rc = DS_OK;
    double res = NAN;
    int threads = blas_single();
    for (int k = 0; k < p->steps && rc == DS_OK; k++) {
        ax_model M;
        double w0 = omp_get_wtime();
        rc = ax_model_init(&M, &sc, err);
        if (rc != DS_OK)
            break;
        rc = ax_solve(&M, err);
        double w = omp_get_wtime() - w0;
        best = fmin(best, w);
        total += w;
        its = M.iterations;
        n = M.n;
        m = M.m;
        res = M.residual;
        ax_model_free(&M);
    }
    openblas_set_num_threads(threads);
    if (rc != DS_OK)
        return rc;
    out_json j;
    out_json_begin(&j);
    out_json_str(&j, "model", "axisym");
    out_json_str(&j, "model_reason", mc->reason);
    out_json_str(&j, "protocol", params_protocol_name(p->protocol));
    out_json_int(&j, "threads", omp_get_max_threads());
    out_json_int(&j, "repetitions", p->steps);
    out_json_int(&j, "unknowns", n);
    out_json_int(&j, "constraints", m);
    out_json_int(&j, "newton_iterations", its);
    out_json_num(&j, "equilibrium_residual", res);
    out_json_num(&j, "time_to_equilibrium_s", best);
    out_json_num(&j, "time_to_equilibrium_mean_s", total / p->steps);
    rc = out_json_end(&j, err);
    if (rc == DS_OK)
        rc = out_json_print(&j, stdout, err);
    out_json_free(&j);
    return rc;
}
