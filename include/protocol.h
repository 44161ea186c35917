/* protocol.h -- the scenes of SPEC section 5 driven to equilibrium, and the
 * per-step benchmark of SPEC section 7. */
#ifndef DS_PROTOCOL_H
#define DS_PROTOCOL_H

#include "params.h"

/* `dropsheet run`: run the protocol, write summary.json, series.csv and VTU
 * shapes into p->out_dir.  Returns DS_OK, DS_EINPUT or DS_ENUMERIC. */
int protocol_run(const ds_params *p, ds_err *err);

/* `dropsheet bench`: time p->steps steps, print one JSON object on stdout. */
int protocol_bench(const ds_params *p, ds_err *err);

#endif
