/* params.c -- defaults (SPEC section 1) and the command line (SPEC section 7).
 *
 * Grammar:
 *   dropsheet run --protocol P [options]
 *   dropsheet bench [--mesh coarse|fine] [--steps N] [--protocol P] [options]
 *   dropsheet --help | --version
 * Options take their value as the next argument or after '=' (--dt=0.001).
 * Every rejection is one line naming the option and the offending value.
 */
#include "params.h"

#include "sparse_chol.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define THREADS_MAX 4096

/* ---- defaults ---- */

void params_defaults(ds_params *p)
{
    memset(p, 0, sizeof *p);
    p->command = CMD_RUN;
    p->protocol = PROTO_CLAMPED;
    p->theta_eq_deg = 90.0;
    p->thickness = 0.02;
    p->strain = 0.0;
    p->lateral = LATERAL_CLAMPED;
    p->tension = 2.0;
    p->sheet_radius = 2.0;
    p->coupling_radius = 1.25;
    p->coupling_line = 2.5;
    p->contact_ring = -1; /* not given: ring for the tension protocol (finish) */
    p->mode_l = 2;
    p->amplitude = 0.05;
    p->fine = 0;
    p->dt = 0.0;
    p->dt_tol = 0.01;
    p->dt_max = 0.05;
    p->t_end = T_END_CAP; /* until equilibrium, under this cap (SPEC section 7) */
    p->t_relax = 0.05;
    p->strain_rate = 1.0;
    p->lu_mode = LU_MODE_AUTO; /* the fastest here (docs/kernels.md, "The planner") */
    p->sheet_solver = SPARSE_CHOL_DEFAULT;
    strcpy(p->out_dir, "results/run");
    p->threads = 0;
    p->quiet = 0;
    p->steps = 10;
    p->eta = 1.0 / 396.0;
    p->slip_length = 1e-5;
    p->log_zeta_ls = 44.0;
    p->xi_sh = 1e-3;
    p->young = 1531.39;
    p->poisson = 0.49;
    p->n_lens = 1.46;
}

/* ---- names ---- */

static const char *const protocol_names[] = {
    [PROTO_CLAMPED] = "clamped",   [PROTO_ISOTROPIC] = "isotropic", [PROTO_UNIAXIAL] = "uniaxial",
    [PROTO_RIGID] = "rigid",       [PROTO_TENSION] = "tension",     [PROTO_FREE_DROP] = "free-drop",
};
static const char *const lateral_names[] = {
    [LATERAL_CLAMPED] = "clamped", [LATERAL_CONTROLLED] = "controlled", [LATERAL_FREE] = "free",
};
static const char *const model_names[] = {
    [MODEL_AUTO] = "auto", [MODEL_3D] = "3d", [MODEL_AXISYM] = "axisym",
};
#define N_PROTOCOL ((int)(sizeof protocol_names / sizeof protocol_names[0]))
#define N_MODEL ((int)(sizeof model_names / sizeof model_names[0]))
#define N_LATERAL ((int)(sizeof lateral_names / sizeof lateral_names[0]))

const char *params_protocol_name(int protocol)
{
    if (protocol < 1 || protocol >= N_PROTOCOL)
        return "unknown";
    return protocol_names[protocol];
}

const char *params_lateral_name(int lateral)
{
    if (lateral < 1 || lateral >= N_LATERAL)
        return "unknown";
    return lateral_names[lateral];
}

const char *params_model_name(int model)
{
    if (model < 0 || model >= N_MODEL)
        return "unknown";
    return model_names[model];
}

static int lookup_name(const char *const *names, int n, const char *s)
{
    for (int i = 1; i < n; i++)
        if (strcmp(names[i], s) == 0)
            return i;
    return 0;
}

/* ---- moduli (SPEC section 1) ---- */

double params_kS(const ds_params *p)
{
    return 1.5 * p->young * p->thickness / (1.0 + p->poisson);
}

double params_kA(const ds_params *p)
{
    return 1.5 * p->poisson * p->young * p->thickness / (1.0 - p->poisson * p->poisson);
}

