/* bench_models.c -- the same scene to equilibrium in both models, timed in
 * one process (issue 21's goals: the axisymmetric equilibrium against the 3D
 * run of the same scene; timings are ratios in one process on a shared
 * machine, never absolute numbers across runs).
 *
 *   bench_models OUT_PREFIX run-arguments...   (without --model and --out)
 *
 * Runs `dropsheet run ARGS --model 3d --out OUT_PREFIX_3d` and then with
 * --model axisym into OUT_PREFIX_axisym, through protocol_run, and prints one
 * JSON object: the wall time of each and their ratio (read the metrics from
 * the two summary.json files). */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "params.h"
#include "protocol.h"

#define MAXARG 96

static int run_model(const char *model, const char *out, int argc, char **argv, double *wall)
{
    char *v[MAXARG];
    int n = 0;
    v[n++] = "dropsheet";
    v[n++] = "run";
    for (int i = 0; i < argc && n < MAXARG - 6; i++)
        v[n++] = argv[i];
    v[n++] = "--model";
    v[n++] = (char *)model;
    v[n++] = "--out";
    v[n++] = (char *)out;
    v[n++] = "--quiet";
    ds_params p;
    ds_err err = {0};
    params_defaults(&p);
    int rc = params_parse(&p, n, v, &err);
    double w0 = omp_get_wtime();
    if (rc == DS_OK)
        rc = protocol_run(&p, &err);
    *wall = omp_get_wtime() - w0;
    if (rc != DS_OK)
        fprintf(stderr, "bench_models: --model %s: %s\n", model, err.msg);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench_models OUT_PREFIX run-arguments...\n");
        return 2;
    }
    char out3[1024], outa[1024];
    snprintf(out3, sizeof out3, "%s_3d", argv[1]);
    snprintf(outa, sizeof outa, "%s_axisym", argv[1]);
    double w3 = 0.0, wa = 0.0;
    int r3 = run_model("3d", out3, argc - 2, argv + 2, &w3);
    int ra = run_model("axisym", outa, argc - 2, argv + 2, &wa);
    printf("{\"wall_3d_s\": %.6g, \"wall_axisym_s\": %.6g, \"ratio\": %.6g, \"status_3d\": %d, "
           "\"status_axisym\": %d, \"out_3d\": \"%s\", \"out_axisym\": \"%s\"}\n",
           w3, wa, wa > 0 ? w3 / wa : 0.0, r3, ra, out3, outa);
    return r3 || ra ? 3 : 0;
}
