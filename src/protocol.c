/* protocol.c -- the scenes of SPEC section 5 driven to equilibrium, their
 * outputs (SPEC section 7) and the per-step benchmark. */
#include "protocol.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "vec3.h"

#include "axisym_run.h"
#include "checkpoint.h"
#include "droplet.h"
#include "freedrop_rate.h"
#include "model.h"
#include "output.h"
#include "progress.h"
#include "scene.h"
#include "sheet.h"
#include "step.h"
#include "timestep.h"

/* Equilibrium (SPEC section 4; docs/model.md "Equilibrium test"), after the
 * protocol's stretching has finished, over the last EQ_WINDOW of the run:
 *  - the free energy: net change below EQ_DENERGY relative per tau0;
 *  - the shape: the cap's normal speed (area-weighted rms over its vertices),
 *    averaged over the window, below EQ_SPEED (R0 per tau0);
 *  - the contact line: its mean radius and (on the sheet) its centroid moved
 *    by less than EQ_SPEED * EQ_WINDOW.  On the rigid plane a translation
 *    of the whole droplet is a neutral mode (no force resists it, like the
 *    rigid motions of the free drop): the coarse 150 deg droplet keeps
 *    drifting at 0.0052 R0/tau0 with its shape settled, a discretisation
 *    drift that series.csv shows (line_cx, line_cy) and the test ignores.
 * Why over a window and not the last step: at large angles the BEM's
 * parasitic tangential current (vertex speeds 0.15 at 135 deg, coarse)
 * degrades the triangles next to the line within ~8 steps, the tangential
 * redistribution restores them and raises the discrete energy by ~9e-5,
 * and the flow relaxes that again: a limit cycle of the mesh, not of the
 * shape (mean contact angle still to 1e-3 deg).  Step by step it shows as
 * energy rates of 4e-4 and line speeds of 0.006 going up and down; over a
 * window of several cycles it cancels, while a real motion of speed v moves
 * the line or the cap by v * EQ_WINDOW and stays visible.  Tangential speeds
 * are not tested (they change no shape); the largest vertex normal speed is
 * not either: next to the line above 120 deg the discrete normal is a few
 * degrees off the surface and the tangential current leaks ~4 % of itself
 * into it (0.0067 at 135 deg); it stays in series.csv.
 * Why the test must hold for EQ_HOLD: a flow can pass close to a saddle
 * and slow down there before leaving it along its unstable direction.  The
 * fine Neumann lens (T = 2, --mesh fine) met the window test at t = 0.51
 * (rms normal speed 0.003) while its largest normal speed had already
 * turned and was growing at ~17 per tau0; a contact-line event followed at
 * t ~ 0.7 and the run settled at t = 1.15 in a state 7.8e-4 lower in
 * energy, with theta_u 0.6 deg closer to the exact lens.  Holding the test
 * for 0.2 tau0 -- two windows, several e-folds of such an escape -- lets it
 * see the escape; a true equilibrium costs 0.2 tau0 more. */
#define EQ_SPEED 5e-3
#define EQ_DENERGY 1e-4
#define EQ_WINDOW 0.1
#define EQ_HOLD 0.2
/* Residual of the certified test (include/equilibrium.h: the cap's relative
 * to the pressure, the line's in gamma).  It does not go to zero at rest on
 * a mesh: the BEM's steady tangential currents leave a floor, which the
 * semi-implicit term dt L u raises with the step (rigid 75 deg, coarse:
 * cap 2e-4 at dt 0.002, 9e-4 at dt 0.05, i.e. 1e-4 .. 5e-4 of p; 135 deg:
 * 1.2e-3 of p, line 1.6e-3).  2e-3 is above the coarse floors and well
 * inside the coarse mesh's accuracy: a line residual g is an angle error
 * g / sin(theta), 0.11 deg at 90 deg, 0.16 deg at 135, against the +-2 deg
 * of tests/rigid_caps.sh; a cap residual a curvature error of 2e-3. */
#define EQ_RESIDUAL 2e-3
/* how long the finish may run after the speed window first held */
#define EQ_FINISH 0.5
#define N_FRAMES 10   /* VTU frames over the first FRAME_SPAN (or t_end), besides the final one */
#define FRAME_SPAN 5.0

