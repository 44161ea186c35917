/* scene_report.c -- the reports of a droplet scene (SPEC section 7):
 * summary.json, the console summary, footprint.csv and stress_profile.csv. */
#include "scene.h"
#include "timestep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "metrics.h"
#include "model.h"
#include "params_json.h"
#include "provenance.h"

#define DEG (180.0 / M_PI)

int scene_write_summary(const ds_params *p, const droplet_sim *s, const scene_summary *sum,
                        const ds_err *failure, ds_err *err)
{
    out_json j;
    out_json_begin(&j);
    out_json_str(&j, "protocol", params_protocol_name(p->protocol));
    model_choice mc;
    if (model_choose(p, &mc, NULL) == DS_OK && !mc.axisym) {
        out_json_str(&j, "model", "3d");
        out_json_str(&j, "model_reason", mc.reason);
    }
    out_json_inputs(&j, p, "inputs");
    out_json_str(&j, "drop_mesh", p->drop_mesh);
    provenance_json(&j);
    out_json_int(&j, "drop_vertices", s->drop.nv);
    out_json_bool(&j, "converged", sum->converged);
    if (p->protocol != PROTO_FREE_DROP) {
        out_json_bool(&j, "equilibrium_certified", sum->certified);
        out_json_num(&j, "t_residual_test", sum->t_residual);
        out_json_num(&j, "t_speed_window_test", sum->t_window);
        out_json_num(&j, "equilibrium_residual", sum->equilibrium_residual);
        out_json_num(&j, "equilibrium_residual_cap", sum->residual_cap);
        out_json_num(&j, "equilibrium_residual_line", sum->residual_line);
    }
    out_json_str(&j, "status", !failure                 ? "ok"
                               : failure->code == DS_EIO ? "I/O failure"
                                                         : "numerical failure");
    if (failure)
        out_json_str(&j, "error", failure->msg);
    out_json_int(&j, "steps", sum->steps);
    out_json_num(&j, "t_final", sum->t_final);
    out_json_num(&j, "dt_min", sum->dt_min);
    out_json_num(&j, "dt_max", sum->dt_max);
    out_json_num(&j, "dt_median", sum->dt_median);
    out_json_int(&j, "dt_retries", sum->dt_retries);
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
    lu_plan_json(&j, &s->es);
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
        /* the sheet solver's counts over the run (checkpointed; its times:
         * dropsheet bench) */
        out_json_int(&j, "sheet_newton_iterations", s->solver.prof.iterations);
        out_json_int(&j, "sheet_factorizations", s->solver.prof.factorizations);
        out_json_int(&j, "sheet_quasi_newton_steps", s->solver.prof.chord_steps);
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
    out_json_num(&j, "energy_sheet", sum->energy_sheet);
    out_json_num(&j, "max_energy_increase", sum->max_energy_increase);
    out_json_num(&j, "max_energy_increase_remesh", sum->max_energy_increase_remesh);
    out_json_num(&j, "min_angle_deg", sum->min_angle_deg);
    if (p->protocol != PROTO_FREE_DROP)
        /* the adaptive end-state step does not follow the path (include/timestep.h) */
        out_json_num(&j, "relax_rate",
                     p->dt > 0 || p->dt_control == DT_CONTROL_TRAJECTORY ? sum->relax_rate : NAN);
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
        if (p->dt > 0 || p->dt_control == DT_CONTROL_TRAJECTORY)
            fprintf(fp, "  contact-angle relaxation rate %.4g per tau0\n", sum->relax_rate);
        else
            fprintf(fp, "  contact-angle relaxation rate: not followed (--dt-control trajectory)\n");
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