double params_kb(const ds_params *p)
{
    double d = p->thickness;
    return p->young * d * d * d / (12.0 * (1.0 - p->poisson * p->poisson));
}

/* ---- value conversion ---- */

static int parse_double(const char *opt, const char *s, double *v, ds_err *err)
{
    char *end = NULL;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0')
        return DS_FAIL(err, DS_EINPUT, "option %s: '%s' is not a number", opt, s);
    if (errno == ERANGE || !isfinite(x))
        return DS_FAIL(err, DS_EINPUT, "option %s: '%s' is not a finite number", opt, s);
    *v = x;
    return DS_OK;
}

static int parse_int(const char *opt, const char *s, int *v, ds_err *err)
{
    char *end = NULL;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (end == s || *end != '\0')
        return DS_FAIL(err, DS_EINPUT, "option %s: '%s' is not an integer", opt, s);
    if (errno == ERANGE || x < INT_MIN || x > INT_MAX)
        return DS_FAIL(err, DS_EINPUT, "option %s: '%s' is out of the integer range", opt, s);
    *v = (int)x;
    return DS_OK;
}

static int copy_path(const char *opt, const char *s, char *dst, size_t cap, ds_err *err)
{
    size_t n = strlen(s);
    if (n == 0)
        return DS_FAIL(err, DS_EINPUT, "option %s: empty path", opt);
    if (n >= cap)
        return DS_FAIL(err, DS_EINPUT, "option %s: path of %zu characters is too long (max %zu)",
                       opt, n, cap - 1);
    memcpy(dst, s, n + 1);
    return DS_OK;
}

/* ---- range checks, one line each ---- */

static int check_range(const char *opt, const char *s, int ok, const char *want, ds_err *err)
{
    if (ok)
        return DS_OK;
    return DS_FAIL(err, DS_EINPUT, "option %s: '%s' out of range, must be %s", opt, s, want);
}

/* ---- one option ---- */

/* Options that need no value. */
static int is_flag(const char *name)
{
    return strcmp(name, "--quiet") == 0 || strcmp(name, "--help") == 0 ||
           strcmp(name, "-h") == 0 || strcmp(name, "--version") == 0;
}

static int set_protocol(ds_params *p, const char *opt, const char *v, ds_err *err)
{
    int id = lookup_name(protocol_names, N_PROTOCOL, v);
    if (!id)
        return DS_FAIL(err, DS_EINPUT,
                       "option %s: unknown protocol '%s' (clamped, isotropic, uniaxial, rigid, "
                       "tension, free-drop)", opt, v);
    p->protocol = id;
    return DS_OK;
}

static int set_lateral(ds_params *p, const char *opt, const char *v, ds_err *err)
{
    int id = lookup_name(lateral_names, N_LATERAL, v);
    if (!id)
        return DS_FAIL(err, DS_EINPUT,
                       "option %s: unknown lateral condition '%s' (clamped, controlled, free)",
                       opt, v);
    p->lateral = id;
    return DS_OK;
}

static int set_mesh(ds_params *p, const char *opt, const char *v, ds_err *err)
{
    if (strcmp(v, "coarse") == 0)
        p->fine = 0;
    else if (strcmp(v, "fine") == 0)
        p->fine = 1;
    else
        return DS_FAIL(err, DS_EINPUT, "option %s: unknown mesh '%s' (coarse, fine)", opt, v);
    return DS_OK;
}

/* Scene options: geometry and material of the run. */
static int set_scene_value(ds_params *p, const char *o, const char *v, int *known, ds_err *err)
{
    *known = 1;
    double x = 0.0;
    if (strcmp(o, "--protocol") == 0)
        return set_protocol(p, o, v, err);
    if (strcmp(o, "--lateral") == 0)
        return set_lateral(p, o, v, err);
    if (strcmp(o, "--mesh") == 0)
        return set_mesh(p, o, v, err);
    if (strcmp(o, "--theta-eq") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->theta_eq_deg = x;
        return check_range(o, v, x >= 10.0 && x <= 170.0, "in [10, 170] degrees", err);
    }
    if (strcmp(o, "--thickness") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->thickness = x;
        return check_range(o, v, x > 0.0, "> 0", err);
    }
    if (strcmp(o, "--strain") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->strain = x;
        return check_range(o, v, x >= 0.0 && x < 1.0, "in [0, 1)", err);
    }
    if (strcmp(o, "--tension") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->tension = x;
        return check_range(o, v, x > 0.0, "> 0", err);
    }
    if (strcmp(o, "--mode") == 0) {
        DS_TRY(parse_int(o, v, &p->mode_l, err));
        return check_range(o, v, p->mode_l >= 2 && p->mode_l <= 10, "an integer in [2, 10]", err);
    }
    if (strcmp(o, "--amplitude") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->amplitude = x;
        return check_range(o, v, fabs(x) < 0.5, "in (-0.5, 0.5)", err);
    }
    *known = 0;
    return DS_OK;
}