/* observable: P_l amplitude (free drop) or mean contact angle in degrees */
static const char *series_cols[] = {"t",  "energy",     "volume",          "max_speed",
                                    "pressure", "dt", "observable", "max_normal_speed",
                                    "rms_normal_speed", "line_speed", "line_radius",
                                    "line_cx", "line_cy", "equilibrium_residual",
                                    "redistributed"};
enum { NSERIES = 15, COL_T = 0, COL_E = 1, COL_DT = 5, COL_RMS = 8, COL_LR = 10, COL_RES = 13,
       COL_REDIST = 14 };

/* The sheet with its Cauchy stress (cell data) and vertical displacement
 * (point data); name "sheet_NNNN.vtu". */
static int write_sheet_frame(const droplet_sim *s, const char *dir, const char *name, ds_err *err)
{
    const sheet_sim *sh = s->sheet;
    double *T = malloc(sizeof(double) * (9 * (size_t)sh->nt + (size_t)sh->nv));
    if (!T)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory writing %s", name);
    double *dz = T + 9 * (size_t)sh->nt;
    sheet_stress(sh, sh->x, T);
    sheet_vertical_displacement(sh, sh->x, dz);
    vtu_field f[2] = {{"stress", VTU_CELL, 9, T}, {"vertical_displacement", VTU_POINT, 1, dz}};
    int rc = vtu_write(dir, name, sh->nv, sh->x, sh->nt, sh->m.tri, 2, f, err);
    free(T);
    return rc;
}

static int write_drop_frame(const droplet_sim *s, const char *dir, const char *name, ds_err *err)
{
    const mesh *m = &s->drop;
    double *tag = malloc(sizeof(double) * (size_t)(m->nt + m->nv));
    if (!tag)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory writing %s", name);
    double *cls = tag + m->nt;
    for (int t = 0; t < m->nt; t++)
        tag[t] = m->tri_tag[t];
    for (int i = 0; i < m->nv; i++)
        cls[i] = m->vclass[i];
    vtu_field f[3] = {{"velocity", VTU_POINT, 3, s->u},
                      {"vertex_class", VTU_POINT, 1, cls},
                      {"surface_tag", VTU_CELL, 1, tag}};
    int rc = vtu_write(dir, name, m->nv, s->x, m->nt, m->tri, 3, f, err);
    free(tag);
    return rc;
}

static int write_frames(const droplet_sim *s, const char *dir, int frame, ds_err *err)
{
    char name[64];
    out_frame_name(name, sizeof name, "drop", frame);
    DS_TRY(write_drop_frame(s, dir, name, err));
    if (!s->sheet)
        return DS_OK;
    out_frame_name(name, sizeof name, "sheet", frame);
    return write_sheet_frame(s, dir, name, err);
}

/* ParaView collection PREFIX.pvd of the frames PREFIX_NNNN.vtu written so
 * far (nframes numbers; those not on disk, e.g. a failed write, are left
 * out) and PREFIX_final.vtu, each with its time.  The times follow the run
 * loop's rule: frame 0 at t = 0, frame k at the first step with t >= k
 * frame_dt; the series holds the t of every step, also after a resume. */
static int write_collection(const char *dir, const char *prefix, const csv_table *series,
                            double frame_dt, int nframes, double t_final, ds_err *err)
{
    int cap = nframes + 1;
    double *times = malloc(sizeof(double) * (size_t)cap);
    char *names = malloc(64 * (size_t)cap);
    const char **files = malloc(sizeof(char *) * (size_t)cap);
    if (!times || !names || !files) {
        free(times), free(names), free(files);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory writing %s.pvd", prefix);
    }
    int n = 0;
    size_t row = 0;
    double next = frame_dt, t_last = -INFINITY;
    for (int k = 0; k <= nframes; k++) {
        double t = 0.0;
        if (k == nframes) { /* the final shape, if later than the last frame */
            snprintf(names + 64 * n, 64, "%s_final.vtu", prefix);
            t = t_final;
            if (!(t > t_last))
                break;
        } else {
            if (k > 0) {
                while (row < series->nrow && csv_table_get(series, row, COL_T) < next)
                    row++;
                if (row == series->nrow)
                    continue; /* not reached: only the final shape is left */
                t = csv_table_get(series, row++, COL_T);
                next += frame_dt;
            }
            out_frame_name(names + 64 * n, 64, prefix, k);
        }
        char path[4200];
        snprintf(path, sizeof path, "%s/%s", dir, names + 64 * n);
        if (access(path, F_OK) == 0) {
            files[n] = names + 64 * n;
            times[n++] = t_last = t;
        }
    }
    char name[80];
    snprintf(name, sizeof name, "%s.pvd", prefix);
    int rc = out_pvd_write(dir, name, n, times, files, err);
    free(times), free(names), free(files);
    return rc;
}

