/* main.c -- the command line of bin/dropsheet (SPEC section 7) and nothing
 * else: parse, set the thread counts, dispatch, map the status to the exit
 * code (0 success, 2 invalid input, 3 numerical failure). */
#include <omp.h>
#include <stdio.h>
#include <string.h>

#include "bench_lu.h"
#include "checkpoint.h"
#include "common.h"
#include "params.h"
#include "protocol.h"
#include "provenance.h"
#include "sparse_chol.h"

#define DS_VERSION DS_RELEASE

/* OpenBLAS's own thread pool (its header is not needed for one call). */
void openblas_set_num_threads(int);

static void print_help(FILE *fp)
{
    ds_params d;
    params_defaults(&d);
    fprintf(fp,
        "dropsheet " DS_VERSION " -- a viscous droplet on a thin elastic sheet (boundary elements)\n"
        "\n"
        "usage:\n"
        "  dropsheet run --protocol P [--theta-eq DEG] [--thickness D] [--strain E]\n"
        "                [--lateral clamped|controlled|free] [--tension T] [--mode L --amplitude A]\n"
        "                [--mesh coarse|fine] [--drop-mesh FILE] [--sheet-mesh FILE]\n"
        "                [--dt DT] [--t-end T] [--t-relax T] [--strain-rate R]\n"
        "                [--scheme implicit|explicit] [--coupling-radius R] [--coupling-line L]\n"
        "                [--coupling-across A] [--coupling-basis quadratic|linear]\n"
        "                [--contact-transfer smooth|ring]\n"
        "                [--sheet implicit|static] [--sheet-solver own|cholmod]\n"
        "                [--factor reuse|fresh] [--lu auto|mixed|double|dgetrf]\n"
        "                [--grips clamped|sliding] [--out DIR] [--threads N] [--quiet]\n"
        "                [--checkpoint-every N] [--model 3d|axisym|auto]\n"
        "                [--sheet-shape square|disc] [--sheet-radius R]\n"
        "  dropsheet run --resume DIR [--threads N] [--quiet]\n"
        "  dropsheet bench --mesh coarse|fine --steps N [--protocol P] [--threads N]\n"
        "                  [--model 3d|axisym|auto]\n"
        "  dropsheet bench-lu --n N [--threads T] [--matrix random|enhanced] [--mesh M] [--reps R]\n"
        "  dropsheet --help | --version\n"
        "\n"
        "Lengths in units of the contact radius R0, times in units of tau0 (see docs/model.md).\n"
        "Options take a value as the next argument or as --option=value.\n"
        "\n"
        "scene:\n"
        "  --protocol P     clamped | isotropic | uniaxial | rigid | tension | free-drop\n"
        "                   (required for run; bench default %s)\n"
        "  --theta-eq DEG   Young angle, 10..170 degrees (default %g)\n"
        "  --thickness D    sheet thickness, > 0 (default %g; paper 0.01..0.045)\n"
        "  --strain E       final strain of isotropic/uniaxial, 0 <= E < 1 (default %g)\n"
        "  --lateral BC     y-edges of uniaxial: clamped | controlled | free (default %s)\n"
        "  --grips G        x-edges of uniaxial in y: clamped (held) | sliding (free in y,\n"
        "                   one vertex per edge held; default clamped)\n"
        "  --tension T      sheet tension of protocol tension, > 0 (default %g)\n"
        "  --mode L         free-drop spherical-harmonic degree, integer 2..10 (default %d)\n"
        "  --amplitude A    free-drop relative amplitude, |A| < 0.5 (default %g)\n"
        "  --mesh M         coarse | fine (default coarse)\n"
        "  --drop-mesh F    droplet mesh, gmsh ASCII (default meshes/drop_<M>.msh;\n"
        "                   free-drop meshes/sphere_2.msh)\n"
        "  --sheet-mesh F   sheet mesh, gmsh ASCII (default meshes/sheet_g2i.msh, graded\n"
        "                   toward the contact line, for both --mesh levels)\n"
        "  --sheet-shape S  square (side 4, default) or disc (clamped or stretched at\n"
        "                   r = R; 3D default mesh meshes/sheet_disc_R<R>.msh)\n"
        "  --sheet-radius R disc radius, 1.5..50 (default 2; only with --sheet-shape disc)\n"
        "  --model M        auto (default): the axisymmetric model where the scene is\n"
        "                   axisymmetric and the question an equilibrium it answers\n"
        "                   (rigid, tension; clamped or isotropic on a disc), else 3d;\n"
        "                   3d; axisym (exit status 2 on a scene it cannot answer).\n"
        "                   summary.json records model and model_reason (docs/axisym.md)\n"
        "\n"
        "time integration:\n"
        "  --dt DT          fixed time step, >= 0; 0 = adaptive (default %g; the free\n"
        "                   drop keeps the fixed stable step of explicit Heun)\n"
        "  --dt-control C   adaptive step for: end (the resting state only; the step\n"
        "                   grows as the shape settles, no relax_rate; default) or\n"
        "                   trajectory (error-controlled path, relax_rate reported)\n"
        "  --dt-tol E       trajectory: local error per step relative to the rate of\n"
        "                   the contact angle and line radius, in (0, 1] (default %g)\n"
        "  --dt-max T       adaptive step: largest step, > 0 (default %g)\n"
        "  --t-end T        end time cap, > 0; the run stops earlier at equilibrium\n"
        "                   (default %g: until equilibrium, stretching included)\n"
        "  --scheme S       implicit (semi-implicit capillary step, default) or explicit\n"
        "  --factor F       reuse (an earlier LU preconditions GMRES to backward error\n"
        "                   1e-12 on the current matrix; refactored when that no longer\n"
        "                   pays, default) or fresh (a new LU every solve)\n"
        "  --lu L           auto (the fastest of the three below on this machine at the\n"
        "                   system's order, measured once and kept in\n"
        "                   ~/.cache/dropsheet/lu_plan.txt), mixed (single-precision LU\n"
        "                   refined in double to the same backward error, the double LU\n"
        "                   where that fails), double (the own LU in double precision)\n"
        "                   or dgetrf (LAPACKE dgetrf) (default %s)\n"
        "  --sheet S        implicit (Euler step of the sheet friction, default) or\n"
        "                   static (relaxed to equilibrium every step)\n"
        "  --sheet-solver C  sparse Cholesky of the sheet's Newton matrix: own (block,\n"
        "                   nested dissection) or cholmod (SuiteSparse, supernodal)\n"
        "                   (default %s)\n"
        "  --coupling-radius R  droplet-sheet transfer radius in local spacings\n"
        "                   (default %g; 0: barycentric in the sheet triangle)\n"
        "  --coupling-line L  reach of the contact-line vertices' transfer along the\n"
        "                   line, in local spacings, >= R (default %g or R if longer;\n"
        "                   0: the disc)\n"
        "  --coupling-across A  width of the contact-line vertices' transfer across the\n"
        "                   line, in sheet spacings (default R; 2.5 removes the lens's\n"
        "                   pinned band at some cost in h_l, docs/model.md section 8)\n"
        "  --coupling-basis B  MLS basis of the base's transfer: quadratic (default;\n"
        "                   under the base, where the sheet is finer than the disc)\n"
        "                   or linear (everywhere, as before December 2026)\n"
        "  --contact-transfer X  smooth (the MLS transfer above; the default of the\n"
        "                   Skalak protocols) or ring (--protocol tension only, its\n"
        "                   default): the sheet mesh's ring of edges follows the\n"
        "                   contact line and carries the kink (default sheets\n"
        "                   meshes/sheet_r2.msh, --mesh fine sheet_r2f.msh;\n"
        "                   docs/model.md section 8)\n"
        "  --t-relax T      relaxation before stretching, >= 0 (default %g)\n"
        "  --strain-rate R  de/dt while stretching, > 0 (default %g)\n"
        "\n"
        "output and execution:\n"
        "  --out DIR        output directory, created if needed (default %s)\n"
        "                   summary.json, series.csv, drop_NNNN.vtu, sheet_NNNN.vtu\n"
        "  --threads N      OpenMP and OpenBLAS threads, 0..4096; 0 = library default\n"
        "                   (default %d)\n"
        "  --quiet          no progress line; only errors on stderr\n"
        "  --checkpoint-every N  write DIR/checkpoint.bin every N steps (atomic; 0 never)\n"
        "  --resume DIR     continue the run in DIR from its checkpoint (same code version\n"
        "                   and inputs; other options given must agree with it)\n"
        "  --steps N        bench only: number of time steps, >= 1 (default %d)\n"
        "  --help, --version\n"
        "\n"
        "bench also accepts the scene and time options of run and prints one JSON object\n"
        "on stdout (per-step timings; dgetrf, own LU and mixed solve of the step's own\n"
        "matrix and dgemm at its order, timed in the same process).\n"
        "exit status: 0 success, 2 invalid input, 3 numerical failure.\n",
        params_protocol_name(d.protocol), d.theta_eq_deg, d.thickness, d.strain,
        params_lateral_name(d.lateral), d.tension, d.mode_l, d.amplitude, d.dt, d.dt_tol, d.dt_max, d.t_end,
        lu_mode_name(d.lu_mode), sparse_chol_method_name(d.sheet_solver),
        d.coupling_radius, d.coupling_line, d.t_relax,
        d.strain_rate, d.out_dir, d.threads, d.steps);
}

