/* timestep.c -- the adaptive step's error estimate and update
 * (include/timestep.h). */
#include "timestep.h"

#include <math.h>

#include "common.h"

/* trajectory: e_n from the last three (t, theta, r), NAN until there are three */
static double trajectory_error(dt_control *c, const dt_step *st)
{
    if (st->remeshed) /* the line's vertices moved along it: restart */
        c->nhist = 0;
    if (c->nhist == 3) {
        for (int k = 0; k < 2; k++) {
            c->th[k] = c->th[k + 1];
            c->qt[k][0] = c->qt[k + 1][0];
            c->qt[k][1] = c->qt[k + 1][1];
        }
        c->nhist = 2;
    }
    c->th[c->nhist] = st->t;
    c->qt[c->nhist][0] = st->theta_deg * M_PI / 180.0;
    c->qt[c->nhist][1] = st->r;
    c->nhist++;
    if (c->nhist < 3)
        return NAN;
    double h1 = c->th[1] - c->th[0], h2 = c->th[2] - c->th[1];
    const double floor_q[2] = {DT_FLOOR_THETA, DT_FLOOR_R};
    double e = 0;
    for (int q = 0; q < 2; q++) {
        double d1 = (c->qt[1][q] - c->qt[0][q]) / h1, d2 = (c->qt[2][q] - c->qt[1][q]) / h2;
        double q2 = 2 * (d2 - d1) / (h1 + h2);
        e = fmax(e, 0.5 * st->dt * fabs(q2) / (fabs(d2) + floor_q[q]));
    }
    return e;
}

void dt_control_accepted(dt_control *c, int mode, const dt_step *st, double dt_auto, double tol,
                         double cap)
{
    double dt = st->dt;
    int first = c->dt_hi == 0;
    c->dt_lo = first ? dt : fmin(c->dt_lo, dt);
    c->dt_hi = first ? dt : fmax(c->dt_hi, dt);
    double next;
    if (mode == DT_CONTROL_TRAJECTORY) {
        double e = trajectory_error(c, st);
        next = dt;
        if (isfinite(e)) {
            c->err = e;
            c->estimates++;
            double f = e > 0 ? 0.9 * tol / e : DT_GROW;
            next = dt * fmin(DT_GROW, fmax(0.5, f));
        }
    } else {
        next = DT_GROW * dt;
        if (st->v_shape > 0)
            next = fmin(next, DT_MOVE * st->h_min / st->v_shape);
        /* the flow descends; a rise beyond rounding means the step overshot */
        /* a residual that grows fast is the staggered scheme's instability
         * (above 1.6x per step at dt = 0.05 on the sheet), one that grows
         * slowly a real slow passage (1.01x per step): hold the step then */
        int rising = c->res_prev > 0 && st->residual > c->res_prev;
        if ((isfinite(st->de) && st->de > 0) || (rising && st->residual > DT_RES_JUMP * c->res_prev))
            next = fmin(next, 0.5 * dt);
        else if (rising)
            next = fmin(next, dt);
        /* a redistribution in every step is a step too long for the mesh
         * (rigid 150 deg at dt = 0.05: every step, and no state left that
         * the residual test reads); two in a row halve the step, one holds it */
        if (st->remeshed && c->remeshed_prev)
            next = fmin(next, 0.5 * dt);
        else if (st->remeshed)
            next = fmin(next, dt);
        c->remeshed_prev = st->remeshed;
        c->res_prev = st->residual;
    }
    /* the floor: the automatic fixed step of the code before the adaptive
     * step (a quarter of it for the trajectory): at rigid 150 deg, where the
     * mesh is redistributed in every step, halving below it put the step at
     * dt_auto / 4 by t = 0.1, where the mesh's cycle of redistributions no
     * longer averages out of the speed window */
    double lo = mode == DT_CONTROL_TRAJECTORY ? 0.25 * dt_auto : dt_auto;
    c->dt = fmin(fmax(next, lo), cap);
}