/* The observable that the series follows: the P_l amplitude for the free
 * drop, the mean contact angle for a droplet on a substrate. */
static double observable(droplet_sim *s)
{
    if (s->substrate == SUBSTRATE_NONE)
        return freedrop_amplitude(&s->drop, s->x, s->p->mode_l);
    return scene_mean_contact_angle(s);
}

static int load_droplet(const ds_params *p, int substrate, droplet_sim *s, ds_err *err)
{
    mesh m;
    DS_TRY(mesh_read_msh(p->drop_mesh, MESH_DROPLET, &m, err));
    if (substrate != SUBSTRATE_NONE && m.ncl == 0) {
        mesh_free(&m);
        return DS_FAIL(err, DS_EINPUT, "%s: protocol %s needs a droplet mesh with a cap (tag 1) "
                                       "and a base (tag 2)", p->drop_mesh,
                       params_protocol_name(p->protocol));
    }
    int rc = droplet_sim_init(s, p, &m, substrate, err);
    if (rc != DS_OK) {
        mesh_free(&m);
        return rc;
    }
    s->implicit = !p->explicit_step;
    if (substrate == SUBSTRATE_NONE) {
        /* the decay rate is the result: integrate it to second order */
        s->implicit = 0;
        s->heun = 1;
        freedrop_perturb(&s->drop, s->x, p->mode_l, p->amplitude, 1.0);
        s->V0 = mesh_volume(&s->drop, s->x);
    }
    return DS_OK;
}

/* Shape speeds of the last step's velocities s->u (solved at the positions
 * before it, where s->nu_cl was computed) for the equilibrium test: the
 * area-weighted rms normal speed of the cap vertices and the largest speed
 * of the contact line along its in-plane normal.  w: 4 nv doubles. */
static void shape_speeds(const droplet_sim *s, double *w, double *rms_normal, double *line)
{
    const mesh *m = &s->drop;
    double *nrm = w, *A = w + 3 * (size_t)m->nv;
    mesh_vertex_normals(m, s->xold, nrm);
    mesh_vertex_areas(m, s->xold, A);
    double sum = 0, area = 0, vl = 0;
    for (int i = 0; i < m->nv; i++)
        if (m->vclass[i] == VTX_CAP || s->substrate == SUBSTRATE_NONE) {
            const double *v = s->u + 3 * i, *n = nrm + 3 * i;
            double un = vdot(v, n);
            sum += A[i] * un * un;
            area += A[i];
        }
    for (int k = 0; k < m->ncl && s->substrate != SUBSTRATE_NONE; k++) {
        const double *v = s->u + 3 * m->cl[k], *nu = s->nu_cl + 3 * k;
        vl = fmax(vl, fabs(vdot(v, nu)));
    }
    *rms_normal = area > 0 ? sqrt(sum / area) : 0;
    *line = vl;
}

/* Mean radius of the contact line about its centroid (cx, cy). */
static void line_geometry(const droplet_sim *s, double *r, double *cx, double *cy)
{
    const mesh *m = &s->drop;
    double c[3], rr = 0;
    contact_line_vertex_centroid(m, s->x, c);
    double x = c[0], y = c[1];
    for (int k = 0; k < m->ncl; k++)
        rr += hypot(s->x[3 * m->cl[k]] - x, s->x[3 * m->cl[k] + 1] - y);
    *r = m->ncl > 0 ? rr / m->ncl : 0;
    *cx = x;
    *cy = y;
}

/* The window test above on the series up to row last (from t_settled);
 * neutral_drift: the line's centroid may move (rigid plane). */
