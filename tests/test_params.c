/* test_params.c -- the command line of SPEC section 7 and the moduli of
 * SPEC section 1. */
#include <stdio.h>
#include <string.h>

#include "params.h"
#include "sparse_chol.h"
#include "testutil.h"

#define MAXARG 32

/* Parse a space-separated command line (after "dropsheet"). */
static int parse_line(const char *line, ds_params *p, ds_err *err)
{
    char buf[1024];
    char *argv[MAXARG];
    int argc = 0;
    snprintf(buf, sizeof buf, "%s", line);
    argv[argc++] = "dropsheet";
    for (char *tok = strtok(buf, " "); tok && argc < MAXARG; tok = strtok(NULL, " "))
        argv[argc++] = tok;
    params_defaults(p);
    memset(err, 0, sizeof *err);
    return params_parse(p, argc, argv, err);
}

/* A bad line must fail with DS_EINPUT and a one-line message containing want. */
static void rejects(const char *name, const char *line, const char *want)
{
    ds_params p;
    ds_err err;
    int rc = parse_line(line, &p, &err);
    int one_line = strchr(err.msg, '\n') == NULL && err.msg[0] != '\0';
    check(rc == DS_EINPUT && err.code == DS_EINPUT && one_line && strstr(err.msg, want) != NULL,
          name, "'%s' -> rc %d, \"%s\"", line, rc, err.msg);
}

static void bad_values_are_rejected(void)
{
    rejects("unknown_option", "run --protocol clamped --thicknes 0.02", "--thicknes");
    rejects("missing_value_at_end", "run --protocol clamped --thickness", "--thickness");
    rejects("missing_value_before_option", "run --thickness --protocol clamped", "--thickness");
    rejects("trailing_garbage", "run --protocol clamped --thickness 0.02x", "--thickness");
    rejects("non_numeric", "run --protocol clamped --theta-eq abc", "--theta-eq");
    rejects("nan_value", "run --protocol clamped --strain nan", "--strain");
    rejects("unknown_protocol", "run --protocol bouncy", "--protocol");
    rejects("unknown_sheet_solver", "run --protocol clamped --sheet-solver umfpack",
            "--sheet-solver");
    rejects("unknown_lateral", "run --protocol uniaxial --lateral loose", "--lateral");
    rejects("zero_thickness", "run --protocol clamped --thickness 0", "--thickness");
    rejects("negative_thickness", "run --protocol clamped --thickness -0.01", "--thickness");
    rejects("negative_strain", "run --protocol isotropic --strain -0.1", "--strain");
    rejects("strain_one", "run --protocol isotropic --strain 1", "--strain");
    rejects("theta_low", "run --protocol clamped --theta-eq 9.9", "--theta-eq");
    rejects("theta_high", "run --protocol clamped --theta-eq 170.5", "--theta-eq");
    rejects("tension_zero", "run --protocol tension --tension 0", "--tension");
    rejects("mode_low", "run --protocol free-drop --mode 1", "--mode");
    rejects("mode_high", "run --protocol free-drop --mode 11", "--mode");
    rejects("mode_not_integer", "run --protocol free-drop --mode 2.5", "--mode");
    rejects("amplitude_large", "run --protocol free-drop --amplitude -0.5", "--amplitude");
    rejects("dt_negative", "run --protocol clamped --dt -1e-4", "--dt");
    rejects("t_end_zero", "run --protocol clamped --t-end 0", "--t-end");
    rejects("t_relax_negative", "run --protocol isotropic --t-relax -1", "--t-relax");
    rejects("strain_rate_zero", "run --protocol isotropic --strain-rate 0", "--strain-rate");
    rejects("threads_negative", "run --protocol clamped --threads -1", "--threads");
    rejects("steps_zero", "bench --steps 0", "--steps");
    rejects("steps_with_run", "run --protocol clamped --steps 3", "--steps");
    rejects("mesh_unknown", "run --protocol clamped --mesh medium", "--mesh");
    rejects("drop_mesh_unreadable", "run --protocol clamped --drop-mesh no/such/file.msh",
            "--drop-mesh");
    rejects("sheet_mesh_unreadable", "run --protocol clamped --sheet-mesh no/such/file.msh",
            "--sheet-mesh");
    rejects("drop_mesh_is_directory", "run --protocol clamped --drop-mesh .", "--drop-mesh");
    rejects("quiet_with_value", "run --protocol clamped --quiet=1", "--quiet");
    rejects("stray_argument", "run --protocol clamped 0.02", "0.02");
    rejects("unknown_command", "walk --protocol clamped", "walk");
    rejects("missing_protocol", "run --thickness 0.02", "--protocol");
    rejects("missing_command", "", "command");

    char line[700], longdir[400];
    memset(longdir, 'a', sizeof longdir - 1);
    longdir[sizeof longdir - 1] = '\0';
    snprintf(line, sizeof line, "run --protocol clamped --out %s", longdir);
    rejects("out_dir_too_long", line, "--out");
}

