/* params_json.c -- the inputs of a run as a JSON object
 * (include/params_json.h). */
#include "params_json.h"

#include "sparse_chol.h"

void out_json_inputs(out_json *j, const ds_params *p, const char *key)
{
    out_json_object_begin(j, key);
    out_json_str(j, "command", p->command == CMD_BENCH ? "bench" : "run");
    out_json_str(j, "protocol", params_protocol_name(p->protocol));
    out_json_num(j, "theta_eq_deg", p->theta_eq_deg);
    out_json_num(j, "thickness", p->thickness);
    out_json_num(j, "strain", p->strain);
    out_json_str(j, "lateral", params_lateral_name(p->lateral));
    out_json_str(j, "grips", p->grips_sliding ? "sliding" : "clamped");
    out_json_num(j, "tension", p->tension);
    out_json_int(j, "mode", p->mode_l);
    out_json_num(j, "amplitude", p->amplitude);
    out_json_str(j, "mesh", p->fine ? "fine" : "coarse");
    out_json_str(j, "drop_mesh", p->drop_mesh);
    out_json_str(j, "sheet_mesh", p->sheet_mesh);
    out_json_str(j, "sheet_shape", p->sheet_disc ? "disc" : "square");
    if (p->sheet_disc)
        out_json_num(j, "sheet_radius", p->sheet_radius);
    out_json_str(j, "model", params_model_name(p->model));
    out_json_num(j, "dt", p->dt);
    out_json_num(j, "t_end", p->t_end);
    out_json_num(j, "t_relax", p->t_relax);
    out_json_str(j, "dt_control", p->dt_control ? "trajectory" : "end");
    out_json_num(j, "dt_tol", p->dt_tol);
    out_json_num(j, "dt_max", p->dt_max);
    out_json_num(j, "strain_rate", p->strain_rate);
    out_json_str(j, "scheme", p->explicit_step ? "explicit" : "implicit");
    out_json_str(j, "sheet", p->sheet_static ? "static" : "implicit");
    out_json_str(j, "sheet_solver", sparse_chol_method_name(p->sheet_solver));
    out_json_str(j, "factor", p->factor_fresh ? "fresh" : "reuse");
    out_json_str(j, "lu", lu_mode_name(p->lu_mode));
    out_json_num(j, "coupling_radius", p->coupling_radius);
    out_json_num(j, "coupling_line", p->coupling_line);
    out_json_num(j, "coupling_across",
                 p->coupling_across > 0 ? p->coupling_across : p->coupling_radius);
    out_json_str(j, "coupling_basis", p->coupling_linear ? "linear" : "quadratic");
    out_json_str(j, "contact_transfer", p->contact_ring > 0 ? "ring" : "smooth");
    out_json_str(j, "out_dir", p->out_dir);
    out_json_int(j, "threads", p->threads);
    if (p->command == CMD_BENCH)
        out_json_int(j, "steps", p->steps);
    out_json_num(j, "eta", p->eta);
    out_json_num(j, "slip_length", p->slip_length);
    out_json_num(j, "log_zeta_ls", p->log_zeta_ls);
    out_json_num(j, "xi_sh", p->xi_sh);
    out_json_num(j, "young", p->young);
    out_json_num(j, "poisson", p->poisson);
    out_json_num(j, "n_lens", p->n_lens);
    out_json_num(j, "kS", params_kS(p));
    out_json_num(j, "kA", params_kA(p));
    out_json_num(j, "kb", params_kb(p));
    out_json_object_end(j);
}