static int window_at_rest(const csv_table *t, size_t last, double t_settled, int neutral_drift)
{
    if (last < 1)
        return 0;
    double t1 = csv_table_get(t, last, COL_T);
    if (t1 - EQ_WINDOW < t_settled)
        return 0;
    size_t i = last;
    double rms = 0;
    while (i > 0 && csv_table_get(t, i, COL_T) > t1 - EQ_WINDOW) {
        rms += csv_table_get(t, i, COL_RMS) * csv_table_get(t, i, COL_DT);
        i--;
    }
    double w = t1 - csv_table_get(t, i, COL_T); /* >= EQ_WINDOW unless the run is young */
    if (w < EQ_WINDOW * (1 - 1e-9))
        return 0;
    double e1 = csv_table_get(t, last, COL_E), e0 = csv_table_get(t, i, COL_E);
    double dr = fabs(csv_table_get(t, last, COL_LR) - csv_table_get(t, i, COL_LR));
    double dc = hypot(csv_table_get(t, last, COL_LR + 1) - csv_table_get(t, i, COL_LR + 1),
                      csv_table_get(t, last, COL_LR + 2) - csv_table_get(t, i, COL_LR + 2));
    return fabs(e1 - e0) < EQ_DENERGY * fabs(e1) * w && rms < EQ_SPEED * w &&
           dr < EQ_SPEED * w && (neutral_drift || dc < EQ_SPEED * w);
}

/* Equilibrium: the window test has held at every step of the last EQ_HOLD
 * (and at the step before that span), not just at this one. */
static int at_equilibrium(const csv_table *t, double t_settled, int neutral_drift)
{
    if (t->nrow < 2)
        return 0;
    size_t last = t->nrow - 1;
    double t1 = csv_table_get(t, last, COL_T);
    for (size_t j = last;; j--) {
        if (!window_at_rest(t, j, t_settled, neutral_drift))
            return 0;
        if (csv_table_get(t, j, COL_T) <= t1 - EQ_HOLD)
            return 1;
        if (j == 0)
            return 0;
    }
}

/* The certified test (docs/model.md section 7; include/equilibrium.h): the
 * residual of the equilibrium conditions below EQ_RESIDUAL (gamma/R0 on the
 * cap, gamma on the line) at every step of the last EQ_HOLD, after the
 * protocol's stretching.  Held over EQ_HOLD for the same reason as the
 * window test: a flow that passes close to a saddle has a small residual
 * there, which grows again as it leaves.  The states just redistributed are
 * left out: at 135 deg (coarse) the mesh's limit cycle of redistributions
 * (every ~8 steps, docs/model.md section 7) puts the residual at 3.8e-3 for
 * one step each time, against 1.2e-3 between them. */
static int residual_at_rest(const csv_table *t, double t_settled)
{
    if (t->nrow < 2)
        return 0;
    size_t last = t->nrow - 1;
    double t1 = csv_table_get(t, last, COL_T);
    if (t1 - EQ_HOLD < t_settled)
        return 0;
    int checked = 0;
    for (size_t j = last;; j--) {
        /* a row's residual is that of the state the step started from: after
         * a redistribution, of the redistributed mesh, not of the flow */
        int redistributed = j > 0 && csv_table_get(t, j - 1, COL_REDIST) != 0;
        if (!redistributed && !(csv_table_get(t, j, COL_RES) < EQ_RESIDUAL))
            return 0;
        checked += !redistributed;
        if (csv_table_get(t, j, COL_T) <= t1 - EQ_HOLD)
            return checked >= 3; /* not by default: a span of redistributions only */
        if (j == 0)
            return 0;
    }
}

/* The outputs of a run, also of a failed one (they hold its last good
 * state).  Each file is tried even if an earlier one failed (a full disk may
 * still take the small summary); the first failure is returned. */