static void good_lines_parse(const char *self)
{
    ds_params p;
    ds_err err;
    char line[600];
    int rc = parse_line("run --protocol uniaxial --theta-eq 120 --thickness 0.045 --strain 0.1 "
                        "--lateral controlled --mesh fine --dt 1e-4 --t-end=3 --t-relax 0.1 "
                        "--strain-rate 0.5 --out res/u --threads 2 --quiet", &p, &err);
    check(rc == DS_OK && p.command == CMD_RUN && p.protocol == PROTO_UNIAXIAL &&
              p.theta_eq_deg == 120.0 && p.thickness == 0.045 && p.strain == 0.1 &&
              p.lateral == LATERAL_CONTROLLED && p.fine == 1 && p.dt == 1e-4 && p.t_end == 3.0 &&
              p.t_relax == 0.1 && p.strain_rate == 0.5 && strcmp(p.out_dir, "res/u") == 0 &&
              p.threads == 2 && p.quiet == 1,
          "uniaxial_line_parses", "rc %d protocol %s theta %g d %g e %g lateral %s fine %d",
          rc, params_protocol_name(p.protocol), p.theta_eq_deg, p.thickness, p.strain,
          params_lateral_name(p.lateral), p.fine);
    check(strcmp(p.drop_mesh, "meshes/drop_fine.msh") == 0 &&
              strcmp(p.sheet_mesh, "meshes/sheet_g2i.msh") == 0,
          "fine_default_meshes", "%s %s", p.drop_mesh, p.sheet_mesh);

    rc = parse_line("run --protocol free-drop --mode 4 --amplitude -0.1", &p, &err);
    check(rc == DS_OK && p.protocol == PROTO_FREE_DROP && p.mode_l == 4 && p.amplitude == -0.1 &&
              strcmp(p.drop_mesh, "meshes/sphere_2.msh") == 0,
          "free_drop_line_parses", "rc %d l %d A %g mesh %s", rc, p.mode_l, p.amplitude,
          p.drop_mesh);

    rc = parse_line("bench --mesh coarse --steps 5 --threads 1", &p, &err);
    check(rc == DS_OK && p.command == CMD_BENCH && p.steps == 5 && p.fine == 0 &&
              p.protocol == PROTO_CLAMPED && strcmp(p.drop_mesh, "meshes/drop_coarse.msh") == 0,
          "bench_line_parses", "rc %d steps %d protocol %s", rc, p.steps,
          params_protocol_name(p.protocol));

    rc = parse_line("run --protocol clamped", &p, &err);
    int sheet_default = p.sheet_solver;
    rc |= parse_line("run --protocol clamped --sheet-solver own", &p, &err);
    check(rc == DS_OK && sheet_default == SPARSE_CHOL_CHOLMOD && p.sheet_solver == SPARSE_CHOL_OWN,
          "sheet_solver_parses", "rc %d, default %s, given own: %s", rc,
          sparse_chol_method_name(sheet_default), sparse_chol_method_name(p.sheet_solver));

    rc = parse_line("run --protocol tension --tension 3.5 --theta-eq 10", &p, &err);
    check(rc == DS_OK && p.tension == 3.5 && p.theta_eq_deg == 10.0, "tension_line_parses",
          "rc %d T %g theta %g", rc, p.tension, p.theta_eq_deg);

    /* the contact-line ellipse: 2.5 edges along the line, never shorter
     * than the radius across it unless asked (then exit 2) */
    rc = parse_line("run --protocol clamped", &p, &err);
    double line_default = p.coupling_line;
    rc |= parse_line("run --protocol clamped --coupling-radius 3", &p, &err);
    double line_wide = p.coupling_line;
    rc |= parse_line("run --protocol clamped --coupling-radius 2 --coupling-line 0", &p, &err);
    check(rc == DS_OK && line_default == 2.5 && line_wide == 3.0 && p.coupling_line == 0.0,
          "coupling_line_defaults", "rc %d, default %g, with radius 3 %g, disc %g", rc,
          line_default, line_wide, p.coupling_line);

    /* the width across the line: the radius unless given, [1, 6] */
    rc = parse_line("run --protocol tension", &p, &err);
    double across_default = p.coupling_across;
    rc |= parse_line("run --protocol tension --coupling-across 2.5", &p, &err);
    check(rc == DS_OK && across_default == 0.0 && p.coupling_across == 2.5, "coupling_across_parses",
          "rc %d, default %g, given %g", rc, across_default, p.coupling_across);

    /* the base's MLS basis: quadratic unless linear is asked for */
    rc = parse_line("run --protocol clamped", &p, &err);
    int linear_default = p.coupling_linear;
    rc |= parse_line("run --protocol clamped --coupling-basis linear", &p, &err);
    check(rc == DS_OK && linear_default == 0 && p.coupling_linear == 1, "coupling_basis_parses",
          "rc %d, default linear %d, given linear %d", rc, linear_default, p.coupling_linear);

    rc = parse_line("--help", &p, &err);
    check(rc == DS_OK && p.command == CMD_HELP, "help_parses", "rc %d", rc);
    rc = parse_line("run --protocol clamped --help", &p, &err);
    check(rc == DS_OK && p.command == CMD_HELP, "help_inside_run", "rc %d", rc);
    rc = parse_line("--version", &p, &err);
    check(rc == DS_OK && p.command == CMD_VERSION, "version_parses", "rc %d", rc);

    /* An existing file (this program) is accepted as a mesh: its format is
     * the mesh reader's business, not the parser's. */
    snprintf(line, sizeof line, "run --protocol rigid --drop-mesh %s", self);
    rc = parse_line(line, &p, &err);
    check(rc == DS_OK && strcmp(p.drop_mesh, self) == 0 &&
              strcmp(p.sheet_mesh, "meshes/sheet_g2i.msh") == 0,
          "readable_mesh_accepted", "rc %d drop %s (%s)", rc, p.drop_mesh, err.msg);
}