/* Time integration and execution options. */
static int set_run_value(ds_params *p, const char *o, const char *v, int *known, ds_err *err)
{
    *known = 1;
    double x = 0.0;
    if (strcmp(o, "--drop-mesh") == 0) {
        p->drop_mesh_given = 1;
        return copy_path(o, v, p->drop_mesh, sizeof p->drop_mesh, err);
    }
    if (strcmp(o, "--sheet-mesh") == 0) {
        p->sheet_mesh_given = 1;
        return copy_path(o, v, p->sheet_mesh, sizeof p->sheet_mesh, err);
    }
    if (strcmp(o, "--model") == 0) {
        if (strcmp(v, "auto") == 0 || strcmp(v, "3d") == 0 || strcmp(v, "axisym") == 0) {
            p->model = v[0] == 'a' ? (v[1] == 'u' ? MODEL_AUTO : MODEL_AXISYM) : MODEL_3D;
            return DS_OK;
        }
        return DS_FAIL(err, DS_EINPUT, "option --model: unknown model '%s' (3d, axisym, auto)", v);
    }
    if (strcmp(o, "--sheet-shape") == 0) {
        if (strcmp(v, "square") == 0 || strcmp(v, "disc") == 0) {
            p->sheet_disc = strcmp(v, "disc") == 0;
            return DS_OK;
        }
        return DS_FAIL(err, DS_EINPUT, "option --sheet-shape: unknown shape '%s' (square, disc)",
                       v);
    }
    if (strcmp(o, "--sheet-radius") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->sheet_radius = x;
        p->sheet_radius_given = 1;
        return check_range(o, v, x >= 1.5 && x <= 50.0,
                           "in [1.5, 50] (the sheet must reach beyond the droplet)", err);
    }
    if (strcmp(o, "--out") == 0)
        return copy_path(o, v, p->out_dir, sizeof p->out_dir, err);
    if (strcmp(o, "--dt") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->dt = x;
        return check_range(o, v, x >= 0.0, ">= 0 (0 = automatic)", err);
    }
    if (strcmp(o, "--dt-control") == 0) {
        if (strcmp(v, "end") == 0 || strcmp(v, "trajectory") == 0) {
            p->dt_control = strcmp(v, "trajectory") == 0;
            return DS_OK;
        }
        return DS_FAIL(err, DS_EINPUT, "%s: unknown value '%s' (end|trajectory)", o, v);
    }
    if (strcmp(o, "--dt-tol") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->dt_tol = x;
        return check_range(o, v, x > 0.0 && x <= 1.0, "in (0, 1]", err);
    }
    if (strcmp(o, "--dt-max") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->dt_max = x;
        return check_range(o, v, x > 0.0, "> 0", err);
    }
    if (strcmp(o, "--t-end") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->t_end = x;
        p->t_end_given = 1;
        return check_range(o, v, x > 0.0, "> 0", err);
    }
    if (strcmp(o, "--t-relax") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->t_relax = x;
        return check_range(o, v, x >= 0.0, ">= 0", err);
    }
    if (strcmp(o, "--strain-rate") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->strain_rate = x;
        return check_range(o, v, x > 0.0, "> 0", err);
    }
    if (strcmp(o, "--grips") == 0) {
        if (strcmp(v, "clamped") == 0 || strcmp(v, "sliding") == 0) {
            p->grips_sliding = strcmp(v, "sliding") == 0;
            return DS_OK;
        }
        return DS_FAIL(err, DS_EINPUT, "option --grips: unknown grips '%s' (clamped, sliding)", v);
    }
    if (strcmp(o, "--factor") == 0) {
        if (strcmp(v, "reuse") == 0 || strcmp(v, "fresh") == 0) {
            p->factor_fresh = strcmp(v, "fresh") == 0;
            return DS_OK;
        }
        return DS_FAIL(err, DS_EINPUT, "option --factor: unknown choice '%s' (reuse, fresh)", v);
    }
    if (strcmp(o, "--lu") == 0) {
        for (int m = LU_MODE_AUTO; m <= LU_MODE_DGETRF; m++)
            if (strcmp(v, lu_mode_name(m)) == 0) {
                p->lu_mode = m;
                return DS_OK;
            }
        return DS_FAIL(err, DS_EINPUT,
                       "option --lu: unknown choice '%s' (auto, mixed, double, dgetrf)", v);
    }
    if (strcmp(o, "--sheet") == 0) {
        if (strcmp(v, "implicit") == 0 || strcmp(v, "static") == 0) {
            p->sheet_static = strcmp(v, "static") == 0;
            return DS_OK;
        }
        return DS_FAIL(err, DS_EINPUT,
                       "option --sheet: unknown sheet dynamics '%s' (implicit, static)", v);
    }
    if (strcmp(o, "--sheet-solver") == 0) {
        int m = sparse_chol_method_parse(v);
        if (m >= 0) {
            p->sheet_solver = m;
            return DS_OK;
        }
        return DS_FAIL(err, DS_EINPUT,
                       "option --sheet-solver: unknown sparse Cholesky '%s' (own, cholmod)", v);
    }
    if (strcmp(o, "--coupling-radius") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->coupling_radius = x;
        return check_range(o, v, x == 0.0 || (x >= 1.0 && x <= 4.0),
                           "0 (barycentric) or in [1, 4] sheet edge lengths", err);
    }
    if (strcmp(o, "--coupling-line") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->coupling_line = x;
        p->coupling_line_given = 1;
        return check_range(o, v, x == 0.0 || (x >= 1.0 && x <= 6.0),
                           "0 (the disc of --coupling-radius) or in [1, 6] sheet edge lengths",
                           err);
    }
    if (strcmp(o, "--coupling-across") == 0) {
        DS_TRY(parse_double(o, v, &x, err));
        p->coupling_across = x;
        return check_range(o, v, x == 0.0 || (x >= 1.0 && x <= 6.0),
                           "0 (the --coupling-radius) or in [1, 6] sheet spacings", err);
    }
    if (strcmp(o, "--contact-transfer") == 0) {
        if (strcmp(v, "smooth") == 0 || strcmp(v, "ring") == 0) {
            p->contact_ring = strcmp(v, "ring") == 0;
            return DS_OK;
        }
        return DS_FAIL(err, DS_EINPUT,
                       "option --contact-transfer: unknown transfer '%s' (smooth, ring)", v);
    }
    if (strcmp(o, "--coupling-basis") == 0) {
        if (strcmp(v, "quadratic") == 0 || strcmp(v, "linear") == 0) {
            p->coupling_linear = strcmp(v, "linear") == 0;
            return DS_OK;
        }
        return DS_FAIL(err, DS_EINPUT,
                       "option --coupling-basis: unknown basis '%s' (quadratic, linear)", v);
    }
    if (strcmp(o, "--scheme") == 0) {
        if (strcmp(v, "implicit") == 0 || strcmp(v, "explicit") == 0) {
            p->explicit_step = strcmp(v, "explicit") == 0;
            return DS_OK;
        }
        return DS_FAIL(err, DS_EINPUT, "option --scheme: unknown scheme '%s' (implicit, explicit)",
                       v);
    }
    if (strcmp(o, "--threads") == 0) {
        DS_TRY(parse_int(o, v, &p->threads, err));
        return check_range(o, v, p->threads >= 0 && p->threads <= THREADS_MAX,
                           "an integer in [0, 4096] (0 = OpenMP default)", err);
    }
    if (strcmp(o, "--checkpoint-every") == 0) {
        DS_TRY(parse_int(o, v, &p->checkpoint_every, err));
        return check_range(o, v, p->checkpoint_every >= 0, "an integer >= 0 (steps; 0 = never)",
                           err);
    }
    if (strcmp(o, "--steps") == 0) {
        if (p->command != CMD_BENCH)
            return DS_FAIL(err, DS_EINPUT, "option %s is only valid with 'bench'", o);
        DS_TRY(parse_int(o, v, &p->steps, err));
        return check_range(o, v, p->steps >= 1, "an integer >= 1", err);
    }
    *known = 0;
    return DS_OK;
}

