/* freedrop_rate.h -- the free drop's decay rate from the dynamics itself
 * (src/freedrop_rate.c): above the time step, so that the validation
 * scene's geometry (freedrop.h) does not reach up into step.h. */
#ifndef DS_FREEDROP_RATE_H
#define DS_FREEDROP_RATE_H

#include "freedrop.h"
#include "step.h"

/* The decay rate of mode l as the discrete dynamics' linear response: the
 * velocity of the perturbed drop minus that of the unperturbed mesh (which
 * moves a little by itself: its discrete equilibrium is not exactly the
 * sphere), projected on the mode, s = -(da/dt)/a.  Two solves, no time
 * stepping error.  x_base: the unperturbed positions. */
int freedrop_linear_rate(droplet_sim *s, const double *x_base, int l, double *rate,
                         ds_err *err);

#endif
