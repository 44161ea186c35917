/* sheet_step.h -- the sheet's part of a droplet step (src/sheet_step.c;
 * docs/model.md section 8).  Internal to the time integration: called by
 * droplet_sim_init (src/step.c) and droplet_sim_step (src/integrator.c). */
#ifndef DS_SHEET_STEP_H
#define DS_SHEET_STEP_H

#include "step.h"

/* The sheet of the run (s->p), its contact with the base (flat at the
 * start: the base is already on it) and the force buffers. */
int droplet_sim_sheet_init(droplet_sim *s, ds_err *err);

/* The sheet under the droplet after the droplet moved: hand the forces of
 * the wetted interface to the sheet, advance the sheet over [t, t + dt]
 * (backward Euler with sub-steps, or static), put the base back on it. */
int droplet_sim_sheet_step(droplet_sim *s, ds_err *err);

/* --contact-transfer ring: the sheet's ring onto the droplet's contact
 * line, the band with it (also after a resume: the ring is a function of
 * the droplet's line). */
int sheet_ring_move(droplet_sim *s, ds_err *err);

#endif