static void defaults_match_spec(void)
{
    ds_params p;
    params_defaults(&p);
    check(rel_err(p.eta, 1.0 / 396.0) < 1e-15 && p.slip_length == 1e-5 && p.log_zeta_ls == 44.0 &&
              p.xi_sh == 1e-3 && p.young == 1531.39 && p.poisson == 0.49 && p.n_lens == 1.46,
          "physical_defaults", "eta %.6g l_s %g ln %g xi %g E %g nu %g n %g", p.eta,
          p.slip_length, p.log_zeta_ls, p.xi_sh, p.young, p.poisson, p.n_lens);
    check(p.theta_eq_deg == 90.0 && p.thickness == 0.02 && p.strain == 0.0 &&
              p.lateral == LATERAL_CLAMPED && p.tension == 2.0 && p.mode_l == 2 &&
              p.amplitude == 0.05 && p.fine == 0 && p.dt == 0.0 && p.t_end == T_END_CAP &&
              p.t_relax == 0.05 && strcmp(p.out_dir, "results/run") == 0 && p.threads == 0 &&
              p.steps == 10,
          "run_defaults", "theta %g d %g T %g l %d A %g t_end %g t_relax %g out %s", p.theta_eq_deg,
          p.thickness, p.tension, p.mode_l, p.amplitude, p.t_end, p.t_relax, p.out_dir);
}