static int set_value(ds_params *p, const char *o, const char *v, ds_err *err)
{
    int known = 0;
    DS_TRY(set_scene_value(p, o, v, &known, err));
    if (known)
        return DS_OK;
    DS_TRY(set_run_value(p, o, v, &known, err));
    if (known)
        return DS_OK;
    return DS_FAIL(err, DS_EINPUT, "unknown option '%s' (see dropsheet --help)", o);
}

/* ---- after parsing ---- */

static int check_readable(const char *opt, const char *path, ds_err *err)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return DS_FAIL(err, DS_EINPUT, "option %s: cannot open '%s': %s", opt, path,
                       strerror(errno));
    errno = 0;
    (void)fgetc(f);
    int bad = ferror(f);
    int e = errno;
    fclose(f);
    if (bad)
        return DS_FAIL(err, DS_EINPUT, "option %s: cannot read '%s': %s", opt, path,
                       strerror(e ? e : EIO));
    return DS_OK;
}

/* Mesh paths the user did not give: meshes/drop_<coarse|fine>.msh, a
 * sphere for the free drop, and for both levels the sheet graded toward the
 * contact line and at most 0.1 under the base, sheet_g2i (docs/model.md
 * section 8, "Graded sheets" and "The sheet under the base": the most
 * accurate per second of wall time); with the ring transfer the same with
 * the ring, sheet_r2 (coarse) or sheet_r2f (fine: at most 0.05 under the
 * base).  Their existence is the mesh reader's
 * check. */
