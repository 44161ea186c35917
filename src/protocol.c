/* protocol.c -- the scenes of SPEC section 5 driven to equilibrium, their
 * outputs (SPEC section 7) and the per-step benchmark. */
#include "protocol.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "droplet.h"
#include "freedrop.h"
#include "output.h"
#include "progress.h"
#include "scene.h"
#include "step.h"

/* Equilibrium (SPEC section 4): no vertex moving along its normal (nor the
 * contact line along its in-plane normal) faster than EQ_SPEED (R0 per tau0)
 * and the free energy changing by less than EQ_DENERGY relative per unit
 * time, over the last step.  Tangential vertex speeds are not tested: the
 * BEM's parasitic tangential currents (~0.05) change no shape. */
#define EQ_SPEED 5e-3
#define EQ_DENERGY 1e-4
#define N_FRAMES 10 /* VTU frames written over a run, besides the final one */

/* observable: P_l amplitude (free drop) or mean contact angle in degrees */
static const char *series_cols[] = {"t",  "energy",     "volume",          "max_speed",
                                    "pressure", "dt", "observable", "max_normal_speed"};
enum { NSERIES = 8 };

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

/* Relax a droplet scene (free-drop or rigid) until equilibrium or t_end. */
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
    csv_table *series = csv_table_new(NSERIES, series_cols);
    if (!series) {
        droplet_sim_free(&s);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    progress pr;
    progress_init(&pr, p->quiet, 0.0, t_end);
    int rc = DS_OK, converged = 0, frame = 0;
    double e_prev = droplet_free_energy(&s.drop, s.x, s.cos_theta_eq, NULL, NULL);
    s.energy = e_prev;
    s.volume = mesh_volume(&s.drop, s.x);
    rc = write_frames(&s, p->out_dir, frame++, err);
    double next_frame = t_end / N_FRAMES;
    double max_de = 0, max_de_remesh = 0; /* largest energy increase in one step */
    while (rc == DS_OK && s.t < t_end * (1 - 1e-12)) {
        double dt = p->dt > 0 ? p->dt : droplet_sim_auto_dt(&s);
        if (s.t + dt > t_end)
            dt = t_end - s.t;
        rc = droplet_sim_step(&s, dt, err);
        if (rc != DS_OK)
            break;
        double row[NSERIES] = {s.t, s.energy, s.volume, s.max_speed, s.pressure, dt, observable(&s),
                               s.max_shape_speed};
        rc = csv_table_add_row(series, row, err);
        /* redistribution steps change the discrete area at O(h^2): kept apart */
        int remeshed = s.remeshed_last;
        double de = s.energy - e_prev;
        if (remeshed && de > max_de_remesh)
            max_de_remesh = de;
        if (!remeshed && de > max_de)
            max_de = de;
        double de_rate = fabs(s.energy - e_prev) / (fabs(s.energy) * dt);
        e_prev = s.energy;
        progress_update(&pr, s.steps, s.t, s.energy, s.max_speed);
        if (rc == DS_OK && s.t >= next_frame) {
            rc = write_frames(&s, p->out_dir, frame++, err);
            next_frame += t_end / N_FRAMES;
        }
        if (substrate != SUBSTRATE_NONE && s.max_shape_speed < EQ_SPEED && de_rate < EQ_DENERGY) {
            converged = 1;
            break;
        }
    }
    progress_finish(&pr, s.steps, s.t, s.energy, s.max_speed);
    int failed = rc;
    ds_err ferr = *err;
    /* Outputs are written for a failed run too: they hold the last good state. */
    ds_err werr = {0};
    int wrc = write_drop_frame(&s, p->out_dir, "drop_final.vtu", &werr);
    if (wrc == DS_OK && s.sheet)
        wrc = write_sheet_frame(&s, p->out_dir, "sheet_final.vtu", &werr);
    if (wrc == DS_OK && s.sheet)
        wrc = scene_write_stress_profile(&s, p->out_dir, &werr);
    if (wrc == DS_OK && substrate != SUBSTRATE_NONE)
        wrc = scene_write_footprint(&s, p->out_dir, &werr);
    if (wrc == DS_OK)
        wrc = csv_table_write(series, p->out_dir, "series.csv", &werr);
    if (wrc == DS_OK) {
        scene_summary sum;
        scene_measure(&s, series, &sum);
        if (substrate == SUBSTRATE_NONE) {
            sum.decay_rate = rate_linear;
            sum.decay_rel_error = rate_linear / sum.decay_rate_theory - 1.0;
        }
        sum.converged = converged;
        sum.wall_s = omp_get_wtime() - wall0;
        sum.max_energy_increase = max_de;
        sum.max_energy_increase_remesh = max_de_remesh;
        wrc = scene_write_summary(p, &s, &sum, failed ? ferr.msg : NULL, &werr);
        if (wrc == DS_OK && !p->quiet && !failed)
            scene_print_metrics(p, &sum, stdout);
    }
    csv_table_free(series);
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
    int substrate = p->protocol == PROTO_FREE_DROP ? SUBSTRATE_NONE
                    : p->protocol == PROTO_RIGID   ? SUBSTRATE_RIGID
                                                   : SUBSTRATE_SHEET;
    droplet_sim s;
    DS_TRY(load_droplet(p, substrate, &s, err));
    double dt = p->dt > 0 ? p->dt : droplet_sim_auto_dt(&s);
    /* one step outside the timing: first-touch of the big arrays */
    int rc = droplet_sim_step(&s, dt, err);
    s.t_assembly = s.t_factor = s.t_other = s.t_sheet = 0;
    double w0 = omp_get_wtime();
    for (int k = 0; k < p->steps && rc == DS_OK; k++)
        rc = droplet_sim_step(&s, dt, err);
    double wall = omp_get_wtime() - w0;
    if (rc == DS_OK)
        rc = scene_print_bench(p, &s, wall, stdout, err);
    droplet_sim_free(&s);
    return rc;
}
