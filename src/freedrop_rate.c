/* freedrop_rate.c -- the decay rate of a free-drop mode as the linear
 * response of the discrete dynamics (include/freedrop_rate.h). */
#include "freedrop_rate.h"

#include <stdlib.h>
#include <string.h>

int freedrop_linear_rate(droplet_sim *s, const double *x_base, int l, double *rate,
                         ds_err *err)
{
    int n = 3 * s->drop.nv;
    double *xp = malloc(sizeof(double) * (size_t)n), *u0 = malloc(sizeof(double) * (size_t)n);
    if (!xp || !u0) {
        free(xp);
        free(u0);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    memcpy(xp, s->x, sizeof(double) * (size_t)n);
    memcpy(s->x, x_base, sizeof(double) * (size_t)n);
    int rc = droplet_sim_velocities(s, 0.0, err);
    memcpy(u0, s->u, sizeof(double) * (size_t)n);
    memcpy(s->x, xp, sizeof(double) * (size_t)n);
    if (rc == DS_OK)
        rc = droplet_sim_velocities(s, 0.0, err);
    if (rc == DS_OK) {
        double a0 = freedrop_amplitude(&s->drop, xp, l);
        double eps = 1e-4 / (s->max_speed > 0 ? s->max_speed : 1.0);
        for (int k = 0; k < n; k++)
            s->work[k] = xp[k] + eps * (s->u[k] - u0[k]);
        double a1 = freedrop_amplitude(&s->drop, s->work, l);
        *rate = -(a1 - a0) / eps / a0;
    }
    free(xp);
    free(u0);
    return rc;
}