static void fill_default_meshes(ds_params *p)
{
    const char *level = p->fine ? "fine" : "coarse";
    if (!p->drop_mesh[0]) {
        if (p->protocol == PROTO_FREE_DROP)
            snprintf(p->drop_mesh, sizeof p->drop_mesh, "meshes/sphere_2.msh");
        else
            snprintf(p->drop_mesh, sizeof p->drop_mesh, "meshes/drop_%s.msh", level);
    }
    if (!p->sheet_mesh[0] && p->sheet_disc)
        /* the disc sheets of make meshes (meshes/sheet_disc.geo), one per radius */
        snprintf(p->sheet_mesh, sizeof p->sheet_mesh, "meshes/sheet_disc_R%g.msh", p->sheet_radius);
    else if (!p->sheet_mesh[0] && p->contact_ring > 0)
        /* the ring's sheets: the line at 0.05, under the base at most 0.1 for
         * the coarse droplet and 0.05 for the fine one, so that the base's
         * transfer has the quadratic basis on both (QUAD_R1, coupling.c) */
        snprintf(p->sheet_mesh, sizeof p->sheet_mesh, "meshes/sheet_r2%s.msh", p->fine ? "f" : "");
    else if (!p->sheet_mesh[0])
        snprintf(p->sheet_mesh, sizeof p->sheet_mesh, "meshes/sheet_g2i.msh");
}