static void moduli_match_spec(void)
{
    ds_params p;
    params_defaults(&p);
    p.thickness = 0.03;
    double d = p.thickness;
    double kS = params_kS(&p), kA = params_kA(&p), kb = params_kb(&p);
    /* SPEC section 1 rounds the prefactors to 0.01: half of that is 3e-6
     * relative for kS and kA, 3e-5 for kb = 167.94 d^3 (exact 167.9377). */
    check(rel_err(kS, 1541.67 * d) < 1e-5, "kS_is_1541.67_d", "kS/d %.8g vs 1541.67", kS / d);
    check(rel_err(kA, 1481.21 * d) < 1e-5, "kA_is_1481.21_d", "kA/d %.8g vs 1481.21", kA / d);
    check(rel_err(kb, 167.94 * d * d * d) < 3e-5, "kb_is_167.94_d3", "kb/d^3 %.8g vs 167.94",
          kb / (d * d * d));
}

static void names_round_trip(void)
{
    const char *want[] = {"", "clamped", "isotropic", "uniaxial", "rigid", "tension", "free-drop"};
    int ok = 1;
    for (int i = PROTO_CLAMPED; i <= PROTO_FREE_DROP; i++)
        ok &= strcmp(params_protocol_name(i), want[i]) == 0;
    ok &= strcmp(params_lateral_name(LATERAL_CLAMPED), "clamped") == 0 &&
          strcmp(params_lateral_name(LATERAL_CONTROLLED), "controlled") == 0 &&
          strcmp(params_lateral_name(LATERAL_FREE), "free") == 0 &&
          strcmp(params_protocol_name(99), "unknown") == 0;
    check(ok, "names", "protocol and lateral names as on the command line");
}

/* DS_FAIL appends where the check sits, CLASS-style, on the same line:
 * "... [function, src/params.c:LINE]". */
static void errors_carry_their_location(void)
{
    ds_params p;
    ds_err err;
    int rc = parse_line("run --protocol clamped --theta-eq 5", &p, &err);
    const char *at = strstr(err.msg, ", src/params.c:");
    int line = 0;
    int located = at && sscanf(at, ", src/params.c:%d]", &line) == 1 && line > 0;
    check(rc == DS_EINPUT && located && !strchr(err.msg, '\n') && err.msg[strlen(err.msg) - 1] == ']',
          "errors_carry_their_location", "\"%s\"", err.msg);
}

/* --model, --sheet-shape, --sheet-radius (issue 21): defaults auto and the
 * square; a disc gets its radius's mesh for the 3D model. */
static void model_and_disc_parse(void)
{
    ds_params p;
    ds_err err;
    int rc = parse_line("run --protocol clamped", &p, &err);
    check(rc == DS_OK && p.model == MODEL_AUTO && !p.sheet_disc && p.sheet_radius == 2.0 &&
              !p.t_end_given,
          "model_defaults", "rc %d model %s disc %d R %g", rc, params_model_name(p.model),
          p.sheet_disc, p.sheet_radius);
    rc = parse_line("run --protocol isotropic --model axisym --sheet-shape disc --sheet-radius 3 "
                    "--t-end 2", &p, &err);
    check(rc == DS_OK && p.model == MODEL_AXISYM && p.sheet_disc && p.sheet_radius == 3.0 &&
              p.t_end_given && strcmp(p.sheet_mesh, "meshes/sheet_disc_R3.msh") == 0,
          "model_disc_line_parses", "rc %d model %s R %g mesh %s", rc,
          params_model_name(p.model), p.sheet_radius, p.sheet_mesh);
    rc = parse_line("run --protocol rigid --model 3d", &p, &err);
    check(rc == DS_OK && p.model == MODEL_3D, "model_3d_parses", "rc %d model %s", rc,
          params_model_name(p.model));
    rejects("model_unknown", "run --protocol rigid --model 2d", "--model");
    rejects("sheet_radius_needs_disc", "run --protocol clamped --sheet-radius 3", "--sheet-radius");
}

int main(int argc, char **argv)
{
    model_and_disc_parse();
    bad_values_are_rejected();
    errors_carry_their_location();
    good_lines_parse(argc > 0 ? argv[0] : "");
    defaults_match_spec();
    moduli_match_spec();
    names_round_trip();
    return test_summary();
}
