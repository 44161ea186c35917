/* stokes_panel.c -- tuned assembly of the Stokes boundary-integral operators
 * X and Y of paper Eq. friction_droplet (contract: stokes_panel.h; the rule:
 * quadrature.h; design, accuracy study and timings: docs/kernels.md).  The
 * reference twin stokes_panel_ref.c evaluates the same rule plainly.
 *
 * Targets are taken in blocks of STOKES_TARGET_BLOCK vertices, consecutive
 * along a Z-curve so that a block is compact; a thread owns the block's whole
 * rows of X and Y, so there are no races and the result is bitwise the same
 * for any thread count.  Per block, two passes:
 *
 *   correction pass  for the few (target, triangle) pairs that are not far
 *                    (incident, near, medium): the proper rule minus the far
 *                    rule, summed per cell into a block-private buffer;
 *   far pass         the far rule (QUAD_FAR_POINTS per dual quadrilateral)
 *                    for every (target, cell) pair, cell by cell, vectorised
 *                    across the block's targets and branch-free -- nearly all
 *                    of the work -- plus the corrections; every entry of the
 *                    block's rows is written once, streamed past the cache.
 *
 * Every rule is reduced to a list of source points with weights: the far and
 * medium rules directly (precomputed per corner, structure of arrays), the
 * adaptive subdivision as the medium rule on its leaves, and the Duffy rule
 * of an incident panel as Oseen evaluations on the far edge of each piece
 * (incident_points).  The prefactors 1/(8 pi eta A_j) and -6/(8 pi) are
 * folded into the weights.
 *
 * Files: this driver; stokes_panel_setup.c (set-up, the rules);
 * stokes_panel_near.c (correction pass); stokes_panel_far.c (far pass and
 * its micro-kernel, with its own contract); stokes_panel_impl.h (shared
 * internals).
 */
#include "stokes_panel_impl.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int stokes_assemble(int nv, const double *x, int nt, const int *tri, double eta,
                    const stokes_quad_opts *o, double *X, double *Y, long long *n_eval)
{
    assembly as;
    if (n_eval)
        *n_eval = 0;
    if (nv <= 0)
        return 0;
    if (nt <= 0) { /* no surface: both operators vanish */
        memset(X, 0, 9 * (size_t)nv * nv * sizeof *X);
        memset(Y, 0, 9 * (size_t)nv * nv * sizeof *Y);
        return 0;
    }
    if (stokes_assembly_init(&as, nv, x, nt, tri, eta, o))
        return -1;
    int nblock = (nv + STOKES_TARGET_BLOCK - 1) / STOKES_TARGET_BLOCK, failed = 0;
    long long evals = 0;
#pragma omp parallel reduction(+ : evals) reduction(| : failed)
    {
        scratch s;
        failed = stokes_scratch_init(&s, nv, nt) != 0;
#pragma omp for schedule(dynamic, 1)
        for (int blk = 0; blk < nblock; blk++) {
            if (failed)
                continue;
            int i0 = blk * STOKES_TARGET_BLOCK;
            int nb = nv - i0 < STOKES_TARGET_BLOCK ? nv - i0 : STOKES_TARGET_BLOCK;
            const int *tg = as.zorder + i0;
            stokes_corr_reset(&s);
            for (int b = 0; b < nb; b++)
                s.lane[tg[b]] = b;
            stokes_correction_pass(&as, tg, nb, &s);
            stokes_far_pass(&as, tg, nb, &s, X, Y);
            for (int b = 0; b < nb; b++)
                s.lane[tg[b]] = -1;
            s.evals += (long long)nb * (long long)as.nfar;
        }
        evals = s.evals;
        stokes_scratch_free(&s);
    }
    stokes_assembly_free(&as);
    if (n_eval)
        *n_eval = evals;
    return failed ? -1 : 0;
}

