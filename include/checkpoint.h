/* checkpoint.h -- checkpoint and resume of `dropsheet run` (SPEC section 7).
 *
 *   dropsheet run ... --checkpoint-every N    DIR/checkpoint.bin every N steps
 *   dropsheet run --resume DIR [--threads N] [--quiet] [same options]
 *
 * DIR/checkpoint.bin is written atomically (include/output.h) and holds
 *   a text header: format, code version (provenance_version()), the inputs
 *     (the JSON "inputs" object without out_dir/threads), 64-bit FNV-1a hashes
 *     of the mesh files, the command line, and the payload's length and hash;
 *   a binary payload: the whole evolving state, bit for bit -- droplet
 *     positions and velocities, step diagnostics, the kept LU factors of the
 *     enhanced system and its reuse counters, the sheet (positions, strain,
 *     prescribed mask, its kept Cholesky factor), the series so far and the
 *     run loop's own state (frames, energy bookkeeping).
 * A resumed run therefore takes exactly the steps the uninterrupted run takes:
 * with the same thread count its summary.json is the same bytes, except the
 * wall-time fields wall_s and time_per_step_s.
 *
 * Resume refuses (DS_EINPUT, exit 2) a checkpoint of another code version,
 * of other inputs (an option given with --resume that differs, a mesh file
 * whose content changed) or a damaged one (bad header, payload hash). */
#ifndef DS_CHECKPOINT_H
#define DS_CHECKPOINT_H

#include "output.h"
#include "params.h"
#include "step.h"
#include "timestep.h"

#define CHECKPOINT_FILE "checkpoint.bin"

/* State of the run loop of protocol.c that a checkpoint carries. */
typedef struct run_loop {
    int frame;              /* next VTU frame number */
    double next_frame;      /* time of the next frame */
    double max_de, max_de_remesh; /* largest energy increase in one step */
    double e_prev;          /* energy after the last step */
    double wall_before;     /* wall seconds of the legs before this process */
    dt_control dtc;         /* the adaptive step (include/timestep.h) */
    double t_window, t_residual; /* first time each equilibrium test held (-1: not yet) */
    int certified;          /* the run stopped with both tests held */
    double res_ref, t_res_ref; /* the residual's last 10 % fall and when */
    double res_finish;      /* the residual when the finish began */
} run_loop;

/* main(): `run --resume DIR [options]` becomes the checkpoint's command line
 * plus the options given plus "--out DIR" in *nargv (allocated, freed by
 * checkpoint_args_free), *resume = 1.  Any other command line is passed
 * through unchanged (*nargv = argv, *resume = 0).  The command line finally
 * parsed is remembered for the checkpoints this run writes. */
int checkpoint_args(int argc, char **argv, int *nargc, char ***nargv, int *resume, ds_err *err);
void checkpoint_args_free(int argc, char **argv, char **nargv);

/* Write DIR/checkpoint.bin for the state after s->steps steps. */
int checkpoint_write(const ds_params *p, const droplet_sim *s, const csv_table *series,
                     const run_loop *loop, ds_err *err);

/* Read p->out_dir/checkpoint.bin into an initialised s (same inputs), the
 * series (empty, same columns) and loop.  DS_EINPUT if refused. */
int checkpoint_read(const ds_params *p, droplet_sim *s, csv_table *series, run_loop *loop,
                    ds_err *err);

#endif
