/* params_json.h -- the parameters of a run written into a JSON object
 * (summary.json, checkpoints, bench output): the bridge between params.h
 * and output.h, so that neither includes the other. */
#ifndef DS_PARAMS_JSON_H
#define DS_PARAMS_JSON_H

#include "output.h"
#include "params.h"

/* "key": every field of p (command line and physical constants, and the
 * derived moduli kS, kA, kb), as a nested object. */
void out_json_inputs(out_json *j, const ds_params *p, const char *key);

#endif