static int finish(ds_params *p, int have_protocol, ds_err *err)
{
    if (p->command == CMD_RUN && !have_protocol)
        return DS_FAIL(err, DS_EINPUT,
                       "run needs --protocol P (clamped, isotropic, uniaxial, rigid, tension, "
                       "free-drop)");
    if (!p->coupling_line_given && p->coupling_line < p->coupling_radius)
        p->coupling_line = p->coupling_radius; /* the disc: nothing longer along the line */
    if (p->coupling_line > 0 && p->coupling_line < p->coupling_radius)
        return DS_FAIL(err, DS_EINPUT,
                       "option --coupling-line: %g is shorter than --coupling-radius %g (the "
                       "contact-line support is long along the line)",
                       p->coupling_line, p->coupling_radius);
    /* the ring carries the sheet's kink under the line where it can: the
     * tension model (docs/model.md section 8, "A sheet that carries the
     * kink") */
    if (p->contact_ring < 0)
        p->contact_ring = p->protocol == PROTO_TENSION;
    if (p->contact_ring > 0 && p->command == CMD_RUN && p->protocol != PROTO_TENSION)
        return DS_FAIL(err, DS_EINPUT,
                       "option --contact-transfer ring: only with --protocol tension (the ring "
                       "moves sheet vertices in the plane, which a Skalak sheet would have to "
                       "remap; docs/model.md section 8)");
    if (p->sheet_radius_given && !p->sheet_disc)
        return DS_FAIL(err, DS_EINPUT,
                       "option --sheet-radius: only with --sheet-shape disc (the square sheet has "
                       "side 4)");
    if (p->drop_mesh[0])
        DS_TRY(check_readable("--drop-mesh", p->drop_mesh, err));
    if (p->sheet_mesh[0])
        DS_TRY(check_readable("--sheet-mesh", p->sheet_mesh, err));
    fill_default_meshes(p);
    return DS_OK;
}

/* ---- argv ---- */

static int parse_command(ds_params *p, const char *s, ds_err *err)
{
    if (strcmp(s, "run") == 0)
        p->command = CMD_RUN;
    else if (strcmp(s, "bench") == 0)
        p->command = CMD_BENCH;
    else if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0 || strcmp(s, "help") == 0)
        p->command = CMD_HELP;
    else if (strcmp(s, "--version") == 0)
        p->command = CMD_VERSION;
    else if (s[0] == '-')
        return DS_FAIL(err, DS_EINPUT, "unknown option '%s' before the command (run or bench)",
                       s);
    else
        return DS_FAIL(err, DS_EINPUT, "unknown command '%s' (run, bench, --help, --version)", s);
    return DS_OK;
}

/* Split "--name=value" into name (copied to buf) and value. */
static const char *split_inline(const char *arg, char *buf, size_t cap, const char **value)
{
    const char *eq = strchr(arg, '=');
    *value = NULL;
    if (!eq || (size_t)(eq - arg) >= cap)
        return arg;
    memcpy(buf, arg, (size_t)(eq - arg));
    buf[eq - arg] = '\0';
    *value = eq + 1;
    return buf;
}

int params_parse(ds_params *p, int argc, char **argv, ds_err *err)
{
    if (argc < 2)
        return DS_FAIL(err, DS_EINPUT, "missing command: run, bench, --help or --version");
    DS_TRY(parse_command(p, argv[1], err));
    if (p->command == CMD_HELP || p->command == CMD_VERSION) {
        if (argc > 2)
            return DS_FAIL(err, DS_EINPUT, "unexpected argument '%s' after %s", argv[2], argv[1]);
        return DS_OK;
    }
    int have_protocol = 0;
    for (int i = 2; i < argc; i++) {
        char name[64];
        const char *value = NULL;
        const char *o = split_inline(argv[i], name, sizeof name, &value);
        if (strncmp(o, "--", 2) != 0 && strcmp(o, "-h") != 0)
            return DS_FAIL(err, DS_EINPUT, "unexpected argument '%s' (options start with --)", o);
        if (is_flag(o)) {
            if (value)
                return DS_FAIL(err, DS_EINPUT, "option %s takes no value, got '%s'", o, value);
            if (strcmp(o, "--quiet") == 0) {
                p->quiet = 1;
                continue;
            }
            p->command = strcmp(o, "--version") == 0 ? CMD_VERSION : CMD_HELP;
            return DS_OK;
        }
        if (!value) {
            if (i + 1 >= argc || strncmp(argv[i + 1], "--", 2) == 0)
                return DS_FAIL(err, DS_EINPUT, "option %s: missing value", o);
            value = argv[++i];
        }
        DS_TRY(set_value(p, o, value, err));
        if (strcmp(o, "--protocol") == 0)
            have_protocol = 1;
    }
    return finish(p, have_protocol, err);
}
