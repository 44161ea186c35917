/* model.h -- which model answers a run's question (--model 3d|axisym|auto;
 * SPEC section 7, issue 21): the axisymmetric model where the scene is
 * axisymmetric and what is asked is something it has been built to answer,
 * the 3D model otherwise.  Depends on the parameters only. */
#ifndef DS_MODEL_H
#define DS_MODEL_H

#include "params.h"

typedef struct model_choice {
    int axisym;          /* 1: the axisymmetric model runs */
    char reason[200];    /* summary.json "model_reason" */
} model_choice;

/* Decide for p.  --model axisym on a scene it cannot answer is DS_EINPUT
 * with one line saying why; auto never fails. */
int model_choose(const ds_params *p, model_choice *mc, ds_err *err);

#endif
