/* axisym_run.h -- `dropsheet run` and `bench` with the axisymmetric model
 * (docs/axisym.md): the scene from the parameters, the equilibrium, and the
 * outputs of the 3D runs with the same key names (summary.json,
 * stress_profile.csv) plus the meridians (profile.csv). */
#ifndef DS_AXISYM_RUN_H
#define DS_AXISYM_RUN_H

#include "axisym.h"
#include "model.h"
#include "params.h"

/* The axisymmetric scene of p (rigid, tension or a Skalak disc). */
void axisym_scene_from_params(const ds_params *p, ax_scene *sc);

/* Solve, write summary.json, profile.csv, stress_profile.csv into
 * p->out_dir; DS_ENUMERIC (after writing the summary) if Newton fails. */
int axisym_run(const ds_params *p, const model_choice *mc, ds_err *err);

/* Solve p->steps times, print one JSON object (time to equilibrium). */
int axisym_bench(const ds_params *p, const model_choice *mc, ds_err *err);

#endif
