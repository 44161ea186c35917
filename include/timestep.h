/* timestep.h -- the adaptive time step of the droplet scenes (docs/model.md
 * section 7, "Adaptive steps"); --dt fixes the step instead.
 *
 * The semi-implicit step is first order and, on the substrates, stable far
 * beyond the automatic step (results/rigid/dt_sweep.csv: 2 steps of 0.2
 * from the hemisphere to the 80 deg cap), so how long a step may be is a
 * question of what the run is for (--dt-control):
 *
 * end (default): only the resting state is asked for.  The step grows by
 * DT_GROW per step, limited so that no vertex moves by more than
 * DT_MOVE h_min along its normal in one step (the contact line along its
 * in-substrate normal; h_min the shortest edge: the mesh stays untangled
 * and the redistribution keeps up), by --dt-max, and halved after a step in
 * which the free energy rose (outside redistribution steps: the gradient
 * flow must descend) or the equilibrium residual grew by more than
 * DT_RES_JUMP in one step or the mesh was redistributed in two steps in a
 * row (held after one) (it is held where the residual grows slower, a
 * real slow passage: 1.01x per step on the coarse clamped scene at
 * t ~ 0.7 at any step size): on the elastic sheet
 * the staggered droplet and sheet steps turn into a steady motion above a
 * step of ~0.02 (coarse clamped, dt = 0.05: normal speeds 0.017 and a
 * residual 0.024 that held from t = 0.6 to 5, where the same flow at small
 * steps had come to rest at t = 1.1 with residual < 0.005).  The trajectory is not accurate, so relax_rate is
 * not reported (null).
 *
 * trajectory: the path matters (relax_rate, the rigid relaxation study).
 * The local error of Euler, dt^2/2 |q''|, is estimated on the two
 * quantities the relaxation is measured by, the mean contact angle theta
 * and the contact line's mean radius r, from their last three values
 * (divided differences on the uneven steps), per unit step and relative to
 * their rate plus a floor:
 *
 *   e_n = max_q (dt_n / 2) |q''| / (|q'| + floor_q),
 *
 * floor_r = 5e-3 R0/tau0 (the equilibrium test's speed, src/protocol.c)
 * and floor_theta = 5e-3 rad/tau0; the step is dt tol / e_n (first order),
 * within [dt/2, DT_GROW dt].  For a mode decaying at rate k, e = k dt / 2.
 * The shape velocities are no estimate: the semi-implicit velocity solves
 * (G + dt L) u = F, so it depends on dt, and a change of the step excites
 * stiff mesh-scale modes that dominate du/dt for a few steps (measured: a
 * doubled step showed |du/dt| 10x its smooth value).
 *
 * In both, a step that fails (an inverted triangle, the sheet's Newton) is
 * rolled back and retried at a quarter of its size, up to DT_RETRIES times. */
#ifndef DS_TIMESTEP_H
#define DS_TIMESTEP_H

#define DT_FLOOR_R 5e-3     /* R0/tau0 */
#define DT_FLOOR_THETA 5e-3 /* rad/tau0 */
#define DT_GROW 1.5         /* largest growth per step */
#define DT_MOVE 0.5         /* end: largest normal motion per step, in h_min */
#define DT_RES_JUMP 1.3     /* end: residual growth per step that halves the step */
#define DT_RETRIES 6        /* retries of one failed step, each at a quarter */

enum { DT_CONTROL_END = 0, DT_CONTROL_TRAJECTORY = 1 };

/* What the run loop knows of an accepted step. */
typedef struct dt_step {
    double t, dt;         /* end time and size of the step */
    double theta_deg, r;  /* mean contact angle and line radius at t */
    double v_shape;       /* largest normal vertex / line speed of the step */
    double h_min;         /* shortest droplet edge at t */
    double de;            /* change of the free energy (NAN: a redistribution step) */
    double residual;      /* equilibrium residual at the step's start (include/equilibrium.h) */
    int remeshed;         /* the step redistributed the mesh */
} dt_step;

typedef struct dt_control {
    double dt;            /* the next step (0: not started) */
    double err;           /* e_n of the last estimate (0: none yet) */
    double dt_lo, dt_hi;  /* smallest and largest accepted step */
    int retries;          /* failed steps retried smaller, over the run */
    int estimates;        /* accepted steps with an error estimate */
    double res_prev;      /* end: the residual of the step before */
    int remeshed_prev;    /* end: the step before redistributed the mesh */
    double finish;        /* cap of the equilibrium finish (src/protocol.c; 0: none) */
    int nhist;            /* valid entries of the history (<= 3) */
    double th[3], qt[3][2]; /* t, (theta in rad, r) of the last accepted states */
} dt_control;

/* The step after the accepted step st (mode DT_CONTROL_*); dt_auto: the
 * automatic fixed step (the first step and, for end, the floor; a quarter of it for trajectory); cap:
 * the largest step allowed now. */
void dt_control_accepted(dt_control *c, int mode, const dt_step *st, double dt_auto, double tol,
                         double cap);

#endif