/* The message as one line, whatever a callee put into it. */
static void print_error(const ds_err *err)
{
    char line[DS_ERRLEN];
    snprintf(line, sizeof line, "%s", err->msg[0] ? err->msg : "unknown error");
    for (char *c = line; *c; c++)
        if (*c == '\n' || *c == '\r')
            *c = ' ';
    fprintf(stderr, "dropsheet: error: %s\n", line);
}

static int exit_status(int rc)
{
    if (rc == DS_OK)
        return 0;
    return rc == DS_EINPUT ? 2 : 3;
}

static void set_threads(int n)
{
    if (n <= 0)
        return;
    omp_set_num_threads(n);
    openblas_set_num_threads(n);
}

/* Help and version go to stdout; a failing stdout is an error, not silence. */
static int print_info(int command, ds_err *err)
{
    if (command == CMD_HELP)
        print_help(stdout);
    else
        printf("dropsheet %s\n", DS_VERSION);
    if (fflush(stdout) != 0 || ferror(stdout))
        return DS_FAIL(err, DS_EIO, "cannot write to standard output");
    return DS_OK;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "bench-lu") == 0)
        return bench_lu_main(argc, argv);
    ds_params p;
    ds_err err;
    memset(&err, 0, sizeof err);
    params_defaults(&p);
    int nargc, resume;
    char **nargv;
    int rc = checkpoint_args(argc, argv, &nargc, &nargv, &resume, &err);
    if (rc == DS_OK)
        rc = params_parse(&p, nargc, nargv, &err);
    p.resume = resume;
    if (rc == DS_OK) {
        if (p.command == CMD_HELP || p.command == CMD_VERSION) {
            rc = print_info(p.command, &err);
        } else {
            set_threads(p.threads);
            rc = p.command == CMD_BENCH ? protocol_bench(&p, &err) : protocol_run(&p, &err);
        }
    }
    if (rc != DS_OK)
        print_error(&err);
    checkpoint_args_free(argc, argv, nargv);
    return exit_status(rc);
}