static int write_outputs(const ds_params *p, droplet_sim *s, int substrate, const csv_table *series,
                         double rate_linear, int converged, double wall, const run_loop *lp,
                         double frame_dt, const ds_err *failure, ds_err *err)
{
    ds_err e = {0};
    int rc = DS_OK, r;
#define KEEP_FIRST(call)                 \
    if ((r = (call)) != DS_OK && !rc) { \
        rc = r;                          \
        *err = e;                        \
    }
    KEEP_FIRST(write_drop_frame(s, p->out_dir, "drop_final.vtu", &e));
    if (s->sheet) {
        KEEP_FIRST(write_sheet_frame(s, p->out_dir, "sheet_final.vtu", &e));
        KEEP_FIRST(scene_write_stress_profile(s, p->out_dir, &e));
    }
    KEEP_FIRST(write_collection(p->out_dir, "drop", series, frame_dt, lp->frame, s->t, &e));
    if (s->sheet)
        KEEP_FIRST(write_collection(p->out_dir, "sheet", series, frame_dt, lp->frame, s->t, &e));
    if (substrate != SUBSTRATE_NONE)
        KEEP_FIRST(scene_write_footprint(s, p->out_dir, &e));
    KEEP_FIRST(csv_table_write(series, p->out_dir, "series.csv", &e));
    scene_summary sum;
    scene_measure(s, series, &sum);
    if (substrate == SUBSTRATE_NONE) {
        sum.decay_rate = rate_linear;
        sum.decay_rel_error = rate_linear / sum.decay_rate_theory - 1.0;
    }
    sum.converged = converged;
    sum.dt_retries = lp->dtc.retries;
    sum.certified = converged && lp->certified;
    sum.t_window = lp->t_window >= 0 ? lp->t_window : NAN;
    sum.t_residual = lp->t_residual >= 0 ? lp->t_residual : NAN;

    sum.wall_s = wall;
    sum.max_energy_increase = lp->max_de;
    sum.max_energy_increase_remesh = lp->max_de_remesh;
    KEEP_FIRST(scene_write_summary(p, s, &sum, failure ? failure : rc ? err : NULL, &e));
#undef KEEP_FIRST
    if (!p->quiet && !failure && !rc)
        scene_print_metrics(p, &sum, stdout);
    return rc;
}

/* Relax a droplet scene until equilibrium or t_end (SPEC section 7: without
 * --t-end, until equilibrium under the cap T_END_CAP); checkpoints every
 * p->checkpoint_every steps; p->resume continues from the checkpoint. */
static int run_droplet_scene(const ds_params *p, int substrate, ds_err *err)
{
    DS_TRY(out_prepare_dir(p->out_dir, err));
    droplet_sim s;
    DS_TRY(load_droplet(p, substrate, &s, err));
    double wall0 = omp_get_wtime();
    double t_end = p->t_end;
    double rate_linear = NAN;
    if (substrate == SUBSTRATE_NONE) {
        int rc0 = freedrop_linear_rate(&s, s.drop.x0, p->mode_l, &rate_linear, err);
        if (rc0 != DS_OK) {
            droplet_sim_free(&s);
            return rc0;
        }
    }
    if (substrate == SUBSTRATE_NONE) {
        /* three e-folds of the theoretical decay are plenty for the fit */
        double st = freedrop_rate_theory(p->mode_l, p->eta, 1.0);
        if (3.0 / st < t_end)
            t_end = 3.0 / st;
    }
    /* no equilibrium before the protocol has finished stretching the sheet */
    double t_settled = substrate == SUBSTRATE_SHEET ? sheet_strain_end(p) : 0.0;
    double frame_dt = fmin(t_end, FRAME_SPAN) / N_FRAMES;
    csv_table *series = csv_table_new(NSERIES, series_cols);
    double *w = malloc(sizeof(double) * 4 * (size_t)s.drop.nv);
    if (!series || !w) {
        csv_table_free(series);
        free(w);
        droplet_sim_free(&s);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    run_loop lp = {0};
    int rc = DS_OK, converged = 0;
    if (p->resume) {
        rc = checkpoint_read(p, &s, series, &lp, err);
    } else {
        lp.e_prev = droplet_free_energy(&s.drop, s.x, s.cos_theta_eq, NULL, NULL);
        s.energy = lp.e_prev;
        s.volume = mesh_volume(&s.drop, s.x);
        lp.next_frame = frame_dt;
        lp.t_window = lp.t_residual = -1;
        lp.res_ref = INFINITY;
        lp.res_finish = 0;
        rc = write_frames(&s, p->out_dir, lp.frame++, err);
    }
    if (rc != DS_OK) {
        csv_table_free(series);
        free(w);
        droplet_sim_free(&s);
        return rc;
    }
    progress pr;
    progress_init(&pr, p->quiet, s.t, t_end);
    /* the adaptive step (include/timestep.h) on a substrate; the free drop
     * keeps the fixed stable step of explicit Heun */
    int adaptive = p->dt <= 0 && substrate != SUBSTRATE_NONE;
    while (rc == DS_OK && s.t < t_end * (1 - 1e-12)) {
        double dt_auto = droplet_sim_auto_dt(&s);
        double dt = p->dt > 0 ? p->dt : dt_auto;
        if (adaptive && lp.dtc.dt > 0)
            dt = lp.dtc.dt;
        if (s.t + dt > t_end)
            dt = t_end - s.t;
        rc = droplet_sim_step(&s, dt, err);
        /* a failed step is rolled back (src/integrator.c): retry smaller */
        for (int k = 0; adaptive && rc == DS_ENUMERIC && k < DT_RETRIES; k++) {
            dt *= 0.25;
            lp.dtc.retries++;
            *err = (ds_err){0};
            rc = droplet_sim_step(&s, dt, err);
        }
        if (rc != DS_OK)
            break;
        double vn_rms = 0, v_line = 0, lr = 0, lx = 0, ly = 0;
        shape_speeds(&s, w, &vn_rms, &v_line);
        line_geometry(&s, &lr, &lx, &ly);
        double row[NSERIES] = {s.t, s.energy, s.volume, s.max_speed, s.pressure, dt, observable(&s),
                               s.max_shape_speed, vn_rms, v_line, lr, lx, ly, s.eqr.residual,
                               (double)s.remeshed_last};
        rc = csv_table_add_row(series, row, err);
        /* redistribution steps change the discrete area at O(h^2), re-targeted
         * steps the volume: kept apart, the latter less the work p0 dV0 of
         * the moved constraint (the minimum energy rises by p0 dV0 at first
         * order; what is left is the step's own change) */
        int remeshed = s.remeshed_last || s.retargeted_last;
        double de = s.energy - lp.e_prev - (s.retargeted_last ? s.pressure * s.retarget_dV : 0);
        if (remeshed && de > lp.max_de_remesh)
            lp.max_de_remesh = de;
        if (!remeshed && de > lp.max_de)
            lp.max_de = de;
        lp.e_prev = s.energy;
        if (substrate != SUBSTRATE_NONE) {
            /* the step's control also under --dt (summary.json reports it);
             * while the sheet is loaded or stretched, at most twice the
             * automatic step: the protocol's clock, not the shape's */
            double cap = s.t < fmax(t_settled, SHEET_LOAD_RAMP * (substrate == SUBSTRATE_SHEET))
                             ? 2 * dt_auto
                             : p->dt_max;
            dt_step st = {s.t, dt, row[6], lr, s.max_shape_speed, mesh_min_edge(&s.drop, s.x),
                          remeshed ? NAN : de - 1e-12 * fabs(s.energy), s.eqr.residual,
                          s.remeshed_last};
            dt_control_accepted(&lp.dtc, p->dt_control, &st, dt_auto, p->dt_tol, cap);
        }
        progress_update(&pr, s.steps, s.t, s.energy, s.max_speed);
        if (rc == DS_OK && s.t >= lp.next_frame) {
            rc = write_frames(&s, p->out_dir, lp.frame++, err);
            lp.next_frame += frame_dt;
        }
        if (rc == DS_OK && substrate != SUBSTRATE_NONE) {
            /* both tests must hold; when each first held is reported, the
             * speed window being the second opinion of this release */
            int win = at_equilibrium(series, t_settled, substrate == SUBSTRATE_RIGID);
            int res = residual_at_rest(series, t_settled);
            if (win && !(lp.t_window >= 0))
                lp.t_window = s.t;
            if (res && !(lp.t_residual >= 0))
                lp.t_residual = s.t;
            if (win && res) {
                converged = lp.certified = 1;
                break;
            }
            /* the speed window alone, held through EQ_FINISH of the finish
             * below without the residual test: at rest by the flow but not
             * certified (rigid 150 deg, coarse: the line creeps at 0.1 deg
             * per tau0 with a line residual 5.7e-3 that no longer falls) */
            if (win && lp.t_window >= 0 && s.t >= lp.t_window + EQ_FINISH) {
                converged = 1;
                break;
            }
            /* the finish: the shape is at rest by the speed window but the
             * residual is not certified.  The semi-implicit term's share of
             * the residual at rest scales with dt (EQ_RESIDUAL above), so
             * from here the step is capped and the cap halved at every such
             * step, down to the automatic fixed step */
            /* a residual that has not fallen by 10 % over EQ_FINISH has
             * stalled at the floor of this step: the finish too */
            if (!(s.eqr.residual >= 0.9 * lp.res_ref)) {
                lp.res_ref = s.eqr.residual;
                lp.t_res_ref = s.t;
            }
            int stalled = s.t - lp.t_res_ref > EQ_FINISH && !res;
            if (adaptive && ((win && !res) || stalled)) {
                if (!(lp.dtc.finish > 0))
                    lp.res_finish = s.eqr.residual;
                lp.dtc.finish = fmax(0.5 * (lp.dtc.finish > 0 ? lp.dtc.finish : dt),
                                     droplet_sim_auto_dt(&s));
            }
            /* lifted when the residual has halved since it began (the flow
             * is descending again: the clamped default at t ~ 0.9, after its
             * slow passage) or doubled (moving again) */
            if (lp.dtc.finish > 0 &&
                (s.eqr.residual > 2 * lp.res_finish || s.eqr.residual < 0.5 * lp.res_finish))
                lp.dtc.finish = 0;
            if (lp.dtc.finish > 0)
                lp.dtc.dt = fmin(lp.dtc.dt, lp.dtc.finish);
        }
        if (rc == DS_OK && p->checkpoint_every > 0 && s.steps % p->checkpoint_every == 0) {
            lp.wall_before += omp_get_wtime() - wall0;
            wall0 = omp_get_wtime();
            rc = checkpoint_write(p, &s, series, &lp, err);
        }
    }
    progress_finish(&pr, s.steps, s.t, s.energy, s.max_speed);
    int failed = rc;
    ds_err ferr = *err;
    ds_err werr = {0};
    int wrc = write_outputs(p, &s, substrate, series, rate_linear, converged,
                            lp.wall_before + omp_get_wtime() - wall0, &lp, frame_dt,
                            failed ? &ferr : NULL, &werr);
    csv_table_free(series);
    free(w);
    droplet_sim_free(&s);
    if (failed) {
        *err = ferr;
        return failed;
    }
    if (wrc != DS_OK)
        *err = werr;
    return wrc;
}

int protocol_run(const ds_params *p, ds_err *err)
{
    model_choice mc;
    DS_TRY(model_choose(p, &mc, err));
    if (mc.axisym)
        return axisym_run(p, &mc, err);
    switch (p->protocol) {
    case PROTO_FREE_DROP:
        return run_droplet_scene(p, SUBSTRATE_NONE, err);
    case PROTO_RIGID:
        return run_droplet_scene(p, SUBSTRATE_RIGID, err);
    default:
        return run_droplet_scene(p, SUBSTRATE_SHEET, err);
    }
}

int protocol_bench(const ds_params *p, ds_err *err)
{
    model_choice mc;
    DS_TRY(model_choose(p, &mc, err));
    if (mc.axisym)
        return axisym_bench(p, &mc, err);
    int substrate = p->protocol == PROTO_FREE_DROP ? SUBSTRATE_NONE
                    : p->protocol == PROTO_RIGID   ? SUBSTRATE_RIGID
                                                   : SUBSTRATE_SHEET;
    droplet_sim s;
    DS_TRY(load_droplet(p, substrate, &s, err));
    double dt = p->dt > 0 ? p->dt : droplet_sim_auto_dt(&s);
    /* one step outside the timing: first-touch of the big arrays */
    int rc = droplet_sim_step(&s, dt, err);
    s.t_assembly = s.t_factor = s.t_other = s.t_sheet = 0;
    sheet_solver_prof_reset(&s.solver);
    double w0 = omp_get_wtime();
    for (int k = 0; k < p->steps && rc == DS_OK; k++)
        rc = droplet_sim_step(&s, dt, err);
    double wall = omp_get_wtime() - w0;
    if (rc == DS_OK)
        rc = scene_print_bench(p, &s, wall, stdout, err);
    droplet_sim_free(&s);
    return rc;
}
